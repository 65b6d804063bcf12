r"""The levels of the mesh harmonics and their shaft sidebands, as a calibration compares them.

Two estimators of a line's amplitude, one per kind of record, that agree on a stationary line:

- ``"band"`` (a measured record, whose speed drifts): the line's power is spread over a few
  bins, so it is summed over a band around the expected frequency on a Welch power spectrum
  (Hann, 1 s segments, 50 % overlap): A = sqrt(2 sum_k P_k df) for |f_k - f| <= half width;
- ``"exact"`` (a simulated record of whole periods at a constant speed): the DFT at the line's
  own frequency, A = 2 |sum_n x_n exp(-2 pi i f n / fs)| / N.

Features are levels in dB: each mesh harmonic re the largest of those analysed, each sideband
h f_m +- f_shaft re its harmonic. They are ratios, so the unknown sensitivity and the unknown
absolute force level cancel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._validate import require_choice, require_positive
from geardyn.signals._checks import as_signal, require_fs

__all__ = ["LineFeatures", "estimate_mesh_frequency", "line_amplitudes", "line_features",
           "tsa_mesh_retention"]

FLOOR_DB = -100.0  # a feature below this (no line at all) is read as this: no -inf residuals
SEGMENT = 1.0      # [s] Welch segment of the band estimator: 1 Hz bins


def line_amplitudes(signal, fs, frequencies_hz, *, method: str = "band",
                    half_width_hz: float = 4.0) -> np.ndarray:
    """Peak amplitude of the lines at the given frequencies (signal unit), by ``method``."""
    x = as_signal("signal", signal)
    fs = require_fs(fs)
    method = require_choice("method", method, ("band", "exact"))
    freqs = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    if np.any(freqs >= fs / 2.0) or np.any(freqs <= 0.0):
        raise GearDesignError(f"line frequencies must be in (0, fs/2 = {fs / 2:g}) Hz; got "
                              f"{freqs.min():g} .. {freqs.max():g}")
    if method == "exact":
        n = np.arange(x.size)
        phase = np.exp(-2j * math.pi * np.outer(freqs, n) / fs)
        return 2.0 * np.abs(phase @ x) / x.size
    from scipy.signal import welch

    nperseg = min(x.size, int(round(SEGMENT * fs)))
    f, psd = welch(x - x.mean(), fs=fs, window="hann", nperseg=nperseg, scaling="density")
    df = f[1] - f[0]
    half = require_positive("half_width_hz", half_width_hz)
    out = np.empty(freqs.size)
    for i, fc in enumerate(freqs):
        band = np.abs(f - fc) <= max(half, df)
        out[i] = math.sqrt(2.0 * float(np.sum(psd[band])) * df)
    return out


def estimate_mesh_frequency(signal, fs, nominal_hz: float, search_hz: float | None = None
                            ) -> float:
    """Mean mesh frequency of a record [Hz]: the peak of the Hann spectrum near ``nominal_hz``,
    refined by the parabola through the log levels of the peak and its neighbours (zero
    padded 4x). ``search_hz``: half-width of the search (default 2 % of the nominal)."""
    x = as_signal("signal", signal)
    fs = require_fs(fs)
    nominal_hz = require_positive("nominal_hz", nominal_hz)
    search = 0.02 * nominal_hz if search_hz is None else require_positive("search_hz", search_hz)
    nfft = 1 << int(math.ceil(math.log2(4 * x.size)))
    spectrum = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(x.size), nfft))
    f = np.fft.rfftfreq(nfft, 1.0 / fs)
    band = np.flatnonzero(np.abs(f - nominal_hz) <= search)
    k = band[np.argmax(spectrum[band])]
    a, b, c = np.log(spectrum[k - 1: k + 2] + 1e-300)
    shift = 0.5 * (a - c) / (a - 2 * b + c) if (a - 2 * b + c) != 0 else 0.0
    return float(f[k] + shift * (f[1] - f[0]))


@dataclass(frozen=True)
class LineFeatures:
    """Levels of the mesh harmonics and their first sidebands, in dB (module docstring).

    Attributes
    ----------
    names : tuple of str
        ``"h2"`` (harmonic 2 re the largest), ``"h1-fp"`` / ``"h1+fg"`` (sideband of harmonic 1
        at -f_pinion / +f_gear, re harmonic 1), ...
    values_db : ndarray
    amplitudes : ndarray
        The line amplitudes behind them (signal unit), harmonics first then sidebands.
    mesh_frequency_hz : float

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.signals import line_features
    >>> fs = 25600.0
    >>> t = np.arange(int(fs)) / fs
    >>> x = np.sin(2 * np.pi * 766.0 * t) + 0.1 * np.sin(2 * np.pi * 1532.0 * t)
    >>> feats = line_features(x, fs, 766.0, (23, 46), harmonics=(1, 2), sideband_harmonics=(),
    ...                       method="exact")
    >>> {k: round(v, 3) for k, v in feats.as_dict().items()}
    {'h1': 0.0, 'h2': -20.0}
    """

    names: tuple
    values_db: np.ndarray
    amplitudes: np.ndarray
    mesh_frequency_hz: float

    def as_dict(self) -> dict[str, float]:
        """The features by name.

        Returns
        -------
        dict
            ``{name: level [dB]}``.
        """
        return {n: float(v) for n, v in zip(self.names, self.values_db, strict=True)}


def _db(ratio):
    return np.maximum(20.0 * np.log10(np.maximum(ratio, 1e-300)), FLOOR_DB)


def line_features(signal, fs, mesh_frequency_hz: float, teeth: tuple[int, int], *,
                  harmonics=(1, 2, 3, 4), sideband_harmonics=(1,), method: str = "band",
                  half_width_hz: float | None = None) -> LineFeatures:
    """The harmonic and sideband levels of one record.

    Parameters
    ----------
    signal, fs
        The record and its sampling rate [Hz].
    mesh_frequency_hz : float
        Its (mean) mesh frequency [Hz] (``estimate_mesh_frequency`` for a measured record).
    teeth : (int, int)
        (z_p, z_g): the shaft frequencies are f_m / z_p and f_m / z_g.
    harmonics, sideband_harmonics : sequences of int
        Mesh harmonics whose levels (re the largest of them) are features; harmonics whose
        first sidebands (-f_p, +f_p, -f_g, +f_g, re that harmonic) are features.
    method : {"band", "exact"}
        ``line_amplitudes``.
    half_width_hz : float, optional
        Band half-width; default 0.4 f_g (half way to the next gear sideband), at most 4 Hz.

    Returns
    -------
    LineFeatures

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.signals import line_features
    >>> fs, f_m = 25600.0, 766.0
    >>> t = np.arange(2 * int(fs)) / fs
    >>> x = (1 + 0.2 * np.cos(2 * np.pi * f_m / 23 * t)) * np.sin(2 * np.pi * f_m * t)
    >>> feats = line_features(x, fs, f_m, (23, 46), harmonics=(1,))
    >>> round(feats.as_dict()["h1-fp"], 1)          # AM index 0.2: each sideband m/2
    -20.0
    """
    from geardyn._validate import require_int

    if isinstance(teeth, (str, bytes)) or len(teeth) != 2:
        raise GearDesignError(f"teeth must be (z_p, z_g), two tooth counts; got {teeth!r}")
    z_p, z_g = (require_int(f"teeth[{i}]", t, 1, None) for i, t in enumerate(teeth))
    f_m = require_positive("mesh_frequency_hz", mesh_frequency_hz)
    f_p, f_g = f_m / z_p, f_m / z_g
    half = min(4.0, 0.4 * f_g) if half_width_hz is None else half_width_hz
    harmonics = tuple(require_int(f"harmonics[{i}]", h, 1, None) for i, h in enumerate(harmonics))
    sideband_harmonics = tuple(require_int(f"sideband_harmonics[{i}]", h, 1, None)
                               for i, h in enumerate(sideband_harmonics))
    if not harmonics:
        raise GearDesignError("harmonics must name at least one mesh harmonic; got ()")
    if sideband_harmonics and method == "band":
        from geardyn.signals.sidebands import BINS_PER_SIDEBAND

        # the shaft sidebands are f_g apart: a shorter record puts them in the carrier's bins
        # ("exact" reads a simulated record of whole periods, where each line has its own bin)
        span = as_signal("signal", signal).size / require_fs(fs)
        if span < BINS_PER_SIDEBAND / f_g * (1.0 - 1e-9):
            raise GearDesignError(
                f"signal must span at least {BINS_PER_SIDEBAND} revolutions of the slower shaft "
                f"({BINS_PER_SIDEBAND / f_g:.4g} s at f_g = {f_g:.4g} Hz) to resolve the shaft "
                f"sidebands of the mesh lines; got {span:.4g} s")
    offsets = (("-fp", -f_p), ("+fp", f_p), ("-fg", -f_g), ("+fg", f_g))
    freqs = [h * f_m for h in harmonics]
    for h in sideband_harmonics:
        freqs += [h * f_m + d for _, d in offsets]
    amplitude = line_amplitudes(signal, fs, freqs, method=method, half_width_hz=half)
    levels = amplitude[: len(harmonics)]
    names = [f"h{h}" for h in harmonics]
    values = list(_db(levels / levels.max()))
    for i, h in enumerate(sideband_harmonics):
        carrier = (amplitude[harmonics.index(h)] if h in harmonics else
                   line_amplitudes(signal, fs, [h * f_m], method=method, half_width_hz=half)[0])
        block = amplitude[len(harmonics) + 4 * i: len(harmonics) + 4 * (i + 1)]
        names += [f"h{h}{name}" for name, _ in offsets]
        values += list(_db(block / carrier))
    return LineFeatures(tuple(names), np.array(values), amplitude, f_m)


def tsa_mesh_retention(signal, fs, shaft_frequency_hz: float, teeth: int, *,
                       search_hz: float | None = None) -> tuple[float, float]:
    r"""Share of the mesh line a constant-speed time-synchronous average keeps.

    The mesh order's amplitude in ``signals.tsa`` at a constant shaft speed over all whole
    revolutions, over the line's amplitude in the spectrum (``"band"`` estimator). The speed
    is the one that keeps the most (a fine search around ``shaft_frequency_hz``, +-search_hz,
    default +-0.2 %, on the DFT at the mesh order over the averaged span, which is what the
    TSA's mesh order is up to the interpolation), so a drift loses what no constant speed can
    follow; 1.0 for a record at exactly constant speed.

    Parameters
    ----------
    signal : array_like
        The record.
    fs : float
        [Hz].
    shaft_frequency_hz : float
        Approximate shaft speed [Hz] (of the gear with ``teeth``).
    teeth : int
        Its tooth count (the mesh order).
    search_hz : float, optional
        Half-width of the speed search [Hz].

    Returns
    -------
    (retention, shaft_frequency_hz) : tuple of float
        The share [-] and the best constant speed [Hz].

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.signals import tsa_mesh_retention
    >>> fs = 25600.0
    >>> t = np.arange(2 * int(fs)) / fs
    >>> kept, speed = tsa_mesh_retention(np.sin(2 * np.pi * 23 * 33.3 * t), fs, 33.3, 23)
    >>> round(kept, 2)
    1.0
    """
    from geardyn import signals

    x = as_signal("signal", signal)
    fs = require_fs(fs)
    f0 = require_positive("shaft_frequency_hz", shaft_frequency_hz)
    search = 0.002 * f0 if search_hz is None else require_positive("search_hz", search_hz)
    n = np.arange(x.size)

    def mesh_order(f_shaft):
        revs = math.floor((x.size - 1) / fs * f_shaft + 1e-9)
        m = int(revs / f_shaft * fs)
        return abs(np.dot(x[:m], np.exp(-2j * math.pi * teeth * f_shaft * n[:m] / fs))) / m

    grid = f0 + search * np.linspace(-1.0, 1.0, 81)
    best = grid[int(np.argmax([mesh_order(f) for f in grid]))]
    step = grid[1] - grid[0]
    fine = best + step * np.linspace(-1.0, 1.0, 41)
    best = float(fine[int(np.argmax([mesh_order(f) for f in fine]))])
    average = signals.tsa(x, fs, shaft_frequency_hz=best, teeth=teeth)
    kept = average.order_amplitudes()[teeth]
    line = line_amplitudes(x, fs, [teeth * best])[0]
    return float(kept / line), best
