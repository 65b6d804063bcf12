r"""Cross-sections of a faulted tooth beam: what :func:`geardyn.mesh_stiffness` integrates.

The stiffness stage calls these pure functions for each faulted tooth (never for a healthy
one), with ``faults`` the faults on that one tooth:

- :func:`section_breaks` -- beam coordinates where the sections change abruptly, so that the
  quadrature can split its intervals there;
- :func:`tooth_sections` -- area and second moment of each face-width slice at given ``y``;
- :func:`geardyn.faults.contact_width` -- the face width left for Hertzian contact.

Section model
-------------
At a beam coordinate y the intact tooth spans -h_x <= x <= h_x (h_x = ``gear.half_thickness``).
Faults remove material from the loaded flank's side only, so every slice of width w is a set of
strips of widths w_j that all start at x = -h_x and end at x = t_j:

- a crack keeps t = h_q in the sections it weakens (seed model, below);
- a pit of depth h_s keeps t = min(t, h_x - h_s) over the part of the slice it covers.

With thicknesses b_j = h_x + t_j, the slice bends about its own centroid:

.. math::
    A = \sum_j w_j b_j, \qquad
    I = \sum_j \frac{w_j b_j^3}{3} - \frac{\left(\sum_j w_j b_j^2 / 2\right)^2}{A}

For a single strip this is (h_x + h_q)^3 w / 12, the seed's cracked section; for a pit it is the
seed's Delta I with its parallel-axis term,
Delta I = W_s h_s^3/12 + A Delta A (h_x - h_s/2)^2 / (A - Delta A), Delta A = W_s h_s.

Crack (seed model, user guide :doc:`/faults`): the sections from the height of the crack tip
y_q up to where the intact half-thickness falls to h_q keep only h_q on the cracked side; the
material between
the crack and the flank is taken to carry nothing, even in the sections between the tip and the
origin, which the straight crack only partly separates (the seed's simplification). The beam is
clamped at the root section ``gear.root_section_y``: when the crack tip lies below it, the part of
the crack below the root section weakens nothing (the beam does not reach it and the
fillet-foundation term is that of the healthy gear body); only the sections from the root
section up are reduced. A tip past the centre line (h_q < 0) leaves a thinner, still positive
section; a section with h_x + h_q <= 0 means the tooth is cut through and raises.

References
----------
.. [1] Seed paper, "Research on multi-fault dynamic response of spur gears considering tooth
   root transition curve", section "Modeling of common faults in spur gears".
.. [2] Z. Chen and Y. Shao, "Dynamic simulation of spur gear with tooth root crack propagating
   along tooth width and crack depth," Eng. Fail. Anal., 18(8), 2149-2164, 2011 (slicing).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from geardyn._errors import GearDesignError
from geardyn.faults.crack import crack_slices, tooth_top_y
from geardyn.faults.pitting import pit_face_range, pit_y_range
from geardyn.faults.spec import RootCrack, SurfacePit

if TYPE_CHECKING:
    from geardyn.geometry.spec import Gear

__all__ = ["section_breaks", "strip_section", "tooth_sections"]


def _split(faults) -> tuple[RootCrack | None, list[SurfacePit]]:
    cracks = [f for f in faults if isinstance(f, RootCrack)]
    if len(cracks) > 1:
        raise GearDesignError(
            f"a tooth carries at most one RootCrack; got {len(cracks)} on "
            f"{cracks[0].gear} tooth {cracks[0].tooth}"
        )
    return (cracks[0] if cracks else None), [f for f in faults if isinstance(f, SurfacePit)]


def strip_section(widths: ArrayLike, thicknesses: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    r"""Area and second moment about the centroid of side-by-side strips with a common base.

    Parameters
    ----------
    widths : array_like, shape (n_strips, ...)
        Strip widths w_j across the face [m] (0 for an absent strip).
    thicknesses : array_like, shape (n_strips, ...)
        Strip thicknesses b_j [m], all measured from the same base line x = -h_x.

    Returns
    -------
    area : ndarray, shape (...)
        A = sum_j w_j b_j [m^2].
    inertia : ndarray, shape (...)
        Second moment about the common centroid [m^4].

    Notes
    -----
    .. math:: I = \sum_j w_j b_j^3 / 3 - \left(\sum_j w_j b_j^2 / 2\right)^2 / A

    (moments about the base line, moved to the centroid by the parallel-axis theorem).

    Examples
    --------
    One strip of width w and thickness b is the rectangle: A = w b, I = w b^3 / 12.

    >>> import numpy as np
    >>> from geardyn.faults import strip_section
    >>> area, inertia = strip_section(np.array([[0.02]]), np.array([[0.004]]))
    >>> round(float(area[0]), 12), bool(np.isclose(inertia[0], 0.02 * 0.004**3 / 12))
    (8e-05, True)
    """
    w = np.asarray(widths, dtype=float)
    b = np.asarray(thicknesses, dtype=float)
    area = np.sum(w * b, axis=0)
    first = np.sum(w * b**2, axis=0) / 2.0
    second = np.sum(w * b**3, axis=0) / 3.0
    return area, second - first**2 / area


def _slices(gear, crack: RootCrack | None):
    """Slice edges across the face [m] and the crack data per slice (or None)."""
    if crack is None:
        return np.array([0.0, float(gear.face_width)]), None
    cs = crack_slices(gear, crack)
    return cs.z_edges, cs


def tooth_sections(gear: Gear, faults: Sequence,
                   y: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Area and second moment of each face-width slice of a faulted tooth at beam coordinates y.

    Parameters
    ----------
    gear : geardyn.Gear
        The faulted gear.
    faults : sequence of fault specs
        The faults on this one tooth (a ``MissingTooth`` among them is ignored here).
    y : array_like
        Beam coordinates along the tooth centre line, from the gear centre [m], at or above
        ``gear.root_section_y``.

    Returns
    -------
    area : ndarray, shape (n_slices, ...)
        Cross-section area of each slice [m^2].
    inertia : ndarray, shape (n_slices, ...)
        Second moment of area of each slice about its own centroid [m^4].
    slice_width : ndarray, shape (n_slices,)
        Slice widths [m]; they sum to the face width. One slice unless the tooth's crack has
        ``depth_end`` or ``face_length`` (``RootCrack.is_sliced``).

    Raises
    ------
    GearDesignError
        If the faults leave no material in some section (the tooth would be cut through).

    Notes
    -----
    See the module docstring for the section model. The slices are beams in parallel: the
    stiffness stage adds their stiffnesses, k_beam = sum_i k_i.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> crack = geardyn.RootCrack(gear="pinion", tooth=0, depth=1e-3, angle_deg=45.0, start=0.5)
    >>> import numpy as np
    >>> from geardyn.faults import tooth_sections
    >>> y = np.linspace(pinion.root_section_y, pinion.tip_point[1], 5)
    >>> area, inertia, width = tooth_sections(pinion, [crack], y)
    >>> area.shape == inertia.shape == (width.size, y.size)
    True
    >>> healthy_area = tooth_sections(pinion, [], y)[0]
    >>> bool(np.all(area <= healthy_area)) and bool(area[0, 0] < healthy_area[0, 0])
    True
    """
    crack, pits = _split(faults)
    y = np.asarray(y, dtype=float)
    h = np.asarray(gear.half_thickness(y), dtype=float)
    edges, cs = _slices(gear, crack)
    widths = np.diff(edges)
    shape = (widths.size, *y.shape)
    expand = (slice(None),) + (None,) * y.ndim  # (n_slices,) -> (n_slices, 1, ...)

    top = np.broadcast_to(h, shape)
    if cs is not None:
        in_crack = (y >= cs.tip_y[expand]) & (y < cs.region_top_y[expand])
        top = np.where(in_crack, cs.tip_x[expand], top)

    strip_widths = [np.broadcast_to(widths[expand], shape)]
    strip_tops = [top]
    for pit in pits:
        low, high = pit_y_range(gear, pit)
        z_low, z_high = pit_face_range(gear, pit)
        overlap = np.clip(np.minimum(edges[1:], z_high) - np.maximum(edges[:-1], z_low), 0.0, None)
        covered = np.where((y >= low) & (y <= high), overlap[expand], 0.0)
        strip_widths[0] = strip_widths[0] - covered
        strip_widths.append(covered)
        strip_tops.append(np.minimum(top, h - pit.depth))

    w = np.stack(strip_widths)
    b = h + np.stack(strip_tops)
    if np.any(w[0] < -1e-12 * float(gear.face_width)):
        raise GearDesignError(
            "pits on one tooth must not overlap both along the profile and across the face; "
            "merge them into one pit"
        )
    empty = (b <= 0.0) & (w > 0.0)
    if np.any(empty):
        y_bad = float(np.broadcast_to(y, shape)[tuple(np.argwhere(empty)[0][1:])])
        raise GearDesignError(
            f"faults {_names(faults)} cut the tooth through at y = {y_bad:.6g} m (no material "
            f"left in the section); reduce the crack or pit depth"
        )
    area, inertia = strip_section(np.clip(w, 0.0, None), b)
    return area, inertia, widths


def _names(faults) -> str:
    return "(" + ", ".join(type(f).__name__ for f in faults) + ")"


def section_breaks(gear: Gear, faults: Sequence) -> tuple[float, ...]:
    """Beam coordinates y [m] where the sections of a faulted tooth change abruptly.

    Parameters
    ----------
    gear : geardyn.Gear
        The faulted gear.
    faults : sequence of fault specs
        The faults on this one tooth.

    Returns
    -------
    tuple of float
        Sorted, distinct coordinates strictly between ``gear.root_section_y`` and the tooth tip:
        crack tips (jumps), the upper ends of the cracked regions (kinks) and pit edges (jumps).

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> crack = geardyn.RootCrack(gear="pinion", tooth=0, depth=1e-3, angle_deg=45.0, start=0.5)
    >>> from geardyn.faults import section_breaks
    >>> breaks = section_breaks(pinion, [crack])
    >>> all(pinion.root_section_y <= y <= pinion.tip_point[1] for y in breaks)
    True
    """
    crack, pits = _split(faults)
    points: list[float] = []
    if crack is not None:
        cs = crack_slices(gear, crack)
        cracked = cs.depth > 0
        points += list(cs.tip_y[cracked]) + list(cs.region_top_y[cracked])
    for pit in pits:
        points += list(pit_y_range(gear, pit))
    low, high = float(gear.root_section_y), tooth_top_y(gear)
    inside = sorted({float(p) for p in points if low < p < high})
    return tuple(inside)
