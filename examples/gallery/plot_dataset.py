"""
A labelled synthetic dataset
============================

A sweep spec (here written inline; usually a TOML file, see ``examples/datasets``) expands
into simulations of every combination of its axes and cases; each sample gets its signal,
its labels and its condition indicators in one Zarr store, which xarray opens lazily.
``geardyn dataset spec.toml --out store.zarr`` does the same from the command line, resumable,
on local workers or a Dask cluster.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import xarray as xr

from geardyn import datasets

spec = datasets.parse_spec({
    "dataset": {"name": "gallery", "seed": 1, "duration": 0.1, "samples_per_combination": 2,
                "signals": ["acceleration"], "indicators": ["rms", "kurtosis", "fm4", "na4"]},
    "axes": {"snr_db": [20.0]},
    "cases": [
        {"label": "healthy"},
        {"label": "crack", "faults": [{"type": "crack", "depth": [0.5e-3, 1.5e-3]}]},
        {"label": "missing", "faults": [{"type": "missing"}]},
    ],
}, source="gallery spec")

store = Path(tempfile.mkdtemp()) / "gallery.zarr"
summary = datasets.make_dataset(spec, store, workers=1, progress=False)
print(summary)

ds = xr.open_zarr(store)
print(ds)

# %%
# Each sample's indicators, coloured by its case and crack depth: the store's coordinates
# are the labels, one per sample, beside its signal.

fig, ax = plt.subplots(figsize=(6, 4))
frame = ds[["fm4", "na4"]].to_dataframe()
for (case, depth), group in frame.groupby(["case", "crack_depth"], dropna=False):
    label = f"{case} {depth * 1e3:g} mm" if case == "crack" else case
    ax.scatter(group["fm4"], group["na4"], label=label)
ax.set(xlabel="FM4 [-]", ylabel="NA4 [-]", xscale="log", yscale="log")
ax.legend()
fig.tight_layout()
plt.show()
