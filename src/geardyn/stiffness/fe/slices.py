r"""Faults across the face width: plane models in parallel, one per face slice.

A crack whose depth varies across the face (``depth_end``, ``face_length``) and a pit narrower
than the face are modelled as plane models side by side, each over its share w_i of the face
width, joined only through the loads: every slice moves with the mating tooth (rigid across the
face), so at the loaded points the slices act as springs in parallel (the potential-energy
model's rule, k = sum k_i).

For n loaded points with slice compliances C_i (per unit thickness), the parallel compliance is
C = (sum_i w_i C_i^-1)^-1 on the set of points loaded together. The table stores:

- diagonal (one load): C_pp = 1 / sum_i (w_i / C_i,pp), exact;
- two points on different teeth (two pairs in contact): the (p, q) entry of the inverse of the
  2x2 parallel stiffness on {p, q}, exact for two simultaneous contacts; a third simultaneous
  contact is approximated pairwise;
- two radii of the same tooth (never loaded together): 1 / sum_i (w_i / C_i,pq) per entry.

A pitted slice has its flank recessed by the pit depth between the pit's radii; a load at a
radius inside the pit is applied to that slice on the recessed flank (the mating tooth's load
spreads across the face through the tooth body, as the potential-energy model's sliced beam
assumes), so the table holds the tooth's loss of section; the loss of contact width is the
Hertz term's, added per pair with ``geardyn.faults.contact_width`` as in the PE model. (A slice
left unloaded there would halve a half-width-pitted tooth's stiffness: decoupled slices with no
load transfer across the face, which the tooth body does not allow.)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from geardyn._errors import GearDesignError

__all__ = ["PlaneSlice", "combine_slices", "plane_slices"]


@dataclass(frozen=True)
class PlaneSlice:
    """One plane model across the face: width share, uniform crack (or None), pit (or None)."""

    fraction: float
    crack: object = None
    pit: object = None


def _uniform_cracks(crack, face_width, slices):
    """(fraction, uniform-depth crack or None) for a crack sliced across the face."""
    cracked = face_width if crack.face_length is None else min(crack.face_length, face_width)
    out = []
    if crack.depth_end is None:
        out.append((cracked / face_width, dataclasses.replace(crack, face_length=None)))
    else:
        edges = np.linspace(0.0, cracked, slices + 1)
        centres = 0.5 * (edges[1:] + edges[:-1])
        depths = crack.depth + (crack.depth_end - crack.depth) * centres / cracked
        for width, depth in zip(np.diff(edges), depths, strict=True):
            spec = dataclasses.replace(crack, depth=float(depth), depth_end=None,
                                       face_length=None) if depth > 0 else None
            out.append((width / face_width, spec))
    if cracked < face_width:
        out.append((1.0 - cracked / face_width, None))
    return out


def plane_slices(gear, faults, face_slices: int) -> list[PlaneSlice]:
    """The plane models of a faulted gear (one, unless a fault varies across the face)."""
    from geardyn.faults import RootCrack, SurfacePit

    cracks = [f for f in faults if isinstance(f, RootCrack)]
    pits = [f for f in faults if isinstance(f, SurfacePit)]
    if len(cracks) > 1 or len(pits) > 1:
        raise GearDesignError(
            "the FE model of one gear takes at most one root crack and one pit (one faulted "
            f"tooth per table); got {len(cracks)} cracks and {len(pits)} pits")
    crack = cracks[0] if cracks else None
    pit = pits[0] if pits else None
    width = float(gear.face_width)
    if crack is not None and crack.is_sliced:
        if pit is not None:
            raise GearDesignError(
                "the FE model takes a pit together with a crack of uniform depth only; got a "
                "crack with depth_end or face_length and a pit")
        return [PlaneSlice(f, c) for f, c in _uniform_cracks(crack, width, face_slices)]
    if pit is not None:
        if crack is not None and crack.tooth != pit.tooth:
            raise GearDesignError(
                f"the FE model takes a pit and a crack on the same tooth only; got teeth "
                f"{crack.tooth} and {pit.tooth}")
        share = min(pit.width, width) / width
        out = [PlaneSlice(share, crack, pit)]
        if share < 1.0:
            out.append(PlaneSlice(1.0 - share, crack, None))
        return out
    return [PlaneSlice(1.0, crack)]


def combine_slices(planes, loadable, fractions, face_width, same_tooth):
    """Parallel compliance [m/N] of slice compliances per unit thickness.

    Parameters
    ----------
    planes : list of ndarray, each (n, n)
        Compliance of each slice per unit thickness on the flattened points [m^2/N]; entries
        of points that slice cannot load are ignored.
    loadable : list of ndarray of bool, each (n,)
    fractions : sequence of float
        Width shares w_i / W.
    face_width : float
    same_tooth : ndarray of bool, (n, n)
        True where both points lie on the same tooth.
    """
    if len(planes) == 1:
        return planes[0] / face_width
    n = planes[0].shape[0]
    eye = np.eye(n, dtype=bool)
    s_diag = np.zeros(n)
    s_elem = np.zeros((n, n))
    k11 = np.zeros((n, n))
    k12 = np.zeros((n, n))
    k21 = np.zeros((n, n))
    k22 = np.zeros((n, n))
    with np.errstate(divide="ignore", invalid="ignore"):  # np.where evaluates both sides
        for c, ok, frac in zip(planes, loadable, fractions, strict=True):
            w = frac * face_width
            d = np.diagonal(c)
            s_diag += np.where(ok, w / np.where(ok, d, 1.0), 0.0)
            both = ok[:, None] & ok[None, :]
            s_elem += np.where(both, w / np.where(both, c, 1.0), 0.0)
            a, b, cc, dd = d[:, None], c, c.T, d[None, :]
            det = np.where(both, a * dd - b * cc, 1.0)
            only_p = ok[:, None] & ~ok[None, :]
            only_q = ~ok[:, None] & ok[None, :]
            k11 += w * np.where(both, dd / det, np.where(only_p, 1.0 / a, 0.0))
            k22 += w * np.where(both, a / det, np.where(only_q, 1.0 / dd, 0.0))
            k12 += w * np.where(both, -b / det, 0.0)
            k21 += w * np.where(both, -cc / det, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        pair = -k12 / (k11 * k22 - k12 * k21)
        out = np.where(same_tooth, 1.0 / s_elem, pair)
        out[eye] = 1.0 / s_diag
    return out
