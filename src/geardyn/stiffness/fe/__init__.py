"""Plane finite-element stiffness: influence coefficients of whole gears and coupled load
sharing of a pair (:mod:`~geardyn.stiffness.fe.pair`; PE stand-in tables in
:mod:`~geardyn.stiffness.fe.pe_table`)."""
