"""GearSystem: validation, accepted bearing shapes, derived quantities, the linear model."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from geardyn import GearDesignError
from geardyn.dynamics.model import reference_system


def test_reference_system_matches_the_seed_table(system):
    # seed paper, parameter table: 23/84 teeth, m = 2 mm, masses, inertias, 1800 rpm
    assert (system.pair.pinion.teeth, system.pair.gear.teeth) == (23, 84)
    assert system.pinion_mass == 0.22 and system.gear_mass == 1.90
    assert system.pinion_inertia == 4.858e-5 and system.gear_inertia == 3.509e-3
    # f_m = 23 x 30 Hz = 690 Hz (seed text)
    assert system.mesh_frequency_hz == pytest.approx(690.0, rel=1e-12)
    # gear speed ~493 rpm (seed table): 1800 x 23 / 84 = 492.86
    assert system.pinion_speed_rpm * 23 / 84 == pytest.approx(493.0, abs=0.5)


def test_equivalent_mass_and_gear_torque(system):
    r_p, r_g = system.pinion_base_radius, system.gear_base_radius
    # base radii r cos(20 deg): 23 x 1 mm x cos 20 = 21.613 mm (REFERENCES section 2)
    assert r_p == pytest.approx(21.613e-3, abs=1e-6)
    # m_e = 1 / (R_p^2 / I_p + R_g^2 / I_g), the series of the two torsional masses
    expected = 1.0 / (r_p**2 / 4.858e-5 + r_g**2 / 3.509e-3)
    assert system.equivalent_mass == pytest.approx(expected, rel=1e-12)
    # static balance of the rigid rotation: T_g / R_g = T_p / R_p
    assert system.gear_torque / r_g == pytest.approx(system.pinion_torque / r_p, rel=1e-12)


@pytest.mark.parametrize("value, expected", [
    (2e8, ((2e8, 2e8), (2e8, 2e8))),
    ((1e8, 3e8), ((1e8, 1e8), (3e8, 3e8))),
    (((1e8, 2e8), (3e8, 4e8)), ((1e8, 2e8), (3e8, 4e8))),
    ([[1e8, 2e8], [3e8, 4e8]], ((1e8, 2e8), (3e8, 4e8))),
    (np.array([[1e8, 2e8], [3e8, 4e8]]), ((1e8, 2e8), (3e8, 4e8))),
])
def test_bearing_shapes_normalise_to_gear_by_direction(system, value, expected):
    assert dataclasses.replace(system, bearing_stiffness=value).bearing_stiffness == expected


@pytest.mark.parametrize("field, value, match", [
    ("pinion_mass", 0.0, r"pinion_mass must be in \[1e-06, 1e\+06\]; got 0.0"),
    ("gear_mass", -1.9, r"gear_mass must be in \[1e-06, 1e\+06\]; got -1.9"),
    ("pinion_inertia", float("nan"), r"pinion_inertia must be a finite real number; got nan"),
    ("gear_inertia", "big", r"gear_inertia must be a finite real number; got 'big'"),
    ("bearing_stiffness", 0.0, r"bearing_stiffness must be in \[1000, 1e\+16\]; got 0.0"),
    ("bearing_stiffness", (1e8, 1e8, 1e8), r"bearing_stiffness must be a scalar, \(pinion, gear\)"),
    ("bearing_stiffness", ((1e8, -1.0), 1e8), r"bearing_stiffness\[pinion\]\[y\] must be in"),
    ("bearing_damping", -5.0, r"bearing_damping must be in \[0, 1e\+10\]; got -5.0"),
    ("mesh_damping_ratio", 1.5, r"mesh_damping_ratio must be in \[0, 1\]; got 1.5"),
    ("friction_coefficient", 0.8, r"friction_coefficient must be in \[0, 0.5\]; got 0.8"),
    ("pinion_torque", -10.0, r"pinion_torque must be in \[0, inf\); got -10.0"),
    ("pinion_speed_rpm", 0.0, r"pinion_speed_rpm must be in \(0, 100000\]; got 0.0"),
    ("pinion_speed_rpm", float("inf"), r"pinion_speed_rpm must be a finite real number"),
    ("backlash", -1e-5, r"backlash must be in \[0, 0.001\]; got -1e-05"),
    # issue 13 fuzz: a 1e-300 kg pinion made the eigenproblem fail (LinAlgError)
    ("pinion_mass", 1e-300, r"pinion_mass must be in \[1e-06, 1e\+06\]; got 1e-300"),
    ("pinion_inertia", 1e-300, r"pinion_inertia must be in \[1e-15, 1e\+07\]; got 1e-300"),
    ("pair", "23x84", r"pair must be a geardyn.GearPair"),
])
def test_bad_input_names_parameter_range_and_value(system, field, value, match):
    with pytest.raises(GearDesignError, match=match):
        dataclasses.replace(system, **{field: value})


def test_zero_damping_is_allowed_for_conservative_checks(system):
    undamped = dataclasses.replace(system, bearing_damping=0.0, mesh_damping_ratio=0.0)
    assert undamped.bearing_damping == ((0.0, 0.0), (0.0, 0.0))
    assert undamped.mesh_damping(4e8) == 0.0


def test_mesh_damping_definition(system):
    # c_m = 2 zeta sqrt(k m_e) (REFERENCES section 6)
    k = 4e8
    assert system.mesh_damping(k) == pytest.approx(
        2 * 0.07 * math.sqrt(k * system.equivalent_mass), rel=1e-12)


def test_natural_frequencies_closed_forms(system):
    k = 4e8
    f = system.natural_frequencies_hz(k)
    assert f.shape == (5,)
    # without friction the x translations decouple: sqrt(k_b / m) / 2 pi (single-DOF oscillator)
    for m in (system.pinion_mass, system.gear_mass):
        f_x = math.sqrt(1e8 / m) / (2 * math.pi)
        assert np.min(np.abs(f - f_x)) / f_x < 1e-10
    # rigid bearings: only the torsional mode remains, sqrt(k / m_e) / 2 pi
    stiff = dataclasses.replace(system, bearing_stiffness=1e15)
    f_t = math.sqrt(k / system.equivalent_mass) / (2 * math.pi)
    assert stiff.natural_frequencies_hz(k)[0] == pytest.approx(f_t, rel=1e-5)


def test_decay_rates_of_a_damped_mode(system):
    # rigid bearings: the torsional mode decays at zeta omega_n with the mesh damping ratio
    stiff = dataclasses.replace(system, bearing_stiffness=1e15, bearing_damping=0.0)
    k = 4e8
    rates = stiff.decay_rates(k, stiff.mesh_damping(k))
    omega_n = math.sqrt(k / system.equivalent_mass)
    target = 0.07 * omega_n
    assert np.min(np.abs(rates - target)) / target < 1e-5  # bearings 1e15, not infinite
    # the undamped x translations keep a zero decay rate
    assert np.min(np.abs(rates)) < 1e-6 * target


def test_reference_overrides_are_validated():
    assert reference_system(pinion_torque=5.0).pinion_torque == 5.0
    with pytest.raises(GearDesignError, match="pinion_torque must be in"):
        reference_system(pinion_torque=-5.0)
