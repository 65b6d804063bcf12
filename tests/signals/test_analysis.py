"""analyze_signal on synthetic signals whose answers are known in closed form.

A carrier of mesh harmonics A_h cos(2 pi h f_m t), amplitude-modulated by (1 + m cos(2 pi f_p t)),
has lines A_h at h f_m and m A_h / 2 at h f_m +- f_p (trigonometric identity), so the sideband
energy around harmonic h is 2 (m A_h / 2)^2.
"""

import numpy as np
import pytest

from geardyn import GearDesignError
from geardyn.signals import analyze_signal
from geardyn.signals.analysis import HARMONICS

FS = 51200.0
FP = 30.0
Z = 23
FM = Z * FP
AMPS = np.array([1.0, 0.5, 1 / 3, 0.25, 0.2])


def _mesh(t, m=0.0):
    carrier = sum(a * np.cos(2 * np.pi * h * FM * t) for h, a in zip(HARMONICS, AMPS, strict=True))
    return carrier * (1 + m * np.cos(2 * np.pi * FP * t))


def _pulses(t, angle_deg, width=2e-4, height=5.0):
    """A short Gaussian pulse once per shaft revolution at a given shaft angle (angle 0 at t=0)."""
    phase = (t * FP - angle_deg / 360.0 + 0.5) % 1.0 - 0.5  # revolutions from the pulse
    return height * np.exp(-0.5 * (phase / FP / width) ** 2)


def test_am_carrier_lines_and_sideband_energy():
    t = np.arange(int(FS)) / FS  # 1 s: 30 whole revolutions, every line on a bin
    m = 0.3
    a = analyze_signal(_mesh(t, m), FS, FP, Z)
    np.testing.assert_allclose(a.harmonic_amplitude, AMPS, rtol=1e-3)  # flat-top on bin
    expected = 2 * (m * AMPS / 2) ** 2
    np.testing.assert_allclose(a.sideband_energy, expected, rtol=2e-3)
    np.testing.assert_allclose(a.sync_sideband_energy, expected, rtol=2e-3)  # synchronous: kept
    np.testing.assert_allclose(a.sidebands.ser, m, rtol=2e-3)  # SER of an AM carrier = m
    # Hann lines on bins occupy +-1 bin: the harmonics hold 1 / (1 + m^2 / 2) of the power
    assert a.mesh_power_fraction == pytest.approx(1 / (1 + m**2 / 2), rel=1e-6)
    # comb: sidebands m A_h / 2 >= 0.1 A_1 only for h = 1 (0.15), not h = 2 (0.075)
    assert a.comb_lines == 2
    assert a.mesh_hz == FM and a.fs == FS


def test_unmodulated_carrier_has_no_sidebands_and_no_dominant_event():
    t = np.arange(int(0.5 * FS)) / FS
    a = analyze_signal(_mesh(t), FS, FP, Z)
    # only the TSA's cubic-spline resampling error is left: ~(2 pi f / fs)^4 / 384 = 1e-7 in
    # amplitude at 5 f_m, so ~1e-14 in energy
    assert a.total_sideband_energy < 1e-10 * np.sum(AMPS**2)
    assert a.mesh_power_fraction == pytest.approx(1.0, abs=1e-9)
    # every mesh period looks alike: the largest |x| recurs a quarter revolution away
    assert a.dominance == pytest.approx(1.0, rel=1e-3)


@pytest.mark.parametrize("time_start", [0.0, 0.0123])
def test_once_per_revolution_pulse_is_located_and_dominant(time_start):
    angle = 200.0
    t = time_start + np.arange(int(0.6 * FS)) / FS
    x = 0.2 * _mesh(t) + _pulses(t, angle)
    a = analyze_signal(x, FS, FP, Z, time_start=time_start)
    # the TSA residual peaks at the pulse's shaft angle (0.21 deg per TSA point)
    assert np.degrees(a.residual_peak_angle) == pytest.approx(angle, abs=0.5)
    assert a.periodic_fraction == 1.0
    # pulse peak 5 +- the carrier there (|0.2 x| <= 0.2 sum A_h = 0.457), against the carrier's
    # own max 0.457 elsewhere: between (5 - 0.457) / 0.457 = 9.9 and (5 + 0.457) / 0.457 = 11.9
    carrier_max = 0.2 * AMPS.sum()
    assert (5 - carrier_max) / carrier_max <= a.dominance <= (5 + carrier_max) / carrier_max
    assert a.residual_kurtosis > 10  # one narrow pulse per revolution: strongly peaked
    assert a.residual_dominance > 5  # the carrier is removed: the pulse stands alone
    # the pulse train is pinion-synchronous: its sidebands survive the TSA
    assert a.total_sideband_energy > 1e-3


def test_too_short_a_signal_is_bad_input():
    t = np.arange(int(0.05 * FS)) / FS  # 1.5 revolutions
    with pytest.raises(GearDesignError, match="at least 2 shaft revolutions"):
        analyze_signal(_mesh(t), FS, FP, Z)


def test_bad_parameters_are_named():
    x = np.zeros(1000)
    with pytest.raises(GearDesignError, match=r"shaft_hz must be in \(0, inf\); got -30"):
        analyze_signal(x, FS, -30.0, Z)
    with pytest.raises(GearDesignError, match=r"teeth must be an integer"):
        analyze_signal(x, FS, FP, 2.5)


def _varying_speed(duration, wobble=0.03):
    """Shaft angle [rev] for a speed 30 Hz x (1 + wobble sin(2 pi 1.5 t)), and a tacho."""
    t = np.arange(int(duration * FS)) / FS
    w = 2 * np.pi * 1.5
    revs = FP * (t - wobble * (np.cos(w * t) - 1) / w)  # integral of the speed
    tacho = ((revs % 1.0) < 0.1).astype(float)  # rising edge at angle 0
    return t, revs, tacho


def test_tacho_follows_a_varying_speed():
    angle = 200.0
    _, revs, tacho = _varying_speed(1.0)
    phase = (revs - angle / 360 + 0.5) % 1.0 - 0.5
    carrier = sum(a * np.cos(2 * np.pi * h * Z * revs)
                  for h, a in zip(HARMONICS, AMPS, strict=True))
    x = 0.2 * carrier + 5.0 * np.exp(-0.5 * (phase / 0.006) ** 2)  # pulse 0.006 rev wide
    a = analyze_signal(x, FS, None, Z, tacho=tacho)
    assert a.shaft_hz == pytest.approx(FP, rel=0.01)  # mean speed over whole revolutions
    assert np.degrees(a.residual_peak_angle) == pytest.approx(angle, abs=1.0)
    assert a.tsa.revolutions >= 28
    # with a 3 % speed wobble and no tacho, the TSA smears the pulse: a lower residual peak
    blind = analyze_signal(x, FS, a.shaft_hz, Z)
    assert np.max(np.abs(blind.tsa.residual)) < 0.8 * np.max(np.abs(a.tsa.residual))


def test_harmonics_orders_and_comb_threshold_are_parameters():
    """The seed's defaults (harmonics 1..5, orders 1..6, comb lines at 10 %) are only defaults:
    the same AM carrier read with other ones gives the closed-form numbers of those."""
    t = np.arange(int(FS)) / FS
    m = 0.3
    x = _mesh(t, m)
    a = analyze_signal(x, FS, FP, Z, harmonics=(1, 2), orders=(1, 2, 3))
    assert a.harmonics == (1, 2)
    assert a.sidebands.amplitude.size == 2 * (2 * 3 + 1)  # 2 harmonics x (-3..3)
    np.testing.assert_allclose(a.sync_sideband_energy, 2 * (m * AMPS[:2] / 2) ** 2, rtol=2e-3)
    # comb lines up to 2 f_m + 3 f_p: the +-f_p lines of h = 1 (0.15) and h = 2 (0.075)
    assert analyze_signal(x, FS, FP, Z, comb_relative=0.1).comb_lines == 2    # 0.15 only
    assert analyze_signal(x, FS, FP, Z, comb_relative=0.07).comb_lines == 4   # and 0.075
    assert analyze_signal(x, FS, FP, Z, comb_relative=0.2).comb_lines == 0


def test_mesh_harmonics_names_the_first_harmonic_left_out():
    from geardyn.signals import mesh_harmonics

    # fs/2 = 3200 Hz: 3 x 690 + 6 x 30 = 2250 Hz fits, 5 x 690 + 180 = 3630 Hz does not
    fit, note = mesh_harmonics(6400.0, 690.0, 30.0, harmonics=(1, 3, 5))
    assert fit == (1, 3)
    assert "harmonic 5 (3450 Hz) + 6 sidebands (3630 Hz)" in note
