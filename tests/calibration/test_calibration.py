"""Calibration: recovery of known parameters from a simulated measurement with chain effects,
the identifiability statement, the features' estimators, the [calibration] table.

References: the parameters the "measurement" was simulated with (recovery); a Jacobian built
by hand (identifiability: a zero column, two proportional columns); a sinusoid's amplitude
(both line estimators); a constant-speed record (TSA retention 1).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import geardyn
from geardyn import GearDesignError
from geardyn.calibration import Parameter, Rig, calibrate, simulated_features
from geardyn.calibration.fit import _identifiability
from geardyn.calibration.parameters import get_value, set_value
from geardyn.calibration.settings import parse_calibration
from geardyn.dynamics import Housing
from geardyn.measurement import (
    ColouredNoise,
    MeasurementChain,
    ShaftLine,
    SpeedFluctuation,
    ToneLine,
    simulate_measurement,
)
from geardyn.signals import line_features, tsa_mesh_retention
from geardyn.signals.lines import line_amplitudes

FS = 25600.0


@pytest.mark.slow
def test_calibration_recovers_known_parameters_through_the_chain(rig_23_46):
    true = rig_23_46(bearing_stiffness=((1e8, 1e8), (5e7, 5e7)),
                     housing=Housing(15.0, mount_frequency_hz=450.0),
                     errors=geardyn.GearErrors(pinion_runout=2e-6, gear_runout=4e-6))
    chain = MeasurementChain(speed=SpeedFluctuation(drift_std=2e-4, drift_time_constant=0.3),
                             shaft_lines=[ShaftLine("pinion", 1.0, -20.0)],
                             tones=[ToneLine(171.6, -25.0)],
                             noise=ColouredNoise(-45.0, 1.0, (10.0, 12000.0)))
    measured = simulate_measurement(true, 2.0, chain, seed=3, fs=FS)
    start = Rig(rig_23_46(errors=geardyn.GearErrors(pinion_runout=5e-6, gear_runout=1e-6)))
    parameters = [Parameter("bearing_stiffness.gear", 1e7, 1e9),
                  Parameter("housing.mount_frequency_hz", 100.0, 3000.0),
                  Parameter("errors.pinion_runout", 0.0, 1e-5),
                  Parameter("errors.gear_runout", 0.0, 1e-5)]
    result = calibrate(measured.signal, start, parameters, fs=FS, samples=24, generations=0,
                       starts=2, max_evaluations=40, progress=False)
    # measured recovery: 7e-4, 4.8e-3, 8e-4, 3e-4 relative; the chain (drift, lines off the
    # features, a -45 dB pink floor) moves the features by <= 0.02 dB
    np.testing.assert_allclose(result.fitted, [5e7, 450.0, 2e-6, 4e-6], rtol=0.02)
    assert np.max(np.abs(result.residual_after)) < 0.2
    assert np.max(np.abs(result.residual_before)) > 5.0  # the start was far off
    assert result.determined.all()


def test_identifiability_names_what_the_features_do_not_see():
    parameters = [Parameter("bearing_stiffness.gear", 1e7, 1e9),
                  Parameter("errors.pinion_runout", 0.0, 1e-5),
                  Parameter("pinion_torque", 1.0, 50.0),
                  Parameter("bearing_damping.pinion.x", 100.0, 1e4)]
    # features: two see the stiffness; the runout and the torque only as a ratio (proportional
    # columns); the damping not at all (zero column)
    jac = np.array([[10.0, 0.0, 0.0, 0.0],
                    [3.0, 20.0, -20.0, 0.0],
                    [0.0, 10.0, -10.0, 0.0]])
    std, singular, null, determined = _identifiability(jac, 1.0, parameters, np.full(4, 0.5))
    assert list(determined) == [True, False, False, False]
    assert math.isinf(std[1]) and math.isinf(std[3])
    assert singular[-1] < 1e-12 * singular[0]
    weights = [d for d in null if abs(d.get("errors.pinion_runout", 0.0)) > 0.2][0]
    # the unseen combination runout + torque has equal weights (d runout = d torque)
    assert weights["errors.pinion_runout"] == pytest.approx(weights["pinion_torque"], abs=1e-9)
    # the stiffness alone: std = sigma / |column| on the orthogonal part = 1 / 10.44
    assert std[0] == pytest.approx(1.0 / math.hypot(10.0, 3.0), rel=0.05)


def test_line_estimators_read_a_sinusoid():
    t = np.arange(int(4 * FS)) / FS
    x = 0.3 * np.sin(2 * np.pi * 766.6 * t + 0.4) + 0.01 * np.sin(2 * np.pi * 783.27 * t)
    # the band sum of a Hann Welch PSD keeps a line's power (Parseval over the band): 1e-3
    band = line_amplitudes(x, FS, [766.6, 783.27], method="band")
    np.testing.assert_allclose(band, [0.3, 0.01], rtol=2e-2)
    exact = line_amplitudes(x[: int(FS)], FS, [766.6], method="exact")
    assert exact[0] == pytest.approx(0.3, rel=1e-3)  # 766.6 Hz: 0.6 period of leakage / 1 s


def test_constant_speed_tsa_keeps_the_whole_mesh_line(rig_23_46):
    system = rig_23_46()
    result = simulate_measurement(system, 2.0, None, fs=FS)
    kept, speed = tsa_mesh_retention(result.signal, FS, 2000 / 60, 23)
    # a stationary periodic record: the TSA keeps all of its mesh order (band estimator vs
    # TSA bin; measured 0.999)
    assert kept == pytest.approx(1.0, abs=0.01)
    # the search's fine step is 0.002 f / 800 = 2.5e-6 relative; the peak of the mesh order's
    # DFT over 2 s is 1 / (23 x 2 s) = 0.02 Hz wide, so one step either side is as good
    assert speed == pytest.approx(2000 / 60, rel=1e-5)


def test_drift_loses_a_measured_like_share_of_the_mesh_line(rig_23_46):
    system = rig_23_46()
    # the speed of the gear0 record (docs/measurement.md): 2.5e-4 RMS, mostly an oscillation
    # near 6.25 Hz, and a slow smooth drift (1-s means: 6e-5 RMS). Over 11 s the record keeps
    # 0.928 of its mesh line at the best constant speed; this simulated record 0.969 (seeds
    # 1-5: 0.91-0.99), the same rig at constant speed 0.999
    chain = MeasurementChain(speed=SpeedFluctuation(drift_std=7e-5, drift_time_constant=5.0,
                                                    periodic_amplitude=3.4e-4,
                                                    periodic_order=6.25 / (2000 / 60)))
    result = simulate_measurement(system, 11.0, chain, seed=1, fs=FS)
    kept, _ = tsa_mesh_retention(result.signal, FS, 2000 / 60, 23)
    assert 0.9 < kept < 0.99


def test_parameters_set_and_get_on_a_rig(rig_23_46):
    rig = Rig(rig_23_46())
    rig = set_value(rig, "bearing_stiffness.gear.y", 3e7)
    assert rig.system.bearing_stiffness == ((1e8, 1e8), (1e8, 3e7))
    assert get_value(rig, "bearing_stiffness.gear.y") == 3e7
    rig = set_value(rig, "housing.mass", 30.0)  # the mount frequency stays, k_h follows
    assert rig.system.housing.mount_frequency_hz == pytest.approx(300.0)
    rig = set_value(rig, "errors.gear_runout", 1e-6)
    assert rig.system.errors.gear_runout == 1e-6
    assert set_value(rig, "sensor_direction_deg", 45.0).sensor_direction_deg == 45.0


@pytest.mark.parametrize(("table", "words"), [
    ({}, "calibration.parameters must be a non-empty array"),
    ({"parameters": [{"name": "bearing_stifness", "low": 1, "high": 2}]},
     "did you mean 'bearing_stiffness'"),
    ({"parameters": [{"name": "pinion_torque", "low": 5, "high": 2}]}, "high must be > low"),
    ({"parameters": [{"name": "pinion_torque", "low": 1}]}, "needs high"),
    ({"parameters": [{"name": "pinion_torque", "low": 1, "high": 2}], "sample": 3},
     "did you mean 'samples'"),
    ({"parameters": [{"name": "errors.gear_runout", "low": 0.0, "high": 1e-5, "log": True}]},
     "a log-scale parameter needs low > 0"),
])
def test_bad_calibration_tables_are_refused(table, words):
    with pytest.raises(GearDesignError) as info:
        parse_calibration(table, "rig.toml")
    assert words in str(info.value)


def test_simulated_features_are_exact_lines_of_whole_periods(rig_23_46):
    rig = Rig(rig_23_46(errors=geardyn.GearErrors(pinion_runout=2e-6, gear_runout=2e-6)))
    feats, x = simulated_features(rig, FS)
    # 2 pinion revolutions = 1536 samples exactly: the exact DFT at a line is its FFT bin
    assert x.size == 1536
    spectrum = np.abs(np.fft.rfft(x)) * 2 / x.size
    assert feats.amplitudes[0] == pytest.approx(spectrum[46], rel=1e-9)
    again = line_features(x, FS, rig.system.mesh_frequency_hz, (23, 46), method="exact")
    np.testing.assert_array_equal(again.values_db, feats.values_db)


def test_simulated_features_run_the_scenario_with_its_sensor_path_only(rig_23_46):
    """The rig's scenario is the one pipeline: its chain's sensor path scales the lines, its
    speed drift and tone are not the model's lines and stay out.

    Reference: the mounted-resonance response of a second-order accelerometer,
    |H(f)| = 1 / |1 - r^2 + i r / Q| with r = f / f_r (gain Q at f_r), times the sensitivity,
    on the plain record's line at f_m (whole periods: the exact DFT is that line alone).
    """
    from geardyn.measurement import SensorPath

    rig = Rig(rig_23_46(errors=geardyn.GearErrors(pinion_runout=2e-6)))
    path = SensorPath(sensitivity=0.0102, resonance_hz=1200.0, quality_factor=5.0)
    base = geardyn.Scenario(system=rig.system, chain=MeasurementChain(
        speed=SpeedFluctuation(drift_std=2e-3), tones=[ToneLine(171.6, -10.0)], sensor=path))
    plain_feats, plain = simulated_features(rig, FS)
    feats, x = simulated_features(rig, FS, scenario=base)
    f_m = rig.system.mesh_frequency_hz  # 766.7 Hz: r = 0.64, |H| = 1.66
    r = f_m / 1200.0
    gain = 0.0102 / abs(1.0 - r * r + 1j * r / 5.0)
    assert feats.amplitudes[0] / plain_feats.amplitudes[0] == pytest.approx(gain, rel=1e-9)
    # no drift: the record is the plain one through the path, sample for sample
    spectrum_ratio = np.fft.rfft(x)[46] / np.fft.rfft(plain)[46]
    assert abs(spectrum_ratio) == pytest.approx(gain, rel=1e-9)
    # h2 at 1533 Hz sits above the resonance (r = 1.28): its level re h1 moves by the path's
    # gain ratio, as the measured record's would
    r2 = 2.0 * f_m / 1200.0
    shift = 20.0 * math.log10(abs(1.0 - r * r + 1j * r / 5.0)
                              / abs(1.0 - r2 * r2 + 1j * r2 / 5.0))
    h2 = feats.names.index("h2")
    moved = (feats.values_db[h2] - feats.values_db[0]) - (
        plain_feats.values_db[h2] - plain_feats.values_db[0])
    assert moved == pytest.approx(shift, abs=1e-6)


def test_simulated_features_apply_the_scenarios_faults_and_quantity(rig_23_46):
    """A crack in the rig's config is simulated, not dropped: the pinion sidebands rise (the
    seed's finding); the scenario's quantity applies (velocity: each line's level is the
    acceleration's over 2 pi f, so h2 re h1 drops by 20 log10 2 = 6.02 dB)."""
    rig = Rig(rig_23_46())
    crack = geardyn.Scenario(system=rig.system, faults=(geardyn.RootCrack(
        gear="pinion", tooth=0, depth=0.6e-3),))
    healthy, _ = simulated_features(rig, FS)
    cracked, _ = simulated_features(rig, FS, scenario=crack)
    sb = healthy.names.index("h1-fp")
    assert cracked.values_db[sb] > healthy.values_db[sb] + 10.0
    at_pinion = geardyn.Scenario(system=rig.system, sensor=geardyn.Sensor(location="pinion"))
    accel, _ = simulated_features(rig, FS, scenario=at_pinion)
    velocity, _ = simulated_features(rig, FS, scenario=at_pinion.replace(
        sensor=geardyn.Sensor(location="pinion", quantity="velocity")))
    h2 = accel.names.index("h2")
    drop = (accel.values_db[h2] - accel.values_db[0]) - (
        velocity.values_db[h2] - velocity.values_db[0])
    assert drop == pytest.approx(20.0 * math.log10(2.0), abs=0.05)


def test_simulated_features_refuse_a_scenario_of_another_kind(rig_23_46):
    with pytest.raises(GearDesignError, match="scenario must be a geardyn.Scenario"):
        simulated_features(Rig(rig_23_46()), FS, scenario={"model": "fe"})
