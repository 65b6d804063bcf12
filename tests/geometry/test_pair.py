"""GearPair: textbook formulas and an independent Cartesian construction of the line of action."""

import math
import warnings

import numpy as np
import pytest

from geardyn import GearDesignError, GearDesignWarning
from geardyn.geometry import Gear, GearPair

M = 2e-3
ALPHA = math.radians(20.0)


def gear(teeth, shift=0.0, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GearDesignWarning)
        return Gear(teeth, M, 20e-3, profile_shift=shift, **kwargs)


@pytest.fixture(scope="module")
def reference():
    return GearPair(gear(23), gear(84))  # the seed's test rig (REFERENCES section 1)


def test_reference_pair_standard_formulas(reference):
    pair = reference
    # x1 + x2 = 0: standard centre distance (z1 + z2) m / 2 = 107 mm at alpha_w = alpha_0
    assert pair.center_distance == pytest.approx(0.107, rel=1e-14)
    assert pair.working_pressure_angle == pytest.approx(ALPHA, rel=1e-13)
    assert pair.gear_ratio == pytest.approx(84 / 23)
    assert pair.base_pitch == pytest.approx(math.pi * M * math.cos(ALPHA))
    # textbook contact ratio [sqrt(ra1^2 - rb1^2) + sqrt(ra2^2 - rb2^2) - a sin(alpha_w)] / p_b
    ra1, ra2 = 25e-3, 86e-3
    rb1, rb2 = 23e-3 * math.cos(ALPHA), 84e-3 * math.cos(ALPHA)
    eps = (math.sqrt(ra1**2 - rb1**2) + math.sqrt(ra2**2 - rb2**2) - 0.107 * math.sin(ALPHA)) / (
        math.pi * M * math.cos(ALPHA))
    assert pair.contact_ratio == pytest.approx(eps, rel=1e-13)
    assert pair.contact_ratio == pytest.approx(1.71, abs=0.005)  # REFERENCES section 3: ~1.71


def cartesian_line_of_action(pair):
    """Contact entry and exit on the line of action, from circle intersections in the plane.

    Pinion centre at the origin, gear centre at (a, 0); the line of action through the pitch
    point, tangent to both base circles at T1 and T2.
    """
    a, aw = pair.center_distance, pair.working_pressure_angle
    rb1, rb2 = pair.pinion.base_radius, pair.gear.base_radius
    t1 = rb1 * np.array([math.cos(aw), -math.sin(aw)])
    t2 = np.array([a, 0.0]) + rb2 * np.array([-math.cos(aw), math.sin(aw)])
    d = (t2 - t1) / np.linalg.norm(t2 - t1)

    def crossings(center, radius):  # |t1 + s d - center| = radius
        w = t1 - center
        half_b, c = w @ d, w @ w - radius**2
        root = math.sqrt(half_b**2 - c)
        return -half_b - root, -half_b + root

    s_start = crossings(np.array([a, 0.0]), pair.gear.tip_radius)[0]  # enters on gear tip
    s_end = crossings(np.zeros(2), pair.pinion.tip_radius)[1]  # leaves on pinion tip
    pitch = -t1[1] / d[1]  # where the line crosses the centre line
    return t1, t2, d, s_start, s_end, pitch


@pytest.mark.parametrize(("teeth", "shifts", "extra"), [
    ((23, 84), (0.0, 0.0), 0.0), ((17, 40), (0.3, 0.2), 0.0), ((30, 60), (-0.3, 0.1), 0.0),
    ((23, 84), (0.0, 0.0), 0.3e-3),
])
def test_kinematics_against_cartesian_construction(teeth, shifts, extra):
    tight = GearPair(gear(teeth[0], shifts[0]), gear(teeth[1], shifts[1]))
    pair = GearPair(tight.pinion, tight.gear, center_distance=tight.center_distance + extra)
    t1, t2, d, s_start, s_end, pitch = cartesian_line_of_action(pair)
    assert pair.line_of_action_length == pytest.approx(np.linalg.norm(t2 - t1), rel=1e-13)
    assert pair.contact_start_position == pytest.approx(s_start, abs=1e-15)
    assert pair.contact_end_position == pytest.approx(s_end, abs=1e-15)
    assert pair.pitch_point_position == pytest.approx(pitch, rel=1e-13)
    low1 = np.linalg.norm(t1 + s_start * d)
    low2 = np.linalg.norm(t1 + s_end * d - np.array([pair.center_distance, 0.0]))
    assert pair.pinion_active_radii == pytest.approx((low1, pair.pinion.tip_radius), rel=1e-13)
    assert pair.gear_active_radii == pytest.approx((low2, pair.gear.tip_radius), rel=1e-13)
    # the active profile lies on the involute, above the form circle
    assert pair.pinion_active_radii[0] > pair.pinion.form_radius
    assert pair.gear_active_radii[0] > pair.gear.form_radius


@pytest.mark.parametrize(("teeth", "shifts"), [((17, 40), (0.3, 0.2)), ((30, 60), (-0.3, 0.1)),
                                               ((23, 84), (0.5, 0.5))])
def test_tight_mesh_has_zero_backlash(teeth, shifts):
    # at the tight-mesh distance the two tooth thicknesses on the working circles fill the
    # working circular pitch exactly: s1(rw1) + s2(rw2) = 2 pi rw1 / z1
    pair = GearPair(gear(teeth[0], shifts[0]), gear(teeth[1], shifts[1]))
    rw1 = pair.pinion.base_radius / math.cos(pair.working_pressure_angle)
    rw2 = pair.gear.base_radius / math.cos(pair.working_pressure_angle)
    assert rw1 + rw2 == pytest.approx(pair.center_distance, rel=1e-13)
    filled = pair.pinion.tooth_thickness(rw1) + pair.gear.tooth_thickness(rw2)
    assert filled == pytest.approx(2 * math.pi * rw1 / teeth[0], rel=1e-12)


def test_larger_centre_distance_opens_backlash_and_lowers_contact_ratio(reference):
    pair = GearPair(reference.pinion, reference.gear, center_distance=0.1075)
    # cos(alpha_w) = a0 cos(alpha_0) / a
    assert math.cos(pair.working_pressure_angle) == pytest.approx(
        0.107 * math.cos(ALPHA) / 0.1075, rel=1e-14)
    rw1 = pair.pinion.base_radius / math.cos(pair.working_pressure_angle)
    rw2 = pair.gear.base_radius / math.cos(pair.working_pressure_angle)
    backlash = (2 * math.pi * rw1 / 23 - pair.pinion.tooth_thickness(rw1)
                - pair.gear.tooth_thickness(rw2))
    # textbook, first order in the opening da = 0.5 mm: circumferential backlash 2 da tan(alpha);
    # the exact value lies between the forms with alpha_0 and with alpha_w (0.364 .. 0.378 mm)
    assert 2 * 0.5e-3 * math.tan(ALPHA) < backlash < 2 * 0.5e-3 * math.tan(
        pair.working_pressure_angle)
    assert pair.contact_ratio < reference.contact_ratio


def test_pair_rejects_bad_designs(reference):
    p, g = reference.pinion, reference.gear
    with pytest.raises(GearDesignError, match=r"gear.module must equal pinion.module = 0.002 m"):
        GearPair(p, Gear(84, 2.5e-3, 20e-3))
    with pytest.raises(GearDesignError, match=r"gear.pressure_angle_deg must equal pinion"):
        GearPair(p, Gear(84, M, 20e-3, pressure_angle_deg=25.0, tip_radius_coef=0.3))
    with pytest.raises(GearDesignError, match=r"center_distance must be in \[0.107, 0.214\] m; got "
                                              r"0.106"):
        GearPair(p, g, center_distance=0.106)
    with pytest.raises(GearDesignError, match=r"contact_ratio must be >= 1; got 0.78"):
        GearPair(p, g, center_distance=0.109)
    with pytest.raises(GearDesignError, match=r"gear must be a geardyn.Gear; got str"):
        GearPair(p, "gear")


def test_pair_rejects_interference_and_tip_root_contact():
    # the gear tip meets the pinion below its form circle (17 teeth, x = 0.3, long gear addendum)
    with pytest.raises(GearDesignError, match=r"interference: the gear tip meets the pinion "
                                              r"fillet.*form radius 0.01606723\d* m; got 0.01600"):
        GearPair(gear(17, 0.3), gear(100, addendum_coef=1.2, dedendum_coef=1.45,
                                     tip_radius_coef=0.3))
    # 12 teeth against 30: the gear tip passes the pinion's base-circle tangency point T1
    with pytest.raises(GearDesignError, match=r"interference: the gear tip reaches beyond the "
                                              r"pinion's base circle"):
        GearPair(gear(12), gear(30))
    # large positive shifts at the tight-mesh distance: the pinion tip hits the gear root
    with pytest.raises(GearDesignError, match=r"radial clearance between the pinion tip and the "
                                              r"gear root circle must be >= 0 m; got -0.000112"):
        GearPair(gear(30, 1.0), gear(30, 1.0))
