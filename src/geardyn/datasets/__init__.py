"""Synthetic fault datasets: sweep specs, one Zarr store per sweep, local or Dask execution.

>>> from geardyn.datasets import load_spec, make_dataset          # doctest: +SKIP
>>> summary = make_dataset(load_spec("examples/datasets/small.toml"), "small.zarr")
>>> import xarray as xr; ds = xr.open_zarr("small.zarr")

See ``docs/datasets.md`` for the spec format and the store layout.
"""

from geardyn.datasets.plan import Plan, Task, plan_sweep
from geardyn.datasets.run import DatasetSummary, make_dataset
from geardyn.datasets.sample import SampleResult, noise_rng, run_task, simulate_task
from geardyn.datasets.spec import (
                                   AXES,
                                   INDICATORS,
                                   SIGNALS,
                                   FaultCase,
                                   Random,
                                   SweepSpec,
                                   load_spec,
                                   parse_spec,
)
from geardyn.datasets.store import DONE, FAILED, PENDING, read_status

__all__ = [
    "AXES", "INDICATORS", "SIGNALS", "DONE", "FAILED", "PENDING",
    "DatasetSummary", "FaultCase", "Plan", "Random", "SampleResult", "SweepSpec", "Task",
    "load_spec", "make_dataset", "noise_rng", "parse_spec", "plan_sweep", "read_status",
    "run_task", "simulate_task",
]
