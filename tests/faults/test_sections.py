"""Cross-sections of faulted teeth against closed forms and independent constructions."""

import numpy as np
import pytest

from geardyn import GearDesignError
from geardyn.faults import (
    MissingTooth,
    RootCrack,
    SurfacePit,
    contact_width,
    crack_slices,
    pit_radii,
    pit_y_range,
    section_breaks,
    strip_section,
    tooth_sections,
)


def _beam_y(gear, n=400):
    return np.linspace(gear.root_section_y, gear.tip_point[1], n)


def test_seed_crack_ends_just_below_root_circle(pinion):
    # REFERENCES section 4: a 45 deg crack of 1 mm from the middle of the reference pinion's
    # fillet "ends slightly below the root circle"; tip = origin - q (sin, cos)(alpha_c)
    x_c, y_c = pinion.fillet_point(0.5)
    cs = crack_slices(pinion, RootCrack())
    q = 1e-3 * np.sqrt(0.5)
    assert cs.tip_x[0] == pytest.approx(x_c - q, abs=1e-15)
    assert cs.tip_y[0] == pytest.approx(y_c - q, abs=1e-15)
    tip_radius = np.hypot(cs.tip_x[0], cs.tip_y[0])
    assert pinion.root_radius - 1e-3 < tip_radius < pinion.root_radius
    assert cs.tip_y[0] < pinion.root_section_y  # so the tip is not a break of the beam
    assert section_breaks(pinion, (RootCrack(),)) == (pytest.approx(cs.region_top_y[0]),)


def test_crack_sections_are_the_seed_formula(pinion):
    # seed: A = (h_x + h_q) W, I = (h_x + h_q)^3 W / 12 where y >= y_q and h_x > h_q, else intact
    crack = RootCrack(depth=1.5e-3, angle_deg=30.0, start=0.8)
    y = _beam_y(pinion)
    h = pinion.half_thickness(y)
    x_c, y_c = pinion.fillet_point(0.8)
    h_q = x_c - 1.5e-3 * np.sin(np.radians(30.0))
    y_q = y_c - 1.5e-3 * np.cos(np.radians(30.0))
    cracked = (y >= y_q) & (h > h_q)
    assert 20 < cracked.sum() < 380  # the test sees both kinds of section
    thickness = np.where(cracked, h + h_q, 2 * h)
    area, inertia, width = tooth_sections(pinion, (crack,), y)
    assert width.tolist() == [20e-3]
    np.testing.assert_allclose(area[0], thickness * 20e-3, rtol=1e-12)
    np.testing.assert_allclose(inertia[0], thickness**3 * 20e-3 / 12, rtol=1e-10)


@pytest.mark.parametrize("gear_name", ["pinion", "gear"])
def test_cracked_region_ends_where_half_thickness_meets_the_tip(pair, gear_name):
    # the upper end y* of the weakened sections solves h_x(y*) = h_q (seed)
    gear = getattr(pair, gear_name)
    cs = crack_slices(gear, RootCrack(gear=gear_name, depth=1e-3, depth_end=0.2e-3, slices=7))
    assert gear.half_thickness(cs.region_top_y) == pytest.approx(cs.tip_x, abs=1e-13)
    seed = crack_slices(gear, RootCrack(gear=gear_name))
    expected = [y for y in (seed.tip_y[0], seed.region_top_y[0]) if y > gear.root_section_y]
    assert section_breaks(gear, (RootCrack(gear=gear_name),)) == pytest.approx(sorted(expected))


def test_uniform_depth_sliced_equals_unsliced(pinion):
    # slicing is exact when every slice has the same depth: areas and inertias add up
    y = _beam_y(pinion, 200)
    one = tooth_sections(pinion, (RootCrack(),), y)
    sliced = tooth_sections(pinion, (RootCrack(depth_end=1e-3, slices=8),), y)
    assert sliced[2].shape == (8,) and sliced[2].sum() == pytest.approx(20e-3, rel=1e-14)
    np.testing.assert_allclose(sliced[0].sum(axis=0), one[0][0], rtol=1e-12)
    np.testing.assert_allclose(sliced[1].sum(axis=0), one[1][0], rtol=1e-12)


def test_partial_crack_keeps_intact_rest_of_face(pinion):
    y = _beam_y(pinion, 50)
    area, inertia, width = tooth_sections(pinion, (RootCrack(depth_end=0.0, face_length=5e-3,
                                                             slices=5),), y)
    np.testing.assert_allclose(width, [1e-3] * 5 + [15e-3], rtol=1e-12)
    h = pinion.half_thickness(y)
    np.testing.assert_allclose(area[-1], 2 * h * 15e-3, rtol=1e-13)
    cs = crack_slices(pinion, RootCrack(depth_end=0.0, face_length=5e-3, slices=5))
    # depth at the slice centres of a linear run-out from 1 mm to 0 over 5 mm
    np.testing.assert_allclose(cs.depth, [0.9e-3, 0.7e-3, 0.5e-3, 0.3e-3, 0.1e-3, 0.0], atol=1e-16)


def test_full_width_pit_is_the_thinner_rectangle(pinion):
    # a pit of full width and depth d leaves the rectangle 2 h_x - d: A and I about its centroid
    pit = SurfacePit(width=20e-3)
    low, high = pit_y_range(pinion, pit)
    y = np.linspace(low, high, 9)[1:-1]
    h = pinion.half_thickness(y)
    area, inertia, _ = tooth_sections(pinion, (pit,), y)
    np.testing.assert_allclose(area[0], (2 * h - 0.5e-3) * 20e-3, rtol=1e-13)
    np.testing.assert_allclose(inertia[0], (2 * h - 0.5e-3) ** 3 * 20e-3 / 12, rtol=1e-11)


def test_pit_loses_the_seed_delta_i(pinion):
    # seed: Delta I = W_s h_s^3/12 + A dA (h_x - h_s/2)^2 / (A - dA), dA = W_s h_s
    pit = SurfacePit()
    low, high = pit_y_range(pinion, pit)
    y = np.array([0.5 * (low + high)])
    h = pinion.half_thickness(y)
    a0, i0 = 2 * h * 20e-3, (2 * h) ** 3 * 20e-3 / 12
    da = 10e-3 * 0.5e-3
    di = 10e-3 * 0.5e-3**3 / 12 + a0 * da * (h - 0.25e-3) ** 2 / (a0 - da)
    area, inertia, _ = tooth_sections(pinion, (pit,), y)
    np.testing.assert_allclose(area[0], a0 - da, rtol=1e-13)
    np.testing.assert_allclose(inertia[0], i0 - di, rtol=1e-11)
    # outside the pit the section is intact
    out = tooth_sections(pinion, (pit,), np.array([low - 1e-5, high + 1e-5]))
    outside = np.array([low - 1e-5, high + 1e-5])
    np.testing.assert_allclose(out[0][0], 2 * pinion.half_thickness(outside) * 20e-3, rtol=1e-14)


def _numerical_section(h, tops, widths, n=200_000):
    """A and I about the centroid by midpoint integration over x in [-h, h]."""
    edges = np.linspace(-h, h, n + 1)
    x, dx = 0.5 * (edges[1:] + edges[:-1]), 2 * h / n
    # material fraction of each cell, so that a strip's end inside a cell is counted exactly
    width_at_x = sum(w * np.clip((t - edges[:-1]) / dx, 0, 1)
                     for w, t in zip(widths, tops, strict=True))
    area = np.sum(width_at_x) * dx
    centre = np.sum(width_at_x * x) * dx / area
    return area, np.sum(width_at_x * (x - centre) ** 2) * dx


def test_crack_and_pit_on_one_sliced_tooth_against_numerical_section(pinion):
    # a non-uniform crack and a pit off the face centre whose profile extents overlap: the
    # strip model per slice against a direct numerical integral of the same material
    crack = RootCrack(depth=1.2e-3, depth_end=0.4e-3, slices=4)
    pit = SurfacePit(center_radius=22.4e-3, length=0.6e-3, width=6e-3, depth=0.3e-3,
                     face_center=4e-3)
    low, high = pit_y_range(pinion, pit)
    cs = crack_slices(pinion, crack)
    y = 0.5 * (low + high)
    assert np.all((cs.tip_y < y) & (y < cs.region_top_y))  # both faults act at this section
    h = float(pinion.half_thickness(y))
    area, inertia, width = tooth_sections(pinion, (crack, pit), np.array([y]))
    for i in range(4):
        z0, z1 = cs.z_edges[i], cs.z_edges[i + 1]
        covered = max(0.0, min(z1, 7e-3) - max(z0, 1e-3))
        top = cs.tip_x[i]
        a, j = _numerical_section(h, [top, min(top, h - 0.3e-3)], [width[i] - covered, covered])
        assert area[i, 0] == pytest.approx(a, rel=1e-6)
        assert inertia[i, 0] == pytest.approx(j, rel=1e-5)


def test_strip_section_of_two_strips_closed_form():
    # two strips of widths 1, 1 and thicknesses 2, 1 on one base: an L-shape; by hand
    # A = 3, centroid at (1*2*1 + 1*1*0.5)/3 = 5/6, I = 8/3 + 1/3 - 3 (5/6)^2 = 11/12
    area, inertia = strip_section([1.0, 1.0], [2.0, 1.0])
    assert area == pytest.approx(3.0, rel=1e-15)
    assert inertia == pytest.approx(11 / 12, rel=1e-14)


def test_pit_extent_is_its_length_along_the_involute(pinion):
    # arc length of the flank between the pit's edges, integrated from the involute points
    pit = SurfacePit(length=1.3e-3, center_radius=23.4e-3)
    r1, r2 = pit_radii(pinion, pit)

    def arc(a, b):
        r = np.linspace(a, b, 4001)
        theta = pinion.half_angle(r)
        return np.sum(np.hypot(np.diff(r * np.sin(theta)), np.diff(r * np.cos(theta))))

    assert arc(r1, r2) == pytest.approx(1.3e-3, rel=1e-6)
    assert arc(r1, 23.4e-3) == pytest.approx(0.65e-3, rel=1e-6)
    y1, y2 = pit_y_range(pinion, pit)
    # the beam-axis extent is shorter than the profile length (flank inclined to the axis)
    assert 0.85 * 1.3e-3 < y2 - y1 < 1.3e-3


def test_contact_width_inside_and_outside_pits(pinion):
    # seed: W - W_s while the contact point lies in the pit; two pits at different radii
    pits = (SurfacePit(), SurfacePit(center_radius=24e-3, width=4e-3, length=0.5e-3))
    radii = np.array([22.0e-3, pinion.pitch_radius, 23.6e-3, 24e-3, 24.5e-3])
    np.testing.assert_allclose(contact_width(pinion, pits + (RootCrack(),), radii),
                               [20e-3, 10e-3, 20e-3, 16e-3, 20e-3], rtol=1e-14)


def test_breaks_hold_pit_edges_and_crack_tip(pinion):
    crack = RootCrack(depth=0.3e-3, start=1.0)  # a short crack from the form point
    pit = SurfacePit()
    cs = crack_slices(pinion, crack)
    breaks = section_breaks(pinion, (crack, pit))
    expected = sorted([cs.tip_y[0], cs.region_top_y[0], *pit_y_range(pinion, pit)])
    np.testing.assert_allclose(breaks, expected, rtol=1e-15)
    assert all(pinion.root_section_y < b < pinion.tip_point[1] for b in breaks)


def test_crack_past_centre_line_thins_the_whole_tooth(pinion):
    # h_q < 0: every section above the tip keeps h_x + h_q > 0 (seed formula, still valid)
    x_c, _ = pinion.fillet_point(0.5)
    depth = (x_c + 0.3e-3) / np.sin(np.radians(45))  # tip 0.3 mm beyond the centre line
    cs = crack_slices(pinion, RootCrack(depth=depth))
    assert cs.tip_x[0] == pytest.approx(-0.3e-3, rel=1e-9) and np.isinf(cs.region_top_y[0])
    y = _beam_y(pinion, 100)
    area, _, _ = tooth_sections(pinion, (RootCrack(depth=depth),), y)
    np.testing.assert_allclose(area[0], (pinion.half_thickness(y) - 0.3e-3) * 20e-3, rtol=1e-12)


def test_pit_inside_a_deeper_crack_removes_nothing_more(pinion):
    # the crack already keeps only h_q < h_x - h_s on the loaded side: the pit's material is
    # gone, so the sections equal those of the crack alone (while the Hertz width still drops)
    x_c, _ = pinion.fillet_point(0.5)
    crack = RootCrack(depth=(x_c + 0.5e-3) / np.sin(np.radians(45)))  # tip 0.5 mm past centre
    pit = SurfacePit(center_radius=24.5e-3, length=0.4e-3, depth=0.3e-3)
    y = np.linspace(*pit_y_range(pinion, pit), 7)
    both, alone = tooth_sections(pinion, (crack, pit), y), tooth_sections(pinion, (crack,), y)
    np.testing.assert_allclose(both[0], alone[0], rtol=1e-14)
    np.testing.assert_allclose(both[1], alone[1], rtol=1e-12)
    assert contact_width(pinion, (crack, pit), 24.5e-3) == pytest.approx(10e-3)


def test_sections_raise_when_the_tooth_is_cut_through(pinion):
    with pytest.raises(GearDesignError, match=r"cut the tooth through at y = .* reduce the crack"):
        tooth_sections(pinion, (RootCrack(depth=4e-3),), _beam_y(pinion, 50))


def test_missing_tooth_leaves_sections_alone(pinion):
    y = _beam_y(pinion, 20)
    area, inertia, width = tooth_sections(pinion, (MissingTooth(),), y)
    np.testing.assert_allclose(area[0], 2 * pinion.half_thickness(y) * 20e-3, rtol=1e-14)
    assert section_breaks(pinion, (MissingTooth(),)) == ()


def test_undercut_tooth_weakens_up_to_the_first_crossing():
    # z = 15 is undercut: the half-thickness has a waist above the fillet, so h_x = h_q may have
    # several roots. "From the crack tip upward while h_x > h_q" (seed) ends at the first one
    import warnings

    from geardyn.geometry.spec import Gear

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        gear = Gear(15, 2e-3, 20e-3)
    assert gear.undercut
    x_c, y_c = gear.fillet_point(0.5)
    # h_q = 1.66 mm lies between the waist (~1.643 mm) and the bulge below the form point
    # (~1.686 mm) of this tooth: three roots of h_x = h_q above the origin
    cs = crack_slices(gear, RootCrack(depth=x_c - 1.66e-3, angle_deg=90.0, start=0.5))
    top = cs.region_top_y[0]
    assert gear.half_thickness(top) == pytest.approx(1.66e-3, abs=1e-13)
    below = np.linspace(y_c, top, 2001)[:-1]
    assert np.all(gear.half_thickness(below) > 1.66e-3)
    above = np.linspace(top, gear.form_point[1], 2001)[1:]
    assert np.any(gear.half_thickness(above) > 1.66e-3)  # the later roots exist, and are not used


def test_uniform_partial_crack_is_two_slices(pinion):
    # face_length without depth_end: a uniform crack over 8 mm and 12 mm of intact face; the
    # cracked slice is the full-face crack scaled by 8/20 (sections are linear in width)
    y = _beam_y(pinion, 40)
    area, inertia, width = tooth_sections(pinion, (RootCrack(face_length=8e-3),), y)
    full = tooth_sections(pinion, (RootCrack(),), y)
    np.testing.assert_allclose(width, [8e-3, 12e-3], rtol=1e-14)
    np.testing.assert_allclose(area[0], full[0][0] * 0.4, rtol=1e-13)
    np.testing.assert_allclose(inertia[0], full[1][0] * 0.4, rtol=1e-13)
    np.testing.assert_allclose(area[1], 2 * pinion.half_thickness(y) * 12e-3, rtol=1e-13)
