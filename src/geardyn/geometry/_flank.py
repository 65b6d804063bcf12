"""The flank of one gear as data: the profile record and the derived geometry behind ``Gear``.

``Flank`` holds what a :class:`~geardyn.geometry.spec.Gear` derives once at construction (radii,
rack-tip constants, form point, y -> x inversion tables, fillet arc length); the Gear's properties
and methods read it. It is private: use the Gear.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from geardyn._errors import GearDesignError
from geardyn.geometry import fillet as _fil
from geardyn.geometry import involute as _inv
from geardyn.geometry._inverse import UniformInverse

__all__ = ["FILLET", "INVOLUTE", "ToothProfile", "Flank"]

FILLET = 0  #: ``ToothProfile.segment`` value of fillet (trochoid) points
INVOLUTE = 1  #: ``ToothProfile.segment`` value of involute points


@dataclass(frozen=True, eq=False)
class ToothProfile:
    """One flank of a tooth in tooth coordinates, root circle to tip, ordered by increasing y.

    Attributes
    ----------
    x : ndarray
        Distance from the tooth centre line [m].
    y : ndarray
        Coordinate along the centre line from the gear centre [m].
    segment : ndarray of int8
        ``FILLET`` (0) or ``INVOLUTE`` (1) for each point. The form point is the last fillet point.

    Examples
    --------
    >>> from geardyn.geometry import FILLET, Gear
    >>> profile = Gear(teeth=23, module=2e-3, face_width=20e-3).tooth_profile(points=100)
    >>> profile.x.shape, bool(profile.segment[0] == FILLET)
    ((100,), True)
    >>> round(float(profile.radius[0]) * 1e3, 6)   # starts on the root circle r_f = 20.5 mm
    20.5
    >>> profile.to_csv("tooth.csv")
    """

    x: np.ndarray
    y: np.ndarray
    segment: np.ndarray

    segment_names = ("fillet", "involute")

    @property
    def radius(self) -> np.ndarray:
        """Distance from the gear centre [m]."""
        return np.hypot(self.x, self.y)

    def to_csv(self, path: str | os.PathLike) -> None:
        """Write ``x_m, y_m, radius_m, segment`` columns (one row per point) to ``path``.

        Parameters
        ----------
        path : str or path-like
            The CSV file to write (overwritten).
        """
        names = np.array(self.segment_names)[self.segment]
        with open(path, "w", encoding="utf-8") as handle:
            handle.write("x_m,y_m,radius_m,segment\n")
            for x, y, r, s in zip(self.x, self.y, self.radius, names, strict=True):
                handle.write(f"{x:.12e},{y:.12e},{r:.12e},{s}\n")


class Flank:
    """Derived geometry of one gear, computed once at construction (private to geardyn)."""

    def __init__(self, gear):
        z, m = gear.teeth, gear.module
        alpha = math.radians(gear.pressure_angle_deg)
        self.alpha = alpha
        self.r = z * m / 2
        self.rb = self.r * math.cos(alpha)
        self.ra = self.r + (gear.addendum_coef + gear.profile_shift) * m
        self.rf = self.r - (gear.dedendum_coef - gear.profile_shift) * m
        self.a, self.b, self.rho = _fil.rack_tip_center(
            m, alpha, gear.profile_shift, gear.dedendum_coef, gear.tip_radius_coef)
        self.inv_args = (z, self.rb, gear.profile_shift, alpha)
        self.fil_args = (self.r, self.a, self.b, self.rho)

    def finish(self, gear):
        """The parts that need a valid (non-pointed) tooth: form point, tables, arc length."""
        self.undercut = _fil.undercut_occurs(self.r, self.alpha, self.a, self.rho)
        self.gamma_g = _fil.form_gamma(gear.teeth, self.r, self.rb, gear.profile_shift,
                                       self.alpha, self.a, self.b, self.rho)
        xg, yg = _fil.trochoid_point(self.gamma_g, *self.fil_args)
        self.r_form = float(np.hypot(xg, yg))
        self.theta_f = self.b / self.r
        self.y_root = self.rf * math.cos(self.theta_f)
        self.y_form = float(yg)
        self.y_tip = float(_inv.involute_point(self.ra, *self.inv_args)[1])
        # y -> x inversions (y increases along both segments: gamma decreasing, R increasing)
        gamma = np.linspace(np.pi / 2, self.gamma_g, 513)
        if np.any(np.diff(_fil.trochoid_point(gamma, *self.fil_args)[1]) <= 0):
            raise GearDesignError(
                f"profile_shift={gear.profile_shift!r} with teeth={gear.teeth}: the undercut "
                "fillet is not single-valued along the tooth centre line; raise profile_shift")
        self.fillet_x_of_y = UniformInverse(
            lambda t: _fil.trochoid_cot_with_derivative(t, *self.fil_args), 0.0,
            1.0 / math.tan(self.gamma_g))
        self.involute_x_of_y = UniformInverse(
            lambda r: _inv._involute_with_derivative(r, *self.inv_args), self.r_form, self.ra)
        self.arc = _fil.FilletArcLength(self.gamma_g, *self.fil_args)
