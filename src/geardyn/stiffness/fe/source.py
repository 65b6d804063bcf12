"""The FE influence tables behind ``mesh_stiffness(model="fe")``, and crack-depth sweeps.

- :func:`fe_table_radii`: the contact radii of a gear's table (per gear, so one cached table
  serves it in any pair);
- :func:`fe_table_source`: the ``table_for`` of :func:`~geardyn.stiffness.fe.pair.
  coupled_mesh_stiffness` on ``geardyn.stiffness.fe.influence_table`` (disk cache, plus an
  in-process memo);
- :func:`fe_mesh_stiffness`: ``mesh_stiffness(pair, ..., model="fe")``;
- :func:`crack_depth_source`: a crack-depth sweep served from a few FE tables at node depths,
  interpolated in depth (see ``docs/stiffness.md`` for the accuracy against direct FE).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.interpolate import CubicSpline

from geardyn._errors import GearDesignError
from geardyn.stiffness.fe.pair import coupled_mesh_stiffness
from geardyn.stiffness.tvms import MeshStiffness

__all__ = ["crack_depth_source", "fe_mesh_stiffness", "fe_table_radii", "fe_table_source"]

FE_TABLE_RADII = 24  #: Chebyshev radii per flank, form radius to tip (interpolation < 2e-5)


def fe_table_radii(gear, n: int = FE_TABLE_RADII) -> np.ndarray:
    """Contact radii of a gear's FE influence table [m]: Chebyshev-Lobatto points from the
    form radius to the tip, denser at both ends where the compliance turns fastest. They depend
    on the gear alone, so one cached table serves the gear in any pair."""
    x = 0.5 * (1.0 - np.cos(np.pi * np.arange(n) / (n - 1)))
    return float(gear.form_radius) + (float(gear.tip_radius) - float(gear.form_radius)) * x


def fe_table_source(*, elasticity="plane_strain", mesh=None):
    """``table_for`` of the FE model: ``influence_table`` of each gear on
    :func:`fe_table_radii` (the pinion driving), its offset 0 the faulted tooth."""
    from geardyn.stiffness import fe

    if not hasattr(fe, "influence_table"):
        raise GearDesignError("model='fe' needs the FE core geardyn.stiffness.fe."
                              "influence_table, which this build does not have; use model='pe'")
    options = {} if mesh is None else {"mesh": mesh}

    def table_for(side, gear, needed, faults):
        key = (gear, elasticity, tuple(faults), mesh, side)
        table = _FE_TABLES.get(key)
        if table is None:
            table = fe.influence_table(gear, fe_table_radii(gear), elasticity=elasticity,
                                       faults=faults, driving=side == "pinion", **options)
            while len(_FE_TABLES) >= _FE_TABLES_MAX:
                _FE_TABLES.pop(next(iter(_FE_TABLES)))
            _FE_TABLES[key] = table
        return table

    return table_for


# FE tables of this process: the disk cache costs ~10 ms per table to read (npz), as much as
# the whole load sharing of a revolution; a sweep or a dataset asks for the same few tables
# again and again. Keyed by value (gears, faults and mesh options are frozen specs).
_FE_TABLES: dict = {}
_FE_TABLES_MAX = 64


def fe_mesh_stiffness(pair, revolutions: int | None = None, points_per_mesh: int = 200,
                      faults=(),
                      elasticity: str = "plane_strain", extension_gap: float = 0.0,
                      mesh=None) -> MeshStiffness:
    """``mesh_stiffness(pair, ..., model="fe")``: coupled load sharing on the FE tables."""
    return coupled_mesh_stiffness(pair, fe_table_source(elasticity=elasticity, mesh=mesh),
                                  revolutions, points_per_mesh, faults=faults,
                                  elasticity=elasticity, extension_gap=extension_gap,
                                  model="fe")


# --------------------------------------------------------------------------------------------
# crack-depth sweeps: FE tables at a few node depths, interpolated in depth
# --------------------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True, eq=False)
class DepthInterpolatedTable:
    """An influence table interpolated in crack depth (fields as the FE table's).

    Attributes
    ----------
    radii, teeth, compliance
        As :class:`geardyn.stiffness.fe.InfluenceTable`.
    depth : float
        The crack depth served [m].
    nodes : ndarray
        Node depths of the interpolation [m] (0 = the healthy table).
    """

    radii: np.ndarray
    teeth: np.ndarray
    compliance: np.ndarray
    depth: float
    nodes: np.ndarray


def crack_depth_source(depths, *, elasticity="plane_strain", mesh=None, base=None):
    """A ``table_for`` that serves a crack of any depth from FE tables at node ``depths``.

    Parameters
    ----------
    depths : sequence of float
        Node crack depths [m], > 0 (0, the healthy table, is always a node). A tooth whose
        only fault is one uniform ``RootCrack`` with depth in [0, max(depths)] gets the
        not-a-knot cubic spline in depth, entry by entry, of the tables of the same crack at
        the nodes; a node depth itself gets its FE table exactly; any other fault set is
        passed to the FE directly.
    elasticity, mesh
        As :func:`fe_table_source`.
    base : callable or None
        The ``table_for`` of the node tables; None = the FE's (:func:`fe_table_source`).

    Notes
    -----
    The node tables are ordinary FE tables (built once, disk-cached): a sweep over n depths
    costs len(depths) FE builds instead of n. The spline needs at least 3 nodes besides 0.
    """
    from geardyn.faults import RootCrack

    nodes = np.unique(np.concatenate([[0.0], np.asarray(depths, dtype=float).ravel()]))
    if nodes.size < 4 or not np.all(np.isfinite(nodes)) or nodes[0] < 0.0:
        raise GearDesignError(f"depths must be at least 3 finite crack depths > 0 [m]; got "
                              f"{list(np.asarray(depths, dtype=float).ravel())}")
    if base is None:
        base = fe_table_source(elasticity=elasticity, mesh=mesh)
    splines: dict = {}

    def table_for(side, gear, needed, faults):
        faults = tuple(faults)
        if (len(faults) != 1 or not isinstance(faults[0], RootCrack) or faults[0].is_sliced
                or np.any(np.isclose(faults[0].depth, nodes, rtol=1e-12, atol=0.0))):
            return base(side, gear, needed, faults)
        crack = faults[0]
        if crack.depth > nodes[-1]:
            raise GearDesignError(f"crack depth must be in [0, {nodes[-1]:g}] m (the largest "
                                  f"node depth of this sweep); got {crack.depth!r}")
        key = (side, gear, dataclasses.replace(crack, depth=float(nodes[-1])))
        spline = splines.get(key)
        if spline is None:
            tables = [base(side, gear, needed, ()) if q == 0.0 else
                      base(side, gear, needed, (dataclasses.replace(crack, depth=float(q)),))
                      for q in nodes]
            stack = np.stack([np.asarray(t.compliance, dtype=float) for t in tables])
            spline = (CubicSpline(nodes, stack, axis=0), tables[-1])
            splines[key] = spline
        fit, like = spline
        return DepthInterpolatedTable(np.asarray(like.radii), np.asarray(like.teeth),
                                      fit(float(crack.depth)), float(crack.depth), nodes)

    return table_for
