"""add_noise: the SNR it is asked for, Gaussian and white, reproducible."""

import numpy as np
import pytest

from geardyn import GearDesignError
from geardyn.signals import add_noise, kurtosis, spectrum

N = 200_000


def test_snr_is_the_requested_one_within_sampling_error():
    # sigma^2 = P_s 10^(-SNR/10); one draw of n samples: SNR std 4.34 sqrt(2/n) = 0.014 dB.
    clean = 2.0 * np.sin(2 * np.pi * 50 * np.arange(N) / 10_000)
    noisy = add_noise(clean, 12.0, np.random.default_rng(5))
    noise = noisy - clean
    snr = 10 * np.log10(np.mean(clean**2) / np.mean(noise**2))
    assert snr == pytest.approx(12.0, abs=0.06)
    assert np.mean(noise) == pytest.approx(0.0, abs=5 * np.std(noise) / np.sqrt(N))
    assert kurtosis(noise) == pytest.approx(3.0, abs=0.06)  # Gaussian; estimate std 0.011


def test_noise_is_white():
    # White: flat spectrum; band means at low and high frequency agree (each over 2000 bins
    # of a chi^2_2 variable: ~2 % each).
    noise = add_noise(np.ones(N), 0.0, 9) - 1.0
    power = spectrum(noise, 1.0, "hann").amplitude[1:] ** 2
    assert power[1000:3000].mean() / power[-3000:-1000].mean() == pytest.approx(1.0, rel=0.1)


def test_same_seed_same_noise_and_generator_accepted():
    x = np.linspace(-1, 1, 1000)
    np.testing.assert_array_equal(add_noise(x, 20.0, 42), add_noise(x, 20.0, 42))
    a = add_noise(x, 20.0, np.random.default_rng(42))
    np.testing.assert_array_equal(a, add_noise(x, 20.0, 42))  # a seed is default_rng(seed)


@pytest.mark.parametrize(
    ("signal", "snr_db", "rng", "message"),
    [
        (np.ones(10), 10.0, None, r"rng must be a numpy Generator or an integer seed >= 0"),
        (np.ones(10), 10.0, -3, r"rng must be a numpy Generator or an integer seed >= 0.*-3"),
        (np.zeros(10), 10.0, 0, r"signal must have nonzero power to set an SNR"),
        (np.ones(10), 500.0, 0, r"snr_db must be in \[-60, 200\]; got 500.0"),
        (np.ones((3, 3)), 10.0, 0, r"signal must be a 1-D array"),
    ],
)
def test_bad_input(signal, snr_db, rng, message):
    with pytest.raises(GearDesignError, match=message):
        add_noise(signal, snr_db, rng)
