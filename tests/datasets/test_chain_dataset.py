"""A dataset whose spec carries a measurement chain ([chain]): every sample draws its drift,
impacts and floor from its own seed, so the store is bit-identical whatever the worker count
and equals the sample's Scenario run (label -> signal)."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from geardyn_dataset_fakes import assert_same_store

from geardyn.datasets import make_dataset, parse_spec
from geardyn.scenario import Noise

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")

SPEC = {
    "dataset": {"seed": 11, "duration": 0.1, "samples_per_combination": 2,
                "signals": ["acceleration"], "indicators": ["rms", "kurtosis"]},
    "axes": {"snr_db": [30.0]},
    "cases": [{"label": "healthy"}, {"label": "crack", "faults": [{"type": "crack"}]}],
    "chain": {"speed": {"drift_std": 3e-4, "drift_time_constant": 0.05},
              "tones": [{"frequency_hz": 171.6, "level_db": -20.0}],
              "impulses": {"rate_hz": 20.0, "level_db": 6.0},
              "noise": {"level_db": -40.0, "exponent": 1.0, "band_hz": [10.0, 20000.0]}},
}


@pytest.mark.slow
def test_chain_dataset_is_identical_across_worker_counts_and_reproducible(tmp_path):
    spec = parse_spec(SPEC)
    one, two = tmp_path / "one.zarr", tmp_path / "two.zarr"
    make_dataset(spec, one, workers=1, progress=False)
    make_dataset(spec, two, workers=2, progress=False)
    assert_same_store(one, two)  # exact: each sample's draws come from (seed, index) only
    ds = xr.open_zarr(one).load()
    signals = ds["acceleration"].values
    # the replicates of a combination differ (their drift, impacts and floor are their own)
    assert not np.array_equal(signals[0], signals[1])
    # label -> signal: sample 0 is the base scenario with the chain and noise seed (11, 0)
    from geardyn.datasets.sample import _base

    scenario = _base(spec).replace(noise=Noise(30.0, (11, 0)))
    expected = scenario.run().signal[: signals.shape[1]].astype(spec.dtype)
    np.testing.assert_array_equal(signals[0], expected)
