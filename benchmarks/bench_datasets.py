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


def sweep80() -> None:
    """A whole ``make_dataset`` run of issue 15's sweep on 2 workers, start-up included."""
    import os

    from geardyn.datasets import make_dataset, parse_spec

    with tempfile.TemporaryDirectory() as tmpdir:
        start = time.perf_counter()
        summary = make_dataset(parse_spec(SWEEP80), Path(tmpdir) / "sweep80.zarr", workers=2,
                               progress=False)
        wall = time.perf_counter() - start
    print(f"sweep80 (load average {os.getloadavg()[0]:.2f}): {summary.samples} samples of 1 s, "
          f"{wall:.1f} s wall = {summary.samples / wall:.1f} signal-s/s (target 100); first "
          f"result after {summary.first_result_time:.1f} s, steady "
          f"{summary.steady_throughput:.1f} signal-s/s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--simulations", type=int, default=48)
    parser.add_argument("--realistic", action="store_true",
                        help="run examples/datasets/realistic.toml fully (minutes)")
    parser.add_argument("--sweep80", action="store_true",
                        help="issue 15's whole run: 80 samples of 1 s over 40 operating points")
    args = parser.parse_args()
    warnings.simplefilter("ignore")  # fit-range notes of the reference rig, once per worker
    if args.sweep80:
        sweep80()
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
