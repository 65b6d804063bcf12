"""Input speed fluctuation: ``simulate(..., speed_ratio=r)`` reads the mesh at the integrated
shaft angle theta(t) = omega_0 [settle + int r dt]."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import geardyn
from geardyn import GearDesignError
from geardyn.dynamics.simulate import simulate

FS = 51200.0


@pytest.fixture(scope="module")
def tvms(extended_system):
    return geardyn.mesh_stiffness(extended_system.pair)


def _peak_relative(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def test_unit_speed_ratio_reproduces_the_constant_speed_run(extended_system, tvms):
    duration = 0.05
    n = round(duration * FS)
    nominal = simulate(extended_system, duration, stiffness=tvms)
    unit = simulate(extended_system, duration, stiffness=tvms, speed_ratio=np.ones(n))
    # theta = omega_0 [t_s + (t - t_s)] instead of omega_0 t: the same angles up to rounding
    # (measured 1.4e-12 of the peak signal, 3.7e-13 of the peak force)
    assert _peak_relative(unit.signal(), nominal.signal()) < 1e-9
    assert _peak_relative(unit.mesh_force, nominal.mesh_force) < 1e-9
    assert np.allclose(unit.pinion_angle, nominal.pinion_angle, rtol=1e-13, atol=0.0)


def test_constant_ratio_equals_a_run_at_that_speed(extended_system, tvms):
    # r = c everywhere and no settle: theta = c omega_0 t exactly, so the run must equal one at
    # c times the nominal speed (mesh frequency c f_m; everything else in the model is
    # speed-independent); measured 8e-11 of the peak signal (Hermite rounding of the angle)
    c, duration = 1.25, 0.05
    n = round(duration * FS)
    faster = simulate(dataclasses.replace(extended_system, pinion_speed_rpm=1800.0 * c),
                      duration, stiffness=tvms, settle=0.0)
    ratio = simulate(extended_system, duration, stiffness=tvms, settle=0.0,
                     speed_ratio=np.full(n, c))
    assert _peak_relative(ratio.signal(), faster.signal()) < 1e-9
    assert _peak_relative(ratio.mesh_force, faster.mesh_force) < 1e-9
    expected = c * extended_system.omega_pinion * np.arange(n) / FS
    assert np.allclose(ratio.pinion_angle, expected, rtol=0.0, atol=1e-12)


def test_pinion_angle_is_the_closed_form_integral_of_a_ramp(extended_system, tvms):
    # r(t) = 1 + a t over the record (PCHIP reproduces a line), r(0) = 1 through the settle:
    # theta = omega_0 (t_s + t + a t^2 / 2)
    duration, a = 0.02, 5.0
    n = round(duration * FS)
    t = np.arange(n) / FS
    r = simulate(extended_system, duration, stiffness=tvms, speed_ratio=1.0 + a * t)
    expected = extended_system.omega_pinion * (r.start_time + t + 0.5 * a * t**2)
    assert np.allclose(r.pinion_angle, expected, rtol=1e-13, atol=0.0)
    assert abs(math.remainder(r.pinion_angle[0], 2 * math.pi)) < 1e-9  # whole-turn settle


@pytest.mark.parametrize("contact, tolerance", [("extended", 0.02), ("geometric", 0.05)])
def test_the_mesh_follows_the_integrated_angle(extended_system, tvms, contact, tolerance):
    # quasi-static (120 rpm: f_m = 46 Hz, far below the 1.1 kHz lowest mode): the transmission
    # error is a function of the shaft angle only, so a run with a 20 % speed fluctuation must
    # give the constant-speed TE(theta) at its own angles. Measured: 0.8 % (extended), 2.3 %
    # (geometric: its stiffness steps ring) relative RMS of the TE's alternating part; read at
    # the nominal angle omega_0 t instead, the same records differ by 137 %.
    system = dataclasses.replace(extended_system, pinion_speed_rpm=120.0, contact=contact)
    duration = 0.5  # one revolution
    t = np.arange(round(duration * FS)) / FS
    const = simulate(system, duration, stiffness=tvms, settle=0.1)
    fluct = simulate(system, duration, stiffness=tvms, settle=0.1,
                     speed_ratio=1.0 + 0.2 * np.sin(2 * math.pi * 2.0 * t))
    period = 2 * math.pi
    angle = np.mod(const.pinion_angle, period)
    order = np.argsort(angle)
    te = np.interp(np.mod(fluct.pinion_angle, period), angle[order],
                   const.transmission_error[order], period=period)
    alternating = np.std(const.transmission_error)
    error = np.sqrt(np.mean((fluct.transmission_error - te) ** 2)) / alternating
    assert error < tolerance
    # the fluctuating run turned through the integral of r: 1 + 0.2 (1 - cos) / (4 pi) per s
    turned = fluct.pinion_angle[-1] - fluct.pinion_angle[0]
    tt = t[-1]
    closed = system.omega_pinion * (tt + 0.2 * (1 - math.cos(4 * math.pi * tt)) / (4 * math.pi))
    assert turned == pytest.approx(closed, rel=1e-6)


@pytest.mark.parametrize("ratio, match", [
    (np.ones(10), r"speed_ratio must hold one value per output sample \(round\(duration \* fs\)"
                  r" = 512\); got shape \(10,\)"),
    (np.zeros(512), r"speed_ratio must be in \(0, 10\] .*got min 0.0, max 0.0"),
    (np.full(512, np.nan), r"speed_ratio must be finite"),
])
def test_bad_speed_ratio_is_refused(extended_system, tvms, ratio, match):
    with pytest.raises(GearDesignError, match=match):
        simulate(extended_system, 0.01, stiffness=tvms, speed_ratio=ratio)
