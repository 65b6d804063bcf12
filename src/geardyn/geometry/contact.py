"""Mesh kinematics: where each tooth pair touches along the line of action.

Convention (``docs/architecture.md``): at pinion angle theta = 0, pinion tooth 0 enters contact
with gear tooth 0 at the start of the line of action. The k-th pair to enter (pinion tooth
k mod z_p, gear tooth k mod z_g) touches at the roll-angle position

    s_k(theta) = s_start + r_bp (theta - 2 pi k / z_p)

from T1 (the pinion's tangency point), while s_start <= s_k <= s_end. The contact point is on
the pinion's involute at radius sqrt(r_bp^2 + s^2) and on the gear's at
sqrt(r_bg^2 + (T1T2 - s)^2): exact for involute teeth at any centre distance (the working
pressure angle enters through T1T2 and the contact limits), unlike a linear sweep of the
pressure angle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geardyn._validate import require_finite_array, require_int

__all__ = [
    "DEFAULT_GAP_LIMIT",
    "MeshGrid",
    "contact_positions",
    "extension_limits",
    "gear_contact_radius",
    "mesh_grid",
    "no_load_gap",
    "pinion_contact_radius",
]


def pinion_contact_radius(pair, position):
    """Radius of the contact point on the pinion [m] for positions s from T1 [m]."""
    s = np.asarray(position, dtype=float)
    return np.hypot(pair.pinion.base_radius, s)


def gear_contact_radius(pair, position):
    """Radius of the contact point on the gear [m] for positions s from T1 [m]."""
    s = np.asarray(position, dtype=float)
    return np.hypot(pair.gear.base_radius, pair.line_of_action_length - s)


def _limits(pair):
    start, end = float(pair.contact_start_position), float(pair.contact_end_position)
    return start, end, float(pair.pinion.base_radius), 2.0 * math.pi / pair.pinion.teeth


def contact_positions(pair, pinion_angle):
    r"""Contact positions of the tooth pairs in contact at arbitrary pinion angles.

    Parameters
    ----------
    pair : GearPair
    pinion_angle : array_like, shape (n,)
        Pinion rotation theta [rad] (any real values).

    Returns
    -------
    position : ndarray, shape (n_slots, n)
        s [m] from T1; slot 0 is the pair nearest the end of the line of action; NaN where
        the slot is empty.
    pair_index : ndarray of int, shape (n_slots, n)
        k, the order of entry of the pair (pinion tooth k mod z_p, gear tooth k mod z_g);
        meaningless where ``position`` is NaN.

    Notes
    -----
    .. math:: s_k(\theta) = s_\mathrm{start} + r_{bp}\,(\theta - 2\pi k / z_p)
    """
    theta = require_finite_array("pinion_angle", pinion_angle, ndim=1)
    start, end, r_bp, period = _limits(pair)
    window = (end - start) / r_bp  # angle a pair stays in contact [rad]
    n_slots = int(math.floor(window / period)) + 1
    oldest = np.ceil((theta - window) / period - 1e-12).astype(int)
    k = oldest[None, :] + np.arange(n_slots)[:, None]
    s = start + r_bp * (theta[None, :] - k * period)
    inside = (s >= start - 1e-12 * end) & (s <= end * (1 + 1e-12))
    return np.where(inside, s, np.nan), k


@dataclass(frozen=True)
class MeshGrid:
    """Contact kinematics on a uniform pinion-angle grid, in integer steps.

    With theta_i = i dtheta and dtheta = (2 pi / z_p) / points_per_mesh, pair k touches at the
    j-th of a fixed set of positions, j = i - k points_per_mesh: every pair meets the same
    positions, so a healthy pair stiffness is computed once per position and reused.

    Attributes
    ----------
    angle : ndarray, shape (n,)
        theta_i [rad], from 0, endpoint (revolutions 2 pi) excluded.
    positions : ndarray, shape (n_positions,)
        The positions s_j = s_start + j r_bp dtheta on the line of action [m].
    position_index : ndarray of int, shape (n_slots, n)
        j of the pair in each slot (-1 where empty); slot 0 nearest the end of the line.
    pair_index : ndarray of int, shape (n_slots, n)
        k of the pair in each slot (only meaningful where ``position_index >= 0``).
    """

    angle: np.ndarray
    positions: np.ndarray
    position_index: np.ndarray
    pair_index: np.ndarray


MAX_REVOLUTIONS = 100_000         #: largest record, in pinion revolutions
MAX_POINTS_PER_MESH = 1_000_000   #: finest angle grid, in steps per mesh period


def mesh_grid(pair, revolutions: int = 1, points_per_mesh: int = 200,
              extension: tuple[int, int] = (0, 0)) -> MeshGrid:
    """Uniform-angle contact kinematics over whole pinion revolutions (see :class:`MeshGrid`).

    Parameters
    ----------
    pair : GearPair
    revolutions : int
        Pinion revolutions covered, >= 1.
    points_per_mesh : int
        Angle steps per mesh period 2 pi / z_p, >= 4.
    extension : (int, int)
        Grid steps added before A and after the last step on [A, E] (corner-contact zones,
        see :func:`no_load_gap`); (0, 0) = the path of contact only. ``positions`` then starts
        ``extension[0]`` steps before A.
    """
    revolutions = require_int("revolutions", revolutions, 1, MAX_REVOLUTIONS)
    points = require_int("points_per_mesh", points_per_mesh, 4, MAX_POINTS_PER_MESH)
    before = require_int("extension[0]", extension[0], 0, 10 * points)
    after = require_int("extension[1]", extension[1], 0, 10 * points)
    start, end, r_bp, period = _limits(pair)
    z_p = pair.pinion.teeth
    step = period / points
    n = revolutions * z_p * points
    i = np.arange(n)
    # last position index still on the line (guard against round-off at an exact endpoint)
    last = int(math.floor((end - start) / (r_bp * step) * (1 + 1e-12)))
    positions = np.minimum(start + r_bp * step * np.arange(last + 1), end)
    if before or after:
        positions = np.concatenate([start + r_bp * step * np.arange(-before, 0), positions,
                                    start + r_bp * step * np.arange(last + 1, last + 1 + after)])
    top = last + after  # highest position index relative to A
    n_slots = (top + before) // points + 1
    oldest = -((top - i) // points)  # ceil((i - top) / points) with integer arithmetic
    k = oldest[None, :] + np.arange(n_slots)[:, None]
    j = i[None, :] - k * points
    j = np.where((j >= -before) & (j <= top), j + before, -1)
    return MeshGrid(angle=i * step, positions=positions, position_index=j, pair_index=k)


# --------------------------------------------------------------------------------------------
# contact outside the path of contact: corner contact and its no-load gap
# --------------------------------------------------------------------------------------------
DEFAULT_GAP_LIMIT = 200e-6  #: largest no-load gap kept in the extension zones [m]


def _involute_roll(radius, base_radius):
    """inv(alpha_R) = tan(alpha_R) - alpha_R for radii R >= r_b (also beyond a tip: the
    involute continued analytically)."""
    tan_a = np.sqrt(np.maximum(radius * radius - base_radius * base_radius, 0.0)) / base_radius
    return tan_a - np.arctan(tan_a)


def _corner_geometry(pair, s):
    r"""Gap terms for contact positions s [m] (arrays), in the frame T1 = origin, line of action
    along +u, O1 = (0, -r_bp), O2 = (T1T2, r_bg).

    Both flanks of pair s sit in their conjugate (unloaded, rigid) position: each involute
    passes through C = (s, 0) normal to the line of action -- for s outside [A, E] one of the two
    only virtually, continued beyond its tip. The pinion turns clockwise, the gear
    anticlockwise (both move C towards +u); the pinion's drive flank leads its tooth, the gear's
    loaded flank trails its own. Angles: Phi_p clockwise about O1, Phi_g anticlockwise about O2;
    a flank point at radius R lies at Phi_p = Phi_p,centre + psi_p(R) on the pinion and
    Phi_g = Phi_g,centre - psi_g(R) on the gear, psi(R) = psi_0 - inv(alpha_R) (involute.py).

    Returns the pinion-rotation gap of the gear tip corner Q (before A) and the gear-rotation
    gap of the pinion tip corner P (after E), both in base-arc length [m] (positive = open),
    with the radius of each corner about the mating centre [m].
    """
    r_bp, r_bg = pair.pinion.base_radius, pair.gear.base_radius
    r_ap, r_ag = pair.pinion.tip_radius, pair.gear.tip_radius
    length = pair.line_of_action_length
    phi_p_c = -np.arctan2(r_bp, s)                    # C about O1, clockwise
    phi_g_c = np.arctan2(-r_bg, s - length)           # C about O2, anticlockwise
    inv_p_c = _involute_roll(np.hypot(r_bp, s), r_bp)
    inv_g_c = _involute_roll(np.hypot(r_bg, length - s), r_bg)
    # before A: the gear's tip corner Q, Phi_g(Q) = Phi_g(C) + psi_g(rho_C) - psi_g(r_ag)
    phi_q = phi_g_c + _involute_roll(r_ag, r_bg) - inv_g_c
    qx, qy = length + r_ag * np.cos(phi_q), r_bg + r_ag * np.sin(phi_q)
    rho_q = np.hypot(qx, qy + r_bp)                   # about O1
    # the pinion flank at rho_q lies at Phi_p(C) - psi_p(rho_C) + psi_p(rho_q); Q is ahead of
    # it by the angle the pinion must turn forward (gear held) to touch Q: times r_bp
    gap_q = r_bp * (-np.arctan2(qy + r_bp, qx) - phi_p_c + _involute_roll(rho_q, r_bp) - inv_p_c)
    # after E: the pinion's tip corner P, Phi_p(P) = Phi_p(C) + psi_p(r_ap) - psi_p(rho_C)
    phi_pp = phi_p_c + inv_p_c - _involute_roll(r_ap, r_bp)
    px, py = r_ap * np.cos(-phi_pp), -r_bp + r_ap * np.sin(-phi_pp)
    rho_p = np.hypot(px - length, py - r_bg)          # about O2
    # the gear flank at rho_p lies at Phi_g(C) + psi_g(rho_C) - psi_g(rho_p); P trails it by the
    # angle the gear must turn back (pinion held) to touch P: times r_bg
    gap_p = r_bg * (phi_g_c - inv_g_c + _involute_roll(rho_p, r_bg)
                    - np.arctan2(py - r_bg, px - length))
    return gap_q, rho_q, gap_p, rho_p


def no_load_gap(pair, position):
    r"""No-load separation e(s) of a tooth pair outside the path of contact [m].

    For a pair whose (roll-angle) contact position s lies before A (``contact_start_position``),
    the gear's tip corner Q is not yet on the pinion flank: e is the rotation of the pinion
    (gear held), times r_bp, that brings the pinion flank onto Q. After E
    (``contact_end_position``), the pinion's tip corner P against the gear flank: e is the
    rotation of the gear (pinion held), times r_bg. Both are displacements along the line of
    action in the units of the mesh compression y = y_p - y_g + R_p theta_p - R_g theta_g: the
    pair touches (corner contact) when y reaches e. e = 0 inside [A, E].

    Parameters
    ----------
    pair : GearPair
    position : array_like
        Contact positions s from T1 [m] (roll-angle relation, any values).

    Returns
    -------
    ndarray
        e(s) [m], shaped like ``position``: 0 in [A, E], > 0 outside; NaN where the corner is
        no longer in front of the mating flank's involute (its radius about the mating centre
        outside [form radius, tip radius] of that gear) or beyond the line of action.

    Notes
    -----
    Rotating an involute flank about its centre by an angle d moves it by r_b d along every
    one of its normals (the base-circle tangents). For a point Q at radius rho about that
    centre, the flank point at the same radius lies at the polar angle psi(rho) from the tooth
    centre line; turning by the polar-angle difference brings it onto Q. Hence, in base-arc
    units, with the flanks placed conjugately through C = (s, 0) (see ``_corner_geometry``):

    .. math::

        e_A(s) = r_{bp}\,[\Phi_p(Q) - \Phi_p(C) + \mathrm{inv}\,\alpha_p(\rho_Q)
                 - \mathrm{inv}\,\alpha_p(\rho_C)]

    and the mirror image after E (gear angles, r_bg). ``inv`` only enters through differences,
    so the profile shifts and tooth thicknesses cancel; the corner's own position uses the
    mating involute continued analytically beyond its tip. Equivalently e is the distance from
    the corner to the mating flank along that flank's normal through the corner, the tangent
    length sqrt(rho^2 - r_b^2) minus r_b times the involute's roll angle there.

    Near A, e ~ kappa_rel l^2 / 2 with kappa_rel = 1/s_A + 1/(T1T2 - s_A) (the two involutes'
    curvatures at A) and l the arc of the gear's (continued) involute run past its tip,
    l = (rho_gC^2 - r_a2^2) / (2 r_bg) (tests/geometry/test_corner_contact.py).

    The corner is sharp (no tip chamfer or tip relief: ``docs/geometry.md``).
    """
    s = np.asarray(position, dtype=float)
    start, end = float(pair.contact_start_position), float(pair.contact_end_position)
    gap_q, rho_q, gap_p, rho_p = _corner_geometry(pair, s)
    p, g = pair.pinion, pair.gear
    before = s < start
    after = s > end
    e = np.zeros_like(s)
    e = np.where(before, gap_q, e)
    e = np.where(after, gap_p, e)
    valid = ((~before | ((rho_q >= p.form_radius) & (rho_q <= p.tip_radius)))
             & (~after | ((rho_p >= g.form_radius) & (rho_p <= g.tip_radius)))
             & (s >= 0.0) & (s <= pair.line_of_action_length) & (e >= 0.0))
    return np.where(valid, np.maximum(e, 0.0), np.nan)[()]


def extension_limits(pair, gap_limit: float = DEFAULT_GAP_LIMIT) -> tuple[float, float]:
    """Positions (s_before, s_after) [m] from T1 where the extension zones end.

    Before A the zone ends where e reaches ``gap_limit`` or the geometry ends (the gear corner
    leaves the pinion's involute, or s reaches T1); likewise after E. ``gap_limit`` in
    (0, 1e-3] m.
    """
    from geardyn._validate import require_in_range

    gap_limit = require_in_range("gap_limit", gap_limit, 0.0, 1e-3, low_open=True)
    start, end = float(pair.contact_start_position), float(pair.contact_end_position)
    length = float(pair.line_of_action_length)
    limits = []
    for origin, far in ((start, 0.0), (end, length)):
        # e grows monotonically away from the path: march out, then bisect the last interval
        steps = origin + (far - origin) * np.linspace(0.0, 1.0, 4097)[1:]
        e = no_load_gap(pair, steps)
        bad = ~(np.isfinite(e) & (e <= gap_limit))
        if not bad.any():
            limits.append(float(steps[-1]))
            continue
        first = int(np.argmax(bad))
        inside = origin if first == 0 else float(steps[first - 1])
        outside = float(steps[first])
        for _ in range(60):
            mid = 0.5 * (inside + outside)
            e_mid = float(no_load_gap(pair, mid))
            if np.isfinite(e_mid) and e_mid <= gap_limit:
                inside = mid
            else:
                outside = mid
        limits.append(inside)
    return limits[0], limits[1]
