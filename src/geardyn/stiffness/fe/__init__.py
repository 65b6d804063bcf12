"""Plane finite-element stiffness: influence coefficients of whole gears and coupled load
sharing of a pair (see docs/fe.md).

- :func:`influence_table` -> :class:`InfluenceTable`: coupled compliance of the loaded teeth of
  one gear (gmsh mesh of the exact geometry, scikit-fem P2 solve, bore clamped), disk-cached;
- :func:`fe_tooth_compliance`: the ``model="fe"`` branch of :func:`geardyn.tooth_compliance`;
- :class:`FEMeshOptions`: mesh and load-patch settings;
- :func:`cache_info`, :func:`clear_cache`, :func:`cache_dir`: the disk cache;
- :mod:`~geardyn.stiffness.fe.pair`: coupled load sharing of a pair; PE stand-in tables in
  :mod:`~geardyn.stiffness.fe.pe_table`.
"""

from geardyn.stiffness.fe.cache import CACHE_ENV, cache_dir, cache_info, clear_cache
from geardyn.stiffness.fe.compliance import fe_tooth_compliance
from geardyn.stiffness.fe.influence import InfluenceTable, influence_table, load_geometry
from geardyn.stiffness.fe.options import FEMeshOptions

__all__ = [
    "CACHE_ENV",
    "FEMeshOptions",
    "InfluenceTable",
    "cache_dir",
    "cache_info",
    "clear_cache",
    "fe_tooth_compliance",
    "influence_table",
    "load_geometry",
]
