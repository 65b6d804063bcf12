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
from typing import TYPE_CHECKING

import numpy as np

from geardyn.faults.spec import RootCrack

if TYPE_CHECKING:
    from geardyn.geometry.spec import Gear

__all__ = ["CrackSlices", "crack_slices", "tooth_top_y"]

_TABLE_POINTS = 65  # bracket table over the flank (~70 um steps on the reference pinion)
_SECANT_STEPS = 8  # Illinois steps from a ~70 um bracket: rounding level (tests/faults)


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

    Examples
    --------
    A crack whose depth falls linearly across the face is cut into slices:

    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> crack = geardyn.RootCrack(gear="pinion", tooth=0, depth=1e-3, depth_end=0.0, slices=10)
    >>> slices = geardyn.faults.crack_slices(pinion, crack)
    >>> slices.width.size, round(float(slices.width.sum()), 12)
    (10, 0.02)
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
    return float(gear.tip_point[1])


def _slice_depths(crack: RootCrack, face_width: float) -> tuple[np.ndarray, np.ndarray]:
    """Slice boundaries [m] and the crack depth at each slice centre [m]."""
    cracked = face_width if crack.face_length is None else min(crack.face_length, face_width)
    if crack.depth_end is None:  # uniform depth: one slice over the cracked length is exact
        edges, depth = np.array([0.0, cracked]), np.array([crack.depth])
    else:  # depth linear from `depth` at z = 0 to `depth_end` at z = cracked length
        edges = np.linspace(0.0, cracked, crack.slices + 1)
        centres = 0.5 * (edges[1:] + edges[:-1])
        depth = crack.depth + (crack.depth_end - crack.depth) * centres / cracked
    if cracked < face_width:  # one intact slice for the rest of the face
        edges, depth = np.append(edges, face_width), np.append(depth, 0.0)
    return edges, depth


def _solve_half_thickness(gear, target: np.ndarray, y_low: float, y_high: float) -> np.ndarray:
    """y in (y_low, y_high] where the half-thickness falls to each ``target`` [m]; inf if never.

    The half-thickness decreases with y above the crack origin: bracket each root on a table,
    then refine by the secant method inside its bracket (a handful of vectorised calls of
    ``gear.half_thickness``, each of which costs more than the arithmetic).
    """
    table_y = np.linspace(y_low, y_high, _TABLE_POINTS)
    table_h = np.asarray(gear.half_thickness(table_y), dtype=float)
    reaches_tip = table_h[-1] > target  # weakened up to the tip: no root on the flank
    # first table index where h <= target (h decreasing): the root lies in [k - 1, k]
    k = np.clip(np.argmax(table_h[None, :] <= target[:, None], axis=1), 1, _TABLE_POINTS - 1)
    lo_y, hi_y = table_y[k - 1], table_y[k]
    lo_f, hi_f = table_h[k - 1] - target, table_h[k] - target
    side = np.zeros(target.shape, dtype=int)  # which end moved last: Illinois rule
    for _ in range(_SECANT_STEPS):
        span = np.where(lo_f - hi_f > 0, lo_f - hi_f, 1.0)
        guess = np.clip(lo_y + lo_f * (hi_y - lo_y) / span, lo_y, hi_y)
        f = np.asarray(gear.half_thickness(guess), dtype=float) - target
        above = f > 0
        # Illinois: halve the value kept at the end that did not move twice in a row
        hi_f = np.where(above & (side == 1), 0.5 * hi_f, hi_f)
        lo_f = np.where(~above & (side == -1), 0.5 * lo_f, lo_f)
        side = np.where(above, 1, -1)
        lo_y, lo_f = np.where(above, guess, lo_y), np.where(above, f, lo_f)
        hi_y, hi_f = np.where(above, hi_y, guess), np.where(above, hi_f, f)
    root = np.where(np.abs(lo_f) < np.abs(hi_f), lo_y, hi_y)
    return np.where(reaches_tip, np.inf, root)


@lru_cache(maxsize=512)
def crack_slices(gear: Gear, crack: RootCrack) -> CrackSlices:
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
    origin, for all slices at once (the half-thickness decreases with y there).
    The result is cached: ``Gear`` and ``RootCrack`` are frozen and hashable.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> crack = geardyn.RootCrack(gear="pinion", tooth=0, depth=1e-3, angle_deg=45.0, start=0.5)
    >>> from geardyn.faults import crack_slices
    >>> slices = crack_slices(pinion, crack)
    >>> float(slices.width.sum()), float(slices.depth[0])   # one slice: constant depth
    (0.02, 0.001)
    """
    edges, depth = _slice_depths(crack, float(gear.face_width))
    x_c, y_c = (float(v) for v in gear.fillet_point(crack.start))
    alpha = np.deg2rad(crack.angle_deg)
    tip_x = x_c - depth * np.sin(alpha)
    tip_y = y_c - depth * np.cos(alpha)

    y_top = tooth_top_y(gear)
    region_top = _solve_half_thickness(gear, tip_x, y_c, y_top)
    region_top = np.where(depth > 0, region_top, y_c)  # intact slice: empty region

    arrays = (np.diff(edges), edges, depth, tip_x, tip_y, region_top)
    for a in arrays:
        a.flags.writeable = False  # shared through the cache
    return CrackSlices(*arrays, start=(x_c, y_c))
