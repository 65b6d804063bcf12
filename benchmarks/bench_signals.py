"""Signal analysis speed on the reference record (1 s at 51.2 kHz, pinion 23 teeth at 30 Hz).

Baselines run in the same process: the TSA against the same angular resampling done with
``scipy.interpolate.CubicSpline`` (the obvious implementation), the spectrum against
``scipy.signal.periodogram`` with the same window and scaling.
"""

import timeit

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.signal import periodogram

from geardyn import signals

FS, F_SHAFT, TEETH = 51200.0, 30.0, 23


def record():
    t = np.arange(int(FS)) / FS
    x = np.cos(2 * np.pi * 690 * t) + 0.5 * np.cos(2 * np.pi * 1380 * t + 0.4)
    return signals.add_noise(x, 10.0, 0)


def tsa_cubic_spline(x):
    n_points, revolutions = 1725, 29
    turns = (np.arange(revolutions)[:, None] + np.arange(n_points) / n_points).ravel()
    spline = CubicSpline(np.arange(x.size) / FS, x)
    return spline(turns / F_SHAFT).reshape(revolutions, n_points).mean(axis=0)


def best_ms(fn, number=20):
    return 1e3 * min(timeit.repeat(fn, number=number, repeat=5)) / number


def main():
    x = record()
    ours = signals.tsa(x, FS, F_SHAFT, teeth=TEETH)
    gap = np.abs(ours.average - tsa_cubic_spline(x)).max() / np.abs(ours.average).max()
    t_tsa = best_ms(lambda: signals.tsa(x, FS, F_SHAFT, teeth=TEETH))
    t_base = best_ms(lambda: tsa_cubic_spline(x))
    t_ind = best_ms(lambda: signals.indicators(ours))
    t_all = best_ms(lambda: signals.indicators(x, FS, F_SHAFT, teeth=TEETH))
    t_spec = best_ms(lambda: signals.spectrum(x, FS, "hann"))
    t_pgram = best_ms(lambda: periodogram(x, FS, "hann", scaling="spectrum"))
    t_side = best_ms(lambda: signals.sidebands(x, FS, 690.0, F_SHAFT))
    print(f"tsa (B-spline)           {t_tsa:7.2f} ms   CubicSpline baseline {t_base:7.2f} ms"
          f"   ratio {t_base / t_tsa:5.2f}x   max relative gap {gap:.1e}")
    print(f"indicators(TSA)          {t_ind:7.2f} ms")
    print(f"indicators(raw signal)   {t_all:7.2f} ms   (tsa + indicators)")
    print(f"spectrum (hann)          {t_spec:7.2f} ms   periodogram baseline {t_pgram:7.2f} ms"
          f"   ratio {t_pgram / t_spec:5.2f}x")
    print(f"sidebands (flat-top)     {t_side:7.2f} ms   (spectrum + 39 peak searches)")


if __name__ == "__main__":
    main()
