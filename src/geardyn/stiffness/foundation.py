"""Fillet-foundation (gear body) compliance: the fit of Sainsot, Velex and Duverger (2004)."""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike

from geardyn._errors import GearDesignWarning
from geardyn._validate import require_positive

__all__ = ["FIT_RANGE", "foundation_coefficients", "foundation_compliance"]

# Rows L*, M*, P*, Q*; columns A..F of X* = A/theta_f^2 + B h_fi^2 + C h_fi/theta_f
# + D/theta_f + E h_fi + F  (Sainsot et al. 2004, table 1).
_COEFFICIENTS = np.array(
    [
        [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
        [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
        [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
        [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],
    ]
)

#: Ranges over which the fit was made (h_fi = r_f / r_int and theta_f [rad]).
FIT_RANGE = {"rim_ratio": (1.4, 7.0), "root_half_angle": (0.01, 0.12)}


def foundation_coefficients(root_half_angle: float,
                            rim_ratio: float) -> tuple[float, float, float, float]:
    r"""Coefficients L*, M*, P*, Q* of the fillet-foundation fit.

    Parameters
    ----------
    root_half_angle : float
        theta_f, half angle of the tooth on the root circle [rad].
    rim_ratio : float
        h_fi = r_f / r_int, root radius over bore (rim inner) radius [-].

    Returns
    -------
    tuple of float
        (L*, M*, P*, Q*) [-].

    Warns
    -----
    GearDesignWarning
        Once per call when theta_f or h_fi lies outside the range of the fit
        (``FIT_RANGE``): the polynomial is then extrapolated.

    Notes
    -----
    .. math:: X^* = A/\theta_f^2 + B h_{fi}^2 + C h_{fi}/\theta_f + D/\theta_f + E h_{fi} + F

    References
    ----------
    .. [1] P. Sainsot, P. Velex and O. Duverger, "Contribution of gear body to tooth
       deflections - a new bidimensional analytical formula," J. Mech. Des., vol. 126,
       no. 4, pp. 748-752, 2004. :doi:`10.1115/1.1758252`

    Examples
    --------
    The seed's pinion (theta_f = 0.131 rad, just outside the fit's range, which warns):

    >>> import warnings
    >>> import geardyn
    >>> from geardyn.stiffness import foundation_coefficients
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     coefs = foundation_coefficients(pinion.root_half_angle,
    ...                                     pinion.root_radius / pinion.bore_radius)
    >>> [round(c, 4) for c in coefs]   # L*, M*, P*, Q*
    [6.8812, 1.1883, 2.6739, 0.4766]
    """
    theta = require_positive("root_half_angle", root_half_angle)
    h_fi = require_positive("rim_ratio", rim_ratio)
    outside = []
    for name, value in (("rim_ratio", h_fi), ("root_half_angle", theta)):
        low, high = FIT_RANGE[name]
        if not low <= value <= high:
            outside.append(f"{name} = {value:.4g} (fitted for [{low:g}, {high:g}])")
    if outside:
        # stacklevel 3: point at the caller of foundation_compliance / tooth_compliance
        warnings.warn(
            "fillet-foundation fit of Sainsot et al. (2004) extrapolated: " + ", ".join(outside),
            GearDesignWarning,
            stacklevel=3,
        )
    terms = np.array([1.0 / theta**2, h_fi**2, h_fi / theta, 1.0 / theta, h_fi, 1.0])
    l_star, m_star, p_star, q_star = _COEFFICIENTS @ terms
    return float(l_star), float(m_star), float(p_star), float(q_star)


def foundation_compliance(
    load_angle: ArrayLike,
    load_line_height: ArrayLike,
    root_thickness: float,
    face_width: float,
    youngs_modulus: float,
    root_half_angle: float,
    rim_ratio: float,
):
    r"""Compliance of the gear body under the tooth (fillet-foundation term).

    Parameters
    ----------
    load_angle : float or array_like
        alpha_m, angle between the normal force and the perpendicular to the tooth centre
        line [rad].
    load_line_height : float or array_like
        u_f, distance along the centre line from the root circle to the point where the load
        line crosses the centre line [m].
    root_thickness : float
        S_f = 2 r_f theta_f, tooth thickness on the root circle [m].
    face_width : float
        W [m] (the whole face width: the body is not sliced).
    youngs_modulus : float
        E [Pa] (the effective modulus: E, or E/(1 - nu^2) in plane strain).
    root_half_angle : float
        theta_f [rad].
    rim_ratio : float
        h_fi = r_f / r_int [-].

    Returns
    -------
    float or ndarray
        1/k_f [m/N], shaped like the broadcast of ``load_angle`` and ``load_line_height``.

    Notes
    -----
    .. math:: \frac{1}{k_f} = \frac{\cos^2\alpha_m}{W E}\left[L^*\left(\frac{u_f}{S_f}\right)^2
              + M^*\frac{u_f}{S_f} + P^*(1 + Q^*\tan^2\alpha_m)\right]

    References
    ----------
    .. [1] P. Sainsot, P. Velex and O. Duverger, J. Mech. Des. 126:748-752, 2004.

    Examples
    --------
    A load line crossing the centre line higher up (larger u_f) bends the body more:

    >>> import numpy as np
    >>> from geardyn.stiffness import foundation_compliance
    >>> c = foundation_compliance(np.radians(20.0), np.array([1e-3, 2e-3]), root_thickness=4e-3,
    ...                           face_width=20e-3, youngs_modulus=2.26e11,
    ...                           root_half_angle=0.1, rim_ratio=2.0)
    >>> bool(c[1] > c[0] > 0)
    True
    """
    s_f = require_positive("root_thickness", root_thickness)
    width = require_positive("face_width", face_width)
    modulus = require_positive("youngs_modulus", youngs_modulus)
    l_star, m_star, p_star, q_star = foundation_coefficients(root_half_angle, rim_ratio)
    alpha = np.asarray(load_angle, dtype=float)
    ratio = np.asarray(load_line_height, dtype=float) / s_f
    bracket = l_star * ratio**2 + m_star * ratio + p_star * (1.0 + q_star * np.tan(alpha) ** 2)
    compliance = np.cos(alpha) ** 2 / (width * modulus) * bracket
    return float(compliance) if compliance.ndim == 0 else compliance
