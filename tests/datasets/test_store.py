"""Store layout, reproducibility across executors, resume after an interruption, failures.

These tests drive the dataset machinery with the cheap deterministic task function of
geardyn_dataset_fakes.py, whose exact output is known, so every stored number can be checked.
"""

import math

import geardyn_dataset_fakes as fakes
import numpy as np
import pytest
import xarray as xr
from geardyn_dataset_fakes import assert_same_store

import geardyn
from geardyn import GearDesignError
from geardyn.datasets import DONE, FAILED, PENDING, make_dataset, parse_spec, read_status

SPEC = {
    "dataset": {"seed": 11, "duration": 0.06, "fs": 20000.0, "samples_per_combination": 2,
                "signals": ["acceleration", "mesh_force"], "indicators": ["rms", "kurtosis"]},
    "axes": {"pinion_speed_rpm": [1200.0, 1800.0], "pinion_torque": [5.0, 20.0],
             "snr_db": [6.0, math.inf]},
    "cases": [{"label": "healthy"},
              {"label": "crack", "faults": [{"type": "crack", "depth": [1e-3, 4e-3]}]}],
}


def spec(**dataset):
    return parse_spec({**SPEC, "dataset": {**SPEC["dataset"], **dataset}})


@pytest.fixture(scope="module")
def serial_store(tmp_path_factory):
    path = tmp_path_factory.mktemp("serial") / "serial.zarr"
    make_dataset(spec(), path, workers=1, task_function=fakes.fake_task, progress=False)
    return path


def test_store_layout_labels_and_values(serial_store):
    ds = xr.open_zarr(serial_store)  # readable by plain xarray: the contract of the store
    n = 3 * 2 * 2 * 2 * 2  # (healthy + 2 crack depths) x speeds x torques x SNRs x replicates
    assert ds.sizes == {"sample": n, "time": round(0.06 * 20000.0)}
    assert ds.acceleration.chunks[0] == (1,) * n  # one chunk per sample: one writer per chunk
    assert ds.attrs["geardyn_version"] == geardyn.__version__
    assert parse_spec(__import__("tomllib").loads(ds.attrs["spec_toml"])).hash == spec().hash
    assert ds.attrs["spec_hash"] == spec().hash
    assert ds.acceleration.attrs["units"] == "m/s^2" and ds.time.attrs["units"] == "s"
    ds = ds.load()
    status = ds.status.values
    depth = ds.crack_depth.values
    # The fake "diverges" for a 4 mm crack: those samples are recorded as failed, with the error.
    assert np.array_equal(status == FAILED, depth == 4e-3)
    assert all("fake divergence: depth > 3 mm" in e for e in ds.error.values[status == FAILED])
    assert np.all(np.isnan(ds.acceleration.values[status == FAILED]))
    assert set(ds.error.values[status == DONE]) == {""}
    # Labels match the parameters that produced each signal: rebuild the fake's noise-free tone
    # from the stored coordinates alone (amplitude from torque and depth, frequency from speed).
    t = ds.time.values
    for i in np.flatnonzero(status == DONE):
        d = 0.0 if math.isnan(depth[i]) else depth[i]
        tone = ds.pinion_torque.values[i] * (1 + 1e3 * d) * np.sin(
            2 * np.pi * ds.pinion_speed_rpm.values[i] / 60 * fakes.TEETH * t)
        np.testing.assert_allclose(ds.mesh_force.values[i], 2 * tone, rtol=1e-6, atol=1e-4)
        x = ds.acceleration.values[i].astype(float)
        if math.isinf(ds.snr_db.values[i]):
            np.testing.assert_allclose(x, tone, rtol=1e-6, atol=1e-4)
        else:  # 6 dB: noise power a quarter of the tone's, within sampling error (1200 points)
            ratio = np.mean((x - tone) ** 2) / np.mean(tone**2)
            assert abs(10 * np.log10(1 / ratio) - 6.0) < 0.5
        assert ds.rms.values[i] == pytest.approx(np.sqrt(np.mean(x**2)), rel=1e-6)
    # Replicates of one combination share the tone but not the noise.
    noisy = np.flatnonzero((status == DONE) & (ds.snr_db.values == 6.0))
    a, b = noisy[0], noisy[1]
    assert ds.combination.values[a] == ds.combination.values[b]
    assert not np.array_equal(ds.acceleration.values[a], ds.acceleration.values[b])


def test_process_pool_and_dask_give_identical_stores(serial_store, tmp_path):
    from distributed import Client, LocalCluster

    pool = tmp_path / "pool.zarr"
    summary = make_dataset(spec(), pool, workers=2, task_function=fakes.fake_task, progress=False)
    assert (summary.samples, summary.computed, summary.failed) == (48, 48, 16)
    assert (summary.simulations, summary.signal_seconds) == (12, pytest.approx(12 * 0.06))
    assert 0 < summary.first_result_time < summary.wall_time  # timing fields are consistent
    assert summary.steady_throughput > 0 and summary.throughput > 0
    # Threaded workers behind a real TCP scheduler: the --scheduler tcp://HOST:PORT path.
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                      host="127.0.0.1", dashboard_address=None) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        dask_path = tmp_path / "dask.zarr"
        make_dataset(spec(), dask_path, scheduler=cluster.scheduler_address,
                     task_function=fakes.fake_task, progress=False)
        with Client(cluster) as client:  # an existing client is used as given, and kept open
            client_path = tmp_path / "client.zarr"
            make_dataset(spec(), client_path, client=client, task_function=fakes.fake_task,
                         progress=False)
            assert client.status == "running"
    assert_same_store(serial_store, pool)
    assert_same_store(serial_store, dask_path)
    assert_same_store(serial_store, client_path)


def test_interrupted_run_resumes_without_recomputing(serial_store, tmp_path):
    path = tmp_path / "resumed.zarr"
    fakes.CALLS.clear()
    fakes.STOP_AFTER[0] = 5
    try:
        with pytest.raises(KeyboardInterrupt):
            make_dataset(spec(), path, workers=1, task_function=fakes.counting_task, progress=False)
    finally:
        fakes.STOP_AFTER[0] = None
    status = read_status(path)
    first = [s for _, samples in fakes.CALLS for s in samples]
    assert sorted(np.flatnonzero(status != PENDING)) == sorted(first)  # all finished were written
    fakes.CALLS.clear()
    summary = make_dataset(spec(), path, workers=1, task_function=fakes.counting_task,
                           progress=False)
    second = [s for _, samples in fakes.CALLS for s in samples]
    assert not set(first) & set(second)  # nothing recomputed
    assert sorted(first + second) == list(range(48))  # every sample exactly once
    assert summary.computed == 48 - len(first)
    assert_same_store(serial_store, path)
    # A third run has nothing to do.
    fakes.CALLS.clear()
    assert make_dataset(spec(), path, workers=1, task_function=fakes.counting_task,
                        progress=False).computed == 0 and not fakes.CALLS


def test_retry_failed_recomputes_only_failed(serial_store, tmp_path):
    path = tmp_path / "retry.zarr"
    make_dataset(spec(), path, workers=1, task_function=fakes.fake_task, progress=False)
    fakes.CALLS.clear()
    summary = make_dataset(spec(), path, workers=1, task_function=fakes.counting_task,
                           progress=False, retry_failed=True)
    retried = sorted(s for _, samples in fakes.CALLS for s in samples)
    assert retried == sorted(np.flatnonzero(read_status(path) == FAILED))
    assert summary.computed == 16 and summary.failed == 16


def test_changed_spec_and_foreign_store_refused(serial_store, tmp_path):
    with pytest.raises(GearDesignError, match=r"was written by a different spec .*changed: "
                       r"dataset\.seed\).*restore it, or write to a new --out"):
        make_dataset(spec(seed=12), serial_store, workers=1, task_function=fakes.fake_task)
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    with pytest.raises(GearDesignError, match=r"exists and is not a (readable Zarr store|geardyn "
                       r"dataset)"):
        make_dataset(spec(), foreign, workers=1, task_function=fakes.fake_task)
    assert (foreign / "notes.txt").read_text() == "mine"


def test_bad_options_refused_before_work(tmp_path):
    path = tmp_path / "never.zarr"
    with pytest.raises(GearDesignError,
                       match=r"--workers must be an integer in \[1, 1024\]; got 0"):
        make_dataset(spec(), path, workers=0, task_function=fakes.fake_task)
    with pytest.raises(GearDesignError, match=r"--scheduler must be 'tcp://HOST:PORT'.*got 'http://x'"):
        make_dataset(spec(), path, scheduler="http://x", task_function=fakes.fake_task)
    assert not path.exists()


def test_dask_local_cluster_option(serial_store, tmp_path, monkeypatch):
    """scheduler="local" (the CLI's --dask local): a LocalCluster of worker processes on
    127.0.0.1, started and closed by make_dataset, writes the same store."""
    import os

    # Dask's worker processes find the fake task function through PYTHONPATH.
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([fakes.__file__.rsplit("/", 1)[0],
                                                      os.environ.get("PYTHONPATH", "")]))
    path = tmp_path / "dask-local.zarr"
    summary = make_dataset(spec(), path, scheduler="local", workers=1,
                           task_function=fakes.fake_task, progress=False)
    assert (summary.done, summary.failed) == (32, 16)
    assert_same_store(serial_store, path)


def test_concurrent_run_on_same_store_refused(serial_store):
    """A second run writing the same store would be a second writer: refused while locked."""
    import os

    from geardyn.datasets.store import StoreLock

    before = read_status(serial_store).copy()
    with StoreLock(serial_store):
        with pytest.raises(GearDesignError, match=rf"is being written by another run "
                           rf"\(pid {os.getpid()}\); wait for it to finish or stop it"):
            make_dataset(spec(), serial_store, workers=1, task_function=fakes.fake_task,
                         retry_failed=True)
    assert np.array_equal(read_status(serial_store), before)
    # Released: the same store opens again (nothing left to do).
    assert make_dataset(spec(), serial_store, workers=1, task_function=fakes.fake_task,
                        progress=False).computed == 0


def test_status_is_never_ahead_of_the_data(tmp_path):
    """The writer's order (signals, then batched indicators, then status): what a reader (or a
    resumed run after kill -9) sees on disk before a flush is data without status, never the
    reverse."""
    from geardyn.datasets import plan_sweep, run_task
    from geardyn.datasets.store import StoreWriter, create_or_resume

    sp = spec()
    plan = plan_sweep(sp)
    path = create_or_resume(plan, tmp_path / "order.zarr")
    writer = StoreWriter(path, sp, flush_interval=3600.0)
    task = plan.tasks[0]
    writer.write(run_task(fakes.fake_task, sp, task))
    on_disk = xr.open_zarr(path).load()
    first = [s[0] for s in task.samples]
    assert np.all(on_disk.status.values == PENDING)  # not yet vouched for ...
    assert not np.isnan(on_disk.acceleration.values[first]).any()  # ... though the data is there
    writer.flush()
    on_disk = xr.open_zarr(path).load()
    assert np.all(on_disk.status.values[first] == DONE)
    assert np.all(on_disk.status.values[len(first):] == PENDING)
    assert not np.isnan(on_disk.rms.values[first]).any()


def _store_files(path):
    """Every file of a store: zarr.json parsed (without the creation time), chunks as bytes."""
    import json

    out = {}
    for f in sorted(path.rglob("*")):
        if f.is_file() and f.name != ".geardyn-lock":
            if f.name == "zarr.json":
                meta = json.loads(f.read_text())
                meta.get("attributes", {}).pop("created_utc", None)
                out[str(f.relative_to(path))] = meta
            else:
                out[str(f.relative_to(path))] = f.read_bytes()
    return out


NESTED = {  # label columns of every kind: strings, ints, NaN-filled fault fields, nested axes
    "dataset": {"seed": 3, "duration": 0.02, "fs": 12800.0, "dtype": "float64",
                "signals": ["acceleration", "transmission_error"], "indicators": []},
    "axes": {"errors.gear_runout": [0.0, 3e-6], "chain.sensor.sensitivity": [1.0, 0.0102],
             "snr_db": [20.0, math.inf]},
    "cases": [{"label": "healthy"}, {"label": "pit", "faults": [{"type": "pit", "tooth": [0, 3]}]},
              {"label": "missing", "faults": [{"type": "missing", "gear": "gear"}]}],
}


@pytest.mark.parametrize("raw", [SPEC, NESTED], ids=["store_spec", "nested_axes"])
def test_empty_store_written_without_xarray_is_the_one_xarray_writes(raw, tmp_path):
    """The empty store is written with zarr alone (``store._write_empty``: xarray, pandas and
    dask are a second of the start-up); the reference is xarray's ``to_zarr`` of the same
    Dataset (``store._write_empty_xarray``): every array's JSON (shape, type, chunks, codecs,
    fill value, dimension names, attributes), the root attributes, the consolidated metadata
    and every coordinate chunk must be equal, and xarray must read the two identically."""
    from geardyn.datasets import plan_sweep
    from geardyn.datasets.store import _write_empty, _write_empty_xarray, _zarr_v3

    if not _zarr_v3():
        pytest.skip("zarr 2: the store is written by xarray itself")
    plan = plan_sweep(parse_spec(raw))
    _write_empty(plan, tmp_path / "direct.zarr")
    _write_empty_xarray(plan, tmp_path / "xarray.zarr")
    direct = _store_files(tmp_path / "direct.zarr")
    reference = _store_files(tmp_path / "xarray.zarr")
    assert sorted(direct) == sorted(reference)
    for name in reference:
        assert direct[name] == reference[name], name
    a, b = (xr.open_zarr(tmp_path / f"{n}.zarr").load() for n in ("direct", "xarray"))
    a.attrs.pop("created_utc"), b.attrs.pop("created_utc")
    xr.testing.assert_identical(a, b)


def test_pool_started_before_the_store_is_stopped_when_the_store_cannot_be_made(
        tmp_path, monkeypatch):
    """For a new store the worker pool starts before the store is created (run._ProcessPool,
    the workers compute meanwhile); if creating the store fails, the error reaches the caller
    and every worker of that pool is stopped, none left running."""
    from geardyn.datasets import run, store

    stopped = []
    stop = run._ProcessPool.stop

    def recording_stop(self):
        self.starter.join()  # the first submissions (which start the workers) are made
        processes = list((getattr(self.pool, "_processes", None) or {}).values())
        stop(self)
        stopped.append(processes)

    def failing_create(plan, path):
        raise OSError("disk gone")

    monkeypatch.setattr(run._ProcessPool, "stop", recording_stop)
    monkeypatch.setattr(run, "create_or_resume", failing_create)
    with pytest.raises(OSError, match="disk gone"):
        make_dataset(spec(), tmp_path / "never.zarr", workers=2, task_function=fakes.fake_task,
                     progress=False)
    assert len(stopped) == 1 and stopped[0]  # the pool had started its workers
    assert not any(p.is_alive() for p in stopped[0])
    monkeypatch.undo()
    assert store.create_or_resume is run.create_or_resume
    assert not (tmp_path / "never.zarr").exists()
