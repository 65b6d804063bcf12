r"""Gear condition indicators: RMS, peak, crest factor, kurtosis, FM0, FM4, NA4, M6A, M8A,
energy ratio and sideband energy ratio.

All are computed on a time-synchronous average (:func:`geardyn.signals.tsa`) and the signals
derived from it, with the definitions of the user guide (:doc:`/signals`):

- x: the TSA over one revolution (N points); y: its regular signal (mesh harmonics);
- r: residual, x minus mean and mesh harmonics; d: difference, r minus the first-order sidebands.

The statistics are ratios of moments, so every indicator except RMS and peak is invariant to the
signal's scale (and to its unit).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import asdict, dataclass

import numpy as np
from numba import njit
from numpy.typing import ArrayLike

from geardyn._errors import GearDesignError
from geardyn._validate import require_int
from geardyn.signals._checks import as_signal, require_positive_ints
from geardyn.signals.tsa import TSA, _amplitudes, _order_amplitudes, tsa

__all__ = [
    "Indicators",
    "crest_factor",
    "energy_ratio",
    "fm0",
    "fm4",
    "indicators",
    "kurtosis",
    "m6a",
    "m8a",
    "na4",
    "normalized_moment",
    "rms",
    "tsa_sideband_energy_ratio",
]


def rms(x: ArrayLike) -> float:
    """Root mean square ``sqrt(mean(x^2))`` (signal unit; the mean is *not* removed).

    Parameters
    ----------
    x : array_like, shape (n,)
        The signal.

    Returns
    -------
    float
        RMS (signal unit).

    Examples
    --------
    >>> import numpy as np
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.sin(5 * angle)   # five whole periods
    >>> from geardyn.signals import rms
    >>> round(rms(2 * x), 12)   # A / sqrt(2)
    1.414213562373
    """
    x = as_signal("x", x, min_length=1)
    return float(np.sqrt(np.mean(x * x)))


def crest_factor(x: ArrayLike) -> float:
    """Crest factor ``max|x| / RMS(x)`` [-]; sqrt(2) for a sinusoid.

    Parameters
    ----------
    x : array_like, shape (n,)
        The signal, not identically zero.

    Returns
    -------
    float
        Crest factor [-].

    Examples
    --------
    >>> import numpy as np
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.sin(5 * angle)   # five whole periods
    >>> from geardyn.signals import crest_factor
    >>> round(crest_factor(x), 12)   # sqrt(2)
    1.414213562373
    """
    x = as_signal("x", x, min_length=1)
    value = rms(x)
    if value == 0.0:
        raise GearDesignError("x must not be identically zero: crest factor undefined; got all 0")
    return float(np.max(np.abs(x)) / value)


def normalized_moment(x: ArrayLike, power: int, name: str = "x") -> float:
    r"""Normalised central moment :math:`N^{p/2-1} \sum (x-\bar x)^p / [\sum (x-\bar x)^2]^{p/2}`.

    Equal to :math:`m_p / m_2^{p/2}` with the central moments :math:`m_k`; p = 4 is the
    (non-excess) kurtosis. Gaussian values: 3 (p=4), 15 (p=6), 105 (p=8).

    Parameters
    ----------
    x : array_like, shape (n,)
        The signal; must vary.
    power : int
        p >= 2.
    name : str, optional
        The parameter name used in error messages.

    Returns
    -------
    float
        The normalised moment [-].

    Examples
    --------
    >>> import numpy as np
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.sin(5 * angle)   # five whole periods
    >>> from geardyn.signals import normalized_moment
    >>> round(normalized_moment(x, 6), 12)   # sinusoid: (5/16) / (1/2)^3 = 2.5
    2.5
    """
    x = as_signal(name, x)
    power = require_int("power", power, low=2)
    centred = x - x.mean()
    m2 = np.mean(centred * centred)
    if m2 <= (np.finfo(float).eps * np.max(np.abs(x))) ** 2:
        raise GearDesignError(
            f"{name} must vary: its variance is 0 (to rounding), so its normalised moments "
            f"are undefined; got a constant {float(x[0])!r}"
        )
    return float(np.mean(centred**power) / m2 ** (power / 2))


def kurtosis(x: ArrayLike) -> float:
    """Kurtosis ``m4 / m2^2`` [-] (3 for Gaussian noise, 1.5 for a sinusoid; not excess).

    Parameters
    ----------
    x : array_like, shape (n,)
        The signal; must vary.

    Returns
    -------
    float
        m4 / m2^2 [-].

    Examples
    --------
    >>> import numpy as np
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.sin(5 * angle)   # five whole periods
    >>> from geardyn.signals import kurtosis
    >>> round(kurtosis(x), 12)
    1.5
    >>> round(kurtosis(np.random.default_rng(0).normal(size=200_000)), 1)
    3.0
    """
    return normalized_moment(x, 4)


def fm0(average: ArrayLike, teeth: int, n_mesh_harmonics: int | None = None) -> float:
    r"""FM0: peak-to-peak of the TSA over the sum of its mesh-harmonic amplitudes [-].

    .. math:: FM0 = \frac{\max x - \min x}{\sum_{h} A_{hz}}

    with :math:`A_{hz}` the peak amplitudes of orders h z (all below N/2 unless
    ``n_mesh_harmonics`` is given). A pure mesh tone gives 2; a heavy wear (loss of the
    mesh tone) or an impact raises it. Stewart (1977), as reviewed by Lebold et al. (2000).

    Parameters
    ----------
    average : array_like, shape (N,)
        The TSA x over one revolution.
    teeth : int
        Teeth z of the gear on this shaft.
    n_mesh_harmonics : int, optional
        Number of mesh harmonics summed (default: all below N/2).

    Returns
    -------
    float
        FM0 [-].

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.signals import fm0
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> round(fm0(np.cos(23 * angle), teeth=23), 9)   # a pure mesh tone: 2 A / A
    2.0
    """
    x = as_signal("average", average, min_length=4)
    teeth = require_int("teeth", teeth, low=1)
    return _fm0(x, _order_amplitudes(x), teeth, n_mesh_harmonics)


def _fm0(x: np.ndarray, amplitude: np.ndarray, teeth: int,
         n_mesh_harmonics: int | None) -> float:
    """FM0 of the average x from its order amplitudes (:func:`fm0`)."""
    top = (amplitude.size - 1) // teeth
    if top < 1:
        raise GearDesignError(
            f"average must hold the mesh order: points_per_rev > 2 x teeth = {2 * teeth}; "
            f"got {x.size}"
        )
    h = top if n_mesh_harmonics is None else require_int("n_mesh_harmonics",
                                                         n_mesh_harmonics, low=1, high=top)
    total = amplitude[teeth * np.arange(1, h + 1)].sum()
    peak_to_peak = x.max() - x.min()
    if total <= 1e-12 * peak_to_peak:  # rounding-level mesh lines: FM0 would be ~1e15
        raise GearDesignError(
            f"average must contain the mesh frequency: FM0 undefined; got mesh amplitudes "
            f"summing to {float(total):.3g} for a peak-to-peak of {float(peak_to_peak):.3g}"
        )
    return float(peak_to_peak / total)


def fm4(difference: ArrayLike) -> float:
    r"""FM4: kurtosis of the difference signal d [-] (~3 when healthy).

    .. math:: FM4 = \frac{N \sum (d_i - \bar d)^4}{[\sum (d_i - \bar d)^2]^2}

    Stewart (1977); Lebold et al. (2000).

    Parameters
    ----------
    difference : array_like, shape (N,)
        The difference signal d of a TSA.

    Returns
    -------
    float
        FM4 [-].

    Examples
    --------
    >>> import numpy as np
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.sin(5 * angle)   # five whole periods
    >>> from geardyn.signals import fm4
    >>> round(fm4(x), 12)   # a sinusoid: 1.5; Gaussian d: 3
    1.5
    """
    return normalized_moment(difference, 4, "difference")


def na4(residual: ArrayLike, run_variances: Iterable[float] | None = None) -> float:
    r"""NA4: kurtosis of the residual r, normalised by the run's mean residual variance [-].

    .. math:: NA4 = \frac{N \sum (r_i - \bar r)^4}
                         {\left[\frac{1}{M}\sum_{j=1}^{M} \sum_i (r_{ij} - \bar r_j)^2\right]^2}

    Parameters
    ----------
    residual : array_like, shape (N,)
        Residual signal of the current record.
    run_variances : iterable of float, optional
        Variances ``mean((r_j - mean r_j)^2)`` of the residuals of the M records of the run so
        far, *including the current one* (Zakrajsek et al. 1993, trend form). Default: the
        current record alone, where NA4 reduces to the kurtosis of r.

    Notes
    -----
    Zakrajsek, Townsend & Decker (1993). The denominator here is the plain run average (NA4),
    not the NA4* variant that normalises by the variance of a healthy gear.

    Returns
    -------
    float
        NA4 [-].

    Examples
    --------
    >>> import numpy as np
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.sin(5 * angle)   # five whole periods
    >>> from geardyn.signals import na4
    >>> round(na4(x), 12)   # one record: the kurtosis of r
    1.5
    >>> round(na4(x, run_variances=[0.5, 2.0]), 12)   # the run's residual grew: m4 / 1.25^2
    0.24
    """
    r = as_signal("residual", residual)
    kurt = normalized_moment(r, 4, "residual")
    if run_variances is None:
        return kurt
    centred = r - r.mean()
    return _na4_over_run(kurt, float(np.mean(centred * centred)), run_variances)


def _na4_over_run(kurt: float, m2: float, run_variances: Iterable[float]) -> float:
    """NA4 from the residual's kurtosis and variance m2, and the run's variances (:func:`na4`)."""
    variances = as_signal("run_variances", np.asarray(list(run_variances), dtype=float),
                          min_length=1)
    if np.any(variances <= 0):
        raise GearDesignError(
            f"run_variances must all be > 0; got min {float(variances.min())!r}"
        )
    return float(kurt * (m2 / variances.mean()) ** 2)


def m6a(difference: ArrayLike) -> float:
    r"""M6A: sixth normalised moment of the difference signal [-] (15 for Gaussian d).

    .. math:: M6A = \frac{N^2 \sum (d_i - \bar d)^6}{[\sum (d_i - \bar d)^2]^3}

    Martin (1989); Lebold et al. (2000).

    Parameters
    ----------
    difference : array_like, shape (N,)
        The difference signal d of a TSA.

    Returns
    -------
    float
        M6A [-].

    Examples
    --------
    >>> import numpy as np
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.sin(5 * angle)   # five whole periods
    >>> from geardyn.signals import m6a
    >>> round(m6a(x), 12)   # a sinusoid: (5/16) / (1/2)^3
    2.5
    """
    return normalized_moment(difference, 6, "difference")


def m8a(difference: ArrayLike) -> float:
    r"""M8A: eighth normalised moment of the difference signal [-] (105 for Gaussian d).

    .. math:: M8A = \frac{N^3 \sum (d_i - \bar d)^8}{[\sum (d_i - \bar d)^2]^4}

    Martin (1989); Lebold et al. (2000).

    Parameters
    ----------
    difference : array_like, shape (N,)
        The difference signal d of a TSA.

    Returns
    -------
    float
        M8A [-].

    Examples
    --------
    >>> import numpy as np
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.sin(5 * angle)   # five whole periods
    >>> from geardyn.signals import m8a
    >>> round(m8a(x), 12)   # a sinusoid: (35/128) / (1/2)^4
    4.375
    """
    return normalized_moment(difference, 8, "difference")


def energy_ratio(difference: ArrayLike, regular: ArrayLike) -> float:
    """Energy ratio ``RMS(d) / RMS(y)`` [-] (Swansson 1980, as reviewed by Lebold et al. 2000).

    Parameters
    ----------
    difference : array_like, shape (N,)
        The difference signal d of a TSA.
    regular : array_like, shape (N,)
        Its regular signal y (mesh harmonics).

    Returns
    -------
    float
        ER [-].

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.signals import energy_ratio
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> round(energy_ratio(0.1 * np.sin(7 * angle), np.sin(23 * angle)), 12)
    0.1
    """
    d = as_signal("difference", difference)
    y = as_signal("regular", regular)
    denominator = rms(y)
    if denominator == 0.0:
        raise GearDesignError("regular must not be zero: energy ratio undefined; got all 0")
    return rms(d) / denominator


def tsa_sideband_energy_ratio(average: ArrayLike, teeth: int, harmonics: Iterable[int] = (1, 2, 3),
                              orders: int = 6) -> np.ndarray:
    r"""Sideband energy ratio of each mesh harmonic, read on the TSA's exact order bins [-].

    .. math:: SER_h = \sum_{s=1}^{S} (A_{hz-s} + A_{hz+s}) / A_{hz}

    The same ratio as :func:`geardyn.signals.sidebands` (Hanna et al. 2011), but on the TSA:
    every shaft order is an exact bin (no window, no leakage) and the non-synchronous noise
    is averaged out.

    Parameters
    ----------
    average : array_like, shape (N,)
        The TSA x over one revolution.
    teeth : int
        Teeth z of the gear on this shaft.
    harmonics : iterable of int, optional
        Mesh harmonics h.
    orders : int, optional
        Sideband orders S on each side.

    Returns
    -------
    ndarray, shape (n_harmonics,)
        SER_h [-], aligned with ``harmonics``.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.signals import tsa_sideband_energy_ratio
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.cos(23 * angle) + 0.1 * np.cos(22 * angle) + 0.1 * np.cos(24 * angle)
    >>> round(float(tsa_sideband_energy_ratio(x, 23, harmonics=[1])[0]), 12)   # (0.1 + 0.1) / 1
    0.2
    """
    x = as_signal("average", average, min_length=4)
    teeth = require_int("teeth", teeth, low=1)
    harmonics = require_positive_ints("harmonics", harmonics)
    orders = require_int("orders", orders, low=1)
    return _ser(_order_amplitudes(x), teeth, harmonics, orders)


def _ser(amplitude: np.ndarray, teeth: int, harmonics: tuple[int, ...],
         orders: int) -> np.ndarray:
    """SER of each mesh harmonic from the TSA's order amplitudes
    (:func:`tsa_sideband_energy_ratio`)."""
    top = amplitude.size - 1
    if harmonics[-1] * teeth + orders > top:
        raise GearDesignError(
            f"harmonics and orders reach order {harmonics[-1] * teeth + orders}, above the "
            f"TSA's Nyquist order N/2 = {top}; got harmonics max {harmonics[-1]}"
        )
    if harmonics[0] * teeth - orders < 1:
        raise GearDesignError(
            f"orders must be < harmonic x teeth = {harmonics[0] * teeth}; got {orders}"
        )
    centre = teeth * np.asarray(harmonics)
    carrier = amplitude[centre]
    if np.any(carrier == 0.0):
        raise GearDesignError("average must contain every requested mesh harmonic; got 0")
    offsets = np.arange(1, orders + 1)
    sides = amplitude[centre[:, None] - offsets].sum(axis=1) + amplitude[
        centre[:, None] + offsets].sum(axis=1)
    return sides / carrier


@dataclass(frozen=True)
class Indicators:
    """Condition indicators of one record (see :func:`indicators`).

    Attributes
    ----------
    rms, peak : float
        RMS and largest absolute value of the TSA (signal unit).
    crest_factor, kurtosis, fm0, fm4, na4, m6a, m8a, energy_ratio : float
        The dimensionless indicators (see each function of the same name).
    ser : tuple of float
        Sideband energy ratio of each mesh harmonic of ``ser_harmonics`` [-].
    ser_harmonics : tuple of int
        The mesh harmonics of ``ser``.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn import signals
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> average = signals.decompose(np.cos(23 * angle) + 0.05 * np.sin(3 * angle), teeth=23)
    >>> values = signals.indicators(average)
    >>> round(values.fm0, 3), values.ser_harmonics
    (2.1, (1, 2, 3))
    >>> sorted(values.as_dict())[:3]
    ['crest_factor', 'energy_ratio', 'fm0']
    """

    rms: float
    peak: float
    crest_factor: float
    kurtosis: float
    fm0: float
    fm4: float
    na4: float
    m6a: float
    m8a: float
    energy_ratio: float
    ser: tuple[float, ...]
    ser_harmonics: tuple[int, ...]

    def as_dict(self) -> dict[str, float]:
        """Flat ``{name: value}``: the scalars, then ``ser_h1``, ``ser_h2``, ... per harmonic.

        Returns
        -------
        dict of str to float
        """
        values = asdict(self)
        ser, harmonics = values.pop("ser"), values.pop("ser_harmonics")
        values.update({f"ser_h{h}": float(v) for h, v in zip(harmonics, ser, strict=True)})
        return values

    def to_pandas(self):
        """The :meth:`as_dict` values as a pandas Series.

        Returns
        -------
        pandas.Series
        """
        import pandas as pd

        return pd.Series(self.as_dict(), name="indicators")


def indicators(signal_or_tsa: ArrayLike | TSA, fs: float | None = None,
               shaft_frequency_hz: float | None = None, *, teeth: int | None = None,
               tacho: ArrayLike | None = None, revolutions: int | None = None,
               points_per_rev: int | None = None, ser_harmonics: Iterable[int] = (1, 2, 3),
               ser_orders: int = 6, run_variances: Iterable[float] | None = None) -> Indicators:
    r"""All condition indicators of one record, from a :class:`TSA` or from a raw signal.

    Parameters
    ----------
    signal_or_tsa : TSA or array_like
        A time-synchronous average, or a raw signal (then ``fs``, ``teeth`` and one of
        ``shaft_frequency_hz`` / ``tacho`` are required, and :func:`tsa` is called with them).
    fs : float, optional
        Sampling rate [Hz] of the raw signal.
    shaft_frequency_hz : float, optional
        Constant shaft frequency [Hz].
    teeth : int, optional
        Tooth count of the gear on that shaft.
    tacho, revolutions, points_per_rev
        Passed to :func:`tsa`.
    ser_harmonics : iterable of int
        Mesh harmonics whose SER is reported.
    ser_orders : int
        Sideband orders 1 .. S summed in SER (default 6).
    run_variances : iterable of float, optional
        Residual variances over the run, for :func:`na4`.

    Returns
    -------
    Indicators

    Notes
    -----
    On the TSA x: RMS, peak ``max|x|``, crest factor, kurtosis (m4/m2^2), FM0 (Stewart 1977);
    on the difference d: FM4 (Stewart 1977), M6A and M8A (Martin 1989); on the residual r:
    NA4 (Zakrajsek, Townsend & Decker 1993; NA4, not NA4*); energy ratio RMS(d)/RMS(y)
    (Swansson 1980); SER on the TSA's order bins (Hanna et al. 2011). Definitions as in
    The user guide (:doc:`/signals`) and the review of Lebold et al. (2000).

    References
    ----------
    .. [1] R. M. Stewart, "Some useful data analysis techniques for gearbox diagnostics,"
       Report MHM/R/10/77, Machine Health Monitoring Group, Institute of Sound and Vibration
       Research, University of Southampton, 1977.
    .. [2] J. J. Zakrajsek, D. P. Townsend and H. J. Decker, "An analysis of gear fault
       detection methods as applied to pitting fatigue failure data," NASA TM-105950, 1993.
    .. [3] H. R. Martin, "Statistical moment analysis as a means of surface damage detection,"
       Proc. 7th International Modal Analysis Conference, pp. 1016-1021, 1989.
    .. [4] M. Lebold, K. McClintic, R. Campbell, C. Byington and K. Maynard, "Review of
       vibration analysis methods for gearbox diagnostics and prognostics," Proc. 54th MFPT
       Meeting, pp. 623-634, 2000.
    .. [5] N. S. Swansson, "Application of vibration signal analysis techniques to signal
       monitoring," Conference on Friction and Wear in Engineering, Institution of Engineers,
       Australia, pp. 262-267, 1980.

    Examples
    --------
    From a raw signal: a 690 Hz mesh tone with a 30 Hz shaft, 1 s at 51.2 kHz:

    >>> import numpy as np
    >>> from geardyn import signals
    >>> fs = 51200.0
    >>> t = np.arange(int(fs)) / fs
    >>> x = np.cos(2 * np.pi * 690 * t) + 0.01 * np.random.default_rng(0).normal(size=t.size)
    >>> values = signals.indicators(x, fs, shaft_frequency_hz=30.0, teeth=23)
    >>> round(values.fm0, 1)
    2.0
    """
    if isinstance(signal_or_tsa, TSA):
        given = {"fs": fs, "shaft_frequency_hz": shaft_frequency_hz, "teeth": teeth,
                 "tacho": tacho, "revolutions": revolutions, "points_per_rev": points_per_rev}
        extra = [k for k, v in given.items() if v is not None]
        if extra:
            raise GearDesignError(
                f"with a TSA, the averaging parameters are already fixed; got {extra}"
            )
        result = signal_or_tsa
    else:
        if fs is None or teeth is None:
            raise GearDesignError(
                f"a raw signal needs fs and teeth; got fs={fs!r}, teeth={teeth!r}"
            )
        result = tsa(signal_or_tsa, fs, shaft_frequency_hz, tacho, revolutions, points_per_rev,
                     teeth=teeth)
    harmonics = require_positive_ints("ser_harmonics", ser_harmonics)
    orders = require_int("ser_orders", ser_orders, low=1)
    shared = _indicators_shared(result, harmonics, orders, run_variances)
    if shared is not None:
        return shared
    return _indicators_one_by_one(result, harmonics, orders, run_variances)


def _indicators_one_by_one(result: TSA, harmonics: tuple[int, ...], orders: int,
                           run_variances: Iterable[float] | None) -> Indicators:
    """Each indicator by its own public function: the definition, checks and messages."""
    x, d = result.average, result.difference
    return Indicators(
        rms=rms(x),
        peak=float(np.max(np.abs(x))),
        crest_factor=crest_factor(x),
        kurtosis=kurtosis(x),
        fm0=fm0(x, result.teeth, len(result.mesh_orders)),
        fm4=fm4(d),
        na4=na4(result.residual, run_variances),
        m6a=m6a(d),
        m8a=m8a(d),
        energy_ratio=energy_ratio(d, result.regular),
        ser=tuple(float(v) for v in tsa_sideband_energy_ratio(x, result.teeth, harmonics,
                                                                orders)),
        ser_harmonics=harmonics,
    )


@njit(cache=True)
def _central_power_sums(x, mean):
    """Sums of (x - mean)^p for p = 2, 4, 6, 8 and the largest |x|, in one pass over x."""
    s2 = s4 = s6 = s8 = 0.0
    biggest = 0.0
    for value in x:
        c = value - mean
        c2 = c * c
        c4 = c2 * c2
        s2 += c2
        s4 += c4
        s6 += c4 * c2
        s8 += c4 * c4
        biggest = max(biggest, abs(value))
    return s2, s4, s6, s8, biggest


def _indicators_shared(result: TSA, harmonics: tuple[int, ...], orders: int,
                       run_variances: Iterable[float] | None) -> Indicators | None:
    """The indicators from quantities computed once and shared between them: one pass per
    signal for its central moments (the powers by products, not ``x**p``), one spectrum of
    the TSA (the one :func:`geardyn.signals.decompose` computed) for FM0 and SER, RMS once.

    Equal to :func:`_indicators_one_by_one` to rounding: the moments' sums run in another
    order and x^p is formed by products (relative differences <= 1.2e-14, M8A, measured in
    tests/signals/test_indicators.py); RMS, peak, crest factor, FM0, energy ratio and SER
    are the same arithmetic. None where a check on x, d, r or y would fail (not a finite 1-D
    float64 array, constant, RMS 0): the one-by-one path then raises its error. FM0, NA4
    and SER raise their own errors, as there.
    """
    x, d, r, y = result.average, result.difference, result.residual, result.regular
    n = len(x)
    if not all(isinstance(v, np.ndarray) and v.dtype == np.float64 and v.ndim == 1
               and v.size == n for v in (x, d, r, y)) or n < 4:
        return None
    tiny = np.finfo(float).eps
    moments = {}
    for name, v in (("x", x), ("d", d), ("r", r)):
        s2, s4, s6, s8, biggest = _central_power_sums(v, v.mean())
        m2 = s2 / n
        if not (np.isfinite([s2, s4, s6, s8]).all() and m2 > (tiny * biggest) ** 2):
            return None  # not finite, or constant: normalized_moment says which
        moments[name] = (m2, s4 / n / m2**2.0, s6 / n / m2**3.0, s8 / n / m2**4.0)
    rms_x = float(np.sqrt(np.mean(x * x)))
    rms_d = float(np.sqrt(np.mean(d * d)))
    rms_y = float(np.sqrt(np.mean(y * y)))
    if rms_x == 0.0 or rms_y == 0.0 or not np.isfinite(rms_y):
        return None
    peak = float(np.max(np.abs(x)))
    amplitude = _amplitudes(result._spectrum, n)
    fm0_value = _fm0(x, amplitude, result.teeth, len(result.mesh_orders))
    kurt_r, m2_r = float(moments["r"][1]), float(moments["r"][0])
    return Indicators(
        rms=rms_x,
        peak=peak,
        crest_factor=peak / rms_x,
        kurtosis=float(moments["x"][1]),
        fm0=fm0_value,
        fm4=float(moments["d"][1]),
        na4=kurt_r if run_variances is None else _na4_over_run(kurt_r, m2_r, run_variances),
        m6a=float(moments["d"][2]),
        m8a=float(moments["d"][3]),
        energy_ratio=rms_d / rms_y,
        ser=tuple(float(v) for v in _ser(amplitude, result.teeth, harmonics, orders)),
        ser_harmonics=harmonics,
    )
