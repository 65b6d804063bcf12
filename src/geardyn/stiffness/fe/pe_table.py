"""Influence tables from the potential-energy model: the stand-in of the FE tables.

The same record shape as the FE influence tables (``radii``, ``teeth``, ``compliance`` of shape
(n_t, n_r, n_t, n_r)), built from :func:`geardyn.tooth_compliance`: each tooth deflects only
under its own load (no coupling through the body), so the coupled load sharing of
:mod:`geardyn.stiffness.fe.pair` must reproduce the PE ``mesh_stiffness`` to rounding -- an
independent check of the load-sharing code, made before any FE exists.

Within one tooth a load at r_b deflects the line-of-action point of r_a too; the PE model gives
only the diagonal c(r). The stand-in takes sqrt(c(r_a) c(r_b)): exact on the diagonal, smooth
and symmetric (rank one, positive semi-definite), so that the radius interpolation sees a smooth
surface. Load sharing only reads a tooth's diagonal (one pair per tooth at a time).

``coupling`` adds a known symmetric coupling between neighbouring teeth, C[j, a, k, b] =
kappa^|j - k| sqrt(c_j(r_a) c_k(r_b)) for j != k, for tests of the coupled solution against
closed forms (not a physical model).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geardyn._validate import require_in_range
from geardyn.stiffness.potential_energy import tooth_compliance

__all__ = ["PEInfluenceTable", "pe_influence_table", "pe_table_source"]

DEFAULT_TEETH = (-2, -1, 0, 1, 2)


@dataclass(frozen=True, eq=False)
class PEInfluenceTable:
    """An influence table (see :mod:`geardyn.stiffness.fe.pair`) from the PE model."""

    radii: np.ndarray
    teeth: np.ndarray
    compliance: np.ndarray
    elasticity: str
    faults: tuple


def pe_influence_table(gear, radii, *, teeth=DEFAULT_TEETH, elasticity="plane_strain",
                       faults=(), coupling: float = 0.0, driving: bool = True) -> PEInfluenceTable:
    """PE influence table of ``gear`` at contact ``radii`` [m] (increasing), tooth 0 carrying
    ``faults``; ``coupling`` kappa in [0, 0.5] between teeth (0 = the PE model itself);
    ``driving`` is accepted for the FE table's signature (the stand-in is symmetric)."""
    radii = np.asarray(radii, dtype=float)
    teeth = np.asarray(teeth, dtype=int)
    kappa = require_in_range("coupling", coupling, 0.0, 0.5)
    from geardyn.faults import MissingTooth

    healthy = tooth_compliance(gear, radii, elasticity=elasticity).total
    # a missing tooth carries no load (the load sharing drops its pairs) and the PE body
    # does not see it: its row is the healthy one
    sections = tuple(f for f in faults if not isinstance(f, MissingTooth))
    faulted = tooth_compliance(gear, radii, elasticity=elasticity, faults=sections).total \
        if sections else healthy
    root = np.sqrt(np.where(teeth[:, None] == 0, faulted[None, :], healthy[None, :]))  # (n_t, n_r)
    comp = np.einsum("ja,kb->jakb", root, root)
    distance = np.abs(teeth[:, None] - teeth[None, :])
    factor = np.where(distance == 0, 1.0, kappa ** distance.astype(float))
    comp = comp * factor[:, None, :, None]
    return PEInfluenceTable(radii, teeth, comp, elasticity, tuple(faults))


def pe_table_source(*, elasticity="plane_strain", coupling=0.0, radii=None):
    """A ``table_for`` for :func:`~geardyn.stiffness.fe.pair.coupled_mesh_stiffness`.

    ``radii``: None = the exact contact radii asked for (no interpolation: the PE
    reproduction to rounding); a callable ``gear -> radii`` = a fixed grid per gear (the
    interpolation is then tested).
    """

    def table_for(side, gear, needed, faults):
        grid = np.unique(np.asarray(needed, float)) if radii is None else radii(gear)
        return pe_influence_table(gear, grid, elasticity=elasticity, faults=faults,
                                  coupling=coupling)

    return table_for
