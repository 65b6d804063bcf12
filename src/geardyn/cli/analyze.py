"""`geardyn analyze FILE|FOLDER...`: the signal analysis of geardyn on saved or measured
recordings, one file or a batch of files and channels into one table."""

from __future__ import annotations

import sys
import warnings
from pathlib import Path
from types import SimpleNamespace
from typing import Annotated, Any

import numpy as np
import typer

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn.cli._app import QUIET_OPTION, app, make_console

# Suffixes a folder is searched for (a file named explicitly is read whatever its suffix).
_SUFFIXES = (".mat", ".h5", ".hdf5", ".wav", ".nc", ".csv", ".tsv", ".txt", ".dat", ".gz")


@app.command()
def analyze(
    signal_files: Annotated[
        list[Path],
        typer.Argument(help="Recordings or folders of them: .mat (v5, v7.3), .h5, .wav, .nc, "
                       "CSV/TSV/text (.gz).", metavar="FILE|FOLDER..."),
    ],
    fs: float | None = typer.Option(
        None, "--fs", min=0.0, help="Sampling rate [Hz] (default: from the file; refused when "
        "the file states another)."
    ),
    shaft_hz: float | None = typer.Option(
        None, "--shaft-hz", min=0.0,
        help="Constant shaft frequency [Hz] (checked against the spectrum). Default: the file's "
        "shaft_frequency_hz, else estimated from the signal.",
    ),
    nominal_hz: float | None = typer.Option(
        None, "--nominal-hz", min=0.0,
        help="Approximate shaft frequency [Hz]: the speed is estimated near it (order tracking).",
    ),
    teeth: int | None = typer.Option(
        None, "--teeth", min=1, help="Teeth on that shaft (default: the file's teeth attribute)."
    ),
    harmonic: int = typer.Option(
        1, "--harmonic", min=1, help="Mesh harmonic whose phase gives the estimated speed."
    ),
    channel: list[str] | None = typer.Option(
        None, "--channel", "--column", "-c",
        help="Channel to analyse: name or index (repeatable), or 'all'. Needed when a file "
        "has several.",
    ),
    tacho: str | None = typer.Option(
        None, "--tacho", help="Once-per-revolution pulse channel: TSA follows its speed."
    ),
    envelope: str | None = typer.Option(
        None, "--envelope", metavar="LOW:HIGH",
        help="Also the envelope spectrum of this band [Hz], e.g. 2000:6000.",
    ),
    encoding: str = typer.Option(
        "utf-8-sig", "--encoding", help="Text encoding of a CSV/TSV file (e.g. latin-1)."
    ),
    table: Annotated[
        Path | None, typer.Option("--table", help="One row per file and channel: indicators, "
                                  "speed, rate (.csv; .parquet if pyarrow is installed).")
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="Also write figures and CSV tables here.")
    ] = None,
    quiet: bool = QUIET_OPTION,
) -> None:
    """Spectrum, f_p sidebands, TSA and condition indicators of recorded signals.

    The rate comes from the file (MATLAB header SampFreq, WAV header, a time column, a geardyn
    .nc). The shaft speed: --tacho (a pulse channel), --shaft-hz (constant, checked against the
    spectrum), the file's metadata, or else estimated from the phase of a mesh harmonic
    (computed order tracking; --nominal-hz narrows the search). Each file is read once for all
    its channels; folders are searched for recordings. With --out, writes
    <stem>[_<channel>]_indicators.csv, _sidebands.csv, _spectrum.png, _zoom_2fm.png, _tsa.png,
    _waveform.png (and _envelope.png); with several analyses also OUT/analysis.csv.

    Examples:

        geardyn analyze runs/crack.nc

        geardyn analyze Chan12.mat --teeth 23          (rate from the header, speed estimated)

        geardyn analyze rig/ --channel all --teeth 23 --table rig.csv

        geardyn analyze accel.tsv --fs 51200 --shaft-hz 29.8 --teeth 23 --channel ch2

        geardyn analyze rig.csv --teeth 23 --tacho keyphasor   (speed from the tacho)
    """
    from geardyn.cli._paths import output_folder
    from geardyn.io import read_recording

    console = make_console(quiet)
    if out is not None:
        output_folder(out, create=False)  # refused before any file is read
    given = [n for n, v in (("--tacho", tacho), ("--shaft-hz", shaft_hz),
                            ("--nominal-hz", nominal_hz)) if v is not None]
    if len(given) > 1:
        raise GearDesignError(
            f"give one of --tacho, --shaft-hz and --nominal-hz: a tacho measures the speed, "
            f"--shaft-hz fixes it, --nominal-hz seeds its estimate; got {' and '.join(given)}"
        )
    band = _band(envelope)
    if table is not None and table.suffix.lower() not in (".csv", ".parquet"):
        raise GearDesignError(f"--table must end in .csv or .parquet; got {table.name!r}")
    files = _expand(signal_files)
    # Read and check every file before analysing the first one.
    jobs = []
    for path in files:
        recording = read_recording(path, fs=fs, encoding=encoding)
        jobs.append((recording, *_plan(recording, channel, tacho)))
    options = SimpleNamespace(shaft_hz=shaft_hz, nominal_hz=nominal_hz, teeth=teeth,
                              harmonic=harmonic, band=band, out=out, quiet=quiet)
    n_total = sum(len(names) for _, names, _ in jobs)
    rows: list[dict[str, Any]] = []
    failed = 0
    progress = _progress(console, n_total)
    with progress:
        task = progress.add_task("analysing", total=n_total)
        for recording, names, pulses in jobs:
            for note in recording.notes:
                console.print(f"{recording.source.name}: {note}", markup=False, style="dim")
            n_candidates = len(recording.names) - (pulses is not None)
            for name in names:
                stem = _stem(recording, name, len(names), n_candidates)
                try:
                    rows.append(_analyze_one(console, recording, name, pulses, options, stem))
                except GearDesignError as exc:
                    if n_total == 1:
                        raise
                    failed += 1
                    message = " ".join(str(exc).split())
                    print(f"geardyn: error: {recording.source.name} channel {name!r}: {message}",
                          file=sys.stderr)
                    rows.append({"file": str(recording.source), "channel": name,
                                 "error": message})
                progress.advance(task)
    if table is None and out is not None and n_total > 1:
        table = out / "analysis.csv"
    if table is not None:
        _write_table(table, rows)
        console.print(f"Wrote {table} ({len(rows)} rows).", markup=False)
    if failed:
        raise typer.Exit(2)


def _progress(console, total: int):
    from contextlib import nullcontext

    if total <= 1 or console.quiet:
        return _NoProgress()
    from rich.progress import Progress

    return Progress(console=console, transient=True) if console else nullcontext()


class _NoProgress:
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def add_task(self, *args, **kwargs):
        return 0

    def advance(self, *args, **kwargs):
        return None


def _band(text: str | None):
    if text is None:
        return None
    try:
        low, high = (float(v) for v in text.replace(",", ":").split(":"))
    except ValueError:
        raise GearDesignError(
            f"--envelope must be LOW:HIGH in Hz, e.g. 2000:6000; got {text!r}"
        ) from None
    if not 0 < low < high:
        raise GearDesignError(f"--envelope must satisfy 0 < LOW < HIGH [Hz]; got {text!r}")
    return low, high


def _expand(paths: list[Path]) -> list[Path]:
    """Files as given, folders replaced by the recordings inside them (recursively, sorted)."""
    files: list[Path] = []
    for path in paths:
        if path.is_dir():
            found = sorted(p for p in path.rglob("*") if p.is_file()
                           and p.suffix.lower() in _SUFFIXES and not p.name.startswith("."))
            if not found:
                raise GearDesignError(
                    f"folder {str(path)!r} holds no recording ({', '.join(_SUFFIXES)})"
                )
            files.extend(found)
        else:
            files.append(path)
    return list(dict.fromkeys(files))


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


def _warn(quiet: bool, caught) -> None:
    for warning in caught:  # one line each, on stderr, like the errors
        if issubclass(warning.category, GearDesignWarning) and not quiet:
            print(f"geardyn: warning: {' '.join(str(warning.message).split())}",
                  file=sys.stderr)


def _speed(record, recording, pulses_name, options, z):
    """(shaft_hz or None, pulse signal or None, pulse times or None, row, text)."""
    from geardyn import signals

    x, rate = record.values, record.fs
    if pulses_name is not None:
        return None, recording.data[pulses_name], None, {"speed_source": f"tacho {pulses_name!r}"
                                                         }, f"tacho {pulses_name!r}"
    shaft = options.shaft_hz
    source = "given (--shaft-hz)"
    if shaft is None and options.nominal_hz is None and "shaft_frequency_hz" in record.attrs:
        shaft, source = float(record.attrs["shaft_frequency_hz"]), "file attribute"
    if shaft is not None:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", GearDesignWarning)
            check = signals.check_speed(x, rate, shaft, z)
        _warn(options.quiet, caught)
        row = {"speed_source": source, "mesh_line_hz": check.found_hz,
               "mesh_line_prominence_db": check.prominence_db,
               "constant_speed_kept_predicted": check.kept}
        return shaft, None, None, row, f"{shaft:.6g} Hz ({source}, constant)"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", GearDesignWarning)
        est = signals.estimate_speed(x, rate, z, options.harmonic, options.nominal_hz)
    _warn(options.quiet, caught)
    lo, hi = est.drift_hz(0.1)
    row = {"speed_source": f"estimated, mesh harmonic {est.harmonic} ({est.source})",
           "mesh_line_hz": est.carrier_hz, "speed_min_hz": lo, "speed_max_hz": hi}
    text = (f"{est.mean_hz:.6g} Hz, estimated from the phase of mesh harmonic {est.harmonic} "
            f"(line at {est.carrier_hz:.6g} Hz found {est.source}, band {est.band_hz[0]:.5g}-"
            f"{est.band_hz[1]:.5g} Hz); {lo:.6g}-{hi:.6g} Hz in 0.1 s windows; TSA by computed "
            f"order tracking over {est.revolutions} revolutions")
    row["_estimate"] = est
    return None, None, est.pulses, row, text


def _analyze_one(console, recording, name, pulses_name, options, stem) -> dict[str, Any]:
    from geardyn import signals
    from geardyn.cli.simulate import print_summary
    from geardyn.signals import analyze_signal

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", GearDesignWarning)
        record = recording.channel(name)
    _warn(options.quiet, caught)
    source = recording.source.name
    z = options.teeth
    if z is None:
        z = record.attrs.get("teeth", record.attrs.get("pinion_teeth"))
    if z is None:
        raise GearDesignError(f"--teeth is required: {source} has no teeth attribute")
    z = int(z)
    shaft, tacho, pulses, row, speed_text = _speed(record, recording, pulses_name, options, z)
    time_start = float(record.attrs.get("time_start", 0.0))
    analysis = analyze_signal(record.values, record.fs, shaft, z, time_start=time_start,
                              tacho=tacho, pulses=pulses)
    raw = signals.line_amplitude(record.values, record.fs, row.get("mesh_line_hz",
                                                                   analysis.mesh_hz),
                                 0.25 * analysis.shaft_hz)
    kept = float(analysis.tsa.order_amplitudes()[z] / raw) if raw > 0 else float("nan")
    case = record.attrs.get("case") or Path(source).stem
    unit = record.units or "unit not stated"
    print_summary(
        console, analysis,
        f"{case}: {record.name} [{unit}], {record.fs:g} Hz ({recording.fs_source}), "
        f"{record.duration:.3g} s",
    )
    console.print(f"shaft speed: {speed_text}", markup=False)
    console.print(f"the TSA keeps {100 * kept:.1f} % of the mesh line (its amplitude "
                  f"{analysis.tsa.order_amplitudes()[z]:.4g} against {raw:.4g} in the raw "
                  "spectrum)", markup=False)
    for note in analysis.notes:
        console.print(note, markup=False, style="dim")
    env = None
    if options.band is not None:
        env = _envelope(console, record, analysis, options.band)
    estimate = row.pop("_estimate", None)
    if options.out is not None:
        written = _write(options.out, stem, record, analysis, time_start, env, estimate)
        console.print(f"Wrote {', '.join(str(p) for p in written)}.", markup=False)
    result = {"file": str(recording.source), "channel": name, "units": record.units,
              "fs_hz": record.fs, "fs_source": recording.fs_source,
              "duration_s": record.duration, "teeth": z, "shaft_hz": analysis.shaft_hz,
              "mesh_hz": analysis.mesh_hz, **row, "tsa_mesh_line_kept": kept,
              "tsa_revolutions": analysis.tsa.revolutions,
              "harmonics": " ".join(map(str, analysis.harmonics)), **analysis.summary()}
    if env is not None:
        for k, value in enumerate(env[1], start=1):
            result[f"envelope_shaft_order_{k}"] = float(value)
    return result


def _envelope(console, record, analysis, band):
    from geardyn import signals

    low, high = band
    if high >= record.fs / 2:
        raise GearDesignError(
            f"--envelope HIGH must be below fs/2 = {record.fs / 2:g} Hz; got {high:g}"
        )
    spec = signals.envelope_spectrum(record.values, record.fs, (low, high))
    orders = np.arange(1, 4) * analysis.shaft_hz
    _, amplitude = spec.peak(orders, min(2 * spec.resolution_hz, 0.4 * analysis.shaft_hz))
    console.print(
        f"envelope {low:g}-{high:g} Hz: " + ", ".join(
            f"{k} x f_shaft {a:.4g}" for k, a in enumerate(amplitude, start=1)),
        markup=False)
    return spec, amplitude


def _write_table(path: Path, rows: list[dict[str, Any]]) -> None:
    import pandas as pd

    frame = pd.DataFrame(rows)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".parquet":
        try:
            frame.to_parquet(path, index=False)
        except ImportError:
            raise GearDesignError(
                "--table .parquet needs pyarrow, which geardyn does not install: pip install "
                "pyarrow, or write .csv"
            ) from None
    else:
        frame.to_csv(path, index=False, float_format="%.8g")


def _write(out: Path, stem: str, record, analysis, time_start: float, env,
           estimate=None) -> list[Path]:
    import pandas as pd

    from geardyn.cli._paths import output_folder
    from geardyn.plots import figure_spectra, figure_tsa, figure_waveforms, figure_zoom
    from geardyn.report.page import png

    output_folder(out)
    ind = out / f"{stem}_indicators.csv"
    summary = analysis.summary()
    pd.Series(summary, name="value").rename_axis("indicator").to_csv(ind, float_format="%.6g")
    side = out / f"{stem}_sidebands.csv"
    analysis.sidebands.to_pandas().to_csv(side, index=False, float_format="%.6g")
    # The figure helpers take "cases": a signal with its analysis is enough for these four.
    case = SimpleNamespace(
        analysis=analysis,
        label=f"{record.attrs.get('case') or stem} ({Path(str(record.attrs.get('source'))).name})",
        signal=record.values,
        fs=record.fs,
        time_start=time_start,
        units=record.units,
        quantity=record.name,
    )
    cases = {stem: case}
    paths = [ind, side]
    zoom = 2 if 2 in analysis.harmonics else analysis.harmonics[-1]
    figures = [(figure_spectra(cases), "spectrum"), (figure_zoom(cases, harmonic=zoom),
                                                     f"zoom_{zoom}fm"),
               (figure_tsa(cases), "tsa"), (figure_waveforms(cases), "waveform")]
    if env is not None:
        from geardyn.plots import plot_spectrum

        figures.append((plot_spectrum(env[0], max_frequency_hz=min(
            10 * analysis.shaft_hz, env[0].frequency_hz[-1]), title=f"{stem}: envelope spectrum"
            ), "envelope"))
    if estimate is not None:
        from geardyn.plots import plot_speed

        figures.append((plot_speed(estimate, title=f"{stem}: shaft speed estimated from mesh "
                                   f"harmonic {estimate.harmonic}"), "speed"))
    for fig, suffix in figures:
        path = out / f"{stem}_{suffix}.png"
        path.write_bytes(png(fig))
        paths.append(path)
    return paths
