"""Dataset throughput: signal-seconds per wall-second for 1 s signals of the reference rig.

Prints, all measured in this process on this machine:

1. the baseline: ``geardyn.dynamics.simulate`` + noise + indicators in a plain loop, no store;
2. ``make_dataset`` with 1 and 2 worker processes (Zarr writing included), its ratio to the
   baseline and the scaling from 1 to 2 workers, both with start-up costs (wall time of a
   whole run) and steady (after the first result);
3. the same with noise replicates (several samples per simulation), in samples per second;
4. the store size per sample, and the size of ``examples/datasets/realistic.toml``'s store:
   extrapolated from (4), or measured with ``--realistic`` (runs the whole example).

    python benchmarks/bench_datasets.py [--simulations 48] [--realistic]
    python benchmarks/bench_datasets.py --sweep80 [--repeats 2] [--sweep800]

Wall times include worker start-up, as a user sees them. The target of issue 8 is 20
signal-seconds per wall-second on 2 cores.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import shutil
import tempfile
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _size(path: Path) -> int:
    return sum(f.stat().st_size for f in path.rglob("*") if f.is_file())


def _spec(simulations: int, replicates: int, snrs=(20.0,)):
    from geardyn.datasets import SweepSpec

    torques = [10.0 + 30.0 * i / max(1, simulations - 1) for i in range(simulations)]
    return SweepSpec(name="bench", seed=1, duration=1.0, fs=51200.0,
                     axes={"pinion_torque": torques, "snr_db": list(snrs)},
                     samples_per_combination=replicates)


def baseline(simulations: int) -> float:
    """Signal-seconds per wall-second of a plain serial loop (one core, no store)."""
    import numpy as np

    import geardyn
    from geardyn.dynamics import simulate
    from geardyn.signals import add_noise, indicators

    system = geardyn.reference_system()
    stiffness = geardyn.mesh_stiffness(system.pair)
    simulate(system, 0.05, stiffness=stiffness)  # load the compiled kernels first
    start = time.perf_counter()
    for torque in _spec(simulations, 1).axes["pinion_torque"]:
        response = simulate(dataclasses.replace(system, pinion_torque=torque), 1.0,
                            stiffness=stiffness)
        # the dataset default sensor: the housing (dataset.sensor_location)
        x = add_noise(response.signal(location="housing"), 20.0, np.random.default_rng(0))
        x = x.astype(np.float32)
        indicators(x, 51200.0, 30.0, teeth=23)
    return simulations / (time.perf_counter() - start)


def run(spec, workers: int, tmp: Path):
    from geardyn.datasets import make_dataset

    path = tmp / f"bench-{workers}-{spec.samples_per_combination}.zarr"
    shutil.rmtree(path, ignore_errors=True)
    summary = make_dataset(spec, path, workers=workers, progress=False)
    assert summary.failed == 0, "benchmark samples failed"
    return summary, _size(path)


SWEEP80 = {  # issue 15: 10 speeds x 4 torques, healthy and a 1 mm crack, 1 s each
    "dataset": {"name": "sweep80", "seed": 1, "duration": 1.0, "fs": 51200.0,
                "samples_per_combination": 1},
    "axes": {"pinion_speed_rpm": [1200.0 + 300.0 * i for i in range(10)],
             "pinion_torque": [10.0, 20.0, 30.0, 40.0]},
    "cases": [{"label": "healthy"},
              {"label": "crack", "faults": [{"type": "crack", "depth": 1.0e-3}]}],
}


_SWEEP80_NOW = """
import sys
from geardyn.cli import main
sys.exit(main())
"""

# The previous way (the code before issue 15's start-up work), kept callable for the ratio: the
# CLI's imports, then the fork server started only by make_dataset (after the parent imported
# the physics), the empty store written by xarray (store._write_empty_xarray: xarray, pandas and
# dask imported by the parent) and only then the worker pool (make_dataset on an existing store
# starts it after opening the store, as every run did before).
_SWEEP80_PREVIOUS = """
import sys, warnings
from geardyn.cli import app  # typer and every command, as the CLI imported them then
from geardyn.datasets import load_spec, make_dataset, plan_sweep
from geardyn.datasets.store import _write_empty_xarray
warnings.simplefilter("ignore")
spec = load_spec(sys.argv[1])
_write_empty_xarray(plan_sweep(spec), __import__("pathlib").Path(sys.argv[2]))
make_dataset(spec, sys.argv[2], workers=2, progress=False)
"""


def _fresh(code: str, *args: str) -> float:
    """Wall seconds of ``python -c code args`` (a new process, as a user runs a command)."""
    import subprocess
    import sys

    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code, *args], check=True)
    return time.perf_counter() - start


def _sweep80_split(spec) -> None:
    """Where a whole run's time goes, measured piece by piece (imports in new processes)."""
    import os

    import numpy as np

    from geardyn.datasets import plan_sweep, run_task, simulate_task
    from geardyn.datasets.sample import task_scenario
    from geardyn.datasets.store import StoreWriter, _write_empty
    from geardyn.scenario import measure, scenario_stiffness, simulate_response
    from geardyn.signals import indicators

    bare = _fresh("pass")
    print(f"  python start-up {bare:.2f} s; + import geardyn.cli "
          f"{_fresh('import geardyn.cli') - bare:.2f} s (typer and the commands: "
          f"{_fresh('import geardyn.cli; geardyn.cli.app') - bare:.2f} s); + import "
          f"geardyn.datasets.run (numba, scipy, the models) "
          f"{_fresh('import geardyn.datasets.run') - bare:.2f} s; + load the "
          f"compiled kernels too (datasets._preload, what the fork server does) "
          f"{_fresh('import geardyn.datasets._preload') - bare:.2f} s (each a new process)")
    plan = plan_sweep(spec)
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        made = {}
        for how in ("_write_empty", "_write_empty_xarray"):
            code = (f"import sys, time; import geardyn.datasets as D, zarr; from "
                    f"geardyn.datasets.store import {how}; p = D.plan_sweep(D.parse_spec("
                    f"{SWEEP80!r})); t = time.perf_counter(); {how}(p, "
                    f"__import__('pathlib').Path(sys.argv[1])); "
                    f"print(time.perf_counter() - t)")
            import subprocess
            import sys

            out = subprocess.run([sys.executable, "-c", code, str(tmp / f"{how}.zarr")],
                                 check=True, capture_output=True, text=True).stdout
            made[how] = float(out.split()[-1])
        print(f"  empty store (after geardyn and zarr are imported): "
              f"{made['_write_empty']:.2f} s with zarr alone, {made['_write_empty_xarray']:.2f} "
              f"s the previous way (xarray to_zarr, with the import of xarray, pandas, dask)")
        _write_empty(plan, tmp / "direct.zarr")
        writer = StoreWriter(tmp / "direct.zarr", spec, flush_interval=1e9)
        tasks = [plan.tasks[i] for i in (0, 1, 2, 3, 40, 41, 42, 43)]
        run_task(simulate_task, spec, tasks[0])  # compiled kernels loaded
        split = {"scenario": 0.0, "simulate": 0.0, "signal": 0.0, "indicators": 0.0}
        written = 0.0
        for task in tasks:
            t0 = time.process_time()
            scenario = task_scenario(spec, task)
            stiffness = scenario_stiffness(scenario)
            t1 = time.process_time()
            response = simulate_response(scenario, stiffness)
            t2 = time.process_time()
            x = measure(response, scenario.sensor)[:scenario.n_samples].astype(np.float32)
            t3 = time.process_time()
            indicators(x, spec.fs, scenario.system.pinion_speed_rpm / 60.0, teeth=23)
            t4 = time.process_time()
            for key, value in zip(split, (t1 - t0, t2 - t1, t3 - t2, t4 - t3), strict=True):
                split[key] += value / len(tasks)
            results = run_task(simulate_task, spec, task)
            start = time.perf_counter()
            writer.write(results)
            written += (time.perf_counter() - start) / len(tasks)
        start = time.perf_counter()
        writer.flush()
        flush = time.perf_counter() - start
    print("  per sample, CPU of one core in this process: " + ", ".join(
        f"{k} {1e3 * v:.1f} ms" for k, v in split.items()) + f"; in the parent: store write "
        f"{1e3 * written:.1f} ms, scalar flush (once a second) {1e3 * flush:.0f} ms; "
        f"load average {os.getloadavg()[0]:.2f}")


def sweep80(repeats: int = 2) -> None:
    """Issue 15's sweep as whole ``geardyn dataset`` commands on 2 workers (new processes,
    start-up and exit included) against the previous way, alternated; then one in-process
    ``make_dataset`` run (first result, steady rate) and the split of the time."""
    import os
    import statistics

    from geardyn.datasets import make_dataset, parse_spec

    spec = parse_spec(SWEEP80)
    runs = []
    with tempfile.TemporaryDirectory() as tmpdir:
        spec_file = Path(tmpdir) / "sweep80.toml"
        spec_file.write_text(spec.to_toml())
        for i in range(repeats):
            now = _fresh(_SWEEP80_NOW, "dataset", str(spec_file), "--out",
                         str(Path(tmpdir) / f"now{i}.zarr"), "-j", "2", "-q")
            previous = _fresh(_SWEEP80_PREVIOUS, str(spec_file),
                              str(Path(tmpdir) / f"previous{i}.zarr"))
            runs.append((now, previous, os.getloadavg()[0]))
        now = statistics.median(r[0] for r in runs)
        previous = statistics.median(r[1] for r in runs)
        print(f"sweep80, whole command (80 samples of 1 s, 2 workers): {now:.1f} s = "
              f"{80 / now:.1f} signal-s/s now, {previous:.1f} s = {80 / previous:.1f} "
              f"signal-s/s the previous way; previous / now x"
              f"{statistics.median(r[1] / r[0] for r in runs):.2f} (medians of {repeats} "
              f"pairs, load averages {', '.join(f'{r[2]:.2f}' for r in runs)}; target 100)")
        start = time.perf_counter()
        summary = make_dataset(spec, Path(tmpdir) / "in-process.zarr", workers=2,
                               progress=False)
        wall = time.perf_counter() - start
    print(f"sweep80 make_dataset in this process (load average {os.getloadavg()[0]:.2f}): "
          f"{wall:.1f} s = {80 / wall:.1f} signal-s/s; first result after "
          f"{summary.first_result_time:.2f} s, steady {summary.steady_throughput:.1f} "
          f"signal-s/s")
    print("where the time goes:")
    _sweep80_split(spec)


def sweep800() -> None:
    """The same sweep ten times denser (20 speeds x 20 torques x 2 cases = 800 samples of 1 s) as
    one whole ``geardyn dataset`` command on 2 workers: the start-up the 80-sample run cannot
    amortise is the same, so this is the throughput of a study of that size."""
    import os

    from geardyn.datasets import parse_spec

    dense = {**SWEEP80, "dataset": {**SWEEP80["dataset"], "name": "sweep800"},
             "axes": {"pinion_speed_rpm": [1200.0 + 2700.0 * i / 19 for i in range(20)],
                      "pinion_torque": [10.0 + 30.0 * i / 19 for i in range(20)]}}
    spec = parse_spec(dense)
    with tempfile.TemporaryDirectory() as tmpdir:
        spec_file = Path(tmpdir) / "sweep800.toml"
        spec_file.write_text(spec.to_toml())
        wall = _fresh(_SWEEP80_NOW, "dataset", str(spec_file), "--out",
                      str(Path(tmpdir) / "dense.zarr"), "-j", "2", "-q")
    print(f"sweep800, whole command (800 samples of 1 s, 2 workers): {wall:.1f} s = "
          f"{800 / wall:.1f} signal-s/s (load average {os.getloadavg()[0]:.2f})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--simulations", type=int, default=48)
    parser.add_argument("--realistic", action="store_true",
                        help="run examples/datasets/realistic.toml fully (minutes)")
    parser.add_argument("--sweep80", action="store_true",
                        help="issue 15's whole run: 80 samples of 1 s over 40 operating points, "
                             "against the previous way, and its time split")
    parser.add_argument("--repeats", type=int, default=2, help="--sweep80 run pairs")
    parser.add_argument("--sweep800", action="store_true",
                        help="the same sweep ten times denser as one whole command")
    args = parser.parse_args()
    warnings.simplefilter("ignore")  # fit-range notes of the reference rig, once per worker
    if args.sweep80 or args.sweep800:
        if args.sweep80:
            sweep80(args.repeats)
        if args.sweep800:
            sweep800()
        return
    n = args.simulations
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        base = baseline(n)
        print(f"baseline: serial simulate + noise + indicators, {n} x 1 s: "
              f"{base:.2f} signal-s/s (one core, no store)")
        # Start-up costs (store creation, fork server, workers) are separated from the steady
        # rate by the arrival time of the first result (DatasetSummary.steady_throughput).
        results, steady = {}, {}
        for workers in (1, 2):
            summary, size = run(_spec(n, 1), workers, tmp)
            results[workers], steady[workers] = summary.throughput, summary.steady_throughput
            print(f"make_dataset, {workers} worker(s), {n} x 1 s: {summary.throughput:.2f} "
                  f"signal-s/s in {summary.wall_time:.1f} s (x{summary.throughput / base:.2f} "
                  f"the baseline); first result after {summary.first_result_time:.1f} s, "
                  f"steady {steady[workers]:.2f} signal-s/s (x{steady[workers] / base:.2f})")
        print(f"scaling 1 -> 2 workers: x{results[2] / results[1]:.2f} with start-up, "
              f"x{steady[2] / steady[1]:.2f} steady (ideal x2.00); target 20 signal-s/s: "
              f"{'met' if max(results[2], steady[2]) >= 20 else 'NOT met'}")
        summary, size = run(_spec(max(2, n // 4), 4, snrs=(0.0, 10.0, 20.0)), 2, tmp)
        per_sample = size / summary.samples
        print(f"with 3 SNR x 4 replicates per simulation, 2 workers: "
              f"{summary.samples / summary.wall_time:.1f} samples/s of 1 s "
              f"({summary.samples} samples from {summary.simulations} simulations in "
              f"{summary.wall_time:.1f} s)")
        print(f"store: {per_sample / 1e3:.0f} kB per 1 s float32 sample "
              f"(raw {51200 * 4 / 1e3:.0f} kB; noisy signals barely compress)")

        from geardyn.datasets import load_spec, plan_sweep

        spec_file = ROOT / "examples" / "datasets" / "realistic.toml"
        plan = plan_sweep(load_spec(spec_file))
        print(f"realistic example: {plan.n_samples} samples, {len(plan.tasks)} simulations; "
              f"extrapolated store {plan.n_samples * per_sample / 1e6:.0f} MB, "
              f"{len(plan.tasks) / steady[2] / 60:.1f} min at the steady 2-worker rate")
        if args.realistic:
            from geardyn.datasets import make_dataset

            path = tmp / "realistic.zarr"
            summary = make_dataset(load_spec(spec_file), path, progress=False)
            print(f"realistic example, measured: {summary.done} done, {summary.failed} failed, "
                  f"{summary.wall_time:.0f} s, {summary.throughput:.2f} signal-s/s, store "
                  f"{_size(path) / 1e6:.0f} MB")
    if not math.isfinite(steady[2]):
        raise SystemExit(1)


if __name__ == "__main__":
    main()
