"""Synthetic fault datasets: sweep specs, one Zarr store per sweep, local or Dask execution.

>>> from geardyn.datasets import load_spec, make_dataset          # doctest: +SKIP
>>> summary = make_dataset(load_spec("examples/datasets/small.toml"), "small.zarr")
>>> import xarray as xr; ds = xr.open_zarr("small.zarr")

See ``docs/datasets.md`` for the spec format and the store layout.

The names below are imported on first use, so that the workers' fork server, which imports
``geardyn.datasets._preload``, can turn the garbage collector off before the physics is
imported (see that module).
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the same names, for type checkers; imported lazily at run time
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

# public name -> the module that defines it
_EXPORTS = {
    **dict.fromkeys(("Plan", "Task", "plan_sweep"), "plan"),
    **dict.fromkeys(("DatasetSummary", "make_dataset"), "run"),
    **dict.fromkeys(("SampleResult", "noise_rng", "run_task", "simulate_task"), "sample"),
    **dict.fromkeys(("AXES", "INDICATORS", "SIGNALS", "FaultCase", "Random", "SweepSpec",
                     "load_spec", "parse_spec"), "spec"),
    **dict.fromkeys(("DONE", "FAILED", "PENDING", "read_status"), "store"),
}

__all__ = [
    "AXES", "INDICATORS", "SIGNALS", "DONE", "FAILED", "PENDING",
    "DatasetSummary", "FaultCase", "Plan", "Random", "SampleResult", "SweepSpec", "Task",
    "load_spec", "make_dataset", "noise_rng", "parse_spec", "plan_sweep", "read_status",
    "run_task", "simulate_task",
]


_SUBMODULES = frozenset(_EXPORTS.values())


def __getattr__(name: str):
    if name in _SUBMODULES:  # ``datasets.store`` without importing it first, as before
        return import_module(f"geardyn.datasets.{name}")
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'geardyn.datasets' has no attribute {name!r}") from None
    value = getattr(import_module(f"geardyn.datasets.{module}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted({*globals(), *__all__})
