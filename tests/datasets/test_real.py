"""End-to-end datasets with the real simulation: labels reproduce the signals, the CLI resumes
after kill -9 to the same store as an uninterrupted run, and bad specs are refused up front.

The truth for "labels match the parameters" is an independent call of geardyn.simulate with a
system and faults rebuilt from the stored coordinates alone; for the noise, geardyn.signals.
add_noise with the documented per-sample seed SeedSequence([seed, sample index]).
"""

import dataclasses
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from geardyn_dataset_fakes import assert_same_store

import geardyn
from geardyn.datasets import (
    DONE,
    PENDING,
    load_spec,
    make_dataset,
    parse_spec,
    plan_sweep,
    read_status,
)
from geardyn.dynamics import simulate
from geardyn.signals import add_noise, indicators

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")

TINY = {
    "dataset": {"seed": 5, "duration": 0.1, "signals": ["acceleration", "mesh_force"],
                "indicators": ["rms", "kurtosis", "fm4"]},
    "axes": {"pinion_torque": [15.0, 25.0], "snr_db": [20.0, math.inf]},
    "cases": [{"label": "healthy"},
              {"label": "crack", "faults": [{"type": "crack", "depth": 1.0e-3}]},
              {"label": "missing", "faults": [{"type": "missing", "tooth": 3}]}],
}


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    path = tmp_path_factory.mktemp("real") / "tiny.zarr"
    summary = make_dataset(parse_spec(TINY), path, workers=1, progress=False)
    return path, summary


def test_real_labels_reproduce_signals(tiny):
    path, summary = tiny
    assert (summary.samples, summary.done, summary.simulations) == (12, 12, 6)
    ds = xr.open_zarr(path).load()
    base = geardyn.reference_system()
    # Every base parameter is in the store; the seed paper's table: 23/84 teeth, 0.22 kg pinion,
    # 3.509e-3 kg m^2 gear inertia.
    stored = __import__("json").loads(ds.attrs["base_system_json"])
    assert (stored["pair"]["pinion"]["teeth"], stored["pair"]["gear"]["teeth"]) == (23, 84)
    assert stored["pinion_mass"] == 0.22 and stored["gear_inertia"] == 3.509e-3
    assert stored["pinion_torque"] == base.pinion_torque
    for i in range(ds.sizes["sample"]):
        s = ds.isel(sample=i)
        system = dataclasses.replace(base, pinion_torque=float(s.pinion_torque),
                                     pinion_speed_rpm=float(s.pinion_speed_rpm),
                                     friction_coefficient=float(s.friction_coefficient))
        faults = ()
        if str(s.fault_types.values) == "crack":
            faults = (geardyn.RootCrack(gear=str(s.crack_gear.values), tooth=int(s.crack_tooth),
                                        depth=float(s.crack_depth),
                                        angle_deg=float(s.crack_angle_deg),
                                        start=float(s.crack_start)),)
        elif str(s.fault_types.values) == "missing":
            faults = (geardyn.MissingTooth(gear=str(s.missing_gear.values),
                                           tooth=int(s.missing_tooth)),)
        response = simulate(system, 0.1, faults=faults, fs=51200.0)
        clean = response.signal(location="housing")  # the spec's default sensor, as the seed
        expected = clean if math.isinf(s.snr_db) else add_noise(
            clean, float(s.snr_db), np.random.default_rng(np.random.SeedSequence([5, i])))
        np.testing.assert_array_equal(s.acceleration.values, expected.astype(np.float32))
        np.testing.assert_array_equal(s.mesh_force.values, response.mesh_force.astype(np.float32))
        table = indicators(expected.astype(np.float32), 51200.0, 30.0, teeth=23).as_dict()
        for name in ("rms", "kurtosis", "fm4"):
            assert float(s[name]) == pytest.approx(table[name], rel=1e-12), (i, name)
    # Seed paper, missing-tooth case: large shocks once per revolution, so the noise-free
    # kurtosis of the missing-tooth TSA exceeds the healthy one.
    quiet = ds.where(np.isinf(ds.snr_db), drop=True)  # where: works on the string labels too
    k = quiet.kurtosis.groupby(quiet.case).mean()
    assert float(k.sel(case="missing")) > 2 * float(k.sel(case="healthy"))


def test_sensor_location_selects_the_response_signal(tmp_path):
    # The stored "acceleration" is Response.signal at the spec's sensor: the pinion bearing here,
    # along 90 deg, against an independent simulate() of the same healthy system.
    spec = parse_spec({"dataset": {"seed": 1, "duration": 0.1, "indicators": [],
                                   "sensor_location": "pinion", "sensor_direction_deg": 90.0}})
    make_dataset(spec, tmp_path / "pinion.zarr", workers=1, progress=False)
    stored = xr.open_zarr(tmp_path / "pinion.zarr").acceleration.values[0]
    expected = simulate(geardyn.reference_system(), 0.1).signal(90.0, location="pinion")
    np.testing.assert_array_equal(stored, expected.astype(np.float32))


KILL_SPEC = """
[dataset]
seed = 3
duration = 0.1
settle = 0.05
samples_per_combination = 2
indicators = ["rms", "fm4"]
[axes]
pinion_speed_rpm = [1500.0, 1800.0, 2100.0]
pinion_torque = [10.0, 20.0, 30.0, 40.0]
snr_db = [10.0]
[[cases]]
label = "healthy"
[[cases]]
label = "crack"
[[cases.faults]]
type = "crack"
depth = 1.0e-3
"""


def _cli(*args, **kwargs):
    # SIGINT as a terminal delivers it: a test run started in the background by a shell without
    # job control (a CI script, `make test &`) inherits SIGINT ignored, and so would this CLI,
    # which then ran to completion through its Ctrl-C (exit 0, or a stall past the limits).
    code = ("import signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
            "from geardyn.cli import main; sys.exit(main(sys.argv[1:]))")
    return subprocess.Popen([sys.executable, "-c", code, *map(str, args)], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, **kwargs)


# A run that is to be stopped mid-run must still be running when the signal comes, however
# loaded the machine: a sitecustomize on the subprocess's path replaces the task function where
# the dataset runner looks it up (parent, fork server and workers). Each process's first
# QUICK_TASKS tasks sleep TASK_DELAY, every later one STALL seconds, so a run makes progress
# (2 workers x 4 tasks x 2 samples = 16 samples) and then cannot finish before it is stopped.
# (A fixed delay alone gives a run of >= 3 s, which a loaded machine's lagging status reads
# could let finish before the signal.)
TASK_DELAY = 0.25  # [s]
QUICK_TASKS = 4
STALL = 30.0  # [s] longer than any stop takes; the stopped runs never wait for it
_SLOW_TASKS = f"""
import functools, time
import geardyn.datasets.run as _run
import geardyn.datasets.sample as _sample
_task = _sample.simulate_task
_count = [0]
@functools.wraps(_task)
def simulate_task(spec, task):
    _count[0] += 1
    time.sleep({TASK_DELAY} if _count[0] <= {QUICK_TASKS} else {STALL})
    return _task(spec, task)
_sample.simulate_task = _run.simulate_task = simulate_task
"""


def _slow_env(folder: Path) -> dict:
    """Environment of a CLI subprocess whose dataset tasks each take TASK_DELAY longer."""
    folder.mkdir(exist_ok=True)
    (folder / "sitecustomize.py").write_text(_SLOW_TASKS)
    path = os.pathsep.join(filter(None, (str(folder), os.environ.get("PYTHONPATH"))))
    return {**os.environ, "PYTHONPATH": path}


# Generous limits, not expectations: each CLI run spawns two workers that import geardyn and
# load the compiled kernels (a new process compiles them if the numba cache is stale), and on
# the shared, loaded 2-core machine this test once ran past its former 60 s limit. A correct
# run needs a few seconds (15 s for the whole test at load 1); the limits only bound a hang.
# The run is still stopped mid-run: the asserts on the exit codes and on done < total check it.
START_LIMIT = 240.0  # [s] until the first two samples of a run are done
STOP_LIMIT = 240.0   # [s] for a stopped run to exit


def _start_and_stop(args, store, stop_signal, done_before=0):
    """Start the CLI, wait until two more samples are done, send ``stop_signal`` to the job."""
    proc = _cli(*args, env=_slow_env(store.parent / "slow_tasks"))
    deadline = time.monotonic() + START_LIMIT
    while time.monotonic() < deadline and proc.poll() is None:
        if store.exists() and (read_status(store) == DONE).sum() >= done_before + 2:
            break
        time.sleep(0.05)
    os.killpg(proc.pid, stop_signal)  # the whole job: parent and workers, as a terminal does
    out, err = proc.communicate(timeout=STOP_LIMIT)
    return proc.returncode, out, err


def test_cli_stopped_by_ctrl_c_and_sigkill_resumes_to_identical_store(tmp_path):
    spec_file = tmp_path / "kill.toml"
    spec_file.write_text(KILL_SPEC)
    total = plan_sweep(load_spec(spec_file)).n_samples  # 2 cases x 12 points x 2 = 48
    store = tmp_path / "killed.zarr"
    args = ("dataset", spec_file, "--out", store, "--workers", "2")
    # Ctrl-C: a clean stop with exit code 130 and a hint, the finished samples on disk.
    code, out, err = _start_and_stop(args, store, signal.SIGINT)
    assert code == 130, err
    assert "rerun the same command to resume" in out and "Traceback" not in err
    after_int = read_status(store)
    assert 2 <= (after_int == DONE).sum() < total
    # kill -9 of the resumed run: nothing written before is lost.
    code, _, _ = _start_and_stop(args, store, signal.SIGKILL, int((after_int == DONE).sum()))
    assert code == -signal.SIGKILL, "the run must be killed mid-run"
    after_kill = read_status(store)
    assert np.all(after_kill[after_int == DONE] == DONE)
    assert (after_kill == DONE).sum() < total
    rerun = _cli(*args)
    out, err = rerun.communicate(timeout=2 * STOP_LIMIT)  # a whole run, see above
    assert rerun.returncode == 0, err
    pending = int((after_kill == PENDING).sum())
    assert f"({pending} computed now" in out  # finished samples were not recomputed
    final = read_status(store)
    assert np.all(final != PENDING) and np.array_equal(final[after_kill != PENDING],
                                                        after_kill[after_kill != PENDING])
    reference = tmp_path / "reference.zarr"
    make_dataset(load_spec(spec_file), reference, workers=1, progress=False)
    assert_same_store(reference, store)  # every sample once, identical to an uninterrupted run


def test_cli_refuses_bad_spec_before_any_work(tmp_path, capsys):
    from geardyn.cli import main

    spec_file = tmp_path / "bad.toml"
    spec_file.write_text(KILL_SPEC.replace('type = "crack"', 'type = "crak"'))
    store = tmp_path / "never.zarr"
    assert main(["dataset", str(spec_file), "--out", str(store)]) == 2
    assert capsys.readouterr().err.strip() == (
        "geardyn: error: bad.toml: cases[1].faults[0].type must be one of 'crack', 'pit', "
        "'missing'; got 'crak' (did you mean 'crack'?)")
    assert not store.exists()
    assert main(["dataset", str(spec_file), "--out", str(store), "--dask", "remote"]) == 2
    assert "--dask must be 'local'; got 'remote'" in capsys.readouterr().err
    assert main(["dataset", str(spec_file), "--out", str(store), "--dask", "local",
                 "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert "--scheduler and --dask are exclusive" in capsys.readouterr().err
    assert not store.exists()


@pytest.mark.parametrize("name, samples, simulations", [("small", 40, 10),
                                                        ("realistic", 1944, 324)])
def test_examples_parse_with_documented_sizes(name, samples, simulations):
    """The sizes stated in each example's header comment."""
    plan = plan_sweep(load_spec(ROOT / "examples" / "datasets" / f"{name}.toml"))
    assert (plan.n_samples, len(plan.tasks)) == (samples, simulations)


def test_small_example_runs_and_orders_the_seed_faults(tmp_path):
    """examples/datasets/small.toml as a user runs it; every sample done, and the seed's
    qualitative claim holds in it: the missing tooth gives stronger impacts (kurtosis of the
    TSA) than the healthy, cracked and pitted pairs, at both speeds and both noise levels."""
    path = tmp_path / "small.zarr"
    summary = make_dataset(load_spec(ROOT / "examples" / "datasets" / "small.toml"), path,
                           workers=1, progress=False)
    assert (summary.done, summary.failed) == (40, 0)
    ds = xr.open_zarr(path).load()
    for speed in (1200.0, 1800.0):
        for snr_db in (10.0, 20.0):
            at = ds.where((ds.pinion_speed_rpm == speed) & (ds.snr_db == snr_db), drop=True)
            k = at.kurtosis.groupby(at.case).mean()
            mesh_periodic = max(float(k.sel(case=c)) for c in ("healthy", "crack", "pit"))
            # An ordering, not a figure of the seed's geometric model (where the 0.9 mm overlap
            # after the gap made the ratio > 2). With corner contact the arriving pair picks up
            # the load early, so the once-per-revolution shock is bounded (overlap 2.4 static
            # deflections, peak ~6x healthy; docs/dynamics.md), and at 1200 rpm the healthy TSA
            # is itself impulsive (the mesh mode rings after every contact-ratio step: kurtosis
            # ~12.8), which bounds the ratio from below: measured 1.7-1.8 at 1200 rpm, 6.2-6.4
            # at 1800 rpm. Crack and pit change k_m by a few percent and stay within 2 % of
            # healthy. 1.5 keeps the ordering clear of the replicates' noise (the kurtosis
            # varies by < 8 % between 10 and 20 dB) with ~15 % margin below the worst case.
            assert float(k.sel(case="missing")) > 1.5 * mesh_periodic, (speed, snr_db)
