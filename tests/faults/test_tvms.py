"""Faults through mesh_stiffness: where in the revolution they act, how they scale, periodicity."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geardyn import mesh_stiffness, tooth_compliance
from geardyn.faults import MissingTooth, RootCrack, SurfacePit, pit_radii

pytestmark = pytest.mark.filterwarnings("ignore:fillet-foundation fit")
E, NU, W = 206e9, 0.3, 20e-3  # reference material and face width (REFERENCES section 1)


@pytest.fixture(scope="module")
def healthy(pair):
    return mesh_stiffness(pair)


def _contact_position(record, tooth):
    """Contact position from T1 [m] of the pair with that pinion tooth, NaN when not in mesh."""
    mine = record.pinion_tooth == tooth
    position = np.where(mine, record.pair_position, 0.0).sum(axis=0)
    return position / np.where(mine.any(axis=0), 1.0, np.nan)


def _pair_of(record, tooth):
    return np.where(record.pinion_tooth == tooth, record.pair_stiffness, 0.0).sum(axis=0)


def test_crack_acts_exactly_over_the_cracked_tooth_pass(pair, healthy):
    # pinion tooth 0 meshes for theta in [0, eps 2 pi / z_p] (roll-angle relation); elsewhere
    # the record must be untouched, and over the whole pass softer (the cracked sections lie
    # between the root and every load point)
    cracked = mesh_stiffness(pair, faults=[RootCrack()])
    change = cracked.total - healthy.total
    end = pair.contact_ratio * 2 * math.pi / 23
    step = cracked.angle[1]
    assert np.all(change[cracked.angle > end + step] == 0.0)
    assert np.all(change[(cracked.angle > step) & (cracked.angle < end - step)] < 0.0)


@settings(max_examples=12, deadline=None)
@given(q=st.floats(0.1e-3, 2.0e-3), gap=st.floats(0.05e-3, 0.5e-3),
       angle_deg=st.floats(20.0, 70.0), start=st.floats(0.0, 1.0))
def test_a_deeper_crack_never_stiffens(pair, q, gap, angle_deg, start):
    # seed model: h_q decreases with q and the weakened region grows, so every section loses
    # (2.5 mm stays below the cut-through depth (h_c + h_tip)/sin(alpha_c) >= 2.6 mm here)
    shallow, deep = (mesh_stiffness(pair, points_per_mesh=40,
                                    faults=[RootCrack(depth=d, angle_deg=angle_deg, start=start)])
                     for d in (q, q + gap))
    assert np.all(deep.total <= shallow.total * (1 + 1e-13))
    assert deep.total.min() < shallow.total.min()


@settings(max_examples=12, deadline=None)
@given(scale=st.lists(st.floats(0.3, 1.0), min_size=3, max_size=3))
def test_a_larger_pit_never_stiffens(pair, scale):
    # a pit contained in another (same centre; length, width, depth each no larger)
    small = SurfacePit(length=1e-3 * scale[0], width=10e-3 * scale[1], depth=0.5e-3 * scale[2])
    k_small, k_big = (mesh_stiffness(pair, points_per_mesh=40, faults=[pit]).total
                      for pit in (small, SurfacePit()))
    assert np.all(k_big <= k_small * (1 + 1e-13))


def test_seed_pit_acts_from_its_lower_edge_with_a_hertz_jump_inside(pair, healthy):
    # contact moves up the pinion flank (from its root); below the pit the beam between root and
    # load point is intact: no change. In the pit the Hertz width is W - W_s (seed): the pair's
    # compliance rises by at least 4 (1 - nu^2)/(pi E) (1/(W - W_s) - 1/W), the Hertz formula
    # (REFERENCES section 3); above the pit only the thinner sections remain
    pitted = mesh_stiffness(pair, faults=[SurfacePit()])
    r1, r2 = pit_radii(pair.pinion, SurfacePit())
    r_b = pair.pinion.base_radius
    s = _contact_position(healthy, 0)  # position on the line of action, s = sqrt(r^2 - r_b^2)
    s1, s2 = math.sqrt(r1**2 - r_b**2), math.sqrt(r2**2 - r_b**2)
    hertz = 4 * (1 - NU**2) / (math.pi * E) * (1 / (W - 10e-3) - 1 / W)
    with np.errstate(divide="ignore", invalid="ignore"):  # inf - inf where tooth 0 is out
        extra = 1 / _pair_of(pitted, 0) - 1 / _pair_of(healthy, 0)

    untouched = np.isnan(s) | (s < s1)
    np.testing.assert_allclose(pitted.total[untouched], healthy.total[untouched], rtol=1e-14)
    in_pit, above = (s >= s1) & (s <= s2), s > s2
    assert in_pit.sum() > 50 and above.sum() > 50
    assert np.all(extra[in_pit] >= hertz * (1 - 1e-9))
    assert np.all((extra[above] > 0) & (extra[above] < 0.5 * hertz))
    # the sudden drop when the contact enters the pit, and the recovery when it leaves
    first_in, first_above = np.argmax(in_pit), np.argmax(above)
    assert extra[first_in] == pytest.approx(hertz, rel=0.02)
    assert extra[first_above - 1] - extra[first_above] == pytest.approx(hertz, rel=0.02)


def test_faults_on_different_teeth_superpose(pair, healthy):
    # pairs are independent springs in parallel: with no pair holding two faulted teeth, the
    # changes add exactly, even for neighbours in double contact (pinion teeth 0 and 1)
    faults = [RootCrack(), SurfacePit(tooth=1), RootCrack(gear="gear", tooth=10, depth=0.7e-3),
              MissingTooth(tooth=15)]
    # the gear fault sets the record to the hunting period, 84 pinion revolutions, over which
    # gear tooth 10 meets every pinion tooth: the angles where one pair holds both faulted
    # teeth are left out
    base = mesh_stiffness(pair, 84, 40)
    record = mesh_stiffness(pair, 84, 40, faults=faults)
    together = record.total - base.total
    alone = sum(mesh_stiffness(pair, 84, 40, faults=[f]).total - base.total for f in faults)
    both = ((record.gear_tooth == 10) & np.isin(record.pinion_tooth, (0, 1, 15))).any(axis=0)
    assert 0 < both.mean() < 0.1
    np.testing.assert_allclose(together[~both], alone[~both], rtol=0, atol=1e-7 * base.mean)


def test_missing_tooth_zones(pair, healthy):
    # seed: the double-contact zones beside the missing tooth's pass become single contact and
    # the zone where it would carry alone has none. Tooth 0 meshes over [0, eps T]; its
    # predecessor leaves at (eps - 1) T, its successor enters at T (T = 2 pi / z_p)
    missing = mesh_stiffness(pair, faults=[MissingTooth()])
    period, eps = 2 * math.pi / 23, pair.contact_ratio
    theta, step = missing.angle, missing.angle[1]
    lost = (theta > (eps - 1) * period + step) & (theta < period - step)
    single = ((theta > step) & (theta < (eps - 1) * period - step)) | (
        (theta > period + step) & (theta < eps * period - step))
    assert np.all(missing.total[lost] == 0.0) and np.all(missing.pairs_in_contact[lost] == 0)
    assert np.all(missing.pairs_in_contact[single] == 1)
    expected = healthy.total - _pair_of(healthy, 0)  # the neighbour alone
    np.testing.assert_allclose(missing.total[single], expected[single], rtol=1e-13)
    # no-contact zone length (2 - eps) T, within one angle step
    assert np.count_nonzero(missing.total == 0.0) * step == pytest.approx((2 - eps) * period,
                                                                          abs=1.01 * step)


def test_pinion_fault_repeats_once_per_pinion_revolution(pair):
    record = mesh_stiffness(pair, revolutions=2, points_per_mesh=60, faults=[RootCrack(tooth=5)])
    first, second = np.split(record.total, 2)
    np.testing.assert_allclose(first, second, rtol=1e-13)
    assert first.min() < 0.99 * first.max()  # the crack's dip is in both halves


def test_gear_fault_repeats_once_per_gear_revolution(pair):
    # gear tooth 3 meshes in pairs k = 3, 87, 171, ... (k-th pair: gear tooth k mod 84), i.e.
    # at pinion angles 2 pi k / 23: one gear revolution (84/23 pinion turns) apart, 23 times in
    # the hunting period of 84 pinion turns (84 x 23 = 1932 meshes)
    revolutions, ppm = 84, 20
    pit = SurfacePit(gear="gear", tooth=3)
    change = (mesh_stiffness(pair, revolutions, ppm, faults=[pit]).total
              - mesh_stiffness(pair, revolutions, ppm).total)
    hit = np.flatnonzero(change < 0)
    runs = np.split(hit, np.flatnonzero(np.diff(hit) > 1) + 1)
    assert len(runs) == 23
    step = 2 * math.pi / 23 / ppm
    for run, k in zip(runs, range(3, 1932, 84), strict=True):
        assert run[0] * step >= 2 * math.pi * k / 23 - step
        assert run[-1] * step <= 2 * math.pi * (k + pair.contact_ratio) / 23 + step
    for run in runs[1:]:
        np.testing.assert_allclose(change[run], change[runs[0]], rtol=1e-9)
    np.testing.assert_allclose(change[runs[2]], change[runs[0]], rtol=1e-9)
    assert (runs[1][0] - runs[0][0]) * step == pytest.approx(2 * math.pi * 84 / 23, abs=step)


def test_sliced_linear_crack_converges_to_the_face_average(pinion):
    # slices in parallel: k_beam = sum_i (w_i / W) k(q_i), a midpoint rule for the face average
    # (1/W) int k(q(z)) dz, here evaluated by 8-point Gauss-Legendre over uniform cracks. Depths
    # 1-2 mm keep the tip below the root section, so k(q) is smooth: error ~ slices^-2
    radii = np.linspace(21.8e-3, 23.5e-3, 3)
    nodes, weights = np.polynomial.legendre.leggauss(8)
    reference = sum(w / 2 / tooth_compliance(pinion, radii, faults=(
        RootCrack(depth=1.5e-3 + 0.5e-3 * x),)).beam for x, w in zip(nodes, weights, strict=True))

    def error(n):
        crack = RootCrack(depth=1e-3, depth_end=2e-3, slices=n)
        return np.abs(1 / tooth_compliance(pinion, radii, faults=(crack,)).beam / reference - 1)

    assert np.all(error(4) / error(8) == pytest.approx(4.0, rel=0.05))
    assert np.all(error(20) < 1e-5)


def test_crack_past_the_centre_line_still_gives_a_smaller_positive_stiffness(pair, healthy):
    # issue 4: a tip beyond the centre line (h_q < 0) keeps h_x + h_q > 0 up to the tip until
    # q = (h_c + h_tip) / sin(alpha_c); the stiffness keeps falling with depth, stays positive
    x_c, _ = pair.pinion.fillet_point(0.5)
    at_centre_line = x_c / math.sin(math.radians(45))
    limit = (x_c + pair.pinion.tip_point[0]) / math.sin(math.radians(45))
    records = [mesh_stiffness(pair, points_per_mesh=60, faults=[RootCrack(depth=q)])
               for q in (0.9 * at_centre_line, at_centre_line + 0.5 * (limit - at_centre_line),
                         0.98 * limit)]
    single = [_pair_of(r, 0).max() for r in records]
    assert single[0] > single[1] > single[2] > 0
    assert np.all(records[2].total > 0)


def _quad_beam_compliance(gear, faults, d, h, alpha):
    """1 / sum_i k_i with each slice's three integrals by adaptive quad (REFERENCES section 3)."""
    from scipy.integrate import quad

    from geardyn.faults import section_breaks, tooth_sections

    e_eff, g_mod = E / (1 - NU**2), E / (2 * (1 + NU))  # plane strain, as the stiffness stage
    y0 = gear.root_section_y
    y_load = y0 + d
    inner = [b for b in (*section_breaks(gear, faults), gear.form_point[1]) if y0 < b < y_load]
    cuts = sorted({y0, y_load, *inner})

    def section(y, j):
        area, inertia, _ = tooth_sections(gear, faults, np.array([y]))
        return area[j, 0], inertia[j, 0]

    def integral(f):
        return sum(quad(f, a, b, epsrel=1e-10, limit=200)[0]
                   for a, b in zip(cuts[:-1], cuts[1:], strict=True))

    stiffness = 0.0
    for j in range(tooth_sections(gear, faults, np.array([y0]))[2].size):
        bend = integral(lambda y, j=j: ((y_load - y) * np.cos(alpha) - h * np.sin(alpha)) ** 2
                        / (e_eff * section(y, j)[1]))
        shear = integral(lambda y, j=j: 1.2 * np.cos(alpha) ** 2 / (g_mod * section(y, j)[0]))
        axial = integral(lambda y, j=j: np.sin(alpha) ** 2 / (e_eff * section(y, j)[0]))
        stiffness += 1 / (bend + shear + axial)
    return 1 / stiffness


@pytest.mark.parametrize("faults", [
    (RootCrack(),),
    (RootCrack(depth=1.8e-3, angle_deg=60.0, start=0.9), SurfacePit(center_radius=22.6e-3)),
    (RootCrack(depth=1.2e-3, depth_end=0.3e-3, slices=3),),
])
def test_faulted_beam_compliance_against_adaptive_quadrature(pinion, faults):
    # the stiffness stage's Gauss grid over the fault sections against adaptive quad split at
    # section_breaks; load geometry d, h, alpha_1 is the healthy tooth's (faults leave it alone)
    fast = tooth_compliance(pinion, np.array([21.9e-3, 22.6e-3, 24.6e-3]), faults=faults)
    for d, h, alpha, beam in zip(fast.d, fast.h, fast.load_angle, fast.beam, strict=True):
        assert beam == pytest.approx(_quad_beam_compliance(pinion, faults, d, h, alpha), rel=1e-6)


def test_mesh_stiffness_checks_the_faults(pair):
    # mesh_stiffness runs check_faults: a bad tooth index is reported before any integration
    import geardyn

    with pytest.raises(geardyn.GearDesignError, match=r"faults\[1\]\.tooth must be an integer "
                                                      r"in \[0, 83\] \(the gear has 84 teeth\)"):
        mesh_stiffness(pair, faults=[RootCrack(), MissingTooth(gear="gear", tooth=84)])
