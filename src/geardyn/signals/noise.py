"""Additive white Gaussian noise at a prescribed signal-to-noise ratio."""

from __future__ import annotations

from numbers import Integral

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._validate import require_in_range
from geardyn.signals._checks import as_signal

__all__ = ["add_noise"]


def _generator(rng) -> np.random.Generator:
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, Integral) and not isinstance(rng, bool) and int(rng) >= 0:
        return np.random.default_rng(int(rng))
    raise GearDesignError(
        f"rng must be a numpy Generator or an integer seed >= 0 (results must be "
        f"reproducible); got {rng!r}"
    )


def add_noise(signal, snr_db, rng) -> np.ndarray:
    r"""Return ``signal`` plus white Gaussian noise at the given SNR.

    Parameters
    ----------
    signal : array_like, shape (n,)
        Clean signal, any unit.
    snr_db : float
        Signal-to-noise power ratio [dB], in [-60, 200].
    rng : numpy.random.Generator or int
        Random generator, or a seed for ``numpy.random.default_rng``.

    Returns
    -------
    ndarray, shape (n,)
        Noisy copy of the signal.

    Notes
    -----
    The noise variance is set from the signal's mean square power
    :math:`P_s = \overline{x^2}` (the mean included, as for any power):

    .. math:: \sigma^2 = P_s \, 10^{-\mathrm{SNR}/10}

    so the *expected* SNR is exact; one draw of n samples deviates by about
    :math:`4.3 \sqrt{2/n}` dB.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.signals import add_noise
    >>> x = np.sin(2 * np.pi * np.arange(100_000) / 100)
    >>> noisy = add_noise(x, 20.0, rng=0)
    >>> snr = 10 * np.log10(np.mean(x**2) / np.mean((noisy - x) ** 2))
    >>> bool(abs(snr - 20.0) < 0.1)
    True
    """
    x = as_signal("signal", signal, min_length=1)
    snr_db = require_in_range("snr_db", snr_db, -60.0, 200.0)
    generator = _generator(rng)
    power = float(np.mean(x * x))
    if power == 0.0:
        raise GearDesignError("signal must have nonzero power to set an SNR; got all zeros")
    sigma = np.sqrt(power * 10.0 ** (-snr_db / 10.0))
    return x + sigma * generator.standard_normal(x.size)
