"""Mesh harmonics, their shaft-order sidebands, and the sideband energy ratio (SER)."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from geardyn._errors import GearDesignError
from geardyn._validate import require_positive
from geardyn.signals._checks import freeze, require_below_nyquist, require_fs, require_positive_ints
from geardyn.signals.spectrum import Spectrum, spectrum

__all__ = ["SidebandTable", "sidebands"]

#: Spectrum bins between neighbouring sidebands (f_shaft apart) that ``sidebands`` requires: a
#: record must span at least this many shaft revolutions for its sidebands to be analysed.
BINS_PER_SIDEBAND = 4


@dataclass(frozen=True, eq=False)
class SidebandTable:
    """Mesh harmonics and their sidebands, one row per line.

    Rows are grouped by harmonic and sorted by frequency inside a group: sideband orders
    ``-max .. -1`` (lower), ``0`` (the harmonic itself), ``1 .. max`` (upper).

    Attributes
    ----------
    harmonic : ndarray of int, shape (n_rows,)
        Mesh harmonic number h (1 = the mesh frequency).
    order : ndarray of int, shape (n_rows,)
        Signed sideband order s: the line expected at ``h f_mesh + s f_shaft``.
    expected_hz : ndarray, shape (n_rows,)
        ``h f_mesh + s f_shaft`` [Hz].
    frequency_hz : ndarray, shape (n_rows,)
        Frequency of the largest bin within ``tolerance_hz`` of the expected one [Hz].
    amplitude : ndarray, shape (n_rows,)
        Its peak amplitude (signal unit).
    relative_db : ndarray, shape (n_rows,)
        ``20 log10(amplitude / amplitude of the harmonic)`` [dB] (0 on the harmonic's row).
    harmonics : tuple of int
        The harmonics analysed.
    ser : ndarray, shape (n_harmonics,)
        Sideband energy ratio per harmonic (see :func:`sidebands`), aligned with ``harmonics``.
    mesh_frequency_hz, shaft_frequency_hz, tolerance_hz : float
        The frequencies used and the peak-search half-width [Hz].
    spectrum : Spectrum
        The spectrum the lines were read from.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn import signals
    >>> fs = 51200.0
    >>> t = np.arange(int(fs)) / fs
    >>> x = (1 + 0.2 * np.cos(2 * np.pi * 30.0 * t)) * np.cos(2 * np.pi * 690.0 * t)
    >>> table = signals.sidebands(x, fs, mesh_frequency_hz=690.0, shaft_frequency_hz=30.0,
    ...                           harmonics=[1], orders=[1, 2])
    >>> table.order.tolist()
    [-2, -1, 0, 1, 2]
    >>> table.to_pandas().shape[0]
    5
    """

    harmonic: np.ndarray
    order: np.ndarray
    expected_hz: np.ndarray
    frequency_hz: np.ndarray
    amplitude: np.ndarray
    relative_db: np.ndarray
    harmonics: tuple[int, ...]
    ser: np.ndarray
    mesh_frequency_hz: float
    shaft_frequency_hz: float
    tolerance_hz: float
    spectrum: Spectrum

    def ser_by_harmonic(self) -> dict[int, float]:
        """``{harmonic: SER}``.

        Returns
        -------
        dict of int to float
        """
        return {h: float(v) for h, v in zip(self.harmonics, self.ser, strict=True)}

    def to_pandas(self):
        """DataFrame with one row per line (columns as the attributes of the same names).

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        return pd.DataFrame({
            "harmonic": self.harmonic,
            "order": self.order,
            "expected_hz": self.expected_hz,
            "frequency_hz": self.frequency_hz,
            "amplitude": self.amplitude,
            "relative_db": self.relative_db,
        })


def sidebands(signal_or_spectrum: ArrayLike | Spectrum, fs: float | None = None,
              mesh_frequency_hz: float | None = None, shaft_frequency_hz: float | None = None,
              harmonics: Iterable[int] = (1, 2, 3), orders: Iterable[int] = range(1, 7), *,
              tolerance_hz: float | None = None, window: str = "flattop") -> SidebandTable:
    r"""Amplitudes of the mesh harmonics and their sidebands, and the sideband energy ratio.

    Parameters
    ----------
    signal_or_spectrum : array_like or Spectrum
        A signal (then ``fs`` is required and the spectrum is computed with ``window``) or a
        :class:`Spectrum` (then ``fs`` may be None).
    fs : float, optional
        Sampling rate [Hz].
    mesh_frequency_hz : float
        Mesh frequency f_m = z f_shaft [Hz] (reference rig: 23 x 30 = 690 Hz).
    shaft_frequency_hz : float
        Frequency of the shaft whose modulation is sought, the sideband spacing [Hz].
    harmonics : iterable of int >= 1
        Mesh harmonics h to analyse.
    orders : iterable of int >= 1
        Sideband orders s; both ``h f_m - s f_shaft`` and ``h f_m + s f_shaft`` are read.
    tolerance_hz : float, optional
        Peak-search half-width around each expected line [Hz]; default two bins, at most
        ``0.4 f_shaft`` (it must stay below ``f_shaft / 2`` so that the search never picks the
        neighbouring line).
    window : str
        Window when a signal is given; default ``"flattop"`` for amplitude accuracy off the bin
        grid (see :func:`spectrum`).

    Returns
    -------
    SidebandTable

    Notes
    -----
    Sideband energy ratio per harmonic, as in the user guide (:doc:`/signals`) and the usual
    industrial definition (sidebands +-1..6 shaft orders, amplitude sum):

    .. math:: \mathrm{SER}_h = \frac{\sum_{s} (A_{h f_m - s f_r} + A_{h f_m + s f_r})}{A_{h f_m}}

    For a carrier amplitude-modulated with index m at f_shaft, each first sideband is m/2 of
    the carrier (-6.02 dB + 20 log10 m) and SER = m.

    References
    ----------
    .. [1] J. Hanna, C. Hatch, M. Kalb, A. Weiss and H. Luo, "Detection of wind turbine gear
       tooth defects using Sideband Energy Ratio," GE Energy (Bently Nevada), 2011.

    Examples
    --------
    Amplitude modulation of depth 0.2 puts two sidebands of 0.1 (-20 dB) at f_m +- f_shaft:

    >>> import numpy as np
    >>> from geardyn import signals
    >>> fs = 51200.0
    >>> t = np.arange(int(fs)) / fs
    >>> x = (1 + 0.2 * np.cos(2 * np.pi * 30.0 * t)) * np.cos(2 * np.pi * 690.0 * t)
    >>> table = signals.sidebands(x, fs, mesh_frequency_hz=690.0, shaft_frequency_hz=30.0)
    >>> first = (table.harmonic == 1) & (abs(table.order) == 1)
    >>> table.relative_db[first].round(6).tolist()
    [-20.0, -20.0]
    >>> round(table.ser_by_harmonic()[1], 6)   # (0.1 + 0.1) / 1
    0.2
    """
    if isinstance(signal_or_spectrum, Spectrum):
        spec = signal_or_spectrum
        if fs is not None and not np.isclose(require_fs(fs), spec.fs):
            raise GearDesignError(
                f"fs must match the spectrum's sampling rate {spec.fs:g} Hz; got {fs!r}"
            )
    else:
        if fs is None:
            raise GearDesignError("fs must be given with a signal; got None")
        spec = spectrum(signal_or_spectrum, require_fs(fs), window)
    if mesh_frequency_hz is None or shaft_frequency_hz is None:
        raise GearDesignError(
            "mesh_frequency_hz and shaft_frequency_hz must both be given; got "
            f"{mesh_frequency_hz!r} and {shaft_frequency_hz!r}"
        )
    f_mesh = require_positive("mesh_frequency_hz", mesh_frequency_hz)
    f_shaft = require_positive("shaft_frequency_hz", shaft_frequency_hz)
    harmonics = require_positive_ints("harmonics", harmonics)
    orders = require_positive_ints("orders", orders)

    top = harmonics[-1] * f_mesh + orders[-1] * f_shaft
    require_below_nyquist("harmonics and orders", top, spec.fs,
                          f"harmonic {harmonics[-1]} + {orders[-1]} shaft orders")
    lowest = harmonics[0] * f_mesh - orders[-1] * f_shaft
    if lowest <= 0:
        raise GearDesignError(
            f"orders must keep the lower sidebands above 0 Hz: harmonic {harmonics[0]} minus "
            f"{orders[-1]} x {f_shaft:g} Hz = {lowest:g} Hz; reduce orders (got max "
            f"{orders[-1]})"
        )
    # Lines must be resolved: a few bins between sidebands (a flat-top's main lobe is +-5 bins).
    if f_shaft < BINS_PER_SIDEBAND * spec.resolution_hz:
        raise GearDesignError(
            f"the record is too short to resolve sidebands {f_shaft:g} Hz apart: the bin "
            f"spacing must be <= shaft_frequency_hz / {BINS_PER_SIDEBAND} = "
            f"{f_shaft / BINS_PER_SIDEBAND:g} Hz; got "
            f"{spec.resolution_hz:g} Hz (n = {spec.n_samples} samples)"
        )
    if tolerance_hz is None:
        tol = min(2.0 * spec.resolution_hz, 0.4 * f_shaft)
    else:
        tol = require_positive("tolerance_hz", tolerance_hz)
        if tol >= 0.5 * f_shaft:
            raise GearDesignError(
                f"tolerance_hz must be in (0, shaft_frequency_hz / 2 = {f_shaft / 2:g}) Hz; "
                f"got {tol!r}"
            )

    signed = np.concatenate([-np.asarray(orders[::-1]), [0], np.asarray(orders)])
    h = np.repeat(np.asarray(harmonics), signed.size)
    s = np.tile(signed, len(harmonics))
    expected = h * f_mesh + s * f_shaft
    found_hz, amplitude = spec.peak(expected, tol)

    per_harmonic = amplitude.reshape(len(harmonics), signed.size)
    carrier = per_harmonic[:, len(orders)]  # the s = 0 column
    if np.any(carrier <= 0):
        raise GearDesignError(
            "the spectrum must have a nonzero amplitude at each mesh harmonic; got 0 at "
            f"harmonic(s) {[hh for hh, c in zip(harmonics, carrier, strict=True) if c <= 0]}"
        )
    ser = (per_harmonic.sum(axis=1) - carrier) / carrier
    tiny = np.finfo(float).tiny
    relative_db = 20.0 * np.log10(np.maximum(per_harmonic, tiny) / carrier[:, None]).ravel()
    freeze(h, s, expected, found_hz, amplitude, relative_db, ser)
    return SidebandTable(h, s, expected, found_hz, amplitude, relative_db, harmonics, ser,
                         f_mesh, f_shaft, tol, spec)
