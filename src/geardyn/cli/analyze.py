"""`geardyn analyze SIGNAL_FILE`: the signal analysis of geardyn on a saved or measured signal."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace
from typing import Annotated

import typer

from geardyn._errors import GearDesignError
from geardyn.cli._app import QUIET_OPTION, app, make_console


@app.command()
def analyze(
    signal_file: Annotated[
        Path, typer.Argument(help="A geardyn .nc signal file, or a CSV with a header row.")
    ],
    fs: float | None = typer.Option(
        None, "--fs", min=0.0, help="Sampling rate [Hz] (default: from the file)."
    ),
    shaft_hz: float | None = typer.Option(
        None,
        "--shaft-hz",
        min=0.0,
        help="Shaft frequency [Hz] (default: the file's shaft_frequency_hz).",
    ),
    teeth: int | None = typer.Option(
        None, "--teeth", min=1, help="Teeth on that shaft (default: the file's teeth attribute)."
    ),
    column: str | None = typer.Option(
        None, "--column", "-c", help="Variable or CSV column to analyse."
    ),
    tacho: str | None = typer.Option(
        None, "--tacho", help="Once-per-revolution pulse column/variable: TSA follows its speed."
    ),
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="Also write figures and CSV tables here.")
    ] = None,
    quiet: bool = QUIET_OPTION,
) -> None:
    """Spectrum, f_p sidebands, TSA and condition indicators of one signal.

    Metadata (fs, shaft frequency, teeth) are read from a geardyn .nc file; for a CSV give
    --shaft-hz (or --tacho, a once-per-revolution pulse column) and --teeth, and --fs unless
    the CSV has a time column. With --out, writes
    <stem>_indicators.csv, <stem>_sidebands.csv, <stem>_spectrum.png, <stem>_zoom_2fm.png,
    <stem>_tsa.png and <stem>_waveform.png.

    Examples:

        geardyn analyze runs/crack.nc

        geardyn analyze measured.csv --shaft-hz 30 --teeth 23 --out analysis

        geardyn analyze accel.csv --fs 51200 --shaft-hz 29.8 --teeth 23 --column ch2

        geardyn analyze rig.csv --teeth 23 --tacho keyphasor   (speed from the tacho)
    """
    from geardyn.cli.simulate import print_summary
    from geardyn.io import read_signal
    from geardyn.study import analyze_signal

    console = make_console(quiet)
    record = read_signal(signal_file, fs=fs, column=column)
    pulses = None
    if tacho is not None:
        from geardyn._validate import suggest

        if tacho not in record.companions:
            names = sorted(record.companions)
            raise GearDesignError(
                f"--tacho must name another column of {signal_file.name}: one of "
                f"{', '.join(map(repr, names)) or 'none'}; got {tacho!r}{suggest(tacho, names)}"
            )
        pulses = record.companions[tacho]
    shaft = shaft_hz if shaft_hz is not None else record.attrs.get("shaft_frequency_hz")
    if shaft is None and pulses is None:
        raise GearDesignError(
            f"--shaft-hz is required: {signal_file.name} has no shaft_frequency_hz attribute"
        )
    z = teeth if teeth is not None else record.attrs.get("teeth", record.attrs.get("pinion_teeth"))
    if z is None:
        raise GearDesignError(f"--teeth is required: {signal_file.name} has no teeth attribute")
    time_start = float(record.attrs.get("time_start", 0.0))
    analysis = analyze_signal(record.values, record.fs, None if shaft is None else float(shaft),
                              int(z), time_start=time_start, tacho=pulses)
    case = record.attrs.get("case") or signal_file.stem
    print_summary(
        console,
        analysis,
        f"{case}: {record.name} [{record.units or '?'}], {record.fs:g} Hz, {record.duration:.3g} s",
    )
    if out is not None:
        written = _write(out, signal_file.stem, record, analysis, time_start)
        console.print(f"Wrote {', '.join(str(p) for p in written)}.", markup=False)


def _write(out: Path, stem: str, record, analysis, time_start: float) -> list[Path]:
    import pandas as pd

    from geardyn.report import _png, figure_spectra, figure_tsa, figure_waveforms, figure_zoom

    out.mkdir(parents=True, exist_ok=True)
    ind = out / f"{stem}_indicators.csv"
    summary = analysis.summary()
    pd.Series(summary, name="value").rename_axis("indicator").to_csv(ind, float_format="%.6g")
    side = out / f"{stem}_sidebands.csv"
    analysis.sidebands.to_pandas().to_csv(side, index=False, float_format="%.6g")
    # The figure helpers take "cases": a signal with its analysis is enough for these four.
    case = SimpleNamespace(
        analysis=analysis,
        label=record.attrs.get("case") or stem,
        signal=record.values,
        fs=record.fs,
        time_start=time_start,
        units=record.units,
    )
    cases = {stem: case}
    paths = [ind, side]
    for fig, suffix in (
        (figure_spectra(cases), "spectrum"),
        (figure_zoom(cases), "zoom_2fm"),
        (figure_tsa(cases), "tsa"),
        (figure_waveforms(cases), "waveform"),
    ):
        path = out / f"{stem}_{suffix}.png"
        path.write_bytes(_png(fig))
        paths.append(path)
    return paths
