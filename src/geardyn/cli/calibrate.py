"""`geardyn calibrate MEASURED --config RIG.toml`: fit a rig to a measured healthy signal."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Annotated

import typer

from geardyn._errors import GearDesignError
from geardyn.cli._app import QUIET_OPTION, app, make_console


def read_measured(path: Path, channel: str | None, fs: float | None):
    """(signal, fs, name) of a measured file: ``geardyn.io.read_signal`` (MATLAB, CSV, NetCDF,
    WAV...)."""
    from geardyn.io import read_signal

    record = read_signal(path, fs=fs, column=channel)
    return record.values, record.fs, record.name


def _header(config: Path) -> list[str]:
    """The rig config's leading comment lines (where it states its assumptions and sources)."""
    lines = []
    for line in config.read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        lines.append(line)
    return lines


@app.command()
def calibrate(
    measured: Annotated[Path, typer.Argument(help="Measured healthy signal (MATLAB .mat, CSV, "
                                                  "NetCDF, WAV...).", metavar="MEASURED")],
    config: Annotated[Path, typer.Option("--config", "-c", help="The rig: a simulate config "
                                         "with a [calibration] table (see docs/measurement.md).",
                                         metavar="RIG.toml")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder to write into (created).")
                   ] = Path("."),
    channel: str | None = typer.Option(None, "--channel", help="Variable or column of the "
                                       "measured file (default: its main signal)."),
    # no typer min= on --fs: NaN passes it with a wrong message; checked below
    fs: float | None = typer.Option(None, "--fs", help="Sampling rate [Hz] if the file "
                                    "does not state it."),
    samples: int | None = typer.Option(None, "--samples", min=0,
                                       help="Override calibration.samples (global start)."),
    generations: int | None = typer.Option(None, "--generations", min=0,
                                           help="Override calibration.generations."),
    max_evaluations: int | None = typer.Option(None, "--max-evaluations", min=1,
                                               help="Override calibration.max_evaluations."),
    plots: bool = typer.Option(True, "--plots/--no-plots", help="Write the figure."),
    quiet: bool = QUIET_OPTION,
) -> None:
    """Fit the [calibration] parameters of RIG.toml so that the simulated sensor signal meets
    MEASURED: levels of the mesh harmonics (re the largest) and of their first shaft
    sidebands, in dB.

    Writes OUT/<rig>_fitted.toml (the rig with the fitted values: a config that simulate,
    dataset specs and studies take as their base; its header records this command),
    OUT/<rig>_calibration.csv (features and residuals before/after), OUT/<rig>_calibration.txt
    (fitted values, identifiability statement, cost) and OUT/<rig>_calibration.png.

    Examples:

        geardyn calibrate ../shared/data/measured/gear0/Chan12.mat \
            --config examples/gear0_rig.toml --out examples

        geardyn calibrate rig.csv --fs 25600 --config my_rig.toml --samples 20 --out fit
    """
    from geardyn import __version__
    from geardyn._validate import require_in_range
    from geardyn.calibration import Rig, simulated_features
    from geardyn.calibration import calibrate as run_calibration
    from geardyn.calibration.settings import fitted_tables, parse_calibration
    from geardyn.cli._paths import output_folder
    from geardyn.config import dump_toml, parse_simulation_config, read_toml

    console = make_console(quiet)
    if fs is not None:
        require_in_range("--fs", fs, 0.0, 1e8, low_open=True)
    output_folder(out, create=False)  # refused now, not after minutes of fitting
    tables = read_toml(config)
    if "calibration" not in tables:
        raise GearDesignError(f"{config.name}: a [calibration] table with "
                              f"[[calibration.parameters]] is required")
    settings = parse_calibration(tables["calibration"], config.name)
    rig_tables = {k: v for k, v in tables.items() if k != "calibration"}
    base = parse_simulation_config(rig_tables, source=config.name).scenario()
    signal, rate, name = read_measured(measured, channel, fs)
    options = settings.options()
    if samples is not None:
        options["samples"] = samples
    if max_evaluations is not None:
        options["max_evaluations"] = max_evaluations
    if generations is not None:
        options["generations"] = generations
    # the config's scenario is the rest of every simulation: its stiffness model, faults,
    # sensor quantity and sensor path apply (calibration.simulated_features)
    rig = Rig(base.system, base.sensor.direction_deg)
    console.print(f"calibrating {config.name} on {measured.name} ({signal.size} samples at "
                  f"{rate:g} Hz): {len(settings.parameters)} parameters, "
                  f"{options['samples']} start points", markup=False)
    t0 = time.perf_counter()
    result = run_calibration(signal, rig, settings.parameters, fs=rate, scenario=base,
                             progress=not quiet, **options)
    wall = time.perf_counter() - t0
    output_folder(out)
    stem = config.stem
    command = "geardyn calibrate " + " ".join(sys.argv[2:] if sys.argv[1:2] == ["calibrate"]
                                              else [str(measured), "--config", str(config),
                                                    "--out", str(out)])
    table = result.table()
    header = [
        f"# Fitted by geardyn {__version__}: {command}",
        f"# from {stem}.toml on the measured record {measured.name} ({name}); "
        f"{result.evaluations} simulations in {wall:.0f} s.",
        "# Residual per feature (simulated - measured) [dB], before -> after:",
        *[f"#   {n}: {b:+.1f} -> {a:+.1f}" for n, b, a in
          zip(table.index, table["residual_before_db"], table["residual_after_db"],
              strict=True)],
        "# Identifiability (1 dB feature scatter):",
        *[f"#   {line}" for line in result.identifiability().splitlines()],
        "#",
        *_header(config),
    ]
    fitted_file = out / f"{stem}_fitted.toml"
    fitted_file.write_text("\n".join(header) + "\n\n" + dump_toml(fitted_tables(rig_tables,
                                                                               result)))
    table.to_csv(out / f"{stem}_calibration.csv")
    report = [f"calibration of {config.name} on {measured.name}: {result.evaluations} "
              f"simulations, {wall:.1f} s", "", "fitted values:"]
    for p, before, after in zip(result.parameters, result.initial, result.fitted, strict=True):
        report.append(f"  {p.name}: {before:.5g} -> {after:.5g}  (bounds {p.low:g} .. "
                      f"{p.high:g})")
    report += ["", "identifiability:", result.identifiability(), "", table.round(2).to_string()]
    (out / f"{stem}_calibration.txt").write_text("\n".join(report) + "\n")
    written = [fitted_file, out / f"{stem}_calibration.csv", out / f"{stem}_calibration.txt"]
    if plots:
        from geardyn.plots.calibration import plot_calibration

        harmonics, sidebands = options["harmonics"], options["sideband_harmonics"]
        before = simulated_features(rig, rate, harmonics=harmonics,
                                    sideband_harmonics=sidebands, scenario=base)[1]
        after = simulated_features(result.rig, rate, harmonics=harmonics,
                                   sideband_harmonics=sidebands, scenario=base)[1]
        source = " ".join(line.lstrip("# ").strip() for line in _header(config)[:3])
        fig = plot_calibration(result, signal, rate, before, after,
                               title=f"{config.name} on {measured.name}: before and after",
                               note=f"measured: {measured.name}. {source}"[:200])
        fig.savefig(out / f"{stem}_calibration.png", dpi=120)
        written.append(out / f"{stem}_calibration.png")
    console.print(table.round(2).to_string(), markup=False)
    console.print(result.identifiability(), markup=False)
    console.print(f"Wrote {', '.join(map(str, written))} ({wall:.1f} s).", markup=False)
