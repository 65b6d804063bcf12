r"""Surface pit geometry: where a pit lies on the flank, on the beam axis and across the face.

The pit's ``length`` a_s is measured along the involute (arc length), centred on the radius
``center_radius``. The arc length of an involute from the base circle to the radius r is

.. math:: s(r) = \frac{r^2 - r_b^2}{2 r_b}
    \qquad\Longleftrightarrow\qquad r(s) = \sqrt{r_b^2 + 2 r_b s}

(roll angle phi = tan(alpha_r), s = r_b phi^2 / 2), so the pit covers the radii r(s_c -+ a_s/2)
and, on the beam axis, y = r cos(theta(r)) with theta the tooth's polar half angle there. The
seed writes the pit's extent directly as an interval of length a_s on the beam axis; the exact
mapping differs from it by the cosine of the flank's inclination to the centre line (about 5 %
shorter on the reference pinion at its pitch point).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from geardyn.faults.spec import SurfacePit

if TYPE_CHECKING:
    from geardyn.geometry.spec import Gear

__all__ = ["contact_width", "pit_face_range", "pit_radii", "pit_y_range"]


def pit_radii(gear: Gear, pit: SurfacePit) -> tuple[float, float]:
    """Lowest and highest flank radius covered by the pit [m] (NaN below the base circle).

    Parameters
    ----------
    gear : geardyn.Gear
        The pitted gear.
    pit : SurfacePit
        The pit.

    Returns
    -------
    (float, float)
        Radii of the pit's two edges along the profile [m]; an edge that would lie below the
        base circle (no involute there) is NaN, which :func:`check_faults` reports.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> pit = geardyn.SurfacePit(gear="pinion", tooth=5, length=1e-3, width=10e-3, depth=0.5e-3)
    >>> from geardyn.faults import pit_radii
    >>> low, high = pit_radii(pinion, pit)
    >>> low < pinion.pitch_radius < high   # centred on the pitch point by default
    True
    """
    r_b = float(gear.base_radius)
    r_c = float(gear.pitch_radius if pit.center_radius is None else pit.center_radius)
    s_c = (r_c**2 - r_b**2) / (2.0 * r_b)  # arc length of the involute from the base circle
    s = np.array([s_c - 0.5 * pit.length, s_c + 0.5 * pit.length])
    with np.errstate(invalid="ignore"):
        r = np.sqrt(r_b**2 + 2.0 * r_b * s)
    r = np.where(s >= 0.0, r, np.nan)
    return float(r[0]), float(r[1])


def pit_y_range(gear: Gear, pit: SurfacePit) -> tuple[float, float]:
    """Beam coordinates y [m] of the pit's lower and upper edge: y = r cos(theta(r)).

    Parameters
    ----------
    gear : Gear
        The gear of the pitted tooth.
    pit : SurfacePit
        The pit.

    Returns
    -------
    y_low, y_high : float
        Along the tooth centre line from the gear centre [m].

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> pit = geardyn.SurfacePit(gear="pinion", tooth=5, length=1e-3, width=10e-3, depth=0.5e-3)
    >>> from geardyn.faults import pit_radii, pit_y_range
    >>> low, high = pit_y_range(pinion, pit)
    >>> bool(low < high < pit_radii(pinion, pit)[1])   # y = r cos(theta) < r
    True
    """
    r = np.array(pit_radii(gear, pit))
    return tuple(float(v) for v in r * np.cos(gear.half_angle(r)))  # type: ignore[return-value]


def pit_face_range(gear, pit: SurfacePit) -> tuple[float, float]:
    """Extent of the pit across the face width, from the face z = 0 [m]."""
    centre = 0.5 * float(gear.face_width) if pit.face_center is None else pit.face_center
    return centre - 0.5 * pit.width, centre + 0.5 * pit.width


def contact_width(gear: Gear, faults: Sequence, contact_radius: ArrayLike) -> np.ndarray:
    r"""Face width left for Hertzian contact at each contact radius [m].

    Parameters
    ----------
    gear : geardyn.Gear
        The faulted gear.
    faults : sequence of fault specs
        The faults on the one tooth in contact (cracks and missing teeth leave the width alone).
    contact_radius : array_like
        Radii of the contact point on this gear's flank [m].

    Returns
    -------
    ndarray, same shape as ``contact_radius``
        W - sum of the widths W_s of the pits that contain the contact point [m].

    Notes
    -----
    Seed: while the contact point lies in a pit, the pit's width carries no load, so the Hertz
    stiffness is that of the face width W - W_s.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> pit = geardyn.SurfacePit(gear="pinion", tooth=5, length=1e-3, width=10e-3, depth=0.5e-3)
    >>> from geardyn.faults import contact_width
    >>> contact_width(pinion, [pit], [0.0215, pinion.pitch_radius]).tolist()   # outside, inside
    [0.02, 0.01]
    """
    radius = np.asarray(contact_radius, dtype=float)
    width = np.full(radius.shape, float(gear.face_width))
    for pit in faults:
        if isinstance(pit, SurfacePit):
            low, high = pit_radii(gear, pit)
            width = width - np.where((radius >= low) & (radius <= high), pit.width, 0.0)
    return width
