"""A measured and a simulated signal side by side: spectra, order spectra, TSA, indicators.

Both go through exactly the same analysis (``geardyn.signals`` and the line features of
``geardyn.signals.lines``), each at its own mean speed: the measured one's from its mesh
line (``estimate_mesh_frequency``), the simulated one's given. Levels are shown re each
record's largest mesh harmonic, so the unknown sensitivity cancels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._validate import require_int, require_positive
from geardyn.signals._checks import as_signal, require_fs
from geardyn.signals.lines import (
    estimate_mesh_frequency,
    line_features,
    tsa_mesh_retention,
)

__all__ = ["Comparison", "SignalSummary", "compare", "summarize"]


@dataclass(frozen=True, eq=False)
class SignalSummary:
    """One record analysed the way ``compare`` does.

    Attributes
    ----------
    label : str
    signal : ndarray
    fs : float
    shaft_frequency_hz : float
        Mean pinion speed [Hz] used by the order axis and the TSA.
    features : LineFeatures
        Mesh harmonic and first-sideband levels [dB].
    tsa : TSA
        Constant-speed time-synchronous average over the pinion revolution.
    indicators : Indicators
    retention : float
        Share of the mesh line the constant-speed TSA keeps [-] (``tsa_mesh_retention``).
    floor_db : float
        Median spectrum level between the lines re the largest mesh harmonic [dB].
    kurtosis : float
        Of the raw signal (not the TSA) [-].
    """

    label: str
    signal: np.ndarray
    fs: float
    shaft_frequency_hz: float
    features: Any
    tsa: Any
    indicators: Any
    retention: float
    floor_db: float
    kurtosis: float

    def row(self) -> dict[str, float]:
        out = {"shaft_frequency_hz": self.shaft_frequency_hz,
               "tsa_mesh_retention": self.retention, "floor_db": self.floor_db,
               "kurtosis_raw": self.kurtosis}
        out.update({f"{k}_db": v for k, v in self.features.as_dict().items()})
        for key, value in self.indicators.as_dict().items():
            out[f"tsa_{key}"] = value
        return out


def summarize(signal, fs, teeth: tuple[int, int], *, label: str = "signal",
              shaft_frequency_hz: float | None = None, nominal_shaft_hz: float | None = None,
              harmonics=(1, 2, 3, 4), sideband_harmonics=(1,)) -> SignalSummary:
    """Analyse one record (``compare``'s half). Give its pinion speed, or a nominal speed near
    which the mesh line is sought."""
    from geardyn import signals

    x = as_signal("signal", signal)
    fs = require_fs(fs)
    z_p, z_g = (require_int("teeth", t, low=1) for t in teeth)
    if shaft_frequency_hz is None:
        if nominal_shaft_hz is None:
            raise GearDesignError(f"{label}: give shaft_frequency_hz or nominal_shaft_hz")
        f_m = estimate_mesh_frequency(x, fs, z_p * require_positive("nominal_shaft_hz",
                                                                    nominal_shaft_hz))
        retention, f_shaft = tsa_mesh_retention(x, fs, f_m / z_p, z_p)
    else:
        f_shaft = require_positive("shaft_frequency_hz", shaft_frequency_hz)
        retention, _ = tsa_mesh_retention(x, fs, f_shaft, z_p, search_hz=1e-9 * f_shaft)
    f_m = z_p * f_shaft
    feats = line_features(x, fs, f_m, (z_p, z_g), harmonics=harmonics,
                          sideband_harmonics=sideband_harmonics, method="band")
    average = signals.tsa(x, fs, shaft_frequency_hz=f_shaft, teeth=z_p)
    spec = signals.spectrum(x - x.mean(), fs, "hann")
    top = feats.amplitudes[: len(harmonics)].max()
    floor = 20.0 * math.log10(max(float(np.median(spec.amplitude)), 1e-300) / top)
    return SignalSummary(label, x, fs, f_shaft, feats, average, signals.indicators(average),
                         retention, floor, signals.kurtosis(x))


@dataclass(frozen=True, eq=False)
class Comparison:
    """Two summaries side by side: ``table()`` and ``figure()``."""

    measured: SignalSummary
    simulated: SignalSummary
    teeth: tuple

    def table(self):
        """One row per quantity, a column per record and their difference (pandas)."""
        import pandas as pd

        a, b = self.measured.row(), self.simulated.row()
        frame = pd.DataFrame({self.measured.label: a, self.simulated.label: b})
        frame["difference"] = frame[self.simulated.label] - frame[self.measured.label]
        frame.index.name = "quantity"
        return frame

    def figure(self, title: str | None = None):
        """Spectra, order spectra (pinion orders), TSA over one pinion revolution and the
        line levels, measured and simulated in the same axes."""
        from matplotlib.figure import Figure

        fig = Figure(figsize=(12, 8.5), layout="constrained")
        ax = fig.subplots(2, 2)
        colours = {"measured": "k", "simulated": "tab:blue"}
        for summary, colour in zip((self.measured, self.simulated), colours.values(),
                                   strict=True):
            x, fs = summary.signal, summary.fs
            n = min(x.size, int(fs))  # 1 s Hann segments: 1 Hz resolution
            from scipy.signal import welch

            f, p = welch(x - x.mean(), fs=fs, window="hann", nperseg=n, scaling="spectrum")
            level = 10 * np.log10(np.maximum(2 * p, 1e-300))
            top = 20 * np.log10(summary.features.amplitudes[:4].max())
            f_m = summary.shaft_frequency_hz * self.teeth[0]
            band = f <= 4.5 * f_m
            ax[0, 0].plot(f[band], level[band] - top, color=colour, lw=0.7,
                          label=summary.label)
            orders = f / summary.shaft_frequency_hz
            zoom = (orders > self.teeth[0] - 4) & (orders < self.teeth[0] + 4)
            ax[0, 1].plot(orders[zoom], level[zoom] - top, color=colour, lw=0.8,
                          label=summary.label)
            avg = summary.tsa.average - summary.tsa.average.mean()
            ax[1, 0].plot(np.degrees(summary.tsa.angle), avg / np.abs(avg).max(),
                          color=colour, lw=0.7, label=summary.label)
        names = list(self.measured.features.names)
        pos = np.arange(len(names))
        ax[1, 1].bar(pos - 0.2, self.measured.features.values_db, 0.4, color="k",
                     label=self.measured.label)
        ax[1, 1].bar(pos + 0.2, self.simulated.features.values_db, 0.4, color="tab:blue",
                     label=self.simulated.label)
        ax[1, 1].set_xticks(pos, names)
        ax[0, 0].set(xlabel="frequency [Hz]", ylabel="level re largest mesh harmonic [dB]",
                     ylim=(-110, 10), title="spectrum (Welch, 1 Hz)")
        ax[0, 1].set(xlabel="pinion order", ylabel="level [dB]", ylim=(-90, 10),
                     title="around the mesh order: shaft sidebands")
        ax[1, 0].set(xlabel="pinion angle [deg]", ylabel="TSA / max |TSA|",
                     title="time-synchronous average (constant speed)")
        ax[1, 1].set(ylabel="level [dB]", title="mesh harmonics re the largest; sidebands re h")
        for a in ax.ravel():
            a.legend(loc="best", fontsize=8)
        if title:
            fig.suptitle(title)
        return fig


def compare(measured, simulated, fs_measured: float, fs_simulated: float | None = None, *,
            teeth: tuple[int, int], nominal_shaft_hz: float | None = None,
            simulated_shaft_hz: float | None = None, labels=("measured", "simulated"),
            harmonics=(1, 2, 3, 4), sideband_harmonics=(1,)) -> Comparison:
    """Put a measured and a simulated signal through the same analysis.

    Parameters
    ----------
    measured, simulated : array_like
        The two records (any units: levels are compared re each one's largest mesh harmonic).
    fs_measured, fs_simulated : float
        Their sampling rates [Hz] (the second defaults to the first).
    teeth : (int, int)
        (z_p, z_g).
    nominal_shaft_hz : float, optional
        Pinion speed near which the measured mesh line is sought [Hz] (default: the simulated
        speed).
    simulated_shaft_hz : float, optional
        Pinion speed of the simulation [Hz]; default: sought near ``nominal_shaft_hz``.
    labels : (str, str)
    harmonics, sideband_harmonics
        Line features (``line_features``).

    Returns
    -------
    Comparison
    """
    fs_simulated = fs_measured if fs_simulated is None else fs_simulated
    nominal = nominal_shaft_hz if nominal_shaft_hz is not None else simulated_shaft_hz
    if nominal is None:
        raise GearDesignError("compare needs nominal_shaft_hz or simulated_shaft_hz (to find "
                              "the mesh line); got neither")
    options = {"harmonics": harmonics, "sideband_harmonics": sideband_harmonics}
    a = summarize(measured, fs_measured, teeth, label=labels[0], nominal_shaft_hz=nominal,
                  **options)
    b = summarize(simulated, fs_simulated, teeth, label=labels[1],
                  shaft_frequency_hz=simulated_shaft_hz, nominal_shaft_hz=nominal, **options)
    return Comparison(a, b, tuple(teeth))
