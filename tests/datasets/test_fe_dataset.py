"""Datasets with ``[stiffness] model = "fe"``: each fault design's FE tables built once (the
workers share the disk cache and its build lock), and every sample's signal the FE model's.

The truth for "the signal is the FE model's" is an independent :class:`geardyn.Scenario` run
with ``StiffnessOptions(model="fe")`` and the sample's stored parameters; the PE run of the
same scenario shows the comparison can fail (its signal differs by more than 1 % of the peak).
"""

import math

import numpy as np
import pytest
import xarray as xr

from geardyn.datasets import make_dataset, parse_spec, plan_sweep
from geardyn.datasets.run import _designs_first

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")


def _spec(model, torques=(15.0, 25.0)):
    # a 23/30 pair (gear bore 15 mm) keeps the three FE builds to seconds
    return parse_spec({
        "dataset": {"seed": 3, "duration": 0.05, "signals": ["acceleration"],
                    "indicators": ["rms"]},
        "gears": {"gear": {"teeth": 30, "bore_radius": 15e-3}},
        "stiffness": {"model": model, "points_per_mesh": 50},
        "axes": {"pinion_torque": list(torques), "snr_db": [math.inf]},
        "cases": [{"label": "healthy"},
                  {"label": "crack", "faults": [{"type": "crack", "depth": 1.0e-3}]}],
    })


def test_fe_sweeps_start_one_task_of_every_design():
    # the spec's order is healthy, healthy, crack, crack (torques inner); with the FE model
    # the workers get healthy and crack first, so that they build different designs at once
    fe = _designs_first(_spec("fe"), list(plan_sweep(_spec("fe")).tasks))
    assert [(t.case, t.operating["pinion_torque"]) for t in fe] == [
        ("healthy", 15.0), ("crack", 15.0), ("healthy", 25.0), ("crack", 25.0)]
    pe = list(plan_sweep(_spec("pe")).tasks)
    assert _designs_first(_spec("pe"), pe) == pe  # the PE order is the spec's


@pytest.mark.slow
def test_fe_dataset_samples_are_the_fe_scenario(tmp_path):
    from geardyn.datasets.sample import task_scenario
    from geardyn.scenario import StiffnessOptions
    from geardyn.stiffness.fe import cache_info

    spec = _spec("fe", torques=(20.0,))
    path = tmp_path / "fe.zarr"
    summary = make_dataset(spec, path, workers=2, progress=False)
    assert (summary.done, summary.failed) == (2, 0)
    # three FE tables: healthy pinion, healthy gear, cracked pinion (the disk cache is the
    # test session's, so other tests' tables may be there too)
    assert cache_info()["entries"] >= 3
    ds = xr.open_zarr(path).load()
    for task in plan_sweep(spec).tasks:
        scenario = task_scenario(spec, task)
        fe = scenario.run().signal
        pe = scenario.replace(stiffness=StiffnessOptions(points_per_mesh=50)).run().signal
        (sample,) = [s for s, _, _ in task.samples]
        stored = ds.acceleration.sel(sample=sample).values
        scale = np.abs(fe).max()
        np.testing.assert_allclose(stored, fe, rtol=0, atol=1e-5 * scale)  # float32 store
        assert np.abs(pe - fe).max() > 1e-2 * scale


def test_the_torque_limit_checked_before_the_run_is_the_fe_models():
    # check_plan refuses a torque whose static mesh deflection T / (r_b k_mean) exceeds 5 % of
    # the module (dynamics.simulate.check_load). With model = "fe" the samples run on the FE
    # record, softer than the PE one: a torque between the two limits must be refused before
    # the run (it was checked against the PE mean and failed in every sample).
    from geardyn._errors import GearDesignError
    from geardyn.config import parse_simulation_config
    from geardyn.datasets.plan import check_plan
    from geardyn.stiffness.tvms import mesh_stiffness

    # the 23/30 pair of _spec, built as the samples build it
    system = parse_simulation_config(dict(_spec("fe").base)).build_system()
    limits = {}
    for model in ("pe", "fe"):
        k_mean = mesh_stiffness(system.pair, model=model, points_per_mesh=50).mean
        limits[model] = 0.05 * system.pair.pinion.module * k_mean * system.pinion_base_radius
    assert limits["fe"] < 0.99 * limits["pe"]  # the FE pair is softer (measured 953 vs 990 N m)
    between = 0.5 * (limits["fe"] + limits["pe"])
    check_plan(plan_sweep(_spec("pe", torques=(between,))))  # within the PE limit
    with pytest.raises(GearDesignError, match=rf"pinion_torque must be in \[0, "
                                              rf"{limits['fe']:.4g}\] N m"):
        check_plan(plan_sweep(_spec("fe", torques=(between,))))
