"""`geardyn dataset SPEC.toml --out STORE.zarr`: a labelled synthetic dataset in one Zarr store."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from geardyn._errors import GearDesignError
from geardyn.cli._app import _STATE, QUIET_OPTION, app, make_console


def _store_size(path: Path) -> int:
    return sum(f.stat().st_size for f in path.rglob("*") if f.is_file())


@app.command("dataset")
def dataset(
    spec: Annotated[Path, typer.Argument(help="Sweep spec (TOML); see docs/datasets.md.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Zarr store to write, or to resume.")],
    workers: Annotated[int | None, typer.Option(
        "--workers", "-j", help="Worker processes (default: all cores).")] = None,
    scheduler: Annotated[str | None, typer.Option(
        "--scheduler", help="Run on the Dask scheduler at tcp://HOST:PORT.")] = None,
    dask: Annotated[str | None, typer.Option(
        "--dask", help="'local': run on a local Dask cluster.")] = None,
    retry_failed: Annotated[bool, typer.Option(
        "--retry-failed", help="Also recompute samples recorded as failed.")] = False,
    quiet: bool = QUIET_OPTION,
) -> None:
    """Simulate every sample of a sweep and write them to one Zarr store.

    The store (xarray.open_zarr) holds the signals as (sample, time) arrays, every parameter of
    every sample as a coordinate, the indicators, and the spec and geardyn version as attributes.
    Samples are written as they finish: rerun the same command after a crash or Ctrl-C to resume.

    Examples:

        geardyn dataset examples/datasets/small.toml --out small.zarr

        geardyn dataset big.toml --out big.zarr --scheduler tcp://scheduler-host:8786
    """
    from geardyn._workers import collector_paused, pool_context, wants_pool

    if wants_pool(workers, scheduler, dask):
        # the worker pool's fork server imports the physics on another core while this
        # process imports it too (about a second each), instead of after the planning; the
        # ``geardyn`` script has started it already (geardyn.cli.main)
        pool_context(start=True)
    from geardyn.cli._paths import output_folder

    with collector_paused(freeze=bool(_STATE["script"])):
        from geardyn.datasets import load_spec, make_dataset

    if scheduler is not None and dask is not None:
        raise GearDesignError(f"--scheduler and --dask are exclusive; got --scheduler "
                              f"{scheduler!r} and --dask {dask!r}")
    if dask is not None and dask != "local":
        raise GearDesignError(f"--dask must be 'local'; got {dask!r} (use --scheduler "
                              "tcp://HOST:PORT for a running cluster)")
    console = make_console(quiet)
    sweep = load_spec(spec)  # refused here, before any store or worker exists
    output_folder(out.parent, "--out", create=False)
    console.print(f"{sweep.name}: spec {spec} (hash {sweep.hash[:12]}) -> {out}")
    try:
        summary = make_dataset(sweep, out, workers=workers,
                               scheduler="local" if dask == "local" else scheduler,
                               retry_failed=retry_failed, progress=not console.quiet,
                               console=console)
    except KeyboardInterrupt:
        console.print(f"interrupted: the finished samples are in {out}; rerun the same command "
                      "to resume")
        raise
    console.print(
        f"{summary.done} of {summary.samples} samples done, {summary.failed} failed "
        f"({summary.computed} computed now from {summary.simulations} simulations in "
        f"{summary.wall_time:.1f} s, {summary.throughput:.1f} signal-s/s); "
        f"store {out} {_store_size(Path(out)) / 1e6:.1f} MB"
    )
    if summary.failed:  # said on stderr even with --quiet: a failed sample is not a success
        first = _first_error(Path(out))
        where = f"the 'error' variable of {out} (status == 2)"
        if summary.failed == summary.samples:
            print(f"geardyn: failed: all {summary.samples} samples failed (see {where}); the "
                  f"first: {first}", file=sys.stderr)
            raise typer.Exit(1)
        print(f"geardyn: warning: {summary.failed} of {summary.samples} samples failed (see "
              f"{where}); the first: {first}", file=sys.stderr)


def _first_error(path: Path) -> str:
    """The first failed sample and its error message, on one line."""
    from geardyn.datasets.store import first_failure

    failure = first_failure(path)
    return "?" if failure is None else f"sample {failure[0]}: {' '.join(failure[1].split())}"
