"""Amplitude spectra: plain, in shaft orders, and of the envelope.

All spectra are one-sided *peak* amplitude spectra: a sinusoid ``A cos(2 pi f t)`` that falls
on a bin reads ``A`` at ``f`` whatever the window, because the window's coherent gain
``sum(w) / n`` is divided out. Between bins a window loses up to its scalloping loss (Hann:
1.42 dB, i.e. x 0.849; the HFT95 flat-top used here: 0.0044 dB, i.e. 0.05 %), which is why
amplitude measurements of lines whose frequency is not known to the bin use
``window="flattop"``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from geardyn._errors import GearDesignError
from geardyn._validate import (
    require_bool,
    require_choice,
    require_int,
    require_memory,
    require_positive,
)
from geardyn.signals._checks import as_signal, freeze, require_below_nyquist, require_fs

__all__ = ["Spectrum", "WINDOWS", "envelope_spectrum", "order_spectrum", "spectrum"]


def _signal():
    """scipy.signal, imported on first use: it is the slowest import of the package (seconds on
    a loaded host) and a dataset's parent process never needs it."""
    import scipy.signal

    return scipy.signal


# geardyn name -> scipy.signal.get_window name; all periodic ("DFT-even") windows.
# "flattop" is Heinzel's HFT95 (built below), not scipy's "flattop": HFT95 keeps the amplitude
# within 0.0044 dB (0.05 %) at any bin offset, scipy's within 0.0098 dB (0.11 %).
WINDOWS = {
    "hann": "hann",
    "flattop": "HFT95",
    "rectangular": "boxcar",
    "hamming": "hamming",
    "blackmanharris": "blackmanharris",
}
# HFT95 cosine-sum coefficients: Heinzel, Ruediger & Schilling (2002), table of flat tops
# (peak side lobe -95 dB, NENBW 3.8112 bins).
_HFT95 = (1.0, -1.9383379, 1.3045202, -0.4028270, 0.0350665)


@dataclass(frozen=True, eq=False)
class Spectrum:
    """One-sided peak-amplitude spectrum.

    Attributes
    ----------
    frequency_hz : ndarray, shape (n_bins,)
        Bin frequencies [Hz], from 0 to fs/2.
    amplitude : ndarray, shape (n_bins,)
        Peak amplitude per bin, in the unit of the signal (e.g. m/s^2).
    fs : float
        Sampling rate of the analysed signal [Hz].
    window : str
        Window name (one of :data:`WINDOWS`).
    n_samples : int
        Samples analysed.
    nfft : int
        FFT length (>= n_samples; zero-padded beyond).
    db : bool
        Whether the caller asked for dB; plots and :meth:`to_pandas` follow it.
    db_reference : float
        Amplitude that reads 0 dB, in the signal unit.
    shaft_frequency_hz : float or None
        Shaft frequency [Hz] for an order axis (set by :func:`order_spectrum`).
    kind : str
        ``"amplitude"`` or ``"envelope"``.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn import signals
    >>> fs = 51200.0
    >>> t = np.arange(int(fs)) / fs
    >>> spec = signals.spectrum(np.sin(2 * np.pi * 100.0 * t), fs, db=True)
    >>> spec.window, spec.n_samples, float(spec.frequency_hz[-1])
    ('hann', 51200, 25600.0)
    >>> spec.to_pandas().columns.tolist()
    ['amplitude', 'level_db']
    """

    frequency_hz: np.ndarray
    amplitude: np.ndarray
    fs: float
    window: str
    n_samples: int
    nfft: int
    db: bool = False
    db_reference: float = 1.0
    shaft_frequency_hz: float | None = None
    kind: str = "amplitude"

    @property
    def resolution_hz(self) -> float:
        """Bin spacing fs / nfft [Hz]."""
        return self.fs / self.nfft

    @property
    def level_db(self) -> np.ndarray:
        """``20 log10(amplitude / db_reference)`` [dB]; exact zeros read -inf-like -6000 dB."""
        tiny = np.finfo(float).tiny  # avoids log10(0) warnings; far below any real level
        return 20.0 * np.log10(np.maximum(self.amplitude, tiny) / self.db_reference)

    @property
    def values(self) -> np.ndarray:
        """What was asked for: ``level_db`` when ``db`` else ``amplitude``."""
        return self.level_db if self.db else self.amplitude

    @property
    def order(self) -> np.ndarray:
        """Bin frequencies in shaft orders, ``frequency_hz / shaft_frequency_hz`` [-]."""
        if self.shaft_frequency_hz is None:
            raise GearDesignError(
                "Spectrum.order needs shaft_frequency_hz; got None (use order_spectrum())"
            )
        return self.frequency_hz / self.shaft_frequency_hz

    def peak(self, frequency_hz, tolerance_hz: float | None = None, *, refine: bool = False):
        r"""Largest line within ``tolerance_hz`` of each expected frequency.

        Parameters
        ----------
        frequency_hz : float or array_like
            Expected line frequencies [Hz], each in [0, fs/2].
        tolerance_hz : float, optional
            Half-width of the search band [Hz]; default one bin. The nearest bin is always
            searched, so a tolerance below half a bin still finds a line.
        refine : bool
            Interpolate between the largest bin and its larger neighbour, exactly for one
            sinusoid (windows ``"hann"`` and ``"rectangular"``, no zero padding): frequency
            and amplitude of a line off the bin grid, instead of the bin's.

        Returns
        -------
        (frequency_hz, amplitude) : tuple of ndarray
            Frequency of the largest bin found [Hz] and its amplitude (signal unit), shaped as
            the input (refined if asked).

        Notes
        -----
        With :math:`\rho = A_{k\pm1} / A_k` (the larger neighbour) the line lies
        :math:`\pm\delta` bins from bin k, where for Hann :math:`\delta = (2\rho - 1)/(1 + \rho)`
        and for the rectangular window :math:`\delta = \rho / (1 + \rho)`; its amplitude is
        :math:`A_k / W(\delta)` with :math:`W = \mathrm{sinc}\,\delta / (1 - \delta^2)` (Hann)
        or :math:`\mathrm{sinc}\,\delta`, the window kernels for n >> 1 (Grandke 1983,
        "Interpolation algorithms for discrete Fourier transforms of weighted signals,"
        IEEE Trans. Instrum. Meas. 32(2)).
        """
        expected = np.asarray(frequency_hz, dtype=float)
        df = self.resolution_hz
        tol = df if tolerance_hz is None else require_positive("tolerance_hz", tolerance_hz)
        top = self.frequency_hz[-1]
        if expected.size and (not np.all(np.isfinite(expected)) or expected.min() < 0
                              or expected.max() > top + 1e-9 * top):
            raise GearDesignError(
                f"frequency_hz must be in [0, fs/2 = {top:g}] Hz; got "
                f"{expected.min():g} .. {expected.max():g}"
            )
        flat = expected.ravel()
        nearest = np.rint(flat / df).astype(int)
        lo = np.minimum(np.ceil((flat - tol) / df - 1e-9).astype(int), nearest)
        hi = np.maximum(np.floor((flat + tol) / df + 1e-9).astype(int), nearest)
        lo = np.clip(lo, 0, self.amplitude.size - 1)
        hi = np.clip(hi, 0, self.amplitude.size - 1)
        width = int((hi - lo).max(initial=0)) + 1
        idx = lo[:, None] + np.arange(width)[None, :]
        inside = idx <= hi[:, None]
        idx = np.where(inside, idx, lo[:, None])
        amps = np.where(inside, self.amplitude[idx], -np.inf)
        best = idx[np.arange(flat.size), np.argmax(amps, axis=1)]
        shape = expected.shape
        if not refine:
            return self.frequency_hz[best].reshape(shape), self.amplitude[best].reshape(shape)
        found_hz, amplitude = self._refine(best)
        return found_hz.reshape(shape), amplitude.reshape(shape)

    def _refine(self, best: np.ndarray):
        if self.window not in ("hann", "rectangular") or self.nfft != self.n_samples:
            raise GearDesignError(
                "refine needs window 'hann' or 'rectangular' without zero padding; got "
                f"window={self.window!r}, nfft={self.nfft} for {self.n_samples} samples"
            )
        a = self.amplitude
        k = np.clip(best, 1, a.size - 2)  # a line on the first/last bin is not interpolated
        upper = a[k + 1] >= a[k - 1]
        rho = np.where(upper, a[k + 1], a[k - 1]) / np.where(a[k] > 0, a[k], 1.0)
        if self.window == "hann":
            delta = np.clip((2.0 * rho - 1.0) / (1.0 + rho), 0.0, 1.0)
            kernel = np.sinc(delta) / (1.0 - np.minimum(delta, 0.999) ** 2)
        else:
            delta = rho / (1.0 + rho)
            kernel = np.sinc(delta)
        sign = np.where(upper, 1.0, -1.0)
        found = (k + sign * delta) * self.resolution_hz
        return found, a[k] / kernel

    def to_pandas(self):
        """DataFrame indexed by ``frequency_hz`` with ``amplitude`` and ``level_db`` columns.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        frame = pd.DataFrame(
            {"amplitude": self.amplitude, "level_db": self.level_db},
            index=pd.Index(self.frequency_hz, name="frequency_hz"),
        )
        if self.shaft_frequency_hz is not None:
            frame.insert(0, "order", self.order)
        return frame


def _window(name: str, n: int) -> np.ndarray:
    require_choice("window", name, WINDOWS)
    if name == "flattop":
        phase = 2.0 * np.pi * np.arange(n) / n  # periodic, like get_window(fftbins=True)
        window = np.zeros(n)
        for k, c in enumerate(_HFT95):
            window = window + c * np.cos(k * phase)
        return window
    return _signal().get_window(WINDOWS[name], n, fftbins=True)


def spectrum(signal: ArrayLike, fs: float, window: str = "hann", *, nfft: int | None = None,
             db: bool = False,
             db_reference: float = 1.0) -> Spectrum:
    r"""One-sided peak-amplitude spectrum, amplitude-correct for a sinusoid.

    Parameters
    ----------
    signal : array_like, shape (n,)
        Samples, any unit (e.g. acceleration [m/s^2]).
    fs : float
        Sampling rate [Hz].
    window : {"hann", "flattop", "rectangular", "hamming", "blackmanharris"}
        Window applied to the whole record. ``"flattop"`` for amplitudes of lines off the bin
        grid (HFT95 flat-top [2]_, scalloping < 0.0044 dB = 0.05 %), ``"hann"`` for
        resolution, ``"rectangular"`` for exactly periodic records (e.g. a TSA).
    nfft : int, optional
        FFT length >= n (zero padding interpolates the spectrum; it adds no resolution).
    db : bool
        Mark the result as wanted in dB (``Spectrum.values`` then returns ``level_db``).
    db_reference : float
        Amplitude read as 0 dB, in the signal unit [default 1, i.e. dB re 1 unit; ISO 1683
        uses 1e-6 m/s^2 for acceleration].

    Returns
    -------
    Spectrum

    Notes
    -----
    With the window :math:`w_n` and :math:`X_k = \sum_n w_n x_n e^{-2\pi i kn/N_{fft}}`,

    .. math:: A_k = \frac{2 |X_k|}{\sum_n w_n} \quad (0 < k < N_{fft}/2), \qquad
              A_0 = \frac{|X_0|}{\sum_n w_n}

    (and likewise halved at the Nyquist bin): :math:`\sum w_n / n` is the window's coherent
    gain, so a sinusoid on a bin reads its peak amplitude. Levels are
    :math:`L = 20 \log_{10}(A / A_{ref})`.

    References
    ----------
    .. [1] F. J. Harris, "On the use of windows for harmonic analysis with the discrete Fourier
       transform," Proc. IEEE, vol. 66, no. 1, pp. 51-83, 1978.
    .. [2] G. Heinzel, A. Ruediger and R. Schilling, "Spectrum and spectral density
       estimation by the Discrete Fourier transform (DFT), including a comprehensive list of
       window functions and some new flat-top windows," Max-Planck-Institut fuer
       Gravitationsphysik, 2002 (window HFT95).

    Examples
    --------
    The spectrum is amplitude-correct: a sinusoid of amplitude 2 shows as 2 at its frequency.

    >>> import numpy as np
    >>> from geardyn import signals
    >>> fs = 51200.0
    >>> t = np.arange(int(fs)) / fs
    >>> spec = signals.spectrum(2.0 * np.sin(2 * np.pi * 100.0 * t), fs)
    >>> k = int(np.argmax(spec.amplitude))
    >>> float(spec.frequency_hz[k]), round(float(spec.amplitude[k]), 9)
    (100.0, 2.0)
    """
    x = as_signal("signal", signal)
    fs = require_fs(fs)
    n = x.size
    nfft = n if nfft is None else require_int("nfft", nfft, low=n)
    # the padded input (8 B), its rfft (16 B per half bin) and the two result arrays
    require_memory("spectrum", 32.0 * nfft, {"nfft": nfft}, "about 32 B per FFT point")
    db_reference = require_positive("db_reference", db_reference)
    db = require_bool("db", db)
    w = _window(window, n)
    amplitude = np.abs(np.fft.rfft(x * w, nfft)) * (2.0 / w.sum())
    amplitude[0] *= 0.5
    if nfft % 2 == 0:
        amplitude[-1] *= 0.5
    frequency = np.fft.rfftfreq(nfft, 1.0 / fs)
    freeze(amplitude, frequency)
    return Spectrum(frequency, amplitude, fs, window, n, nfft, bool(db), db_reference)


def order_spectrum(signal: ArrayLike, fs: float, shaft_frequency_hz: float, window: str = "hann", *,
                   nfft: int | None = None, db: bool = False,
                   db_reference: float = 1.0) -> Spectrum:
    """Amplitude spectrum on a shaft-order axis, for a *constant*, known shaft speed.

    The order axis is simply ``frequency_hz / shaft_frequency_hz`` (no angular resampling):
    right for constant speed. For a varying speed, resample in angle with a tachometer:
    ``tsa(signal, fs, tacho=..., teeth=...).order_spectrum()`` gives the synchronous part on
    exact integer orders.

    Parameters
    ----------
    signal : array_like, shape (n,)
        Samples, any unit.
    fs : float
        Sampling rate [Hz].
    shaft_frequency_hz : float
        Shaft rotation frequency [Hz], in (0, fs/2).
    window, nfft, db, db_reference
        As in :func:`spectrum`.

    Returns
    -------
    Spectrum
        With ``shaft_frequency_hz`` set, so that ``.order`` gives the order axis [-].

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn import signals
    >>> fs = 51200.0
    >>> t = np.arange(int(fs)) / fs
    >>> spec = signals.order_spectrum(np.cos(2 * np.pi * 690.0 * t), fs, shaft_frequency_hz=30.0)
    >>> round(float(spec.order[np.argmax(spec.amplitude)]), 6)   # the mesh order z = 23
    23.0
    """
    fs = require_fs(fs)
    shaft = require_positive("shaft_frequency_hz", shaft_frequency_hz)
    require_below_nyquist("shaft_frequency_hz", shaft, fs, "the shaft frequency itself")
    spec = spectrum(signal, fs, window, nfft=nfft, db=db, db_reference=db_reference)
    return Spectrum(spec.frequency_hz, spec.amplitude, fs, window, spec.n_samples, spec.nfft,
                    spec.db, spec.db_reference, shaft_frequency_hz=shaft)


def envelope_spectrum(signal: ArrayLike, fs: float, band: tuple[float, float],
                      window: str = "hann", *, filter_order: int = 4,
                      nfft: int | None = None, db: bool = False,
                      db_reference: float = 1.0) -> Spectrum:
    r"""Spectrum of the Hilbert envelope of the band-passed signal.

    Parameters
    ----------
    signal : array_like, shape (n,)
        Samples, any unit.
    fs : float
        Sampling rate [Hz].
    band : (float, float)
        Pass band ``(low_hz, high_hz)`` with 0 < low < high < fs/2, usually a band of
        structural resonances excited by the impacts.
    window, nfft, db, db_reference
        As in :func:`spectrum`.
    filter_order : int
        Order of the Butterworth band-pass prototype (applied forwards and backwards, so zero
        phase and twice the attenuation in dB).

    Returns
    -------
    Spectrum
        ``kind="envelope"``; the envelope's mean is removed, so the DC bin is ~0. An amplitude
        modulation ``A (1 + m cos(2 pi f_mod t))`` of a carrier inside the band reads ``A m`` at
        ``f_mod``.

    Notes
    -----
    :math:`e(t) = |x_b(t) + i \mathcal{H}[x_b](t)|`, with :math:`x_b` the band-passed signal
    and :math:`\mathcal{H}` the Hilbert transform; then :func:`spectrum` of :math:`e - \bar e`.

    References
    ----------
    .. [1] R. B. Randall, Vibration-based Condition Monitoring, Wiley, 2011, ch. 3.

    Examples
    --------
    A 30 Hz amplitude modulation of a 5 kHz resonance shows at 30 Hz in the envelope:

    >>> import numpy as np
    >>> from geardyn import signals
    >>> fs = 51200.0
    >>> t = np.arange(int(fs)) / fs
    >>> x = (1 + 0.5 * np.cos(2 * np.pi * 30.0 * t)) * np.cos(2 * np.pi * 5000.0 * t)
    >>> env = signals.envelope_spectrum(x, fs, band=(4000.0, 6000.0))
    >>> k = 1 + int(np.argmax(env.amplitude[1:]))   # past the DC bin
    >>> float(env.frequency_hz[k])
    30.0
    """
    x = as_signal("signal", signal, min_length=16)
    fs = require_fs(fs)
    try:
        low, high = (float(b) for b in band)
    except (TypeError, ValueError):
        raise GearDesignError(f"band must be a pair (low_hz, high_hz); got {band!r}") from None
    if not 0.0 < low < high < fs / 2.0:
        raise GearDesignError(
            f"band must satisfy 0 < low_hz < high_hz < fs/2 = {fs / 2:g} Hz; got {band!r}"
        )
    resolution = fs / x.size  # the record resolves nothing narrower than its bin spacing
    if high - low < 2.0 * resolution:
        raise GearDesignError(
            f"band must be at least 2 fs / n = {2.0 * resolution:.4g} Hz wide (two bins of this "
            f"{x.size}-sample record at fs = {fs:g} Hz); got {band!r}"
        )
    order = require_int("filter_order", filter_order, low=1, high=10)
    sos = _signal().butter(order, (low, high), btype="bandpass", fs=fs, output="sos")
    padlen = 3 * (2 * sos.shape[0] + 1)  # sosfiltfilt's default edge padding
    if x.size <= padlen:
        raise GearDesignError(
            f"signal must have more than {padlen} samples for a band-pass of filter_order="
            f"{order}; got {x.size}"
        )
    banded = _signal().sosfiltfilt(sos, x)
    envelope = np.abs(_signal().hilbert(banded))
    spec = spectrum(envelope - envelope.mean(), fs, window, nfft=nfft, db=db,
                    db_reference=db_reference)
    return Spectrum(spec.frequency_hz, spec.amplitude, fs, window, spec.n_samples, spec.nfft,
                    spec.db, spec.db_reference, kind="envelope")
