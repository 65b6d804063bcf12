"""Figures that compare analysed cases side by side, as the seed's figures do.

Each function takes a mapping of case name to an analysed case (:class:`geardyn.case.CaseResult`,
or any object with the attributes it names) and returns a matplotlib Figure: the mesh stiffness,
waveforms, spectra, the zoom around a mesh harmonic, the TSA residual, the sideband energy, the
indicators, and the stiffness models compared. ``geardyn demo``, ``geardyn simulate`` and
``geardyn analyze`` draw their figures with them; the report (:mod:`geardyn.report`) embeds them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

__all__ = ["figure_indicators", "figure_sideband_energy", "figure_spectra",
           "figure_stiffness_models", "figure_tsa", "figure_tvms", "figure_waveforms",
           "figure_zoom"]

_COLORS = {"healthy": "0.35", "crack": "tab:red", "pit": "tab:blue", "missing": "tab:purple"}
_SHOWN = ("rms", "peak", "crest_factor", "kurtosis", "fm0", "fm4", "na4", "m6a", "m8a",
          "energy_ratio", "ser_h1", "ser_h2", "ser_h3")


def _plt() -> Any:
    """pyplot, on a non-interactive backend unless one that writes files is already in use."""
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _color(name: str) -> str:
    return _COLORS.get(name, "tab:green")


def _case_rows(cases: Mapping[str, Any], row_height: float) -> tuple[Any, list[Any]]:
    """A figure of one full-width axes per case, sharing x, and those axes top to bottom."""
    fig, axes = _plt().subplots(len(cases), 1, figsize=(9, row_height * len(cases) + 0.6),
                                sharex=True, squeeze=False)
    return fig, list(axes[:, 0])


def _unit(case: Any) -> str:
    """The case's signal unit for an axis label (mathtext for a square)."""
    return (getattr(case, "units", "") or "signal unit").replace("^2", "$^2$")


def _common(cases: Mapping[str, Any], attribute: str, default: str) -> str:
    """The value of ``attribute`` shared by every case, else ``default``; ``quantity``: the
    case's own, else the sensor quantity of its config."""
    if attribute == "quantity":
        values = {getattr(c, "quantity", None)
                  or getattr(getattr(getattr(c, "config", None), "simulation", None),
                             "sensor_quantity", default) for c in cases.values()}
    else:
        values = {getattr(c, attribute, default) for c in cases.values()}
    return str(values.pop()) if len(values) == 1 else default


def figure_tvms(cases: Mapping[str, Any], healthy: Any = None,
                reference: str = "healthy") -> Any:
    """Healthy vs each faulted TVMS: the whole record (left) and a zoom on the faulted pinion
    tooth's mesh periods (right, shaded where that tooth is in mesh).

    Parameters
    ----------
    cases : mapping of str to CaseResult
        Cases by name (:func:`geardyn.case.run_case`), or objects with the same attributes used
        here (``stiffness``, ``system``, ``faults``, ``label``); the name picks the colour (healthy
        grey, crack red, pit blue, missing purple, others green).
    healthy : MeshStiffness, optional
        The healthy record to overlay in grey (default: that of case ``reference``, if any).
    reference : str
        The name of the healthy case; every other case gets a row.

    Returns
    -------
    matplotlib.figure.Figure
        One row per faulted case, two axes each.

    Examples
    --------
    >>> from geardyn.case import run_case
    >>> from geardyn.study import seed_config
    >>> cases = {name: run_case(name, seed_config(name, duration=0.2, fs=12800.0))
    ...          for name in ("healthy", "crack")}
    >>> from geardyn.plots import figure_tvms
    >>> fig = figure_tvms(cases)
    >>> len(fig.axes)        # one row (crack) of two axes
    2
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    plt = _plt()
    faulty = [k for k in cases if k != reference] or list(cases)
    fig, axes = plt.subplots(len(faulty), 2, figsize=(11, 2.3 * len(faulty) + 0.6),
                             squeeze=False, gridspec_kw={"width_ratios": (2.2, 1)})
    if healthy is None and reference in cases:
        healthy = cases[reference].stiffness
    for row, name in zip(axes, faulty, strict=True):
        case = cases[name]
        k = case.stiffness
        pair = case.system.pair
        mesh = 360.0 / pair.pinion.teeth
        teeth = [f.tooth for f in case.faults if getattr(f, "gear", "pinion") == "pinion"]
        centre = (teeth[0] + pair.contact_ratio / 2) * mesh if teeth else 180.0
        period = 360.0 * int(k.revolutions)
        for ax, shifts in ((row[0], (0.0,)), (row[1], (-period, 0.0))):  # zoom: wrap around
            for shift in shifts:
                first = shift == 0.0
                if healthy is not None and case.faults:
                    ax.plot(np.degrees(healthy.angle) + shift, healthy.total / 1e8, color="0.6",
                            lw=1.0, label="healthy" if first else None)
                ax.plot(np.degrees(k.angle) + shift, k.total / 1e8, color=_color(name), lw=1.2,
                        label=case.label if first else None)
        for ax in row:
            for tooth in teeth:
                ax.axvspan(tooth * mesh, (tooth + pair.contact_ratio) * mesh,
                           color=_color(name), alpha=0.12, lw=0)
            ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
            ax.grid(alpha=0.3)
        row[0].set_ylabel("k_m [1e8 N/m]")
        row[0].set_xlim(0, period)
        row[0].legend(loc="lower right", fontsize=8, frameon=False)
        row[1].set_xlim(centre - 2.5 * mesh, centre + 2.5 * mesh)
    axes[-1, 0].set_xlabel("pinion rotation [deg]")
    axes[-1, 1].set_xlabel("zoom [deg] (shaded: the faulted tooth in mesh)")
    fig.suptitle("Time-varying mesh stiffness, healthy (grey) and faulted")
    fig.tight_layout()
    return fig


def figure_waveforms(cases: Mapping[str, Any], revolutions: float = 4.0) -> Any:
    """The signal over a few revolutions of the analysed shaft per case, revolutions marked.

    Parameters
    ----------
    cases : mapping of str to CaseResult
        Cases by name (:func:`geardyn.case.run_case`), or objects with the same attributes used
        here (``analysis``, ``signal``, ``fs``, ``time_start``, ``label``, ``units``; ``shaft``
        names the shaft, ``quantity`` or the ``config``'s sensor quantity the signal); the name
        picks the colour (healthy grey, crack red, pit blue, missing purple, others green).
    revolutions : float
        How many shaft revolutions to show, from the first revolution start.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per case, sharing the time axis.

    Examples
    --------
    >>> from geardyn.case import run_case
    >>> from geardyn.study import seed_config
    >>> cases = {name: run_case(name, seed_config(name, duration=0.2, fs=12800.0))
    ...          for name in ("healthy", "crack")}
    >>> from geardyn.plots import figure_waveforms
    >>> fig = figure_waveforms(cases, revolutions=2)
    >>> fig.axes[0].get_ylabel(), fig.get_suptitle()
    ('[m/s$^2$]', 'Acceleration waveforms')
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    fig, axes = _case_rows(cases, 1.9)
    for ax, (name, case) in zip(axes, cases.items(), strict=True):
        fp = case.analysis.shaft_hz
        t = case.time_start + np.arange(case.signal.size) / case.fs
        t_rev = np.ceil(case.time_start * fp - 1e-9) / fp
        keep = (t >= t_rev) & (t < t_rev + revolutions / fp)
        ax.plot((t[keep] - t_rev) * 1e3, case.signal[keep], color=_color(name), lw=0.6)
        for r in range(int(revolutions) + 1):
            ax.axvline(r / fp * 1e3, color="k", lw=0.6, ls=":")
        unit = _unit(case)
        ax.set_ylabel(f"[{unit}]")
        ax.set_title(case.label, fontsize=9, loc="left")
        ax.grid(alpha=0.3)
    shaft = _common(cases, "shaft", "shaft")
    axes[-1].set_xlabel(f"time from a revolution start [ms] (dotted: {shaft} revolutions)")
    quantity = _common(cases, "quantity", "signal")
    fig.suptitle(f"{quantity.capitalize()} waveforms")
    fig.tight_layout()
    return fig


def _db_re(amplitude, reference):
    """Level in dB re ``reference``; zero amplitudes become a very low level, not -inf."""
    return 20 * np.log10(np.maximum(amplitude, 1e-300) / reference)


def _mark_lines(ax, analysis, db: bool, lo: float, hi: float) -> None:
    table = analysis.sidebands
    ref = analysis.spectrum.amplitude.max()
    for f in analysis.mesh_hz * np.arange(1, int(hi // analysis.mesh_hz) + 1):
        if lo <= f <= hi:
            ax.axvline(f, color="k", lw=0.7, ls="--", alpha=0.6)
    side = (table.order != 0) & (table.expected_hz >= lo) & (table.expected_hz <= hi)
    amp = table.amplitude[side]
    y = _db_re(amp, ref) if db else amp
    ax.plot(table.frequency_hz[side], y, "v", ms=3.5, color="tab:orange", label="f_p sidebands")


def figure_spectra(cases: Mapping[str, Any], f_max: float | None = None) -> Any:
    """Spectrum per case [dB re the largest line], mesh harmonics (dashed) and shaft sidebands.

    Parameters
    ----------
    cases : mapping of str to CaseResult
        Cases by name (:func:`geardyn.case.run_case`), or objects with the same attributes used
        here (``analysis``, ``label``); the name picks the colour (healthy grey, crack red, pit
        blue, missing purple, others green).
    f_max : float, optional
        Upper frequency shown [Hz] (default: half a mesh harmonic above the last analysed).

    Returns
    -------
    matplotlib.figure.Figure
        One axes per case, sharing the frequency axis.

    Examples
    --------
    >>> from geardyn.case import run_case
    >>> from geardyn.study import seed_config
    >>> cases = {name: run_case(name, seed_config(name, duration=0.2, fs=12800.0))
    ...          for name in ("healthy", "crack")}
    >>> from geardyn.plots import figure_spectra
    >>> fig = figure_spectra(cases, f_max=2000.0)
    >>> [float(f) for f in fig.axes[-1].get_xlim()]
    [0.0, 2000.0]
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    fig, axes = _case_rows(cases, 2.0)
    for ax, (name, case) in zip(axes, cases.items(), strict=True):
        a = case.analysis
        top = f_max or (a.sidebands.harmonics[-1] + 0.5) * a.mesh_hz
        spec = a.spectrum
        keep = spec.frequency_hz <= top
        ref = spec.amplitude.max()
        level = _db_re(spec.amplitude[keep], ref)
        ax.plot(spec.frequency_hz[keep], level, color=_color(name), lw=0.6)
        _mark_lines(ax, a, True, 0.0, top)
        ax.set_ylim(-100, 5)
        ax.set_ylabel("dB re max")
        ax.set_title(case.label, fontsize=9, loc="left")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8, frameon=False)
    axes[-1].set_xlabel("frequency [Hz] (dashed: k f_m)")
    axes[-1].set_xlim(0, top)
    fig.suptitle("Amplitude spectra (Hann)")
    fig.tight_layout()
    return fig


def figure_zoom(cases: Mapping[str, Any], harmonic: int = 2, orders: int = 8) -> Any:
    """Flat-top spectrum around ``harmonic`` x f_m +- ``orders`` shaft orders, in dB re that
    harmonic (how sidebands are read in diagnostics), the analysed sidebands marked.

    Parameters
    ----------
    cases : mapping of str to CaseResult
        Cases by name (:func:`geardyn.case.run_case`), or objects with the same attributes used
        here (``analysis``, ``label``); the name picks the colour (healthy grey, crack red, pit
        blue, missing purple, others green).
    harmonic : int
        The mesh harmonic to zoom on (one of the analysed ``analysis.harmonics``).
    orders : int
        Half-width of the zoom in shaft orders.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per case, sharing the frequency axis.

    Examples
    --------
    >>> from geardyn.case import run_case
    >>> from geardyn.study import seed_config
    >>> cases = {name: run_case(name, seed_config(name, duration=0.2, fs=12800.0))
    ...          for name in ("healthy", "crack")}
    >>> from geardyn.plots import figure_zoom
    >>> fig = figure_zoom(cases, harmonic=2, orders=4)
    >>> [round(f) for f in fig.axes[0].get_xlim()]   # 2 x 690 Hz +- 4 x 30 Hz
    [1260, 1500]
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    fig, axes = _case_rows(cases, 1.9)
    for ax, (name, case) in zip(axes, cases.items(), strict=True):
        a = case.analysis
        table = a.sidebands
        centre = harmonic * a.mesh_hz
        lo, hi = centre - orders * a.shaft_hz, centre + orders * a.shaft_hz
        spec = table.spectrum  # flat-top: amplitudes are right
        keep = (spec.frequency_hz >= lo) & (spec.frequency_hz <= hi)
        ref = a.harmonic_amplitude[list(table.harmonics).index(harmonic)]
        level = _db_re(spec.amplitude[keep], ref)
        ax.plot(spec.frequency_hz[keep], level, color=_color(name), lw=0.8)
        ax.axvline(centre, color="k", lw=0.7, ls="--", alpha=0.6)
        side = (table.harmonic == harmonic) & (table.order != 0)
        ax.plot(table.frequency_hz[side], table.relative_db[side], "v", ms=3.5,
                color="tab:orange", label="f_p sidebands")
        ax.set_ylim(-120, max(10.0, float(np.max(level)) + 5))
        ax.set_ylabel(f"dB re {harmonic} f_m")
        ax.set_title(case.label, fontsize=9, loc="left")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(f"frequency [Hz] around {harmonic} f_m (markers: +-k f_p)")
    axes[-1].set_xlim(lo, hi)
    fig.suptitle(f"Zoom around {harmonic} f_m (flat-top, dB re the harmonic)")
    fig.tight_layout()
    return fig


def figure_tsa(cases: Mapping[str, Any]) -> Any:
    """TSA residual (mesh harmonics removed) over one revolution of the analysed shaft.

    Parameters
    ----------
    cases : mapping of str to CaseResult
        Cases by name (:func:`geardyn.case.run_case`), or objects with the same attributes used
        here (``analysis``, ``label``, ``units``; with ``shaft``, ``faults`` and ``system`` the
        faulted tooth's mesh is shaded); the name picks the colour (healthy grey, crack red, pit
        blue, missing purple, others green).

    Returns
    -------
    matplotlib.figure.Figure
        One axes per case over 0..360 deg of shaft angle.

    Examples
    --------
    >>> from geardyn.case import run_case
    >>> from geardyn.study import seed_config
    >>> cases = {name: run_case(name, seed_config(name, duration=0.2, fs=12800.0))
    ...          for name in ("healthy", "crack")}
    >>> from geardyn.plots import figure_tsa
    >>> fig = figure_tsa(cases)
    >>> [float(a) for a in fig.axes[0].get_xlim()]
    [0.0, 360.0]
    >>> fig.axes[1].get_title(loc="left")[:12]
    'crack: NA4 ='
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    fig, axes = _case_rows(cases, 1.9)
    for ax, (name, case) in zip(axes, cases.items(), strict=True):
        sync = case.analysis.tsa
        ax.plot(np.degrees(sync.angle), sync.residual, color=_color(name), lw=0.8)
        ax.axvline(np.degrees(case.analysis.residual_peak_angle), color="k", ls=":", lw=0.8)
        shaft = getattr(case, "shaft", None)  # an analysed file (geardyn analyze) has neither
        for fault in getattr(case, "faults", ()):
            if fault.gear == shaft:  # shade where the faulted tooth meshes, in shaft angle
                pair = case.system.pair
                mesh = 360.0 / getattr(pair, shaft).teeth
                ax.axvspan(fault.tooth * mesh, (fault.tooth + pair.contact_ratio) * mesh,
                           color=_color(name), alpha=0.12, lw=0)
        unit = _unit(case)
        ax.set_ylabel(f"residual [{unit}]")
        ax.set_title(f"{case.label}: NA4 = {case.analysis.residual_kurtosis:.2f}", fontsize=9,
                     loc="left")
        ax.grid(alpha=0.3)
    shaft = _common(cases, "shaft", "shaft")
    axes[-1].set_xlabel(f"{shaft} angle [deg] (dotted: largest |residual|; shaded: the "
                           "faulted tooth in mesh)")
    axes[-1].set_xlim(0, 360)
    fig.suptitle(f"Time-synchronous average residual over one {shaft} revolution")
    fig.tight_layout()
    return fig


def figure_sideband_energy(cases: Mapping[str, Any]) -> Any:
    """Synchronous (TSA) sideband energy around each mesh harmonic, per case (log scale).

    Parameters
    ----------
    cases : mapping of str to CaseResult
        Cases by name (:func:`geardyn.case.run_case`), or objects with the same attributes used
        here (``analysis``, ``label``, ``units``); the name picks the colour (healthy grey, crack
        red, pit blue, missing purple, others green).

    Returns
    -------
    matplotlib.figure.Figure
        One bar per case and harmonic.

    Examples
    --------
    >>> from geardyn.case import run_case
    >>> from geardyn.study import seed_config
    >>> cases = {name: run_case(name, seed_config(name, duration=0.2, fs=12800.0))
    ...          for name in ("healthy", "crack")}
    >>> from geardyn.plots import figure_sideband_energy
    >>> fig = figure_sideband_energy(cases)
    >>> fig.axes[0].get_ylabel()
    'sum of squared sidebands [(m/s$^2$)$^2$]'
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    plt = _plt()
    fig, ax = plt.subplots(figsize=(9, 3.4))
    first = next(iter(cases.values())).analysis
    harmonics = np.asarray(first.sidebands.harmonics)
    width = 0.8 / max(len(cases), 1)
    for i, (name, case) in enumerate(cases.items()):
        energy = np.maximum(case.analysis.sync_sideband_energy, 1e-300)
        ax.bar(harmonics + (i - (len(cases) - 1) / 2) * width, energy, width,
               color=_color(name), label=case.label)
    ax.set_xticks(harmonics, [f"{h} f_m" for h in harmonics])
    ax.set_yscale("log")
    ax.set_ylabel(f"sum of squared sidebands [({_unit(next(iter(cases.values())))})$^2$]")
    ax.legend(fontsize=8, frameon=False)
    ax.grid(alpha=0.3, axis="y")
    orders = np.abs(first.sidebands.order)
    ax.set_title(f"Sideband energy (+-{orders[orders > 0].min()}..{orders.max()} shaft orders, "
                 "TSA) around each mesh harmonic")
    fig.tight_layout()
    return fig


def figure_indicators(rows: Mapping[str, Mapping[str, float]],
                      names: Sequence[str] = _SHOWN, shaft: str = "pinion") -> Any:
    """Bar chart of the condition indicators across cases (log scale).

    Parameters
    ----------
    rows : mapping of str to mapping of str to float
        Indicator values by case name (``geardyn.report.indicator_table``); the name picks
        the colour. A value missing from a row is left out.
    names : sequence of str
        The indicators shown, in order (default: RMS, peak, crest factor, kurtosis, FM0, FM4,
        NA4, M6A, M8A, energy ratio and the SER of the first three harmonics).
    shaft : str
        The shaft whose revolutions the TSA averaged (named in the title).

    Returns
    -------
    matplotlib.figure.Figure
        One group of bars per indicator.

    Examples
    --------
    >>> from geardyn.plots import figure_indicators
    >>> fig = figure_indicators({"healthy": {"rms": 1.0, "kurtosis": 3.0},
    ...                          "crack": {"rms": 1.2, "kurtosis": 4.5}}, names=("rms", "kurtosis"))
    >>> [t.get_text() for t in fig.axes[0].get_xticklabels()]
    ['rms', 'kurtosis']
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10, 3.8))
    width = 0.8 / max(len(rows), 1)
    x = np.arange(len(names))
    for i, (name, row) in enumerate(rows.items()):
        values = [abs(row.get(n, np.nan)) for n in names]
        ax.bar(x + i * width, values, width, color=_color(name), label=name)
    ax.set_xticks(x + 0.4 - width / 2, names, rotation=30, ha="right")
    ax.set_yscale("log")
    ax.legend(fontsize=8, frameon=False, ncol=len(rows))
    ax.grid(alpha=0.3, axis="y")
    ax.set_title(f"Condition indicators (TSA over {shaft} revolutions)")
    fig.tight_layout()
    return fig

def figure_stiffness_models(studies: Mapping[str, Any]) -> Any:
    """Per case, the TVMS of each stiffness model overlaid over four mesh periods around the
    faulted tooth's meshes (:func:`plot_stiffness_models` on each case).

    Parameters
    ----------
    studies : mapping of str to Study
        Studies of the same cases by stiffness model name (``"pe"``, ``"fe"``), or any objects
        with a ``cases`` mapping of objects with a ``stiffness`` record.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per case.

    Examples
    --------
    Two records of the same case stand in for two models here (a plane FE record takes a while
    to build the first time):

    >>> from types import SimpleNamespace
    >>> from geardyn.plots import figure_stiffness_models
    >>> from geardyn.case import run_case
    >>> from geardyn.study import seed_config
    >>> case = run_case("crack", seed_config("crack", duration=0.2, fs=12800.0))
    >>> study = SimpleNamespace(cases={"crack": case})
    >>> fig = figure_stiffness_models({"pe": study, "pe again": study})
    >>> len(fig.axes)
    1
    >>> import matplotlib.pyplot as plt
    >>> plt.close(fig)
    """
    from geardyn.plots.stiffness import plot_stiffness_models

    plt = _plt()
    names = list(next(iter(studies.values())).cases)
    fig, axes = plt.subplots(len(names), 1, figsize=(10, 2.6 * len(names) + 0.4),
                             squeeze=False, layout="constrained")
    for ax, name in zip(axes[:, 0], names, strict=True):
        records = {model.upper(): study.cases[name].stiffness for model, study in studies.items()}
        plot_stiffness_models(records, ax=ax, mesh_periods=4.0, per_pair=False,
                              title=f"{name}: mesh stiffness by model")
    return fig
