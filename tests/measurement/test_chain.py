"""Each part of the measurement chain against its closed form.

References: the Ornstein-Uhlenbeck law (variance sigma^2, autocorrelation exp(-tau / T_c)); a
sinusoid's DFT on whole periods (peak = amplitude, rectangular window); Parseval and the
f^-alpha PSD (-10 alpha dB per decade); Poisson counts (mean = variance = lambda T); the
analytic frequency responses of a base-excited resonance (gain Q at f_r) and a Butterworth
low-pass (-3.01 dB at f_c).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from geardyn import GearDesignError, signals
from geardyn.measurement import (
    ColouredNoise,
    ImpulsiveNoise,
    MeasurementChain,
    SensorPath,
    ShaftLine,
    SpeedFluctuation,
    ToneLine,
    apply_chain,
)
from geardyn.measurement.chain import chain_streams, speed_profile
from geardyn.measurement.sources import coloured_noise, impulses
from geardyn.measurement.speed import speed_ratio


def _tone_amplitude(x, fs, frequency_hz):
    """Peak amplitude of the line at frequency_hz on a record of whole periods (exact bin)."""
    spectrum = np.fft.rfft(x) * 2.0 / x.size
    return abs(spectrum[round(frequency_hz * x.size / fs)])


def test_drift_has_the_ornstein_uhlenbeck_statistics():
    fs, sigma, tc = 1000.0, 1e-3, 0.05
    ratio = speed_ratio(SpeedFluctuation(drift_std=sigma, drift_time_constant=tc), 200_000, fs,
                        30.0, np.random.default_rng(4))
    d = ratio - 1.0
    # 200 s / 0.05 s = 4000 correlation times: the variance's standard error is ~2.2 %
    assert np.std(d) == pytest.approx(sigma, rel=0.05)
    lag = round(tc * fs)
    rho = np.mean(d[:-lag] * d[lag:]) / np.mean(d * d)
    assert rho == pytest.approx(math.exp(-1.0), abs=0.04)
    assert abs(np.mean(d)) < 4 * sigma / math.sqrt(4000 / 2)


def test_periodic_speed_variation_is_the_sinusoid_given():
    fs, f_p = 10240.0, 32.0
    spec = SpeedFluctuation(periodic_amplitude=0.01, periodic_order=0.5, periodic_phase_deg=90)
    ratio = speed_ratio(spec, 10240, fs, f_p, np.random.default_rng(0))
    t = np.arange(10240) / fs
    np.testing.assert_allclose(ratio, 1.0 + 0.01 * np.cos(2 * np.pi * 16.0 * t), atol=1e-15)


def test_drift_is_recovered_from_the_simulated_tacho():
    fs, rpm = 25600.0, 2000.0
    chain = MeasurementChain(speed=SpeedFluctuation(drift_std=2e-3, drift_time_constant=0.5,
                                                    periodic_amplitude=1e-3,
                                                    periodic_order=0.5))
    profile = speed_profile(chain, int(20 * fs), fs, rpm, seed=11)
    pulses = signals.pulse_times(profile.tacho, fs)
    # the exact crossings: where the integrated angle passes whole turns
    turns = profile.angle / (2 * np.pi)
    whole = np.arange(1, math.floor(turns[-1]) + 1)
    exact = np.interp(whole, turns, np.arange(turns.size) / fs)
    assert pulses.size == exact.size
    # area-sampled edges, midpoint crossing interpolated linearly: an edge at fraction c of a
    # sample's window is found at most max_c |c - 1/2 - (1/2c - 1/2)|... = 0.086 sample off
    # (0.5 for a point-sampled pulse); measured 0.086
    assert np.max(np.abs(pulses - exact)) < 0.09 / fs
    # speed per revolution from the tacho vs the imposed ratio averaged over that revolution
    measured = 1.0 / np.diff(pulses) / (rpm / 60.0)
    t = np.arange(turns.size) / fs
    imposed = np.array([np.mean(profile.ratio[(t >= a) & (t < b)])
                        for a, b in zip(pulses[:-1], pulses[1:], strict=True)])
    # each edge within 0.086 sample, 768 samples per revolution: |error| <= 2 x 0.086 / 768
    # = 2.2e-4 (measured 2.2e-4), a tenth of the drift's sigma
    assert np.max(np.abs(measured - imposed)) < 2.5e-4
    # and the drift statistics: total std of sigma (2e-3) and the periodic a / sqrt(2)
    expected_std = math.sqrt(2e-3**2 + 1e-3**2 / 2)
    assert np.std(measured) == pytest.approx(expected_std, rel=0.35)  # 40 T_c: +-25 % spread


def test_shaft_and_tone_lines_have_the_level_given():
    fs, n = 25600.0, 25600 * 3  # 3 s: 100 pinion revolutions at 2000 rpm, whole periods
    t = np.arange(n) / fs
    base = 2.0 * np.sin(2 * np.pi * 766.0 * t)  # RMS sqrt(2)
    theta = 2 * np.pi * (2000 / 60) * t
    chain = MeasurementChain(shaft_lines=[ShaftLine("pinion", 1.0, -10.0),
                                          ShaftLine("gear", 2.0, -20.0, 30.0)],
                             tones=[ToneLine(171.0, -30.0)])
    out = apply_chain(chain, base, fs, theta, gear_ratio=2.0).signal
    # line RMS = signal RMS 10^(L/20), i.e. peak sqrt(2) x sqrt(2) x 10^(L/20) = 2 10^(L/20);
    # the gear's order 2 sits at 2 f_g = f_p, on the pinion's order 1: the two add as phasors
    pinion = 2 * 10 ** (-10 / 20)
    gear = 2 * 10 ** (-20 / 20) * np.exp(1j * math.radians(30.0))
    assert _tone_amplitude(out, fs, 2000 / 60) == pytest.approx(abs(pinion + gear), rel=1e-9)
    assert _tone_amplitude(out, fs, 171.0) == pytest.approx(2 * 10 ** -1.5, rel=1e-9)
    gear_only = apply_chain(MeasurementChain(shaft_lines=[ShaftLine("gear", 1.0, -20.0)]),
                            base, fs, theta, gear_ratio=2.0).signal
    assert _tone_amplitude(gear_only, fs, 1000 / 60) == pytest.approx(0.2, rel=1e-9)


def test_pink_noise_has_its_level_and_slope():
    fs, n = 51200.0, 2**18
    spec = ColouredNoise(level_db=-20.0, exponent=1.0, band_hz=(100.0, 10000.0))
    x = coloured_noise(spec, n, fs, 3.0, np.random.default_rng(2))
    # expected RMS 3 x 10^-1; one record: chi-square spread over ~51 000 bins (0.3 %)
    assert np.sqrt(np.mean(x * x)) == pytest.approx(0.3, rel=0.02)
    spectrum = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(n, 1 / fs)
    # power per decade of a 1/f PSD is the same in every decade: 100-1k vs 1k-10k Hz
    low = spectrum[(f >= 100) & (f < 1000)].sum()
    high = spectrum[(f >= 1000) & (f < 10000)].sum()
    assert 10 * np.log10(low / high) == pytest.approx(0.0, abs=0.3)
    # PSD slope from band means one decade apart: -10 dB per decade
    psd = [spectrum[(f > c / 1.1) & (f < c * 1.1)].mean() for c in (500.0, 5000.0)]
    assert 10 * np.log10(psd[1] / psd[0]) == pytest.approx(-10.0, abs=0.5)
    # outside the band: round-off of the inverse and forward FFT only (1e-25 of ~1e3 in band)
    assert spectrum[(f < 90) | (f > 10010)].max() < 1e-20 * spectrum.max()


def test_white_noise_floor_is_flat_and_exact_on_average():
    fs, n = 25600.0, 2**14
    spec = ColouredNoise(level_db=-40.0, exponent=0.0)
    rms = [np.sqrt(np.mean(coloured_noise(spec, n, fs, 1.0, np.random.default_rng(s)) ** 2))
           for s in range(20)]
    # expected mean square exact: the mean of 20 records within 4 standard errors (0.2 %)
    assert np.mean(np.square(rms)) == pytest.approx(1e-4, rel=0.01)


def test_impulses_follow_poisson_and_peak_at_the_level():
    fs, n = 51200.0, 51200
    spec = ImpulsiveNoise(rate_hz=5.0, level_db=6.0, ring_hz=3000.0, damping_ratio=0.05)
    counts = [impulses(spec, n, fs, 1.0, np.random.default_rng(s))[1].size for s in range(200)]
    # Poisson(5): mean 5 and variance 5; 200 draws: standard errors 0.16 and 0.5
    assert np.mean(counts) == pytest.approx(5.0, abs=0.5)
    assert np.var(counts) == pytest.approx(5.0, abs=1.8)
    one = ImpulsiveNoise(rate_hz=0.5, level_db=6.0, ring_hz=3000.0, damping_ratio=0.05)
    for s in range(30):
        ring, times = impulses(one, n, fs, 1.0, np.random.default_rng(s))
        if times.size == 1:
            break
    # peak A = 10^(6/20) = 1.995 at the ring's first maximum; the samples miss it by at most
    # (w_d / fs)^2 / 8 relative (the sine's curvature over half a sample): 0.17 %
    assert np.abs(ring).max() == pytest.approx(10 ** 0.3, rel=3e-3)


def test_sensor_resonance_and_lowpass_gains_are_analytic():
    fs, n = 25600.0, 25600
    t = np.arange(n) / fs
    sensor = SensorPath(sensitivity=0.01, resonance_hz=8000.0, quality_factor=20.0,
                    lowpass_hz=10000.0, lowpass_order=8)
    for f in (766.0, 8000.0, 10000.0):
        out = apply_chain(MeasurementChain(sensor=sensor), np.sin(2 * np.pi * f * t), fs,
                          t, gear_ratio=2.0).signal
        r = f / 8000.0
        resonance = 1.0 / abs(1 - r * r + 1j * r / 20.0)
        lowpass = 1.0 / math.sqrt(1.0 + (f / 10000.0) ** 16)
        assert _tone_amplitude(out, fs, f) == pytest.approx(0.01 * resonance * lowpass,
                                                            rel=1e-9)
    # at f_r the resonance gain is Q; at f_c the Butterworth is -3.01 dB
    assert abs(SensorPath(resonance_hz=1e3, quality_factor=20.0).response(1e3)) == pytest.approx(20)
    assert abs(SensorPath(lowpass_hz=1e3).response(1e3)) == pytest.approx(1 / math.sqrt(2))


def test_streams_are_independent_and_reproducible():
    fs, n = 25600.0, 8192
    t = np.arange(n) / fs
    x = np.sin(2 * np.pi * 766.0 * t)
    noise = ColouredNoise(level_db=-30.0, exponent=0.0)
    with_impulses = MeasurementChain(noise=noise, impulses=ImpulsiveNoise(rate_hz=50.0))
    a = apply_chain(with_impulses, x, fs, t, gear_ratio=2.0, seed=5)
    b = apply_chain(with_impulses, x, fs, t, gear_ratio=2.0, seed=5)
    assert np.array_equal(a.signal, b.signal)
    streams = chain_streams(5)
    only_noise = apply_chain(MeasurementChain(noise=noise), x, fs, t, gear_ratio=2.0, seed=5)
    expected = x + coloured_noise(noise, n, fs, float(np.sqrt(np.mean(x * x))),
                                  streams["noise"])
    assert np.array_equal(only_noise.signal, expected)


def test_the_empty_chain_changes_nothing():
    x = np.sin(np.arange(1000) * 0.1)
    out = apply_chain(MeasurementChain(), x, 1000.0, np.arange(1000) * 0.01, gear_ratio=2.0)
    assert np.array_equal(out.signal, x)
    assert MeasurementChain().is_identity


@pytest.mark.parametrize(("make", "words"), [
    (lambda: SpeedFluctuation(drift_std=0.5), "speed.drift_std must be in [0, 0.1]"),
    (lambda: ShaftLine("motor"), "shaft_line.shaft must be one of 'pinion', 'gear'"),
    (lambda: ColouredNoise(band_hz=(5000.0, 100.0)), "noise.band_hz[1] must be in (5000"),
    (lambda: SensorPath(lowpass_order=40), "sensor.lowpass_order must be an integer in [1, 16]"),
    (lambda: MeasurementChain(tones=[3.0]), "chain.tones[0] must be a ToneLine"),
    (lambda: coloured_noise(ColouredNoise(exponent=1.0), 100, 1000.0, 1.0,
                            np.random.default_rng(0)), "noise.band_hz[0] must be > 0 Hz"),
    (lambda: chain_streams(-1), "seed must be an integer >= 0 or a tuple"),
    (lambda: chain_streams((1, -2)), "seed must be an integer >= 0 or a tuple"),
])
def test_bad_chain_input_is_refused(make, words):
    with pytest.raises(GearDesignError) as info:
        make()
    assert words in str(info.value)
