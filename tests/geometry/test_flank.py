"""Tooth profile, half_thickness(y) and fillet_point: checked against independent constructions."""

import math
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq

from geardyn import GearDesignError, GearDesignWarning
from geardyn.geometry import FILLET, INVOLUTE, Gear
from geardyn.geometry import fillet as fil
from geardyn.geometry import involute as inv

M = 2e-3


def gear(teeth, shift=0.0, rho=0.38):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GearDesignWarning)
        return Gear(teeth, M, 20e-3, profile_shift=shift, tip_radius_coef=rho)


def reference_half_thickness(g, y):
    """x(y) by bracketing root finding on each segment's parameter (independent of the tables)."""
    f = g._flank
    if y <= g.form_point[1]:
        # brackets reach slightly past both ends: y(form), y(root) agree between curves only
        # to rounding
        gamma = brentq(lambda t: fil.trochoid_point(t, *f.fil_args)[1] - y, g.form_gamma - 1e-6,
                       math.pi / 2 + 1e-6, xtol=1e-16, rtol=1e-15)
        return float(fil.trochoid_point(gamma, *f.fil_args)[0])
    radius = brentq(lambda r: inv.involute_point(r, *f.inv_args)[1] - y, g.base_radius,
                    g.tip_radius, xtol=1e-16, rtol=1e-15)
    return float(inv.involute_point(radius, *f.inv_args)[0])


@pytest.mark.parametrize(("teeth", "shift"), [(23, 0.0), (84, 0.0), (12, 0.0), (30, -0.3)])
def test_half_thickness_is_exact_on_both_segments(teeth, shift):
    g = gear(teeth, shift)
    rng = np.random.default_rng(teeth)
    y = rng.uniform(g.root_section_y, g.tip_point[1], 200)
    # include the ends, the form point and the first cell next to the root
    y = np.r_[g.root_section_y, g.root_section_y + 1e-9, g.form_point[1], g.tip_point[1], y]
    x = g.half_thickness(y)
    expected = np.array([reference_half_thickness(g, v) for v in y])
    # rounding-level agreement (1e-15 m = 1e-9 um)
    assert np.max(np.abs(x - expected)) < 1e-15


def test_half_thickness_end_values_and_monotonicity():
    g = gear(23)
    x_root = g.root_radius * math.sin(g.root_half_angle)  # root circle point at theta_f
    assert g.half_thickness(g.root_section_y) == pytest.approx(x_root, abs=1e-16)
    assert g.half_thickness(g.tip_point[1]) == pytest.approx(g.tip_point[0], abs=1e-16)
    # on the pitch circle: half the chord subtending the arc thickness
    xp, yp = g.involute_point(g.pitch_radius)
    assert g.half_thickness(yp) == pytest.approx(g.pitch_radius * math.sin(math.pi / 46), rel=1e-13)
    y = np.linspace(g.root_section_y, g.tip_point[1], 20001)
    assert np.all(np.diff(g.half_thickness(y)) < 0)  # the tooth narrows from root to tip


def test_half_thickness_keeps_shape_and_rejects_outside():
    g = gear(23)
    y = np.full((3, 4), g.form_point[1] + 1e-4)
    assert g.half_thickness(y).shape == (3, 4)
    assert isinstance(g.half_thickness(0.0222), float)
    with pytest.raises(GearDesignError, match=r"y must be in \[0.02032436\d*, 0.0249898\d*\] m"):
        g.half_thickness([0.021, 0.0203])
    with pytest.raises(GearDesignError, match=r"y must be finite everywhere; got .*nan"):
        g.half_thickness([np.nan])


def test_profile_segments_and_ends():
    g = gear(23)
    p = g.tooth_profile(points=300)
    assert p.x.size == p.y.size == p.segment.size == 300
    assert set(np.unique(p.segment)) == {FILLET, INVOLUTE}
    # fillet first, then involute; y increasing; from the root circle to the tip circle
    assert np.all(np.diff(p.segment) >= 0) and np.all(np.diff(p.y) > 0)
    assert p.radius[0] == pytest.approx(g.root_radius, rel=1e-14)
    assert p.radius[-1] == pytest.approx(g.tip_radius, rel=1e-14)
    last_fillet = np.flatnonzero(p.segment == FILLET)[-1]
    assert p.radius[last_fillet] == pytest.approx(g.form_radius, rel=1e-13)
    # involute points follow psi(R)
    on_inv = p.segment == INVOLUTE
    polar = np.arctan2(p.x[on_inv], p.y[on_inv])
    np.testing.assert_allclose(polar, g.half_angle(p.radius[on_inv]), rtol=0, atol=1e-14)


def test_fillet_point_splits_arc_length():
    # independent arc length: a 200001-point polyline of the fillet (error ~1e-11 relative)
    g = gear(23)
    gamma = np.linspace(math.pi / 2, g.form_gamma, 200001)
    x, y = g.trochoid_point(gamma)
    s = np.r_[0.0, np.cumsum(np.hypot(np.diff(x), np.diff(y)))]
    assert g.fillet_length == pytest.approx(s[-1], rel=1e-9)
    for fraction in (0.25, 0.5, 0.9):
        xf, yf = g.fillet_point(fraction)
        k = np.argmin(np.hypot(x - xf, y - yf))
        assert s[k] / s[-1] == pytest.approx(fraction, abs=1e-5)  # polyline spacing 1e-5
    x1, y1 = g.fillet_point(1.0)
    assert (x1, y1) == pytest.approx(g.form_point, abs=1e-15)


def test_profile_csv_round_trip(tmp_path):
    g = gear(23)
    p = g.tooth_profile(points=50)
    path = tmp_path / "tooth.csv"
    p.to_csv(path)
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    np.testing.assert_allclose(data["x_m"], p.x, rtol=1e-12)
    np.testing.assert_allclose(data["radius_m"], p.radius, rtol=1e-12)
    assert list(data["segment"][:1]) == ["fillet"] and data["segment"][-1] == "involute"


@pytest.mark.parametrize("teeth", [23, 84])
def test_half_thickness_slope_at_the_root_is_that_of_the_root_circle(teeth):
    # the fillet is tangent to the root circle at polar angle theta_f: dx/dy = -cot(theta_f)
    # (steep: -7.6 for z = 23, -27.9 for z = 84); one-sided difference, O(h) error ~1e-5
    g = gear(teeth)
    h = 1e-10
    slope = (g.half_thickness(g.root_section_y + h) - g.half_thickness(g.root_section_y)) / h
    assert slope == pytest.approx(-1 / math.tan(g.root_half_angle), rel=1e-4)


def test_profile_points_are_validated():
    with pytest.raises(GearDesignError, match=r"points must be an integer in \[16, 10000000\]"):
        gear(23).tooth_profile(points=5)
