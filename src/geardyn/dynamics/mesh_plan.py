r"""The kernel's view of a mesh record: tables, parameter layout and static state.

``mesh_plan(stiffness, pair, contact)`` turns one ``MeshStiffness`` record into what the kernels
read -- the geometric table over the pinion angle (``mesh_table``), for the extended contact
model the packed per-pair table (``pair_table``) and its layout -- once per record: the plan is
kept on the record object itself (like ``functools.cached_property``), so a dataset that reuses
one record for every operating point of a fault combination builds it once, and it lives and
dies with the record (no global table keyed by ``id()``). Everything that depends on the
operating point (speed, torque, damping, friction) goes into the parameter vector
(``_kernels.pack_params``), not into the plan.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._validate import require_finite_array, require_positive
from geardyn.dynamics import _kernels as K

__all__ = ["MeshPlan", "mesh_plan", "mesh_table", "static_state"]

_CACHE_ATTRIBUTE = "_geardyn_mesh_plans"  # on the record: {(pair, contact): MeshPlan}


@dataclass(frozen=True)
class MeshPlan:
    """One record as the kernels read it (independent of the operating point).

    Attributes
    ----------
    table : ndarray (8, n)
        ``mesh_table``: k, the friction factors A, B_p, B_g and their slopes.
    period : float
        The table's period [rad], ``revolutions * 2 pi``.
    kernel_table : ndarray (rows, 8)
        What the kernel reads: ``table`` transposed (angle-major), then for the extended model
        the per-pair curves and lookup (``pair_table``).
    layout : _kernels.ExtendedLayout or None
        Where the extended model's rows are (None: geometric); written into the parameter
        vector by ``_kernels.pack_params``.
    k_max, k_mean : float
        Largest and mean total stiffness [N/m] (the step and the mesh damping).
    curves : dict or None
        Where the per-pair gap curves are (``pair_table.with_errors`` writes gear errors
        there); None unless the plan was built ``per_pair``.
    """

    table: np.ndarray
    period: float
    kernel_table: np.ndarray
    layout: K.ExtendedLayout | None
    k_max: float
    k_mean: float
    curves: dict | None = None


def mesh_plan(stiffness: Any, pair: Any, contact: str, per_pair: bool = False,
              repeat: int = 1) -> MeshPlan:
    """The ``MeshPlan`` of a record for a pair and contact model, built once per record.

    ``per_pair`` (extended contact): one gap curve per pair, for gear errors; ``repeat``: the
    record tiled this many times (errors whose period is longer than the record's).
    """
    key = (pair, contact, per_pair, repeat)
    plans = getattr(stiffness, "__dict__", {}).get(_CACHE_ATTRIBUTE)
    if plans is not None and key in plans:
        return plans[key]
    table, period = mesh_table(stiffness, pair)
    if repeat > 1:
        table, period = np.tile(table, (1, repeat)), period * repeat
    kernel_table = np.ascontiguousarray(table.T)  # angle-major: one angle per cache line
    layout = curves = None
    if contact == "extended":
        from geardyn.dynamics.pair_table import pair_table

        kernel_table, layout, curves = pair_table(stiffness, pair, kernel_table,
                                                  per_pair=per_pair, repeat=repeat)
    plan = MeshPlan(table, period, kernel_table, layout, float(table[0].max()),
                    float(table[0].mean()), curves if per_pair else None)
    if hasattr(stiffness, "__dict__"):  # a record type without instance attributes: no cache
        if plans is None:
            plans = {}
            object.__setattr__(stiffness, _CACHE_ATTRIBUTE, plans)  # frozen records too
        plans[key] = plan
    return plan


def static_state(system: Any, mesh: MeshPlan, params: np.ndarray,
                 kernel_table: np.ndarray | None = None) -> np.ndarray:
    """Static deflection (6,) at pinion angle 0 (``simulate.static_deflection``).

    Geometric model: the linear solve of ``_static_state_geometric`` at the table's first
    column. Extended: that state refined on the kernel's own right-hand side
    (``pair_table.static_state_extended``).
    """
    q0 = _static_state_geometric(system, mesh.table[:4, 0])
    if mesh.layout is None:
        return q0
    from geardyn.dynamics.pair_table import static_state_extended

    table = mesh.kernel_table if kernel_table is None else kernel_table  # gear errors: its own
    return static_state_extended(system, params, table, q0)


def mesh_table(stiffness: Any, pair: Any) -> tuple[np.ndarray, float]:
    r"""Periodic table over the pinion angle for the kernel, from a ``MeshStiffness`` record.

    Parameters
    ----------
    stiffness : MeshStiffness or duck-typed equivalent
        Needs ``angle`` (n,) [rad] uniform from 0 (period excluded), ``total`` (n,) [N/m],
        ``pair_stiffness`` and ``pair_position`` (n_slots, n) [N/m, m from T1, NaN where empty]
        and ``revolutions``.
    pair : GearPair
        For the line of action length T1T2 and the pitch point position [m].

    Returns
    -------
    table : ndarray (8, n)
        Rows: k(phi) [N/m]; A = sum_i K_i lambda_i / k [-]; B_p = sum_i K_i lambda_i s_i / k [m];
        B_g = sum_i K_i lambda_i (T1T2 - s_i) / k [m]; then the four rows' slopes per column
        for the kernel's monotone cubic Hermite interpolation (``_kernels.monotone_slopes``).
    period : float
        The table's period, ``revolutions * 2 pi`` [rad].

    Notes
    -----
    Pair i carries the share K_i / k of the normal force F. Its friction force on the pinion is
    mu lambda_i F K_i / k along +x with lambda_i = sign(s_i - s_pitch): the pinion flank slides
    towards +x relative to the gear before the pitch point and the friction opposes it. Its
    moment arms are s_i (pinion, from T1) and T1T2 - s_i (gear, from T2). Summing over the pairs
    before interpolating makes the table independent of how the pairs are ordered in slots.

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.dynamics import mesh_table
    >>> system = geardyn.reference_system()
    >>> ms = geardyn.mesh_stiffness(system.pair, points_per_mesh=50)
    >>> table, period = mesh_table(ms, system.pair)
    >>> table.shape[0] > 0 and period > 0
    True
    """
    angle = require_finite_array("stiffness.angle", stiffness.angle, ndim=1)
    total = require_finite_array("stiffness.total", stiffness.total, ndim=1)
    revolutions = require_positive("stiffness.revolutions", stiffness.revolutions)
    n = angle.size
    period = 2.0 * math.pi * revolutions
    if n < 4 or total.shape != angle.shape:
        raise GearDesignError(f"stiffness.total must have the shape of stiffness.angle (n >= 4); "
                              f"got {total.shape} and {angle.shape}")
    step = period / n
    if abs(angle[0]) > 1e-9 * period or np.max(np.abs(np.diff(angle) - step)) > 1e-6 * step:
        raise GearDesignError("stiffness.angle must be uniform over [0, revolutions * 2 pi) with "
                              f"the endpoint excluded; got {angle[0]!r} .. {angle[-1]!r} (n = {n})")
    if total.min() < 0.0 or total.max() <= 0.0:
        raise GearDesignError(f"stiffness.total must be >= 0 and not all zero [N/m]; got min "
                              f"{total.min()!r}, max {total.max()!r}")
    k_pairs = np.atleast_2d(np.asarray(stiffness.pair_stiffness, dtype=float))
    s_pairs = np.atleast_2d(np.asarray(stiffness.pair_position, dtype=float))
    if k_pairs.shape != s_pairs.shape or k_pairs.shape[-1] != n:
        raise GearDesignError(f"stiffness.pair_stiffness and pair_position must be (n_slots, {n});"
                              f" got {k_pairs.shape} and {s_pairs.shape}")
    in_contact = np.isfinite(s_pairs) & (k_pairs > 0.0)
    gap = getattr(stiffness, "pair_gap", None)
    if gap is not None:  # a record with extension zones: the geometric model uses [A, E] only
        in_contact &= np.nan_to_num(np.asarray(gap, dtype=float), nan=1.0) == 0.0
    k_pairs = np.where(in_contact, k_pairs, 0.0)
    s_pairs = np.where(in_contact, s_pairs, 0.0)
    sign = np.sign(s_pairs - float(pair.pitch_point_position))
    length = float(pair.line_of_action_length)
    safe_total = np.where(total > 0.0, total, 1.0)
    share = k_pairs * sign / safe_total
    table = np.vstack([total, share.sum(axis=0), (share * s_pairs).sum(axis=0),
                       (share * (length - s_pairs)).sum(axis=0)])
    table[1:, total <= 0.0] = 0.0
    table = np.vstack([table, K.monotone_slopes(table)])
    return np.ascontiguousarray(table), period


def _static_state_geometric(system: Any, table_column: np.ndarray) -> np.ndarray:
    r"""Static deflection q (6,) for the mesh state ``(k, A, B_p, B_g)`` of one table column.

    Solves P M^-1 (f0 - K_b q - k h g^T q) = 0 with the rigid-mode constraint phi^T M q = 0
    (least squares on the 7 x 6 system), where g maps q to the compression y and h collects the
    normal-force and friction directions: the friction force mu k y A is linear in y, so the
    static problem is linear.
    """
    k, fa, fbp, fbg = table_column
    if k <= 0.0:
        raise GearDesignError("the mesh stiffness at pinion angle 0 is zero (no tooth in contact);"
                              " pass initial_state or a record that starts in contact")
    mu = system.friction_coefficient
    r_p, r_g = system.pinion_base_radius, system.gear_base_radius
    mass, _, _ = system.linear_matrices(k, 0.0)
    stiff = np.diag([system.bearing_stiffness[0][0], system.bearing_stiffness[0][1], 0.0,
                     system.bearing_stiffness[1][0], system.bearing_stiffness[1][1], 0.0])
    g = np.array([0.0, 1.0, r_p, 0.0, -1.0, -r_g])
    h = np.array([-mu * fa, 1.0, r_p + mu * fbp, mu * fa, -1.0, -(r_g + mu * fbg)])
    stiff = stiff + k * np.outer(h, g)
    f0 = np.array([0.0, 0.0, system.pinion_torque, 0.0, 0.0, -system.gear_torque])
    phi = np.array([0.0, 0.0, 1.0 / r_p, 0.0, 0.0, 1.0 / r_g])
    m_diag = np.diag(mass)
    modal = phi @ (m_diag * phi)
    project = np.eye(6) - np.outer(phi, m_diag * phi) / modal  # removes the rigid acceleration
    lhs = np.vstack([project @ (stiff / m_diag[:, None]), (m_diag * phi)[None, :] / modal])
    rhs = np.concatenate([project @ (f0 / m_diag), [0.0]])
    return np.linalg.lstsq(lhs, rhs, rcond=None)[0]
