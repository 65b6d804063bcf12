"""Reading a multi-channel CSV: geardyn.read_recording (one read for every channel) against the
reader it replaced (numpy.loadtxt, re-run once per channel analysed), in the same process.

The file: a time column and 8 channels, 250 000 rows (about 25 MB of text), in a temporary
folder; also gzipped. The speed estimate from the signal is timed on 10 s of a drifting mesh
tone at 25.6 kHz (the Gear0 recording's size), against one Hann spectrum of the same record.
"""

import gzip
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from geardyn import read_recording, signals

ROWS, CHANNELS, FS = 250_000, 8, 51200.0


def write(folder: Path) -> Path:
    rng = np.random.default_rng(0)
    t = np.arange(ROWS) / FS
    data = np.column_stack([t, rng.standard_normal((ROWS, CHANNELS))])
    path = folder / "rig.csv"
    header = "Time (s)," + ",".join(f"acc{j}" for j in range(CHANNELS))
    np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.8g")
    with open(path, "rb") as src, gzip.open(folder / "rig.csv.gz", "wb") as dst:
        shutil.copyfileobj(src, dst)
    return path


def best(fn, repeat=3):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        path = write(Path(tmp))
        size = path.stat().st_size / 1e6
        ours = best(lambda: read_recording(path))
        gz = best(lambda: read_recording(Path(tmp) / "rig.csv.gz"))
        once = best(lambda: np.loadtxt(path, delimiter=",", skiprows=1), repeat=1)
        print(f"CSV {size:.1f} MB, {CHANNELS} channels + time, {ROWS} rows")
        print(f"  read_recording (all channels)      {ours:7.3f} s")
        print(f"  read_recording of the .gz           {gz:7.3f} s")
        print(f"  numpy.loadtxt, once                 {once:7.3f} s   ratio {once / ours:5.1f}x")
        print(f"  numpy.loadtxt per channel ({CHANNELS}x)    {CHANNELS * once:7.3f} s   "
              f"ratio {CHANNELS * once / ours:5.1f}x")

    fs, z, f0 = 25600.0, 23, 33.33
    t = np.arange(int(10 * fs)) / fs
    theta = f0 * t + 0.02 * np.sin(2 * np.pi * 0.3 * t)
    x = np.cos(2 * np.pi * z * theta) + 0.05 * np.random.default_rng(1).standard_normal(t.size)
    speed = best(lambda: signals.estimate_speed(x, fs, z))
    nominal = best(lambda: signals.estimate_speed(x, fs, z, nominal_hz=f0))
    spectrum = best(lambda: signals.spectrum(x, fs, "hann"))
    print(f"estimate_speed, 10 s at 25.6 kHz: {speed:.3f} s from the spectrum, {nominal:.3f} s "
          f"near a nominal speed; {speed / spectrum:.1f}x / {nominal / spectrum:.1f}x one Hann "
          f"spectrum ({spectrum * 1e3:.1f} ms)")


if __name__ == "__main__":
    main()
