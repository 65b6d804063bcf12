"""Cheap deterministic task functions (and a store comparison) for the dataset tests.

Importable by name (tests/datasets is put on sys.path by conftest.py) so that spawned worker
processes and Dask workers can unpickle them.
"""

import math
import os
import time

import numpy as np
import xarray as xr

from geardyn.datasets import SampleResult, noise_rng

TEETH = 23


def clean_signal(spec, task):
    """A mesh-frequency tone whose amplitude encodes the torque and the fault fields."""
    n = int(round(spec.duration * spec.fs))
    t = np.arange(n) / spec.fs
    speed = task.operating.get("pinion_speed_rpm", 1800.0)
    torque = task.operating.get("pinion_torque", 10.0)
    severity = sum(float(f.get("depth", 0.0)) for f in task.faults)
    f_mesh = speed / 60.0 * TEETH
    return torque * (1.0 + 1e3 * severity) * np.sin(2 * math.pi * f_mesh * t)


def fake_task(spec, task):
    """Tone + seeded noise per sample; a crack deeper than 3 mm "diverges" (raises)."""
    if any(f.get("depth", 0.0) > 3e-3 for f in task.faults):
        raise FloatingPointError("fake divergence: depth > 3 mm")
    delay = float(os.environ.get("GEARDYN_FAKE_DELAY", "0"))
    if delay:
        time.sleep(delay)
    clean = clean_signal(spec, task)
    out = []
    for index, snr_db, _ in task.samples:
        x = clean
        if math.isfinite(snr_db):
            sigma = np.sqrt(np.mean(clean**2) / 10 ** (snr_db / 10))
            x = clean + sigma * noise_rng(spec, index).standard_normal(clean.size)
        signals = {"acceleration": x, "mesh_force": 2.0 * clean, "transmission_error": clean * 1e-6}
        rms = float(np.sqrt(np.mean(x**2)))
        peak = float(np.max(np.abs(x)))
        values = {"rms": rms, "peak": peak, "crest_factor": peak / rms,
                  "kurtosis": float(np.mean((x - x.mean()) ** 4) / np.var(x) ** 2)}
        out.append(SampleResult(index, {k: signals[k] for k in spec.signals},
                                {k: values.get(k, math.nan) for k in spec.indicators}))
    return out


CALLS = []  # task indices run in this process by counting_task (serial runs only)
STOP_AFTER = [None]  # counting_task raises KeyboardInterrupt once this many tasks have run


def counting_task(spec, task):
    """fake_task that records each call and can simulate a Ctrl-C after a number of tasks."""
    if STOP_AFTER[0] is not None and len(CALLS) >= STOP_AFTER[0]:
        raise KeyboardInterrupt
    CALLS.append((task.index, tuple(s[0] for s in task.samples)))
    return fake_task(spec, task)


# --- comparing stores ----------------------------------------------------------------


def arrays(path):
    """Every variable and coordinate of a store, loaded, and its attributes but the timestamp."""
    ds = xr.open_zarr(path).load()
    attrs = {k: v for k, v in ds.attrs.items() if k != "created_utc"}
    return {name: ds[name].values for name in ds.variables}, attrs


def assert_same_store(a, b):
    (va, aa), (vb, ab) = arrays(a), arrays(b)
    assert aa == ab and va.keys() == vb.keys()
    for name in va:
        assert va[name].dtype == vb[name].dtype, name
        assert np.array_equal(va[name], vb[name], equal_nan=va[name].dtype.kind == "f"), name
