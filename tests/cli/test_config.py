"""TOML simulation configs: schema errors name the key path, the allowed values and the value.

Expected values come from the seed paper's table (23/84 teeth, m = 2 mm, 0.22/1.90 kg,
4.858e-5/3.509e-3 kg m^2, 1800 rpm) and from the schema in ``geardyn.config``.
"""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geardyn import GearDesignError
from geardyn.config import (
    SimulationSettings,
    load_simulation_config,
    parse_simulation_config,
    parse_simulation_text,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_empty_config_is_the_healthy_reference_rig():
    from geardyn import reference_system

    system, faults, settings, stiffness = parse_simulation_text("", "empty.toml").build()
    assert system == reference_system()
    assert faults == ()
    assert settings == SimulationSettings()
    assert settings.fs == 51200.0  # the seed's sampling rate
    assert stiffness == {}


def test_healthy_example_states_the_reference_rig_explicitly():
    from geardyn import reference_system

    cfg = load_simulation_config(EXAMPLES / "healthy.toml")
    system = cfg.build().system
    assert system == reference_system()
    # the seed's table, as written in the example
    assert (system.pair.pinion.teeth, system.pair.gear.teeth) == (23, 84)
    assert system.pinion_mass == 0.22 and system.gear_mass == 1.90
    assert system.pinion_inertia == pytest.approx(4.858e-5, rel=1e-12)
    assert system.pinion_speed_rpm / 60 * 23 == pytest.approx(690.0, rel=1e-12)  # f_m


@pytest.mark.parametrize(
    ("name", "kind", "fields"),
    [
        ("crack", "RootCrack", {"depth": 1e-3, "angle_deg": 45.0, "start": 0.5}),
        ("pit", "SurfacePit", {"length": 1e-3, "width": 10e-3, "depth": 0.5e-3}),
        ("missing", "MissingTooth", {}),
    ],
)
def test_fault_examples_build_the_seed_faults(name, kind, fields):
    _, faults, _, _ = load_simulation_config(EXAMPLES / f"{name}.toml").build()
    assert len(faults) == 1
    fault = faults[0]
    assert type(fault).__name__ == kind
    assert (fault.gear, fault.tooth) == ("pinion", 0)
    for key, value in fields.items():
        assert getattr(fault, key) == pytest.approx(value, rel=1e-12)


def test_overrides_reach_the_built_objects():
    cfg = parse_simulation_text(
        """
        [gears.pinion]
        teeth = 25
        [gears.pinion.material]
        poisson_ratio = 0.29
        [system]
        bearing_stiffness = [[1e8, 2e8], [3e8, 4e8]]
        [operation]
        pinion_speed_rpm = 1200
        pinion_torque = 10
        [stiffness]
        elasticity = "plane_stress"
        points_per_mesh = 64
        [simulation]
        duration = 0.5
        snr_db = 20
        seed = 3
        """,
        "rig.toml",
    )
    system, _, settings, stiffness = cfg.build()
    assert stiffness == {"elasticity": "plane_stress", "points_per_mesh": 64}
    assert system.pair.pinion.teeth == 25
    assert system.pair.pinion.material.poisson_ratio == 0.29
    assert system.pair.gear.teeth == 84  # untouched: still the reference gear
    assert system.bearing_stiffness == ((1e8, 2e8), (3e8, 4e8))
    assert system.pinion_speed_rpm == 1200.0 and system.pinion_torque == 10.0
    assert (settings.duration, settings.snr_db, settings.seed) == (0.5, 20.0, 3)


def test_to_toml_round_trips():
    text = """
    [gears]
    center_distance = 0.1075
    [gears.gear.material]
    youngs_modulus = 2.1e11
    [system]
    bearing_damping = [400.0, 1300.0]
    [[faults]]
    type = "crack"
    depth = 0.0015
    [[faults]]
    type = "missing"
    tooth = 5
    [simulation]
    duration = 0.25
    sensor_location = "gear"
    """
    cfg = parse_simulation_text(text, "a.toml")
    again = parse_simulation_text(cfg.to_toml(), "a.toml")
    assert again == cfg


# --- every kind of bad config --------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "pattern"),
    [
        # unknown keys, with a suggestion
        ("[sytem]\npinion_mass = 1", r"bad\.toml: unknown table \[sytem\].*did you mean 'system'"),
        (
            "[system]\npinon_mass = 1",
            r"unknown key 'system\.pinon_mass'.*did you mean 'pinion_mass'",
        ),
        ("[gears.pinion]\nteth = 23", r"unknown key 'gears\.pinion\.teth'.*did you mean 'teeth'"),
        (
            "[[faults]]\ntype = 'crack'\ndepht = 1e-3",
            r"unknown key 'faults\[0\]\.depht'.*did you mean 'depth'",
        ),
        ("[simulation]\nduraton = 1", r"'simulation\.duraton'.*did you mean 'duration'"),
        # wrong types
        (
            "[system]\npinion_mass = 'heavy'",
            # the range is GearSystem's own (declared once, in its field metadata)
            r"system\.pinion_mass must be a finite number in \[1e-06, 1e\+06\]; got 'heavy'",
        ),
        (
            "[gears.pinion]\nteeth = 23.5",
            r"gears\.pinion\.teeth must be an integer in \[5, 10000\]; got 23\.5",
        ),
        ("[simulation]\nseed = true", r"simulation\.seed must be an integer"),
        ("system = 3", r"\[system\] must be a table; got int 3"),
        ("faults = {type = 'crack'}", r"faults must be an array of tables"),
        # out of range
        ("[system]\npinion_mass = -0.2",
         r"system\.pinion_mass must be in \[1e-06, 1e\+06\]; got -0\.2"),
        (
            "[operation]\npinion_speed_rpm = 0",
            r"operation\.pinion_speed_rpm must be in \(0, 100000\]; got 0\.0",
        ),
        ("[simulation]\nduration = 0", r"simulation\.duration must be in \(0, 3600\]; got 0\.0"),
        (
            "[gears.pinion.material]\npoisson_ratio = 0.5",
            r"poisson_ratio must be in \[0, 0\.5\); got 0\.5",
        ),
        (
            "[system]\nbearing_stiffness = [1e8, -1]",
            r"system\.bearing_stiffness\[1\] must be in \[1000, 1e\+16\]; got -1\.0",
        ),
        (
            "[[faults]]\ntype = 'crack'\nangle_deg = 120",
            r"faults\[0\]\.angle_deg must be in \[0, 90\]; got 120\.0",
        ),
        # unknown choices
        (
            "[[faults]]\ntype = 'crak'",
            r"faults\[0\]\.type must be one of 'crack', 'pit', 'missing'; got 'crak' "
            r"\(did you mean 'crack'\?\)",
        ),
        (
            "[[faults]]\ntype = 'pit'\ngear = 'pinon'",
            r"faults\[0\]\.gear must be one of 'pinion', 'gear'; got 'pinon'",
        ),
        ("[[faults]]\ngear = 'pinion'", r"faults\[0\]\.type is required"),
        (
            "[stiffness]\nroot = 'fillet'",
            r"stiffness\.root must be one of 'trochoid', 'simplified'",
        ),
        # not TOML at all
        ("[system\npinion_mass = 1", r"bad\.toml: not valid TOML"),
    ],
)
def test_bad_config_raises_naming_key_allowed_and_value(text, pattern):
    with pytest.raises(GearDesignError, match=pattern):
        parse_simulation_text(text, "bad.toml")


def test_physical_inconsistency_is_reported_at_build_with_the_table():
    # a bore beyond the pinion's root circle (r_f = 20.5 mm) passes the schema, not the Gear
    cfg = parse_simulation_text("[gears.pinion]\nbore_radius = 0.030", "bore.toml")
    with pytest.raises(GearDesignError, match=r"bore\.toml: \[gears\.pinion\] .*bore_radius"):
        cfg.build()


def test_fault_on_a_tooth_that_does_not_exist_is_reported_at_build():
    cfg = parse_simulation_text("[[faults]]\ntype = 'missing'\ntooth = 23", "tooth.toml")
    with pytest.raises(GearDesignError, match=r"tooth\.toml: \[faults"):
        cfg.build()


def test_unreadable_file_is_bad_input(tmp_path):
    with pytest.raises(GearDesignError, match="cannot be read"):
        load_simulation_config(tmp_path / "nope.toml")


def test_parse_needs_a_mapping():
    with pytest.raises(GearDesignError, match="must be a table"):
        parse_simulation_config([1, 2], "list")  # type: ignore[arg-type]


# --- property: any valid config survives to_toml -> parse -----------------------------------

_pos = st.floats(min_value=1e-6, max_value=1e6, allow_nan=False, allow_infinity=False)
_k = st.floats(min_value=1e3, max_value=1e12)  # GearSystem's bearing_stiffness range [N/m]
_fault = st.one_of(
    st.fixed_dictionaries({"type": st.just("crack"), "tooth": st.integers(0, 22),
                           "depth": st.floats(1e-5, 3e-3), "angle_deg": st.floats(0, 90),
                           "start": st.floats(0, 1)}),
    st.fixed_dictionaries({"type": st.just("pit"), "gear": st.sampled_from(["pinion", "gear"]),
                           "length": _pos, "width": _pos, "depth": _pos}),
    st.fixed_dictionaries({"type": st.just("missing"), "tooth": st.integers(0, 22)}),
)
_config = st.fixed_dictionaries(
    {},
    optional={
        "system": st.fixed_dictionaries({}, optional={
            "pinion_mass": _pos, "mesh_damping_ratio": st.floats(0, 1),
            "bearing_stiffness": st.one_of(_k, st.lists(_k, min_size=2, max_size=2),
                                           st.lists(st.lists(_k, min_size=2, max_size=2),
                                                    min_size=2, max_size=2))}),
        "operation": st.fixed_dictionaries({}, optional={"pinion_speed_rpm": st.floats(1, 1e4)}),
        "faults": st.lists(_fault, max_size=3),
        "simulation": st.fixed_dictionaries({}, optional={
            "duration": st.floats(0.01, 10), "snr_db": st.floats(-10, 80),
            "seed": st.integers(0, 2**31), "sensor_location": st.sampled_from(["pinion", "gear"])}),
    },
)


@settings(max_examples=60, deadline=None)
@given(_config)
def test_any_valid_config_round_trips_through_toml(mapping):
    """Schema-valid mappings (no physics checks at parse time): text form is lossless."""
    cfg = parse_simulation_config(mapping, "prop.toml")
    assert parse_simulation_text(cfg.to_toml(), "prop.toml") == cfg


def test_housing_table_overrides_the_reference_housing():
    from geardyn import reference_system

    base = reference_system().housing
    heavier = parse_simulation_text("[system.housing]\nmass = 40.0\n").build().system.housing
    # the mount is kept as a frequency: k_h scales with the mass, f_h = sqrt(k_h / M) / 2 pi
    assert heavier.mass == 40.0
    assert heavier.mount_frequency_hz == pytest.approx(base.mount_frequency_hz, rel=1e-12)
    assert heavier.mount_stiffness == pytest.approx(2 * base.mount_stiffness, rel=1e-9)
    stiff = parse_simulation_text("[system.housing]\nmount_stiffness = 1e8\n").build()
    assert stiff.system.housing.mount_frequency_hz == pytest.approx(
        np.sqrt(1e8 / base.mass) / (2 * np.pi), rel=1e-12)
    with pytest.raises(GearDesignError, match=r"unknown key 'system\.housing\.mas'.*'mass'"):
        parse_simulation_text("[system.housing]\nmas = 1\n")
    with pytest.raises(GearDesignError, match=r"\[system\.housing\] .*disagree"):
        parse_simulation_text("[system.housing]\nmount_stiffness = 1e8\n"
                              "mount_frequency_hz = 3\n").build()


def test_sensor_defaults_to_the_housing_as_in_the_seed():
    settings = parse_simulation_text("").simulation
    assert (settings.sensor_location, settings.sensor_quantity) == ("housing", "acceleration")
    assert settings.units == "m/s^2"
