"""Figures of a calibration and of a measured-vs-simulated comparison."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

__all__ = ["plot_calibration"]


def _levels_db(x, fs):
    from scipy.signal import welch

    nperseg = min(x.size, int(round(fs)))
    f, p = welch(x - np.mean(x), fs=fs, window="hann", nperseg=nperseg, scaling="spectrum")
    return f, 10.0 * np.log10(np.maximum(p * 2.0, 1e-300))  # peak amplitude^2 of a line


def plot_calibration(result, measured_signal, fs, before_signal, after_signal, *,
                     band_hz=None, title=None, note=None) -> Figure:
    """Measured vs simulated spectrum before and after a calibration, and the feature levels.

    Parameters
    ----------
    result : CalibrationResult
    measured_signal : array_like
        The measured record.
    fs : float
        Its sampling rate [Hz] (also the simulations').
    before_signal, after_signal : array_like
        Simulated records at the start and at the optimum (``simulated_features(...)[1]``).
    band_hz : (float, float), optional
        Frequency range shown; default 0 to 4.5 f_m.
    title : str, optional
    note : str, optional
        A line under the figure (where the measured record comes from).
    """
    f_m = result.measured.mesh_frequency_hz
    low, high = (0.0, 4.5 * f_m) if band_hz is None else band_hz
    fig = Figure(figsize=(11, 7.5), layout="constrained")
    axes = fig.subplots(2, 1)
    reference = None
    for x, label, style in ((measured_signal, "measured", {"color": "k", "lw": 0.8}),
                            (before_signal, "simulated, before", {"color": "tab:red",
                                                                   "lw": 0.8, "alpha": 0.7}),
                            (after_signal, "simulated, after", {"color": "tab:blue",
                                                                 "lw": 0.8})):
        x = np.asarray(x, dtype=float)
        if label == "measured":
            f, level = _levels_db(x, fs)
        else:  # a simulated record of whole periods: its DFT lines, exactly
            spectrum = np.abs(np.fft.rfft(x)) * 2.0 / x.size
            f, level = np.fft.rfftfreq(x.size, 1.0 / fs), 20 * np.log10(spectrum + 1e-300)
        band = (f >= low) & (f <= high)
        # each curve re its own largest mesh harmonic: the features are ratios
        harm = np.abs(f[:, None] - f_m * np.arange(1, 5)[None, :]).argmin(axis=0)
        top = level[harm].max()
        reference = top if reference is None else reference
        if label == "measured":
            axes[0].plot(f[band], level[band] - top, label=label, **style)
        else:  # lines on the f_g grid of the periodic record: markers, not a zig-zag
            shown = band & (level - top > -100)
            axes[0].plot(f[shown], level[shown] - top, ls="none", marker="o", ms=2.5,
                         color=style["color"], alpha=style.get("alpha", 1.0), label=label)
    for h in range(1, 5):
        axes[0].axvline(h * f_m, color="0.8", lw=0.6, zorder=0)
    axes[0].set_xlabel("frequency [Hz]")
    axes[0].set_ylabel("level re the largest mesh harmonic [dB]")
    axes[0].set_ylim(-100, 10)
    axes[0].legend(loc="upper right")
    names = list(result.measured.names)
    pos = np.arange(len(names))
    axes[1].bar(pos - 0.27, result.measured.values_db, 0.27, color="k", label="measured")
    axes[1].bar(pos, result.before.values_db, 0.27, color="tab:red", alpha=0.7,
                label="before")
    axes[1].bar(pos + 0.27, result.after.values_db, 0.27, color="tab:blue", label="after")
    axes[1].set_xticks(pos, names)
    axes[1].set_ylabel("feature level [dB]")
    axes[1].legend(loc="lower left")
    for i, r in enumerate(result.residual_after):
        axes[1].annotate(f"{r:+.1f}", (i + 0.27, min(result.after.values_db[i], 0.0)),
                         ha="center", va="bottom", fontsize=7)
    if title:
        fig.suptitle(title)
    if note:  # a figure-level x label: the constrained layout keeps room for it
        fig.supxlabel(note, fontsize=7, color="0.35")
    return fig
