r"""Root crack geometry: where the crack lies and which sections of the tooth beam it weakens.

Tooth coordinates (``docs/architecture.md``): ``x`` = distance from the tooth centre line on the
loaded flank's side, ``y`` = position along the centre line from the gear centre. The crack
starts at the fillet point ``gear.fillet_point(start)`` = (h_c, y_c) and runs straight for its
length q at the angle alpha_c to the centre line, towards the centre line and the gear centre:

.. math::
    h_q = h_c - q \sin\alpha_c, \qquad y_q = y_c - q \cos\alpha_c

A crack whose depth varies across the face width is cut into slices of constant depth (depth at
each slice's centre): the sliced tooth is that many beams side by side, whose stiffnesses add.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from geardyn.faults.spec import RootCrack

__all__ = ["CrackSlices", "crack_slices", "tooth_top_y"]

_BISECTION_STEPS = 48  # halves a ~5 mm bracket to ~2e-17 m: below any geometric tolerance


@dataclass(frozen=True)
class CrackSlices:
    """A crack resolved on one gear: per face-width slice, where the crack tip lies.

    Attributes
    ----------
    width : ndarray, shape (n_slices,)
        Slice widths across the face [m]; they sum to the face width.
    z_edges : ndarray, shape (n_slices + 1,)
        Slice boundaries across the face, from the face z = 0 [m].
    depth : ndarray, shape (n_slices,)
        Crack length q in each slice [m] (0 in the intact part of a partial crack).
    tip_x : ndarray, shape (n_slices,)
        h_q: distance of the crack tip from the centre line [m]; negative past the centre line.
    tip_y : ndarray, shape (n_slices,)
        y_q: beam coordinate of the crack tip [m]; may lie below the root section.
    region_top_y : ndarray, shape (n_slices,)
        Beam coordinate where the intact half-thickness falls to h_q, the upper end of the
        weakened sections [m]; ``inf`` where h_q is below the half-thickness of the tooth tip
        (the weakened region then reaches the tip).
    start : tuple of float
        (h_c, y_c): the crack origin on the fillet [m].
    """

    width: np.ndarray
    z_edges: np.ndarray
    depth: np.ndarray
    tip_x: np.ndarray
    tip_y: np.ndarray
    region_top_y: np.ndarray
    start: tuple[float, float]


def tooth_top_y(gear) -> float:
    """Beam coordinate of the tooth tip corner, r_a cos(theta_a) [m]: the top of the beam."""
    tip = gear.tip_radius
    return float(tip * np.cos(gear.half_angle(tip)))


def _slice_depths(crack: RootCrack, face_width: float) -> tuple[np.ndarray, np.ndarray]:
    """Slice boundaries [m] and the crack depth at each slice centre [m]."""
    cracked = face_width if crack.face_length is None else min(crack.face_length, face_width)
    if crack.is_uniform or (crack.depth_end == crack.depth and cracked == face_width):
        return np.array([0.0, face_width]), np.array([crack.depth])
    end = crack.depth if crack.depth_end is None else crack.depth_end
    edges = np.linspace(0.0, cracked, crack.slices + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])
    # depth linear from `depth` at z = 0 to `depth_end` at z = cracked length
    depth = crack.depth + (end - crack.depth) * centres / cracked
    if cracked < face_width:  # one intact slice for the rest of the face
        edges = np.append(edges, face_width)
        depth = np.append(depth, 0.0)
    return edges, depth


@lru_cache(maxsize=512)
def crack_slices(gear, crack: RootCrack) -> CrackSlices:
    """Resolve a crack on a gear: slice widths, crack tip and weakened region per slice.

    Parameters
    ----------
    gear : geardyn.Gear
        The cracked gear (its fillet and half-thickness).
    crack : RootCrack
        The crack.

    Returns
    -------
    CrackSlices

    Notes
    -----
    The upper end of the weakened region solves h_x(y) = h_q on the flank above the crack
    origin, by bisection on all slices at once (the half-thickness decreases with y there).
    The result is cached: ``Gear`` and ``RootCrack`` are frozen and hashable.
    """
    edges, depth = _slice_depths(crack, float(gear.face_width))
    x_c, y_c = (float(v) for v in gear.fillet_point(crack.start))
    alpha = np.deg2rad(crack.angle_deg)
    tip_x = x_c - depth * np.sin(alpha)
    tip_y = y_c - depth * np.cos(alpha)

    y_top = tooth_top_y(gear)
    reaches_tip = np.asarray(gear.half_thickness(np.full_like(tip_x, y_top))) > tip_x
    low = np.full_like(tip_x, y_c)
    high = np.full_like(tip_x, y_top)
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (low + high)
        above = np.asarray(gear.half_thickness(mid)) > tip_x  # still weakened at mid
        low = np.where(above, mid, low)
        high = np.where(above, high, mid)
    region_top = np.where(reaches_tip, np.inf, 0.5 * (low + high))
    region_top = np.where(depth > 0, region_top, y_c)  # intact slice: empty region

    arrays = [np.diff(edges), edges, depth, tip_x, tip_y, region_top]
    for a in arrays:
        a.flags.writeable = False  # shared through the cache
    return CrackSlices(*arrays, start=(x_c, y_c))
