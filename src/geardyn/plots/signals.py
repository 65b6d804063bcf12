"""Figures of the signal-analysis results: waveform, spectrum, TSA, indicators across cases.

Each function draws on a new :class:`matplotlib.figure.Figure` (not registered with pyplot,
so dataset workers never accumulate figures) and returns it; ``fig.savefig(...)`` to write it.
In a notebook, ``display(fig)`` or leave it as the cell's last value.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from geardyn._errors import GearDesignError
from geardyn._validate import require_int, require_positive
from geardyn.signals._checks import as_signal, require_fs
from geardyn.signals.indicators import Indicators
from geardyn.signals.sidebands import sidebands
from geardyn.signals.spectrum import Spectrum, spectrum
from geardyn.signals.tsa import TSA, pulse_times

__all__ = ["plot_indicators", "plot_spectrum", "plot_speed", "plot_tsa", "plot_waveform"]

_MARK: dict[str, Any] = {"color": "0.55", "lw": 0.8, "ls": "--", "zorder": 0}


def plot_waveform(signal, fs, shaft_frequency_hz=None, *, tacho=None, revolutions: int = 3,
                  start: float = 0.0, ylabel: str = "acceleration [m/s$^2$]",
                  title: str | None = None) -> Figure:
    """Time waveform over a few revolutions, with a dashed mark at each revolution.

    Parameters
    ----------
    signal : array_like, shape (n,)
        Samples, first at t = 0.
    fs : float
        Sampling rate [Hz].
    shaft_frequency_hz : float, optional
        Constant shaft frequency [Hz]: marks at ``start + k / f``. Or give ``tacho``.
    tacho : array_like, optional
        Pulse times [s] or a pulse signal of the same length (as in :func:`~geardyn.signals.tsa`):
        marks at the pulses.
    revolutions : int
        Revolutions shown.
    start : float
        Start of the window [s].
    ylabel, title : str
        Axis label (with unit) and title.

    Returns
    -------
    matplotlib.figure.Figure
        The waveform with its revolution marks.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.plots import plot_waveform
    >>> fs = 51200.0
    >>> t = np.arange(int(0.2 * fs)) / fs
    >>> fig = plot_waveform(np.sin(2 * np.pi * 690 * t), fs, shaft_frequency_hz=30.0)
    >>> len(fig.axes)
    1
    """
    x = as_signal("signal", signal)
    fs = require_fs(fs)
    revolutions = require_int("revolutions", revolutions, low=1)
    t = np.arange(x.size) / fs
    if tacho is not None:
        tacho = np.asarray(tacho, dtype=float)
        pulses = pulse_times(tacho, fs) if tacho.shape == x.shape else as_signal("tacho", tacho)
        marks = pulses[pulses >= start][: revolutions + 1]
        if marks.size == 0:
            raise GearDesignError(
                f"start must be before the last tacho pulse {pulses[-1]:g} s; got {start!r}"
            )
        end = marks[-1] if marks.size > revolutions else t[-1]
    elif shaft_frequency_hz is not None:
        f = require_positive("shaft_frequency_hz", shaft_frequency_hz)
        end = min(start + revolutions / f, t[-1])
        marks = start + np.arange(revolutions + 1) / f
        marks = marks[marks <= end + 1e-12]
    else:
        raise GearDesignError(
            "give shaft_frequency_hz or tacho for the revolution marks; got neither"
        )
    keep = (t >= start) & (t <= end)
    fig = Figure(figsize=(9, 3.2), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(t[keep] * 1e3, x[keep], lw=0.7, color="tab:blue")
    for k, mark in enumerate(marks):
        ax.axvline(mark * 1e3, **_MARK, label="revolution" if k == 0 else None)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel(ylabel)
    ax.legend(loc="upper right", fontsize="small")
    ax.set_title(title or f"waveform, {len(marks) - 1 if len(marks) > 1 else revolutions} "
                          "revolution(s)")
    return fig


def plot_spectrum(spectrum_or_signal, fs=None, *, mesh_frequency_hz=None, shaft_frequency_hz=None,
                  harmonics: Iterable[int] = (1, 2, 3), orders: Iterable[int] = range(1, 7),
                  zoom=None, db: bool | None = None, max_frequency_hz: float | None = None,
                  window: str = "hann", title: str | None = None) -> Figure:
    """Amplitude spectrum with mesh-harmonic lines and sideband markers.

    Parameters
    ----------
    spectrum_or_signal : Spectrum or array_like
        A :class:`~geardyn.signals.Spectrum`, or a signal (``fs`` required; ``window`` used).
    fs : float, optional
        Sampling rate [Hz] of a signal.
    mesh_frequency_hz : float, optional
        Mesh frequency [Hz]: dashed lines at its harmonics.
    shaft_frequency_hz : float, optional
        With ``mesh_frequency_hz``: triangles on the sidebands read by
        :func:`~geardyn.signals.sidebands` (``harmonics``, ``orders``).
    zoom : float or (float, float), optional
        Centre [Hz], or (centre, half-width) [Hz]; default half-width
        ``(max order + 1) x shaft_frequency_hz`` (or 5 % of the centre).
    harmonics, orders : iterable of int, optional
        Mesh harmonics and sideband orders marked (as in :func:`~geardyn.signals.sidebands`).
    db : bool, optional
        Plot ``level_db``; default the spectrum's own ``db`` flag.
    max_frequency_hz : float, optional
        Upper limit of the full view [Hz]; default 4.5 mesh harmonics or fs/2.
    window : str, optional
        Window of the spectrum computed from a signal.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The full view, and a zoom when ``zoom`` is given.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.plots import plot_spectrum
    >>> fs = 51200.0
    >>> t = np.arange(int(fs)) / fs
    >>> x = (1 + 0.2 * np.cos(2 * np.pi * 30 * t)) * np.cos(2 * np.pi * 690 * t)
    >>> fig = plot_spectrum(x, fs, mesh_frequency_hz=690.0, shaft_frequency_hz=30.0, zoom=690.0)
    >>> bool(fig.axes[0].get_xlim()[0] > 400)   # zoomed on the mesh frequency
    True
    """
    if isinstance(spectrum_or_signal, Spectrum):
        spec = spectrum_or_signal
    else:
        if fs is None:
            raise GearDesignError("fs must be given with a signal; got None")
        spec = spectrum(spectrum_or_signal, fs, window)
    db = spec.db if db is None else bool(db)
    values = spec.level_db if db else spec.amplitude
    f = spec.frequency_hz
    if zoom is not None:
        centre, half = (zoom, None) if np.ndim(zoom) == 0 else tuple(zoom)
        centre = require_positive("zoom centre", centre)
        if half is None:
            top_order = max(orders, default=6) if shaft_frequency_hz is not None else 0
            half = ((top_order + 1) * shaft_frequency_hz if shaft_frequency_hz is not None
                    else 0.05 * centre)
        lo, hi = centre - require_positive("zoom half-width", half), centre + half
    else:
        top = (max_frequency_hz if max_frequency_hz is not None
               else 4.5 * mesh_frequency_hz if mesh_frequency_hz is not None else f[-1])
        lo, hi = 0.0, min(require_positive("max_frequency_hz", top), f[-1])
    keep = (f >= lo) & (f <= hi)

    fig = Figure(figsize=(9, 3.6), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(f[keep], values[keep], lw=0.7, color="tab:blue")
    if mesh_frequency_hz is not None:
        fm = require_positive("mesh_frequency_hz", mesh_frequency_hz)
        lines = fm * np.arange(1, int(hi // fm) + 1)
        for k, line in enumerate(lines[lines >= lo]):
            ax.axvline(line, **_MARK, label="mesh harmonics" if k == 0 else None)
        if shaft_frequency_hz is not None:
            table = sidebands(spec, None, fm, shaft_frequency_hz, harmonics, orders)
            side = (table.order != 0) & (table.frequency_hz >= lo) & (table.frequency_hz <= hi)
            marker_values = (20 * np.log10(np.maximum(table.amplitude[side], 1e-300)
                                           / spec.db_reference) if db else table.amplitude[side])
            ax.plot(table.frequency_hz[side], marker_values, "v", ms=4, color="tab:orange",
                    label=f"sidebands at {shaft_frequency_hz:g} Hz")
        ax.legend(loc="upper right", fontsize="small")
    ax.set_xlim(lo, hi)
    ax.set_xlabel("frequency [Hz]")
    unit = f"dB re {spec.db_reference:g}" if db else "peak amplitude"
    ax.set_ylabel(f"{spec.kind} spectrum [{unit}]")
    ax.set_title(title or f"{spec.kind} spectrum ({spec.window} window, "
                          f"{spec.resolution_hz:.3g} Hz bins)")
    return fig


def plot_tsa(result: TSA, *, title: str | None = None, unit: str = "m/s$^2$") -> Figure:
    """TSA over one revolution: average with its regular part, residual, difference.

    Thin marks every 360/z degrees show the tooth pitch of the gear on that shaft.

    Parameters
    ----------
    result : TSA
        The average and its decomposition (:func:`~geardyn.signals.tsa`).
    title : str, optional
        Figure title (default: revolutions, points per revolution and z).
    unit : str, optional
        Unit of the signal, for the axis labels.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels sharing the shaft-angle axis.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.plots import plot_tsa
    >>> from geardyn.signals import decompose
    >>> angle = 2 * np.pi * np.arange(512) / 512
    >>> fig = plot_tsa(decompose(np.cos(23 * angle) + 0.1 * np.sin(angle), teeth=23))
    >>> len(fig.axes)
    3
    """
    if not isinstance(result, TSA):
        raise GearDesignError(f"result must be a geardyn.signals.TSA; got {type(result).__name__}")
    angle_deg = np.degrees(result.angle)
    fig = Figure(figsize=(9, 6.4), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    axes[0].plot(angle_deg, result.average, lw=0.8, color="tab:blue", label="average x")
    axes[0].plot(angle_deg, result.regular, lw=0.8, color="tab:green", alpha=0.8,
                 label="regular y (mesh harmonics)")
    axes[0].legend(loc="upper right", fontsize="small")
    axes[1].plot(angle_deg, result.residual, lw=0.8, color="tab:orange")
    axes[1].set_title("residual r = x - mean - mesh harmonics", fontsize="medium")
    axes[2].plot(angle_deg, result.difference, lw=0.8, color="tab:red")
    axes[2].set_title("difference d = r - first-order sidebands", fontsize="medium")
    pitch = 360.0 / result.teeth
    for ax in axes:
        ax.set_ylabel(unit)
        for k in range(result.teeth + 1):
            ax.axvline(k * pitch, color="0.85", lw=0.5, zorder=0)
    axes[2].set_xlabel("shaft angle [deg]")
    axes[2].set_xlim(0, 360)
    axes[0].set_title(title or f"TSA: {result.revolutions} revolutions, "
                               f"{result.points_per_rev} points/rev, z = {result.teeth}")
    return fig


def plot_speed(estimate, *, title: str | None = None, window_s: float = 0.1) -> Figure:
    """Shaft speed estimated from the signal over time, and its means over short windows.

    Parameters
    ----------
    estimate : geardyn.signals.SpeedEstimate
        From :func:`geardyn.signals.estimate_speed`.
    title : str, optional
        Figure title; default names the mesh harmonic and its line.
    window_s : float
        Window of the means drawn over the instantaneous speed [s].

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn import signals
    >>> from geardyn.plots import plot_speed
    >>> t = np.arange(2 * 25600) / 25600.0
    >>> est = signals.estimate_speed(np.cos(2 * np.pi * 690.0 * t), 25600.0, teeth=23)
    >>> fig = plot_speed(est)
    >>> fig.axes[0].get_ylabel()
    'shaft speed [Hz]'
    """
    from geardyn.signals.speed import SpeedEstimate

    if not isinstance(estimate, SpeedEstimate):
        raise GearDesignError(
            f"estimate must be a geardyn.signals.SpeedEstimate; got {type(estimate).__name__}"
        )
    window = require_positive("window_s", window_s)
    step = float(np.median(np.diff(estimate.time)))
    n = max(1, int(round(window / step)))
    usable = (estimate.shaft_hz.size // n) * n
    fig = Figure(figsize=(9, 3.2), layout="constrained")
    ax = fig.add_subplot()
    stride = max(1, estimate.time.size // 20000)  # enough points for the eye
    ax.plot(estimate.time[::stride], estimate.shaft_hz[::stride], lw=0.5, color="0.6",
            label="instantaneous")
    if usable:
        ax.plot(estimate.time[:usable].reshape(-1, n).mean(axis=1),
                estimate.shaft_hz[:usable].reshape(-1, n).mean(axis=1), lw=1.2,
                color="tab:blue", label=f"{window:g} s means")
    ax.axhline(estimate.mean_hz, **_MARK, label=f"mean {estimate.mean_hz:.6g} Hz")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("shaft speed [Hz]")
    ax.legend(loc="upper right", fontsize="small")
    ax.set_title(title or f"shaft speed from the phase of mesh harmonic {estimate.harmonic} "
                          f"({estimate.carrier_hz:.6g} Hz, z = {estimate.teeth})")
    return fig


_DEFAULT_NAMES = ("rms", "crest_factor", "kurtosis", "fm0", "fm4", "na4", "m6a", "m8a",
                  "energy_ratio", "ser_h1", "ser_h2", "ser_h3")


def plot_indicators(cases: Mapping[str, Indicators | Mapping[str, float]],
                    names: Iterable[str] | None = None, *, ncols: int = 4,
                    title: str | None = None) -> Figure:
    """Bar chart of condition indicators across cases: one panel per indicator.

    Parameters
    ----------
    cases : mapping of str to Indicators or mapping of str to float
        Case label -> its indicators (e.g. ``{"healthy": ..., "crack": ...}``).
    names : iterable of str, optional
        Indicators to show; default the dimensionless ones plus RMS, those present in every
        case. A dashed line at the Gaussian value marks kurtosis, FM4, NA4 (3), M6A (15) and
        M8A (105).
    ncols : int
        Panels per row.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        One bar panel per indicator.

    Examples
    --------
    >>> from geardyn.plots import plot_indicators
    >>> fig = plot_indicators({"healthy": {"fm4": 3.0, "na4": 3.1},
    ...                        "crack": {"fm4": 4.2, "na4": 9.5}})
    >>> len([ax for ax in fig.axes if ax.has_data()])
    2
    """
    if not cases:
        raise GearDesignError("cases must hold at least one case; got an empty mapping")
    table = {label: (v.as_dict() if isinstance(v, Indicators) else dict(v))
             for label, v in cases.items()}
    common = set.intersection(*(set(v) for v in table.values()))
    if names is None:
        names = [n for n in _DEFAULT_NAMES if n in common]
    else:
        names = list(names)
        missing = [n for n in names if n not in common]
        if missing:
            raise GearDesignError(
                f"names must be indicators present in every case ({sorted(common)}); "
                f"got {missing}"
            )
    ncols = require_int("ncols", ncols, low=1)
    nrows = -(-len(names) // ncols)
    fig = Figure(figsize=(2.6 * min(ncols, len(names)), 2.3 * nrows), layout="constrained")
    axes = np.atleast_1d(fig.subplots(nrows, min(ncols, len(names)), squeeze=False)).ravel()
    labels = list(table)
    colors = [f"C{i % 10}" for i in range(len(labels))]
    gaussian = {"kurtosis": 3.0, "fm4": 3.0, "na4": 3.0, "m6a": 15.0, "m8a": 105.0}
    for ax, name in zip(axes, names, strict=False):
        ax.bar(np.arange(len(labels)), [table[c][name] for c in labels], color=colors)
        if name in gaussian:
            ax.axhline(gaussian[name], **_MARK)
        ax.set_title(name, fontsize="medium")
        ax.set_xticks(np.arange(len(labels)), labels, rotation=30, ha="right",
                      fontsize="small")
    for ax in axes[len(names):]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title)
    return fig
