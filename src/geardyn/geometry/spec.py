"""Gear specs: material, one rack-cut spur gear, a meshing pair. Frozen and validated once.

All lengths are in metres and angles in radians, except ``pressure_angle_deg``. Tooth coordinates:
``x`` = distance from the tooth centre line, ``y`` = coordinate along the centre line measured
from the gear centre; one flank (x >= 0) is described, the tooth is symmetric.

The flank, from the root circle up: the trochoidal fillet cut by the rack's tip round
(:mod:`geardyn.geometry.fillet`, parameter gamma from pi/2 at the root circle to ``form_gamma``
at the form point), then the involute (:mod:`geardyn.geometry.involute`, parameter = radius,
from ``form_radius`` to ``tip_radius``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import cast

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn._schema import check_fields, spec_field
from geardyn._validate import require_finite_array, require_in_range, require_int
from geardyn.geometry import fillet as _fil
from geardyn.geometry import involute as _inv
from geardyn.geometry._flank import FILLET, INVOLUTE, Flank, ToothProfile

__all__ = ["Material", "STEEL", "Gear", "GearPair", "ToothProfile", "FILLET", "INVOLUTE"]


def _in_range(name, value, low, high, unit, **kwargs):
    """``require_in_range`` with the unit appended to the message."""
    try:
        return require_in_range(name, value, low, high, **kwargs)
    except GearDesignError as exc:
        raise GearDesignError(str(exc).replace("; got", f" {unit}; got", 1)) from None


@dataclass(frozen=True)
class Material:
    """Isotropic linear-elastic material.

    Parameters
    ----------
    youngs_modulus : float
        E [Pa].
    poisson_ratio : float
        nu [-], in [0, 0.5).
    density : float
        rho [kg/m^3].

    Raises
    ------
    GearDesignError
        E outside [1e6, 1e13] Pa, nu outside [0, 0.5), rho outside (0, 1e5] kg/m^3.

    See Also
    --------
    STEEL : E = 206 GPa, nu = 0.3, rho = 7850 kg/m^3, the usual gear steel.

    Examples
    --------
    >>> from geardyn.geometry import Material
    >>> bronze = Material(youngs_modulus=110e9, poisson_ratio=0.34, density=8800.0)
    >>> round(bronze.shear_modulus / 1e9, 2)   # G = E / (2 (1 + nu)) [GPa]
    41.04
    """

    youngs_modulus: float = spec_field(unit="Pa", low=1e6, high=1e13)
    poisson_ratio: float = spec_field(low=0.0, high=0.5, high_open=True)
    density: float = spec_field(unit="kg/m^3", low=0.0, high=1e5, low_open=True)

    def __post_init__(self):
        check_fields(self, units=True)

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)) [Pa]."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))


STEEL = Material(206e9, 0.3, 7850.0)  #: the usual gear steel: E = 206 GPa, nu = 0.3, 7850 kg/m^3


@dataclass(frozen=True)
class Gear:
    """A spur gear cut by a rack cutter (hob) with a rounded tip.

    Parameters
    ----------
    teeth : int
        Number of teeth z, in [5, 10000].
    module : float
        Module m [m], in [1e-5, 0.1].
    face_width : float
        Face width W [m], in [1e-5, 2].
    pressure_angle_deg : float
        Standard (rack) pressure angle alpha_0 [deg], in [10, 35].
    profile_shift : float
        Profile shift coefficient x [-]: the rack's reference line sits x m outside the pitch
        circle.
    addendum_coef : float
        Gear addendum coefficient h_a* [-]; tip radius r + (h_a* + x) m.
    dedendum_coef : float
        Gear dedendum coefficient = cutter addendum h_a0* = h_a* + c* [-]; root radius
        r - (h_a0* - x) m.
    tip_radius_coef : float
        Cutter tip radius rho* = rho / m [-], in [0, rho_max*] (rho_max*: full round tip).
    bore_radius : float or None
        Inner radius of the rim r_int [m], in (0, root_radius). None: ``root_radius / 2``, a solid
        web of half the root radius (the Sainsot foundation fit is made for r_f/r_int in 1.4..7).
    material : Material
        Defaults to :data:`STEEL`.

    Warns
    -----
    GearDesignWarning
        Once, at construction, when the involute is undercut by the rack tip.

    Raises
    ------
    GearDesignError
        Out-of-range numbers, a pointed tip, a root circle at or below zero, a bore at or beyond
        the root circle, an undercut that removes the whole involute.

    Notes
    -----
    Profile (user guide, :doc:`/geometry`): trochoid of the cutter's tip round from the root circle
    (gamma = pi/2) to the form point (gamma = alpha_0 without undercut), involute above it.
    Undercut when ``a + rho sin(alpha_0) > r sin^2(alpha_0)`` (the cutter's flank/round junction
    cuts beyond the interference point); the form point is then the trochoid/involute crossing.

    References
    ----------
    .. [1] F. L. Litvin and A. Fuentes, *Gear Geometry and Applied Theory*, 2nd ed., Cambridge
       University Press, 2004, ch. 10. :doi:`10.1017/CBO9780511547126`
    .. [2] ISO 53:1998, cylindrical gears for general and heavy engineering - standard basic
       rack tooth profile (h_a* = 1, c* = 0.25, rho* = 0.38).

    Examples
    --------
    The seed's pinion (23 teeth, m = 2 mm, ISO 53 rack): the fillet meets the involute above
    the base circle, and the arc thickness on the pitch circle is pi m / 2 for x = 0:

    >>> import math
    >>> from geardyn.geometry import Gear
    >>> pinion = Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> round(pinion.root_radius * 1e3, 3), round(pinion.base_radius * 1e3, 3)
    (20.5, 21.613)
    >>> round(pinion.form_radius * 1e3, 3)
    21.707
    >>> math.isclose(pinion.tooth_thickness(pinion.pitch_radius), math.pi * 2e-3 / 2)
    True
    """

    # 10 um: the finest modules made (ISO 54 stops at 0.05 mm); below, float round-off in
    # radii of order z m and the stiffness integrals stops meaning anything
    teeth: int = spec_field(kind="int", low=5, high=10000)
    module: float = spec_field(unit="m", low=1e-5, high=0.1)
    face_width: float = spec_field(unit="m", low=1e-5, high=2.0)
    pressure_angle_deg: float = spec_field(20.0, unit="deg", low=10.0, high=35.0)
    profile_shift: float = spec_field(0.0, low=-2.0, high=2.0)
    addendum_coef: float = spec_field(1.0, low=0.0, high=2.0, low_open=True)
    # >= addendum_coef (the cutter's addendum covers the mate's tip), checked below
    dedendum_coef: float = spec_field(1.25, low=0.0, high=3.0, low_open=True)
    # <= the full round tip of the rack, checked below
    tip_radius_coef: float = spec_field(0.38, low=0.0)
    # < the root radius, checked below
    bore_radius: float | None = spec_field(None, unit="m", low=0.0, low_open=True,
                                           optional=True)
    material: Material = spec_field(STEEL, kind="spec")
    _flank: Flank = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        set_ = lambda name, value: object.__setattr__(self, name, value)  # noqa: E731
        check_fields(self, ("teeth", "module", "face_width", "pressure_angle_deg",
                            "profile_shift", "addendum_coef"), units=True)
        set_("dedendum_coef", require_in_range(
            "dedendum_coef", self.dedendum_coef, self.addendum_coef, 3.0, low_open=True))
        alpha = math.radians(self.pressure_angle_deg)
        # largest tip round: its centre reaches the rack tooth's centre line (b = pi m / 2)
        rho_max = (math.pi / 4 - self.dedendum_coef * math.tan(alpha)) * math.cos(alpha) / (
            1 - math.sin(alpha))
        try:
            set_("tip_radius_coef", require_in_range(
                "tip_radius_coef", self.tip_radius_coef, 0.0, max(rho_max, 0.0)))
        except GearDesignError as exc:
            raise GearDesignError(
                f"{exc} (the upper bound is the full round tip of a rack with dedendum_coef="
                f"{self.dedendum_coef:g} and pressure_angle_deg={self.pressure_angle_deg:g})"
            ) from None
        if not isinstance(self.material, Material):
            raise GearDesignError(
                f"material must be a geardyn.Material; got {type(self.material).__name__}")
        shift_low = self.dedendum_coef - self.teeth / 2
        if self.profile_shift <= shift_low:
            raise GearDesignError(
                f"profile_shift must be > {shift_low:g} for teeth={self.teeth} (root radius > 0); "
                f"got {self.profile_shift!r}")
        flank = Flank(self)
        set_("_flank", flank)
        self._check_tip()
        flank.finish(self)
        if flank.r_form >= flank.ra:
            raise GearDesignError(
                f"profile_shift={self.profile_shift!r} with teeth={self.teeth}: the undercut "
                f"removes the whole involute (form radius {flank.r_form:.6g} m >= tip radius "
                f"{flank.ra:.6g} m); profile_shift must be >= {self._undercut_free_shift():.4f} "
                "to avoid undercut")
        if self.bore_radius is not None:
            # >= 1 % of the root radius: the Sainsot foundation fit is made for r_f / r_int up to
            # 7 (warned beyond) and its polynomial in r_f / r_int overflows near 1e300
            set_("bore_radius", _in_range("bore_radius", self.bore_radius, 0.01 * flank.rf,
                                          flank.rf, "m", high_open=True))
        if flank.undercut:
            warnings.warn(
                f"Gear(teeth={self.teeth}, profile_shift={self.profile_shift:g}) is undercut: "
                f"the rack tip cuts the involute below radius {flank.r_form:.6g} m (base radius "
                f"{flank.rb:.6g} m); profile_shift >= {self._undercut_free_shift():.4f} avoids it",
                GearDesignWarning, stacklevel=3)

    def __reduce__(self):
        # rebuild from the fields: the derived tables are cheap to recompute and this keeps
        # pickles (Dask, multiprocessing) small; the undercut warning was given once already
        fields = (self.teeth, self.module, self.face_width, self.pressure_angle_deg,
                  self.profile_shift, self.addendum_coef, self.dedendum_coef,
                  self.tip_radius_coef, self.bore_radius, self.material)
        return _rebuild_gear, fields

    def _undercut_free_shift(self) -> float:
        # a + rho sin(alpha) = r sin^2(alpha) solved for x (see fillet.undercut_occurs)
        alpha = math.radians(self.pressure_angle_deg)
        return (self.dedendum_coef - self.tip_radius_coef * (1 - math.sin(alpha))
                - self.teeth / 2 * math.sin(alpha) ** 2)

    def _check_tip(self):
        f = self._flank
        if f.ra <= f.rb:
            limit = f.rb / self.module - self.teeth / 2 - self.addendum_coef
            raise GearDesignError(
                f"profile_shift must be > {limit:.4f} for the tip circle to lie outside the base "
                f"circle; got {self.profile_shift!r}")
        if _inv.involute_half_angle(f.ra, *f.inv_args) > 0:
            return

        def tip_half_angle(shift):
            ra = f.r + (self.addendum_coef + shift) * self.module
            return float(_inv.involute_half_angle(ra, self.teeth, f.rb, shift, f.alpha))

        # the tip half angle falls as the shift grows: step down to bracket the pointed limit
        low = self.profile_shift
        while tip_half_angle(low) <= 0 and low > -2:
            low -= 0.1
        limit = brentq(tip_half_angle, low, self.profile_shift)
        raise GearDesignError(
            f"profile_shift must be < {limit:.4f} for teeth={self.teeth}, addendum_coef="
            f"{self.addendum_coef:g} (the tip is pointed beyond it); got {self.profile_shift!r}")

    # ---- radii, angles, pitches --------------------------------------------------------------
    @property
    def pressure_angle(self) -> float:
        """alpha_0 [rad]."""
        return self._flank.alpha

    @property
    def pitch_radius(self) -> float:
        """r = z m / 2 [m]."""
        return self._flank.r

    @property
    def base_radius(self) -> float:
        """r_b = r cos(alpha_0) [m]."""
        return self._flank.rb

    @property
    def tip_radius(self) -> float:
        """r_a = r + (h_a* + x) m [m]."""
        return self._flank.ra

    @property
    def root_radius(self) -> float:
        """r_f = r - (h_a0* - x) m [m] (cut by the bottom of the rack's tip round)."""
        return self._flank.rf

    @property
    def form_radius(self) -> float:
        """Radius of the fillet/involute junction [m]: the lowest point of the real involute."""
        return self._flank.r_form

    @property
    def form_gamma(self) -> float:
        """Fillet parameter gamma at the form point [rad] (alpha_0 unless undercut)."""
        return self._flank.gamma_g

    @property
    def form_point(self) -> tuple[float, float]:
        """Tooth coordinates (x, y) [m] of the form point."""
        x, y = _fil.trochoid_point(self._flank.gamma_g, *self._flank.fil_args)
        return float(x), float(y)

    @property
    def tip_point(self) -> tuple[float, float]:
        """Tooth coordinates (x, y) [m] of the flank's end on the tip circle."""
        x, y = _inv.involute_point(self._flank.ra, *self._flank.inv_args)
        return float(x), float(y)

    @property
    def base_pitch(self) -> float:
        """p_b = pi m cos(alpha_0) [m]."""
        return math.pi * self.module * math.cos(self._flank.alpha)

    @property
    def root_half_angle(self) -> float:
        """theta_f = b / r [rad]: half angle of the tooth on the root circle."""
        return self._flank.theta_f

    @property
    def root_section_y(self) -> float:
        """y of the root section where the cantilever tooth is clamped, r_f cos(theta_f) [m]."""
        return self._flank.y_root

    @property
    def undercut(self) -> bool:
        """True when the rack tip cuts into the involute (form radius set by the crossing)."""
        return self._flank.undercut

    @property
    def rim_radius(self) -> float:
        """Bore radius used by the stiffness [m]: ``bore_radius``; ``root_radius / 2`` if None."""
        return self._flank.rf / 2 if self.bore_radius is None else self.bore_radius

    # ---- functions of the flank --------------------------------------------------------------
    def _radius_on_involute(self, radius) -> np.ndarray:
        radius = require_finite_array("radius", radius)
        f = self._flank
        tol = 1e-12 * f.ra
        if radius.size and (radius.min() < f.rb - tol or radius.max() > f.ra + tol):
            raise GearDesignError(
                f"radius must be in [{f.rb:.9g}, {f.ra:.9g}] m (base to tip circle); got "
                f"values in [{radius.min():.9g}, {radius.max():.9g}]")
        return np.clip(radius, f.rb, f.ra)

    def half_angle(self, radius: ArrayLike) -> np.ndarray | float:
        """Polar half angle psi(R) [rad] of the tooth on the involute at ``radius`` [m].

        Defined from the base to the tip circle; below ``form_radius`` the real flank is the
        fillet. The equation is in the user guide, :doc:`/geometry`.

        Parameters
        ----------
        radius : float or array_like
            Radius R [m], in [base_radius, tip_radius].

        Returns
        -------
        float or ndarray
            psi(R) [rad], shaped like ``radius``.
        """
        radius = self._radius_on_involute(radius)
        return _inv.involute_half_angle(radius, *self._flank.inv_args)[()]

    def tooth_thickness(self, radius: ArrayLike) -> np.ndarray | float:
        """Arc tooth thickness s(R) = 2 R psi(R) [m] on the involute at ``radius`` [m].

        On the pitch circle it is m (pi/2 + 2 x tan(alpha_0)).

        Parameters
        ----------
        radius : float or array_like
            Radius R [m], in [base_radius, tip_radius].

        Returns
        -------
        float or ndarray
            s(R) [m], shaped like ``radius``.
        """
        radius = self._radius_on_involute(radius)
        return (2 * radius * _inv.involute_half_angle(radius, *self._flank.inv_args))[()]

    def involute_point(self, radius: ArrayLike) -> tuple:
        """Tooth coordinates (x, y) [m] of the involute at ``radius`` [m] (base to tip circle).

        Parameters
        ----------
        radius : float or array_like
            Radius R [m], in [base_radius, tip_radius].

        Returns
        -------
        x, y : float or ndarray
            Distance from the tooth centre line and coordinate along it from the gear centre [m].
        """
        radius = self._radius_on_involute(radius)
        x, y = _inv.involute_point(radius, *self._flank.inv_args)
        return x[()], y[()]

    def trochoid_point(self, gamma: ArrayLike) -> tuple:
        """Tooth coordinates (x, y) [m] of the fillet at parameter ``gamma`` [rad].

        The equations are in the user guide, :doc:`/geometry`.

        Parameters
        ----------
        gamma : float or array_like
            Angle of the fillet normal [rad], in [form_gamma, pi/2]: pi/2 is the root circle,
            ``form_gamma`` the form point.

        Returns
        -------
        x, y : float or ndarray
            Distance from the tooth centre line and coordinate along it [m].
        """
        gamma = require_finite_array("gamma", gamma)
        f = self._flank
        if gamma.size and (gamma.min() < f.gamma_g - 1e-12 or gamma.max() > np.pi / 2 + 1e-12):
            raise GearDesignError(
                f"gamma must be in [{f.gamma_g:.9g}, {np.pi / 2:.9g}] rad (form point to root "
                f"circle); got values in [{gamma.min():.9g}, {gamma.max():.9g}]")
        x, y = _fil.trochoid_point(np.clip(gamma, f.gamma_g, np.pi / 2), *f.fil_args)
        return x[()], y[()]

    def half_thickness(self, y: ArrayLike) -> np.ndarray | float:
        """Half thickness x(y) [m] of the tooth at centre-line coordinate ``y`` [m].

        Vectorised and exact on both segments: cubic Hermite look-up of the segment parameter on
        a table uniform in y, then one Newton step on that parameter (rounding-level error).

        Parameters
        ----------
        y : float or array_like
            Coordinate along the tooth centre line from the gear centre [m], in
            [root_section_y, tip_point[1]].

        Returns
        -------
        float or ndarray
            The half thickness x(y) [m], shaped like ``y``.

        Notes
        -----
        The fillet is tangent to the root circle at the root section, so dx/dy = -cot(theta_f)
        there (steep, not infinite); Newton on gamma stays well conditioned because
        dy/dgamma != 0 along the whole fillet.
        """
        given = require_finite_array("y", y)
        f = self._flank
        tol = 1e-12 * f.ra
        if given.size and (given.min() < f.y_root - tol or given.max() > f.y_tip + tol):
            raise GearDesignError(
                f"y must be in [{f.y_root:.9g}, {f.y_tip:.9g}] m (root section to tip); got "
                f"values in [{given.min():.9g}, {given.max():.9g}]")
        yc = np.clip(given, f.y_root, f.y_tip)
        x = np.empty_like(yc)
        on_fillet = yc <= f.y_form
        x[on_fillet] = f.fillet_x_of_y(yc[on_fillet])[0]
        x[~on_fillet] = f.involute_x_of_y(yc[~on_fillet])[0]
        return x[()]

    def fillet_point(self, fraction: ArrayLike) -> tuple:
        """Tooth coordinates (x, y) [m] at ``fraction`` of the fillet arc length.

        Parameters
        ----------
        fraction : float or array_like
            In [0, 1]: 0 is the root circle (start of the fillet), 1 the form point.

        Returns
        -------
        x, y : float or ndarray
            Distance from the tooth centre line and coordinate along it [m].
        """
        fraction = require_finite_array("fraction", fraction)
        if fraction.size and (fraction.min() < 0 or fraction.max() > 1):
            raise GearDesignError(
                f"fraction must be in [0, 1]; got values in [{fraction.min()!r}, "
                f"{fraction.max()!r}]")
        gamma = np.clip(self._flank.arc.gamma_at(fraction), self._flank.gamma_g, np.pi / 2)
        x, y = _fil.trochoid_point(gamma, *self._flank.fil_args)
        return x[()], y[()]

    @property
    def fillet_length(self) -> float:
        """Arc length of the fillet from the root circle to the form point [m]."""
        return self._flank.arc.length

    def tooth_profile(self, points: int = 200) -> ToothProfile:
        """One flank from the root circle to the tip, ``points`` points in all.

        The fillet is sampled uniformly in arc length, the involute uniformly in radius, each
        with a share of points proportional to its length (at least 8).

        Parameters
        ----------
        points : int, optional
            Number of points, in [16, 1e7].

        Returns
        -------
        ToothProfile
            x, y and the segment (fillet or involute) of each point.
        """
        points = require_int("points", points, 16, 10_000_000)
        f = self._flank
        x_i, y_i = _inv.involute_point(np.array([f.r_form, f.ra]), *f.inv_args)
        involute_length = float(np.hypot(np.diff(x_i), np.diff(y_i))[0])  # chord: share only
        n_fil = int(np.clip(round(points * f.arc.length / (f.arc.length + involute_length)),
                            8, points - 8))
        x_f, y_f = self.fillet_point(np.linspace(0.0, 1.0, n_fil))
        radius = np.linspace(f.r_form, f.ra, points - n_fil + 1)[1:]
        x_v, y_v = _inv.involute_point(radius, *f.inv_args)
        segment = np.r_[np.full(n_fil, FILLET), np.full(radius.size, INVOLUTE)].astype(np.int8)
        return ToothProfile(np.r_[x_f, x_v], np.r_[y_f, y_v], segment)


def _rebuild_gear(*fields) -> Gear:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GearDesignWarning)
        return Gear(*fields)


def _inverse_involute(value: float) -> float:
    """Angle a in [0, pi/2) with tan(a) - a = value (value >= 0)."""
    if value <= 0:
        return 0.0
    return brentq(lambda a: math.tan(a) - a - value, 0.0, math.pi / 2 - 1e-12, xtol=1e-15)


@dataclass(frozen=True)
class GearPair:
    r"""A pinion meshing with a gear (external spur pair).

    Parameters
    ----------
    pinion, gear : Gear
        Same module and pressure angle. The pinion drives; z_gear / z_pinion is the ratio.
    center_distance : float or None
        Operating centre distance a [m]. None: the tight-mesh (zero-backlash) distance given by
        the profile shifts. A larger value opens backlash and lowers the contact ratio.

    Raises
    ------
    GearDesignError
        Mismatched module or pressure angle, a centre distance below the tight-mesh one, a tip
        reaching the mating root circle, interference of a tip with the mating fillet or below
        the mating base circle, a contact ratio below 1.

    Notes
    -----
    Tight mesh: :math:`\mathrm{inv}\,\alpha_w = \mathrm{inv}\,\alpha_0 + 2 (x_1 + x_2)
    \tan\alpha_0 / (z_1 + z_2)`, :math:`a = (z_1 + z_2) m \cos\alpha_0 / (2 \cos\alpha_w)`;
    given a, :math:`\cos\alpha_w = a_0 \cos\alpha_0 / a` with :math:`a_0 = (z_1 + z_2) m / 2`.
    Positions along the line of action are measured from T1, the tangency point on the pinion's
    base circle: contact starts where the gear tip crosses it,
    :math:`s_A = a \sin\alpha_w - \sqrt{r_{a2}^2 - r_{b2}^2}`, and ends at the pinion tip,
    :math:`s_E = \sqrt{r_{a1}^2 - r_{b1}^2}`; contact ratio :math:`(s_E - s_A) / p_b`.

    Examples
    --------
    The seed's pair: 23/84 teeth at the tight-mesh centre distance (z1 + z2) m / 2 for zero
    shifts, where the working pressure angle is the rack's 20 deg:

    >>> import math
    >>> from geardyn.geometry import Gear, GearPair
    >>> pinion = Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> gear = Gear(teeth=84, module=2e-3, face_width=20e-3, bore_radius=20e-3)
    >>> pair = GearPair(pinion, gear)
    >>> round(pair.center_distance * 1e3, 9), round(math.degrees(pair.working_pressure_angle), 9)
    (107.0, 20.0)
    >>> round(pair.contact_ratio, 4)
    1.7118
    """

    pinion: Gear
    gear: Gear
    center_distance: float | None = None
    _alpha_w: float = field(init=False, repr=False, compare=False)  # set in __post_init__

    def __post_init__(self):
        for name in ("pinion", "gear"):
            if not isinstance(getattr(self, name), Gear):
                raise GearDesignError(
                    f"{name} must be a geardyn.Gear; got {type(getattr(self, name)).__name__}")
        p, g = self.pinion, self.gear
        if not math.isclose(p.module, g.module, rel_tol=1e-12):
            raise GearDesignError(
                f"gear.module must equal pinion.module = {p.module!r} m; got {g.module!r}")
        if not math.isclose(p.pressure_angle_deg, g.pressure_angle_deg, rel_tol=1e-12):
            raise GearDesignError(
                f"gear.pressure_angle_deg must equal pinion.pressure_angle_deg = "
                f"{p.pressure_angle_deg!r}; got {g.pressure_angle_deg!r}")
        alpha0 = p.pressure_angle
        z_sum = p.teeth + g.teeth
        inv_w = math.tan(alpha0) - alpha0 + 2 * (p.profile_shift + g.profile_shift) * math.tan(
            alpha0) / z_sum
        if inv_w <= 0:
            raise GearDesignError(
                f"pinion.profile_shift + gear.profile_shift must be > "
                f"{-(math.tan(alpha0) - alpha0) * z_sum / (2 * math.tan(alpha0)):.4f} "
                f"(working pressure angle > 0); got {p.profile_shift + g.profile_shift!r}")
        a_tight = z_sum * p.module * math.cos(alpha0) / (2 * math.cos(_inverse_involute(inv_w)))
        if self.center_distance is None:
            object.__setattr__(self, "center_distance", a_tight)
        else:
            object.__setattr__(self, "center_distance", _in_range(
                "center_distance", self.center_distance, a_tight * (1 - 1e-12), 2 * a_tight, "m"))
        a = self.center_distance
        alpha_w = math.acos(min(1.0, z_sum * p.module / 2 * math.cos(alpha0) / a))
        object.__setattr__(self, "_alpha_w", alpha_w)
        self._check_mesh()

    def _check_mesh(self):
        p, g, a = self.pinion, self.gear, self.center_distance
        for tip, root in ((p, g), (g, p)):
            clearance = a - tip.tip_radius - root.root_radius
            if clearance < 0:
                raise GearDesignError(
                    f"radial clearance between the {self._name(tip)} tip and the "
                    f"{self._name(root)} root circle must be >= 0 m; got {clearance:.6g} m "
                    f"(lower {self._name(tip)}.addendum_coef or raise center_distance)")
        s_start, s_end = self.contact_start_position, self.contact_end_position
        length = self.line_of_action_length
        if s_start < 0 or s_end > length:
            name, other = ("pinion", "gear") if s_start < 0 else ("gear", "pinion")
            raise GearDesignError(
                f"interference: the {other} tip reaches beyond the {name}'s base circle on the "
                f"line of action (contact from {s_start:.6g} m to {s_end:.6g} m must lie within "
                f"[0, {length:.6g}] m); lower {other}.addendum_coef or raise {name}.profile_shift")
        for name, gear, (low, _) in (("pinion", p, self.pinion_active_radii),
                                     ("gear", g, self.gear_active_radii)):
            if low < gear.form_radius * (1 - 1e-12):
                other = "gear" if name == "pinion" else "pinion"
                raise GearDesignError(
                    f"interference: the {other} tip meets the {name} fillet; the {name}'s lowest "
                    f"contact radius must be >= its form radius {gear.form_radius:.9g} m; got "
                    f"{low:.9g} m (raise {name}.profile_shift or lower {other}.addendum_coef)")
        if self.contact_ratio < 1:
            raise GearDesignError(
                f"contact_ratio must be >= 1; got {self.contact_ratio:.4f} (centre distance "
                f"{a:.6g} m: reduce center_distance or raise the addenda)")

    def _name(self, gear: Gear) -> str:
        return "pinion" if gear is self.pinion else "gear"

    @property
    def working_pressure_angle(self) -> float:
        """alpha_w [rad] at the operating centre distance."""
        return self._alpha_w

    @property
    def base_pitch(self) -> float:
        """p_b = pi m cos(alpha_0) [m] (common to both gears)."""
        return self.pinion.base_pitch

    @property
    def gear_ratio(self) -> float:
        """z_gear / z_pinion [-]."""
        return self.gear.teeth / self.pinion.teeth

    @property
    def line_of_action_length(self) -> float:
        """T1T2 = a sin(alpha_w) [m], between the tangency points on the two base circles."""
        return cast(float, self.center_distance) * math.sin(self._alpha_w)  # set in __post_init__

    @property
    def contact_start_position(self) -> float:
        """s_A [m] from T1: the gear tip meets the pinion's root flank here."""
        g = self.gear
        return self.line_of_action_length - math.sqrt(g.tip_radius**2 - g.base_radius**2)

    @property
    def contact_end_position(self) -> float:
        """s_E [m] from T1: the pinion tip leaves the gear's root flank here."""
        p = self.pinion
        return math.sqrt(p.tip_radius**2 - p.base_radius**2)

    @property
    def pitch_point_position(self) -> float:
        """T1P = r_b1 tan(alpha_w) [m]."""
        return self.pinion.base_radius * math.tan(self._alpha_w)

    @property
    def contact_ratio(self) -> float:
        """Transverse contact ratio (s_E - s_A) / p_b [-]."""
        return (self.contact_end_position - self.contact_start_position) / self.base_pitch

    @property
    def pinion_active_radii(self) -> tuple[float, float]:
        """(start of active profile, tip) radii of the pinion [m]."""
        p = self.pinion
        return math.hypot(p.base_radius, self.contact_start_position), p.tip_radius

    @property
    def gear_active_radii(self) -> tuple[float, float]:
        """(start of active profile, tip) radii of the gear [m]."""
        g = self.gear
        lowest = math.hypot(g.base_radius, self.line_of_action_length - self.contact_end_position)
        return lowest, g.tip_radius
