"""The chain inside the one pipeline (Scenario.chain, [chain] in configs and sweep specs)."""

from __future__ import annotations

import numpy as np
import pytest

import geardyn
from geardyn import GearDesignError, signals
from geardyn.config import parse_simulation_config, parse_simulation_text
from geardyn.measurement import ColouredNoise, MeasurementChain, SpeedFluctuation, ToneLine

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")


def test_an_empty_chain_is_the_pipeline_without_one():
    a = geardyn.Scenario(duration=0.05).run()
    b = geardyn.Scenario(duration=0.05, chain=MeasurementChain()).run()
    assert np.array_equal(a.signal, b.signal) and b.scenario.chain is None


def test_the_speed_fluctuation_drives_the_dynamics_and_the_tacho_recovers_it():
    fs, rpm = 51200.0, 1800.0
    chain = MeasurementChain(speed=SpeedFluctuation(periodic_amplitude=0.01,
                                                    periodic_order=0.25))
    result = geardyn.Scenario(duration=1.0, fs=fs, chain=chain).run()
    recorded = result.recorded
    # the response's pinion angle is the integrated speed: omega int r dt
    angle = np.asarray(result.response.pinion_angle)
    rate = np.gradient(angle, 1.0 / fs) / (2 * np.pi * rpm / 60)
    assert np.max(np.abs(rate[5:-5] - recorded.speed_ratio[5:-5])) < 1e-6
    # analysis side: the per-revolution speed from the stored tacho follows the imposed
    # 1 % variation at 7.5 Hz (a revolution averages it: measured within 2e-4)
    pulses = signals.pulse_times(recorded.tacho, fs)
    measured = 1.0 / np.diff(pulses) / (rpm / 60)
    t = np.arange(recorded.speed_ratio.size) / fs
    imposed = np.array([recorded.speed_ratio[(t >= a) & (t < b)].mean()
                        for a, b in zip(pulses[:-1], pulses[1:], strict=True)])
    assert np.max(np.abs(measured - imposed)) < 5e-4
    # the variation is there: 2 % peak to peak, times 0.90 (a revolution's average of a
    # quarter-order sinusoid), seen at four revolutions per cycle (measured 1.3 %)
    assert np.ptp(measured) > 0.011
    # the mesh line moves with the speed: a constant-speed TSA loses part of it, the
    # tacho-following one keeps it
    kept = signals.tsa(result.signal, fs, shaft_frequency_hz=rpm / 60, teeth=23)
    followed = signals.tsa(result.signal, fs, tacho=recorded.tacho, teeth=23)
    assert followed.order_amplitudes()[23] > 1.2 * kept.order_amplitudes()[23]


def test_chain_labels_travel_with_the_scenario():
    chain = MeasurementChain(tones=[ToneLine(171.6, -20.0)])
    scenario = geardyn.Scenario(duration=0.02, chain=chain, noise=geardyn.Noise(seed=(4, 2)))
    labels = scenario.labels()
    assert labels["chain.tones[0].frequency_hz"] == 171.6
    assert scenario.run().recorded.labels["chain.seed"] == [4, 2, 17]


def test_config_chain_table_builds_the_scenario_chain_and_round_trips():
    text = """
[chain.speed]
drift_std = 2e-4
[[chain.tones]]
frequency_hz = 171.6
level_db = -25.0
[chain.noise]
level_db = -50.0
exponent = 1.0
band_hz = [10.0, 20000.0]
"""
    config = parse_simulation_text(text, "rig.toml")
    chain = config.scenario().chain
    assert chain.speed.drift_std == 2e-4 and chain.tones[0].level_db == -25.0
    assert chain.noise.band_hz == (10.0, 20000.0)
    again = parse_simulation_config(config.to_dict(), "again")
    assert again.scenario().chain == chain


@pytest.mark.parametrize(("text", "words"), [
    ("[chain.sped]\ndrift_std = 1e-4\n", "unknown table chain.sped; allowed: speed"),
    ("[chain.speed]\ndrift_sd = 1e-4\n", "did you mean 'drift_std'"),
    ("[chain.speed]\ndrift_std = 0.5\n", "[chain.speed] speed.drift_std must be in [0, 0.1]"),
    ("[[chain.tones]]\nfrequency_hz = -3.0\n", "tone.frequency_hz must be in (0"),
])
def test_bad_chain_tables_are_refused(text, words):
    with pytest.raises(GearDesignError) as info:
        parse_simulation_text(text, "rig.toml")
    assert words in str(info.value) and "rig.toml" in str(info.value)


def test_simulate_analyses_a_fluctuating_speed_along_the_shaft_angle():
    # geardyn simulate / study.run_case: with a speed fluctuation the TSA follows the shaft's
    # revolutions (from the integrated angle), as a tacho would. A 1 % speed oscillation at
    # 7.5 Hz (order 0.25 of 30 Hz) swings the pinion angle by 0.01 x 30 / 7.5 = 0.04 rad, the
    # mesh phase by 23 x 0.04 = 0.92 rad: a constant-speed average keeps J0(0.92) = 0.799 of
    # the mesh order (phase modulation), the angle-following one all of it.
    from scipy.special import j0

    from geardyn.case import run_case
    from geardyn.signals import analyze_signal

    drifting = run_case("drift", parse_simulation_text(
        "[simulation]\nduration = 1.0\n[chain.speed]\nperiodic_amplitude = 0.01\n"
        "periodic_order = 0.25\n", "drift.toml"))
    steady = run_case("steady", parse_simulation_text("[simulation]\nduration = 1.0\n",
                                                      "steady.toml"))

    def mesh_order(analysis):
        return analysis.tsa.order_amplitudes()[23]

    kept = mesh_order(drifting.analysis) / mesh_order(steady.analysis)
    constant = analyze_signal(drifting.signal, drifting.fs, 30.0, 23,
                              time_start=drifting.time_start)
    assert kept == pytest.approx(1.0, abs=0.01)
    assert mesh_order(constant) / mesh_order(steady.analysis) == pytest.approx(
        j0(23 * 0.01 * 30.0 / 7.5), rel=0.02)
    # the key-phasor is stored beside the signal (geardyn analyze RUN.nc --tacho tacho)
    assert drifting.companions["tacho"][1] == "V" and "tacho" not in steady.companions


@pytest.mark.parametrize("chain, message", [
    # a tone at or above fs / 2 = 25.6 kHz cannot be in a 51.2 kHz record
    (MeasurementChain(tones=[ToneLine(30000.0, -20.0)]),
     "chain.tones[0].frequency_hz must be < fs / 2 = 25600 Hz; got 30000.0"),
    # pink noise (exponent 1, the default) from 0 Hz: its PSD f^-1 has no finite power
    (MeasurementChain(noise=ColouredNoise(level_db=-40.0)),
     "chain.noise.band_hz[0] must be > 0 Hz for exponent 1"),
    # a 5 Hz-wide band in a 0.01 s record (DFT bins every 100 Hz) holds no bin
    (MeasurementChain(noise=ColouredNoise(level_db=-40.0, band_hz=(1010.0, 1015.0))),
     "chain.noise.band_hz must hold a DFT bin of the record (512 samples"),
])
def test_a_chain_the_record_cannot_hold_is_refused_before_the_run(chain, message):
    with pytest.raises(GearDesignError) as caught:
        geardyn.Scenario(duration=0.01, chain=chain)
    assert message in str(caught.value)


def test_the_sensor_sensitivity_is_in_the_signal_units():
    # SensorPath.sensitivity: 0.0102 V per m/s^2 (100 mV/g): the record is in volts, not m/s^2
    from geardyn.measurement import SensorPath

    chain = MeasurementChain(sensor=SensorPath(sensitivity=0.0102))
    plain = geardyn.Scenario(duration=0.02, settle=0.0).run()
    scaled = geardyn.Scenario(duration=0.02, settle=0.0, chain=chain).run()
    assert scaled.units == "0.0102 x m/s^2" and plain.units == "m/s^2"
    np.testing.assert_allclose(scaled.signal, 0.0102 * plain.signal, rtol=1e-12)
