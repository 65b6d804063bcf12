"""`geardyn analyze FILE...`: the signal analysis of geardyn on saved or measured recordings."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace
from typing import Annotated

import typer

from geardyn._errors import GearDesignError
from geardyn.cli._app import QUIET_OPTION, app, make_console


@app.command()
def analyze(
    signal_files: Annotated[
        list[Path],
        typer.Argument(help="Recordings: .mat (v5, v7.3), .h5, .wav, .nc, CSV/TSV/text (.gz).",
                       metavar="FILE..."),
    ],
    fs: float | None = typer.Option(
        None, "--fs", min=0.0, help="Sampling rate [Hz] (default: from the file; refused when "
        "the file states another)."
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
    channel: list[str] | None = typer.Option(
        None, "--channel", "--column", "-c",
        help="Channel to analyse: name or index (repeatable), or 'all'. Needed when the file "
        "has several.",
    ),
    tacho: str | None = typer.Option(
        None, "--tacho", help="Once-per-revolution pulse channel: TSA follows its speed."
    ),
    encoding: str = typer.Option(
        "utf-8-sig", "--encoding", help="Text encoding of a CSV/TSV file (e.g. latin-1)."
    ),
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="Also write figures and CSV tables here.")
    ] = None,
    quiet: bool = QUIET_OPTION,
) -> None:
    """Spectrum, f_p sidebands, TSA and condition indicators of recorded signals.

    Metadata (fs, shaft frequency, teeth) are read from a geardyn .nc file; a measured file
    gives its rate (MATLAB header SampFreq, WAV header, a time column), and --shaft-hz (or
    --tacho, a once-per-revolution pulse channel) and --teeth are given. Each file is read once
    for all its channels. With --out, writes <stem>[_<channel>]_indicators.csv,
    _sidebands.csv, _spectrum.png, _zoom_2fm.png, _tsa.png and _waveform.png (the channel in
    the name unless it is the file's only or main signal).

    Examples:

        geardyn analyze runs/crack.nc

        geardyn analyze measured.csv --shaft-hz 30 --teeth 23 --out analysis

        geardyn analyze accel.tsv --fs 51200 --shaft-hz 29.8 --teeth 23 --channel ch2

        geardyn analyze rig.csv --teeth 23 --tacho keyphasor   (speed from the tacho)
    """
    from geardyn.cli._paths import output_folder
    from geardyn.io import read_recording

    console = make_console(quiet)
    if out is not None:
        output_folder(out, create=False)  # refused before any file is read
    if tacho is not None and shaft_hz is not None:
        raise GearDesignError(
            f"give either --tacho or --shaft-hz, not both: the tacho measures the speed "
            f"(got --tacho {tacho!r} and --shaft-hz {shaft_hz:g})"
        )
    # Read and check every file before analysing the first one.
    jobs = []
    for path in signal_files:
        recording = read_recording(path, fs=fs, encoding=encoding)
        jobs.append((recording, _plan(recording, channel, tacho)))
    for recording, (names, pulses) in jobs:
        for note in recording.notes:
            console.print(f"{recording.source.name}: {note}", markup=False, style="dim")
        n_candidates = len(recording.names) - (pulses is not None)
        for name in names:
            stem = _stem(recording, name, len(names), n_candidates)
            _analyze_one(console, recording, name, pulses, shaft_hz, teeth, out, stem)


def _plan(recording, channel, tacho):
    """(channels to analyse, tacho name or None) for one file, refused before any analysis."""
    pulses = None
    names = list(recording.names)
    if tacho is not None:
        from geardyn._validate import suggest

        if tacho not in recording.data:
            raise GearDesignError(
                f"--tacho must name another channel of {recording.source.name}: one of "
                f"{', '.join(map(repr, names))}; got {tacho!r}{suggest(tacho, names)}"
            )
        pulses = tacho
        names.remove(tacho)
    if channel:
        chosen = [n for n in recording.select(channel) if n != pulses]
        if not chosen:
            raise GearDesignError(f"--channel: only the tacho {pulses!r} was chosen")
        return chosen, pulses
    if len(names) == 1:
        return names, pulses
    if recording.main in names:
        return [recording.main], pulses
    raise GearDesignError(
        f"{recording.source.name} has {len(names)} channels: {recording.listing()}; choose with "
        "--channel NAME|INDEX (repeatable) or --channel all"
    )


def _stem(recording, name: str, n_chosen: int, n_candidates: int) -> str:
    """Output stem: the file's name without its suffixes, plus the channel unless it is the one
    channel analysed of a file that has one candidate (or its main signal)."""
    from geardyn.io import safe_stem

    path = Path(recording.source.name)
    if path.suffix.lower() == ".gz":
        path = Path(path.stem)
    stem = path.stem or path.name
    if n_chosen == 1 and (n_candidates == 1 or name == recording.main):
        return stem
    return f"{stem}_{safe_stem(name)}"


def _analyze_one(console, recording, name, pulses_name, shaft_hz, teeth, out, stem):
    from geardyn.cli.simulate import print_summary
    from geardyn.study import analyze_signal

    record = recording.channel(name)
    source = recording.source.name
    pulses = None if pulses_name is None else recording.data[pulses_name]
    shaft = shaft_hz if shaft_hz is not None else record.attrs.get("shaft_frequency_hz")
    if shaft is None and pulses is None:
        raise GearDesignError(
            f"--shaft-hz is required (or --tacho): {source} states no shaft_frequency_hz"
        )
    z = teeth if teeth is not None else record.attrs.get("teeth", record.attrs.get("pinion_teeth"))
    if z is None:
        raise GearDesignError(f"--teeth is required: {source} has no teeth attribute")
    time_start = float(record.attrs.get("time_start", 0.0))
    analysis = analyze_signal(record.values, record.fs, None if shaft is None else float(shaft),
                              int(z), time_start=time_start, tacho=pulses)
    case = record.attrs.get("case") or Path(source).stem
    unit = record.units or "unit not stated"
    print_summary(
        console,
        analysis,
        f"{case}: {record.name} [{unit}], {record.fs:g} Hz ({recording.fs_source}), "
        f"{record.duration:.3g} s",
    )
    if out is not None:
        written = _write(out, stem, record, analysis, time_start)
        console.print(f"Wrote {', '.join(str(p) for p in written)}.", markup=False)


def _write(out: Path, stem: str, record, analysis, time_start: float) -> list[Path]:
    import pandas as pd

    from geardyn.cli._paths import output_folder
    from geardyn.report import _png, figure_spectra, figure_tsa, figure_waveforms, figure_zoom

    output_folder(out)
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
