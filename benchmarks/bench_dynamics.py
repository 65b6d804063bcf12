"""Speed of the 6-DOF simulation, as ratios against baselines run in the same process.

1. ``simulate`` + ``signal()`` for 1 s of 51.2 kHz signal of the reference system: the default
   (``integrator="events"``, ``periodic=True``: two periods after the settle integrated and the
   record read from them, ``dynamics.steady_state``), the same integrator integrating the whole
   record (``periodic=False``), and ``integrator="rk4"`` integrating the whole record (the
   default before issue 15), interleaved: ratio to real time, and the budget split of a run.
2. Accuracy: each path's error against a reference DAQ (step / 8, the state stored at 8 fs
   instead of 2 fs) on the sensor signal and the pinion's y acceleration, 0.3 s; each
   integrator's point-sample error against a step/16 reference, and the same equations (the
   kernel's right-hand side as plain Python, ``rhs.py_func``) under
   ``scipy.integrate.solve_ivp`` (DOP853), its cost interpolated (log-log) at exactly the
   events integrator's error, timed on a 20 ms window and scaled to 1 s. The default's record
   is at least as accurate as the integrated one (part 2's first lines), so that cost is the
   baseline of all three ratios.
3. ``simulate_batch`` throughput in signal-seconds per wall-second (each run read as its sensor
   signal: the anti-alias filter runs on first access), all cores vs one, and the same runs
   on a process pool.
4. Dataset throughput: ``make_dataset`` of 8 samples of 1 s (Zarr store, noise, indicators)
   on 1 and 2 workers, whole run and steady (after the first result); ``bench_datasets.py``
   has more (``--sweep80``: issue 15's whole run).

Run: ``.venv/bin/python benchmarks/bench_dynamics.py [--contact geometric]`` (``make bench``
runs every benchmark); the default contact model is the library's (extended).
"""

from __future__ import annotations

import dataclasses
import math
import multiprocessing
import os
import sys
import time
import warnings
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import scipy.integrate

import geardyn
from geardyn.dynamics import _kernels as K
from geardyn.dynamics.model import reference_system
from geardyn.dynamics.simulate import _plan, simulate, simulate_batch


def best_of(repeat, func):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = func()
        times.append(time.perf_counter() - start)
    return min(times), result


def python_rhs(plan):
    """solve_ivp's f(t, y) on the kernel's equations, all in interpreted Python."""
    rhs = K.rhs.py_func  # calls K.accel etc.: swapped for their py_func by the caller
    params, table, n_table = plan.params, plan.table, plan.table.shape[0]

    def f(t, state):
        a = np.empty(6)
        rhs(t, state[:6], state[6:], params, table, n_table, a)
        return np.concatenate([state[6:], a])

    return f


def _relative(x, reference):
    return np.sqrt(np.mean((x - reference) ** 2)) / np.sqrt(np.mean((reference - reference.mean())
                                                                    ** 2))


def _error(response, reference, scale):
    return np.sqrt(np.mean((response.acceleration[1] - reference.acceleration[1]) ** 2)) / scale


PATHS = {  # name: simulate's keywords; the default first
    "default": {},
    "events integrated": {"periodic": False},
    "rk4 integrated": {"integrator": "rk4", "periodic": False},
}


def _sim(name, *args, **kwargs):
    """``simulate`` along path ``name`` of ``PATHS``."""
    return simulate(*args, **PATHS[name], **kwargs)


def budget(system, tvms, name, repeat=5):
    """Best-of times [s] of the parts of one 1 s run along path ``name``: plan, integration
    (for the default: settle, periods, check and the channels' set-up), the sensor signal
    (filter + housing; recomputed on every call) and the point samples (lazy)."""
    from geardyn.dynamics.simulate import _allocate, _finish, _integrator, _steady_state

    kwargs = PATHS[name]
    kernel = _integrator(kwargs.get("integrator", "events"))
    t_plan, plan = best_of(repeat, lambda: _plan(system, 1.0, (), 51200.0, None, tvms, None, True,
                                                 None))
    if kwargs.get("periodic", True):
        t_kernel, response = best_of(repeat, lambda: _steady_state(kernel, plan))
        assert response is not None, "the reference run is periodic"
        parts = {"plan": t_plan, "settle + 2 periods + check": t_kernel}
    else:
        def run_kernel():
            q, v, a, force, loss = (x[0] for x in _allocate(1, plan.n_store))
            kernel(plan.q0, plan.v0, plan.t0, plan.dt, plan.n_sub, plan.n_store, plan.params,
                   plan.table, plan.table.shape[0], plan.speed, q, v, a, force, loss)
            return q, v, a, force, loss

        t_kernel, out = best_of(repeat, run_kernel)
        response = _finish(plan, *out)
        parts = {"plan": t_plan, "kernel": t_kernel}
    parts["sensor signal (filter + housing)"] = best_of(repeat, response.signal)[0]
    parts["point samples (lazy)"] = best_of(repeat, response._channels.point_samples)[0]
    return parts


def main():
    warnings.simplefilter("ignore", geardyn.GearDesignWarning)
    # the default contact model (extended); ``--contact geometric`` for the seed's model
    contact = sys.argv[sys.argv.index("--contact") + 1] if "--contact" in sys.argv else None
    system = reference_system() if contact is None else reference_system(contact=contact)
    print(f"contact model: {system.contact}; load average {os.getloadavg()[0]:.2f}")
    tvms = geardyn.mesh_stiffness(system.pair)
    fs = 51200.0
    for name in PATHS:
        _sim(name, system, 0.2, stiffness=tvms).signal()  # load (or compile) the kernels

    # 1. one second of signal along each path, interleaved ------------------------------------
    def with_signal(response):  # the filter is lazy: time the sensor signal a user reads
        response.signal()
        return response

    def with_all_rows(response):  # every state row filtered (what to_xarray needs)
        response.displacement, response.velocity, response.acceleration  # noqa: B018
        return response

    t_sim = {name: math.inf for name in PATHS}
    for _ in range(7):
        for name in PATHS:
            t, response = best_of(1, lambda n=name: with_signal(_sim(
                n, system, 1.0, stiffness=tvms)))
            t_sim[name] = min(t_sim[name], t)
    for name in PATHS:
        print(f"[{name}] simulate + signal(), 1 s at 51.2 kHz: {t_sim[name] * 1e3:.1f} ms wall "
              f"= {1.0 / t_sim[name]:.1f}x faster than real time")
    for name in list(PATHS)[1:]:
        print(f"  ratio {name} / default: {t_sim[name] / t_sim['default']:.2f}")
    t_rows, _ = best_of(3, lambda: with_all_rows(simulate(system, 1.0, stiffness=tvms)))
    print(f"  default with all 18 state rows filtered: {t_rows * 1e3:.1f} ms")
    for name in PATHS:
        parts = budget(system, tvms, name)
        total = sum(parts.values())
        print(f"  [{name}] budget (best of 5 each): " + ", ".join(
            f"{part} {t * 1e3:.1f} ms ({t / total:.0%})" for part, t in parts.items()))

    # 2. accuracy, and solve_ivp on the same equations at the same accuracy -------------------
    import importlib

    simulate_module = importlib.import_module("geardyn.dynamics.simulate")
    runs = {name: _sim(name, system, 0.3, stiffness=tvms) for name in PATHS}
    oversample = simulate_module.OVERSAMPLE
    simulate_module.OVERSAMPLE = 8
    try:
        daq = simulate(system, 0.3, stiffness=tvms, periodic=False,
                       time_step=runs["events integrated"].time_step / 8)
    finally:
        simulate_module.OVERSAMPLE = oversample
    for name, r in runs.items():
        print(f"[{name}] RMS error against the reference DAQ (step/8, stored at 8 fs), 0.3 s: "
              f"sensor signal {_relative(r.signal(), daq.signal()):.2e}, pinion y acceleration "
              f"{_relative(r.acceleration[1], daq.acceleration[1]):.2e}, mesh force "
              f"{_relative(r.mesh_force, daq.mesh_force):.2e}")
    integrators = ("events", "rk4")
    window = 0.02  # s, after the settling time, point samples at fs (no filter on either side)
    ours = {name: simulate(system, window, stiffness=tvms, anti_alias=False, integrator=name)
            for name in integrators}
    step = ours["rk4"].time_step
    # the reference: the event integrator at step/16 (it converges at second order or better;
    # plain RK4 is first order across the friction reversals, so a step/8 RK4 run is 1e-3 off)
    fine = simulate(system, window, stiffness=tvms, anti_alias=False, time_step=step / 16)
    fine_rk4 = simulate(system, window, stiffness=tvms, anti_alias=False, time_step=step / 8,
                        integrator="rk4")
    scale = np.sqrt(np.mean(fine.acceleration[1] ** 2))
    errors = {name: _error(r, fine, scale) for name, r in ours.items()}
    for name in integrators:
        old = _error(ours[name], fine_rk4, scale)
        print(f"[{name}] point-sample error at the default step vs the step/16 reference: "
              f"{errors[name]:.2e} (RMS of y_p acceleration); vs a step/8 rk4 reference {old:.2e}")
    plan = _plan(system, window, (), fs, None, tvms, None, False, None)
    f = python_rhs(plan)
    state0 = np.concatenate([ours["rk4"].displacement[:, 0], ours["rk4"].velocity[:, 0]])
    t_eval = ours["rk4"].start_time + ours["rk4"].time
    compiled = {name: getattr(K, name) for name in ("accel", "accel_extended", "accel_any",
                                                     "table_position", "table_value")}
    for name, kernel in compiled.items():  # an all-Python baseline: no compiled code inside
        setattr(K, name, kernel.py_func)
    try:
        cost = _solve_ivp_at_our_accuracy(f, t_eval, state0, fine, scale, errors["events"],
                                          window) / window
    finally:
        for name, kernel in compiled.items():
            setattr(K, name, kernel)
    print(f"solve_ivp DOP853 at the events integrator's accuracy {errors['events']:.2e} "
          f"(interpolated): {cost:.1f} s per signal-second (from {window * 1e3:.0f} ms)")
    for name in PATHS:
        print(f"  [{name}] simulate + signal() is {cost / t_sim[name]:.0f}x faster")

    # 3. batch throughput: threads (prange) and processes, each run read as a sensor signal ---
    n_runs, duration = 8, 0.5
    systems = [dataclasses.replace(system, pinion_torque=10.0 + 2.0 * i) for i in range(n_runs)]
    simulate_batch(systems[:2], 0.01, stiffness=tvms)  # compile the parallel kernel
    cores = os.cpu_count() or 1

    def batch(workers=None):
        runs = simulate_batch(systems, duration, stiffness=tvms, workers=workers)
        return [r.signal(location="pinion") for r in runs]

    t_one, _ = best_of(2, lambda: batch(1))
    t_all, _ = best_of(2, batch)
    print(f"simulate_batch + signal(), {n_runs} x {duration} s: 1 thread "
          f"{n_runs * duration / t_one:.1f}, all {cores} cores {n_runs * duration / t_all:.1f} "
          f"signal-seconds per wall-second (speed-up {t_one / t_all:.2f}x)")
    with ProcessPoolExecutor(cores, mp_context=multiprocessing.get_context("spawn")) as pool:
        list(pool.map(_one_run, [(system, 0.01)] * cores))  # start and load the kernels
        t_proc, _ = best_of(2, lambda: list(pool.map(_one_run, [(s, duration) for s in systems])))
    print(f"the same runs on {cores} processes (simulate + signal() each): "
          f"{n_runs * duration / t_proc:.1f} signal-seconds per wall-second "
          f"(x{t_one / t_proc:.2f} the 1-thread batch)")

    # 4. dataset throughput on 1 and 2 workers --------------------------------------------------
    import tempfile
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bench_datasets import _spec, run

    with tempfile.TemporaryDirectory() as tmp:
        for workers in (1, 2):
            summary, _ = run(_spec(8, 1), workers, Path(tmp))
            print(f"make_dataset, 8 x 1 s, {workers} worker(s) (load average "
                  f"{os.getloadavg()[0]:.2f}): {summary.throughput:.1f} signal-s/s whole run "
                  f"({summary.wall_time:.1f} s, first result after "
                  f"{summary.first_result_time:.1f} s), steady {summary.steady_throughput:.1f}")


def _one_run(args):
    """One process-pool run: the mesh record is cached per process (as a dataset worker does)."""
    system, duration = args
    if system.pair not in _RECORDS:
        _RECORDS[system.pair] = geardyn.mesh_stiffness(system.pair)
    warnings.simplefilter("ignore", geardyn.GearDesignWarning)
    return simulate(system, duration, stiffness=_RECORDS[system.pair]).signal(location="pinion")


_RECORDS: dict = {}


def _solve_ivp_at_our_accuracy(f, t_eval, state0, fine, scale, our_error, window):
    """Wall time of DOP853 at our error: log-log interpolated between the two tolerances that
    bracket it (the looser one is less accurate than us, the tighter one more)."""
    runs = []
    for rtol in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8):
        start = time.perf_counter()
        sol = scipy.integrate.solve_ivp(f, (t_eval[0], t_eval[-1]), state0, method="DOP853",
                                        t_eval=t_eval, rtol=rtol, atol=rtol * 1e-6)
        elapsed = time.perf_counter() - start
        acc = np.array([f(t, y)[7] for t, y in zip(sol.t, sol.y.T, strict=True)])
        error = np.sqrt(np.mean((acc - fine.acceleration[1]) ** 2)) / scale
        print(f"  solve_ivp DOP853 rtol {rtol:.0e}: {elapsed:.2f} s for {window * 1e3:.0f} ms, "
              f"{sol.nfev} evaluations, error {error:.2e}")
        runs.append((error, elapsed))
        if error <= our_error:
            break
    if len(runs) == 1:
        return runs[0][1]
    (e_loose, t_loose), (e_tight, t_tight) = runs[-2], runs[-1]
    weight = math.log(e_loose / our_error) / math.log(e_loose / e_tight)
    return t_loose * (t_tight / t_loose) ** weight


if __name__ == "__main__":
    main()
