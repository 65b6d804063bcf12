"""
Analysing a recorded signal
===========================

A recording from an accelerometer is a file of samples; geardyn's analysis takes plain arrays,
so a measured record goes through exactly what a simulated one does. Here the "recording" is
a simulated cracked pinion with sensor noise written to a CSV file (a time column and an
acceleration column, as a data-acquisition system exports it), then read back with
:func:`geardyn.io.read_signal` and analysed: spectrum, time-synchronous average over the pinion
and condition indicators. ``geardyn analyze FILE --shaft-hz 30 --teeth 23`` does the same.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import geardyn
from geardyn import io, signals

# %%
# The recording: 0.3 s of a cracked pinion at 1800 rpm, with noise at 15 dB SNR.

system = geardyn.reference_system()
crack = [geardyn.RootCrack(gear="pinion", tooth=0, depth=1.5e-3, angle_deg=45.0, start=0.5)]
response = geardyn.simulate(system, duration=0.3, faults=crack)
noisy = signals.add_noise(response.signal(), 15.0, np.random.default_rng(0))
path = Path(tempfile.mkdtemp()) / "recording.csv"
io.write_signal_csv(path, noisy, response.fs)

# %%
# Reading it back: the sampling rate comes from the time column.

record = io.read_signal(path)
x, fs = record.values, record.fs
print(f"{x.size} samples at {fs:.0f} Hz")

# %%
# Spectrum, synchronous average and indicators. The pinion turns at 30 Hz and has 23 teeth.

shaft_hz, teeth = 30.0, 23
spec = signals.spectrum(x, fs)
average = signals.tsa(x, fs, shaft_frequency_hz=shaft_hz, teeth=teeth)
print(signals.indicators(average).as_dict())

fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 5.5))
ax1.semilogy(spec.frequency_hz, spec.amplitude, lw=0.7)
ax1.set(xlabel="frequency [Hz]", ylabel="amplitude [m/s$^2$]", xlim=(0, 5000))
angle_deg = np.linspace(0.0, 360.0, average.average.size, endpoint=False)
ax2.plot(angle_deg, average.average, lw=0.8, label="synchronous average")
ax2.plot(angle_deg, average.residual, lw=0.8, label="residual (mesh harmonics removed)")
ax2.set(xlabel="pinion angle [deg]", ylabel="acceleration [m/s$^2$]")
ax2.legend(fontsize=8)
fig.tight_layout()
plt.show()
