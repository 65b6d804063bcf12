"""
A fluctuating speed and the tacho
=================================

Real rigs never turn at a constant speed. Here the pinion's speed varies by +-5 % at 2 Hz
(``simulate(..., speed_ratio=r)``, the ratio to the nominal 1800 rpm per output sample). The
mesh lines smear over a band in the spectrum, and a synchronous average that assumes a constant
speed blurs the crack's signature; the same average driven by a once-per-revolution tacho pulse
(as a key-phasor gives) follows the shaft from one revolution to the next and recovers much of
it (the speed still changes a little within each revolution, which the tacho cannot see).
"""

import matplotlib.pyplot as plt
import numpy as np

import geardyn
from geardyn import signals

system = geardyn.reference_system()
crack = [geardyn.RootCrack(gear="pinion", tooth=0, depth=1.5e-3, angle_deg=45.0, start=0.5)]
fs, duration = 51200.0, 0.5
t = np.arange(int(duration * fs)) / fs
ratio = 1.0 + 0.05 * np.sin(2 * np.pi * 2.0 * t)
steady = geardyn.simulate(system, duration, faults=crack, fs=fs)
varying = geardyn.simulate(system, duration, faults=crack, fs=fs, speed_ratio=ratio)

# %%
# The tacho: a pulse during the first tenth of every pinion revolution, from the simulated
# shaft angle.

tacho = (np.mod(varying.pinion_angle, 2 * np.pi) < 0.2 * np.pi).astype(float)
shaft_hz = system.pinion_speed_rpm / 60.0

fig, ax = plt.subplots(figsize=(8, 3.2))
for response, label in ((steady, "constant speed"), (varying, "speed +-5 % at 2 Hz")):
    spec = signals.spectrum(response.signal(), fs)
    band = (spec.frequency_hz > 1200) & (spec.frequency_hz < 1560)
    ax.semilogy(spec.frequency_hz[band], spec.amplitude[band], lw=0.8, label=label)
ax.set(xlabel="frequency [Hz]", ylabel="amplitude [m/s$^2$]", title="around 2 f_m = 1380 Hz")
ax.legend(fontsize=8)
fig.tight_layout()

# %%
# Synchronous averages of the varying-speed record: assuming the nominal speed, and following
# the tacho. NA4 (the residual's kurtosis) shows what each average keeps of the crack.

x = varying.signal()
assumed = signals.tsa(x, fs, shaft_frequency_hz=shaft_hz, teeth=23)
tracked = signals.tsa(x, fs, tacho=tacho, teeth=23)
reference = signals.tsa(steady.signal(), fs, shaft_frequency_hz=shaft_hz, teeth=23)
for name, average in (("constant speed", reference), ("varying, nominal speed", assumed),
                      ("varying, tacho", tracked)):
    print(f"{name:24s} NA4 = {signals.na4(average.residual):7.2f}")

fig, ax = plt.subplots(figsize=(8, 3.5))
for average, label in ((assumed, "nominal speed assumed"), (tracked, "following the tacho")):
    ax.plot(np.degrees(average.angle), average.residual, lw=0.8, label=label)
ax.set(xlabel="pinion angle [deg]", ylabel="TSA residual [m/s$^2$]")
ax.legend(fontsize=8)
fig.tight_layout()
plt.show()
