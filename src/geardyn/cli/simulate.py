"""`geardyn simulate CONFIG.toml`: one simulation from a config file, saved with its analysis."""

from __future__ import annotations

import dataclasses
import html
import time
from pathlib import Path
from typing import Annotated

import typer

from geardyn._errors import GearDesignError
from geardyn.cli._app import QUIET_OPTION, app, make_console


def print_summary(console, analysis, title: str) -> None:
    """Indicators and mesh-harmonic/sideband figures of one analysis, as two small tables."""
    from rich.markup import escape
    from rich.table import Table

    table = Table(title=escape(title))
    table.add_column("indicator")
    table.add_column("value", justify="right")
    for name, value in analysis.indicators.items():
        table.add_row(name, f"{value:.4g}")
    table.add_row("signal rms", f"{analysis.rms:.4g}")
    table.add_row("signal peak", f"{analysis.peak:.4g}")
    table.add_row("mesh power fraction", f"{analysis.mesh_power_fraction:.3f}")
    console.print(table)
    lines = Table(
        title=f"mesh harmonics (f_m = {analysis.mesh_hz:g} Hz) and sidebands at "
        f"+-1..6 x {analysis.shaft_hz:.4g} Hz (shaft)"
    )
    for col in ("harmonic", "frequency [Hz]", "amplitude", "sideband energy", "SER"):
        lines.add_column(escape(col), justify="right")
    ser = analysis.sidebands.ser
    for i, h in enumerate(analysis.harmonics):
        lines.add_row(
            str(h),
            f"{h * analysis.mesh_hz:g}",
            f"{analysis.harmonic_amplitude[i]:.4g}",
            f"{analysis.sideband_energy[i]:.4g}",
            f"{ser[i]:.3f}",
        )
    console.print(lines)


@app.command()
def simulate(
    configs: Annotated[
        list[Path],
        typer.Argument(
            help="TOML config(s) (see docs/cli.md; an empty file = the healthy reference rig).",
            metavar="CONFIG.toml",
        ),
    ],
    out: Annotated[
        Path, typer.Option("--out", "-o", help="Folder to write into (created).")
    ] = Path("."),
    # no typer min=: NaN passes it with a wrong message; the config schema checks the values
    duration: float | None = typer.Option(
        None, "--duration", "-d", help="Override simulation.duration [s]."
    ),
    fs: float | None = typer.Option(None, "--fs", help="Override simulation.fs [Hz]."),
    snr_db: float | None = typer.Option(None, "--snr-db", help="Override simulation.snr_db [dB]."),
    model: str | None = typer.Option(
        None, "--model", help="Override stiffness.model: 'pe' (potential energy, the seed's) or "
        "'fe' (plane FE, coupled load sharing; first build of a design ~30 s, then cached)."),
    csv: bool = typer.Option(
        False, "--csv", help="Also write the signal as CSV (time, acceleration)."
    ),
    plots: bool = typer.Option(True, "--plots/--no-plots", help="Write figures and report.html."),
    quiet: bool = QUIET_OPTION,
) -> None:
    """Simulate gear pairs from TOML configs and save each signal with its analysis.

    All configs are checked before the first simulation starts. For each, writes
    OUT/<name>.nc (NetCDF-3: the sensor signal, mesh force, transmission error, contact loss,
    with fs, case, frequencies and the full config as attributes), and unless --no-plots
    <name>_tvms.png, <name>_waveform.png, <name>_spectrum.png, <name>_zoom_2fm.png,
    <name>_tsa.png and <name>_report.html; <name> is the config file's stem.

    Examples:

        geardyn simulate examples/crack.toml --out runs

        geardyn simulate my_rig.toml --duration 2 --snr-db 20 --csv --out runs

        geardyn simulate examples/*.toml --duration 0.5 --no-plots --out runs
    """
    from geardyn.case import run_case
    from geardyn.cli._paths import output_folder
    from geardyn.config import load_simulation_config, parse_simulation_config

    console = make_console(quiet)
    options = {"duration": duration, "fs": fs, "snr_db": snr_db}
    overrides = {k: v for k, v in options.items() if v is not None}
    given = " ".join(f"--{k.replace('_', '-')} {v!r}" for k, v in overrides.items())
    if model is not None:
        given = f"{given} --model {model!r}".strip()
    output_folder(out, create=False)
    stems = [c.stem for c in configs]
    if len(set(stems)) != len(stems):
        raise GearDesignError(f"configs must have distinct file names (outputs are named after "
                              f"them); got {', '.join(map(str, configs))}")
    loaded = []
    for config in configs:  # every config and spec checked before any simulation starts
        cfg = load_simulation_config(config)
        if overrides or model is not None:  # re-validated through the schema (its limits)
            data = cfg.to_dict()
            data["simulation"] = {**data.get("simulation", {}), **overrides}
            if model is not None:
                data["stiffness"] = {**data.get("stiffness", {}), "model": model}
            cfg = dataclasses.replace(
                parse_simulation_config(data, source=f"{cfg.source} with {given}"),
                source=cfg.source,
            )
        # the whole Scenario, so that its checks (a chain part the record cannot hold, a
        # housing sensor without a housing) refuse the config now, not after its simulation
        scenario = cfg.scenario()
        _require_analysable(cfg, scenario.system, "--duration" if duration is not None else None,
                            scenario.faults)
        loaded.append((config.stem, cfg))
    from geardyn.cli.demo import progress_bar

    output_folder(out)
    for name, cfg in loaded:
        t0 = time.perf_counter()
        bar, _, progress = progress_bar(console, 3, "starting")
        with bar:
            case = run_case(name, cfg, label=name, progress=progress)
        written = _write_outputs(case, out, csv=csv, plots=plots)
        a = case.analysis
        print_summary(console, a, f"{name}: {case.fs:g} Hz, {a.rms:.4g} {case.units} rms")
        console.print(
            f"Wrote {', '.join(str(p) for p in written)} in {time.perf_counter() - t0:.1f} s.",
            markup=False,
        )


def _require_analysable(cfg, system, option: str | None, faults=()) -> None:
    """Refuse, before simulating, a record too short for the analysis that follows it.

    The analysis follows the pinion, or the gear when every fault is on the gear
    (``study.analysis_shaft``). It starts on that shaft's first revolution boundary after the
    record's start (``settle``; the default settle is whole pinion revolutions, so up to one
    gear revolution before the gear's); from there its sidebands need ``BINS_PER_SIDEBAND``
    shaft revolutions (bins between neighbouring sidebands) and its TSA 2.
    """
    import math

    from geardyn.case import analysis_shaft
    from geardyn.signals.sidebands import BINS_PER_SIDEBAND

    settings = cfg.simulation
    if system.pinion_torque < 1e-6:  # the response scales with the load: none, no vibration
        raise GearDesignError(
            f"{cfg.source}: operation.pinion_torque must be >= 1e-06 N m for the analysis (an "
            f"unloaded pair does not vibrate: its signal is zero); got {system.pinion_torque!r}")
    shaft = analysis_shaft(faults)
    pair = system.pair
    shaft_hz = system.pinion_speed_rpm / 60.0
    if shaft == "gear":
        shaft_hz *= pair.pinion.teeth / pair.gear.teeth
    if settings.settle is None:
        # whole pinion revolutions: the pinion is on a boundary, the gear within one of its own
        wait = 0.0 if shaft == "pinion" else 1.0 / shaft_hz
    else:
        settle = settings.settle
        wait = (math.ceil(settle * shaft_hz - 1e-9) - settle * shaft_hz) / shaft_hz
    revolutions = max(2, BINS_PER_SIDEBAND)
    needed = wait + revolutions / shaft_hz
    if settings.duration < needed * (1.0 - 1e-9):
        name = f"{option} (simulation.duration)" if option else f"{cfg.source}: simulation.duration"
        late = (" (up to one revolution after the settle)" if wait and settings.settle is None
                else "")
        raise GearDesignError(
            f"{name} must be >= {needed:.4g} s: the analysis needs {revolutions} {shaft} shaft "
            f"revolutions at {shaft_hz:.4g} Hz (pinion_speed_rpm = "
            f"{system.pinion_speed_rpm:g}) after the first revolution boundary{late}; got "
            f"{settings.duration!r}")


def _write_outputs(case, out: Path, *, csv: bool, plots: bool) -> list[Path]:
    from geardyn.io import write_signal_csv
    from geardyn.report import write_case_signals

    name = case.name
    written = write_case_signals(out, {name: case})
    if csv:
        written.append(
            write_signal_csv(out / f"{name}.csv", case.signal, case.fs, time_start=case.time_start)
        )
    if plots:
        written += _write_figures(case, out)
    return written


def healthy_stiffness(case):
    """The grey curve of a faulted case's stiffness figure: its pair without the faults, by the
    case's own stiffness model and options (an FE case against a PE curve would show the
    models' difference as if the fault made it); None for a healthy case."""
    from geardyn.scenario import Scenario, StiffnessOptions, scenario_stiffness

    if not case.faults:
        return None
    return scenario_stiffness(Scenario(system=case.system,
                                       stiffness=StiffnessOptions(**case.config.stiffness)))


def _write_figures(case, out: Path) -> list[Path]:
    from geardyn.plots import (
        figure_spectra,
        figure_tsa,
        figure_tvms,
        figure_waveforms,
        figure_zoom,
    )
    from geardyn.report import indicator_table, write_report
    from geardyn.report.page import html_table, png
    from geardyn.report.tables import parameter_rows

    name = case.name
    cases = {name: case}
    figs = [
        ("Mesh stiffness", figure_tvms(cases, healthy=healthy_stiffness(case)), "tvms"),
        ("Waveform", figure_waveforms(cases), "waveform"),
        ("Spectrum", figure_spectra(cases), "spectrum"),
        ("Zoom around 2 f_m", figure_zoom(cases), "zoom_2fm"),
        ("TSA residual", figure_tsa(cases), "tsa"),
    ]
    paths, embedded = [], []
    for heading, fig, suffix in figs:
        data = png(fig)
        path = out / f"{name}_{suffix}.png"
        path.write_bytes(data)
        paths.append(path)
        embedded.append((heading, data, ""))
    row = indicator_table(cases)[name]
    tables = [
        ("Indicators", html_table(["metric", name], [[k, v] for k, v in row.items()])),
        ("Parameters", html_table(["parameter", "value"], parameter_rows(case))),
        ("Config", f"<pre>{html.escape(case.config.to_toml())}</pre>"),
    ]
    paths.append(
        write_report(
            out / f"{name}_report.html",
            title=f"geardyn simulate: {name}",
            intro="",
            figures=embedded,
            tables=tables,
        )
    )
    return paths
