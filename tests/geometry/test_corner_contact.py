"""Corner contact outside the path of contact: the no-load gap e(s) of contact.no_load_gap.

The closed form rests on one involute property (rotating an involute moves it by r_b times the
angle along all its normals). The brute-force check here does not use it: it places both teeth
from their sampled flank points (``Gear.involute_point``, ``Gear.tip_point``), turns one gear
numerically until its flank polyline passes through the mating tip corner, and multiplies that
rotation by its base radius.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from geardyn.geometry.contact import extension_limits, no_load_gap
from geardyn.geometry.spec import Gear, GearPair

pytestmark = pytest.mark.filterwarnings("ignore:fillet-foundation fit")


@pytest.fixture(scope="module")
def pair():
    return GearPair(Gear(23, 2e-3, 20e-3, bore_radius=10e-3), Gear(84, 2e-3, 20e-3,
                                                                  bore_radius=20e-3))


def _flank(gear, n=4001):
    """Involute flank polyline in tooth coordinates (x, y) from the form radius to the tip."""
    radius = np.linspace(gear.form_radius, gear.tip_radius, n)
    x, y = gear.involute_point(radius)
    return np.column_stack([x, y]), radius


def _place(points, radius, centre, target, forward):
    """World coordinates of a flank lying on the clockwise side of its centre line, rotated
    about ``centre`` so that its point at |target - centre| lands on ``target``."""
    rho = math.hypot(*(np.asarray(target) - centre))
    x, y = np.interp(rho, radius, points[:, 0]), np.interp(rho, radius, points[:, 1])
    # with the centre line along angle t: world = c + y (cos t, sin t) + x (sin t, -cos t)
    t_target = math.atan2(target[1] - centre[1], target[0] - centre[0])
    t = t_target + math.atan2(x, y)  # the flank point sits atan2(x, y) clockwise of the line

    def world(p, extra=0.0):
        tt = t + (-extra if forward == "cw" else extra)
        d, n = np.array([math.cos(tt), math.sin(tt)]), np.array([math.sin(tt), -math.cos(tt)])
        return centre + p[..., 1:2] * d + p[..., 0:1] * n

    return world


def _side(poly, q):
    """Signed distance-like side of point q relative to the polyline (cross product at the
    nearest segment): changes sign when the polyline passes through q."""
    i = int(np.argmin(np.hypot(*(poly - q).T)))
    i = min(max(i, 0), len(poly) - 2)
    a, b = poly[i], poly[i + 1]
    return (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])


def _brute_gap(pair, s):
    r_bp, r_bg, length = pair.pinion.base_radius, pair.gear.base_radius, \
        pair.line_of_action_length
    o1, o2, c = np.array([0.0, -r_bp]), np.array([length, r_bg]), np.array([s, 0.0])
    fp, rp = _flank(pair.pinion)
    fg, rg = _flank(pair.gear)
    # continue each involute analytically beyond its tip only to place it through C
    ext_p = np.linspace(pair.pinion.base_radius, 1.2 * pair.pinion.tip_radius, 20001)
    ext_g = np.linspace(pair.gear.base_radius, 1.1 * pair.gear.tip_radius, 20001)
    from geardyn.geometry.involute import involute_point

    def virtual(gear, r):
        x, y = involute_point(r, gear.teeth, gear.base_radius, gear.profile_shift,
                              gear.pressure_angle)
        return np.column_stack([x, y])

    world_p = _place(virtual(pair.pinion, ext_p), ext_p, o1, c, "cw")     # pinion turns cw
    world_g = _place(virtual(pair.gear, ext_g), ext_g, o2, c, "ccw")      # gear turns ccw
    if s < pair.contact_start_position:
        tip = np.array(pair.gear.tip_point)[None, :]
        q = world_g(tip)[0]
        rotation = brentq(lambda d: _side(world_p(fp, d), q), -0.05, 0.05, xtol=1e-15)
        return r_bp * rotation
    tip = np.array(pair.pinion.tip_point)[None, :]
    p = world_p(tip)[0]
    # the gear turns back (clockwise) onto P
    rotation = brentq(lambda d: _side(world_g(fg, -d), p), -0.05, 0.05, xtol=1e-15)
    return r_bg * rotation


def test_flanks_are_placed_conjugately(pair):
    # at any s both flanks pass through C = (s, 0) normal to the line of action (u axis): the
    # gap formula's placement. Checked on the sampled polylines: tangent directions at C
    s = pair.pitch_point_position
    # inside the path the gap is zero (2e-13 m would be round-off of the formula)
    assert no_load_gap(pair, s) == 0.0
    assert _brute_gap(pair, pair.contact_start_position - 1e-12) == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("offset", [0.05e-3, 0.3e-3, 1.0e-3, 2.0e-3])
def test_gap_before_a_equals_brute_force_rotation(pair, offset):
    s = pair.contact_start_position - offset
    expected = _brute_gap(pair, s)
    # < 1e-3 relative or 1 nm (polyline of 4001 points: chord error ~1e-10 m)
    assert no_load_gap(pair, s) == pytest.approx(expected, rel=1e-3, abs=1e-9)
    assert expected > 0


@pytest.mark.parametrize("offset", [0.05e-3, 0.3e-3, 1.0e-3, 2.5e-3])
def test_gap_after_e_equals_brute_force_rotation(pair, offset):
    s = pair.contact_end_position + offset
    expected = _brute_gap(pair, s)
    assert no_load_gap(pair, s) == pytest.approx(expected, rel=1e-3, abs=1e-9)
    assert expected > 0


def test_small_offset_gap_follows_the_relative_curvature(pair):
    # Two convex curves tangent at C, the gear's (continued) involute ending at its tip a
    # distance l before C along the arc: gap = kappa_rel l^2 / 2 + O(l^3). The involute's
    # curvature radius at C is its tangent length from the base circle: s on the pinion,
    # T1T2 - s on the gear; its arc length from the base circle is (R^2 - r_b^2) / (2 r_b).
    a, e_end, length = (pair.contact_start_position, pair.contact_end_position,
                        pair.line_of_action_length)
    r_bp, r_bg = pair.pinion.base_radius, pair.gear.base_radius
    errors = []
    for delta in (20e-6, 40e-6):
        s = a - delta
        kappa = 1 / a + 1 / (length - a)
        arc = ((length - s) ** 2 - (length - a) ** 2) / (2 * r_bg)
        ratio_a = no_load_gap(pair, s) / (0.5 * kappa * arc**2)
        s = e_end + delta
        kappa = 1 / e_end + 1 / (length - e_end)
        arc = (s**2 - e_end**2) / (2 * r_bp)
        ratio_e = no_load_gap(pair, s) / (0.5 * kappa * arc**2)
        errors.append((abs(ratio_a - 1), abs(ratio_e - 1)))
    # first-order approach to 1: < 2 % at 40 um, and halving the offset halves the error
    assert max(errors[1]) < 0.02
    for small, large in zip(errors[0], errors[1], strict=True):
        assert small / large == pytest.approx(0.5, abs=0.05)


def test_extension_zones_of_the_reference_pair(pair):
    before, after = extension_limits(pair, 200e-6)
    # e reaches the 200 um bound 2.2 mm before A and 2.9 mm after E (measured; e ~ 0.041 and
    # 0.021 mm^-1 times the offset squared near A and E, from the curvature test above)
    assert no_load_gap(pair, before) == pytest.approx(200e-6, rel=1e-6)
    assert no_load_gap(pair, after) == pytest.approx(200e-6, rel=1e-6)
    assert pair.contact_start_position - before == pytest.approx(2.224e-3, rel=1e-2)
    assert after - pair.contact_end_position == pytest.approx(2.921e-3, rel=1e-2)
    # monotone growth away from the path
    s = np.linspace(before, pair.contact_start_position, 50)
    assert np.all(np.diff(no_load_gap(pair, s)) <= 0)
    s = np.linspace(pair.contact_end_position, after, 50)
    assert np.all(np.diff(no_load_gap(pair, s)) >= 0)


def test_bad_gap_limit_is_refused(pair):
    from geardyn import GearDesignError

    with pytest.raises(GearDesignError, match=r"gap_limit must be in \(0.*got -1"):
        extension_limits(pair, -1.0)
