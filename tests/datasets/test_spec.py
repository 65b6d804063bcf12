"""Sweep spec: validation messages (key path, allowed values, value found), round trip, hashing.

The expectations come from the spec format documented in docs/datasets.md and the module
docstring of geardyn.datasets.spec: every bad key is refused with its TOML key path.
"""

import math
import tomllib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geardyn import GearDesignError
from geardyn.datasets import FaultCase, Random, SweepSpec, load_spec, parse_spec, plan_sweep

GOOD = """
[dataset]
name = "t"
seed = 7
duration = 0.1
samples_per_combination = 2
indicators = ["rms", "kurtosis"]

[axes]
pinion_speed_rpm = [1200.0, 1800.0]
pinion_torque = { random = "uniform", low = 5.0, high = 20.0, count = 3 }
snr_db = [10.0, inf]

[[cases]]
label = "healthy"

[[cases]]
label = "crack"
[[cases.faults]]
type = "crack"
depth = [0.5e-3, 1.0e-3]

[[cases]]
label = "crack+pit"
[[cases.faults]]
type = "crack"
depth = 1.0e-3
[[cases.faults]]
type = "pit"
depth = { random = "loguniform", low = 1e-4, high = 5e-4, count = 2 }
"""


def good():
    return tomllib.loads(GOOD)


def test_round_trip_and_hash():
    spec = parse_spec(good(), "good.toml")
    again = parse_spec(tomllib.loads(spec.to_toml()))
    assert again == spec and again.hash == spec.hash
    # The same sweep written as Python objects is the same spec (source is not identity).
    python = SweepSpec(
        name="t", seed=7, duration=0.1, samples_per_combination=2, indicators=("rms", "kurtosis"),
        axes={"pinion_speed_rpm": [1200.0, 1800.0], "pinion_torque": Random(5.0, 20.0, 3),
              "snr_db": [10.0, math.inf]},
        cases=[FaultCase("healthy"),
               FaultCase("crack", ({"type": "crack", "depth": [0.5e-3, 1.0e-3]},)),
               FaultCase("crack+pit", ({"type": "crack", "depth": 1.0e-3},
                                       {"type": "pit",
                                        "depth": Random(1e-4, 5e-4, 2, "loguniform")}))])
    assert python.hash == spec.hash
    changed = parse_spec({**good(), "dataset": {**good()["dataset"], "seed": 8}})
    assert changed.hash != spec.hash


def test_plan_counts_and_labels():
    plan = plan_sweep(parse_spec(good()))
    # cases: healthy 1 + crack 2 + crack+pit 2 fault combinations = 5; x 2 speeds x 3 torques
    combinations = 5 * 2 * 3
    assert len(plan.tasks) == combinations
    assert plan.n_samples == combinations * 2 * 2  # x 2 SNR x 2 replicates
    c = plan.coords
    assert list(c["case"][:24]) == ["healthy"] * 24
    assert np.all(np.isnan(c["crack_depth"][c["case"] == "healthy"]))
    assert set(c["crack_depth"][c["case"] == "crack"]) == {0.5e-3, 1.0e-3}
    assert set(c["fault_types"]) == {"none", "crack", "crack+pit"}
    pits = c["pit_depth"][c["case"] == "crack+pit"]
    assert len(set(pits)) == 2 and np.all((pits >= 1e-4) & (pits <= 5e-4))
    torques = set(c["pinion_torque"])
    assert len(torques) == 3 and all(5.0 <= t <= 20.0 for t in torques)
    # Random draws depend on the spec (seed and key path) only: planning twice gives the same.
    again = plan_sweep(parse_spec(good()))
    assert np.array_equal(again.coords["pinion_torque"], c["pinion_torque"])
    # Samples of one combination share every parameter but SNR and replicate.
    for task in plan.tasks:
        idx = [s[0] for s in task.samples]
        assert len(set(c["pinion_torque"][idx])) == 1 and set(c["combination"][idx]) == {task.index}
    assert np.array_equal(np.sort(np.concatenate([[s[0] for s in t.samples] for t in plan.tasks])),
                          np.arange(plan.n_samples))


def _with(path, value):
    """good() with the key at dotted ``path`` (list indices as ints) set to ``value``."""
    data = good()
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return data


@pytest.mark.parametrize("path, value, match", [
    (("cases", 1, "faults", 0, "type"), "crak",
     r"cases\[1\]\.faults\[0\]\.type must be one of 'crack', 'pit', 'missing'; got 'crak' "
     r"\(did you mean 'crack'\?\)"),
    (("cases", 1, "faults", 0, "depth"), [0.5e-3, -1e-3],
     r"cases\[1\]\.faults\[0\]\.depth\[1\] must be in \(0, inf\); got -0\.001"),
    (("axes", "pinion_speed_rpm"), [],
     r"axes\.pinion_speed_rpm must be a value or a non-empty list of values; got \[\]"),
    (("dataset", "fs"), 2000.0,
     r"dataset\.fs must be >= 4140 Hz .*mesh frequency 690 Hz at 1800 rpm.*; got 2000\.0"),
    (("dataset", "indicator"), ["rms"],
     r"unknown key 'dataset\.indicator'.*\(did you mean 'indicators'\?\)"),
    (("axes", "pinion_sped_rpm"), [1000.0],
     r"unknown key 'axes\.pinion_sped_rpm'.*\(did you mean 'pinion_speed_rpm'\?\)"),
    (("cases", 1, "faults", 0, "dpth"), 1e-3,
     r"unknown key 'cases\[1\]\.faults\[0\]\.dpth'.*\(did you mean 'depth'\?\)"),
    (("dataset", "signals"), ["acceleration", "mesh_forse"],
     r"dataset\.signals\[1\] must be one of .*got 'mesh_forse' \(did you mean 'mesh_force'\?\)"),
    (("dataset", "indicators"), ["kurtosis", "fm5"],
     r"dataset\.indicators\[1\] must be one of .*got 'fm5'"),
    (("dataset", "duration"), 0.01,
     r"dataset\.duration must be >= one pinion revolution \(0\.05 s at 1200 rpm\).*got 0\.01"),
    (("axes", "pinion_torque"), {"random": "uniform", "low": 20.0, "high": 5.0, "count": 3},
     r"axes\.pinion_torque\.high must be > low = 20\.0; got 5\.0"),
    (("axes", "pinion_torque"), {"random": "gauss", "low": 1.0, "high": 5.0, "count": 3},
     r"axes\.pinion_torque\.random must be one of 'uniform', 'loguniform', 'integers'; "
     r"got 'gauss'"),
    (("axes", "snr_db"), [10.0, 10.0], r"axes\.snr_db must not repeat a value"),
    (("dataset", "samples_per_combination"), 0,
     r"dataset\.samples_per_combination must be in \[1, 1e\+06\]; got 0"),
    (("cases", 2, "label"), "crack", r"cases\[2\]\.label must be unique; 'crack' is repeated"),
    (("cases", 2, "faults", 1, "type"), "crack",
     r"cases\[2\]\.faults\[1\]\.type 'crack' appears twice"),
    (("system",), {"pinion_mas": 0.3},
     r"unknown key 'system\.pinion_mas'.*\(did you mean 'pinion_mass'\?\)"),
    (("cases",), [], r"cases must be a non-empty list of cases"),
    (("dataset", "sensor_location"), "housng",
     r"dataset\.sensor_location must be one of 'housing', 'pinion', 'gear'; got 'housng' "
     r"\(did you mean 'housing'\?\)"),
    (("dataset", "sensor_direction_deg"), 400.0,
     r"dataset\.sensor_direction_deg must be in \[-360, 360\]; got 400\.0"),
])
def test_bad_spec_refused_with_key_path(path, value, match):
    with pytest.raises(GearDesignError, match=match):
        parse_spec(_with(path, value), "bad.toml")


def test_unknown_top_level_table_and_file_errors(tmp_path):
    with pytest.raises(GearDesignError, match=r"unknown key 'axis'.*\(did you mean 'axes'\?\)"):
        parse_spec({**good(), "axis": {}})
    bad = tmp_path / "broken.toml"
    bad.write_text("[dataset\nseed = 1\n")
    with pytest.raises(GearDesignError, match=r"broken\.toml: not valid TOML"):
        load_spec(bad)
    with pytest.raises(GearDesignError, match=r"spec file .*missing\.toml.* cannot be read"):
        load_spec(tmp_path / "missing.toml")


finite = st.floats(min_value=1e-4, max_value=5e-3, allow_nan=False)
speeds = st.lists(st.floats(min_value=600.0, max_value=3000.0, allow_nan=False), min_size=1,
                  max_size=3, unique=True)


@settings(max_examples=40, deadline=None)
@given(speeds=speeds, depths=st.lists(finite, min_size=1, max_size=3, unique=True),
       replicates=st.integers(1, 3), seed=st.integers(0, 2**32))
def test_property_toml_round_trip_and_plan_is_a_permutation(speeds, depths, replicates, seed):
    """For any valid spec: to_toml() reads back to the same spec (same hash), and the plan
    covers every sample index exactly once with the documented product size."""
    spec = SweepSpec(seed=seed, duration=0.1, samples_per_combination=replicates,
                     axes={"pinion_speed_rpm": speeds}, indicators=(),
                     cases=[FaultCase("healthy"),
                            FaultCase("crack", ({"type": "crack", "depth": depths},))])
    again = parse_spec(tomllib.loads(spec.to_toml()))
    assert again == spec and again.hash == spec.hash
    plan = plan_sweep(spec)
    assert plan.n_samples == (1 + len(depths)) * len(speeds) * replicates
    indices = sorted(s[0] for task in plan.tasks for s in task.samples)
    assert indices == list(range(plan.n_samples))
    assert np.array_equal(np.sort(np.unique(plan.coords["pinion_speed_rpm"])), np.sort(speeds))


def test_base_system_values_and_integer_draws_reach_the_labels():
    """Unswept operating values come from the base tables (here [operation]); an integer draw
    of a fault field gives integers inside its bounds (both included, numpy's endpoint=True)."""
    spec = parse_spec({
        "dataset": {"duration": 0.1, "indicators": []},
        "operation": {"pinion_speed_rpm": 1500.0, "pinion_torque": 12.0},
        "cases": [{"label": "crack", "faults": [
            {"type": "crack", "tooth": {"random": "integers", "low": 0, "high": 22, "count": 5}}]}],
    })
    c = plan_sweep(spec).coords
    assert set(c["pinion_speed_rpm"]) == {1500.0} and set(c["pinion_torque"]) == {12.0}
    assert c["crack_tooth"].dtype.kind == "i" and len(c["crack_tooth"]) == 5
    assert np.all((c["crack_tooth"] >= 0) & (c["crack_tooth"] <= 22))
    # Fields the spec leaves out are labelled with the fault class's defaults (RootCrack).
    assert set(c["crack_depth"]) == {1e-3} and set(c["crack_angle_deg"]) == {45.0}
    with pytest.raises(GearDesignError, match=r"cases\[0\]\.faults\[0\]\.gear cannot be drawn"):
        parse_spec({"cases": [{"label": "x", "faults": [
            {"type": "crack", "gear": {"random": "uniform", "low": 0, "high": 1, "count": 2}}]}]})
