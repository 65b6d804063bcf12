"""One schema: a spec field's unit, range and default are declared once (its dataclass field
metadata) and the spec check, the TOML config and the dataset sweep axes all follow from it.

The truth here is behaviour, not the derivation: each field's declared bounds are probed on the
spec itself and through a config file, and the two must refuse and accept the same values.
"""

import dataclasses
import math
import tomllib

import numpy as np
import pytest
import xarray as xr

import geardyn
from geardyn import GearDesignError, Scenario
from geardyn._schema import params
from geardyn.config import parse_simulation_config
from geardyn.datasets import AXES, make_dataset, parse_spec
from geardyn.dynamics.housing import Housing
from geardyn.dynamics.model import GearSystem

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")

# (spec class, config table, fields) whose bounds do not depend on other fields
CASES = [
    (GearSystem, "system", ("pinion_mass", "gear_inertia", "mesh_damping_ratio",
                            "friction_coefficient", "backlash")),
    (GearSystem, "operation", ("pinion_speed_rpm", "pinion_torque")),
    (Housing, "system.housing", ("mass", "damping_ratio")),
    (geardyn.Material, "gears.pinion.material", ("poisson_ratio", "density")),
]


def _toml(table: str, key: str, value: float) -> dict:
    out: dict = {}
    node = out
    for part in table.split("."):
        node = node.setdefault(part, {})
    node[key] = value
    return out


def _outside(param):
    """A value just outside each finite bound (and the bound itself when it is open)."""
    values = []
    if param.low is not None:
        values.append(param.low if param.low_open else param.low - max(abs(param.low), 1.0) * 1e-3)
    if param.high is not None:
        values.append(param.high if param.high_open else param.high * (1 + 1e-3) + 1e-3)
    return values


@pytest.mark.parametrize(("cls", "table", "names"), CASES)
def test_config_and_spec_refuse_the_same_values(cls, table, names):
    reference = geardyn.reference_system()
    base = {GearSystem: reference, Housing: reference.housing,
            geardyn.Material: geardyn.STEEL}[cls]

    def build(name, value):
        extra = {"mount_stiffness": None} if cls is Housing and name == "mass" else {}
        return dataclasses.replace(base, **{name: value, **extra})
    declared = params(cls)
    for name in names:
        param = declared[name]
        for bad in _outside(param):
            with pytest.raises(GearDesignError, match=name):
                build(name, bad)
            with pytest.raises(GearDesignError, match=rf"{table}\.{name} must be"):
                parse_simulation_config(_toml(table, name, bad), source="probe.toml")
        inside = param.low if param.low is not None and not param.low_open else None
        if inside is not None and name != "mass":  # a valid value passes both
            build(name, inside)
            parse_simulation_config(_toml(table, name, inside), source="ok.toml").build()


def test_the_drifts_of_issue_11_are_gone():
    # the friction axis allowed [0, 1] while GearSystem allows [0, 0.5]
    check = AXES["friction_coefficient"][0]
    assert check[1:3] == (0.0, 0.5)
    with pytest.raises(GearDesignError, match=r"axes\.friction_coefficient\[1\] must be in \[0, "
                                              r"0\.5\]; got 0\.8"):
        parse_spec({"axes": {"friction_coefficient": [0.1, 0.8]}})
    # sweep specs refused RootCrack.slices / depth_end and SurfacePit.face_center
    spec = parse_spec({"dataset": {"indicators": []}, "cases": [
        {"label": "crack", "faults": [{"type": "crack", "depth": 1e-3, "depth_end": [0.0, 5e-4],
                                       "slices": 8}]},
        {"label": "pit", "faults": [{"type": "pit", "face_center": 5e-3}]}]})
    assert spec.cases[0].faults[0]["slices"] == 8
    # one sensor default
    assert parse_simulation_config({}).simulation.sensor_location == "housing"


def test_a_typo_in_a_spec_field_gets_a_hint():
    with pytest.raises(GearDesignError, match=r"unknown key 'system\.pinon_mass'.*did you mean "
                                              r"'pinion_mass'"):
        parse_simulation_config({"system": {"pinon_mass": 0.3}}, source="typo.toml")


def test_every_gear_system_field_with_a_range_is_an_axis():
    ranged = {n for n, p in params(GearSystem).items() if p.numeric}
    assert ranged <= set(AXES)
    assert {"bearing_stiffness", "bearing_damping", "mesh_damping_ratio"} <= set(AXES)


def test_a_dataset_sweeps_bearing_stiffness_and_labels_match_the_signal(tmp_path):
    duration = 0.05
    spec = parse_spec(tomllib.loads(f"""
[dataset]
duration = {duration}
indicators = []
dtype = "float64"
[axes]
bearing_stiffness = [2e8, 1e9]
"""))
    make_dataset(spec, tmp_path / "k.zarr", workers=1, progress=False)
    ds = xr.open_zarr(tmp_path / "k.zarr").load()
    assert sorted(ds.bearing_stiffness.values.tolist()) == [2e8, 1e9]
    base = geardyn.reference_system()
    for i in range(ds.sizes["sample"]):
        k = float(ds.bearing_stiffness.values[i])
        system = dataclasses.replace(base, bearing_stiffness=k)
        expected = Scenario(system=system, duration=duration).run().signal
        got = ds.acceleration.values[i]
        assert np.max(np.abs(got - expected)) <= 1e-11 * np.max(np.abs(expected))
    # softer bearings, another signal: the label is applied, not ignored
    a, b = ds.acceleration.values
    assert not np.allclose(a, b)
    assert math.isfinite(float(np.max(np.abs(a))))
