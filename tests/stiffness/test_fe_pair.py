"""Coupled load sharing (geardyn.stiffness.fe.pair) against the PE model and closed forms.

The PE stand-in tables (no coupling through the body) must give back the PE ``mesh_stiffness``
to rounding: the load-sharing code is then checked independently of any FE. A known coupling
is checked against the closed form of the 2 x 2 system, the contact without tension against
hand-solved cases.
"""

import numpy as np
import pytest

from geardyn import MissingTooth, RootCrack, SurfacePit
from geardyn._errors import GearDesignError
from geardyn.geometry.contact import (
    _corner_geometry,
    gear_contact_radius,
    no_load_gap,
    pinion_contact_radius,
)
from geardyn.stiffness.fe.pair import (
    coupled_mesh_stiffness,
    interpolation_weights,
    share_load,
    static_transmission_error,
)
from geardyn.stiffness.fe.pe_table import pe_influence_table, pe_table_source
from geardyn.stiffness.hertz import hertz_stiffness
from geardyn.stiffness.potential_energy import tooth_compliance
from geardyn.stiffness.tvms import mesh_stiffness, pair_stiffness_at

pytestmark = pytest.mark.filterwarnings("ignore:fillet-foundation fit")

FAULT_CASES = {
    "healthy": (),
    "pinion crack": (RootCrack("pinion", 3),),
    "combined": (SurfacePit("gear", 5), MissingTooth("pinion", 1), RootCrack("gear", 6),
                 RootCrack("pinion", 2, depth=0.6e-3)),
}


def _hertz_compliance(pair):
    return 1.0 / hertz_stiffness(20e-3, 206e9, 0.3)


def _chebyshev(n):
    def radii(gear):
        x = 0.5 * (1.0 - np.cos(np.pi * np.arange(n) / (n - 1)))
        return gear.form_radius + (gear.tip_radius - gear.form_radius) * x
    return radii


@pytest.mark.parametrize("case", list(FAULT_CASES))
@pytest.mark.parametrize("extension_gap", [0.0, 200e-6])
def test_uncoupled_tables_reproduce_the_pe_model(reference_pair, case, extension_gap):
    # Independent pairs: k_m = sum 1 / C_ii exactly, K_i = 1 / C_ii; the PE record is computed
    # by other code (tvms.py). Rounding only: 1e-13 of the peak.
    faults = FAULT_CASES[case]
    pe = mesh_stiffness(reference_pair, points_per_mesh=60, faults=faults,
                        extension_gap=extension_gap)
    fe = coupled_mesh_stiffness(reference_pair, pe_table_source(), points_per_mesh=60,
                                faults=faults, extension_gap=extension_gap, model="pe-standin")
    peak = pe.total.max()
    np.testing.assert_allclose(fe.total, pe.total, rtol=0, atol=1e-13 * peak)
    on_path = pe.pair_gap == 0
    np.testing.assert_allclose(fe.pair_stiffness[on_path], pe.pair_stiffness[on_path],
                               rtol=0, atol=1e-13 * peak)
    np.testing.assert_array_equal(fe.pairs_in_contact, pe.pairs_in_contact)
    np.testing.assert_array_equal(fe.pinion_tooth, pe.pinion_tooth)
    np.testing.assert_array_equal(fe.gear_tooth, pe.gear_tooth)
    np.testing.assert_array_equal(fe.pair_position, pe.pair_position)
    np.testing.assert_array_equal(fe.pair_gap, pe.pair_gap)
    assert fe.model == "pe-standin" and pe.model == "pe"
    if case == "combined":  # the missing pinion tooth's pairs carry nothing
        assert np.all(fe.pair_stiffness[fe.pinion_tooth == 1] == 0.0)


def test_extension_pairs_get_their_corner_stiffness(reference_pair):
    # Without coupling the marginal stiffness of a corner contact is its own pair stiffness
    # 1 / (c_p(rho) + c_g(r_a) + 1/k_h) at the corner radii (before A: the pinion flank at
    # rho_Q, the gear's tip corner; after E: the pinion's tip corner, the gear flank at rho_P),
    # recomputed here from tooth_compliance and the corner geometry of geometry/contact.py.
    fe = coupled_mesh_stiffness(reference_pair, pe_table_source(), points_per_mesh=60,
                                extension_gap=200e-6)
    ext = fe.pair_gap > 0
    s = fe.pair_position[ext]
    _, rho_q, _, rho_p = _corner_geometry(reference_pair, s)
    before = s < reference_pair.contact_start_position
    assert before.any() and (~before).any()
    p, g = reference_pair.pinion, reference_pair.gear
    r_p = np.where(before, rho_q, p.tip_radius)
    r_g = np.where(before, g.tip_radius, rho_p)
    expected = 1.0 / (tooth_compliance(p, r_p).total + tooth_compliance(g, r_g).total
                      + _hertz_compliance(reference_pair))
    np.testing.assert_allclose(fe.pair_stiffness[ext], expected, rtol=1e-12)


def test_radius_interpolation_converges_to_the_pe_model(reference_pair):
    # Tables on a fixed Chebyshev grid from the form radius to the tip (what an FE table
    # gives) are interpolated by cubic splines: with 24 radii the TVMS is within 2e-5 of the
    # exact PE (measured 3.6e-6 with a crack on the pinion: the crack's section breaks make
    # c(r) less smooth), with 8 radii within 5e-4 (measured 1.2e-4).
    faults = (RootCrack("pinion", 0),)
    pe = mesh_stiffness(reference_pair, points_per_mesh=60, faults=faults)
    errors = []
    for n in (8, 24):
        fe = coupled_mesh_stiffness(reference_pair, pe_table_source(radii=_chebyshev(n)),
                                    points_per_mesh=60, faults=faults)
        errors.append(np.max(np.abs(fe.total / pe.total - 1.0)))
    assert errors[0] < 5e-4
    assert errors[1] < 2e-5


def test_known_coupling_equals_the_closed_form_of_the_two_pair_system(reference_pair):
    # C = [[A, c], [c, B]]: k_m = 1^T C^-1 1 = (A + B - 2c) / (AB - c^2), K_0 = (B - c) /
    # (AB - c^2), K_1 = (A - c) / (AB - c^2). A, B, c from tooth_compliance directly: the
    # stand-in's coupling is c = kappa [sqrt(c_p(r_p0) c_p(r_p1)) + sqrt(c_g(r_g0) c_g(r_g1))].
    kappa = 0.3
    fe = coupled_mesh_stiffness(reference_pair, pe_table_source(coupling=kappa),
                                points_per_mesh=60)
    double = np.flatnonzero(fe.pairs_in_contact == 2)
    assert double.size > 20
    s = fe.pair_position[:2, double]
    p, g = reference_pair.pinion, reference_pair.gear
    cp = tooth_compliance(p, pinion_contact_radius(reference_pair, s)).total
    cg = tooth_compliance(g, gear_contact_radius(reference_pair, s)).total
    h = _hertz_compliance(reference_pair)
    a, b = cp[0] + cg[0] + h, cp[1] + cg[1] + h
    c = kappa * (np.sqrt(cp[0] * cp[1]) + np.sqrt(cg[0] * cg[1]))
    det = a * b - c * c
    np.testing.assert_allclose(fe.total[double], (a + b - 2 * c) / det, rtol=1e-12)
    np.testing.assert_allclose(fe.pair_stiffness[0, double], (b - c) / det, rtol=1e-12)
    np.testing.assert_allclose(fe.pair_stiffness[1, double], (a - c) / det, rtol=1e-12)
    # coupling softens double contact and leaves single contact alone
    pe = mesh_stiffness(reference_pair, points_per_mesh=60)
    assert np.all(fe.total[double] < pe.total[double])
    single = fe.pairs_in_contact == 1
    np.testing.assert_allclose(fe.total[single], pe.total[single], rtol=1e-12)


def test_no_tension_drops_a_pair_that_would_pull():
    # C = [[1, 1.5], [1.5, 3]] (SPD, det 0.75): both in contact would need F = C^-1 1 / (1^T
    # C^-1 1) = (2, -0.667)/1.333 -> pair 1 in tension. The solution: pair 0 alone, delta =
    # A W = 1, and pair 1's gap e + c F_0 - delta = 1.5 - 1 = 0.5 >= 0 (hand-solved).
    c = np.array([[[1.0, 1.5], [1.5, 3.0]]])
    f, d = share_load(c, np.zeros((1, 2)), np.ones((1, 2), bool), 1.0)
    np.testing.assert_allclose(f, [[1.0, 0.0]], atol=1e-15)
    np.testing.assert_allclose(d, [1.0], rtol=1e-14)


@pytest.mark.parametrize("load", [0.5, 4.0])
def test_gap_closes_under_load(load):
    # Pair 0 (A = 1, e = 0), pair 1 (B = 2, gap e = 1): pair 0 alone while A W <= e, delta =
    # A W; beyond, A F_0 = e + B F_1 = delta with F_0 + F_1 = W: delta = (W + e/B) / (1/A + 1/B)
    # (W = 4: 10/3, F_1 = 7/6).
    c = np.array([[[1.0, 0.0], [0.0, 2.0]]])
    f, d = share_load(c, np.array([[0.0, 1.0]]), np.ones((1, 2), bool), load)
    expected = load if load <= 1.0 else (load + 0.5) / 1.5
    np.testing.assert_allclose(d, [expected], rtol=1e-14)
    np.testing.assert_allclose(f.sum(), load, rtol=1e-14)
    if load > 1.0:
        np.testing.assert_allclose(f[0, 1], (expected - 1.0) / 2.0, rtol=1e-13)


def test_no_pair_present_gives_zero_stiffness():
    f, d = share_load(np.ones((2, 1, 1)), np.zeros((2, 1)), np.array([[False], [True]]), 1.0)
    assert np.isinf(d[0]) and d[1] == 1.0 and f[0, 0] == 0.0


def _independent_compression(stiffness, gap, load):
    """delta with sum_i K_i max(0, delta - e_i) = W (independent springs with gaps), by
    adding the pairs in order of their gaps: delta = (W + sum K_i e_i) / sum K_i over those
    with e_i < delta."""
    order = np.argsort(gap)
    k, e = stiffness[order], gap[order]
    for n in range(1, k.size + 1):
        delta = (load + np.sum(k[:n] * e[:n])) / np.sum(k[:n])
        if n == k.size or delta <= e[n]:
            return delta
    raise AssertionError


def test_static_transmission_error_with_corner_contact(reference_pair):
    # Uncoupled: the pairs on the path (pair_stiffness_at, tvms.py) and the corner pairs with
    # their gaps e (no_load_gap) and corner stiffnesses are independent springs with gaps;
    # delta from sorting the gaps (_independent_compression). Under 3 kN (about the reference
    # torque's mesh force) some corner pairs touch near A and E, others not.
    load = 3000.0
    ste = static_transmission_error(reference_pair, pe_table_source(), load,
                                    points_per_mesh=60, model="pe-standin")
    ms = coupled_mesh_stiffness(reference_pair, pe_table_source(), points_per_mesh=60,
                                extension_gap=200e-6)
    np.testing.assert_array_equal(ste.pair_gap, ms.pair_gap)
    occupied = np.isfinite(ms.pair_position)
    s = np.where(occupied, ms.pair_position, reference_pair.pitch_point_position)
    on = ms.pair_gap == 0
    k = np.where(on, pair_stiffness_at(reference_pair, np.clip(
        s, reference_pair.contact_start_position, reference_pair.contact_end_position)),
        ms.pair_stiffness)
    e = np.where(on, 0.0, np.nan_to_num(no_load_gap(reference_pair, s), nan=1.0))
    expected = np.array([_independent_compression(k[occupied[:, i], i], e[occupied[:, i], i],
                                                  load) for i in range(ms.angle.size)])
    np.testing.assert_allclose(ste.transmission_error, expected, rtol=1e-12)
    touched = (ste.pair_load > 0) & (ms.pair_gap > 0)
    assert touched.any() and ((ms.pair_gap > 0) & ~touched).any()
    # a corner contact only adds: the secant stiffness is at least the geometric one
    assert np.all(ste.stiffness >= ms.total * (1 - 1e-12))
    np.testing.assert_allclose(ste.pair_load.sum(axis=0), load, rtol=1e-12)


def test_interpolation_weights_refuse_radii_outside_the_table(reference_pair):
    radii = np.linspace(0.022, 0.025, 8)
    with pytest.raises(GearDesignError, match="cover the contact radii"):
        interpolation_weights(radii, [0.021])
    w = interpolation_weights(radii, radii[[2, 5]])
    np.testing.assert_array_equal(w, np.eye(8)[[2, 5]])


def test_pe_table_is_symmetric(reference_pair):
    # Maxwell-Betti: C[j, a, k, b] = C[k, b, j, a] for the stand-in with coupling.
    t = pe_influence_table(reference_pair.pinion, np.linspace(0.022, 0.025, 6), coupling=0.2,
                           faults=(RootCrack("pinion", 0),))
    np.testing.assert_allclose(t.compliance, np.transpose(t.compliance, (2, 3, 0, 1)),
                               rtol=1e-15)


def test_model_parameter_is_validated(reference_pair):
    with pytest.raises(GearDesignError, match="model"):
        mesh_stiffness(reference_pair, model="beam")
    with pytest.raises(GearDesignError, match="root must be 'trochoid'"):
        mesh_stiffness(reference_pair, model="fe", root="simplified")
    assert mesh_stiffness(reference_pair, points_per_mesh=20, model="pe").model == "pe"


def test_crack_depth_sweep_interpolates_between_node_tables(reference_pair):
    # Served from tables every 0.25 mm up to 2 mm and interpolated in depth, the PE stand-in's
    # TVMS with a 0.1 / 0.75 / 1.9 mm crack is within 1.5e-3 of the PE model computed at that
    # depth directly (measured 6.7e-4 / 3.1e-6 / 6.6e-5 with the 24-radius grid: the PE
    # compliance has kinks in depth where the crack path meets a section break); a node depth
    # is exact (the node's own table: 2e-5 = the radius interpolation).
    from geardyn.stiffness.fe.source import crack_depth_source, fe_table_radii

    base = pe_table_source(radii=fe_table_radii)
    source = crack_depth_source([0.25e-3 * i for i in range(1, 9)], base=base)
    worst = {}
    for depth in (0.1e-3, 0.75e-3, 1.9e-3, 1e-3):
        faults = (RootCrack("pinion", 0, depth=depth),)
        pe = mesh_stiffness(reference_pair, points_per_mesh=40, faults=faults)
        swept = coupled_mesh_stiffness(reference_pair, source, points_per_mesh=40, faults=faults)
        worst[depth] = np.max(np.abs(swept.total / pe.total - 1.0))
    assert max(worst[0.1e-3], worst[0.75e-3], worst[1.9e-3]) < 1.5e-3
    assert worst[1e-3] < 2e-5
    with pytest.raises(GearDesignError, match="largest node depth"):
        coupled_mesh_stiffness(reference_pair, source, points_per_mesh=40,
                               faults=(RootCrack("pinion", 0, depth=2.5e-3),))


def test_dynamics_take_a_coupled_record_unchanged():
    # The geometric model's static mesh compression at pinion angle 0 is T_p / (r_bp k_m(0)):
    # with a coupled record it must equal the coupled contact solution under W = T_p / r_bp
    # (static_transmission_error, computed without the dynamics) to rounding. A short
    # extended-contact run carries on average the transmitted load W (equilibrium of the mean;
    # measured -0.23 % with friction 0.05 over 0.1 s).
    from geardyn import reference_system, simulate
    from geardyn.dynamics.simulate import static_deflection

    system = reference_system(friction_coefficient=0.0, contact="geometric")
    source = pe_table_source(coupling=0.3)
    ms = coupled_mesh_stiffness(system.pair, source, points_per_mesh=100)
    q = static_deflection(system, stiffness=ms)
    y = q[1] - q[4] + system.pinion_base_radius * q[2] - system.gear_base_radius * q[5]
    load = system.pinion_torque / system.pinion_base_radius
    ste = static_transmission_error(system.pair, source, load, points_per_mesh=100,
                                    extension_gap=0.0)
    assert y == pytest.approx(ste.transmission_error[0], rel=1e-11)
    extended = reference_system()
    response = simulate(extended, 0.1, stiffness=ms)
    assert response.mesh_force.mean() == pytest.approx(load, rel=0.01)


def test_model_overlay_figure_draws_each_record(reference_pair):
    # the figure shows each model's total over the first 2 mesh periods, scaled to 1e8 N/m
    import matplotlib

    matplotlib.use("Agg")
    from geardyn.plots import plot_stiffness_models

    pe = mesh_stiffness(reference_pair, points_per_mesh=40)
    coupled = coupled_mesh_stiffness(reference_pair, pe_table_source(coupling=0.3),
                                     points_per_mesh=40)
    fig = plot_stiffness_models({"PE": pe, "coupled": coupled}, mesh_periods=2)
    totals = [line for line in fig.axes[0].lines if line.get_label().startswith(("PE", "coup"))]
    assert len(totals) == 2
    np.testing.assert_allclose(totals[1].get_ydata(), coupled.total[:80] / 1e8, rtol=1e-15)
    assert f"mean {coupled.mean:.3g}" in totals[1].get_label()
