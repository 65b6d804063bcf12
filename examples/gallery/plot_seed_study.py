"""
The seed study: healthy, cracked, pitted and missing tooth
==========================================================

The four cases of the seed paper on its reference rig (23/84 teeth, module 2 mm, pinion at
1800 rpm): the time-varying mesh stiffness (TVMS) over one pinion revolution, the 6-DOF
response, and the spectrum of the radial acceleration at the pinion bearing around the second
mesh harmonic, where the faults show as sidebands spaced by the pinion's rotation frequency.

``geardyn demo`` runs the same study with 1 s records and writes the full report.
"""

import matplotlib.pyplot as plt
import numpy as np

import geardyn
from geardyn import signals

system = geardyn.reference_system()
pair = system.pair
shaft_hz = system.pinion_speed_rpm / 60.0  # 30 Hz
mesh_hz = pair.pinion.teeth * shaft_hz  # 690 Hz

cases = {
    "healthy": [],
    "root crack 1 mm": [geardyn.RootCrack(gear="pinion", tooth=0, depth=1e-3, angle_deg=45.0,
                                          start=0.5)],
    "pit 1 x 10 x 0.5 mm": [geardyn.SurfacePit(gear="pinion", tooth=0, length=1e-3,
                                               width=10e-3, depth=0.5e-3)],
    "missing tooth": [geardyn.MissingTooth(gear="pinion", tooth=0)],
}

# %%
# Mesh stiffness over one pinion revolution
# -----------------------------------------
# Only the faulted tooth is recomputed; the drop lasts while that tooth is in contact.

stiffness = {name: geardyn.mesh_stiffness(pair, faults=faults, revolutions=1,
                                          points_per_mesh=100)
             for name, faults in cases.items()}
fig, ax = plt.subplots(figsize=(8, 3.5))
for name, ms in stiffness.items():
    ax.plot(np.degrees(ms.angle), ms.total / 1e8, label=name, lw=1)
ax.set(xlabel="pinion angle [deg]", ylabel="TVMS [1e8 N/m]", xlim=(0, 60))
ax.legend(fontsize=8)
fig.tight_layout()

# %%
# Vibration and its spectrum around 2 f_m
# ---------------------------------------
# 0.3 s at 51.2 kHz (9 pinion revolutions); the spectrum is amplitude-correct (a sinusoid of
# amplitude A shows as A).

fig, ax = plt.subplots(figsize=(8, 3.5))
for name, faults in cases.items():
    response = geardyn.simulate(system, duration=0.3, faults=faults, stiffness=stiffness[name])
    spec = signals.spectrum(response.signal(), response.fs)
    band = (spec.frequency_hz > 2 * mesh_hz - 8 * shaft_hz) & (spec.frequency_hz < 2 * mesh_hz
                                                            + 8 * shaft_hz)
    ax.semilogy(spec.frequency_hz[band], spec.amplitude[band], label=name, lw=1)
    table = signals.sidebands(response.signal(), response.fs, mesh_frequency_hz=mesh_hz,
                              shaft_frequency_hz=shaft_hz)
    print(f"{name:22s} SER at 2 f_m: {table.ser[1]:.3g}")
ax.set(xlabel="frequency [Hz]", ylabel="amplitude [m/s$^2$]")
ax.legend(fontsize=8)
fig.tight_layout()
plt.show()
