"""
Mesh stiffness: the seed's beam against plane finite elements
=============================================================

The seed's potential-energy (PE) model treats each tooth as a cantilever on an elastic
foundation and each meshing pair as independent of the others. ``model="fe"`` builds a plane
finite-element model of each whole gear from the same rack-generated geometry (gmsh, P2
triangles, scikit-fem), takes influence coefficients of every contact point of the loaded teeth
from it -- including the coupling of neighbouring teeth through the gear body -- and solves the
load sharing of the coupled pairs at each mesh position (``docs/fe.md``).

The first FE model of a design takes some seconds (with a progress bar) and is kept in the disk
cache (``geardyn cache``); later records of the same design cost about as much as a PE record.
Against the FE, the PE pair is too stiff in double contact and too soft in single contact, and
its root crack is far too weak.
"""

import matplotlib.pyplot as plt

import geardyn
from geardyn.plots import plot_stiffness_models

pair = geardyn.reference_system().pair
crack = [geardyn.RootCrack(gear="pinion", tooth=0, depth=1e-3, angle_deg=45.0, start=0.5)]
records = {}
for model in ("pe", "fe"):
    healthy = geardyn.mesh_stiffness(pair, points_per_mesh=60, model=model)
    cracked = geardyn.mesh_stiffness(pair, points_per_mesh=60, model=model, faults=crack)
    records[model] = (healthy, cracked)
    print(f"{model.upper()}: max {healthy.total.max():.3e}  min {healthy.total.min():.3e}  "
          f"mean {healthy.mean:.3e} N/m; with the 1 mm crack the mean over tooth 0's mesh "
          f"period falls to {cracked.total[:60].mean() / healthy.total[:60].mean():.3f}")

fig = plot_stiffness_models({"PE": records["pe"][0], "FE": records["fe"][0]}, mesh_periods=3,
                            title="healthy 23/84 reference pair")

# %%
# The seed's root crack (1 mm at 45 deg, mid-fillet, pinion tooth 0) under both models, over the
# mesh periods around the cracked tooth's.

fig = plot_stiffness_models({"PE, crack": records["pe"][1], "FE, crack": records["fe"][1]},
                            mesh_periods=3, per_pair=False,
                            title="seed crack on pinion tooth 0")
plt.show()
