"""Tooth compliance on real rack-cut teeth: convergence, independent quadrature, options."""

import numpy as np
import pytest

from geardyn._errors import GearDesignError
from geardyn.geometry.spec import Gear
from geardyn.stiffness.potential_energy import tooth_compliance, tooth_compliance_quad

PINION = Gear(23, 2e-3, 20e-3, bore_radius=10e-3)
GEAR = Gear(84, 2e-3, 20e-3, bore_radius=20e-3)
pytestmark = pytest.mark.filterwarnings("ignore:fillet-foundation fit")


def _radii(gear, n=7):
    return np.linspace(gear.form_radius, gear.tip_radius, n)


@pytest.mark.parametrize("gear", [PINION, GEAR], ids=["z23", "z84"])
@pytest.mark.parametrize("root", ["trochoid", "simplified"])
def test_quadrature_converged(gear, root):
    # Issue 3: refining the grid (Gauss points 8 -> 12, segments doubled) changes every term
    # by less than 0.01 %; measured: < 1e-8.
    radii = _radii(gear)
    coarse = tooth_compliance(gear, radii, root=root)
    fine = tooth_compliance(gear, radii, root=root, gauss_points=12, fillet_segments=12,
                            involute_segments=32)
    for term in ("bending", "shear", "axial"):
        np.testing.assert_allclose(getattr(coarse, term), getattr(fine, term), rtol=1e-6)


@pytest.mark.parametrize("gear", [PINION, GEAR], ids=["z23", "z84"])
def test_matches_adaptive_quadrature_in_y(gear):
    # Independent construction: scipy.integrate.quad of each integrand in y, with the
    # geometry's own half_thickness(y) inversion (no moments, no involute parametrisation).
    radii = np.array([gear.form_radius * 1.0002, gear.pitch_radius, gear.tip_radius])
    fast = tooth_compliance(gear, radii)
    ref = tooth_compliance_quad(gear, radii)
    for term in ("bending", "shear", "axial", "foundation", "load_angle", "d", "h", "u_f"):
        np.testing.assert_allclose(getattr(fast, term), getattr(ref, term), rtol=1e-7)


def test_load_geometry_at_pitch_point():
    # On the pitch circle of a standard gear psi = pi / (2 z) (half the arc thickness pi m / 2),
    # so h = r sin(pi/46) and alpha_1 = 20 deg - pi/46 (REFERENCES section 3).
    r = PINION.pitch_radius
    c = tooth_compliance(PINION, r)
    assert float(c.h) == pytest.approx(r * np.sin(np.pi / 46), rel=1e-12)
    assert float(c.load_angle) == pytest.approx(np.radians(20) - np.pi / 46, rel=1e-12)


def test_plane_strain_scales_normal_terms_only():
    # Plane strain replaces E by E / (1 - nu^2) = E / 0.91 in bending, axial and foundation;
    # in-plane shear keeps G.
    strain = tooth_compliance(PINION, PINION.pitch_radius, elasticity="plane_strain")
    stress = tooth_compliance(PINION, PINION.pitch_radius, elasticity="plane_stress")
    assert float(strain.bending / stress.bending) == pytest.approx(0.91, rel=1e-12)
    assert float(strain.axial / stress.axial) == pytest.approx(0.91, rel=1e-12)
    assert float(strain.foundation / stress.foundation) == pytest.approx(0.91, rel=1e-12)
    assert float(strain.shear / stress.shear) == pytest.approx(1.0, rel=1e-12)


def test_simplified_model_clamps_at_base_circle_when_root_is_above_it():
    # z = 84: r_f = 81.5 mm > r_b = 78.934 mm, so the common model's beam starts on the base
    # circle, at y0 = r_b cos(psi_b), below the real root section (REFERENCES section 2).
    r = GEAR.pitch_radius
    simple = tooth_compliance(GEAR, r, root="simplified")
    real = tooth_compliance(GEAR, r)
    psi_b = float(GEAR.half_angle(GEAR.base_radius))
    offset = GEAR.root_section_y - GEAR.base_radius * np.cos(psi_b)
    assert float(simple.d - real.d) == pytest.approx(offset, rel=1e-12)
    assert offset > 2.5e-3  # r_f - r_b = 2.566 mm of extra beam
    assert float(simple.beam) > 2 * float(real.beam)  # a longer, thinner cantilever


def test_contact_radius_outside_involute_is_rejected():
    message = r"contact_radius must be in \[0.0217\d*, 0.025\] m"
    with pytest.raises(GearDesignError, match=message):
        tooth_compliance(PINION, [0.022, 0.026])


def test_unknown_root_model_is_rejected_with_hint():
    hint = r"root must be one of .*got 'trochoide'.*did you mean 'trochoid'"
    with pytest.raises(GearDesignError, match=hint):
        tooth_compliance(PINION, 0.023, root="trochoide")


def test_faults_need_the_real_root():
    from geardyn.faults import RootCrack

    message = r"root must be 'trochoid' with faults; got 'simplified'"
    with pytest.raises(GearDesignError, match=message):
        tooth_compliance(PINION, 0.023, root="simplified", faults=(RootCrack(),))


@pytest.mark.parametrize("kind", ["crack", "pit", "crack+pit"])
def test_faulted_tooth_converged_with_breaks_on_nodes(kind):
    # The faults' section_breaks are grid nodes, so the jumps in A and I do not spoil the
    # Gauss rule: refining still changes the beam compliance by < 1e-8 (measured 9e-10).
    from geardyn.faults import RootCrack, SurfacePit

    faults = {"crack": (RootCrack("pinion", 0),), "pit": (SurfacePit("pinion", 0),),
              "crack+pit": (RootCrack("pinion", 0, depth=0.8e-3, start=0.2),
                            SurfacePit("pinion", 0))}[kind]
    radii = np.linspace(PINION.form_radius, PINION.tip_radius, 41)
    coarse = tooth_compliance(PINION, radii, faults=faults)
    fine = tooth_compliance(PINION, radii, faults=faults, gauss_points=12, fillet_segments=12,
                            involute_segments=32)
    np.testing.assert_allclose(coarse.beam, fine.beam, rtol=1e-8)


def test_pitted_tooth_matches_adaptive_quadrature_of_its_sections():
    # Independent construction: quad in y of the seed's integrands with the faults stage's
    # sections A(y), I(y), split at its section_breaks (one slice: a pit does not slice).
    from scipy.integrate import quad

    from geardyn.faults import SurfacePit, section_breaks, tooth_sections
    from geardyn.stiffness.potential_energy import effective_moduli

    faults = (SurfacePit("pinion", 0),)
    radius = PINION.pitch_radius  # inside the pit (centred on the pitch point)
    fast = tooth_compliance(PINION, radius, faults=faults)
    e, g = effective_moduli(PINION.material)
    y0, d, h, a = PINION.root_section_y, float(fast.d), float(fast.h), float(fast.load_angle)
    y_load = y0 + d
    nodes = sorted({y0, y_load, float(PINION.form_point[1]),
                    *[b for b in section_breaks(PINION, faults) if y0 < b < y_load]})

    def section(y):
        area, inertia, widths = tooth_sections(PINION, faults, np.array([y]))
        assert len(widths) == 1
        return float(area[0, 0]), float(inertia[0, 0])

    def integral(f):
        return sum(quad(f, lo, hi, epsabs=0, epsrel=1e-11, limit=200)[0]
                   for lo, hi in zip(nodes[:-1], nodes[1:], strict=True))

    bending = integral(lambda y: ((y_load - y) * np.cos(a) - h * np.sin(a)) ** 2
                       / (e * section(y)[1]))
    shear = integral(lambda y: 1.2 * np.cos(a) ** 2 / (g * section(y)[0]))
    assert float(fast.bending) == pytest.approx(bending, rel=1e-7)
    assert float(fast.shear) == pytest.approx(shear, rel=1e-7)


def test_partial_face_crack_is_healthy_and_cracked_beams_in_parallel():
    # Slices across the face are beams in parallel (Chen & Shao 2011): a crack over half the
    # face gives k = 0.5 k_cracked + 0.5 k_healthy exactly, k_cracked the beam cracked over the
    # whole face (stiffness of a slice is proportional to its width). The energy shares of the
    # terms add up to the beam compliance.
    from geardyn.faults import RootCrack

    radii = np.linspace(PINION.form_radius, PINION.tip_radius, 9)
    half = tooth_compliance(PINION, radii, faults=(RootCrack("pinion", 0, face_length=10e-3),))
    full = tooth_compliance(PINION, radii, faults=(RootCrack("pinion", 0),))
    healthy = tooth_compliance(PINION, radii)
    expected = 1.0 / (0.5 / full.beam + 0.5 / healthy.beam)
    np.testing.assert_allclose(half.beam, expected, rtol=1e-10)
    np.testing.assert_allclose(half.foundation, healthy.foundation, rtol=1e-14)  # body intact
