r"""Per-pair contact curves for the extended-contact kernel (``GearSystem.contact="extended"``).

The geometric model reads one table of the total stiffness k_m(phi). With corner contact each
pair has its own gap e_i, so the force sum_i K_i max(0, y - e_i) needs each pair's K and e
separately, continuous along that pair's life (which the slots of a ``MeshStiffness`` are
not: slot 0 changes pair whenever one leaves). This module rebuilds, from a record's slots,
one curve per distinct pair over a local grid in the contact position s:

- on the path of contact [A, E], K_i(s) from the record (faults included, a missing tooth's
  pairs 0) and e = 0;
- before A and after E, out to where e reaches ``gap_limit``, the pair's own end stiffness
  K_i(A) or K_i(E) (the approximation documented in ``geardyn.stiffness.tvms``) and the corner
  gap e(s) of ``geardyn.geometry.contact.no_load_gap``;
- one padding node at each end (K = 0, e = 1 m) so that the kernel never reads past a curve.

Pair k of the record (pinion tooth k mod z_p, gear tooth k mod z_g) sits at
s_k = s_A + r_bp (phi - 2 pi k / z_p); on the record's uniform grid with ``points`` steps per
mesh period that is local node ``i - k points + offset`` at angle index i, so all pairs share
the interpolation weights of one angle. Healthy pairs share one curve; only pairs with a
faulted tooth get their own.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn.dynamics import _kernels as K
from geardyn.geometry.contact import DEFAULT_GAP_LIMIT, extension_limits, no_load_gap

__all__ = ["pair_table", "with_errors"]

EMPTY_GAP = 1.0  # [m] gap of the padding nodes: no compression ever reaches it


def pair_table(stiffness: Any, pair: Any, geometric_table: np.ndarray,
               gap_limit: float = DEFAULT_GAP_LIMIT, per_pair: bool = False,
               repeat: int = 1) -> tuple[np.ndarray, K.ExtendedLayout, dict]:
    """The packed kernel table of the extended contact model and where its parts are.

    Parameters
    ----------
    stiffness : MeshStiffness or duck-typed equivalent
        ``angle`` (n,), ``pair_stiffness``, ``pair_position`` (n_slots, n) following the
        roll-angle relation on a uniform grid with a whole number of steps per mesh period;
        ``pair_gap`` (optional): slots with a gap > 0 (extension zones) are ignored, the
        extension is rebuilt here from the geometry.
    pair : GearPair
    geometric_table : ndarray (n, 8)
        The kernel's geometric table (``mesh_plan.mesh_table`` transposed), kept first in the
        packed table for the back flank.
    gap_limit : float
        Largest gap of the extension zones [m].
    per_pair : bool
        One curve per pair, in pair order (gear errors raise each pair's gap curve by its own
        delta_k(theta): ``with_errors``), instead of one per distinct curve.
    repeat : int
        The record is repeated this many times (its pairs' curves tiled): the period of the
        errors may be longer than the record's (a gear runout on a pinion-only record);
        ``geometric_table`` must already span the repeated record.

    Returns
    -------
    table : ndarray (rows, 8)
        Geometric rows, one map row per pair (column 0: first row of its curve), curve rows,
        lookup rows.
    layout : _kernels.ExtendedLayout
        Offsets, sizes and pair kinematics, by name; ``_kernels.pack_params`` puts them where
        the kernel reads them (this module does not know the parameter vector's layout).
    curves : dict
        Where the gap curves are, for ``with_errors``.

    Notes
    -----
    Not cached here: ``mesh_plan.mesh_plan`` keeps the result on the record.
    """
    angle = np.asarray(stiffness.angle, dtype=float)
    n = angle.size
    z_p = pair.pinion.teeth
    n_pairs = z_p * int(stiffness.revolutions)
    if n % n_pairs:
        raise GearDesignError(
            f"contact='extended' needs a record with a whole number of angle steps per mesh "
            f"period; got {n} angles over {n_pairs} mesh periods (use contact='geometric')")
    points = n // n_pairs
    r_bp = float(pair.pinion.base_radius)
    step = r_bp * 2.0 * math.pi * int(stiffness.revolutions) / n  # [m] along the line
    start = float(pair.contact_start_position)
    k_slots = np.atleast_2d(np.asarray(stiffness.pair_stiffness, dtype=float))
    s_slots = np.atleast_2d(np.asarray(stiffness.pair_position, dtype=float))
    on_path = np.isfinite(s_slots)
    gap = getattr(stiffness, "pair_gap", None)
    if gap is not None:
        on_path &= np.nan_to_num(np.asarray(gap, dtype=float), nan=1.0) == 0.0
    slot, column = np.nonzero(on_path)
    s = s_slots[slot, column]
    node = np.rint((s - start) / step).astype(np.int64)
    lag = column - node
    if (s.size == 0 or np.max(np.abs(s - (start + node * step))) > 1e-6 * step
            or np.any(lag % points) or node.min() < 0):
        raise GearDesignError(
            "contact='extended' needs pair positions that follow the roll-angle relation "
            "s_k = s_A + r_bp (theta - 2 pi k / z_p) (a geardyn.mesh_stiffness record); this "
            "record's do not (use contact='geometric')")
    k = (lag // points) % n_pairs
    last = int(node.max())
    on_line = np.zeros((n_pairs, last + 1))
    seen = np.zeros((n_pairs, last + 1), dtype=bool)
    on_line[k, node] = k_slots[slot, column]
    seen[k, node] = True
    if not seen.any(axis=1).all():
        raise GearDesignError("contact='extended' needs every pair of the record in contact "
                              "somewhere on the line of action; some never are")
    # a pair that a record's rounding ends one node early (or starts late) keeps its own end
    # value there, as in the extension zones: fill each row from its nearest seen node
    nodes = np.arange(last + 1)
    first_seen = np.where(seen, nodes, last + 1).min(axis=1)
    last_seen = np.where(seen, nodes, -1).max(axis=1)
    fill_from = np.where(seen, nodes, np.maximum.accumulate(np.where(seen, nodes, 0), axis=1))
    fill_from = np.clip(fill_from, first_seen[:, None], last_seen[:, None])
    on_line = np.take_along_axis(on_line, fill_from, axis=1)

    before, after = _extension_limits(pair, gap_limit)
    n_before = max(int(math.floor((start - before) / step)), 0)
    n_after = max(int(math.floor((after - (start + last * step)) / step)), 0)
    local = np.arange(-n_before, last + n_after + 1)
    e = no_load_gap(pair, start + local * step)
    e[n_before: n_before + last + 1] = 0.0
    if not np.all(np.isfinite(e)):
        raise GearDesignError("internal: extension positions outside the corner geometry")
    curves = on_line[:, np.clip(local, 0, last)]
    if repeat > 1:  # pair k of the longer period is pair k mod n_pairs of the record
        curves = np.tile(curves, (repeat, 1))
        n, n_pairs = n * repeat, n_pairs * repeat
    # padding nodes: no pair there
    curves = np.pad(curves, ((0, 0), (1, 1)))
    e = np.pad(e, 1, constant_values=EMPTY_GAP)
    n_loc = e.size
    if per_pair:  # every pair gets its own gap curve (the errors): no search for duplicates
        unique, curve_of_pair = curves, np.arange(n_pairs)
    else:
        unique, curve_of_pair = np.unique(curves, axis=0, return_inverse=True)
    curve_of_pair = np.asarray(curve_of_pair).ravel()
    e_rows = np.broadcast_to(e, unique.shape)
    slopes_k = K.monotone_slopes(unique)
    slopes_e = K.monotone_slopes(e_rows)
    # row j of a curve: node j and node j + 1 side by side (one cache line per pair)
    node_values = np.stack([unique, e_rows, slopes_k, slopes_e], axis=-1)  # (c, n_loc, 4)
    rows = np.concatenate([node_values[:, :-1], node_values[:, 1:]], axis=-1)
    rows = rows.reshape(-1, 8)
    n_geom = geometric_table.shape[0]
    map_rows = np.zeros((n_pairs, 8))
    map_rows[:, 0] = n_geom + n_pairs + curve_of_pair * (n_loc - 1)
    lookup = _pair_lookup(n, n_before + 1, points, n_pairs, n_loc, map_rows[:, 0],
                          unique[curve_of_pair])
    table = np.ascontiguousarray(np.vstack([geometric_table, map_rows, rows, lookup]))
    layout = K.ExtendedLayout(
        map_row=n_geom, n_pairs=n_pairs, points=points, n_local=n_loc,
        s_first=start - (n_before + 1) * step, s_step=step, offset=n_before + 1,
        line_of_action=float(pair.line_of_action_length),
        pitch=float(pair.pitch_point_position), n_angle=n, n_geometric=n_geom,
        lookup_row=n_geom + n_pairs + rows.shape[0], lookup_rows=lookup.shape[0] // (n + 1))
    curve_layout = {"n_pairs": n_pairs, "n_loc": n_loc, "start": n_geom + n_pairs,
                    "offset": n_before + 1, "points": points, "gap": e,
                    "step_angle": 2.0 * math.pi * int(stiffness.revolutions) * repeat / n}
    return table, layout, curve_layout


def with_errors(table: np.ndarray, curves: dict, errors: Any, pair: Any) -> np.ndarray:
    """A copy of a per-pair table (``pair_table(per_pair=True)``) with each pair's gap raised
    by its no-load transmission error delta_k(theta) (``GearErrors.transmission_error``).

    Cheap next to the table itself: a calibration changes the errors at every run and reuses
    the record's table.
    """
    n_pairs, n_loc, start = curves["n_pairs"], curves["n_loc"], curves["start"]
    # node c of pair k lies at angle index c - offset + k points (kernel: v = u + offset)
    u = (np.arange(n_loc)[None, :] - curves["offset"]
         + curves["points"] * np.arange(n_pairs)[:, None])
    delta = errors.transmission_error(pair, u * curves["step_angle"],
                                      np.arange(n_pairs)[:, None])
    e = curves["gap"][None, :]
    e_rows = np.where(e >= EMPTY_GAP, EMPTY_GAP, e + delta)
    slopes = K.monotone_slopes(e_rows)
    out = table.copy()
    block = out[start: start + n_pairs * (n_loc - 1)].reshape(n_pairs, n_loc - 1, 8)
    block[:, :, 1], block[:, :, 3] = e_rows[:, :-1], slopes[:, :-1]
    block[:, :, 5], block[:, :, 7] = e_rows[:, 1:], slopes[:, 1:]
    return out


def _pair_lookup(n, offset, points, n_pairs, n_loc, curve_start, curves):
    """Per local node j0 of pair 0 (offset .. n + offset): the pairs that can carry load there.

    Pair k sits at local node j0 - k points of its curve; it covers j0 when that node and the
    next exist (0 <= j0 - k points <= n_loc - 2). Pairs with K = 0 at both nodes (a missing
    tooth's, the padding) are left out: their monotone cubic is 0 between them. Rows of 8:
    (count, curve row, local node, ...), padded with zeros to whole rows per node.
    """
    j0 = np.arange(offset, n + offset + 1)[:, None]
    k_lo = -((n_loc - 2 - j0) // points)
    k = k_lo + np.arange(int((j0 // points - k_lo).max()) + 1)  # (n + 1, most pairs)
    jj = j0 - k * points
    valid = k <= j0 // points
    jj_safe = np.where(valid, jj, 0)
    loaded = valid & ((curves[k % n_pairs, jj_safe] > 0.0)
                      | (curves[k % n_pairs, jj_safe + 1] > 0.0))
    at = np.take_along_axis
    order = np.argsort(~loaded, axis=1, kind="stable")  # the loaded pairs first, in k order
    loaded, k, jj = (at(x, order, 1) for x in (loaded, k, jj))
    entries = np.zeros((j0.shape[0], 1 + 2 * k.shape[1]))
    entries[:, 0] = loaded.sum(axis=1)
    entries[:, 1::2] = np.where(loaded, curve_start[k % n_pairs] + jj, 0.0)
    entries[:, 2::2] = np.where(loaded, jj, 0.0)
    width = 8 * math.ceil(entries.shape[1] / 8)
    lookup = np.pad(entries, ((0, 0), (0, width - entries.shape[1])))
    return lookup.reshape(-1, 8)


@lru_cache(maxsize=32)
def _extension_limits(pair: Any, gap_limit: float) -> tuple[float, float]:
    """``extension_limits`` (root finding on the corner gap, a few ms) once per gear pair: a
    dataset reuses one pair for every operating point."""
    return extension_limits(pair, gap_limit)


STATIC_ITERATIONS = 20  # Newton steps at most (two or three suffice: piecewise-linear residual)


def static_state_extended(system: Any, params: np.ndarray, table: np.ndarray,
                          q_start: np.ndarray) -> np.ndarray:
    """Static deflection (6,) at t = 0 of the extended model, from a nearby start.

    The mesh force sum_i K_i max(0, y - e_i) is piecewise linear in q, so the geometric static
    state (``mesh_plan._static_state_geometric``) is refined by Newton's method on the kernel's
    own right-hand side at rest: the six generalised forces M a (torques over the base radii, in
    N) and the rigid-mode constraint phi^T M q = 0 (scaled by k_m / m_e to newtons), solved in
    the least-squares sense. Between the kinks of the pairs' contact the residual is linear, so
    a forward-difference Jacobian is exact there and the iteration ends in two or three steps,
    once the loaded pairs are the same from one step to the next.
    """
    mass = np.array([system.pinion_mass, system.pinion_mass, system.pinion_inertia,
                     system.gear_mass, system.gear_mass, system.gear_inertia])
    r_p, r_g = system.pinion_base_radius, system.gear_base_radius
    scale = mass / np.array([1.0, 1.0, r_p, 1.0, 1.0, r_g])
    phi = np.array([0.0, 0.0, 1.0 / r_p, 0.0, 0.0, 1.0 / r_g])
    k_ref = float(table[: int(params[K.P_N_GEOM]), K.TAB_K].max())
    weight = k_ref / system.equivalent_mass
    a = np.empty(6)
    rest = np.zeros(6)
    n_rows = table.shape[0]
    out = np.empty(7)

    def residual(q):
        K.rhs(0.0, q, rest, params, table, n_rows, a)
        out[:6] = a * scale
        out[6] = weight * (phi @ (mass * q))
        return out.copy()

    q = np.array(q_start, dtype=float)
    delta = 1e-6 * (np.abs(q) + 1e-9)  # forward-difference steps, well inside a linear piece
    r = residual(q)
    jacobian = np.empty((7, 6))
    for _ in range(STATIC_ITERATIONS):
        for j in range(6):
            shifted = q.copy()
            shifted[j] += delta[j]
            jacobian[:, j] = (residual(shifted) - r) / delta[j]
        step = np.linalg.lstsq(jacobian, -r, rcond=None)[0]
        trial = q + step
        r_trial = residual(trial)
        if not np.linalg.norm(r_trial) < np.linalg.norm(r):
            break  # at the solution to round-off (or a kink the step crossed: the best kept)
        q, r = trial, r_trial
        if np.all(np.abs(step) <= 1e-15 * (np.abs(q) + 1e-30)):
            break
    return q
