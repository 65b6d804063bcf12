"""Condition indicators of dataset samples (issue 15): ``signals.indicators`` on the records of
the issue's sweep (``bench_datasets.SWEEP80``: 1 s at 51.2 kHz, float32, pinion 23 teeth at
20 .. 65 Hz, healthy and a 1 mm crack), against the implementation before issue 15's speed-up
(commit c44c231), kept below as the baseline and run in the same process.

Prints:

1. per sample, the time of each (best of repeats) and their ratio, in a child process that
   only loads the records, with glibc's malloc in two states set by ``mallopt``: *fresh*,
   its default thresholds fixed, where every block of 128 kB or more that the heap has no
   free room for is a new mapping, paid in page faults at first touch (the old code made
   some twenty such blocks per call, R N = 49 000 points of float64); *warm*, large blocks
   kept in the heap and reused. A process's heap is somewhere between, depending on what it
   did before (after a simulation's large arrays are freed, nearer warm);
2. whether the two TSAs are bit-identical, and the largest relative difference of each
   indicator between the two over the samples;
3. the time per task of ``datasets.simulate_task`` (simulation, noise, indicators: the
   dataset's own loop, the heap as it comes) with the old and the new ``indicators``.

    python benchmarks/bench_indicators.py [--samples 8]
"""

from __future__ import annotations

import argparse
import importlib
import sys
import timeit
import warnings
from pathlib import Path

import numpy as np
from numba import njit

from geardyn import signals
from geardyn._validate import require_int, require_positive
from geardyn.signals._checks import as_signal, freeze, require_fs, require_positive_ints

sys.path.insert(0, str(Path(__file__).resolve().parent))
FS = 51200.0

# ---- the baseline: tsa (constant speed) and indicators as they were at c44c231 ----------------
_POLE = np.sqrt(3.0) - 2.0
_PAD = 12


@njit(cache=False)
def _old_one_pole(x, gain, pole, state):
    out = np.empty_like(x)
    for n in range(x.size):
        y = gain * x[n] + state
        out[n] = y
        state = pole * y
    return out


def _old_spline_coefficients(x):
    k = np.arange(1, _PAD + 1)
    head = np.polynomial.polynomial.polyfit(np.arange(4.0), x[:4], 3)
    tail = np.polynomial.polynomial.polyfit(np.arange(4.0), x[-4:], 3)
    padded = np.concatenate([
        np.polynomial.polynomial.polyval(-k[::-1], head), x,
        np.polynomial.polynomial.polyval(3.0 + k, tail),
    ])
    n0 = min(padded.size, 40)
    c0 = np.dot(_POLE ** np.arange(n0), padded[:n0])
    causal = _old_one_pole(padded[1:], 1.0, _POLE, _POLE * c0)
    causal = np.concatenate([[c0], causal])
    last = (_POLE / (_POLE * _POLE - 1.0)) * (causal[-1] + _POLE * causal[-2])
    anticausal = _old_one_pole(np.ascontiguousarray(causal[-2::-1]), -_POLE, _POLE, _POLE * last)
    return 6.0 * np.concatenate([anticausal[::-1], [last]])


def _old_spline_evaluate(coefficients, position):
    u = position + _PAD
    i = u.astype(np.intp)
    s = u - i
    r = 1.0 - s
    s2 = s * s
    w0 = r * r * r * (1.0 / 6.0)
    w1 = (2.0 / 3.0) - s2 * (1.0 - 0.5 * s)
    w3 = s2 * s * (1.0 / 6.0)
    w2 = 1.0 - w0 - w1 - w3
    c = coefficients
    return w0 * c[i - 1] + w1 * c[i] + w2 * c[i + 1] + w3 * c[i + 2]


def _old_decompose(average, teeth, revolutions, shaft_frequency_hz):
    x = as_signal("average", average, min_length=4)
    n = x.size
    top_order = n // 2
    n_mesh_harmonics = top_order // teeth
    mesh = teeth * np.arange(1, n_mesh_harmonics + 1)
    spectrum = np.fft.rfft(x)
    is_mesh = np.zeros(top_order + 1, dtype=bool)
    is_mesh[mesh] = True
    removed = is_mesh.copy()
    removed[0] = True
    residual_removed = removed.copy()
    sidebands = np.concatenate([mesh - 1, mesh + 1])
    removed[sidebands[sidebands <= top_order]] = True
    regular = np.fft.irfft(np.where(is_mesh, spectrum, 0.0), n)
    residual = np.fft.irfft(np.where(residual_removed, 0.0, spectrum), n)
    difference = np.fft.irfft(np.where(removed, 0.0, spectrum), n)
    angle = 2.0 * np.pi * np.arange(n) / n
    x = x.copy()
    freeze(angle, x, regular, residual, difference)
    return signals.TSA(angle, x, regular, residual, difference, teeth, n, revolutions,
                       shaft_frequency_hz, tuple(int(m) for m in mesh), 0)


def old_tsa(signal, fs, f_shaft, teeth):
    """The constant-speed path of ``signals.tsa`` at c44c231 (vectorised spline, numpy mean)."""
    x = as_signal("signal", signal)
    fs = require_fs(fs)
    teeth = require_int("teeth", teeth, low=1)
    f_shaft = require_positive("shaft_frequency_hz", f_shaft)
    revolutions = int(np.floor((x.size - 1) / fs * f_shaft + 1e-9))
    n_points = int(teeth * np.ceil(fs / f_shaft / teeth - 1e-9))
    turns = (np.arange(revolutions)[:, None] + np.arange(n_points)[None, :] / n_points).ravel()
    times = turns / f_shaft
    first = max(0, int(np.floor(times[0] * fs)) - 16)
    last = min(x.size, int(np.ceil(times[-1] * fs)) + 17)
    position = np.clip(times * fs - first, 0.0, last - first - 1.0)
    values = _old_spline_evaluate(_old_spline_coefficients(x[first:last]), position)
    average = values.reshape(revolutions, n_points).mean(axis=0)
    return _old_decompose(average, teeth, revolutions, f_shaft)


def old_indicators(signal, fs, f_shaft, teeth, ser_harmonics=(1, 2, 3), ser_orders=6):
    """``signals.indicators`` at c44c231: one public function per indicator, each from scratch."""
    # the module (geardyn.signals.indicators is also the name of the function); the
    # per-indicator functions it calls are those of c44c231 (only their shared cores moved)
    m = importlib.import_module("geardyn.signals.indicators")
    result = old_tsa(signal, fs, f_shaft, teeth)
    harmonics = require_positive_ints("ser_harmonics", ser_harmonics)
    x, d = result.average, result.difference
    return result, m.Indicators(
        rms=m.rms(x), peak=float(np.max(np.abs(x))), crest_factor=m.crest_factor(x),
        kurtosis=m.kurtosis(x), fm0=m.fm0(x, result.teeth, len(result.mesh_orders)),
        fm4=m.fm4(d), na4=m.na4(result.residual), m6a=m.m6a(d), m8a=m.m8a(d),
        energy_ratio=m.energy_ratio(d, result.regular),
        ser=tuple(float(v) for v in m.tsa_sideband_energy_ratio(x, result.teeth, harmonics,
                                                                   ser_orders)),
        ser_harmonics=harmonics)


# ---- the samples and the comparison ----------------------------------------------------------

def sweep_samples(count: int):
    """(label, float32 record, shaft frequency [Hz], teeth) of ``count`` tasks of SWEEP80 spread
    over its speeds, healthy and cracked."""
    from bench_datasets import SWEEP80

    from geardyn import datasets

    spec = datasets.parse_spec(SWEEP80)
    tasks = datasets.plan_sweep(spec).tasks
    picks = np.linspace(0, len(tasks) - 1, count).round().astype(int)
    out = []
    for k in picks:
        task = tasks[int(k)]
        record = datasets.simulate_task(spec, task)[0].signals["acceleration"]
        rpm = task.operating["pinion_speed_rpm"]
        out.append((f"{task.case}@{rpm:.0f}rpm/{task.operating['pinion_torque']:.0f}Nm",
                    record, rpm / 60.0, 23))
    return out


def best_ms(fn, number=20, repeat=5):
    return 1e3 * min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def heap(state: str) -> bool:
    """Set glibc's malloc thresholds: "fresh" (its defaults, 128 kB, fixed) or "warm" (large
    blocks kept in the heap); False where there is no glibc."""
    import ctypes

    try:
        mallopt = ctypes.CDLL("libc.so.6").mallopt
    except (OSError, AttributeError):
        return False
    trim, mmap = (-1, -3)  # M_TRIM_THRESHOLD, M_MMAP_THRESHOLD
    size = 128 * 1024 if state == "fresh" else 256 * 1024 * 1024
    return bool(mallopt(mmap, size) and mallopt(trim, size))


def per_task_ms(count: int, repeat: int = 3) -> tuple[float, float]:
    """Mean over ``count`` SWEEP80 tasks of the best time of ``simulate_task``, with the old
    and the new ``indicators`` (``simulate_task`` imports it from geardyn.signals per call)."""
    from bench_datasets import SWEEP80

    import geardyn.signals
    from geardyn import datasets

    spec = datasets.parse_spec(SWEEP80)
    tasks = datasets.plan_sweep(spec).tasks
    picks = np.linspace(0, len(tasks) - 1, count).round().astype(int)
    new = geardyn.signals.indicators

    def old(signal, fs, shaft_frequency_hz, *, teeth):
        return old_indicators(signal, fs, shaft_frequency_hz, teeth)[1]

    times = {"old": [], "new": []}
    for k in picks:
        best = {"old": np.inf, "new": np.inf}
        for _ in range(repeat):
            for name, function in (("old", old), ("new", new)):
                geardyn.signals.indicators = function
                try:
                    start = timeit.default_timer()
                    datasets.simulate_task(spec, tasks[int(k)])
                    best[name] = min(best[name], timeit.default_timer() - start)
                finally:
                    geardyn.signals.indicators = new
        for name in times:
            times[name].append(1e3 * best[name])
    return float(np.mean(times["old"])), float(np.mean(times["new"]))


def timings(x, f_shaft, teeth) -> tuple[float, float]:
    """Best time [ms] of the old and of the new indicators of one record."""
    t_old = best_ms(lambda: old_indicators(x, FS, f_shaft, teeth))
    t_new = best_ms(lambda: signals.indicators(x, FS, f_shaft, teeth=teeth))
    return t_old, t_new


def child(path: str, state: str) -> None:
    """Time the records saved at ``path`` with the heap in ``state``; print one JSON line."""
    import json

    heap(state)
    warnings.simplefilter("ignore")
    with np.load(path) as saved:
        records = [(saved[f"x{k}"], float(saved["f_shaft"][k]))
                   for k in range(saved["f_shaft"].size)]
    rows = []
    for x, f_shaft in records:
        signals.indicators(x, FS, f_shaft, teeth=23)  # the compiled kernels loaded
        rows.append(timings(x, f_shaft, 23))
    print(json.dumps(rows))


def main(argv=None) -> None:
    import json
    import subprocess
    import tempfile

    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--samples", type=int, default=8)
    parser.add_argument("--child", nargs=2, metavar=("RECORDS", "HEAP"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        child(*args.child)
        return
    warnings.simplefilter("ignore")
    samples = sweep_samples(args.samples)
    tasks = min(len(samples), 8)
    t_old, t_new = per_task_ms(tasks)
    worst: dict[str, float] = {}
    identical = 0
    for _, x, f_shaft, teeth in samples:
        old_parts, old = old_indicators(x, FS, f_shaft, teeth)
        new_parts = signals.tsa(x, FS, f_shaft, teeth=teeth)
        new = signals.indicators(x, FS, f_shaft, teeth=teeth).as_dict()
        identical += all(np.array_equal(getattr(old_parts, k), getattr(new_parts, k))
                         for k in ("average", "regular", "residual", "difference"))
        for name, want in old.as_dict().items():
            worst[name] = max(worst.get(name, 0.0), abs(new[name] - want) / abs(want))
    states = ("fresh", "warm") if heap("warm") else ("as it comes",)
    columns = {}
    with tempfile.TemporaryDirectory() as tmp:
        path = str(Path(tmp) / "records.npz")
        np.savez(path, f_shaft=np.array([s[2] for s in samples]),
                 **{f"x{k}": s[1] for k, s in enumerate(samples)})
        for state in states:
            out = subprocess.run([sys.executable, __file__, "--child", path, state],
                                 capture_output=True, text=True, check=True).stdout
            columns[state] = json.loads(out.strip().splitlines()[-1])
    print("indicators(float32 record, fs, f_shaft, teeth=23) [ms], best of 5 x 20 calls")
    print(f"{'sample':28s}" + "".join(f"{'old ' + s:>14s}{'new':>7s}{'ratio':>7s}"
                                      for s in states))
    for k, (label, *_) in enumerate(samples):
        print(f"{label:28s}" + "".join(f"{columns[s][k][0]:14.2f}{columns[s][k][1]:7.2f}"
                                       f"{columns[s][k][0] / columns[s][k][1]:7.2f}"
                                       for s in states))
    row = f"{'mean':28s}"
    for state in states:
        old_ms, new_ms = np.mean(columns[state], axis=0)
        row += f"{old_ms:14.2f}{new_ms:7.2f}{old_ms / new_ms:7.2f}"
    print(row)
    print(f"TSA (average, regular, residual, difference) bit-identical in {identical} of "
          f"{len(samples)} samples; largest relative difference new vs old, per indicator:")
    for name, value in worst.items():
        print(f"  {name:14s} {value:.1e}")
    print(f"datasets.simulate_task per task [ms], mean over {tasks} tasks (heap as it came): "
          f"old indicators {t_old:.1f}, new {t_new:.1f} (saved {t_old - t_new:.1f} ms, "
          f"ratio {t_old / t_new:.2f})")


if __name__ == "__main__":
    main()
