"""ISO 6336-1 (method B) tooth stiffness: the industrial cross-check of the TVMS.

``geardyn.iso6336`` is this module: ``geardyn.iso6336.method_b(pair)`` gives c' and
c_gamma_alpha of a spur pair; the pure functions below give each factor.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

from geardyn._errors import GearDesignWarning
from geardyn._validate import require_in_range, require_instance, require_positive, require_real
from geardyn.geometry.spec import GearPair

__all__ = [
    "IsoStiffness",
    "basic_rack_factor",
    "method_b",
    "single_pair_flexibility",
]

# ISO 6336-1:2019, 9.3.2, table: C1..C9 of q' [mm um / N].
_C = (0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182)
_REFERENCE_MODULUS = 206e9  # [Pa] steel, for which the table was established
_GPA_UM = 1e9  # 1 N / (mm um) = 1e9 N / m^2


def single_pair_flexibility(teeth_1: float, teeth_2: float, shift_1: float,
                            shift_2: float) -> float:
    r"""Minimum flexibility q' of a single tooth pair, ISO 6336-1 method B [mm um / N].

    Parameters
    ----------
    teeth_1, teeth_2 : float
        Virtual tooth numbers z_n1 (pinion) and z_n2 (gear) [-]; z for spur gears. An
        internal gear has z_n2 = inf.
    shift_1, shift_2 : float
        Profile shift coefficients x1, x2 [-].

    Returns
    -------
    float
        q' [mm um / N].

    Notes
    -----
    .. math:: q' = C_1 + \frac{C_2}{z_{n1}} + \frac{C_3}{z_{n2}} + C_4 x_1
              + C_5\frac{x_1}{z_{n1}} + C_6 x_2 + C_7\frac{x_2}{z_{n2}} + C_8 x_1^2 + C_9 x_2^2

    References
    ----------
    .. [1] ISO 6336-1:2019, Calculation of load capacity of spur and helical gears - Part 1,
       clause 9 (tooth stiffness parameters c' and c_gamma), method B.

    Examples
    --------
    With zero shifts only C1 + C2/z1 + C3/z2 remain:

    >>> from geardyn.stiffness.iso6336 import single_pair_flexibility
    >>> q = single_pair_flexibility(23, 84, 0.0, 0.0)
    >>> round(q, 6), round(0.04723 + 0.15551 / 23 + 0.25791 / 84, 6)
    (0.057062, 0.057062)
    """
    z1 = require_positive("teeth_1", teeth_1)
    z2 = require_positive("teeth_2", teeth_2)
    x1 = require_real("shift_1", shift_1)
    x2 = require_real("shift_2", shift_2)
    c1, c2, c3, c4, c5, c6, c7, c8, c9 = _C
    return (
        c1 + c2 / z1 + c3 / z2 + c4 * x1 + c5 * x1 / z1 + c6 * x2 + c7 * x2 / z2
        + c8 * x1**2 + c9 * x2**2
    )


def basic_rack_factor(dedendum_coef: float, pressure_angle_deg: float) -> float:
    r"""Basic rack factor C_B of ISO 6336-1 for one gear [-].

    Parameters
    ----------
    dedendum_coef : float
        h_fP / m, dedendum of the basic rack over the module [-] (1.25 for ISO 53 A).
    pressure_angle_deg : float
        alpha_Pn [deg].

    Returns
    -------
    float
        C_B [-].

    Notes
    -----
    .. math:: C_B = [1 + 0.5 (1.2 - h_{fP}/m)]\,[1 - 0.02 (20 - \alpha_{Pn})]

    Examples
    --------
    The ISO 53 rack (h_fP = 1.25 m, 20 deg): C_B = 1 + 0.5 (1.2 - 1.25) = 0.975.

    >>> from geardyn.stiffness.iso6336 import basic_rack_factor
    >>> round(basic_rack_factor(1.25, 20.0), 12)
    0.975
    """
    h_fp = require_positive("dedendum_coef", dedendum_coef)
    alpha = require_in_range("pressure_angle_deg", pressure_angle_deg, 0.0, 45.0, low_open=True)
    return (1.0 + 0.5 * (1.2 - h_fp)) * (1.0 - 0.02 * (20.0 - alpha))


@dataclass(frozen=True)
class IsoStiffness:
    """ISO 6336-1 method B stiffness of a spur pair.

    Attributes
    ----------
    flexibility : float
        q' [mm um / N].
    single_pair_theoretical : float
        c'_th = 1/q' per unit face width [N/m^2].
    single_pair : float
        c' per unit face width [N/m^2].
    mesh : float
        c_gamma_alpha per unit face width [N/m^2].
    face_width : float
        b [m], the smaller of the two face widths.
    contact_ratio : float
        eps_alpha [-].

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> gear = geardyn.Gear(teeth=84, module=2e-3, face_width=20e-3, bore_radius=20e-3)
    >>> pair = geardyn.GearPair(pinion, gear)
    >>> iso = geardyn.iso6336.method_b(pair)
    >>> round(iso.contact_ratio, 4)
    1.7118
    """

    flexibility: float
    single_pair_theoretical: float
    single_pair: float
    mesh: float
    face_width: float
    contact_ratio: float

    @property
    def single_pair_stiffness(self) -> float:
        """c' b: maximum single-pair stiffness [N/m]."""
        return self.single_pair * self.face_width

    @property
    def mesh_stiffness(self) -> float:
        """c_gamma_alpha b: mean mesh stiffness [N/m]."""
        return self.mesh * self.face_width


def method_b(pair: GearPair, *, blank_factor: float = 1.0,
             correction_factor: float = 0.8) -> IsoStiffness:
    r"""c' and c_gamma_alpha of a spur pair by ISO 6336-1 method B.

    Parameters
    ----------
    pair : GearPair
        The pair (pinion = gear 1); spur gears, so z_n = z and beta = 0.
    blank_factor : float
        C_R [-]: 1 for solid disc gears (the default), less for webbed blanks.
    correction_factor : float
        C_M [-]: the theoretical-to-measured correction, 0.8 for solid disc gears.

    Returns
    -------
    IsoStiffness

    Warns
    -----
    GearDesignWarning
        When x1 < x2 or x1 + x2 is outside [-0.5, 2], the range the method states.

    Notes
    -----
    .. math:: c' = \frac{1}{q'} C_M C_R C_B \cos\beta \frac{E}{206\,\mathrm{GPa}}, \qquad
              c_{\gamma\alpha} = c'(0.75\varepsilon_\alpha + 0.25)\ (\times 0.9 \text{ if }
              \varepsilon_\alpha < 1.2)

    C_B is the mean of the two gears' basic rack factors; E is the mean modulus of the pair
    (ISO uses E_equivalent = 2 E1 E2 / (E1 + E2)). The load-level factor for F_t/b < 100 N/mm
    is not applied: the TVMS is load independent.

    References
    ----------
    .. [1] ISO 6336-1:2019, clause 9, method B.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> gear = geardyn.Gear(teeth=84, module=2e-3, face_width=20e-3, bore_radius=20e-3)
    >>> pair = geardyn.GearPair(pinion, gear)
    >>> iso = geardyn.iso6336.method_b(pair)
    >>> round(iso.single_pair * iso.face_width / 1e8, 3), round(iso.mesh * iso.face_width / 1e8, 3)
    (2.734, 4.193)
    """
    require_instance("pair", pair, GearPair, "a geardyn.GearPair")
    c_r = require_positive("blank_factor", blank_factor)
    c_m = require_positive("correction_factor", correction_factor)
    p, g = pair.pinion, pair.gear
    x1, x2 = p.profile_shift, g.profile_shift
    if x1 < x2 or not -0.5 <= x1 + x2 <= 2.0:
        warnings.warn(
            f"ISO 6336-1 method B is stated for x1 >= x2 and -0.5 <= x1 + x2 <= 2; "
            f"got x1 = {x1:g}, x2 = {x2:g}",
            GearDesignWarning,
            stacklevel=2,
        )
    q = single_pair_flexibility(p.teeth, g.teeth, x1, x2)
    c_b = 0.5 * (
        basic_rack_factor(p.dedendum_coef, p.pressure_angle_deg)
        + basic_rack_factor(g.dedendum_coef, g.pressure_angle_deg)
    )
    e1, e2 = p.material.youngs_modulus, g.material.youngs_modulus
    e_equivalent = 2.0 * e1 * e2 / (e1 + e2)
    c_th = _GPA_UM / q
    c_single = c_th * c_m * c_r * c_b * (e_equivalent / _REFERENCE_MODULUS)  # cos(beta) = 1
    eps = float(pair.contact_ratio)
    c_mesh = c_single * (0.75 * eps + 0.25) * (0.9 if eps < 1.2 else 1.0)
    return IsoStiffness(
        flexibility=q,
        single_pair_theoretical=c_th,
        single_pair=c_single,
        mesh=c_mesh,
        face_width=min(p.face_width, g.face_width),
        contact_ratio=eps,
    )
