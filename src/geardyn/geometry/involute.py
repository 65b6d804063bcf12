r"""The involute flank of a rack-cut spur gear, in tooth coordinates.

Tooth coordinates: ``x`` is the distance from the tooth centre line, ``y`` the coordinate along
the centre line measured from the gear centre [m]. One flank is described (x >= 0); the tooth is
symmetric. The involute is parametrised by the radius ``R`` [m] of the point:

.. math::

    \psi(R) = \frac{\pi}{2z} + \frac{2 x_s \tan\alpha_0}{z} + \mathrm{inv}\,\alpha_0
              - \mathrm{inv}\,\alpha_R, \qquad \cos\alpha_R = r_b / R,

    x = R \sin\psi(R), \qquad y = R \cos\psi(R),

with ``inv a = tan a - a``, ``z`` teeth, ``x_s`` the profile shift coefficient and ``alpha_0`` the
standard pressure angle. Because ``d psi / dR = -tan(alpha_R) / R``, the derivatives are simply
``dx/dR = sin psi - cos psi tan alpha_R`` and ``dy/dR = cos psi + sin psi tan alpha_R`` (> 0), so
``y`` is monotone in ``R`` and Newton's method on ``R`` inverts ``y -> x`` quickly
(:mod:`geardyn.geometry._inverse`).

References
----------
.. [1] F. L. Litvin and A. Fuentes, *Gear Geometry and Applied Theory*, 2nd ed., Cambridge
   University Press, 2004, ch. 10 (involute spur gears).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "involute_function",
    "involute_half_angle",
    "involute_point",
    "involute_derivative",
]


def involute_function(angle):
    r"""The involute function ``inv(a) = tan(a) - a`` [rad] of an angle ``a`` [rad]."""
    angle = np.asarray(angle, dtype=float)
    return np.tan(angle) - angle


def involute_half_angle(radius, teeth, base_radius, profile_shift, pressure_angle):
    r"""Polar half angle of the tooth on the involute at ``radius``.

    Parameters
    ----------
    radius : array_like
        Radius R >= base_radius [m].
    teeth : int
        Number of teeth z [-].
    base_radius : float
        Base radius r_b [m].
    profile_shift : float
        Profile shift coefficient x [-].
    pressure_angle : float
        Standard pressure angle alpha_0 [rad].

    Returns
    -------
    ndarray
        psi(R) [rad], the angle between the tooth centre line and the flank point at R.

    Notes
    -----
    .. math:: \psi(R) = \pi/(2z) + 2 x \tan\alpha_0 / z + \mathrm{inv}\,\alpha_0
              - \mathrm{inv}\,\alpha_R, \quad \cos\alpha_R = r_b/R

    The first two terms are half the pitch-circle thickness m (pi/2 + 2 x tan alpha_0) over r.
    """
    radius = np.asarray(radius, dtype=float)
    # tan(alpha_R) from cos(alpha_R) = r_b/R without an arccos (exact at R = r_b)
    tan_alpha = np.sqrt(np.maximum(radius * radius - base_radius**2, 0.0)) / base_radius
    inv_r = tan_alpha - np.arctan(tan_alpha)
    psi0 = (
        np.pi / (2 * teeth)
        + 2 * profile_shift * np.tan(pressure_angle) / teeth
        + float(involute_function(pressure_angle))
    )
    return psi0 - inv_r


def involute_point(radius, teeth, base_radius, profile_shift, pressure_angle):
    """Tooth coordinates (x, y) [m] of the involute point at ``radius`` [m] (see module doc)."""
    radius = np.asarray(radius, dtype=float)
    psi = involute_half_angle(radius, teeth, base_radius, profile_shift, pressure_angle)
    return radius * np.sin(psi), radius * np.cos(psi)


def involute_derivative(radius, teeth, base_radius, profile_shift, pressure_angle):
    r"""Derivatives (dx/dR, dy/dR) [-] of the involute point with respect to its radius.

    Notes
    -----
    From ``d psi/dR = -tan(alpha_R)/R``:
    ``dx/dR = sin psi - cos psi tan alpha_R``, ``dy/dR = cos psi + sin psi tan alpha_R``.
    """
    return _involute_with_derivative(radius, teeth, base_radius, profile_shift,
                                     pressure_angle)[2:]


def _involute_with_derivative(radius, teeth, base_radius, profile_shift, pressure_angle):
    """(x, y, dx/dR, dy/dR) in one pass (shared trigonometry for Newton steps)."""
    radius = np.asarray(radius, dtype=float)
    tan_alpha = np.sqrt(np.maximum(radius * radius - base_radius**2, 0.0)) / base_radius
    psi0 = (
        np.pi / (2 * teeth)
        + 2 * profile_shift * np.tan(pressure_angle) / teeth
        + float(involute_function(pressure_angle))
    )
    psi = psi0 - (tan_alpha - np.arctan(tan_alpha))
    s, c = np.sin(psi), np.cos(psi)
    return radius * s, radius * c, s - c * tan_alpha, c + s * tan_alpha
