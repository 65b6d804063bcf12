"""Condition indicators on hand-checkable cases: moments of known distributions and
waveforms, FM0 of mesh tones, ER and SER of known spectra, scale invariance."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geardyn import GearDesignError
from geardyn.signals import (
    crest_factor,
    decompose,
    energy_ratio,
    fm0,
    fm4,
    indicators,
    kurtosis,
    m6a,
    m8a,
    na4,
    rms,
    sidebands,
    tsa,
    tsa_sideband_energy_ratio,
)

TEETH = 23
N = 1840  # 23 x 80: a multiple of 2 z, so that z theta = pi falls on a sample
THETA = 2 * np.pi * np.arange(N) / N


def test_moments_of_a_sinusoid():
    # E[sin^2] = 1/2, E[sin^4] = 3/8, E[sin^6] = 5/16, E[sin^8] = 35/128 over whole periods:
    # kurtosis 1.5, M6A (5/16)/(1/8) = 2.5, M8A (35/128)/(1/16) = 4.375; crest sqrt 2.
    x = 3.0 * np.sin(7 * THETA + 0.2)
    assert kurtosis(x) == pytest.approx(1.5, rel=1e-12)
    assert m6a(x) == pytest.approx(2.5, rel=1e-12)
    assert m8a(x) == pytest.approx(4.375, rel=1e-12)
    assert rms(x) == pytest.approx(3.0 / np.sqrt(2), rel=1e-12)
    assert crest_factor(3.0 * np.cos(7 * THETA)) == pytest.approx(np.sqrt(2), rel=1e-12)


def test_moments_of_gaussian_noise():
    # Gaussian central moments 3, 15, 105 sigma^k. Estimator std for n = 2e5:
    # sqrt(24/n) = 0.011 (kurtosis), ~0.25 (M6A), ~4 (M8A); tolerances ~5 sigma.
    x = np.random.default_rng(3).normal(2.0, 0.7, 200_000)
    assert kurtosis(x) == pytest.approx(3.0, abs=0.06)
    assert m6a(x) == pytest.approx(15.0, abs=1.3)
    assert m8a(x) == pytest.approx(105.0, abs=20.0)


@pytest.mark.parametrize("spikes", [1, 5, 40])
def test_kurtosis_of_an_impulse_train_is_the_bernoulli_value(spikes):
    # Unit impulses on a fraction p of the points: a Bernoulli(p) sample,
    # kurtosis = (1 - 3 p + 3 p^2) / (p (1 - p)).
    x = np.zeros(N)
    x[:: N // spikes][:spikes] = 1.0
    p = spikes / N
    assert kurtosis(x) == pytest.approx((1 - 3 * p + 3 * p * p) / (p * (1 - p)), rel=1e-10)
    assert fm4(x) == pytest.approx(kurtosis(x), rel=1e-14)  # same statistic, on d


def test_square_wave_kurtosis_is_one():
    # +-a with equal weight: m4 = a^4, m2 = a^2.
    assert kurtosis(np.sign(np.sin(THETA + 0.01))) == pytest.approx(1.0, rel=1e-12)


def test_fm0_of_mesh_tones():
    # Pure mesh tone A cos(z theta): peak-to-peak 2A over A -> 2.
    assert fm0(0.8 * np.cos(TEETH * THETA), TEETH) == pytest.approx(2.0, rel=1e-12)
    # cos(phi) + 0.25 cos(2 phi): max 1.25 at phi = 0, min -0.75 at phi = pi (derivative
    # -sin(phi)(1 + cos(phi)) = 0) -> FM0 = 2 / 1.25 = 1.6.
    x = np.cos(TEETH * THETA) + 0.25 * np.cos(2 * TEETH * THETA)
    assert fm0(x, TEETH) == pytest.approx(1.6, rel=1e-12)


def test_energy_ratio_of_known_components():
    # x = A cos(z theta) + B cos(5 theta): d = B cos(5 theta), y = A cos(z theta) -> ER = B/A.
    result = decompose(2.0 * np.cos(TEETH * THETA) + 0.3 * np.cos(5 * THETA), TEETH)
    assert energy_ratio(result.difference, result.regular) == pytest.approx(0.15, rel=1e-10)


def test_na4_normalises_by_the_run_average_variance():
    # NA4 = kurtosis x (var_now / mean var_run)^2: equal variances -> kurtosis; a run mean
    # twice the current variance -> kurtosis / 4 (Zakrajsek et al. 1993).
    r = np.sin(3 * THETA) + 0.2 * np.sin(50 * THETA)
    v = np.var(r)
    assert na4(r) == pytest.approx(kurtosis(r), rel=1e-14)
    assert na4(r, [v, v]) == pytest.approx(kurtosis(r), rel=1e-12)
    assert na4(r, [v, 3 * v]) == pytest.approx(kurtosis(r) / 4, rel=1e-12)


def test_tsa_ser_of_am_is_the_modulation_index_and_matches_the_raw_spectrum():
    # A (1 + m cos theta) cos(z theta): sidebands m A / 2 at z +- 1 -> SER = m; read on the
    # TSA's exact bins and, independently, on the flat-top spectrum of the raw signal.
    fs, f_shaft, m = 51200.0, 30.0, 0.35
    t = np.arange(int(fs)) / fs
    x = (1 + m * np.cos(2 * np.pi * f_shaft * t)) * np.cos(2 * np.pi * 690.0 * t)
    x += 0.5 * np.cos(2 * np.pi * 1380.0 * t)
    ser_tsa = tsa_sideband_energy_ratio(tsa(x, fs, f_shaft, teeth=TEETH).average, TEETH, (1, 2))
    np.testing.assert_allclose(ser_tsa, [m, 0.0], atol=1e-4)
    ser_raw = sidebands(x, fs, 690.0, f_shaft, harmonics=(1, 2)).ser
    np.testing.assert_allclose(ser_raw, [m, 0.0], atol=1e-3)


def test_healthy_gear_signal_gives_gaussian_difference_statistics(spline_noise_gain):
    # Mesh harmonics + white noise: d is filtered Gaussian noise, FM4 ~ 3 and M6A ~ 15.
    # N = 1725 points: std of the kurtosis estimate sqrt(24/1725) = 0.12 -> tolerance 0.4;
    # ~1.0 for M6A -> tolerance 4.
    fs, f_shaft = 51200.0, 30.0
    t = np.arange(int(fs)) / fs
    x = np.cos(2 * np.pi * 690 * t) + 0.4 * np.cos(2 * np.pi * 1380 * t + 0.3)
    x += 0.3 * np.random.default_rng(11).standard_normal(t.size)
    values = indicators(x, fs, f_shaft, teeth=TEETH)
    assert values.fm4 == pytest.approx(3.0, abs=0.4)
    assert values.na4 == pytest.approx(3.0, abs=0.4)
    assert values.m6a == pytest.approx(15.0, abs=4.0)
    # 2 lines A1, A2 in phase-shifted sum: FM0 just below 2 (p2p vs A1 + A2)
    assert 1.5 < values.fm0 < 2.05
    # ER: noise left after 29 averages, sigma / sqrt(29), times the spline's variance gain
    # (conftest), minus the 112 of 863 order bins removed from d (DC, 37 mesh harmonics,
    # 74 first sidebands), over RMS(y) = sqrt((1 + 0.16) / 2). Estimate std ~2.6 %.
    kept = (863 - 112) / 863
    expected = 0.3 / np.sqrt(29) * np.sqrt(spline_noise_gain * kept) / np.sqrt(0.58)
    assert values.energy_ratio == pytest.approx(expected, rel=0.08)
    d = values.as_dict()
    assert list(d)[:3] == ["rms", "peak", "crest_factor"]
    assert {"ser_h1", "ser_h2", "ser_h3"} <= set(d) and len(d) == 13


@settings(max_examples=25, deadline=None)
@given(scale=st.floats(1e-4, 1e4), seed=st.integers(0, 2**16))
def test_dimensionless_indicators_are_scale_invariant(scale, seed):
    # Every indicator but RMS and peak is a ratio of homogeneous quantities.
    rng = np.random.default_rng(seed)
    x = np.cos(TEETH * THETA) + 0.3 * rng.standard_normal(N)
    base = indicators(decompose(x, TEETH)).as_dict()
    scaled = indicators(decompose(scale * x, TEETH)).as_dict()
    for name, value in base.items():
        factor = scale if name in ("rms", "peak") else 1.0
        assert scaled[name] == pytest.approx(factor * value, rel=1e-8, abs=1e-12), name


def test_bad_input_raises_clear_errors():
    with pytest.raises(GearDesignError, match=r"x must vary: its variance is 0"):
        kurtosis(np.full(100, 2.0))
    with pytest.raises(GearDesignError, match=r"x must be finite everywhere; got inf at index 2"):
        rms([1.0, 2.0, np.inf])
    with pytest.raises(GearDesignError, match=r"with a TSA, the averaging parameters are "
                                              r"already fixed; got \['fs'\]"):
        indicators(decompose(np.cos(TEETH * THETA), TEETH), fs=1000.0)
    with pytest.raises(GearDesignError, match=r"a raw signal needs fs and teeth; got fs=None"):
        indicators(np.ones(100))
    with pytest.raises(GearDesignError, match=r"above the TSA's Nyquist order N/2 = 920"):
        tsa_sideband_energy_ratio(np.cos(TEETH * THETA), TEETH, harmonics=(40,))
    with pytest.raises(GearDesignError, match=r"run_variances must all be > 0; got min -1.0"):
        na4(np.sin(THETA), [1.0, -1.0])
    with pytest.raises(GearDesignError, match=r"average must contain the mesh frequency"):
        fm0(np.sin(3 * THETA), TEETH)


def _literature(x, d, r, y, teeth, harmonics=(1, 2, 3), orders=6):
    """The indicators written out from their definitions (Lebold et al. 2000; user guide),
    with numpy's sums and powers: the reference of the shared computation."""
    n = x.size

    def moment(v, p):
        c = v - v.mean()
        return n ** (p / 2 - 1) * np.sum(c**p) / np.sum(c**2) ** (p / 2)

    amplitude = 2 * np.abs(np.fft.fft(x))[: n // 2 + 1] / n
    amplitude[[0, -1]] /= 2  # orders 0 and N/2 (N even) have no mirror image
    mesh = teeth * np.arange(1, (n // 2) // teeth + 1)
    ser = [sum(amplitude[h * teeth - s] + amplitude[h * teeth + s] for s in range(1, orders + 1))
           / amplitude[h * teeth] for h in harmonics]
    values = {"rms": np.sqrt(np.mean(x**2)), "peak": np.max(np.abs(x)),
              "kurtosis": moment(x, 4), "fm0": (x.max() - x.min()) / amplitude[mesh].sum(),
              "fm4": moment(d, 4), "na4": moment(r, 4), "m6a": moment(d, 6),
              "m8a": moment(d, 8), "energy_ratio": np.sqrt(np.mean(d**2) / np.mean(y**2))}
    values["crest_factor"] = values["peak"] / values["rms"]
    values.update({f"ser_h{h}": v for h, v in zip(harmonics, ser, strict=True)})
    return values


@pytest.mark.parametrize("case", ["noise", "impulses", "float32 healthy"])
def test_shared_computation_equals_the_definitions(case):
    # indicators() computes each moment in one pass and reads FM0 and SER on the spectrum the
    # TSA already has: equal to the definitions to rounding (sums in another order, x^p by
    # products; measured <= 1.2e-14 relative, M8A, N = 1840). The float32 healthy case is what
    # a noise-free dataset sample holds: d and r are the float32 rounding (~1e-8 of x).
    rng = np.random.default_rng(21)
    x = (np.cos(TEETH * THETA) + 0.3 * np.cos(2 * TEETH * THETA + 0.4)
         + 0.1 * np.cos(3 * TEETH * THETA + 1.0))
    if case == "noise":
        x = x + 0.2 * rng.standard_normal(N)
    elif case == "impulses":
        x = x + 0.1 * np.cos(THETA) * np.cos(TEETH * THETA) + np.where(
            np.arange(N) % 613 == 5, 2.0, 0.0)
    else:
        x = x.astype(np.float32).astype(float)
    parts = decompose(x, TEETH)
    got = indicators(parts).as_dict()
    want = _literature(parts.average, parts.difference, parts.residual, parts.regular, TEETH)
    assert got.keys() == want.keys()
    for name, value in want.items():
        # SER: sidebands over the carrier, whose DFT rounding is ~1e-16 of the carrier (the
        # whole SER of the noise-free cases)
        floor = 1e-14 if name.startswith("ser") else 0.0
        assert got[name] == pytest.approx(value, rel=1e-13, abs=floor), name


def test_shared_computation_keeps_na4_over_a_run_and_other_ser_harmonics():
    rng = np.random.default_rng(22)
    x = np.cos(TEETH * THETA) + 0.05 * np.cos(22 * THETA) + 0.1 * rng.standard_normal(N)
    parts = decompose(x, TEETH)
    m2 = np.var(parts.residual)
    got = indicators(parts, run_variances=[0.5 * m2, m2], ser_harmonics=[2, 5], ser_orders=4)
    want = _literature(parts.average, parts.difference, parts.residual, parts.regular, TEETH,
                       harmonics=(2, 5), orders=4)
    # NA4 over the run (Zakrajsek et al. 1993): m4 / mean(variances)^2 = kurtosis / 0.75^2
    assert got.na4 == pytest.approx(want["na4"] / 0.75**2, rel=1e-13)
    assert got.ser == pytest.approx((want["ser_h2"], want["ser_h5"]), rel=1e-13)


def test_tsa_built_by_hand_gets_the_checks_and_its_own_spectrum():
    # A TSA made directly (not by tsa/decompose) is checked as before: the shared computation
    # hands over to the one-by-one functions, which name the bad signal; a replaced average
    # gets its own spectrum, not the one cached for the TSA it was made from.
    from dataclasses import replace

    parts = decompose(np.cos(TEETH * THETA) + 0.1 * np.sin(3 * THETA), TEETH)
    with pytest.raises(GearDesignError, match=r"difference must vary: its variance is 0"):
        indicators(replace(parts, difference=np.zeros(N)))
    residual = parts.residual.copy()
    residual[7] = np.nan
    with pytest.raises(GearDesignError, match=r"residual must be finite everywhere; got nan "
                                              r"at index 7"):
        indicators(replace(parts, residual=residual))
    with pytest.raises(GearDesignError, match=r"regular must not be zero"):
        indicators(replace(parts, regular=np.zeros(N)))
    as_lists = replace(parts, **{k: list(getattr(parts, k)) for k in
                                 ("average", "regular", "residual", "difference")})
    assert indicators(as_lists).as_dict() == pytest.approx(indicators(parts).as_dict(),
                                                           rel=1e-13)
    doubled = replace(parts, average=2.0 * parts.average)
    assert indicators(doubled).fm0 == pytest.approx(indicators(parts).fm0, rel=1e-13)
    assert doubled.order_amplitudes()[TEETH] == pytest.approx(2.0, rel=1e-12)
