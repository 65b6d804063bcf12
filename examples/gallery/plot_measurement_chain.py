"""
A simulated signal that looks measured
======================================

A simulation gives the pair's vibration at a perfectly constant speed with no other source, so
its spectrum holds the mesh harmonics and nothing else, and a constant-speed synchronous average
keeps all of the mesh line. A measured record does not: the speed drifts, other machines add
lines, the floor is coloured. ``geardyn.measurement.MeasurementChain`` adds these inside the one
pipeline (``geardyn.Scenario(chain=...)``): the speed fluctuation drives the simulation itself
(the stiffness is read at the integrated shaft angle), the lines and the floor are added to the
sensor signal, each from its own seeded stream.

The chain here is the one fitted to the measured Gear0 rig (``examples/gear0_rig_fitted.toml``):
a slow speed drift of 7e-5 and a 6.25 Hz speed oscillation of 3.4e-4, a 171.6 Hz line 30 dB
below the signal and a pink floor 25 dB below it. Over 11 s, as long as the measured record,
the measured rig's constant-speed average keeps 83 % of its mesh line; the clean simulation
keeps 100 %, the one with the chain about 90 % (this seed's drift).
"""

import matplotlib.pyplot as plt

import geardyn
from geardyn import signals
from geardyn.measurement import ColouredNoise, MeasurementChain, SpeedFluctuation, ToneLine

chain = MeasurementChain(
    speed=SpeedFluctuation(drift_std=7e-5, drift_time_constant=5.0,
                           periodic_amplitude=3.4e-4, periodic_order=0.1875),
    tones=[ToneLine(171.6, level_db=-30.0)],
    noise=ColouredNoise(level_db=-25.0, exponent=1.0, band_hz=(10.0, 12800.0)),
)
system = geardyn.reference_system()
clean = geardyn.Scenario(system=system, duration=11.0, noise=geardyn.Noise(seed=1)).run()
measured = geardyn.Scenario(system=system, duration=11.0, chain=chain,
                            noise=geardyn.Noise(seed=1)).run()
fs, shaft_hz = clean.response.fs, system.pinion_speed_rpm / 60.0

fig, ax = plt.subplots(figsize=(8, 3.4))
for result, label in ((measured, "with the measurement chain"), (clean, "the model alone")):
    spec = signals.spectrum(result.signal, fs)
    band = spec.frequency_hz < 4000.0
    ax.semilogy(spec.frequency_hz[band], spec.amplitude[band], lw=0.7, label=label)
ax.set(xlabel="frequency [Hz]", ylabel="amplitude [m/s$^2$]",
       title="housing acceleration, reference rig at 1800 rpm (f_m = 690 Hz)")
ax.legend(fontsize=8)
fig.tight_layout()

# %%
# What a constant-speed synchronous average keeps of the mesh line (the best constant speed,
# ``signals.tsa_mesh_retention``): all of it without the chain, less with the drifting speed.

for result, label in ((clean, "model alone"), (measured, "with the chain")):
    kept, _ = signals.tsa_mesh_retention(result.signal, fs, shaft_hz, teeth=23)
    print(f"{label:14s} the TSA keeps {100 * kept:5.1f} % of the mesh line")
plt.show()
