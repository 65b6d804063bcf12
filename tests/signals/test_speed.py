"""Speed from the signal: phase demodulation of a mesh harmonic against speed profiles known in
closed form, the constant-speed TSA loss |sinc(df T)|, the spectral search, and Gear0."""

import warnings

import numpy as np
import pytest

from geardyn import GearDesignError, GearDesignWarning, signals
from geardyn.signals.speed import check_speed, estimate_speed, mesh_from_spectrum

FS = 25600.0
Z = 23
F0 = 30.0


def _drifting(duration=3.0, eps=0.003, f_mod=1.0, noise=0.02, seed=0):
    """Shaft speed f(t) = F0 (1 + eps sin(2 pi f_mod t)), so the angle in revolutions is
    theta(t) = F0 t + F0 eps (1 - cos(2 pi f_mod t)) / (2 pi f_mod); the vibration: mesh
    harmonics 1 and 2, a first sideband pair, white noise."""
    t = np.arange(int(duration * FS)) / FS
    theta = F0 * t + F0 * eps * (1 - np.cos(2 * np.pi * f_mod * t)) / (2 * np.pi * f_mod)
    speed = F0 * (1 + eps * np.sin(2 * np.pi * f_mod * t))
    x = (np.cos(2 * np.pi * Z * theta) + 0.4 * np.cos(2 * np.pi * 2 * Z * theta)
         + 0.1 * np.cos(2 * np.pi * (Z - 1) * theta) + 0.1 * np.cos(2 * np.pi * (Z + 1) * theta)
         + noise * np.random.default_rng(seed).standard_normal(t.size))
    return t, theta, speed, x


def test_instantaneous_speed_and_pulses_follow_a_known_profile():
    eps = 0.0015
    t, theta, speed, x = _drifting(eps=eps)
    est = estimate_speed(x, FS, Z, nominal_hz=F0)
    true = np.interp(est.time, t, speed)
    # FM of deviation z eps F0 = 1.04 Hz at 1 Hz (index 1.04): the Bessel lines up to +-3 Hz
    # (J4(1.04) = 0.002 beyond) lie in the flat +-3.75 Hz of the +-7.5 Hz band, so the phase
    # is the mesh angle up to the cut terms (~2e-3 rad) and the noise (0.02 in a 15 Hz band
    # against a unit carrier: ~1e-3 rad).
    assert np.max(np.abs(est.shaft_hz - true)) < 1e-3 * F0
    assert est.mean_hz == pytest.approx(F0, rel=2e-4)
    # pulses: whole revolutions of the true angle, up to the unknown angle origin;
    # 5e-5 rev = 0.007 rad of mesh phase (2 pi z x 5e-5) = 1.7 us at 30 Hz
    revs = np.interp(est.pulses, t, theta)
    frac = revs - np.round(revs - revs[0]) - revs[0]
    assert np.max(np.abs(frac)) < 5e-5
    assert est.weak_fraction == 0.0 and est.source == "around the nominal 30 Hz"
    lo, hi = est.drift_hz(0.1)
    # 0.1 s means of the 1 Hz sine reach sinc(0.1) = 0.984 of its peak eps F0 = 0.045 Hz
    assert lo == pytest.approx(F0 * (1 - 0.984 * eps), abs=0.005)
    assert hi == pytest.approx(F0 * (1 + 0.984 * eps), abs=0.005)


def test_estimated_pulses_make_the_tsa_keep_the_mesh_line():
    t, theta, speed, x = _drifting(eps=0.003, noise=0.0)
    est = estimate_speed(x, FS, Z)  # no nominal: found from the spectrum
    assert est.source == "from the spectrum"
    skip = int(np.floor(est.pulses[0] * FS))
    tracked = signals.tsa(x[skip:], FS, tacho=est.pulses - skip / FS, teeth=Z)
    # the mesh harmonic has amplitude 1 in angle: order tracking keeps it to the spline's
    # interpolation error (~1e-5 at 690 Hz, tsa docstring)
    assert tracked.order_amplitudes()[Z] == pytest.approx(1.0, abs=2e-3)
    assert tracked.order_amplitudes()[2 * Z] == pytest.approx(0.4, abs=2e-3)
    constant = signals.tsa(x, FS, F0, teeth=Z)
    # the 0.3 % wobble at 1 Hz moves the mesh phase by +-z eps F0 / f_mod = +-2.07 rad: a
    # constant-speed average keeps |J0(2.07)| = 0.21 of it (Bessel: the carrier of a pure FM)
    from scipy.special import j0

    assert constant.order_amplitudes()[Z] == pytest.approx(abs(j0(2 * np.pi * Z * F0 * 0.003
                                                                   / (2 * np.pi))), abs=0.03)


@pytest.mark.parametrize("cycles", [0.25, 0.5])
def test_check_speed_predicts_the_constant_speed_tsa_loss(cycles):
    """A constant speed F1 analysed at F0: the mesh line drifts by z (F1 - F0) T cycles over the
    record, and the TSA keeps |sinc| of it (mean of exp(2 pi i df t) over T)."""
    duration = 2.0
    f1 = F0 + cycles / (Z * duration)
    t = np.arange(int(duration * FS)) / FS
    x = np.cos(2 * np.pi * Z * f1 * t)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check = check_speed(x, FS, F0, Z)
    assert check.found_hz == pytest.approx(Z * f1, abs=2e-3)  # Hann interpolation on a tone
    assert check.kept == pytest.approx(abs(np.sinc(cycles)), abs=0.01)
    measured = signals.tsa(x, FS, F0, teeth=Z).order_amplitudes()[Z]
    assert measured == pytest.approx(check.kept, abs=0.03)  # R = 60 revolutions, not T exactly
    warned = [str(w.message) for w in caught if issubclass(w.category, GearDesignWarning)]
    if check.kept < 0.9:
        assert len(warned) == 1 and f"{Z * f1:.6g} Hz" in warned[0]
        assert f"{Z * F0:.6g} Hz" in warned[0] and "keeps ~" in warned[0]
    else:
        assert warned == []


def test_check_speed_with_a_wrong_tooth_count_says_no_line():
    t = np.arange(int(1.0 * FS)) / FS
    x = np.cos(2 * np.pi * Z * F0 * t) + 1e-3 * np.random.default_rng(2).standard_normal(t.size)
    with pytest.warns(GearDesignWarning, match=r"no line stands out near 570 Hz .* check the "
                                               r"tooth count"):
        check_speed(x, FS, F0, 19)


def test_mesh_from_spectrum_ignores_a_larger_line_that_has_no_sidebands():
    t, theta, speed, x = _drifting(eps=0.0)
    x = x + 3.0 * np.cos(2 * np.pi * 2345.6 * t)  # a resonance-like line, 3 x the mesh
    shaft, table = mesh_from_spectrum(x, FS, Z)
    assert shaft == pytest.approx(F0, rel=1e-4)
    assert table[0]["score_db"] > max(r["score_db"] for r in table
                                      if abs(r["shaft_hz"] - F0) > 0.5)


def test_errors_name_the_limit():
    t = np.arange(int(1.0 * FS)) / FS
    with pytest.raises(GearDesignError, match=r"mesh harmonic 3 \(3 x 23 teeth x 300 Hz = 20700 "
                                              r"Hz\) is above the Nyquist .* check the tooth"):
        estimate_speed(np.cos(t), FS, Z, harmonic=3, nominal_hz=300.0)
    noise = np.random.default_rng(3).standard_normal(t.size)
    with pytest.raises(GearDesignError, match=r"no mesh line stands out near harmonic 1 x 23 "
                                              r"teeth x 30 Hz = 690 Hz .* 15 dB needed"):
        estimate_speed(noise, FS, Z, nominal_hz=F0)
    with pytest.raises(GearDesignError, match=r"signal must last at least"):
        estimate_speed(np.cos(2 * np.pi * 690 * t[:3000]), FS, Z, nominal_hz=F0)


def test_gear0_speed_and_what_each_tsa_keeps(gear0):
    """Measured data (penway/Gear0, 2020-10-28; ../shared/data/measured/README.md): the README
    measured the mesh line at 766.6 Hz (pinion 23 teeth at 33.33 Hz) wandering 766.2-766.9 Hz in
    0.1 s windows. 'Kept' = TSA mesh-order amplitude / the raw spectrum's mesh-line amplitude
    (power within +-B of the line, Hann ENBW 1.5 bins divided out, so a smeared line counts
    whole)."""
    from geardyn import read_recording

    rec = read_recording(gear0 / "Chan12.mat").channel()
    x, fs = rec.values, rec.fs
    est = estimate_speed(x, fs, 23)
    assert est.mean_hz == pytest.approx(33.33, abs=0.01)
    lo, hi = est.drift_hz(0.1)
    assert 766.0 / 23 < lo < hi < 767.1 / 23
    spec = signals.spectrum(x, fs, "hann")
    band = np.abs(spec.frequency_hz - est.carrier_hz) <= est.band_hz[1] - est.carrier_hz
    raw = np.sqrt(np.sum(spec.amplitude[band] ** 2) / 1.5)
    skip = int(np.floor(est.pulses[0] * fs))
    tracked = signals.tsa(x[skip:], fs, tacho=est.pulses - skip / fs, teeth=23)
    nominal = signals.tsa(x, fs, 2000.0 / 60.0, teeth=23)
    kept_tracked = tracked.order_amplitudes()[23] / raw
    kept_nominal = nominal.order_amplitudes()[23] / raw
    assert kept_tracked >= 0.95  # measured 0.999
    assert kept_nominal < 0.5  # measured 0.25: 0.69 mesh cycles of error plus the drift
    # an independent check: channel 11, another sensor on the same gearbox, gives the same
    # shaft speed (measured: 33.329347 against 33.329345 Hz)
    other = read_recording(gear0 / "Chan11.mat").channel()
    assert estimate_speed(other.values, other.fs, 23).mean_hz == pytest.approx(est.mean_hz,
                                                                               abs=1e-4)
