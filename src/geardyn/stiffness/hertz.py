"""Hertzian contact stiffness of one tooth pair (line contact, load independent)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from geardyn._validate import require_in_range, require_positive

__all__ = ["hertz_stiffness"]


def hertz_stiffness(
    contact_width: ArrayLike,
    youngs_modulus: float,
    poisson_ratio: float,
    youngs_modulus_2: float | None = None,
    poisson_ratio_2: float | None = None,
):
    r"""Hertzian contact stiffness of one tooth pair along the line of action.

    Parameters
    ----------
    contact_width : float or array_like
        Length of the contact line W [m] (the face width, or less on a pit).
    youngs_modulus : float
        E of the first gear [Pa].
    poisson_ratio : float
        nu of the first gear [-].
    youngs_modulus_2, poisson_ratio_2 : float, optional
        E [Pa] and nu [-] of the second gear; default: same material as the first.

    Returns
    -------
    float or ndarray
        k_h [N/m], shaped like ``contact_width``.

    Notes
    -----
    Yang and Lin's load-independent linearisation of the line contact of two cylinders:

    .. math:: k_h = \frac{\pi W}{2\,[(1-\nu_1^2)/E_1 + (1-\nu_2^2)/E_2]}
              \;\overset{\text{same material}}{=}\; \frac{\pi E W}{4 (1-\nu^2)}

    It appears exactly once per tooth pair in the pair compliance (user guide, :doc:`/stiffness`).

    References
    ----------
    .. [1] D. C. H. Yang and J. Y. Lin, "Hertzian damping, tooth friction and bending
       elasticity in gear impact dynamics," J. Mech. Transm. Autom. Des., vol. 109, no. 2,
       pp. 189-196, 1987.

    Examples
    --------
    Two steel teeth over a 20 mm face: k_h = pi E W / (4 (1 - nu^2)).

    >>> import math
    >>> from geardyn.stiffness import hertz_stiffness
    >>> k_h = hertz_stiffness(20e-3, 206e9, 0.3)
    >>> math.isclose(k_h, math.pi * 206e9 * 20e-3 / (4 * (1 - 0.3**2)))
    True
    >>> f"{k_h:.4e} N/m"
    '3.5559e+09 N/m'
    """
    e1 = require_positive("youngs_modulus", youngs_modulus)
    nu1 = require_in_range("poisson_ratio", poisson_ratio, 0.0, 0.5, high_open=True)
    e2 = e1 if youngs_modulus_2 is None else require_positive("youngs_modulus_2", youngs_modulus_2)
    nu2 = nu1 if poisson_ratio_2 is None else require_in_range(
        "poisson_ratio_2", poisson_ratio_2, 0.0, 0.5, high_open=True
    )
    width = np.asarray(contact_width, dtype=float)
    if not np.all(np.isfinite(width)) or np.any(width < 0):
        bad = width[~(np.isfinite(width) & (width >= 0))].ravel()[0]
        require_positive("contact_width", float(bad), allow_zero=True)
    compliance_sum = (1.0 - nu1**2) / e1 + (1.0 - nu2**2) / e2
    stiffness = np.pi * width / (2.0 * compliance_sum)
    return float(stiffness) if stiffness.ndim == 0 else stiffness
