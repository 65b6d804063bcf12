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
    "MeshGrid",
    "contact_positions",
    "gear_contact_radius",
    "mesh_grid",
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


def mesh_grid(pair, revolutions: int = 1, points_per_mesh: int = 200) -> MeshGrid:
    """Uniform-angle contact kinematics over whole pinion revolutions (see :class:`MeshGrid`).

    Parameters
    ----------
    pair : GearPair
    revolutions : int
        Pinion revolutions covered, >= 1.
    points_per_mesh : int
        Angle steps per mesh period 2 pi / z_p, >= 4.
    """
    revolutions = require_int("revolutions", revolutions, 1, 100_000)
    points = require_int("points_per_mesh", points_per_mesh, 4, 1_000_000)
    start, end, r_bp, period = _limits(pair)
    z_p = pair.pinion.teeth
    step = period / points
    n = revolutions * z_p * points
    i = np.arange(n)
    # last position index still on the line (guard against round-off at an exact endpoint)
    last = int(math.floor((end - start) / (r_bp * step) * (1 + 1e-12)))
    positions = np.minimum(start + r_bp * step * np.arange(last + 1), end)
    n_slots = last // points + 1
    oldest = -((last - i) // points)  # ceil((i - last) / points) with integer arithmetic
    k = oldest[None, :] + np.arange(n_slots)[:, None]
    j = i[None, :] - k * points
    j = np.where((j >= 0) & (j <= last), j, -1)
    return MeshGrid(angle=i * step, positions=positions, position_index=j, pair_index=k)
