"""One pipeline: a case run through the seed study, a dataset, the ``simulate`` CLI and the
Python API gives the same signal; a gear-tooth fault is never silently healthy.

Truths, none produced by the code under test: the hunting period of 23/84 teeth is 84 pinion
revolutions (lcm(23, 84) / 23, the two counts being coprime), so gear tooth 40 meets the mesh
once in 84 pinion revolutions and never in the first one (pinion revolution 1 meets gear teeth
0..22 only); a missing tooth carries no load, so the TVMS drops to the single-pair stiffness or
below while it would be in mesh.
"""

import math
import tomllib

import numpy as np
import pytest
import xarray as xr

import geardyn
from geardyn import GearDesignError, MissingTooth, RootCrack, Scenario
from geardyn.case import run_case
from geardyn.cli import main
from geardyn.config import parse_simulation_config
from geardyn.datasets import make_dataset, parse_spec
from geardyn.io import read_signal
from geardyn.scenario import Noise, Sensor, StiffnessOptions

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")

# The reproduction of issue 11, shortened from 0.5 s to 0.2 s.
ISSUE_SPEC = """
[dataset]
name = "gear-tooth fault"
seed = 1
duration = 0.2
fs = 51200.0
samples_per_combination = 1
signals = ["acceleration", "mesh_force"]
indicators = ["rms", "kurtosis"]
dtype = "float64"
[[cases]]
label = "healthy"
[[cases]]
label = "gear_missing"
[[cases.faults]]
type = "missing"
gear = "gear"
tooth = 40
"""
SCALE_RTOL = 1e-11  # rounding between code paths and CPUs (HELPERS.md)


def _close(a, b) -> bool:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return a.shape == b.shape and np.max(np.abs(a - b)) <= SCALE_RTOL * np.max(np.abs(b))


@pytest.fixture(scope="module")
def issue_store(tmp_path_factory):
    path = tmp_path_factory.mktemp("issue11") / "gear.zarr"
    make_dataset(parse_spec(tomllib.loads(ISSUE_SPEC)), path, workers=1, progress=False)
    return xr.open_zarr(path).load()


@pytest.fixture(scope="module")
def gear_missing():
    return Scenario(faults=(MissingTooth(gear="gear", tooth=40),), duration=0.2).run()


def test_gear_missing_sample_is_not_the_healthy_signal(issue_store):
    labels = [str(v) for v in issue_store["case"].values]
    healthy = issue_store.isel(sample=labels.index("healthy"))
    faulty = issue_store.isel(sample=labels.index("gear_missing"))
    # the bug: both mesh forces spanned exactly 747.6379 .. 1037.2582 N
    assert not np.allclose(faulty.mesh_force.values, healthy.mesh_force.values)
    assert float(faulty.kurtosis) != pytest.approx(float(healthy.kurtosis), rel=1e-3)


def test_gear_missing_sample_equals_the_scenario(issue_store, gear_missing):
    labels = [str(v) for v in issue_store["case"].values]
    faulty = issue_store.isel(sample=labels.index("gear_missing"))
    assert _close(faulty.acceleration.values, gear_missing.signal)
    assert _close(faulty.mesh_force.values, gear_missing.mesh_force)
    # 84 = lcm(23, 84) / 23: the record covers the missing gear tooth's period
    assert gear_missing.stiffness.revolutions == 84
    missing_pairs = gear_missing.stiffness.gear_tooth == 40
    assert missing_pairs.any()
    assert np.all(gear_missing.stiffness.pair_stiffness[missing_pairs] == 0.0)


def test_one_case_gives_one_signal_on_every_path(tmp_path, capsys):
    """study.run_case, a dataset, `geardyn simulate` and Scenario(...).run() of one case."""
    fault = {"type": "crack", "gear": "gear", "tooth": 7, "depth": 1.0e-3}
    duration = 0.7  # the analysis follows the gear shaft (8.2 Hz): sidebands need ~0.5 s
    config_text = (f"[[faults]]\ntype = 'crack'\ngear = 'gear'\ntooth = 7\ndepth = 1.0e-3\n"
                   f"[simulation]\nduration = {duration}\n")
    (tmp_path / "case.toml").write_text(config_text)

    api = Scenario(faults=(RootCrack(gear="gear", tooth=7, depth=1.0e-3),),
                   duration=duration).run()
    config = parse_simulation_config(tomllib.loads(config_text))
    study = run_case("case", config)

    assert main(["simulate", str(tmp_path / "case.toml"), "--out", str(tmp_path),
                 "--no-plots", "--quiet"]) == 0
    cli = read_signal(tmp_path / "case.nc")

    spec = parse_spec({"dataset": {"duration": duration, "indicators": [], "dtype": "float64",
                                   "signals": ["acceleration", "mesh_force"]},
                       "cases": [{"label": "gear crack", "faults": [fault]}]})
    make_dataset(spec, tmp_path / "case.zarr", workers=1, progress=False)
    stored = xr.open_zarr(tmp_path / "case.zarr").load().isel(sample=0)

    assert api.signal.size == round(duration * 51200)
    for signal in (study.signal, cli.values, stored.acceleration.values):
        assert _close(signal, api.signal)
    assert _close(stored.mesh_force.values, api.mesh_force)
    assert _close(study.companions["mesh_force"][0], api.mesh_force)
    # the crack is in every record: the gear tooth's period, 84 pinion revolutions
    assert api.stiffness.revolutions == study.stiffness.revolutions == 84


def test_scenario_labels_travel_with_the_signal(gear_missing):
    labels = gear_missing.labels()
    assert labels["faults"] == (MissingTooth(gear="gear", tooth=40),)
    assert labels["pinion_speed_rpm"] == geardyn.reference_system().pinion_speed_rpm
    assert gear_missing.response.faults == labels["faults"]
    assert gear_missing.stiffness.faults == labels["faults"]


def test_noise_is_seeded_and_only_on_the_sensor_signal(gear_missing):
    a = gear_missing.with_noise(Noise(20.0, 5))
    b = gear_missing.with_noise(Noise(20.0, 5))
    assert np.array_equal(a.signal, b.signal)
    noise = a.signal - gear_missing.clean_signal
    # 20 dB: noise power = signal power / 100 (add_noise sets it from the clean signal)
    ratio = np.mean(noise**2) / np.mean(gear_missing.clean_signal**2)
    assert ratio == pytest.approx(0.01, rel=0.1)
    assert np.array_equal(a.mesh_force, gear_missing.mesh_force)


def test_default_sensor_is_the_housing_everywhere():
    from geardyn.config import SimulationSettings
    from geardyn.datasets import SweepSpec

    assert Sensor().location == "housing"
    assert SimulationSettings().sensor_location == "housing"
    assert SweepSpec().sensor_location == "housing"
    import inspect

    default = inspect.signature(geardyn.Response.signal).parameters["location"].default
    assert default == "housing"


def test_mesh_stiffness_covers_a_gear_fault_by_default():
    pair = geardyn.reference_system().pair
    record = geardyn.mesh_stiffness(pair, faults=[MissingTooth(gear="gear", tooth=40)],
                                    points_per_mesh=20)
    assert record.revolutions == 84
    # while gear tooth 40 would be in mesh, its pair carries nothing
    assert np.all(record.pair_stiffness[record.gear_tooth == 40] == 0.0)
    healthy = geardyn.mesh_stiffness(pair, points_per_mesh=20)
    assert record.total.min() < healthy.total.min()


def test_mesh_stiffness_refuses_a_record_that_misses_the_gear_fault():
    pair = geardyn.reference_system().pair
    # gear tooth 40 first meshes as pair k = 40, in the second pinion revolution (40 // 23 + 1)
    with pytest.raises(GearDesignError, match=r"revolutions must be >= 2 for faults\[0\] "
                       r"\(MissingTooth on gear tooth 40\).*84, the hunting period.*"
                       r"got revolutions=1"):
        geardyn.mesh_stiffness(pair, faults=[MissingTooth(gear="gear", tooth=40)],
                               revolutions=1)
    record = geardyn.mesh_stiffness(pair, faults=[RootCrack()], revolutions=2,
                                    points_per_mesh=20)
    assert record.revolutions == 2  # a pinion fault repeats every revolution


def test_stiffness_model_is_checked():
    pair = geardyn.reference_system().pair
    with pytest.raises(GearDesignError, match=r"model must be one of 'pe', 'fe'; got 'fem'"):
        geardyn.mesh_stiffness(pair, model="fem")
    with pytest.raises(GearDesignError, match=r"model must be one of 'pe'"):
        StiffnessOptions(model="fe2")


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"duration": 0.0}, r"duration must be in \(0"),
    ({"fs": -1.0}, r"fs must be in \(0"),
    ({"faults": (MissingTooth(gear="gear", tooth=84),)}, r"tooth"),
    ({"faults": ("crack",)}, r"faults\[0\] must be a RootCrack"),
    ({"sensor": "housing"}, r"sensor must be a Sensor"),
])
def test_bad_scenarios_are_refused(kwargs, message):
    with pytest.raises(GearDesignError, match=message):
        Scenario(**kwargs)


def test_bad_noise_and_sensor_are_refused():
    with pytest.raises(GearDesignError, match=r"snr_db must be a finite real number; got nan"):
        Noise(math.nan)
    with pytest.raises(GearDesignError, match=r"sensor location must be one of 'housing'"):
        Sensor(location="casing")
