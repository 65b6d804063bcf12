"""Mesh kinematics and the TVMS of pairs: contact ratio, symmetry, ISO 6336, faults."""

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn.geometry.contact import (
    contact_positions,
    gear_contact_radius,
    pinion_contact_radius,
)
from geardyn.geometry.spec import Gear, GearPair
from geardyn.stiffness import iso6336
from geardyn.stiffness.tvms import mesh_stiffness, pair_stiffness_at

pytestmark = pytest.mark.filterwarnings("ignore:fillet-foundation fit")


def test_roll_angle_kinematics_reference_pair(reference_pair):
    # The fraction of the mesh period with two pairs is eps - 1 (eps = 1.7118, REFERENCES 3),
    # so the mean number of pairs in contact is eps, to one grid step (1 / points_per_mesh).
    ms = mesh_stiffness(reference_pair, points_per_mesh=400)
    assert ms.pairs_in_contact.mean() == pytest.approx(reference_pair.contact_ratio, abs=1 / 400)
    assert set(np.unique(ms.pairs_in_contact)) == {1, 2}
    # The contact point runs from the start of active profile to the pinion tip (to one step
    # r_bp dtheta of the grid at the end, which the grid need not hit):
    s = ms.pair_position[np.isfinite(ms.pair_position)]
    step = reference_pair.pinion.base_radius * (2 * math.pi / 23) / 400
    assert s.min() == pytest.approx(reference_pair.contact_start_position, rel=1e-12)
    end = reference_pair.contact_end_position
    assert end - step <= s.max() <= end
    radius = pinion_contact_radius(reference_pair, s.min())
    assert radius == pytest.approx(reference_pair.pinion_active_radii[0], rel=1e-9)
    # ... where the gear's tip touches: sqrt(r_bg^2 + (T1T2 - s_start)^2) = r_a2 = 86 mm
    tip = gear_contact_radius(reference_pair, reference_pair.contact_start_position)
    assert tip == pytest.approx(86e-3, rel=1e-12)


def test_grid_positions_equal_the_roll_angle_relation(reference_pair):
    # Integer-step gather (mesh_grid) against the float formula
    # s_k = s_start + r_bp (theta - 2 pi k / z_p) at the same angles (docs/architecture.md).
    ms = mesh_stiffness(reference_pair, points_per_mesh=37)
    position, k = contact_positions(reference_pair, ms.angle)
    np.testing.assert_allclose(ms.pair_position, position, rtol=1e-11, atol=1e-15)
    occupied = np.isfinite(position)
    np.testing.assert_array_equal(ms.pinion_tooth[occupied], (k % 23)[occupied])
    np.testing.assert_array_equal(ms.gear_tooth[occupied], (k % 84)[occupied])
    # slot 0 is the pair nearest the end of the line of action
    both = occupied.all(axis=0)
    assert np.all(ms.pair_position[0, both] > ms.pair_position[1, both])


def test_tooth_zero_enters_at_theta_zero(reference_pair):
    # Contract: at theta = 0, pinion tooth 0 meets gear tooth 0 at the start of the line.
    ms = mesh_stiffness(reference_pair, points_per_mesh=50)
    at_start = np.isclose(ms.pair_position[:, 0], reference_pair.contact_start_position,
                          rtol=1e-12, atol=0)
    assert at_start.sum() == 1
    slot = int(np.flatnonzero(at_start)[0])
    assert ms.pinion_tooth[slot, 0] == 0 and ms.gear_tooth[slot, 0] == 0


def test_identical_gears_give_stiffness_symmetric_about_pitch_point():
    # Two identical gears: the pair seen from either side is the same, so K(s_P + t) = K(s_P - t).
    pair = GearPair(Gear(25, 2e-3, 20e-3), Gear(25, 2e-3, 20e-3))
    s_p = pair.pitch_point_position
    half = min(s_p - pair.contact_start_position, pair.contact_end_position - s_p)
    t = np.linspace(0.0, half, 9)
    np.testing.assert_allclose(pair_stiffness_at(pair, s_p + t), pair_stiffness_at(pair, s_p - t),
                               rtol=1e-10)


def test_hertz_appears_once_per_pair(reference_pair):
    # 1/K = 1/k_h + sum of the two teeth's compliances (REFERENCES section 3: once, not twice).
    from geardyn.stiffness.hertz import hertz_stiffness
    from geardyn.stiffness.potential_energy import tooth_compliance

    s = reference_pair.pitch_point_position
    k = float(pair_stiffness_at(reference_pair, s))
    c_p = tooth_compliance(reference_pair.pinion, np.hypot(reference_pair.pinion.base_radius, s))
    c_g = tooth_compliance(reference_pair.gear, np.hypot(
        reference_pair.gear.base_radius, reference_pair.line_of_action_length - s))
    expected = 1 / (1 / hertz_stiffness(0.02, 206e9, 0.3) + float(c_p.total + c_g.total))
    assert k == pytest.approx(expected, rel=1e-12)


# Pairs inside the ISO validity range (x1 >= x2, -0.5 <= x1 + x2 <= 2), W = 10 m, bores 5 m and
# 10 m (the reference rig's 10 / 20 mm shafts scaled with the module).
ISO_PAIRS = {
    "reference 23/84": GearPair(Gear(23, 2e-3, 20e-3, bore_radius=10e-3),
                                Gear(84, 2e-3, 20e-3, bore_radius=20e-3)),
    "30/60 m2": GearPair(Gear(30, 2e-3, 20e-3, bore_radius=10e-3),
                         Gear(60, 2e-3, 20e-3, bore_radius=20e-3)),
    "28/70 m2.5 x=+0.2/-0.1": GearPair(
        Gear(28, 2.5e-3, 25e-3, profile_shift=0.2, bore_radius=12.5e-3),
        Gear(70, 2.5e-3, 25e-3, profile_shift=-0.1, bore_radius=25e-3)),
}


@pytest.mark.parametrize("name", list(ISO_PAIRS))
def test_within_15_percent_of_iso6336_method_b(name):
    # ISO 6336-1 method B: c' b against the largest single-pair stiffness, c_gamma_alpha b
    # against the mean TVMS; the method is itself approximate to about +-15 % (REFERENCES 5).
    pair = ISO_PAIRS[name]
    iso = iso6336.method_b(pair)
    ms = mesh_stiffness(pair, points_per_mesh=100)
    assert ms.pair_stiffness.max() == pytest.approx(iso.single_pair_stiffness, rel=0.15)
    assert ms.mean == pytest.approx(iso.mesh_stiffness, rel=0.15)


def test_iso_reference_figures(reference_pair):
    # REFERENCES section 5: c' b ~ 2.73e8 N/m and c_gamma b ~ 4.19e8 N/m for the reference pair.
    iso = iso6336.method_b(reference_pair)
    assert iso.single_pair_stiffness == pytest.approx(2.73e8, rel=2e-3)
    assert iso.mesh_stiffness == pytest.approx(4.19e8, rel=2e-3)


def test_iso_warns_outside_validity():
    pair = GearPair(Gear(30, 2e-3, 20e-3), Gear(60, 2e-3, 20e-3, profile_shift=0.3))
    with pytest.warns(GearDesignWarning, match=r"x1 \+ x2 <= 2; got x1 = 0, x2 = 0.3"):
        iso6336.method_b(pair)


def test_missing_tooth_leaves_no_contact_for_2_minus_eps_mesh_periods(reference_pair):
    # Seed / REFERENCES 4: where the missing tooth would carry alone there is no contact at
    # all; that zone lasts (2 - eps) mesh periods (single-contact share of a period).
    from geardyn.faults import MissingTooth

    ms = mesh_stiffness(reference_pair, points_per_mesh=400, faults=(MissingTooth("pinion", 3),))
    zero = ms.total == 0.0
    expected = (2 - reference_pair.contact_ratio) * 400
    assert zero.sum() == pytest.approx(expected, abs=2)
    assert np.all(ms.pairs_in_contact[zero] == 0)
    # every pair that includes pinion tooth 3 carries nothing; the others are untouched
    healthy = mesh_stiffness(reference_pair, points_per_mesh=400)
    hit = ms.pinion_tooth == 3
    assert np.all(ms.pair_stiffness[hit] == 0.0)
    np.testing.assert_array_equal(ms.pair_stiffness[~hit], healthy.pair_stiffness[~hit])


def test_crack_softens_only_pairs_with_the_cracked_tooth(reference_pair):
    # A root crack removes material from the sections: the cracked tooth's pairs get softer,
    # the other pairs keep the healthy stiffness bit for bit (only faulted teeth recomputed).
    from geardyn.faults import RootCrack

    healthy = mesh_stiffness(reference_pair, points_per_mesh=100)
    cracked = mesh_stiffness(reference_pair, points_per_mesh=100, faults=(RootCrack("pinion", 5),))
    hit = cracked.pinion_tooth == 5
    assert np.all(cracked.pair_stiffness[hit] < healthy.pair_stiffness[hit])
    np.testing.assert_array_equal(cracked.pair_stiffness[~hit], healthy.pair_stiffness[~hit])


def test_bad_options_are_rejected(reference_pair):
    message = r"points_per_mesh must be an integer in \[4, 1000000\]; got 2"
    with pytest.raises(GearDesignError, match=message):
        mesh_stiffness(reference_pair, points_per_mesh=2)
    message = r"elasticity must be one of 'plane_strain', 'plane_stress'; got 'strain'"
    with pytest.raises(GearDesignError, match=message):
        mesh_stiffness(reference_pair, elasticity="strain")


def test_exports(reference_pair):
    ms = mesh_stiffness(reference_pair, points_per_mesh=20)
    ds = ms.to_xarray()
    assert ds["pair_stiffness"].dims == ("slot", "angle")
    assert ds["total"].attrs["units"] == "N/m"
    df = ms.to_pandas()
    np.testing.assert_array_equal(df["total"].to_numpy(), ms.total)
    assert ms.mesh_period_angle == pytest.approx(2 * math.pi / 23)


@st.composite
def _pairs(draw):
    module = draw(st.floats(1e-3, 8e-3))
    z1 = draw(st.integers(14, 60))
    z2 = draw(st.integers(z1, 150))
    alpha = draw(st.sampled_from([17.5, 20.0, 22.5, 25.0]))
    x1 = draw(st.floats(-0.1, 0.6))
    x2 = draw(st.floats(-0.3, x1))
    width = module * draw(st.floats(4.0, 15.0))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", GearDesignWarning)
            pinion = Gear(z1, module, width, pressure_angle_deg=alpha, profile_shift=x1)
            gear = Gear(z2, module, width, pressure_angle_deg=alpha, profile_shift=x2)
            return GearPair(pinion, gear)
    except GearDesignError:  # interference, pointed tip...: not a pair
        assume(False)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(pair=_pairs(), root=st.sampled_from(["trochoid", "simplified"]))
def test_tvms_is_positive_and_finite_over_the_design_space(pair, root):
    # Property: over a sensible design space (REFERENCES 8 design range) every pair stiffness
    # on the active profile is finite and positive, the total never below one pair's.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GearDesignWarning)
        ms = mesh_stiffness(pair, points_per_mesh=24, root=root)
    occupied = ms.pinion_tooth >= 0
    assert np.all(np.isfinite(ms.total))
    assert np.all(ms.pair_stiffness[occupied] > 0)
    assert np.all(ms.pairs_in_contact >= 1)
    # bounded by Hertz alone: no pair stiffer than its contact
    assert ms.pair_stiffness.max() < math.pi * 206e9 * pair.pinion.face_width / (4 * 0.91)


def test_reference_pinion_extrapolates_the_foundation_fit_with_one_warning(reference_pair):
    # The reference pinion has theta_f = b / r = 0.131 rad (REFERENCES 2-3), above the fitted
    # 0.12: a whole TVMS (172 positions per tooth) gives exactly one warning, the gear none.
    assert reference_pair.pinion.root_half_angle == pytest.approx(0.1310, abs=1e-4)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mesh_stiffness(reference_pair, points_per_mesh=100)
    ours = [w for w in caught if issubclass(w.category, GearDesignWarning)]
    assert len(ours) == 1
    assert "root_half_angle = 0.131" in str(ours[0].message)


def test_kinematics_at_an_opened_centre_distance():
    # a = 108.3 mm instead of 107: the working pressure angle grows (cos a_w = a0 cos a0 / a),
    # the contact ratio drops; the roll-angle relation still gives mean pairs = eps, and the
    # line of action T1T2 = a sin(a_w) puts the first contact on the gear tip circle.
    pinion = Gear(23, 2e-3, 20e-3, bore_radius=10e-3)
    gear = Gear(84, 2e-3, 20e-3, bore_radius=20e-3)
    pair = GearPair(pinion, gear, center_distance=108.3e-3)
    alpha_w = math.acos(107e-3 * math.cos(math.radians(20)) / 108.3e-3)
    assert pair.line_of_action_length == pytest.approx(108.3e-3 * math.sin(alpha_w), rel=1e-12)
    ms = mesh_stiffness(pair, points_per_mesh=400)
    assert ms.pairs_in_contact.mean() == pytest.approx(pair.contact_ratio, abs=1 / 400)
    assert pair.contact_ratio < 1.2  # from 1.712: single contact most of the time
    assert set(np.unique(ms.pairs_in_contact)) == {1, 2}
    tip = gear_contact_radius(pair, pair.contact_start_position)
    assert tip == pytest.approx(gear.tip_radius, rel=1e-12)
