"""Sweep axes of the gear errors and the measurement chain: ``errors.<field>`` and
``chain.<part>.<field>`` (issue 17: "in configs and sweep specs, so a dataset can draw them per
sample, seeded and stored as labels").

The truth is an independent construction: each stored sample must be the signal that
``geardyn.Scenario`` gives for the system and chain its label columns state (built here from
the public specs, not from the dataset code), so a label that is recorded is a label that was
applied. A value the spec cannot apply is refused before any store exists, naming the axis.
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
import xarray as xr
from geardyn_dataset_fakes import assert_same_store

import geardyn
from geardyn import GearDesignError, GearErrors
from geardyn.datasets import make_dataset, parse_spec
from geardyn.measurement import ColouredNoise, MeasurementChain, SpeedFluctuation
from geardyn.scenario import Noise, Scenario, Sensor

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")

SPEC = """
[dataset]
name = "errors and chain drawn per sample"
seed = 5
duration = 0.05
fs = 25600.0
signals = ["acceleration"]
indicators = []

[axes]
errors.gear_runout = [0.0, 3e-6]
chain.speed.drift_std = {random = "uniform", low = 1e-4, high = 1e-3, count = 1}
snr_db = [30.0]

[chain.speed]
drift_time_constant = 0.05

[chain.noise]
level_db = -40.0
band_hz = [10.0, 12000.0]

[[cases]]
label = "healthy"
"""


@pytest.mark.slow
def test_drawn_errors_and_chain_are_applied_and_identical_across_worker_counts(tmp_path):
    spec = parse_spec(tomllib.loads(SPEC))
    one, two = tmp_path / "one.zarr", tmp_path / "two.zarr"
    make_dataset(spec, one, workers=1, progress=False)
    make_dataset(spec, two, workers=2, progress=False)
    assert_same_store(one, two)  # every draw comes from (seed, key path, sample index) only
    ds = xr.open_zarr(one).load()
    assert ds["status"].values.tolist() == [1, 1]
    runout = ds["errors.gear_runout"].values
    drift = ds["chain.speed.drift_std"].values
    assert runout.tolist() == [0.0, 3e-6]
    assert 1e-4 <= drift[0] <= 1e-3 and drift[0] == drift[1]  # one draw, both samples
    signals = ds["acceleration"].values
    for index in range(2):  # label -> signal: rebuilt from the labels alone
        system = geardyn.reference_system(errors=GearErrors(gear_runout=float(runout[index])))
        chain = MeasurementChain(
            speed=SpeedFluctuation(drift_std=float(drift[index]), drift_time_constant=0.05),
            noise=ColouredNoise(level_db=-40.0, band_hz=(10.0, 12000.0)))
        expected = Scenario(system=system, chain=chain, duration=0.05, fs=25600.0,
                            sensor=Sensor(), noise=Noise(30.0, (5, index))).run().signal
        np.testing.assert_array_equal(signals[index], expected.astype(np.float32))
    # the runout is in the signal: 3 um changes the record by far more than its noise floor
    change = np.sqrt(np.mean((signals[1] - signals[0]) ** 2) / np.mean(signals[0] ** 2))
    assert change > 0.05, change


@pytest.mark.parametrize("axes, named", [
    # GearErrors: runout in [0, 50e-6] m (geardyn.dynamics.errors.MAX_ERROR)
    ({"errors": {"gear_runout": [1e-6, 1e-3]}}, "axes.errors.gear_runout = 0.001: gear_runout "
                                                "must be in [0, 5e-05]"),
    # a ring at the Nyquist frequency of the dataset's 25.6 kHz cannot be sampled
    ({"chain": {"impulses": {"ring_hz": [1e3, 12800.0]}}},
     "axes.chain.impulses.ring_hz = 12800.0: chain.impulses.ring_hz must be < fs / 2 = 12800"),
    # a pink floor (exponent 1, ColouredNoise's default) needs a band above 0 Hz
    ({"chain": {"noise": {"level_db": [-40.0]}}}, "chain.noise.band_hz[0] must be > 0 Hz"),
    # SensorPath.lowpass_order is an integer in [1, 16]
    ({"chain": {"sensor": {"lowpass_order": [2.5]}}},
     "axes.chain.sensor.lowpass_order[0] must be an integer in [1, 16]; got 2.5"),
    # the chain's lists of lines are not swept, nor are housing fields: unknown axes
    ({"chain": {"tones": {"level_db": [-20.0]}}}, "unknown key 'axes.chain.tones.level_db'"),
    ({"housing.mass": [10.0]}, "unknown key 'axes.housing.mass'"),
])
def test_a_nested_axis_value_that_cannot_be_applied_is_refused_naming_it(axes, named):
    spec = tomllib.loads(SPEC.split("[axes]")[0]) | {"axes": axes, "cases": [{"label": "h"}]}
    spec["chain"] = {"speed": {"drift_time_constant": 0.05}}
    with pytest.raises(GearDesignError) as caught:
        parse_spec(spec, source="probe.toml")
    assert named in str(caught.value)
    assert "\n" not in str(caught.value)


def test_errors_need_the_extended_contact_also_as_an_axis():
    spec = {"dataset": {"duration": 0.05, "fs": 25600.0, "indicators": []},
            "system": {"contact": "geometric"}, "axes": {"errors": {"gear_runout": [1e-6]}}}
    with pytest.raises(GearDesignError, match=r"axes\.errors\.gear_runout = 1e-06: errors need "
                                              r"contact='extended'"):
        parse_spec(spec)


@pytest.mark.parametrize("table, axis", [
    ({"system": {"errors": {"pinion_runout": [1e-6, 2e-6]}}}, "errors.pinion_runout"),
    ({"chain": {"speed": {"drift_std": {"random": "uniform", "low": 1e-4, "high": 1e-3,
                                        "count": 3}}}}, "chain.speed.drift_std"),
])
def test_a_list_in_the_base_tables_points_to_the_axis(table, axis):
    spec = {"dataset": {"duration": 0.05, "fs": 25600.0, "indicators": []}, **table}
    with pytest.raises(GearDesignError, match=rf"make it an axis: \[axes\] {axis} = "):
        parse_spec(spec)


def test_the_spec_round_trips_its_nested_axes_through_toml():
    spec = parse_spec(tomllib.loads(SPEC))
    assert parse_spec(tomllib.loads(spec.to_toml())) == spec
    assert set(spec.axes) == {"errors.gear_runout", "chain.speed.drift_std", "snr_db"}
