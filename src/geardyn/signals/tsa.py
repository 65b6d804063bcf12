"""Time-synchronous averaging (TSA) and its regular, residual and difference signals."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numba import njit
from numpy.typing import ArrayLike
from scipy.interpolate import PchipInterpolator

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn._validate import require_int, require_memory, require_positive
from geardyn.signals._checks import as_signal, freeze, require_below_nyquist, require_fs
from geardyn.signals.spectrum import Spectrum

__all__ = ["TSA", "pulse_times", "tsa"]


@dataclass(frozen=True, eq=False)
class TSA:
    """Time-synchronous average over whole shaft revolutions, and its decomposition.

    Attributes
    ----------
    angle : ndarray, shape (points_per_rev,)
        Shaft angle [rad], uniform on [0, 2 pi) (endpoint excluded: the record is periodic).
        Angle 0 is the first tacho pulse, or t = 0 for a constant speed.
    average : ndarray, shape (points_per_rev,)
        The TSA x (signal unit).
    regular : ndarray, shape (points_per_rev,)
        y: the mesh harmonics of x (orders h z, h = 1 .. n_mesh_harmonics).
    residual : ndarray, shape (points_per_rev,)
        r: x minus its mean and the mesh harmonics (and shaft orders 1 .. remove_shaft_orders).
    difference : ndarray, shape (points_per_rev,)
        d: r minus the first-order sidebands (orders h z +- 1) of the mesh harmonics.
    teeth : int
        Tooth count z of the gear on this shaft.
    points_per_rev : int
        Points per revolution N.
    revolutions : int
        Revolutions averaged R.
    shaft_frequency_hz : float
        Mean shaft frequency over the averaged revolutions [Hz].
    mesh_orders : tuple of int
        Mesh orders h z removed from x to form r.
    remove_shaft_orders : int
        Low shaft orders 1 .. n also removed from r and d (0: none; Zakrajsek et al. 1993).

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.signals import decompose
    >>> angle = 2 * np.pi * np.arange(512) / 512
    >>> parts = decompose(2.0 * np.cos(23 * angle), teeth=23, shaft_frequency_hz=30.0)
    >>> round(float(parts.order_amplitudes()[23]), 12)   # the peak amplitude at order 23
    2.0
    >>> parts.to_pandas().columns.tolist()
    ['average', 'regular', 'residual', 'difference']
    """

    angle: np.ndarray
    average: np.ndarray
    regular: np.ndarray
    residual: np.ndarray
    difference: np.ndarray
    teeth: int
    points_per_rev: int
    revolutions: int
    shaft_frequency_hz: float
    mesh_orders: tuple[int, ...]
    remove_shaft_orders: int = 0

    @property
    def mesh_frequency_hz(self) -> float:
        """Mean mesh frequency z f_shaft [Hz]."""
        return self.teeth * self.shaft_frequency_hz

    def order_amplitudes(self) -> np.ndarray:
        """Peak amplitude of each integer shaft order 0 .. N/2 of the average (signal unit).

        One revolution holds every shaft order on an exact DFT bin (rectangular window, no
        leakage): ``A_k = 2 |X_k| / N`` (``|X_0| / N`` at order 0 and at N/2).

        Returns
        -------
        ndarray, shape (N // 2 + 1,)
            A_k for k = 0 .. N/2.
        """
        return _amplitudes(self._spectrum, len(self.average))

    @cached_property
    def _spectrum(self) -> np.ndarray:
        """The average's DFT ``rfft(average)`` (read-only), computed once: the order
        amplitudes, FM0 and the sideband energy ratios all read it (:func:`decompose` stores
        the one it computed)."""
        spectrum = np.fft.rfft(self.average)
        freeze(spectrum)
        return spectrum

    def order_spectrum(self) -> Spectrum:
        """The average's order spectrum as a :class:`Spectrum` (``.order`` = 0, 1, 2, ...).

        Returns
        -------
        Spectrum
        """
        amplitude = self.order_amplitudes()
        order = np.arange(amplitude.size, dtype=float)
        frequency = order * self.shaft_frequency_hz
        freeze(amplitude, frequency)
        fs_angular = self.points_per_rev * self.shaft_frequency_hz
        return Spectrum(frequency, amplitude, fs_angular, "rectangular", self.points_per_rev,
                        self.points_per_rev, shaft_frequency_hz=self.shaft_frequency_hz)

    def to_pandas(self):
        """DataFrame indexed by ``angle_deg`` with the four signals as columns.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        return pd.DataFrame(
            {"average": self.average, "regular": self.regular, "residual": self.residual,
             "difference": self.difference},
            index=pd.Index(np.degrees(self.angle), name="angle_deg"),
        )


def _order_amplitudes(x: np.ndarray) -> np.ndarray:
    return _amplitudes(np.fft.rfft(x), x.size)


def _amplitudes(spectrum: np.ndarray, n: int) -> np.ndarray:
    """Peak amplitudes from the rfft of n real samples: 2 |X_k| / n, |X_k| / n at 0 and n/2."""
    amplitude = np.abs(spectrum) * (2.0 / n)
    amplitude[0] *= 0.5
    if n % 2 == 0:
        amplitude[-1] *= 0.5
    return amplitude


def pulse_times(tacho: ArrayLike, fs: float, threshold: float | None = None) -> np.ndarray:
    """Times of the rising edges of a once-per-revolution pulse signal [s].

    Parameters
    ----------
    tacho : array_like, shape (n,)
        Pulse signal sampled with the vibration (any unit; e.g. a key-phasor voltage).
    fs : float
        Sampling rate [Hz].
    threshold : float, optional
        Crossing level; default midway between the signal's minimum and maximum.

    Returns
    -------
    ndarray
        Upward crossing times, linearly interpolated between samples [s], first sample at
        t = 0.

    Examples
    --------
    A once-per-revolution pulse at 30 Hz, high during the first tenth of each revolution:

    >>> import numpy as np
    >>> from geardyn.signals import pulse_times
    >>> fs = 51200.0
    >>> t = np.arange(int(fs)) / fs
    >>> tacho = (np.mod(30.0 * t, 1.0) < 0.1).astype(float)
    >>> times = pulse_times(tacho, fs)
    >>> bool(np.allclose(np.diff(times), 1 / 30, atol=1 / fs))
    True
    """
    x = as_signal("tacho", tacho)
    fs = require_fs(fs)
    level = 0.5 * (x.min() + x.max()) if threshold is None else float(threshold)
    below, above = x[:-1] < level, x[1:] >= level
    i = np.flatnonzero(below & above)
    if i.size < 2:
        raise GearDesignError(
            f"tacho must cross the threshold {level:g} upwards at least twice (one whole "
            f"revolution); got {i.size} crossing(s)"
        )
    fraction = (level - x[i]) / (x[i + 1] - x[i])
    return (i + fraction) / fs


# Cubic B-spline interpolation on the uniform sample grid (Unser 1999): a recursive prefilter
# (two first-order IIR passes, pole sqrt(3) - 2) and a 4-tap evaluation. Same accuracy as a
# cubic spline (interpolating, C2) at a quarter of scipy.interpolate.CubicSpline's cost.
_POLE = np.sqrt(3.0) - 2.0
_PAD = 12  # samples of extrapolated padding: the prefilter's edge transient decays as 0.27^k


def _cubic_fit_matrix() -> tuple[np.ndarray, np.ndarray, float]:
    """The least-squares problem ``numpy.polynomial.polynomial.polyfit(arange(4.), y, 3)``
    solves, formed once: its column-scaled Vandermonde matrix, the scales and its rcond."""
    vandermonde = np.polynomial.polynomial.polyvander(np.arange(4.0), 3)
    scale = np.sqrt(np.square(vandermonde.T).sum(1))
    return vandermonde / scale, scale, 4 * np.finfo(float).eps


_FIT_MATRIX, _FIT_SCALE, _FIT_RCOND = _cubic_fit_matrix()


def _end_cubics(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Power-series coefficients of the cubics through x[:4] and x[-4:] (at 0, 1, 2, 3).

    polyfit's own arithmetic (the same lstsq call on the same scaled matrix: the same
    coefficients to the last bit, tests/signals/test_tsa.py) without its per-call set-up,
    which cost 0.2 ms of a 1 s record's TSA.
    """
    def fit(y: np.ndarray) -> np.ndarray:
        solution = np.linalg.lstsq(_FIT_MATRIX, y.astype(float) + 0.0, _FIT_RCOND)[0]
        return solution / _FIT_SCALE

    return fit(x[:4]), fit(x[-4:])


@njit(cache=True)
def _prefilter(padded, c0):
    """Turn ``padded`` into its B-spline coefficients, in place, from the causal start value
    c0: the causal pass c+[n] = x[n] + z c+[n - 1], the anticausal pass
    c-[n] = -z c+[n] + z c-[n + 1] from the mirror-boundary end value, times 6 (Unser 1999;
    z = _POLE). Each pass is the arithmetic of ``scipy.signal.lfilter([gain], [1, -z], x,
    zi=[z y[-1]])`` (transposed direct form: y = gain x + state, state = z y), compiled, so
    that the TSA does not import scipy.signal."""
    n = padded.size
    padded[0] = c0
    state = _POLE * c0
    for k in range(1, n):
        y = padded[k] + state
        padded[k] = y
        state = _POLE * y
    last = (_POLE / (_POLE * _POLE - 1.0)) * (padded[n - 1] + _POLE * padded[n - 2])
    state = _POLE * last
    gain = -_POLE
    for k in range(n - 2, -1, -1):
        y = gain * padded[k] + state
        padded[k] = 6.0 * y
        state = _POLE * y
    padded[n - 1] = 6.0 * last


def _spline_coefficients(x: np.ndarray) -> np.ndarray:
    """B-spline coefficients of x (float64 or float32) padded with _PAD samples of cubic
    extrapolation each side, in one float64 array.

    The cubic through the 4 end samples continues the signal smoothly, so that the mirror
    boundary of the prefilter (which would break the slope) costs nothing inside the record.
    """
    k = np.arange(1, _PAD + 1)
    head, tail = _end_cubics(x)
    coefficients = np.empty(x.size + 2 * _PAD)
    coefficients[:_PAD] = np.polynomial.polynomial.polyval(-k[::-1], head)
    coefficients[_PAD:-_PAD] = x
    coefficients[-_PAD:] = np.polynomial.polynomial.polyval(3.0 + k, tail)
    n0 = min(coefficients.size, 40)  # mirror-boundary start value: 0.27^k < 1e-22 beyond
    c0 = np.dot(_POLE ** np.arange(n0), coefficients[:n0])
    _prefilter(coefficients, float(c0))
    return coefficients


@njit(cache=True)
def _spline_average(coefficients, times, revolutions, n_points, f_shaft, fs, first, top):
    """Mean over the revolutions of the spline at the times of the angles 2 pi (r + j / N).

    ``times`` [s] holds them revolution-major (R N values); empty for a constant speed, when
    t = (r + j / N) / f_shaft is formed here. The sample position is t fs - first, clipped to
    [0, top] (rounding at the span's ends). Revolution r's values are added to the total one
    revolution after the other, which is divided by R at the end: the arithmetic of
    ``values.reshape(R, N).mean(axis=0)``, without the R N values in memory.
    """
    fraction = np.empty(n_points)
    for j in range(n_points):
        fraction[j] = j / n_points
    total = np.zeros(n_points)
    index = np.empty(n_points, dtype=np.int64)
    offset = np.empty(n_points)
    constant_speed = times.size == 0
    for r in range(revolutions):
        # positions first (a loop the compiler vectorises), then the 4-tap sums (gathers)
        for j in range(n_points):
            t = (r + fraction[j]) / f_shaft if constant_speed else times[r * n_points + j]
            u = min(max(t * fs - first, 0.0), top) + _PAD
            i = int(u)  # floor, since u > 0
            index[j] = i
            offset[j] = u - i
        for j in range(n_points):
            i = index[j]
            s = offset[j]
            q = 1.0 - s
            s2 = s * s
            # cubic B-spline weights of c[i-1], c[i], c[i+1], c[i+2]; they sum to 1
            w0 = q * q * q * (1.0 / 6.0)
            w1 = (2.0 / 3.0) - s2 * (1.0 - 0.5 * s)
            w3 = s2 * s * (1.0 / 6.0)
            w2 = 1.0 - w0 - w1 - w3
            total[j] += (w0 * coefficients[i - 1] + w1 * coefficients[i]
                         + w2 * coefficients[i + 1] + w3 * coefficients[i + 2])
    return total / revolutions


def _spline_evaluate(coefficients: np.ndarray, position: np.ndarray) -> np.ndarray:
    """Spline value at fractional sample positions (0 = first sample, in [0, n - 1])."""
    position = np.ascontiguousarray(position, dtype=float)
    top = coefficients.size - 2 * _PAD - 1.0
    return _spline_average(coefficients, position, 1, position.size, 1.0, 1.0, 0, top)


def _default_points(samples_per_rev: float, teeth: int) -> int:
    # A multiple of the tooth count: every tooth spans the same whole number of points, and
    # N >= samples per revolution, so resampling never decimates (no anti-alias filter needed).
    return int(teeth * np.ceil(samples_per_rev / teeth - 1e-9))


def tsa(signal: ArrayLike, fs: float, shaft_frequency_hz: float | None = None,
        tacho: ArrayLike | None = None, revolutions: int | None = None,
        points_per_rev: int | None = None, *, teeth: int, remove_shaft_orders: int = 0,
        n_mesh_harmonics: int | None = None) -> TSA:
    r"""Time-synchronous average over whole revolutions, resampled in shaft angle.

    Parameters
    ----------
    signal : array_like, shape (n,)
        Vibration samples, first at t = 0 (any unit).
    fs : float
        Sampling rate [Hz].
    shaft_frequency_hz : float, optional
        Constant shaft frequency [Hz]; give this or ``tacho``.
    tacho : array_like, optional
        Once-per-revolution reference: either a pulse *signal* of the same length as
        ``signal`` (its rising edges are found by :func:`pulse_times`), or pulse *times* [s]
        (strictly increasing, inside the record, any other length).
    revolutions : int, optional
        Revolutions to average, from the start; default all whole ones in the record.
    points_per_rev : int, optional
        Points per revolution N; default the smallest multiple of ``teeth`` not below the
        samples per revolution (reference rig: 23 x 75 = 1725 for 1706.7 samples), so that
        resampling never decimates and each tooth spans N / z points.
    teeth : int
        Tooth count z of the gear on this shaft: the mesh orders are h z.
    remove_shaft_orders : int
        Also remove shaft orders 1 .. n from the residual and difference (Zakrajsek's variant
        removes the shaft frequency and its low harmonics); default 0 (Zakrajsek et al. 1993).
    n_mesh_harmonics : int, optional
        Mesh harmonics in the regular signal; default all below the average's Nyquist order N/2.

    Returns
    -------
    TSA

    Notes
    -----
    The signal is interpolated (cubic B-spline [3]_; relative error measured 1.1e-5 at
    2070 Hz and 1.3e-7 at 690 Hz for fs = 51.2 kHz, falling as f^4) at the times of the
    angles :math:`\theta_{rj} = 2\pi (r + j/N)`: for a
    constant speed :math:`t = (r + j/N)/f_r`; with a tacho, :math:`t(\theta)` is a monotone
    cubic (PCHIP) through the pulse times, so a speed drift within a revolution is followed.
    Then

    .. math:: x_j = \frac{1}{R} \sum_{r=0}^{R-1} s(t(\theta_{rj}))

    Any order-k component is kept exactly (the orders land on the integer bins of the
    average's DFT, whatever N), non-synchronous content falls as :math:`1/\sqrt{R}` (noise)
    or :math:`1/R` (lines of other shafts; exactly 0 for orders k + p/q when q divides R).
    Regular, residual and difference signals are formed by zeroing DFT bins of x: y keeps
    orders :math:`hz`; r drops order 0 and orders :math:`hz`; d also drops orders
    :math:`hz \pm 1` (user guide, :doc:`/signals`).

    References
    ----------
    .. [1] P. D. McFadden, "A revised model for the extraction of periodic waveforms by time
       domain averaging," Mech. Syst. Signal Process., vol. 1, no. 1, pp. 83-95, 1987.
    .. [2] M. Lebold, K. McClintic, R. Campbell, C. Byington and K. Maynard, "Review of
       vibration analysis methods for gearbox diagnostics and prognostics," Proc. 54th
       Meeting of the Society for Machinery Failure Prevention Technology, pp. 623-634, 2000.
    .. [3] M. Unser, "Splines: a perfect fit for signal and image processing," IEEE Signal
       Process. Mag., vol. 16, no. 6, pp. 22-38, 1999.

    Examples
    --------
    A mesh tone buried in noise of the same RMS: averaging R = 29 revolutions divides the noise
    by about sqrt(R), while the synchronous tone stays.

    >>> import numpy as np
    >>> from geardyn import signals
    >>> fs = 51200.0
    >>> t = np.arange(int(fs)) / fs
    >>> tone = np.cos(2 * np.pi * 690 * t)
    >>> noisy = tone + np.random.default_rng(0).normal(0.0, 1.0, t.size)
    >>> average = signals.tsa(noisy, fs, shaft_frequency_hz=30.0, teeth=23)
    >>> average.revolutions
    29
    >>> bool(abs(np.std(average.residual) * np.sqrt(average.revolutions) - 1.0) < 0.15)
    True
    """
    x = as_signal("signal", signal, keep_float32=True)  # converted as the spline reads it
    fs = require_fs(fs)
    teeth = require_int("teeth", teeth, low=1)
    remove_shaft_orders = require_int("remove_shaft_orders", remove_shaft_orders, low=0)
    duration = (x.size - 1) / fs
    if (shaft_frequency_hz is None) == (tacho is None):
        raise GearDesignError(
            "give exactly one of shaft_frequency_hz and tacho; got "
            f"shaft_frequency_hz={shaft_frequency_hz!r} and tacho="
            f"{'None' if tacho is None else 'an array'}"
        )

    if tacho is None:
        f_shaft = require_positive("shaft_frequency_hz", shaft_frequency_hz)
        require_below_nyquist("teeth x shaft_frequency_hz", teeth * f_shaft, fs,
                              "the mesh frequency")
        available = duration * f_shaft
        if available < 1.0 - 1e-9:
            raise GearDesignError(
                f"signal must cover at least one revolution at shaft_frequency_hz={f_shaft:g}"
                f" ({fs / f_shaft:.4g} samples); got {x.size} samples ({available:.3g} rev)"
            )
        longest_rev = 1.0 / f_shaft
        pulses = None
    else:
        tacho = np.asarray(tacho, dtype=float)
        pulses = (pulse_times(tacho, fs) if tacho.shape == x.shape
                  else as_signal("tacho", tacho))
        if np.any(np.diff(pulses) <= 0) or pulses[0] < 0 or pulses[-1] > duration:
            raise GearDesignError(
                f"tacho pulse times must be strictly increasing and inside the record "
                f"[0, {duration:g}] s; got {pulses[0]:g} .. {pulses[-1]:g} s"
            )
        available = pulses.size - 1
        longest_rev = float(np.diff(pulses).max())
        f_fastest = 1.0 / float(np.diff(pulses).min())
        require_below_nyquist("teeth x the fastest tacho speed", teeth * f_fastest, fs,
                              "the mesh frequency")

    available = int(np.floor(available + 1e-9))
    if revolutions is None:
        revolutions = available
    revolutions = require_int("revolutions", revolutions, low=1, high=available)
    samples_per_rev = longest_rev * fs
    if points_per_rev is None:
        points_per_rev = _default_points(samples_per_rev, teeth)
    n_points = require_int("points_per_rev", points_per_rev, low=2 * teeth + 2)
    if pulses is not None:  # the tacho path holds the R N turns and times and PCHIP's
        # temporaries (the bound of the vectorised resampling it replaced, a dozen float64 per
        # point)
        require_memory("tsa", 96.0 * revolutions * n_points,
                       {"points_per_rev": n_points, "revolutions": revolutions},
                       f"{revolutions * n_points:.3g} resampled points = revolutions x "
                       f"points_per_rev")
    else:  # at a constant speed _spline_average forms each time in its loop: what stays is
        # one revolution's dozen float64 per point (the loop's arrays, decompose's signals
        # and spectra)
        require_memory("tsa", 96.0 * n_points, {"points_per_rev": n_points},
                       f"{n_points:.3g} points of the average revolution")
    if n_points < samples_per_rev - 1e-6:
        warnings.warn(
            f"points_per_rev={n_points} is below the {samples_per_rev:.1f} samples per "
            f"revolution: content above order {n_points // 2} aliases into the average; "
            "low-pass the signal first or use the default",
            GearDesignWarning, stacklevel=2,
        )

    # Only the span that is used gets a spline (a 1 s record but 3 revolutions asked for),
    # with 16 real samples of margin where there are: the edge transient is then 0.27^16.
    if pulses is None:
        times = np.empty(0)  # t = (r + j / N) / f_shaft, formed in _spline_average
        start, end = 0.0, ((revolutions - 1) + (n_points - 1) / n_points) / f_shaft
        f_mean = f_constant = f_shaft
    else:
        turns = (np.arange(revolutions)[:, None]
                 + np.arange(n_points)[None, :] / n_points).ravel()
        times = PchipInterpolator(np.arange(pulses.size), pulses)(turns)
        start, end = times[0], times[-1]
        f_mean = revolutions / (pulses[revolutions] - pulses[0])
        f_constant = 1.0  # unused: the times are given
    first = max(0, int(np.floor(start * fs)) - 16)
    last = min(x.size, int(np.ceil(end * fs)) + 17)
    average = _spline_average(_spline_coefficients(x[first:last]), times, revolutions,
                              n_points, f_constant, fs, first, last - first - 1.0)
    return decompose(average, teeth, revolutions=revolutions, shaft_frequency_hz=f_mean,
                     remove_shaft_orders=remove_shaft_orders, n_mesh_harmonics=n_mesh_harmonics)


def decompose(average: ArrayLike, teeth: int, *, revolutions: int = 1,
              shaft_frequency_hz: float = 1.0,
              remove_shaft_orders: int = 0, n_mesh_harmonics: int | None = None) -> TSA:
    """Build a :class:`TSA` from an average already on one revolution (e.g. a simulation).

    Parameters
    ----------
    average : array_like, shape (N,)
        One revolution sampled uniformly in angle, angle 0 first, 2 pi excluded.
    teeth, remove_shaft_orders, n_mesh_harmonics
        As in :func:`tsa`.
    revolutions : int
        Revolutions that were averaged (recorded only).
    shaft_frequency_hz : float
        Shaft frequency [Hz] (recorded, for the order spectrum's frequency axis).

    Returns
    -------
    TSA
        The average and its regular, residual and difference signals.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.signals import decompose
    >>> angle = 2 * np.pi * np.arange(512) / 512
    >>> x = np.cos(23 * angle) + 0.1 * np.cos(22 * angle) + 0.01 * np.sin(3 * angle)
    >>> parts = decompose(x, teeth=23)
    >>> bool(np.allclose(parts.regular, np.cos(23 * angle)))   # the mesh harmonic
    True
    >>> bool(np.allclose(parts.difference, 0.01 * np.sin(3 * angle)))   # minus its sidebands
    True
    """
    x = as_signal("average", average, min_length=4)
    teeth = require_int("teeth", teeth, low=1)
    n = x.size
    top_order = n // 2
    if teeth + 1 > top_order:
        raise GearDesignError(
            f"points_per_rev must be > 2 (teeth + 1) = {2 * (teeth + 1)} to hold the mesh "
            f"order and its first sidebands; got {n}"
        )
    max_harmonics = top_order // teeth
    if n_mesh_harmonics is None:
        n_mesh_harmonics = max_harmonics
    n_mesh_harmonics = require_int("n_mesh_harmonics", n_mesh_harmonics, low=1,
                                   high=max_harmonics)
    remove_shaft_orders = require_int("remove_shaft_orders", remove_shaft_orders, low=0,
                                      high=top_order)
    mesh = teeth * np.arange(1, n_mesh_harmonics + 1)
    spectrum = np.fft.rfft(x)
    is_mesh = np.zeros(top_order + 1, dtype=bool)
    is_mesh[mesh] = True
    removed = is_mesh.copy()
    removed[0] = True
    removed[1:remove_shaft_orders + 1] = True
    residual_removed = removed.copy()
    sidebands = np.concatenate([mesh - 1, mesh + 1])
    removed[sidebands[sidebands <= top_order]] = True

    regular = np.fft.irfft(np.where(is_mesh, spectrum, 0.0), n)
    residual = np.fft.irfft(np.where(residual_removed, 0.0, spectrum), n)
    difference = np.fft.irfft(np.where(removed, 0.0, spectrum), n)
    angle = 2.0 * np.pi * np.arange(n) / n
    x = x.copy()
    freeze(angle, x, regular, residual, difference, spectrum)
    parts = TSA(angle, x, regular, residual, difference, teeth, n,
                require_int("revolutions", revolutions, low=1),
                require_positive("shaft_frequency_hz", shaft_frequency_hz),
                tuple(int(m) for m in mesh), remove_shaft_orders)
    vars(parts)["_spectrum"] = spectrum  # the cached property's value: rfft(x), as it would be
    return parts
