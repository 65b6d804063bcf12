"""The sensor-signal path of a simulated record (anti-alias filter + housing), new vs old.

One 1 s record at 51.2 kHz of the reference system is integrated once; then, from the same
kernel outputs, each way of reading it is timed with the path before issue 15's signal pass
(a faithful copy below: the polyphase FIR with per-row copies, the bearing force as (2,
n_stored) numpy temporaries, the accelerance recomputed per call, index arrays for the point
samples) and with today's, interleaved, best of ``REPEAT``:

- ``signal()``: the housing sensor (the default), the dataset's read;
- ``signal(location="pinion")``: a bearing (two filtered rows);
- ``acceleration``: the six rows of one quantity;
- ``to_xarray()``: all 18 rows, the transmission error and the housing acceleration.

Each includes building the ``Response`` from the kernel's outputs (``_finish``: point samples
of the mesh force and the contact flag), as ``simulate`` does. The outputs of both paths are
compared (max difference over the peak).

Run: ``.venv/bin/python benchmarks/bench_signal_path.py``.
"""

from __future__ import annotations

import math
import os
import time
import warnings

import numpy as np
from numba import njit

import geardyn
from geardyn._schema import SENSOR_LOCATIONS, SENSOR_QUANTITIES
from geardyn._validate import require_choice, require_finite_array, require_in_range
from geardyn.dynamics.housing import _finite, bearing_force
from geardyn.dynamics.model import reference_system
from geardyn.dynamics.response import Response
from geardyn.dynamics.simulate import _allocate, _finish, _integrator, _plan

REPEAT = 30


# --- the old path (main before the signal pass), copied -----------------------------------
@njit(cache=True)
def old_fir_decimate(x, taps, factor, out):
    n_taps = taps.size
    half = n_taps // 2
    n_out = out.shape[1]
    for r in range(x.shape[0]):
        phases = [x[r, p::factor].copy() for p in range(factor)]
        centre = phases[half % factor]
        offset = half // factor
        for j in range(n_out):
            out[r, j] = taps[half] * centre[j + offset]
        for k in range(half):
            wk = taps[k]
            if wk == 0.0:
                continue
            mirror = n_taps - 1 - k
            lo = phases[k % factor]
            hi = phases[mirror % factor]
            lo_off = k // factor
            hi_off = mirror // factor
            for j in range(n_out):
                out[r, j] += wk * (lo[j + lo_off] + hi[j + hi_off])
    return out


class OldChannels:
    QUANTITIES = ("displacement", "velocity", "acceleration")

    def __init__(self, plan, q, v, a):
        self._raw = dict(zip(self.QUANTITIES, (q, v, a), strict=True))
        self._fir = plan.fir
        self._step = plan.oversample
        self._n_out = plan.n_out
        self._rows: dict = {}

    def row(self, quantity, dof):
        key = (quantity, dof)
        if key not in self._rows:
            raw = self._raw[quantity][dof:dof + 1]
            if self._fir is None:
                out = raw[0]
            else:
                out = old_fir_decimate(raw, self._fir, self._step, np.empty((1, self._n_out)))[0]
            self._rows[key] = out
        return self._rows[key]

    def decimate(self, raw):
        raw = np.ascontiguousarray(raw)
        if self._fir is None:
            return raw
        return old_fir_decimate(raw, self._fir, self._step,
                                np.empty((raw.shape[0], self._n_out)))

    def raw(self, quantity):
        return self._raw[quantity]

    def block(self, quantity):
        return np.stack([self.row(quantity, d) for d in range(6)])

    def point_samples(self):
        # the old response held them as fields, sampled by old_finish (Response reads them here)
        return self.points


def old_housing_acceleration(force, fs, housing):
    """The one-way branch of ``housing.housing_acceleration`` (input checks included)."""
    force = require_finite_array("bearing_force", force)
    fs = require_in_range("fs", fs, 0.0, 1e8, low_open=True)
    n = force.shape[-1]
    freq = np.fft.rfftfreq(n, 1.0 / fs)
    spectrum = np.fft.rfft(force, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        gain = housing.accelerance(freq)
        if n % 2 == 0:
            gain[-1] = gain[-1].real
        acceleration = np.fft.irfft(spectrum * gain, n=n, axis=-1)
    return _finite(acceleration, housing)


class OldResponse(Response):
    def signal(self, direction_deg=None, location="housing", quantity="acceleration"):
        location = require_choice("location", location, SENSOR_LOCATIONS)
        quantity = require_choice("quantity", quantity, SENSOR_QUANTITIES)
        angle = math.radians(90.0 if direction_deg is None else
                             require_in_range("direction_deg", direction_deg, -360.0, 360.0))
        if location == "housing":
            x, y = self.housing_acceleration()
        else:
            first = 0 if location == "pinion" else 3
            x, y = self._channels.row(quantity, first), self._channels.row(quantity, first + 1)
        return math.cos(angle) * x + math.sin(angle) * y

    def housing_acceleration(self):
        channels = self._channels
        force = channels.decimate(bearing_force(self.system, channels.raw("displacement"),
                                                channels.raw("velocity")))
        return old_housing_acceleration(force, self.fs, self.system.housing)


def old_finish(plan, q, v, a, force, loss):
    start = plan.n_skip
    q, v, a = q[:, start:], v[:, start:], a[:, start:]
    force, loss = force[start:], loss[start:]
    step = plan.oversample
    half = 0 if plan.fir is None else plan.fir.size // 2
    centre = half + step * np.arange(plan.n_out)
    force_out = force[centre]
    loss_out = loss[centre].copy()
    for back in range(1, step):
        earlier = centre - back
        valid = earlier >= 0
        loss_out[valid] |= loss[earlier[valid]]
    channels = OldChannels(plan, q, v, a)
    channels.points = (force_out, loss_out)
    return OldResponse(time=np.arange(plan.n_out) / plan.fs, fs=plan.fs, system=plan.system,
                       faults=plan.faults, start_time=plan.start_time, time_step=plan.dt,
                       pinion_angle=plan.pinion_angle,
                       _channels=channels)  # type: ignore[arg-type]


# --- the benchmark --------------------------------------------------------------------------
READS = {
    "signal() housing": lambda r: r.signal(),
    "signal() pinion bearing": lambda r: r.signal(location="pinion"),
    "acceleration (6 rows)": lambda r: r.acceleration,
    "to_xarray()": lambda r: r.to_xarray(),
}


def _arrays(result):
    """The numeric arrays of a read (an xarray.Dataset: each data variable)."""
    if isinstance(result, np.ndarray):
        return {"": result}
    return {name: np.asarray(var.values, dtype=float) for name, var in result.data_vars.items()}


def main():
    warnings.simplefilter("ignore", geardyn.GearDesignWarning)
    system = reference_system()
    tvms = geardyn.mesh_stiffness(system.pair)
    plan = _plan(system, 1.0, (), 51200.0, None, tvms, None, True, None)
    q, v, a, force, loss = (x[0] for x in _allocate(1, plan.n_store))
    _integrator("events")(plan.q0, plan.v0, plan.t0, plan.dt, plan.n_sub, plan.n_store,
                          plan.params, plan.table, plan.table.shape[0], plan.speed, q, v, a,
                          force, loss)
    out = (q, v, a, force, loss)
    paths = {"old": old_finish, "new": _finish}
    print(f"1 s record at 51.2 kHz of the reference system ({plan.n_store} stored samples, FIR "
          f"{plan.fir.size} taps, oversample {plan.oversample}); load average "
          f"{os.getloadavg()[0]:.2f}; best of {REPEAT}, old and new interleaved")
    for name, read in READS.items():
        results = {path: _arrays(read(finish(plan, *out))) for path, finish in paths.items()}
        worst = max(float(np.max(np.abs(results["new"][k] - old)) / np.max(np.abs(old)))
                    for k, old in results["old"].items() if np.any(old))
        best = {path: np.inf for path in paths}
        for _ in range(REPEAT):
            for path, finish in paths.items():
                start = time.perf_counter()
                read(finish(plan, *out))
                best[path] = min(best[path], time.perf_counter() - start)
        print(f"  {name:24s}: old {best['old'] * 1e3:6.2f} ms, new {best['new'] * 1e3:6.2f} ms,"
              f" ratio {best['old'] / best['new']:5.2f}x; max |new - old| / peak {worst:.1e}")
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
