"""
A crack-growth series
=====================

The seed's root crack (45 deg from mid-fillet on pinion tooth 0) at growing depths: how much
the mesh stiffness drops and how the crack's signature grows in the vibration: the kurtosis
of the residual of the synchronous average (NA4) and the level of that residual (what is
synchronous with the pinion once the mesh harmonics are removed: mostly the sidebands), with
20 dB of sensor noise.
``examples/crack_growth.py`` is the same series as a command-line script with a CSV table.
"""

import matplotlib.pyplot as plt
import numpy as np

import geardyn
from geardyn import signals

system = geardyn.reference_system()
shaft_hz = system.pinion_speed_rpm / 60.0
teeth = system.pair.pinion.teeth
depths_mm = [0.0, 0.5, 1.0, 1.5, 2.0]

tvms_min, na4, residual_rms = [], [], []
for depth in depths_mm:
    faults = [geardyn.RootCrack(gear="pinion", tooth=0, depth=depth * 1e-3, angle_deg=45.0,
                                start=0.5)] if depth else []
    ms = geardyn.mesh_stiffness(system.pair, faults=faults, revolutions=1, points_per_mesh=100)
    response = geardyn.simulate(system, duration=0.2, faults=faults, stiffness=ms)
    # sensor noise at 20 dB SNR (the same noise for every depth): without it the residual of
    # a healthy simulated pair is a tiny deterministic remainder and its kurtosis means little
    x = signals.add_noise(response.signal(), 20.0, np.random.default_rng(0))
    average = signals.tsa(x, response.fs, shaft_frequency_hz=shaft_hz, teeth=teeth)
    tvms_min.append(ms.total.min())
    na4.append(signals.na4(average.residual))
    residual_rms.append(signals.rms(average.residual))

tvms_drop = 100 * (1 - np.array(tvms_min) / tvms_min[0])
residual_db = 20 * np.log10(np.array(residual_rms) / residual_rms[0])
for row in zip(depths_mm, tvms_drop, na4, residual_db, strict=True):
    print("depth {:.1f} mm: TVMS min -{:.1f} %, NA4 {:.2f}, TSA residual {:+.1f} dB".format(*row))

fig, axes = plt.subplots(1, 3, figsize=(10, 3.2))
for ax, values, label in zip(axes, (tvms_drop, na4, residual_db),
                             ("drop of min TVMS [%]", "NA4 [-]", "TSA residual re healthy [dB]"),
                             strict=True):
    ax.plot(depths_mm, values, "o-", color="tab:red")
    ax.set(xlabel="crack depth [mm]", ylabel=label)
    ax.grid(alpha=0.3)
fig.tight_layout()
plt.show()
