"""The seed study on a short run (0.3 s per case): the claims and the severity orderings.

Truths used, none produced by the code under test: f_m = 23 x 30 Hz; the contact ratio of the
pair fixes where pinion tooth 0 meshes (0 to eps x 360/23 deg) and where a missing tooth leaves
no pair in contact ((eps - 1) x 360/23 to 360/23 deg); ISO 6336-1 method B gives
c_gamma_alpha b = 4.19e8 N/m for the reference pair (REFERENCES section 5, +-15 %).

Where the seed's ordering does not hold in geardyn's model, the tests pin what is measured
(with a tolerance) and check that the claims table says so.
"""

import itertools

import numpy as np
import pytest

from geardyn.study import CLAIM_NAMES, CLAIM_THRESHOLDS, SEED_CASES, run_study

DURATION = 0.3


@pytest.fixture(scope="module")
def study():
    return run_study(DURATION)


def _sbe(study, name):
    return study.cases[name].analysis.total_sideband_energy


def _na4(study, name):
    return study.cases[name].analysis.residual_kurtosis


def test_study_runs_the_four_seed_cases(study):
    assert list(study.cases) == list(SEED_CASES) == ["healthy", "crack", "pit", "missing"]
    for case in study.cases.values():
        assert case.signal.size == round(DURATION * 51200)
        assert np.all(np.isfinite(case.signal))
        assert case.analysis.mesh_hz == pytest.approx(690.0, rel=1e-12)
        assert case.analysis.shaft_hz == pytest.approx(30.0, rel=1e-12)


def test_every_claim_has_numbers_and_a_verdict(study):
    assert len(study.claims) == 9
    assert tuple(c.name for c in study.claims) == CLAIM_NAMES  # each claim under its own name
    assert len(set(CLAIM_NAMES)) == 9
    for claim in study.claims:
        assert claim.verdict in ("holds", "does not hold")
        assert any(ch.isdigit() for ch in claim.measured)


def test_healthy_mean_tvms_agrees_with_iso_6336(study):
    k = study.cases["healthy"].stiffness
    assert k.mean == pytest.approx(4.19e8, rel=0.15)


def test_healthy_spectrum_is_dominated_by_mesh_harmonics(study):
    a = study.cases["healthy"].analysis
    assert a.mesh_power_fraction >= CLAIM_THRESHOLDS["healthy_mesh_power_fraction"]
    band = a.spectrum.frequency_hz > 15.0
    f_top = a.spectrum.frequency_hz[band][np.argmax(a.spectrum.amplitude[band])]
    k = round(f_top / 690.0)
    assert k >= 1 and abs(f_top - k * 690.0) <= 2 * a.spectrum.resolution_hz
    assert study.claim("healthy_mesh_dominates").holds


def test_missing_tooth_tvms_is_zero_where_no_other_pair_meshes(study):
    case = study.cases["missing"]
    pair = case.system.pair
    mesh = 2 * np.pi / pair.pinion.teeth
    k = case.stiffness
    alone = (k.angle > (pair.contact_ratio - 1) * mesh + 1e-3 * mesh) & (
        k.angle < mesh - 1e-3 * mesh
    )
    assert alone.sum() > 10
    np.testing.assert_array_equal(k.total[alone], 0.0)
    healthy = study.cases["healthy"].stiffness
    assert np.all(healthy.total[alone] > 0.5 * healthy.mean)


def test_fault_signatures_sit_at_the_faulted_tooth(study):
    pair = study.cases["crack"].system.pair
    mesh_deg = 360.0 / pair.pinion.teeth
    window = pair.contact_ratio * mesh_deg  # pinion tooth 0 in mesh: 0 .. 26.8 deg
    for name in ("crack", "pit"):
        angle = np.degrees(study.cases[name].analysis.residual_peak_angle)
        assert 0.0 <= angle <= window + mesh_deg, name
    # the missing tooth: the shock comes when contact resumes, after the no-contact zone
    angle = np.degrees(study.cases["missing"].analysis.residual_peak_angle)
    assert (pair.contact_ratio - 1) * mesh_deg <= angle <= window + 2 * mesh_deg


def test_missing_tooth_shocks_once_per_revolution(study):
    a, h = study.cases["missing"].analysis, study.cases["healthy"].analysis
    assert a.peak > CLAIM_THRESHOLDS["missing_shock_ratio"] * h.peak
    assert a.periodic_fraction == 1.0
    # stands out from the rest of the revolution (measured 6 x to 120 x, depending on the
    # contact model: extended contact bridges part of the missing tooth's gap)
    assert a.dominance > CLAIM_THRESHOLDS["dominance"] * h.dominance
    assert h.dominance == pytest.approx(1.0, rel=0.2)  # every mesh alike when healthy


# --- orderings: missing > crack > pit > healthy ------------------------------------------------


def test_every_fault_raises_the_synchronous_sideband_energy(study):
    healthy = _sbe(study, "healthy")
    for name in ("crack", "pit", "missing"):
        assert _sbe(study, name) > 2.0 * healthy, name  # > +3 dB


def test_missing_tooth_has_by_far_the_most_sideband_energy(study):
    for name in ("crack", "pit"):
        assert _sbe(study, name) * 100 < _sbe(study, "missing"), name  # > +20 dB


def test_pit_sidebands_are_not_much_weaker_than_the_crack_s(study):
    """The seed: pit sidebands "much weaker" than the crack's (read: <= -6 dB). Measured in this
    model: -0.3 to +3.9 dB depending on the sensor and contact model (the pit's stiffness drop
    is deeper but shorter than the 1 mm crack's), so the claim is reported as not holding; this
    pins that finding."""
    ratio_db = 10 * np.log10(_sbe(study, "pit") / _sbe(study, "crack"))
    assert ratio_db > CLAIM_THRESHOLDS["pit_vs_crack_sideband_db"] + 2.0
    assert not study.claim("pit_sidebands_weaker_than_crack").holds  # the claim says so


def test_every_fault_raises_the_residual_kurtosis(study):
    """NA4 of each fault above healthy. Between faults the seed's order is not asserted: NA4
    measures how peaked the residual is, and the measured order (pit > crack, and missing vs
    crack depending on how long the shock rings) is reported in the claims table instead."""
    healthy = _na4(study, "healthy")
    for name in ("crack", "pit"):  # measured 1.8 x and 4.1 x healthy (0.3 s run, housing)
        assert _na4(study, name) > 1.2 * healthy, name
    # measured 3.5 x on the housing, 1.3 x to 7 x on the bearing (with or without back flanks)
    assert _na4(study, "missing") > healthy


def test_ordering_claims_report_what_was_measured(study):
    sbe_claim = study.claim("ordering_sideband_energy")
    na4_claim = study.claim("ordering_kurtosis")
    order = ("missing", "crack", "pit", "healthy")
    sbe = [_sbe(study, k) for k in order]
    na4 = [_na4(study, k) for k in order]
    assert sbe_claim.holds == all(a > b for a, b in itertools.pairwise(sbe))
    assert na4_claim.holds == all(a > b for a, b in itertools.pairwise(na4))
    assert f"crack {na4[1]:.2f}" in na4_claim.measured


def test_tsa_angles_stay_pinion_angles_when_settling_is_not_whole_revolutions():
    from geardyn.config import parse_simulation_config
    from geardyn.study import run_case, seed_config

    data = seed_config("crack", duration=0.3).to_dict()
    data["simulation"]["settle"] = 0.05  # 1.5 pinion revolutions
    case = run_case("crack", parse_simulation_config(data, "settle"))
    assert case.time_start == pytest.approx(0.05, abs=1e-12)
    pair = case.system.pair
    window = pair.contact_ratio * 360.0 / pair.pinion.teeth
    angle = np.degrees(case.analysis.residual_peak_angle)
    assert 0.0 <= angle <= window + 360.0 / pair.pinion.teeth


def test_noise_from_the_config_has_the_asked_snr_and_is_reproducible():
    from geardyn.study import run_case, seed_config

    clean = run_case("healthy", seed_config("healthy", duration=0.2)).signal
    noisy = run_case("healthy", seed_config("healthy", duration=0.2, snr_db=20.0, seed=7)).signal
    again = run_case("healthy", seed_config("healthy", duration=0.2, snr_db=20.0, seed=7)).signal
    np.testing.assert_array_equal(noisy, again)  # same seed, same signal
    noise = noisy - clean
    snr = 10 * np.log10(np.mean(clean**2) / np.mean(noise**2))
    # one draw of n = 10240 samples: 4.3 sqrt(2 / n) = 0.06 dB standard deviation
    assert snr == pytest.approx(20.0, abs=0.3)


def test_gear_fault_is_analysed_on_the_gear_shaft_over_the_hunting_period():
    from geardyn.config import parse_simulation_text
    from geardyn.study import run_case

    cfg = parse_simulation_text(
        "[[faults]]\ntype = 'missing'\ngear = 'gear'\ntooth = 10\n[simulation]\nduration = 0.6\n"
    )
    case = run_case("gear-missing", cfg)
    pair = case.system.pair
    assert case.shaft == "gear" and case.teeth == 84
    assert case.stiffness.revolutions == 84  # lcm(23, 84) / 23: the hunting period
    assert case.shaft_hz == pytest.approx(30.0 * 23 / 84, rel=1e-12)
    assert case.analysis.mesh_hz == pytest.approx(690.0, rel=1e-12)
    # gear tooth 10 enters the mesh at gear angle 10 x 360/84 = 42.9 deg; the shock follows
    # the no-contact zone, within its contact period
    mesh_deg = 360.0 / 84
    angle = np.degrees(case.analysis.residual_peak_angle)
    assert 10 * mesh_deg <= angle <= (10 + 2 * pair.contact_ratio) * mesh_deg


def test_report_compares_stiffness_models(study, tmp_path):
    # The report takes the studies of other stiffness models and adds their TVMS overlaid and
    # each model's claims. Given here the same (PE) study under a second name -- an FE study
    # needs FE builds of four designs -- so every number in the FE column must equal the PE one.
    from geardyn.plots import figure_stiffness_models
    from geardyn.study import seed_config, write_study_outputs

    written = write_study_outputs(study, tmp_path, compare={"fe": study})
    assert {"tvms_models.png", "claims_pe.md", "claims_fe.md"} <= set(written)
    assert (tmp_path / "claims_pe.md").read_text() == (tmp_path / "claims_fe.md").read_text()
    html = (tmp_path / "report.html").read_text()
    held = sum(c.holds for c in study.claims)
    assert f"Claims with the FE stiffness model ({held} of {len(study.claims)} hold)" in html
    fig = figure_stiffness_models({"pe": study, "fe": study})
    assert len(fig.axes) == len(SEED_CASES)
    lines = [ln for ln in fig.axes[1].lines if ln.get_label().startswith("FE")]
    crack = study.cases["crack"].stiffness
    n = lines[0].get_xdata().size
    np.testing.assert_allclose(lines[0].get_ydata(), crack.total[:n] / 1e8, rtol=1e-15)
    # the model reaches the record through the config's [stiffness] table
    assert seed_config("healthy", model="fe").build()[3]["model"] == "fe"


def test_a_claim_is_looked_up_by_name_and_an_unknown_name_is_refused(study):
    from geardyn import GearDesignError

    for name in CLAIM_NAMES:
        assert study.claim(name).name == name
    with pytest.raises(GearDesignError, match="claim must be one of 'healthy_mesh_dominates'"):
        study.claim("crack_dominates")


def test_claims_and_report_read_the_rig_from_the_cases(tmp_path):
    """The seed's four faults on pinion tooth 3 of a 25-tooth pinion, measured as velocity at
    the pinion bearing: the claims look at tooth 3's mesh and the report names this rig, not the
    reference's 23 teeth, tooth 0 and m/s^2."""
    from geardyn.case import run_case
    from geardyn.config import parse_simulation_config
    from geardyn.plots import figure_sideband_energy, figure_waveforms
    from geardyn.study import Study, check_claims, write_study_outputs

    def config(name):
        faults = [{**f, "tooth": 3} for f in SEED_CASES[name].get("faults", [])]
        return parse_simulation_config(
            {"gears": {"pinion": {"teeth": 25}}, "faults": faults,
             "simulation": {"duration": 0.2, "fs": 12800.0, "sensor_location": "pinion",
                            "sensor_quantity": "velocity"}}, source=name)

    cases = {name: run_case(name, config(name)) for name in SEED_CASES}
    claims = check_claims(cases)
    study = Study(cases=cases, claims=claims, duration=0.2, wall_time=0.0)
    # tooth 3 of 25 enters the mesh at 3 x 360 / 25 = 43.2 deg; its missing-tooth window is empty
    crack = study.claim("crack_impacts_once_per_revolution")
    assert "cracked tooth in mesh 43.2-" in crack.measured
    assert study.claim("missing_tvms_near_zero").holds
    assert "750 Hz" in study.claim("healthy_mesh_dominates").statement  # 25 x 30 Hz
    html = (write_study_outputs(study, tmp_path)["report.html"]).read_text()
    assert "(25/84 teeth, m = 2 mm" in html and "missing tooth on pinion tooth 3;" in html
    assert figure_sideband_energy(cases).axes[0].get_ylabel() == (
        "sum of squared sidebands [(m/s)$^2$]")
    assert figure_waveforms(cases).get_suptitle() == "Velocity waveforms"
