"""Gear and Material: textbook closed forms, published junction radii, validation messages."""

import math
import pickle
import warnings

import pytest

from geardyn import GearDesignError, GearDesignWarning
from geardyn.geometry import STEEL, Gear, Material
from geardyn.geometry import fillet as fil
from geardyn.geometry import involute as inv

M = 2e-3
ALPHA = math.radians(20.0)


def gear(teeth=23, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GearDesignWarning)
        return Gear(teeth, kwargs.pop("module", M), kwargs.pop("face_width", 20e-3), **kwargs)


def test_steel_and_shear_modulus():
    # REFERENCES section 1 (206 GPa, 0.3, 7850); G = E / (2 (1 + nu)) = 79.23 GPa
    assert (STEEL.youngs_modulus, STEEL.poisson_ratio, STEEL.density) == (206e9, 0.3, 7850.0)
    assert STEEL.shear_modulus == pytest.approx(206e9 / 2.6, rel=1e-15)


@pytest.mark.parametrize(("teeth", "shift"), [(23, 0.0), (84, 0.0), (17, 0.3), (30, -0.3)])
def test_textbook_radii_and_pitch(teeth, shift):
    g = gear(teeth, profile_shift=shift)
    r = teeth * M / 2
    assert g.pitch_radius == pytest.approx(r, rel=1e-15)
    assert g.base_radius == pytest.approx(r * math.cos(ALPHA), rel=1e-15)
    assert g.tip_radius == pytest.approx(r + (1 + shift) * M, rel=1e-15)  # h_a* = 1
    assert g.root_radius == pytest.approx(r - (1.25 - shift) * M, rel=1e-15)  # h_f* = 1.25
    assert g.base_pitch == pytest.approx(math.pi * M * math.cos(ALPHA), rel=1e-15)


@pytest.mark.parametrize("shift", [-0.3, 0.0, 0.3, 0.5])
def test_pitch_circle_tooth_thickness(shift):
    # textbook: s = m (pi/2 + 2 x tan(alpha)) on the pitch circle
    g = gear(30, profile_shift=shift)
    expected = M * (math.pi / 2 + 2 * shift * math.tan(ALPHA))
    assert g.tooth_thickness(g.pitch_radius) == pytest.approx(expected, rel=1e-13)


def test_tooth_thickness_on_base_circle():
    # textbook: s_b = r_b (s / r + 2 inv(alpha)) = m cos(alpha) (pi/2 + z inv(alpha)) for x = 0
    g = gear(23)
    expected = M * math.cos(ALPHA) * (math.pi / 2 + 23 * (math.tan(ALPHA) - ALPHA))
    assert g.tooth_thickness(g.base_radius) == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize(("teeth", "r_form_mm"), [(23, 21.707), (84, 82.184)])
def test_form_radius_matches_published_junction(teeth, r_form_mm):
    # REFERENCES section 2: m = 2 mm, x = 0, standard rack; given to 3 decimals (+-0.5 um)
    assert gear(teeth).form_radius == pytest.approx(r_form_mm * 1e-3, abs=0.5e-6)


@pytest.mark.parametrize(("teeth", "shift", "rho"), [(23, 0, 0.38), (23, 0, 0.25), (84, 0, 0.25),
                                                    (17, 0.3, 0.38), (30, -0.3, 0.25)])
def test_form_radius_closed_form_without_undercut(teeth, shift, rho):
    # the rack's flank/round junction, a + rho sin(alpha) below the rolling line, cuts on the line
    # of action at l = (a + rho sin alpha)/sin alpha from the pitch point:
    # r_G^2 = r_b^2 + (r sin(alpha) - l)^2
    g = gear(teeth, profile_shift=shift, tip_radius_coef=rho)
    r = teeth * M / 2
    depth = (1.25 - shift) * M - rho * M + rho * M * math.sin(ALPHA)
    along = r * math.sin(ALPHA) - depth / math.sin(ALPHA)
    assert not g.undercut
    assert g.form_radius == pytest.approx(math.hypot(r * math.cos(ALPHA), along), rel=1e-13)


def test_fillet_meets_involute_tangentially_without_undercut():
    # G1 junction: same point and same tangent direction at the form point
    g = gear(23)
    f = g._flank
    xf, yf = fil.trochoid_point(g.form_gamma, *f.fil_args)
    xi, yi = inv.involute_point(g.form_radius, *f.inv_args)
    assert (xf, yf) == pytest.approx((xi, yi), abs=1e-15)
    dxf, dyf = fil.trochoid_derivative(g.form_gamma, *f.fil_args)
    dxi, dyi = inv.involute_derivative(g.form_radius, *f.inv_args)
    cross = (dxf * dyi - dyf * dxi) / (math.hypot(dxf, dyf) * math.hypot(dxi, dyi))
    assert abs(cross) < 1e-12


def test_fillet_ends_on_root_circle_tangentially():
    # gamma = pi/2: r_f at polar angle theta_f = b / r, tangent to the root circle
    g = gear(23)
    x, y = g.fillet_point(0.0)
    assert math.hypot(x, y) == pytest.approx(g.root_radius, rel=1e-14)
    assert math.atan2(x, y) == pytest.approx(g.root_half_angle, rel=1e-13)
    # b from REFERENCES section 2 written out
    b = math.pi * M / 4 + (1.25 * M - 0.38 * M) * math.tan(ALPHA) + 0.38 * M / math.cos(ALPHA)
    assert g.root_half_angle == pytest.approx(b / g.pitch_radius, rel=1e-14)
    assert g.root_section_y == pytest.approx(g.root_radius * math.cos(b / g.pitch_radius))
    dx, dy = fil.trochoid_derivative(math.pi / 2, *g._flank.fil_args)
    assert abs(dx * x + dy * y) / (math.hypot(dx, dy) * math.hypot(x, y)) < 1e-12


@pytest.mark.parametrize(("teeth", "undercut"), [(17, True), (18, False)])
def test_undercut_limit_of_the_standard_rack(teeth, undercut):
    # rho* = c*/(1 - sin alpha): the straight flank ends h_a* m below the reference line, so the
    # textbook limit z_min = 2 / sin^2(alpha) = 17.1 applies
    rho = 0.25 / (1 - math.sin(ALPHA))
    assert gear(teeth, tip_radius_coef=rho).undercut is undercut


def test_undercut_warns_once_and_form_radius_above_base():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        g = Gear(12, M, 20e-3)
    messages = [w for w in caught if issubclass(w.category, GearDesignWarning)]
    assert len(messages) == 1
    assert "undercut" in str(messages[0].message)
    # the shift that avoids it: a + rho sin(alpha) = r sin^2(alpha) -> x = 0.2981 (rho* = 0.38)
    assert "profile_shift >= 0.2981" in str(messages[0].message)
    assert g.undercut and g.base_radius < g.form_radius < g.pitch_radius


def test_rim_radius_default_and_given():
    g = gear(23)
    assert g.rim_radius == pytest.approx(g.root_radius / 2)  # documented default
    assert gear(23, bore_radius=8e-3).rim_radius == 8e-3


def test_specs_are_frozen_hashable_picklable():
    g = gear(23)
    with pytest.raises(AttributeError):
        g.teeth = 24
    clone = pickle.loads(pickle.dumps(g))
    assert clone == g and hash(clone) == hash(g)
    assert clone.form_radius == g.form_radius


@pytest.mark.parametrize(("kwargs", "message"), [
    (dict(teeth=3), r"teeth must be an integer in \[5, 10000\]; got 3"),
    (dict(teeth=23.0), r"teeth must be an integer; got 23.0"),
    (dict(module=2.0), r"module must be in \[1e-05, 0.1\] m; got 2.0"),
    (dict(module=0.0), r"module must be in \[1e-05, 0.1\] m; got 0.0"),
    (dict(face_width=-1e-3), r"face_width must be in \[1e-05, 2\] m; got -0.001"),
    (dict(pressure_angle_deg=45), r"pressure_angle_deg must be in \[10, 35\] deg; got 45"),
    (dict(profile_shift=float("nan")), r"profile_shift must be a finite real number; got nan"),
    (dict(addendum_coef=0.0), r"addendum_coef must be in \(0, 2\]; got 0.0"),
    (dict(dedendum_coef=0.9), r"dedendum_coef must be in \(1, 3\]; got 0.9"),
    (dict(tip_radius_coef=0.6), r"tip_radius_coef must be in \[0, 0.47\d*\]; got 0.6 \(the "
                                r"upper bound is the full round tip"),
    (dict(bore_radius=20.5e-3), r"bore_radius must be in \[0.000205, 0.0205\) m; got 0.0205"),
    (dict(bore_radius=0.0), r"bore_radius must be in \[0.000205, 0.0205\) m; got 0.0"),
    (dict(material="steel"), r"material must be a geardyn.Material; got str"),
    (dict(teeth=12, profile_shift=1.0), r"profile_shift must be < 0.8202 for teeth=12.*pointed"),
    (dict(teeth=8, profile_shift=-1.5), r"profile_shift must be > -1.2412 for the tip circle"),
])
def test_gear_rejects_bad_input(kwargs, message):
    kw = dict(teeth=23, module=M, face_width=20e-3) | kwargs
    with pytest.raises(GearDesignError, match=message):
        Gear(**kw)


def test_pointed_tip_limit_is_where_tip_thickness_vanishes():
    # just below the reported limit the tip land is thin but positive
    g = gear(12, profile_shift=0.82)
    assert 0 < g.tooth_thickness(g.tip_radius) < 0.002 * M


@pytest.mark.parametrize(("kwargs", "message"), [
    (dict(youngs_modulus=-1.0), r"youngs_modulus must be in \[1e\+06, 1e\+13\] Pa; got -1.0"),
    (dict(poisson_ratio=0.5), r"poisson_ratio must be in \[0, 0.5\); got 0.5"),
    (dict(density=0.0), r"density must be in \(0, 100000\] kg/m\^3; got 0.0"),
])
def test_material_rejects_bad_input(kwargs, message):
    kw = dict(youngs_modulus=206e9, poisson_ratio=0.3, density=7850.0) | kwargs
    with pytest.raises(GearDesignError, match=message):
        Material(**kw)


def test_radius_and_fraction_ranges_are_checked():
    g = gear(23)
    with pytest.raises(GearDesignError, match=r"radius must be in \[0.0216129303, 0.025\] m"):
        g.tooth_thickness(0.021)
    with pytest.raises(GearDesignError, match=r"fraction must be in \[0, 1\]; got values in"):
        g.fillet_point([0.5, 1.2])
    with pytest.raises(GearDesignError, match=r"gamma must be in"):
        g.trochoid_point(0.1)
