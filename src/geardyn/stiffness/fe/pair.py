r"""Coupled load sharing of a spur pair from influence coefficients (the FE pair model).

The potential-energy TVMS sums independent tooth-pair stiffnesses. Here the teeth of one gear
share one elastic body: a load on one tooth deflects its loaded neighbours too. Each gear is
described by an *influence table* (``geardyn.stiffness.fe`` builds it from a plane FE model;
:mod:`~geardyn.stiffness.fe.pe_table` is the potential-energy stand-in):

- ``radii`` (n_r,) contact radii on the loaded flank [m];
- ``teeth`` (n_t,) tooth offsets relative to the table's tooth 0 (the faulted tooth when there
  is one) **in mesh order**: +1 is the next tooth to enter the mesh (the FE model orients the
  gear by ``driving``: the pinion's loaded flank faces tooth -1, the gear's tooth +1);
- ``compliance`` (n_t, n_r, n_t, n_r) [m/N]: ``[j, a, k, b]`` = displacement of tooth j along
  the line-of-action direction of contact radius ``radii[a]``, read on tooth j's centre line
  (no local indentation), under a unit normal load at ``radii[b]`` on tooth k.

At one mesh position with pairs 1..m (the slots of the record), pair i touching the pinion at
r_p,i and the gear at r_g,i, the mesh compliance matrix is

.. math:: C_{il} = C^{p}(t^p_i, r_{p,i};\ t^p_l, r_{p,l}) + C^{g}(t^g_i, r_{g,i};\ t^g_l,
          r_{g,l}) + \delta_{il} / k_{h,i},

Hertz once per pair on the diagonal. With a mesh compression (static transmission error along
the line of action) delta and no-load gaps e_i, the pair loads F_i solve the contact problem
without tension:

.. math:: \sum_i F_i = W,\quad F_i \ge 0,\quad g_i = e_i + (C F)_i - \delta \ge 0,\quad
          F_i g_i = 0,

unique for a symmetric positive definite C. On the path of contact (e = 0) the problem is
homogeneous in W: the mesh stiffness k_m = W / delta and the shares F_i / W do not depend on
the load, and **the per-pair stiffness is K_i = F_i / delta**, which for the pairs that carry
load is the row sum of the inverse compliance matrix of those pairs, sum_l (C^-1)_il. Then
sum_i K_i = k_m, and a dynamics that applies sum_i K_i y (the geometric kernel, or
sum_i K_i max(0, y - e_i) on the path of contact) reproduces the coupled static deflection
exactly. Without coupling K_i = 1 / C_ii, the potential-energy pair stiffness.

A pair outside the path of contact (corner contact in the extension zones, gap e > 0) gets the
**marginal stiffness**: the rise of k_m when its gap closes, k_m(with it, e = 0) - k_m(without),
at its own corner radii (before A the pinion flank at rho_Q against the gear's tip corner,
after E the pinion's tip corner against the gear flank at rho_P; geometry/contact.py). Without
coupling that is its own pair stiffness 1 / C_ii. The load-dependent problem with the exact
gaps is :func:`static_transmission_error`.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np
from scipy.interpolate import CubicSpline

from geardyn._errors import GearDesignError
from geardyn._validate import require_choice, require_in_range, require_positive
from geardyn.geometry.contact import _corner_geometry, gear_contact_radius, pinion_contact_radius
from geardyn.stiffness.potential_energy import ELASTICITY
from geardyn.stiffness.tvms import MeshStiffness, _hertz, checked_revolutions, extended_grid

__all__ = [
    "StaticTransmissionError",
    "coupled_mesh_stiffness",
    "interpolation_weights",
    "share_load",
    "static_transmission_error",
]

# relative tolerances of the contact conditions (no tension, no penetration)
_TOL = 1e-11


# --------------------------------------------------------------------------------------------
# contact solution without tension, batched over mesh positions
# --------------------------------------------------------------------------------------------
def share_load(compliance, gap, present, load):
    r"""Pair loads and mesh compression of the contact problem without tension, per position.

    Parameters
    ----------
    compliance : ndarray, shape (n, m, m)
        Symmetric positive definite mesh compliance matrices C [m/N] (entries of absent pairs
        are not read).
    gap : ndarray, shape (n, m)
        No-load gaps e >= 0 [m] (0 on the path of contact).
    present : ndarray of bool, shape (n, m)
        Pairs that can touch (a slot with a pair that exists and is not a missing tooth's).
    load : float or ndarray, shape (n,)
        Total load W > 0 along the line of action [N].

    Returns
    -------
    force : ndarray, shape (n, m)
        F_i >= 0 [N], 0 for absent pairs; sum F_i = W where any pair is present.
    compression : ndarray, shape (n,)
        delta [m]; inf where no pair is present.

    Notes
    -----
    Every subset S of the present pairs is tried as the set in contact, largest first, and
    the first that satisfies the contact conditions is taken (the solution is unique for an
    SPD matrix): [C_SS, -1; 1^T, 0] [F_S; delta] = [-e_S; W], F_S >= 0, and the pairs not in
    S keep a gap e_i + (C F)_i - delta >= 0. With m <= 4 pairs that is at most 15 batched
    solves of size <= 5. The matrices are scaled by their mean diagonal for conditioning.
    """
    c = np.asarray(compliance, dtype=float)
    n, m = c.shape[:2]
    e = np.asarray(gap, dtype=float)
    present = np.asarray(present, dtype=bool)
    w = np.broadcast_to(np.asarray(load, dtype=float), (n,))
    diag = np.einsum("nii->ni", c)
    scale = np.where(present, diag, 0.0).sum(axis=1) / np.maximum(present.sum(axis=1), 1)
    scale = np.where(scale > 0.0, scale, 1.0)
    cs = c / scale[:, None, None]
    es = np.where(present, e, 0.0) / scale[:, None]  # gaps in units of the load [N]
    force = np.zeros((n, m))
    compression = np.full(n, np.inf)
    done = ~present.any(axis=1)
    if not np.any(es):
        # no gaps (the path of contact): every present pair in contact unless one would pull,
        # F = W x / sum(x) with C x = 1 on the present pairs -- one batched solve for all
        eye = np.eye(m, dtype=bool)
        both = present[:, :, None] & present[:, None, :]
        a = np.where(both, np.nan_to_num(cs), np.where(eye, 1.0, 0.0))
        x = np.linalg.solve(a, present.astype(float)[..., None])[..., 0]
        total = x.sum(axis=1)
        ok = ~done & (np.where(present, x, 0.0) >= -_TOL * np.abs(total)[:, None]).all(axis=1)
        ok &= total > 0
        hit = np.flatnonzero(ok)
        force[hit] = np.where(present[hit], np.maximum(x[hit], 0.0), 0.0) * (w[hit] /
                                                                           total[hit])[:, None]
        compression[hit] = w[hit] / total[hit] * scale[hit]
        done[hit] = True
    for size in range(m, 0, -1):
        if done.all():
            break
        for subset in combinations(range(m), size):
            todo = ~done & present[:, list(subset)].all(axis=1)
            if not todo.any():
                continue
            idx = np.flatnonzero(todo)
            sub = list(subset)
            a = np.zeros((idx.size, size + 1, size + 1))
            a[:, :size, :size] = cs[np.ix_(idx, sub, sub)]
            a[:, :size, size] = -1.0
            a[:, size, :size] = 1.0
            rhs = np.zeros((idx.size, size + 1))
            rhs[:, :size] = -es[np.ix_(idx, sub)]
            rhs[:, size] = w[idx]
            x = np.linalg.solve(a, rhs[..., None])[..., 0]
            f_s, d_s = x[:, :size], x[:, size]
            ok = (f_s >= -_TOL * w[idx, None]).all(axis=1)
            others = [i for i in range(m) if i not in subset]
            if others:
                # gap of the pairs left out, in load units: e + C F - delta >= 0
                g = es[np.ix_(idx, others)] + np.einsum(
                    "nos,ns->no", cs[np.ix_(idx, others, sub)], f_s) - d_s[:, None]
                off = ~present[np.ix_(idx, others)]
                ok &= ((g >= -_TOL * np.abs(d_s)[:, None]) | off).all(axis=1)
            hit = idx[ok]
            force[np.ix_(hit, sub)] = np.maximum(f_s[ok], 0.0)
            compression[hit] = d_s[ok] * scale[hit]
            done[hit] = True
    if not done.all():  # cannot happen for an SPD matrix: say so rather than return garbage
        raise GearDesignError(f"internal: no contact solution at {int((~done).sum())} mesh "
                              f"positions (compliance matrix not positive definite?)")
    return force, compression


# --------------------------------------------------------------------------------------------
# influence tables at the contact radii
# --------------------------------------------------------------------------------------------
def interpolation_weights(radii, query):
    """Weights W (n_q, n_r) with f(query) = W f(radii) for the not-a-knot cubic spline.

    Exact at the table's radii (W = identity rows there); the query must lie within the table's
    range (to 1e-9 relative: the ends of the active flank are computed two ways).
    """
    radii = np.asarray(radii, dtype=float)
    q = np.asarray(query, dtype=float)
    low, high = radii[0], radii[-1]
    slack = 1e-9 * high
    if q.size and (q.min() < low - slack or q.max() > high + slack):
        raise GearDesignError(
            f"influence table radii must cover the contact radii: table [{low:.6g}, "
            f"{high:.6g}] m, needed [{q.min():.6g}, {q.max():.6g}] m")
    q = np.clip(q, low, high)
    if radii.size < 4:
        raise GearDesignError(f"influence table needs at least 4 radii for cubic "
                              f"interpolation; got {radii.size}")
    weights = CubicSpline(radii, np.eye(radii.size), axis=0)(q)
    # a query on a node: the exact row (the spline reproduces it to rounding; make it exact)
    node = np.searchsorted(radii, q)
    node = np.clip(node, 0, radii.size - 1)
    exact = radii[node] == q
    weights[exact] = np.eye(radii.size)[node[exact]]
    return weights


def _table_offset_index(table):
    teeth = np.asarray(table.teeth, dtype=int)
    return {int(t): i for i, t in enumerate(teeth)}


def _pair_vectors(table, weights, points, keys):
    """For each key (row offset d_a, slot difference a - b) of the table: the compliance
    between position j (row) and position j + (a - b) points (column) for all j, (n_pos,).

    Slot a holds pair k_a = oldest + a at position j_a = i - k_a points; slot b at j_b =
    j_a + (a - b) points, its tooth (a - b) before in mesh order, i.e. table offset
    d_b = d_a - (a - b). ``weights`` (n_pos, n_r) interpolates in radius; when every
    position is on a table radius the entries are gathered instead (exact, no arithmetic).
    """
    index = _table_offset_index(table)
    comp = np.asarray(table.compliance, dtype=float)
    n_pos = weights.shape[0]
    nodes = None
    if np.all(np.count_nonzero(weights, axis=1) == 1):
        nodes = np.argmax(weights != 0, axis=1)
    out = {}
    for d_a, diff in keys:
        ia, ib = index.get(d_a), index.get(d_a - diff)
        if ia is None or ib is None:
            continue
        shift = diff * points
        vec = np.full(n_pos, np.nan)
        lo, hi = max(0, -shift), min(n_pos, n_pos - shift)
        if hi > lo:
            block = comp[ia, :, ib, :]
            if nodes is not None:
                vec[lo:hi] = block[nodes[lo:hi], nodes[lo + shift: hi + shift]]
            else:
                left = weights[lo:hi] @ block
                vec[lo:hi] = (left * weights[lo + shift: hi + shift]).sum(axis=1)
        out[(d_a, diff)] = vec
    return out


def _side_compliance(table_for, side, gear, radii, groups, grid, points, occupied):
    """Coupled compliance (n, m, m) of one gear's teeth in the slots, symmetrised.

    ``groups``: {tooth: faults} of this gear; the faulted tooth's table serves every entry
    whose two teeth both lie within its offsets (preferring an entry's own faulted tooth, then
    the nearest), the healthy table the others (its offsets relative to the column's tooth).
    Entries beyond every table's offsets (teeth further apart than the table) are 0.
    """
    z = gear.teeth
    j = np.where(occupied, grid.position_index, 0).T  # (n, m)
    k = grid.pair_index.T  # (n, m)
    n, m = j.shape
    tooth = k % z
    diff = np.arange(m)[:, None] - np.arange(m)[None, :]  # a - b
    result = np.zeros((n, m, m))
    healthy = table_for(side, gear, radii, ())
    weights = interpolation_weights(healthy.radii, radii)
    vec = _pair_vectors(healthy, weights, points, [(dd, dd) for dd in range(-(m - 1), m)])
    ja = np.broadcast_to(j[:, :, None], (n, m, m))
    for dd in range(-(m - 1), m):
        # healthy: the column's tooth at offset 0, the row's at a - b
        key = (dd, dd)
        if key not in vec:
            continue
        sel = diff == dd
        result[:, sel] = vec[key][ja[:, sel]]
    if groups:
        best = np.zeros((n, m, m))
        for f_tooth, group in groups.items():
            table = table_for(side, gear, radii, group)
            w_f = weights if np.array_equal(table.radii, healthy.radii) else \
                interpolation_weights(table.radii, radii)
            offsets = np.asarray(table.teeth, dtype=int)
            vec_f = _pair_vectors(table, w_f, points, [(int(d_a), dd) for d_a in offsets
                                                       for dd in range(-(m - 1), m)])
            # offset of each slot's tooth from the faulted one, wrapped to (-z/2, z/2]
            rel = (tooth - f_tooth + z // 2) % z - z // 2
            d = rel  # table offset of the slot's tooth
            inside = (d >= offsets.min()) & (d <= offsets.max())
            da = np.broadcast_to(d[:, :, None], (n, m, m))
            both = inside[:, :, None] & inside[:, None, :]
            own = (rel[:, :, None] == 0) | (rel[:, None, :] == 0)
            near = np.minimum(np.abs(rel)[:, :, None], np.abs(rel)[:, None, :])
            score = np.where(both, 2.0 + own - near / z, 0.0)
            take = score > best
            for dd in range(-(m - 1), m):
                for d_a in offsets:
                    key = (int(d_a), dd)
                    if key not in vec_f:
                        continue
                    sel = take & (diff == dd)[None] & (da == d_a)
                    if sel.any():
                        result[sel] = vec_f[key][ja[sel]]
            best = np.where(take, score, best)
    result = np.where(occupied.T[:, :, None] & occupied.T[:, None, :], result, 0.0)
    return 0.5 * (result + np.swapaxes(result, 1, 2))


def _load_radii(pair, s, on_path):
    """Contact radii on the pinion and the gear for positions s: the roll-angle radii on the
    path of contact; in the extension zones the corner contact's (the flank radius rho about
    the flank's centre, the corner at the tip radius)."""
    r_p, r_g = pinion_contact_radius(pair, s), gear_contact_radius(pair, s)
    off = ~on_path
    if off.any():
        _, rho_q, _, rho_p = _corner_geometry(pair, s[off])
        before = s[off] < pair.contact_start_position
        r_p[off] = np.where(before, rho_q, pair.pinion.tip_radius)
        r_g[off] = np.where(before, pair.gear.tip_radius, rho_p)
    return r_p, r_g


@dataclass(frozen=True)
class _Assembled:
    grid: object
    positions: np.ndarray
    on_path: np.ndarray       # (n_pos,)
    compliance: np.ndarray    # (n, m, m) [m/N], Hertz included
    occupied: np.ndarray      # (m, n)
    missing: np.ndarray       # (m, n)
    teeth: dict
    extension: tuple


def _assemble(pair, table_for, revolutions, points_per_mesh, faults, extension_gap):
    from geardyn import faults as fault_models

    fault_models.check_faults(pair, faults)
    grid, extension = extended_grid(pair, revolutions, points_per_mesh, extension_gap)
    s_all = grid.positions
    n_pos = s_all.size
    index = np.arange(n_pos)
    on_path = (index >= extension[0]) & (index < n_pos - extension[1])
    r_p, r_g = _load_radii(pair, s_all, on_path)
    radii = {"pinion": r_p, "gear": r_g}
    occupied = grid.position_index >= 0
    j = np.where(occupied, grid.position_index, 0)
    k = grid.pair_index
    gears = {"pinion": pair.pinion, "gear": pair.gear}
    teeth = {side: np.where(occupied, k % g.teeth, -1) for side, g in gears.items()}
    groups = {"pinion": {}, "gear": {}}
    missing = np.zeros(occupied.shape, dtype=bool)
    width = np.full(occupied.shape, float(min(pair.pinion.face_width, pair.gear.face_width)))
    for (side, tooth), group in fault_models.faults_by_tooth(faults).items():
        hit = occupied & (teeth[side] == tooth)
        groups[side][tooth] = group  # a missing tooth too: the FE body lacks it
        if any(isinstance(f, fault_models.MissingTooth) for f in group):
            missing |= hit
            continue
        tooth_w = np.asarray(fault_models.contact_width(gears[side], group, radii[side]), float)
        # the narrower flank's contact width, as in the PE model
        width[hit] = np.minimum(width[hit], tooth_w[j[hit]])
    points = int(points_per_mesh)
    comp = sum(_side_compliance(table_for, side, gears[side], radii[side], groups[side], grid,
                                points, occupied) for side in gears)
    hertz = 1.0 / _hertz(pair, width)  # (m, n)
    comp = comp + np.einsum("ij,ni->nij", np.eye(comp.shape[1]), np.where(occupied, hertz, 0).T)
    return _Assembled(grid, s_all, on_path, comp, occupied, missing, teeth, extension)


def coupled_mesh_stiffness(pair, table_for, revolutions: int | None = None,
                           points_per_mesh: int = 200, faults=(), elasticity: str = "plane_strain",
                           extension_gap: float = 0.0, model: str = "fe") -> MeshStiffness:
    r"""Mesh stiffness of a spur pair by coupled load sharing (see the module notes).

    Parameters
    ----------
    pair : GearPair
    table_for : callable
        ``table_for(side, gear, radii, faults) -> table``: the influence table of ``gear``
        (``side`` "pinion" or "gear") with ``faults`` on its tooth 0 (() = healthy), covering
        the contact ``radii`` [m] it is asked for (it may use its own radius grid).
    revolutions, points_per_mesh, faults, elasticity, extension_gap
        As :func:`geardyn.mesh_stiffness`. ``elasticity`` is the tables' (only recorded here).
    model : str
        Recorded on the result.

    Returns
    -------
    MeshStiffness
        The same record as the PE model's: ``total`` = k_m on the path of contact (load
        independent), ``pair_stiffness`` = K_i = F_i / delta there, the marginal stiffness in
        the extension zones, 0 for a missing tooth's pairs.
    """
    require_choice("elasticity", elasticity, ELASTICITY)
    extension_gap = require_in_range("extension_gap", extension_gap, 0.0, 1e-3)
    faults = tuple(faults)
    revolutions = checked_revolutions(pair, faults, revolutions)  # the faults' period by default
    asm = _assemble(pair, table_for, revolutions, points_per_mesh, faults, extension_gap)
    grid, occupied = asm.grid, asm.occupied
    j = np.where(occupied, grid.position_index, 0)
    on_path = occupied & asm.on_path[j]
    active = (on_path & ~asm.missing).T  # (n, m)
    n, m = active.shape
    zero = np.zeros((n, m))
    force, delta = share_load(asm.compliance, zero, active, 1.0)
    total = np.where(np.isfinite(delta), 1.0 / delta, 0.0)
    stiffness = (force * total[:, None]).T  # K_i = F_i / delta with W = 1
    # extension slots: the rise of k_m when the pair's gap closes
    extra = occupied & ~asm.on_path[j] & ~asm.missing
    for slot in np.flatnonzero(extra.any(axis=1)):
        cols = extra[slot]
        with_it = active[cols].copy()
        with_it[:, slot] = True
        _, d_with = share_load(asm.compliance[cols], zero[cols], with_it, 1.0)
        stiffness[slot, cols] = 1.0 / d_with - total[cols]
    stiffness = np.where(occupied & ~asm.missing, stiffness, 0.0)
    s_all = asm.positions
    from geardyn.geometry.contact import no_load_gap

    gap_at = np.zeros(s_all.size)
    gap_at[~asm.on_path] = no_load_gap(pair, s_all[~asm.on_path])
    loaded = np.where(on_path, stiffness, 0.0)
    return MeshStiffness(
        pair=pair, faults=faults, revolutions=int(revolutions), root="trochoid",
        angle=grid.angle, total=total, pair_stiffness=stiffness,
        pair_position=np.where(occupied, s_all[j], np.nan), pinion_tooth=asm.teeth["pinion"],
        gear_tooth=asm.teeth["gear"], pairs_in_contact=(loaded > 0).sum(axis=0),
        elasticity=elasticity, pair_gap=np.where(occupied, gap_at[j], np.nan),
        extension_gap=float(extension_gap), model=model,
    )


# --------------------------------------------------------------------------------------------
# the loaded problem with the exact corner gaps
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class StaticTransmissionError:
    """Loaded static contact over pinion rotation (corner contact included).

    Attributes
    ----------
    angle : ndarray (n,)
        Pinion rotation [rad].
    load : float
        Mesh force W along the line of action [N].
    transmission_error : ndarray (n,)
        Mesh compression delta [m] (static transmission error along the line of action).
    stiffness : ndarray (n,)
        Secant mesh stiffness W / delta [N/m].
    pair_load : ndarray (n_slots, n)
        F of each slot's pair [N].
    pair_position, pair_gap : ndarray (n_slots, n)
        As in :class:`~geardyn.stiffness.tvms.MeshStiffness`.
    model : str
    """

    angle: np.ndarray
    load: float
    transmission_error: np.ndarray
    stiffness: np.ndarray
    pair_load: np.ndarray
    pair_position: np.ndarray
    pair_gap: np.ndarray
    model: str


def static_transmission_error(pair, table_for, load: float, revolutions: int | None = None,
                              points_per_mesh: int = 200, faults=(),
                              extension_gap: float = 200e-6,
                              model: str = "fe") -> StaticTransmissionError:
    r"""Static transmission error under a mesh force W, with the corner contacts.

    The pairs on the path of contact and those in the extension zones whose no-load gap is at
    most ``extension_gap`` [m] share W without tension (:func:`share_load` with the exact gaps
    e(s) of ``geometry.contact.no_load_gap``); the mesh compression delta and W / delta follow.
    """
    load = require_positive("load", load)
    extension_gap = require_in_range("extension_gap", extension_gap, 0.0, 1e-3)
    faults = tuple(faults)
    revolutions = checked_revolutions(pair, faults, revolutions)  # the faults' period by default
    asm = _assemble(pair, table_for, revolutions, points_per_mesh, faults, extension_gap)
    from geardyn.geometry.contact import no_load_gap

    occupied = asm.occupied
    j = np.where(occupied, asm.grid.position_index, 0)
    gap_at = np.where(asm.on_path, 0.0, no_load_gap(pair, asm.positions))
    gap = np.where(occupied, gap_at[j], np.nan)
    present = (occupied & ~asm.missing).T
    force, delta = share_load(asm.compliance, np.nan_to_num(gap.T, nan=0.0), present, load)
    return StaticTransmissionError(
        angle=asm.grid.angle, load=load, transmission_error=delta,
        stiffness=np.where(np.isfinite(delta), load / delta, 0.0), pair_load=force.T,
        pair_position=np.where(occupied, asm.positions[j], np.nan), pair_gap=gap, model=model)
