r"""The trochoidal root fillet cut by the rounded tip of a rack cutter, in tooth coordinates.

The rack cutter (hob in its normal section) has addendum ``h_a0 m`` (``h_a0 = dedendum_coef``),
tip radius ``rho = tip_radius_coef m`` and pressure angle ``alpha_0``; its reference line sits
``x m`` outside the gear's pitch circle (profile shift). The centre of the tip round lies
``a`` below the rolling line and ``b`` from the tooth centre line (user guide, :doc:`/geometry`):

.. math::

    a = (h_{a0} - x) m - \rho, \qquad
    b = \frac{\pi m}{4} + (h_{a0} m - \rho) \tan\alpha_0 + \frac{\rho}{\cos\alpha_0}.

The fillet is the envelope of the round as the rack rolls on the pitch circle (radius ``r``).
Its parameter is ``gamma``, the angle between the fillet normal and the rolling line; the rack
position at which the point is cut is ``phi = (a / tan(gamma) + b) / r`` (gear rotation) and

.. math::

    X(\gamma) = r \sin\varphi - \left(\frac{a}{\sin\gamma} + \rho\right) \cos(\gamma - \varphi),
    \qquad
    Y(\gamma) = r \cos\varphi - \left(\frac{a}{\sin\gamma} + \rho\right) \sin(\gamma - \varphi),

``X`` the distance from the tooth centre line and ``Y`` the coordinate along it [m].
``gamma = pi/2`` is the root circle ``r_f = r - (h_a0 - x) m`` at polar angle ``theta_f = b / r``
(the fillet is tangent to the root circle there); ``gamma = alpha_0`` is cut by the point where
the round meets the straight flank, which generates the involute too: without undercut the fillet
joins the involute there, tangentially. With undercut that point lies beyond the interference
point of the line of action, the trochoid crosses the involute, and the real flank is the inner
envelope: trochoid from the root up to the crossing, involute above it.

The seed paper prints the same curve with x and y swapped; here ``gamma`` is the curve parameter
and the shift enters through ``a``.

References
----------
.. [1] F. L. Litvin and A. Fuentes, *Gear Geometry and Applied Theory*, 2nd ed., Cambridge
   University Press, 2004, sec. 10.5 (rack-cutter generation, fillet).
.. [2] Seed paper, "Research on multi-fault dynamic response of spur gears considering tooth root
   transition curve", transition-curve equations (corrected as in the user guide, :doc:`/geometry`).
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicHermiteSpline
from scipy.optimize import brentq

from geardyn.geometry.involute import involute_half_angle

__all__ = [
    "rack_tip_center",
    "trochoid_point",
    "trochoid_derivative",
    "trochoid_cot_with_derivative",
    "undercut_occurs",
    "form_gamma",
    "FilletArcLength",
]


def rack_tip_center(module, pressure_angle, profile_shift, dedendum_coef, tip_radius_coef):
    r"""Position (a, b) [m] and radius rho [m] of the rack cutter's tip round.

    Parameters
    ----------
    module : float
        Module m [m].
    pressure_angle : float
        Rack pressure angle alpha_0 [rad].
    profile_shift : float
        Profile shift coefficient x [-] (positive: rack moved away from the gear centre).
    dedendum_coef : float
        Cutter addendum coefficient h_a0 = h_a + c [-] (the gear's dedendum).
    tip_radius_coef : float
        Cutter tip radius coefficient rho* [-].

    Returns
    -------
    a, b, rho : float
        a: depth of the round's centre below the rolling line [m]; b: its distance from the
        tooth centre line [m]; rho: tip radius [m].

    Notes
    -----
    .. math:: a = (h_{a0} - x) m - \rho, \quad
              b = \pi m/4 + (h_{a0} m - \rho)\tan\alpha_0 + \rho/\cos\alpha_0
    """
    rho = tip_radius_coef * module
    a = (dedendum_coef - profile_shift) * module - rho
    b = (
        np.pi * module / 4
        + (dedendum_coef * module - rho) * np.tan(pressure_angle)
        + rho / np.cos(pressure_angle)
    )
    return float(a), float(b), float(rho)


def trochoid_point(gamma, pitch_radius, a, b, rho):
    """Tooth coordinates (x, y) [m] of the fillet point of parameter ``gamma`` [rad].

    ``a``, ``b``, ``rho`` [m] from :func:`rack_tip_center`; ``pitch_radius`` r [m]. See the module
    docstring for the equation.
    """
    gamma = np.asarray(gamma, dtype=float)
    phi = (a / np.tan(gamma) + b) / pitch_radius
    arm = a / np.sin(gamma) + rho
    x = pitch_radius * np.sin(phi) - arm * np.cos(gamma - phi)
    y = pitch_radius * np.cos(phi) - arm * np.sin(gamma - phi)
    return x, y


def trochoid_derivative(gamma, pitch_radius, a, b, rho):
    r"""Derivatives (dx/dgamma, dy/dgamma) [m/rad] of :func:`trochoid_point`.

    Notes
    -----
    With ``A = a/sin(gamma) + rho``, ``A' = -a cos(gamma)/sin^2(gamma)`` and
    ``phi' = -a / (r sin^2 gamma)``:

    .. math::

        X' = r\cos\varphi\,\varphi' - A'\cos(\gamma-\varphi)
             + A\sin(\gamma-\varphi)(1-\varphi')

        Y' = -r\sin\varphi\,\varphi' - A'\sin(\gamma-\varphi)
             - A\cos(\gamma-\varphi)(1-\varphi')
    """
    return _trochoid_with_derivative(gamma, pitch_radius, a, b, rho)[2:]


def _trochoid_with_derivative(gamma, pitch_radius, a, b, rho):
    """(x, y, dx/dgamma, dy/dgamma) in one pass (shared trigonometry for Newton steps)."""
    gamma = np.asarray(gamma, dtype=float)
    sin_g, cos_g = np.sin(gamma), np.cos(gamma)
    phi = (a * cos_g / sin_g + b) / pitch_radius
    sin_p, cos_p = np.sin(phi), np.cos(phi)
    dphi = -a / (pitch_radius * sin_g**2)
    arm = a / sin_g + rho
    darm = -a * cos_g / sin_g**2
    s = sin_g * cos_p - cos_g * sin_p  # sin(gamma - phi)
    c = cos_g * cos_p + sin_g * sin_p  # cos(gamma - phi)
    x = pitch_radius * sin_p - arm * c
    y = pitch_radius * cos_p - arm * s
    dx = pitch_radius * cos_p * dphi - darm * c + arm * s * (1 - dphi)
    dy = -pitch_radius * sin_p * dphi - darm * s - arm * c * (1 - dphi)
    return x, y, dx, dy


def trochoid_cot_with_derivative(t, pitch_radius, a, b, rho):
    r"""(x, y, dx/dt, dy/dt) of the fillet in the parameter ``t = cot(gamma)`` [-].

    Same curve as :func:`trochoid_point`, parametrised so that only the two trigonometric
    functions of phi are needed (sin and cos of gamma follow from ``1/sqrt(1 + t^2)``); used by
    the y -> x inversion, where it halves the cost. ``t`` runs from 0 (root circle) to
    ``cot(gamma_G)`` (form point) and y increases with it.

    Notes
    -----
    ``phi = (a t + b)/r``, ``A = a sqrt(1 + t^2) + rho``; ``d gamma/dt = -sin^2(gamma)``,
    ``d phi/dt = a/r``, ``dA/dt = a cos(gamma)``.
    """
    t = np.asarray(t, dtype=float)
    sin_g = 1.0 / np.sqrt(1.0 + t * t)
    cos_g = t * sin_g
    phi = (a * t + b) / pitch_radius
    sin_p, cos_p = np.sin(phi), np.cos(phi)
    arm = a / sin_g + rho
    s = sin_g * cos_p - cos_g * sin_p  # sin(gamma - phi)
    c = cos_g * cos_p + sin_g * sin_p  # cos(gamma - phi)
    dphi = a / pitch_radius
    rate = -sin_g * sin_g - dphi  # d(gamma - phi)/dt
    darm = a * cos_g
    x = pitch_radius * sin_p - arm * c
    y = pitch_radius * cos_p - arm * s
    dx = pitch_radius * cos_p * dphi - darm * c + arm * s * rate
    dy = -pitch_radius * sin_p * dphi - darm * s - arm * c * rate
    return x, y, dx, dy


def undercut_occurs(pitch_radius, pressure_angle, a, rho):
    r"""True when the rack's flank/tip-round junction cuts beyond the interference point.

    Notes
    -----
    The junction lies ``a + rho sin(alpha_0)`` below the rolling line; it generates points on the
    line of action at ``(a + rho sin alpha_0)/sin alpha_0`` from the pitch point. Beyond the
    tangency point with the base circle (``r sin alpha_0`` from the pitch point) the involute is
    undercut:

    .. math:: a + \rho \sin\alpha_0 > r \sin^2\alpha_0

    (for rho* = 0.38 and x = 0 this is the textbook z < 2 h_a*/sin^2(alpha_0) = 17.1).
    """
    return bool(a + rho * np.sin(pressure_angle) > pitch_radius * np.sin(pressure_angle) ** 2)


def form_gamma(teeth, pitch_radius, base_radius, profile_shift, pressure_angle, a, b, rho):
    """Fillet parameter gamma_G [rad] of the fillet/involute junction (the form point).

    Without undercut it is ``alpha_0`` (tangential junction). With undercut it is the first
    crossing of trochoid and involute met when climbing from the root (gamma decreasing from
    pi/2), found by bracketing on a grid and Brent's method on the polar-angle difference.
    """
    if not undercut_occurs(pitch_radius, pressure_angle, a, rho):
        return float(pressure_angle)

    def radius(gamma):
        return float(np.hypot(*trochoid_point(gamma, pitch_radius, a, b, rho)))

    def gap(gamma):
        # polar angle of the trochoid minus that of the involute at the same radius
        x, y = trochoid_point(gamma, pitch_radius, a, b, rho)
        psi = involute_half_angle(np.hypot(x, y), teeth, base_radius, profile_shift,
                                  pressure_angle)
        return np.arctan2(x, y) - psi

    # the involute exists only outside the base circle: search from where the trochoid crosses
    # it (the trochoid's radius grows monotonically from the root towards gamma = alpha_0)
    tol = dict(xtol=1e-15, rtol=4 * np.finfo(float).eps)
    gamma_base = np.pi / 2
    if radius(np.pi / 2) < base_radius:
        gamma_base = brentq(lambda g: radius(g) - base_radius, pressure_angle, np.pi / 2, **tol)
    grid = np.linspace(gamma_base, pressure_angle, 401)
    values = gap(grid)
    above = np.flatnonzero(values >= 0.0)
    if above.size == 0 or above[0] == 0:
        # not met for rack-cut gears: the trochoid enters the base circle region inside the
        # involute and the flank/round junction point lies outside it
        raise RuntimeError("no trochoid/involute crossing found for an undercut gear")
    i = int(above[0])
    return float(brentq(gap, grid[i], grid[i - 1], **tol))


class FilletArcLength:
    """Arc length along the fillet from the root circle (gamma = pi/2) to the form point.

    Gauss-Legendre (4 nodes) on each of ``panels`` intervals of gamma gives the cumulative arc
    length to ~1e-14 relative; the inverse s -> gamma is a cubic Hermite spline with the exact
    slope d gamma/ds = 1/|dP/dgamma|, accurate to ~h^4.
    """

    def __init__(self, gamma_form, pitch_radius, a, b, rho, panels=256):
        self._args = (pitch_radius, a, b, rho)
        self.gamma = np.linspace(np.pi / 2, gamma_form, panels + 1)
        nodes, weights = np.polynomial.legendre.leggauss(4)
        half = 0.5 * np.diff(self.gamma)  # negative: gamma decreases towards the form point
        mid = 0.5 * (self.gamma[1:] + self.gamma[:-1])
        g = mid[:, None] + half[:, None] * nodes[None, :]
        pieces = (self._speed(g) * weights).sum(axis=1) * np.abs(half)
        self.length_table = np.concatenate(([0.0], np.cumsum(pieces)))
        self.length = float(self.length_table[-1])
        self._inverse = CubicHermiteSpline(
            self.length_table, self.gamma, -1.0 / self._speed(self.gamma)
        )

    def _speed(self, gamma):
        dx, dy = trochoid_derivative(gamma, *self._args)
        return np.hypot(dx, dy)

    def gamma_at(self, fraction):
        """Fillet parameter [rad] at ``fraction`` (0 root circle, 1 form point) of the length."""
        return self._inverse(np.asarray(fraction, dtype=float) * self.length)
