"""`geardyn demo`: the seed study on the reference rig, written to a folder with report.html."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from geardyn.cli._app import QUIET_OPTION, app, make_console


def progress_bar(console, total: int, description: str):
    """A rich progress bar and a ``progress(message, done)`` callback that drives it."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    bar = Progress(
        TextColumn("{task.description:<34}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total}"),
        TimeElapsedColumn(),
        console=console,
        transient=False,
        disable=console.quiet,
    )
    task = bar.add_task(description, total=total)

    def progress(message: str, done: bool) -> None:
        if done:
            bar.advance(task)
        else:
            bar.update(task, description=message)

    return bar, task, progress


def print_cases(console, study) -> None:
    """One line per case: the numbers the claims rest on."""
    from rich.markup import escape
    from rich.table import Table

    base = max(study.cases["healthy"].analysis.total_sideband_energy, 1e-300)
    first = next(iter(study.cases.values()))
    where = (f"{first.config.simulation.sensor_location} sensor, "
             f"{first.system.contact} contact")
    table = Table(title=escape(f"Cases ({where}): rms, peak [{first.units}]; SB = synchronous "
                               "sideband energy re healthy; k_min = min TVMS; loss = contact "
                               "lost"))
    for col in ("case", "rms", "peak", "NA4", "FM4", "SB dB", "k_min N/m", "loss %"):
        table.add_column(col, justify="left" if col == "case" else "right")
    for name, case in study.cases.items():
        a = case.analysis
        db = 10 * np.log10(max(a.total_sideband_energy, 1e-300) / base)
        table.add_row(name, f"{a.rms:.3g}", f"{a.peak:.3g}", f"{a.residual_kurtosis:.2f}",
                      f"{a.indicators['fm4']:.2f}", f"{db:+.1f}",
                      f"{np.min(case.stiffness.total):.3g}",
                      f"{100 * case.contact_loss_fraction:.2f}")
    console.print(table)


def print_claims(console, claims) -> None:
    """The claims table on the terminal, verdicts in colour."""
    from rich.markup import escape
    from rich.table import Table

    table = Table(title="The seed's claims, checked", show_lines=True, expand=True)
    table.add_column("case", no_wrap=True)
    table.add_column("claim", ratio=2)
    table.add_column("measured", ratio=3)
    table.add_column("verdict", no_wrap=True)
    for claim in claims:
        colour = "green" if claim.holds else "red"
        table.add_row(escape(claim.case), escape(claim.statement), escape(claim.measured),
                      f"[{colour}]{claim.verdict}[/]")
    console.print(table)


@app.command()
def demo(
    out: Annotated[
        Path, typer.Option("--out", "-o", help="Folder to write into (created).")
    ] = Path("demo-output"),
    duration: float = typer.Option(
        1.0,
        "--duration",
        "-d",
        min=0.2,
        max=60.0,
        help="Signal length per case after settling [s].",
    ),
    snr_db: float | None = typer.Option(
        None, "--snr-db", help="Add white noise at this SNR [dB] (default: none)."
    ),
    contact: str | None = typer.Option(
        None, "--contact",
        help="Tooth contact: 'geometric' (the seed's F = k_m(t) y) or 'extended' (corner "
        "contact before and after the path of contact); default: the reference system's.",
    ),
    model: str = typer.Option(
        "pe", "--model",
        help="Stiffness model: 'pe' (potential energy, the seed's), 'fe' (plane FE, coupled "
        "load sharing; the first FE build of each design takes a while, then it is cached) or "
        "'both' (the study under each, compared in the report).",
    ),
    quiet: bool = QUIET_OPTION,
) -> None:
    """Reproduce the seed study: healthy pair, root crack, pit and missing tooth on the pinion.

    For the reference rig (23/84 teeth, m = 2 mm, 1800 rpm) it computes the mesh stiffness,
    simulates 6-DOF dynamics, analyses the housing acceleration (spectra, f_p sidebands, TSA,
    indicators), checks the paper's claims, and writes to OUT: tvms.png, waveforms.png,
    spectra.png, zoom_2fm.png, tsa_residual.png, indicators.png, indicators.csv/.md,
    claims.md, signals/<case>.nc and one self-contained report.html.

    Examples:

        geardyn demo --out demo-output

        geardyn demo --duration 0.3 --quiet --out /tmp/quick

        geardyn demo --contact extended --snr-db 20 --out demo-extended

        geardyn demo --model both --out demo-models
    """
    from geardyn._validate import require_choice
    from geardyn.cli._paths import output_folder
    from geardyn.study import SEED_CASES, run_study, write_study_outputs

    console = make_console(quiet)
    models = {"both": ("pe", "fe")}.get(model, (model,))
    require_choice("model", model, ("pe", "fe", "both"))
    output_folder(out, create=False)  # refused before the study runs
    t0 = time.perf_counter()
    bar, task, progress = progress_bar(console, 3 * len(SEED_CASES) * len(models) + 1,
                                       "starting")
    with bar:
        studies = {m: run_study(duration, snr_db=snr_db, contact=contact, model=m,
                                progress=progress) for m in models}
        study = studies[models[0]]
        bar.update(task, description="writing report")
        compare = {m: s for m, s in studies.items() if m != models[0]} or None
        written = write_study_outputs(study, out, compare=compare)
        bar.advance(task)
    from rich.markup import escape

    seen: set[str] = set()  # the warnings of every model's study, once each
    for m, st in studies.items():
        for message in st.warnings:
            if message not in seen:
                seen.add(message)
                where = f" ({m.upper()} study)" if len(studies) > 1 else ""
                console.print(f"[yellow]warning[/]{where}: {escape(message)}")
    for m, st in studies.items():
        if len(studies) > 1:
            console.print(f"[bold]stiffness model {m.upper()}[/]")
        print_cases(console, st)
        print_claims(console, st.claims)
    held = "; ".join(f"{m.upper()}: {sum(c.holds for c in st.claims)} of {len(st.claims)}"
                     for m, st in studies.items())
    console.print(
        f"Claims that hold ({held}). Wrote {len(written)} files to "
        f"{out}/ (open {out / 'report.html'}) in {time.perf_counter() - t0:.1f} s.",
        markup=False,
    )
