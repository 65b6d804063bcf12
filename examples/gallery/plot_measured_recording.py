"""
Analysing a recorded signal
===========================

A recording from an accelerometer is a file of channels; geardyn's analysis takes plain arrays,
so a measured record goes through exactly what a simulated one does. Here the "recording" is a
simulated cracked pinion with sensor noise, written as a data-acquisition system exports it: a
CSV file with a ``Time (s)`` column, the acceleration and a once-per-revolution tacho pulse.
:func:`geardyn.io.read_recording` reads every channel once, takes the sampling rate from the
time column, and the analysis follows the tacho: spectrum, time-synchronous average over the
pinion and condition indicators. ``geardyn analyze FILE --tacho tacho --teeth 23`` does the
same from the command line.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import geardyn
from geardyn import io, signals

# %%
# The recording: 0.3 s of a cracked pinion at 1800 rpm, 15 dB SNR, and its tacho.

system = geardyn.reference_system()
crack = [geardyn.RootCrack(gear="pinion", tooth=0, depth=1.5e-3, angle_deg=45.0, start=0.5)]
response = geardyn.simulate(system, duration=0.3, faults=crack)
t = response.time
acceleration = signals.add_noise(response.signal(), 15.0, np.random.default_rng(0))
# one 5 V pulse per pinion revolution, high for the first tenth of it
revolution = (response.start_time + t) * system.pinion_speed_rpm / 60.0
tacho = 5.0 * (np.mod(revolution, 1.0) < 0.1)
path = Path(tempfile.mkdtemp()) / "recording.csv"
np.savetxt(path, np.column_stack([t, acceleration, tacho]), delimiter=",",
           header="Time (s),acceleration,tacho", comments="", fmt="%.9g")

# %%
# Reading it back: every channel, the rate from the time column.

recording = io.read_recording(path)
print(recording.names, f"{recording.fs:.0f} Hz from the {recording.fs_source}")
x, pulse, fs = recording.data["acceleration"], recording.data["tacho"], recording.fs

# %%
# Spectrum, synchronous average over the pinion (23 teeth) following the tacho, indicators.

spec = signals.spectrum(x, fs)
average = signals.tsa(x, fs, tacho=pulse, teeth=23)
print(f"{average.revolutions} revolutions at {average.shaft_frequency_hz:.2f} Hz")
print({k: round(v, 3) for k, v in signals.indicators(average).as_dict().items()})

fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 5.5))
ax1.semilogy(spec.frequency_hz, spec.amplitude, lw=0.7)
ax1.set(xlabel="frequency [Hz]", ylabel="amplitude [m/s$^2$]", xlim=(0, 5000))
angle_deg = np.degrees(average.angle)
ax2.plot(angle_deg, average.average, lw=0.8, label="synchronous average")
ax2.plot(angle_deg, average.residual, lw=0.8, label="residual (mesh harmonics removed)")
ax2.set(xlabel="pinion angle from the tacho pulse [deg]", ylabel="acceleration [m/s$^2$]")
ax2.legend(fontsize=8)
fig.tight_layout()
plt.show()
