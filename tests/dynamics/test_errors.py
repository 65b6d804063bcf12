"""Gear errors (runout, eccentricity, pitch) as a displacement excitation of the extended contact.

Every reference here is built without the kernel: the imposed error itself (eccentricity: all
pairs shift together, so the loaded TE shifts by exactly that error), and the quasi-static
force balance sum_k K_k max(0, y - e_k - delta_k) = T_p / R_bp solved by bisection on the mesh
record's slots (``mesh_stiffness(extension_gap=...)``: pair stiffness, no-load gap, tooth).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import geardyn
from geardyn import GearDesignError, GearErrors

SLOW_RPM = 60.0  # f_p = 1 Hz, f_m = 23 Hz: three orders of magnitude below the first mode


@pytest.fixture(scope="module")
def quasi_static():
    """A 60 rpm reference rig without friction (then F = T_p / R_bp exactly at rest)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", geardyn.GearDesignWarning)
        system = geardyn.reference_system(pinion_speed_rpm=SLOW_RPM, friction_coefficient=0.0)
        record = geardyn.mesh_stiffness(system.pair)
        extended = geardyn.mesh_stiffness(system.pair, extension_gap=200e-6)
    perfect = geardyn.simulate(system, 1.0, fs=10000.0, stiffness=record)
    return system, record, extended, perfect


def _run(system, record, errors):
    import dataclasses

    return geardyn.simulate(dataclasses.replace(system, errors=errors), 1.0, fs=10000.0,
                            stiffness=record)


def _static_te(system, extended, tooth_deviation):
    """Quasi-static mesh compression y(theta) on the record's grid: the root of
    sum_k K_k max(0, y - e_k - f_tooth(k)) = T_p / R_bp (piecewise linear, bisection)."""
    force = system.pinion_torque / system.pinion_base_radius
    k = np.nan_to_num(extended.pair_stiffness)
    gap = np.nan_to_num(extended.pair_gap, nan=1.0)
    tooth = extended.pinion_tooth
    delta = np.where(tooth >= 0, tooth_deviation[np.maximum(tooth, 0)], 0.0)
    low = np.full(extended.angle.size, -1e-4)
    high = np.full(extended.angle.size, 1e-3)
    for _ in range(80):
        mid = 0.5 * (low + high)
        over = np.sum(k * np.maximum(0.0, mid - gap - delta), axis=0) > force
        high, low = np.where(over, mid, high), np.where(over, low, mid)
    return 0.5 * (low + high)


def test_eccentricity_shifts_the_loaded_te_by_itself(quasi_static):
    system, record, _, perfect = quasi_static
    amplitude, phase = 5e-6, 30.0
    response = _run(system, record, GearErrors(pinion_eccentricity=amplitude,
                                               pinion_eccentricity_phase_deg=phase))
    shift = response.transmission_error - perfect.transmission_error
    imposed = amplitude * np.sin(perfect.pinion_angle + math.radians(phase))
    # all pairs see the same delta, so the static balance holds with y -> y + delta exactly;
    # what remains is the inertia m_e omega_p^2 E / k ~ 1e-8 E and the integration error
    # (measured 1.4e-4 E)
    assert np.max(np.abs(shift - imposed)) < 1e-3 * amplitude


def test_runout_te_and_its_sidebands_match_the_static_balance(quasi_static):
    system, record, extended, perfect = quasi_static
    runout = 5e-6
    z_p = system.pair.pinion.teeth
    response = _run(system, record, GearErrors(pinion_runout=runout))
    shift = response.transmission_error - perfect.transmission_error
    deviation = runout * np.sin(2.0 * np.pi * np.arange(z_p) / z_p)
    grid = _static_te(system, extended, deviation) - _static_te(system, extended,
                                                                np.zeros(z_p))
    theta = np.mod(perfect.pinion_angle, 2.0 * np.pi)
    expected = np.interp(theta, extended.angle, grid, period=2.0 * np.pi)
    # waveform: measured 1.0e-3 RMS (the kernel's cubic between grid nodes vs np.interp)
    rms = np.sqrt(np.mean((shift - expected) ** 2) / np.mean(expected**2))
    assert rms < 5e-3
    # the shaft sidebands of the mesh order (one revolution on 10000 samples: bins = orders);
    # measured agreement 2e-5 relative, levels 0.028 R and 0.030 R
    n = shift.size
    got, want = (np.abs(np.fft.rfft(x))[[z_p - 1, z_p + 1]] * 2.0 / n for x in (shift, expected))
    np.testing.assert_allclose(got, want, rtol=1e-3)
    # and they are of the order of the staircase's excitation R z sin(pi/z) / (pi (z +- 1))
    staircase = runout * z_p * math.sin(math.pi / z_p) / (math.pi * np.array([z_p - 1, z_p + 1]))
    assert np.all((got > 0.4 * staircase) & (got < 1.5 * staircase))


def test_uniform_pitch_deviation_is_a_constant_shift(quasi_static):
    system, record, _, perfect = quasi_static
    z_p = system.pair.pinion.teeth
    response = _run(system, record, GearErrors(pinion_pitch=[3e-6] * z_p))
    shift = response.transmission_error - perfect.transmission_error
    # every pair opens by 3 um: y shifts by exactly that (integration error only)
    assert np.max(np.abs(shift - 3e-6)) < 1e-3 * 3e-6


def test_gear_error_spans_the_hunting_period_from_a_one_revolution_record():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", geardyn.GearDesignWarning)
        system = geardyn.reference_system(friction_coefficient=0.0)
        record = geardyn.mesh_stiffness(system.pair)  # 1 revolution; the error needs 84
    errors = GearErrors(gear_eccentricity=4e-6, gear_eccentricity_phase_deg=-45.0)
    import dataclasses

    perfect = geardyn.simulate(system, 0.2, stiffness=record)
    response = geardyn.simulate(dataclasses.replace(system, errors=errors), 0.2,
                                stiffness=record)
    z_ratio = system.pair.pinion.teeth / system.pair.gear.teeth
    imposed = 4e-6 * np.sin(perfect.pinion_angle * z_ratio - math.radians(45.0))
    shift = response.transmission_error - perfect.transmission_error
    # f_g = 8.2 Hz at 1800 rpm: quasi-static (inertia m_e omega_g^2 E / k ~ 1e-7 E); measured
    # max deviation 2.1e-4 E (integration error)
    assert np.max(np.abs(shift - imposed)) < 2e-3 * 4e-6


def test_zero_errors_are_the_perfect_pair_bit_for_bit():
    system = geardyn.reference_system()
    import dataclasses

    a = geardyn.simulate(system, 0.02)
    b = geardyn.simulate(dataclasses.replace(system, errors=GearErrors()), 0.02)
    assert np.array_equal(a.signal(), b.signal())


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"pinion_runout": 60e-6}, "pinion_runout must be in [0, 5e-05]"),
    ({"gear_eccentricity": -1e-6}, "gear_eccentricity must be in"),
    ({"pinion_pitch": [1e-6] * 5}, "one deviation per tooth (23)"),
    ({"gear_pitch": [float("nan")] * 84}, "gear_pitch[0] must be a finite"),
    ({"pinion_runout_phase_deg": "x"}, "pinion_runout_phase_deg must be a finite"),
])
def test_bad_errors_are_refused(kwargs, words):
    with pytest.raises(GearDesignError) as info:
        geardyn.reference_system(errors=GearErrors(**kwargs))
    assert words in str(info.value)


def test_errors_need_the_extended_contact():
    with pytest.raises(GearDesignError, match="errors need contact='extended'"):
        geardyn.reference_system(contact="geometric",
                                 errors=GearErrors(pinion_runout=1e-6))
