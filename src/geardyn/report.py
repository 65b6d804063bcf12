"""Figures, tables and the self-contained ``report.html`` of the seed study (and of one run).

Every figure is written as PNG and embedded in the report as base64, so the report is one file
that can be mailed or archived; the tables are written as CSV (for programs) and Markdown (for
people and READMEs). Figures compare the cases side by side: that is what the seed's figures do.
"""

from __future__ import annotations

import base64
import dataclasses
import datetime as _dt
import html
import io as _io
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

__all__ = [
    "figure_indicators",
    "figure_sideband_energy",
    "figure_spectra",
    "figure_tsa",
    "figure_tvms",
    "figure_waveforms",
    "figure_zoom",
    "indicator_table",
    "markdown_table",
    "write_report",
    "write_study_outputs",
]

_COLORS = {"healthy": "0.35", "crack": "tab:red", "pit": "tab:blue", "missing": "tab:purple"}
_SHOWN = ("rms", "peak", "crest_factor", "kurtosis", "fm0", "fm4", "na4", "m6a", "m8a",
          "energy_ratio", "ser_h1", "ser_h2", "ser_h3")


def _plt():
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _color(name: str) -> str:
    return _COLORS.get(name, "tab:green")


# --- figures (each takes a mapping name -> CaseResult, returns a matplotlib Figure) ------------


def figure_tvms(cases: Mapping, healthy=None, reference: str = "healthy"):
    """Healthy vs each faulted TVMS: the whole record (left) and a zoom on the faulted pinion
    tooth's mesh periods (right, shaded where that tooth is in mesh).

    ``healthy`` is the healthy ``MeshStiffness`` to overlay (default: that of case ``reference``).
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


def figure_waveforms(cases: Mapping, revolutions: float = 4.0):
    """Signal over a few pinion revolutions per case, with revolution marks."""
    plt = _plt()
    fig, axes = plt.subplots(len(cases), 1, figsize=(9, 1.9 * len(cases) + 0.6), sharex=True,
                             squeeze=False)
    for ax, (name, case) in zip(axes[:, 0], cases.items(), strict=True):
        fp = case.analysis.shaft_hz
        t = case.time_start + np.arange(case.signal.size) / case.fs
        t_rev = np.ceil(case.time_start * fp - 1e-9) / fp
        keep = (t >= t_rev) & (t < t_rev + revolutions / fp)
        ax.plot((t[keep] - t_rev) * 1e3, case.signal[keep], color=_color(name), lw=0.6)
        for r in range(int(revolutions) + 1):
            ax.axvline(r / fp * 1e3, color="k", lw=0.6, ls=":")
        unit = (getattr(case, "units", "") or "signal unit").replace("^2", "$^2$")
        ax.set_ylabel(f"[{unit}]")
        ax.set_title(case.label, fontsize=9, loc="left")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time from a revolution start [ms] (dotted: pinion revolutions)")
    fig.suptitle("Acceleration waveforms")
    fig.tight_layout()
    return fig


def _db_re(amplitude, reference):
    """Level in dB re ``reference``; zero amplitudes become a very low level, not -inf."""
    return 20 * np.log10(np.maximum(amplitude, 1e-300) / reference)


def _mark_lines(ax, analysis, harmonics, db: bool, lo: float, hi: float):
    table = analysis.sidebands
    ref = analysis.spectrum.amplitude.max()
    for f in analysis.mesh_hz * np.arange(1, int(hi // analysis.mesh_hz) + 1):
        if lo <= f <= hi:
            ax.axvline(f, color="k", lw=0.7, ls="--", alpha=0.6)
    side = (table.order != 0) & (table.expected_hz >= lo) & (table.expected_hz <= hi)
    amp = table.amplitude[side]
    y = _db_re(amp, ref) if db else amp
    ax.plot(table.frequency_hz[side], y, "v", ms=3.5, color="tab:orange", label="f_p sidebands")


def figure_spectra(cases: Mapping, f_max: float | None = None):
    """Spectrum per case [dB re the largest line], mesh harmonics (dashed) and f_p sidebands."""
    plt = _plt()
    fig, axes = plt.subplots(len(cases), 1, figsize=(9, 2.0 * len(cases) + 0.6), sharex=True,
                             squeeze=False)
    for ax, (name, case) in zip(axes[:, 0], cases.items(), strict=True):
        a = case.analysis
        top = f_max or (a.sidebands.harmonics[-1] + 0.5) * a.mesh_hz
        spec = a.spectrum
        keep = spec.frequency_hz <= top
        ref = spec.amplitude.max()
        level = _db_re(spec.amplitude[keep], ref)
        ax.plot(spec.frequency_hz[keep], level, color=_color(name), lw=0.6)
        _mark_lines(ax, a, a.sidebands.harmonics, True, 0.0, top)
        ax.set_ylim(-100, 5)
        ax.set_ylabel("dB re max")
        ax.set_title(case.label, fontsize=9, loc="left")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="upper right", fontsize=8, frameon=False)
    axes[-1, 0].set_xlabel("frequency [Hz] (dashed: k f_m)")
    axes[-1, 0].set_xlim(0, top)
    fig.suptitle("Amplitude spectra (Hann)")
    fig.tight_layout()
    return fig


def figure_zoom(cases: Mapping, harmonic: int = 2, orders: int = 8):
    """Flat-top spectrum around ``harmonic`` x f_m +- ``orders`` f_p, in dB re that harmonic
    (how sidebands are read in diagnostics), the +-1..6 f_p sidebands marked."""
    plt = _plt()
    fig, axes = plt.subplots(len(cases), 1, figsize=(9, 1.9 * len(cases) + 0.6), sharex=True,
                             squeeze=False)
    for ax, (name, case) in zip(axes[:, 0], cases.items(), strict=True):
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
    axes[-1, 0].set_xlabel(f"frequency [Hz] around {harmonic} f_m (markers: +-k f_p)")
    axes[-1, 0].set_xlim(lo, hi)
    fig.suptitle(f"Zoom around {harmonic} f_m (flat-top, dB re the harmonic)")
    fig.tight_layout()
    return fig


def figure_tsa(cases: Mapping):
    """TSA residual (mesh harmonics removed) over one revolution of the analysed shaft."""
    plt = _plt()
    fig, axes = plt.subplots(len(cases), 1, figsize=(9, 1.9 * len(cases) + 0.6), sharex=True,
                             squeeze=False)
    for ax, (name, case) in zip(axes[:, 0], cases.items(), strict=True):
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
        unit = (getattr(case, "units", "") or "signal unit").replace("^2", "$^2$")
        ax.set_ylabel(f"residual [{unit}]")
        ax.set_title(f"{case.label}: NA4 = {case.analysis.residual_kurtosis:.2f}", fontsize=9,
                     loc="left")
        ax.grid(alpha=0.3)
    shafts = {getattr(c, "shaft", "shaft") for c in cases.values()}
    shaft = shafts.pop() if len(shafts) == 1 else "shaft"
    axes[-1, 0].set_xlabel(f"{shaft} angle [deg] (dotted: largest |residual|; shaded: the "
                           "faulted tooth in mesh)")
    axes[-1, 0].set_xlim(0, 360)
    fig.suptitle(f"Time-synchronous average residual over one {shaft} revolution")
    fig.tight_layout()
    return fig


def figure_sideband_energy(cases: Mapping):
    """Synchronous (TSA) sideband energy around each mesh harmonic, per case (log scale)."""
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
    ax.set_ylabel("sum of squared sidebands [(m/s$^2$)$^2$]")
    ax.legend(fontsize=8, frameon=False)
    ax.grid(alpha=0.3, axis="y")
    ax.set_title("Sideband energy (+-1..6 shaft orders, TSA) around each mesh harmonic")
    fig.tight_layout()
    return fig


def figure_indicators(rows: Mapping[str, Mapping[str, float]], names: Sequence[str] = _SHOWN):
    """Bar chart of the condition indicators across cases (log scale)."""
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
    ax.set_title("Condition indicators (TSA over pinion revolutions)")
    fig.tight_layout()
    return fig


# --- tables -------------------------------------------------------------------------------------


def indicator_table(cases: Mapping) -> dict[str, dict[str, float]]:
    """One row of numbers per case: indicators, sideband energy, TVMS and contact figures."""
    rows = {}
    base = cases.get("healthy")
    for name, case in cases.items():
        row = case.analysis.summary()
        if base is not None:
            ref = max(base.analysis.total_sideband_energy, 1e-300)
            row["sideband_energy_db_re_healthy"] = float(
                10 * np.log10(max(case.analysis.total_sideband_energy, 1e-300) / ref))
        k = case.stiffness
        row["tvms_min"] = float(np.min(k.total))
        row["tvms_mean"] = float(k.mean)
        row["tvms_max"] = float(np.max(k.total))
        row["contact_loss_percent"] = 100.0 * case.contact_loss_fraction
        rows[name] = row
    return rows


def _fmt(value) -> str:
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, float) and (value == 0 or 1e-3 <= abs(value) < 1e5):
        return f"{value:.4g}"
    return f"{value:.3e}" if isinstance(value, float) else str(value)


def _md_cell(value) -> str:
    return _fmt(value).replace("|", "\\|")  # a bare pipe would end the cell


def markdown_table(header: Sequence[str], rows: Sequence[Sequence]) -> str:
    """A GitHub-flavoured Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_md_cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def _write_tables(out: Path, rows: Mapping[str, Mapping[str, float]]) -> list[Path]:
    import pandas as pd

    frame = pd.DataFrame(rows).T
    frame.index.name = "case"
    csv_path = out / "indicators.csv"
    frame.to_csv(csv_path, float_format="%.6g")
    md_path = out / "indicators.md"
    cols = list(frame.columns)
    md_path.write_text(markdown_table(["metric", *frame.index],
                                      [[c, *frame[c].tolist()] for c in cols]), encoding="utf-8")
    return [csv_path, md_path]


def _write_data_tables(out: Path, cases: Mapping) -> list[Path]:
    """tvms.csv (one column per case, one pinion revolution) and sidebands.csv (all cases)."""
    import pandas as pd

    paths = []
    same_grid = len({c.stiffness.angle.size for c in cases.values()}) == 1
    if same_grid:
        first = next(iter(cases.values())).stiffness
        frame = pd.DataFrame({f"{n}_N_per_m": c.stiffness.total for n, c in cases.items()},
                             index=pd.Index(np.degrees(first.angle), name="pinion_angle_deg"))
        frame.to_csv(out / "tvms.csv", float_format="%.8g")
        paths.append(out / "tvms.csv")
    tables = []
    for name, case in cases.items():
        table = case.analysis.sidebands.to_pandas()
        table.insert(0, "case", name)
        tables.append(table)
    pd.concat(tables).to_csv(out / "sidebands.csv", index=False, float_format="%.6g")
    paths.append(out / "sidebands.csv")
    return paths


# --- report -------------------------------------------------------------------------------------


def _png(fig) -> bytes:
    buf = _io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    _plt().close(fig)
    return buf.getvalue()


def _html_table(header: Sequence[str], rows: Sequence[Sequence],
                classes: Sequence[str] = ()) -> str:
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = []
    for i, row in enumerate(rows):
        cls = f' class="{classes[i]}"' if i < len(classes) and classes[i] else ""
        cells = "".join(f"<td>{html.escape(_fmt(v))}</td>" for v in row)
        body.append(f"<tr{cls}>{cells}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def claims_rows(claims) -> list[list[str]]:
    """``[case, claim, measured, verdict]`` per claim (terminal, Markdown and HTML tables)."""
    return [[c.case, c.statement, c.measured, c.verdict] for c in claims]


def _parameters(case) -> list[list[str]]:
    rows = []
    system = case.system
    for gear_name in ("pinion", "gear"):
        gear = getattr(system.pair, gear_name)
        for f in dataclasses.fields(gear):
            value = getattr(gear, f.name)
            if dataclasses.is_dataclass(value):
                value = ", ".join(f"{g.name}={getattr(value, g.name)!r}"
                                  for g in dataclasses.fields(value))
            rows.append([f"gears.{gear_name}.{f.name}", str(value)])
    rows.append(["gears.center_distance [m]", f"{system.pair.center_distance:.6g}"])
    rows.append(["contact ratio", f"{system.pair.contact_ratio:.4f}"])
    for f in dataclasses.fields(system):
        if f.name == "pair" or not f.init:
            continue
        rows.append([f"system.{f.name}", str(getattr(system, f.name))])
    sim = case.config.simulation
    for f in dataclasses.fields(sim):
        rows.append([f"simulation.{f.name}", str(getattr(sim, f.name))])
    return rows


_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.8em}
table{border-collapse:collapse;margin:.8em 0;font-size:.85em}
td,th{border:1px solid #ccc;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#f3f3f3}tr.holds td:last-child{background:#e3f5e1;font-weight:600}
tr.fails td:last-child{background:#fbe3e1;font-weight:600}img{max-width:100%;margin:.5em 0}
code{background:#f5f5f5;padding:0 .2em}.note{color:#555;font-size:.9em}
"""


def write_report(path: Path, *, title: str, intro: str, claims=None,
                 figures: Sequence[tuple[str, bytes, str]] = (),
                 tables: Sequence[tuple[str, str]] = (), files: Sequence[str] = ()) -> Path:
    """Write one self-contained HTML page: intro, claims, tables (HTML) and base64 figures."""
    from geardyn import __version__

    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
             f"<style>{_CSS}</style></head><body><h1>{html.escape(title)}</h1>",
             f"<p class='note'>geardyn {html.escape(__version__)}, "
             f"{_dt.datetime.now(_dt.UTC):%Y-%m-%d %H:%M UTC}</p>", intro]
    if claims:
        parts.append("<h2>The seed's claims, checked</h2>")
        parts.append(_html_table(["case", "claim", "measured", "verdict"], claims_rows(claims),
                                 ["holds" if c.holds else "fails" for c in claims]))
    for heading, png, caption in figures:
        data = base64.b64encode(png).decode("ascii")
        parts.append(f"<h2>{html.escape(heading)}</h2><img alt='{html.escape(heading)}' "
                     f"src='data:image/png;base64,{data}'>"
                     f"<p class='note'>{html.escape(caption)}</p>")
    for heading, table_html in tables:
        parts.append(f"<h2>{html.escape(heading)}</h2>{table_html}")
    if files:
        parts.append("<h2>Files</h2><ul>" + "".join(f"<li><code>{html.escape(f)}</code></li>"
                                                   for f in files) + "</ul>")
    parts.append("</body></html>")
    path.write_text("\n".join(parts), encoding="utf-8")
    return path


def _sideband_rows(cases: Mapping, harmonic: int = 2) -> list[list]:
    """Rows ``[label, level per case]`` for the lines around one mesh harmonic [dB re it]."""
    first = next(iter(cases.values())).analysis.sidebands
    pick = first.harmonic == harmonic
    rows = []
    for order, freq in zip(first.order[pick], first.expected_hz[pick], strict=True):
        label = f"{harmonic} f_m {'+' if order >= 0 else '-'} {abs(order)} f_p ({freq:g} Hz)"
        levels = []
        for case in cases.values():
            tab = case.analysis.sidebands
            sel = (tab.harmonic == harmonic) & (tab.order == order)
            levels.append(float(tab.relative_db[sel][0]))
        rows.append([label, *levels])
    return rows


def write_case_signals(out: Path, cases: Mapping) -> list[Path]:
    """One NetCDF signal file per case, with its config and key frequencies as metadata."""
    from geardyn.io import write_signal

    paths = []
    for name, case in cases.items():
        pair = case.system.pair
        attrs = {
            "shaft": case.shaft,  # the shaft the analysis follows (TSA, sidebands)
            "shaft_frequency_hz": case.shaft_hz,
            "teeth": case.teeth,
            "mesh_frequency_hz": case.shaft_hz * case.teeth,
            "pinion_speed_rpm": case.system.pinion_speed_rpm,
            "pinion_teeth": pair.pinion.teeth,
            "gear_teeth": pair.gear.teeth,
            "sensor": (f"{case.config.simulation.sensor_quantity} at the "
                       f"{case.config.simulation.sensor_location} bearing, "
                       f"{case.config.simulation.sensor_direction_deg or 90.0:g} deg from the "
                       "friction direction (90 = line of action)"),
            "faults": "; ".join(_fault_text(f) for f in case.faults) or "none",
            "config_toml": case.config.to_toml(),
        }
        sim = case.config.simulation
        quantity = sim.sensor_quantity
        paths.append(write_signal(out / f"{name}.nc", case.signal, case.fs, case=name,
                                  name=quantity, units=sim.units,
                                  long_name=f"{sim.sensor_location} bearing {quantity}",
                                  attrs=attrs, companions=case.companions,
                                  time_start=case.time_start))
    return paths


def _fault_text(fault) -> str:
    from geardyn.faults import format_fault

    return format_fault(fault)


def _model_name(study) -> str:
    """The stiffness model of a study's records (``"pe"`` or ``"fe"``)."""
    return str(getattr(next(iter(study.cases.values())).stiffness, "model", "pe"))


def figure_stiffness_models(studies: Mapping):
    """Per seed case, the TVMS of each stiffness model overlaid over four mesh periods around
    the faulted tooth's meshes (``studies``: {model name: Study} of the same cases)."""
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


def write_study_outputs(study, out: Path, compare: Mapping | None = None) -> dict[str, Path]:
    """Everything the demo writes: figures, tables, signals and ``report.html``; returns paths.

    ``compare``: {model name: Study} of the same cases under other stiffness models; the report
    then adds the TVMS of every model overlaid (``tvms_models.png``) and each model's claims
    (``claims_<model>.md``).
    """
    out = Path(out)
    (out / "signals").mkdir(parents=True, exist_ok=True)
    cases = study.cases
    rows = indicator_table(cases)
    written: dict[str, Path] = {}
    figures = [
        ("Mesh stiffness", figure_tvms(cases), "tvms.png",
         "Healthy (grey) against each fault; the shaded band is the faulted tooth's mesh period."),
        ("Waveforms", figure_waveforms(cases), "waveforms.png",
         "Acceleration over four pinion revolutions (dotted lines: one revolution = 1/f_p)."),
        ("Spectra", figure_spectra(cases), "spectra.png",
         "Dashed: mesh harmonics k f_m; triangles: the +-1..6 f_p sidebands read by the analysis."),
        ("Zoom around 2 f_m", figure_zoom(cases), "zoom_2fm.png",
         "Flat-top spectrum around the second mesh harmonic, in dB re that harmonic."),
        ("Sideband energy per harmonic", figure_sideband_energy(cases), "sideband_energy.png",
         "The seed: crack sidebands strongest around 2 f_m; pit much weaker than crack."),
        ("TSA residual", figure_tsa(cases), "tsa_residual.png",
         "Average over pinion revolutions with the mesh harmonics removed."),
        ("Indicators", figure_indicators(rows), "indicators.png",
         "Condition indicators on the TSA (see the table)."),
    ]
    embedded = []
    for heading, fig, filename, caption in figures:
        png = _png(fig)
        (out / filename).write_bytes(png)
        written[filename] = out / filename
        embedded.append((heading, png, caption))
    for p in _write_tables(out, rows):
        written[p.name] = p
    for p in _write_data_tables(out, cases):
        written[p.name] = p
    for p in write_case_signals(out / "signals", cases):
        written[f"signals/{p.name}"] = p
    (out / "claims.md").write_text(
        markdown_table(["case", "claim", "measured", "verdict"], claims_rows(study.claims)),
        encoding="utf-8")
    written["claims.md"] = out / "claims.md"

    metrics = list(next(iter(rows.values())))
    table = _html_table(["metric", *rows], [[m, *(rows[c][m] for c in rows)] for m in metrics])
    first = next(iter(cases.values()))
    params = _html_table(["parameter", "value"], _parameters(first))
    faults = _html_table(["case", "faults"],
                         [[n, "; ".join(_fault_text(f) for f in c.faults) or "none"]
                          for n, c in cases.items()])
    side = _sideband_rows(cases, harmonic=2)
    side_table = _html_table(["line", *cases], side)
    from geardyn.study import CLAIM_THRESHOLDS

    thresholds = _html_table(["threshold", "value"], [[k, v] for k, v in CLAIM_THRESHOLDS.items()])
    timing = _html_table(["case", "tvms [s]", "dynamics [s]", "analysis [s]"],
                         [[n, c.timings.get("tvms", 0.0), c.timings.get("dynamics", 0.0),
                           c.timings.get("analysis", 0.0)] for n, c in cases.items()])
    intro = (
        "<p>The seed study on the reference rig (23/84 teeth, m = 2 mm, pinion at "
        f"{first.system.pinion_speed_rpm:g} rpm: f_p = {first.shaft_hz:g} Hz, f_m = "
        f"{first.shaft_hz * first.teeth:g} Hz): healthy pair, root crack, "
        f"surface pit and missing tooth on pinion tooth 0; {study.duration:g} s of signal per case "
        f"at {first.fs:g} Hz, sensor: {html.escape(first.config.simulation.sensor_location)}, "
        f"tooth contact: {html.escape(str(getattr(first.system, 'contact', 'geometric')))}; "
        f"whole study in {study.wall_time:.1f} s. "
        f"<b>{sum(c.holds for c in study.claims)} of {len(study.claims)} claims hold.</b></p>"
        "<p class='note'>Verdicts use fixed thresholds that read the seed's words; they are listed "
        "under <code>geardyn.study.CLAIM_THRESHOLDS</code> (table below) and in docs/cli.md. A "
        "claim that does not hold is reported as such.</p>"
        "<p class='note'>Reproduce: "
        f"<code>geardyn demo --duration {study.duration:g} --out DIR</code>; "
        "the signals are in <code>signals/*.nc</code> with their full config as metadata.</p>")
    extra_tables = []
    if compare:
        studies = {_model_name(study): study, **dict(compare)}
        png = _png(figure_stiffness_models(studies))
        (out / "tvms_models.png").write_bytes(png)
        written["tvms_models.png"] = out / "tvms_models.png"
        embedded.insert(0, ("Mesh stiffness by model", png,
                            "PE: potential-energy teeth, independent pairs (the seed's model); "
                            "FE: plane FE of each whole gear, coupled load sharing."))
        for model, other in studies.items():
            name = f"claims_{model}.md"
            (out / name).write_text(markdown_table(["case", "claim", "measured", "verdict"],
                                                   claims_rows(other.claims)), encoding="utf-8")
            written[name] = out / name
            held = sum(c.holds for c in other.claims)
            extra_tables.append((f"Claims with the {model.upper()} stiffness model "
                                 f"({held} of {len(other.claims)} hold)",
                                 _html_table(["case", "claim", "measured", "verdict"],
                                             claims_rows(other.claims),
                                             ["holds" if c.holds else "fails"
                                              for c in other.claims])))
        intro += ("<p>Stiffness models compared: " + ", ".join(
            f"{m.upper()} {sum(c.holds for c in st.claims)} of {len(st.claims)} claims hold"
            for m, st in studies.items()) + " (the claims above are the "
            f"{_model_name(study).upper()} study's; each model's table below).</p>")
    if study.warnings:
        intro += ("<p><b>Warnings raised by the model:</b></p><ul>"
                  + "".join(f"<li>{html.escape(w)}</li>" for w in study.warnings) + "</ul>")
    files = sorted(written)
    report = write_report(
        out / "report.html", title="geardyn: the seed study", intro=intro, claims=study.claims,
        figures=embedded,
        tables=[*extra_tables,
                ("Sidebands around 2 f_m (flat-top, dB re the harmonic)", side_table),
                ("Indicators", table), ("Claim thresholds", thresholds), ("Parameters", params),
                ("Faults", faults), ("Timing", timing)],
        files=[*files, "report.html"])
    written["report.html"] = report
    return written
