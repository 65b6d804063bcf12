"""TSA against closed forms: periodic waveforms recovered, noise down by sqrt(R), exact
decomposition into regular / residual / difference, speed drift followed with a tacho."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geardyn import GearDesignError, GearDesignWarning
from geardyn.signals import decompose, pulse_times, tsa

FS = 51200.0
F_SHAFT = 30.0  # 51200 / 30 = 1706.67 samples per revolution: not an integer
TEETH = 23


def mesh_waveform(theta):
    # mesh harmonics with phases, as a function of shaft angle [rad]
    return (np.cos(TEETH * theta) + 0.4 * np.cos(2 * TEETH * theta + 0.3)
            + 0.2 * np.cos(3 * TEETH * theta + 1.0))


def test_default_points_per_rev_is_the_first_multiple_of_the_tooth_count():
    # ceil(1706.67 / 23) = 75 -> 1725 points: no decimation, 75 points per tooth.
    t = np.arange(int(FS)) / FS
    result = tsa(mesh_waveform(2 * np.pi * F_SHAFT * t), FS, F_SHAFT, teeth=TEETH)
    assert result.points_per_rev == 1725
    assert result.revolutions == 29  # floor(30 rev x 51199/51200) whole revolutions
    assert result.mesh_frequency_hz == pytest.approx(690.0)


def test_periodic_signal_is_recovered_at_non_integer_samples_per_rev():
    # The TSA of a synchronous signal is the signal itself; the only error is the cubic
    # B-spline interpolation, ~1e-5 relative at 2070 Hz (f^4 law) for fs = 51.2 kHz.
    t = np.arange(int(FS)) / FS
    result = tsa(mesh_waveform(2 * np.pi * F_SHAFT * t), FS, F_SHAFT, teeth=TEETH)
    np.testing.assert_allclose(result.average, mesh_waveform(result.angle), atol=2e-5)
    amplitudes = result.order_amplitudes()
    np.testing.assert_allclose(amplitudes[[23, 46, 69]], [1.0, 0.4, 0.2], rtol=5e-5)
    spec = result.order_spectrum()
    assert spec.order[np.argmax(spec.amplitude)] == 23.0  # mesh order on an exact bin
    assert spec.frequency_hz[23] == pytest.approx(690.0)


def test_noise_std_falls_as_one_over_sqrt_revolutions_integer_grid():
    # 51200 / 25 = 2048 samples per rev and N = 2048: the resampling is the identity, so the
    # average of R revolutions of white noise has std sigma / sqrt(R) exactly in expectation.
    # Estimated from 2048 points: relative std of the estimate 1/sqrt(2 x 2048) = 1.6 %.
    rng = np.random.default_rng(1)
    sigma, revolutions = 0.5, 24
    noise = sigma * rng.standard_normal(int(FS))
    t = np.arange(noise.size) / FS
    clean = mesh_waveform(2 * np.pi * 25.0 * t)
    result = tsa(clean + noise, FS, 25.0, revolutions=revolutions, points_per_rev=2048,
                 teeth=TEETH)
    left = result.average - mesh_waveform(result.angle)
    assert np.std(left) == pytest.approx(sigma / np.sqrt(revolutions), rel=0.06)


def test_noise_reduction_holds_with_resampling(spline_noise_gain):
    # At 1706.67 samples/rev the spline scales the noise variance by its mean gain (0.874,
    # conftest), equally in every revolution; averaging R then divides the std by sqrt(R).
    # Each std is estimated from 1725 points: ~1.7 % -> tolerances ~4 sigma.
    rng = np.random.default_rng(7)
    noise = rng.standard_normal(int(FS))
    one = tsa(noise, FS, F_SHAFT, revolutions=1, teeth=TEETH).average
    many = tsa(noise, FS, F_SHAFT, revolutions=29, teeth=TEETH).average
    assert np.std(one) == pytest.approx(np.sqrt(spline_noise_gain), rel=0.07)
    assert np.std(many) == pytest.approx(np.sqrt(spline_noise_gain / 29), rel=0.07)


def test_decomposition_is_exact_on_known_orders():
    # x = mean + mesh order + first sideband + a low order: each lands in its signal exactly
    # (REFERENCES section 9: y = mesh harmonics, r = x - mean - y, d = r - first sidebands).
    n = 1725
    theta = 2 * np.pi * np.arange(n) / n
    mesh = 1.0 * np.cos(TEETH * theta)
    side = 0.3 * np.cos((TEETH + 1) * theta + 0.5)
    low = 0.1 * np.cos(5 * theta)
    result = decompose(0.7 + mesh + side + low, TEETH)
    np.testing.assert_allclose(result.regular, mesh, atol=1e-12)
    np.testing.assert_allclose(result.residual, side + low, atol=1e-12)
    np.testing.assert_allclose(result.difference, low, atol=1e-12)
    stripped = decompose(0.7 + mesh + side + low, TEETH, remove_shaft_orders=5)
    np.testing.assert_allclose(stripped.difference, 0.0, atol=1e-12)
    assert result.mesh_orders[:3] == (23, 46, 69)
    assert len(result.mesh_orders) == 862 // 23  # all mesh harmonics below order N/2 = 862


def test_tsa_equals_the_dft_of_whole_revolutions_and_cancels_fractional_orders():
    # Independent construction: 51200 samples at 30 Hz are exactly 30 revolutions, so the
    # rectangular DFT of the record holds every shaft order k on bin 30 k, exactly. Add lines
    # at orders k + 1/3 (non-synchronous): averaging R = 27 (a multiple of 3) revolutions
    # cancels them exactly, R = 29 leaves ~ line / 29 spread over the neighbouring orders.
    rng = np.random.default_rng(4)
    t = np.arange(int(FS)) / FS
    orders = np.arange(1, 200)
    amplitude = rng.uniform(0.1, 1.0, orders.size)
    phase = rng.uniform(0, 2 * np.pi, orders.size)
    periodic = (amplitude[:, None] * np.cos(2 * np.pi * F_SHAFT * orders[:, None] * t
                                            + phase[:, None])).sum(axis=0)
    stray = 0.5 * np.cos(2 * np.pi * F_SHAFT * (22 + 1 / 3) * t)
    exact = np.abs(np.fft.rfft(periodic))[30 * orders] * 2 / t.size
    np.testing.assert_allclose(exact, amplitude, rtol=1e-9)  # the construction itself
    r27 = tsa(periodic + stray, FS, F_SHAFT, revolutions=27, teeth=TEETH).order_amplitudes()
    # spline attenuation: 1.1e-5 at order 69 (2070 Hz, measured above), growing as f^4
    allowed = 1.5e-5 * (orders / 69.0) ** 4 + 1e-6
    assert np.all(np.abs(r27[orders] / exact - 1) <= allowed)
    r29 = tsa(periodic + stray, FS, F_SHAFT, revolutions=29, teeth=TEETH).order_amplitudes()
    assert np.abs(r29[[22, 23]] - exact[[21, 22]]).max() > 0.005  # leakage of 0.5 / 29


def _ramp(duration=1.0, f0=28.0, f1=32.0):
    # shaft speed rising linearly f0 -> f1: revolutions n(t) = f0 t + (f1 - f0) t^2 / (2 T)
    t = np.arange(int(duration * FS)) / FS
    rate = (f1 - f0) / duration
    turns = f0 * t + 0.5 * rate * t * t
    k = np.arange(int(turns[-1]) + 1)
    pulses = (-f0 + np.sqrt(f0 * f0 + 2 * rate * k)) / rate  # n(t_k) = k, exact
    return t, turns, pulses


def test_tacho_follows_a_speed_ramp_that_smears_a_constant_speed_average():
    t, turns, pulses = _ramp()
    x = mesh_waveform(2 * np.pi * turns)
    tracked = tsa(x, FS, tacho=pulses, teeth=TEETH)
    # PCHIP through the pulse times of a quadratic n(t): waveform error measured 1.3e-4.
    np.testing.assert_allclose(tracked.average, mesh_waveform(tracked.angle), atol=5e-4)
    assert tracked.order_amplitudes()[23] == pytest.approx(1.0, rel=1e-3)
    assert tracked.shaft_frequency_hz == pytest.approx(tracked.revolutions / (
        pulses[tracked.revolutions] - pulses[0]))
    # A constant 30 Hz assumption drifts by up to +-2 mesh periods over the record: the
    # mesh order averages out to well below half its amplitude.
    smeared = tsa(x, FS, 30.0, teeth=TEETH)
    assert smeared.order_amplitudes()[23] < 0.5


def test_tacho_pulse_signal_edges_are_found_to_a_sample():
    t, turns, pulses = _ramp()
    key = (np.mod(turns, 1.0) < 0.02).astype(float)  # pulse starts at each whole turn
    found = pulse_times(key, FS)
    # the first pulse (t = 0, already high) has no rising edge; the others within 1/fs
    np.testing.assert_allclose(found, pulses[1:], atol=1.0 / FS)
    x = mesh_waveform(2 * np.pi * turns)
    result = tsa(x, FS, tacho=key, teeth=TEETH)
    assert result.order_amplitudes()[23] == pytest.approx(1.0, rel=1e-2)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"signal": np.zeros(1000)}, r"signal must cover at least one revolution at "
                                     r"shaft_frequency_hz=30 \(1707 samples\); got 1000"),
        ({"fs": 1000.0}, r"fs must be > 2 x the highest requested frequency \(the mesh "
                         r"frequency\) = 1380 Hz"),
        ({"revolutions": 40}, r"revolutions must be an integer in \[1, 29\]; got 40"),
        ({"points_per_rev": 40}, r"points_per_rev must be an integer in \[48, inf\]; got 40"),
        ({"shaft_frequency_hz": None}, r"give exactly one of shaft_frequency_hz and tacho"),
        ({"tacho": [0.0, 0.1]}, r"give exactly one of shaft_frequency_hz and tacho"),
        ({"teeth": 0}, r"teeth must be an integer in \[1, inf\]; got 0"),
        ({"signal": np.r_[np.ones(100), np.nan, np.ones(60000)]},
         r"signal must be finite everywhere; got nan at index 100"),
        ({"signal": np.ones((2, 60000))}, r"signal must be a 1-D array"),
    ],
)
def test_bad_input_raises_clear_errors(kwargs, message):
    args = {"signal": np.ones(int(FS)), "fs": FS, "shaft_frequency_hz": F_SHAFT,
            "teeth": TEETH} | kwargs
    with pytest.raises(GearDesignError, match=message):
        tsa(args.pop("signal"), args.pop("fs"), **args)


@settings(max_examples=10, deadline=None)
@given(a=st.floats(-10, 10), b=st.floats(-10, 10), seed=st.integers(0, 2**16))
def test_tsa_is_linear(a, b, seed):
    # Resampling and averaging are linear maps: TSA(a x + b y) = a TSA(x) + b TSA(y).
    rng = np.random.default_rng(seed)
    x, y = rng.standard_normal((2, 8000))
    def avg(s):
        return tsa(s, FS, F_SHAFT, teeth=TEETH).average
    np.testing.assert_allclose(avg(a * x + b * y), a * avg(x) + b * avg(y), atol=1e-10)


def test_bad_tacho_raises_and_decimation_warns():
    with pytest.raises(GearDesignError, match=r"tacho pulse times must be strictly increasing"):
        tsa(np.ones(int(FS)), FS, tacho=[0.0, 0.5, 0.4], teeth=TEETH)
    with pytest.raises(GearDesignError, match=r"tacho must cross the threshold .* at least twice"):
        tsa(np.ones(100), FS, tacho=np.r_[np.zeros(50), np.ones(50)], teeth=TEETH)
    with pytest.warns(GearDesignWarning, match=r"points_per_rev=1024 is below the 1706.7"):
        tsa(np.ones(int(FS)), FS, F_SHAFT, points_per_rev=1024, teeth=TEETH)


def test_resampling_error_converges_as_the_fourth_power_of_frequency():
    # Cubic spline interpolation error ~ C h^4 f^(4) (Unser 1999): doubling the frequency
    # multiplies the error by 2^4 = 16 (asymptotically; 10 % at these ratios f/fs < 0.02).
    from geardyn.signals.tsa import _spline_coefficients, _spline_evaluate

    t = np.arange(20000) / FS
    position = np.arange(100, 19800) + 0.37

    def error(frequency_hz):
        x = np.cos(2 * np.pi * frequency_hz * t)
        y = _spline_evaluate(_spline_coefficients(x), position)
        return np.abs(y - np.cos(2 * np.pi * frequency_hz * position / FS)).max()

    assert error(1000.0) / error(500.0) == pytest.approx(16.0, rel=0.1)
    assert error(500.0) < 1e-7  # and small in absolute terms: (2 pi 500 / FS)^4 / 400


def test_prefilter_is_two_lfilter_passes():
    # the spline prefilter (compiled, so that the TSA does not import scipy.signal) against
    # scipy.signal.lfilter: the causal pass from c0, the anticausal pass from the mirror
    # boundary's end value (Unser 1999), times 6
    from scipy.signal import lfilter

    from geardyn.signals.tsa import _POLE, _prefilter

    x = np.random.default_rng(3).normal(size=2000)
    c0 = 0.7
    causal, _ = lfilter([1.0], [1.0, -_POLE], x[1:], zi=[_POLE * c0])
    causal = np.r_[c0, causal]
    last = _POLE / (_POLE**2 - 1.0) * (causal[-1] + _POLE * causal[-2])
    anticausal, _ = lfilter([-_POLE], [1.0, -_POLE], causal[-2::-1], zi=[_POLE * last])
    want = 6.0 * np.r_[anticausal[::-1], last]
    got = x.copy()
    _prefilter(got, c0)  # in place
    assert np.max(np.abs(got - want)) <= 1e-15 * np.max(np.abs(want))


def test_spline_interpolates_its_samples():
    # a B-spline interpolant passes through the data: at the integer positions the 4-tap
    # sum returns the samples (to rounding), at half-way it is the cubic's value
    from geardyn.signals.tsa import _spline_coefficients, _spline_evaluate

    x = np.random.default_rng(4).normal(size=3000)
    y = _spline_evaluate(_spline_coefficients(x), np.arange(x.size, dtype=float))
    assert np.max(np.abs(y - x)) <= 1e-13 * np.max(np.abs(x))
    cubic = np.polynomial.Polynomial([0.3, -1.0, 0.2, 0.05])  # reproduced exactly
    samples = cubic(np.arange(200.0))
    mid = np.arange(199.0) + 0.5
    got = _spline_evaluate(_spline_coefficients(samples), mid)
    assert np.max(np.abs(got - cubic(mid))) <= 1e-9 * np.max(np.abs(samples))


def test_end_cubics_are_polyfit():
    # one lstsq on polyfit's scaled matrix, both ends at once: polyfit's coefficients
    from geardyn.signals.tsa import _end_cubics

    rng = np.random.default_rng(5)
    for scale in (1e-6, 1.0, 3e5):
        x = (scale * rng.normal(size=50)).astype(np.float32).astype(float)
        head, tail = _end_cubics(x)
        fit = np.polynomial.polynomial.polyfit
        assert np.array_equal(head, fit(np.arange(4.0), x[:4], 3))
        assert np.array_equal(tail, fit(np.arange(4.0), x[-4:], 3))


def test_averaging_kernel_is_the_b_spline_sum_written_out():
    # the compiled average over revolutions against the cubic B-spline basis written out
    # with numpy (beta3 at the four neighbours, Unser 1999), and the constant-speed path
    # (times formed in the kernel) against the same times passed in, as the tacho path does
    from geardyn.signals.tsa import _PAD, _spline_average, _spline_coefficients

    def beta3(u):
        u = np.abs(u)
        return np.where(u < 1, 2 / 3 - u**2 + u**3 / 2, np.where(u < 2, (2 - u) ** 3 / 6, 0.0))

    x = np.random.default_rng(6).normal(size=6000)
    c = _spline_coefficients(x)
    revolutions, n_points, f_shaft = 4, 1403, 37.0  # 1383.8 samples per rev
    turns = (np.arange(revolutions)[:, None] + np.arange(n_points) / n_points).ravel()
    times = turns / f_shaft
    position = times * FS + _PAD
    base = np.floor(position).astype(int)
    want = sum(c[base + k] * beta3(position - (base + k)) for k in (-1, 0, 1, 2))
    want = want.reshape(revolutions, n_points).mean(axis=0)
    top = x.size - 1.0
    constant = _spline_average(c, np.empty(0), revolutions, n_points, f_shaft, FS, 0, top)
    given = _spline_average(c, times, revolutions, n_points, 1.0, FS, 0, top)
    assert np.max(np.abs(constant - want)) <= 1e-14 * np.max(np.abs(want))
    assert np.array_equal(constant, given)
