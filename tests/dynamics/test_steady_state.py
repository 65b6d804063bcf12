"""The periodic steady state (``simulate(periodic=True)``, ``dynamics.steady_state``).

Checked against what it did not produce: the record integrated throughout and a finer,
better-sampled integration of the same equations (step / 8 and the state stored at 8 fs instead
of 2 fs: the reference DAQ), closed forms for its pieces (a quintic's interpolant, a sinusoid
through the DAQ filter), the kinematics (acceleration lines = omega^2 x displacement lines), and
the cases where it must not apply.
"""

from __future__ import annotations

import dataclasses
import importlib
import math

import numpy as np
import pytest

import geardyn
from geardyn import GearDesignError
from geardyn.dynamics import _kernels as K
from geardyn.dynamics.simulate import simulate
from geardyn.dynamics.steady_state import (
    SteadyChannels,
    _interpolate,
    _quintic,
    periods_agree,
)

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")
simulate_module = importlib.import_module("geardyn.dynamics.simulate")  # the module, not simulate


def _rms_error(x, reference):
    return np.sqrt(np.mean((x - reference) ** 2)) / np.sqrt(np.mean((reference - reference.mean())
                                                                    ** 2))


@pytest.fixture(scope="module")
def runs():
    """The reference rig (extended contact) at 2100 rpm, 0.3 s: periodic, integrated, and the
    reference DAQ (step / 8, stored at 8 fs)."""
    system = geardyn.reference_system(pinion_speed_rpm=2100.0)
    tvms = geardyn.mesh_stiffness(system.pair)
    periodic = simulate(system, 0.3, stiffness=tvms)
    integrated = simulate(system, 0.3, stiffness=tvms, periodic=False)
    oversample = simulate_module.OVERSAMPLE
    try:
        simulate_module.OVERSAMPLE = 8
        reference = simulate(system, 0.3, stiffness=tvms, periodic=False,
                             time_step=integrated.time_step / 8)
    finally:
        simulate_module.OVERSAMPLE = oversample
    return periodic, integrated, reference


def test_the_record_is_read_from_the_steady_state_with_the_label_of_its_run(runs):
    periodic, integrated, _ = runs
    assert periodic.steady_state_period == pytest.approx(60.0 / 2100.0, rel=1e-12)
    assert integrated.steady_state_period is None
    assert periodic.faults == integrated.faults == ()
    assert periodic.signal().shape == integrated.signal().shape == (15360,)
    np.testing.assert_array_equal(periodic.time, integrated.time)
    np.testing.assert_array_equal(periodic.pinion_angle, integrated.pinion_angle)


@pytest.mark.parametrize("name, get, measured", [
    # relative RMS error against the reference DAQ, measured periodic / integrated
    ("housing signal", lambda r: r.signal(), (2.5e-4, 3.1e-4)),
    ("mesh force", lambda r: r.mesh_force, (3.1e-3, 3.3e-3)),
    ("transmission error", lambda r: r.transmission_error, (5.3e-4, 6.0e-4)),
    ("pinion y acceleration", lambda r: r.acceleration[1], (3.0e-3, 1.1e-2)),
    ("pinion rotation acceleration", lambda r: r.acceleration[2], (4.4e-3, 1.6e-2)),
])
def test_the_steady_state_is_as_accurate_as_the_integration_or_more(runs, name, get, measured):
    # The integration stores the state at 2 fs, so content in [fs, 2 fs] folds into the band
    # before the DAQ filter; the steady state's period is filtered from its steps (4 fs): the
    # accelerations are 3-4x closer to the reference DAQ, the rest as close or closer
    periodic, integrated, reference = runs
    error_periodic = _rms_error(get(periodic), get(reference))
    error_integrated = _rms_error(get(integrated), get(reference))
    assert error_periodic < 1.1 * error_integrated, name
    assert error_periodic == pytest.approx(measured[0], rel=0.3), name
    assert error_integrated == pytest.approx(measured[1], rel=0.3), name


def test_contact_flags_agree_with_the_integration(runs):
    periodic, integrated, _ = runs
    assert not periodic.contact_loss.any() and not integrated.contact_loss.any()
    # a missing pinion tooth at 2 N m: the teeth separate in its gap, a periodic orbit with
    # contact loss; the fraction of samples flagged, measured 3.89 % against 3.54 % integrated
    # (the integrator does not locate the impacts: its own error is 22 % of the acceleration)
    system = geardyn.reference_system(pinion_torque=2.0)
    missing = (geardyn.MissingTooth(gear="pinion", tooth=0),)
    tvms = geardyn.mesh_stiffness(system.pair, faults=missing)
    loss = [simulate(system, 0.3, stiffness=tvms, periodic=periodic).contact_loss.mean()
            for periodic in (True, False)]
    assert loss[1] > 0.02
    assert loss[0] == pytest.approx(loss[1], rel=0.2)


def test_acceleration_lines_are_omega_squared_times_the_displacement_lines():
    # kinematics of a periodic motion, harmonic by harmonic (the first seven mesh harmonics of
    # the bearing DOF): measured 2e-5 here (the integrated record: 1.5e-3 at the first, whose
    # line is 1.8 m/s^2 against 65 m/s^2 at the fourth)
    system = dataclasses.replace(geardyn.reference_system(), contact="geometric")
    response = simulate(system, 1.0)
    assert response.steady_state_period is not None
    x, a = response.displacement[1], response.acceleration[1]
    frequency = np.fft.rfftfreq(x.size, 1.0 / response.fs)
    bins = [int(np.argmin(np.abs(frequency - h * system.mesh_frequency_hz))) for h in range(1, 8)]
    omega = 2.0 * math.pi * frequency[bins]
    ratio = np.abs(np.fft.rfft(a)[bins]) / (omega**2 * np.abs(np.fft.rfft(x)[bins]))
    assert np.max(np.abs(ratio - 1.0)) < 1e-4


def test_a_crack_keeps_its_signature_to_half_a_percent():
    # the seed crack's FM4 (TSA of the sensor signal) and RMS, periodic against integrated:
    # measured 0.03 %, below the integrator's own error level (its sideband energies move by
    # <= 0.5 %: tests/pipeline/test_golden.py's notes)
    from geardyn.signals.indicators import indicators

    system = geardyn.reference_system()
    crack = geardyn.RootCrack(gear="pinion", tooth=0, depth=1e-3)
    tvms = geardyn.mesh_stiffness(system.pair, faults=(crack,))
    values = []
    for periodic in (True, False):
        response = simulate(system, 0.2, stiffness=tvms, periodic=periodic)
        values.append(indicators(response.signal(), fs=response.fs,
                                 shaft_frequency_hz=system.pinion_rotation_hz,
                                 teeth=system.pair.pinion.teeth))
    assert values[0].fm4 == pytest.approx(values[1].fm4, rel=2e-3)
    assert values[0].rms == pytest.approx(values[1].rms, rel=1e-3)


@pytest.mark.parametrize("case", ["speed_ratio", "point samples", "short", "undamped",
                                  "start-up transient"])
def test_runs_that_are_not_periodic_are_integrated_throughout(case):
    # "start-up transient": no settle, so the record starts with the run-up from rest, which
    # the caller asked to see; its first two periods differ by 8 % of the signal, and
    # the record must keep it rather than be replaced by the steady state of later periods
    system = geardyn.reference_system()
    kwargs: dict = {"settle": 0.0} if case in ("undamped", "start-up transient") else {}
    duration = 0.2
    if case == "speed_ratio":
        kwargs["speed_ratio"] = 1.0 + 0.01 * np.sin(np.arange(10240) / 51200.0 * 2 * math.pi * 5)
    elif case == "point samples":
        kwargs["anti_alias"] = False
    elif case == "short":
        duration = 0.09  # < 3 revolutions of 33.3 ms
    else:  # no settle and almost no damping: two periods cannot agree
        system = dataclasses.replace(system, mesh_damping_ratio=1e-5,
                                     bearing_damping=((1e-3, 1e-3), (1e-3, 1e-3)))
    tvms = geardyn.mesh_stiffness(system.pair)
    periodic = simulate(system, duration, stiffness=tvms, **kwargs)
    integrated = simulate(system, duration, stiffness=tvms, periodic=False, **kwargs)
    assert periodic.steady_state_period is None
    # the same integration, bit for bit
    np.testing.assert_array_equal(periodic.signal(location="pinion"),
                                  integrated.signal(location="pinion"))
    np.testing.assert_array_equal(periodic.mesh_force, integrated.mesh_force)


def test_periodic_must_be_a_bool():
    with pytest.raises(GearDesignError, match="periodic"):
        simulate(geardyn.reference_system(), 0.1, periodic="yes")


def test_periods_agree_bounds_the_change_between_periods():
    params = np.zeros(K.N_PARAMS)
    params[K.P_R_P], params[K.P_R_G] = 0.02, 0.08
    steps = 100
    t = np.arange(2 * steps + 1) / steps
    q = np.tile(np.sin(2 * math.pi * t), (6, 1))
    v = np.tile(np.cos(2 * math.pi * t), (6, 1))
    assert periods_agree(q, v, 0, steps, 1e-12, params)
    # a transient of 1e-5 of the range, changing by its whole size over a period
    drift = q + 1e-5 * np.exp(-5.0 * t)
    assert not periods_agree(drift, v, 0, steps, 1e-6, params)
    assert periods_agree(drift, v, 0, steps, 1e-4, params)
    # the periods may start after a settle; a NaN never agrees
    settled = np.concatenate([np.full((6, 7), 99.0), q], axis=1)
    assert periods_agree(settled, np.concatenate([np.zeros((6, 7)), v], axis=1), 7, steps,
                         1e-12, params)
    broken = q.copy()
    broken[2, 150] = np.nan
    assert not periods_agree(broken, v, 0, steps, 1e-3, params)


def test_quintic_hermite_reproduces_a_quintic_and_its_derivative():
    # p(t) = sum c_k t^k on a step [t0, t0 + h]: the interpolant through p, p', p'' at both ends
    # is p itself (degree 5), read at any fraction
    p = np.polynomial.Polynomial([0.3, -1.2, 0.7, 2.0, -0.5, 0.9])
    dp, ddp = p.deriv(), p.deriv(2)
    t0, h = 0.4, 0.25
    bq = np.array([[p(t0), p(t0 + h)]] * 6)
    bv = np.array([[dp(t0), dp(t0 + h)]] * 6)
    ba = np.array([[ddp(t0), ddp(t0 + h)]] * 6)
    for theta in (0.0, 0.17, 0.5, 0.93, 1.0):
        value, slope = _quintic(theta)
        x, w = _interpolate(value, slope, bq, bv, ba, 3, 0, h)
        assert x == pytest.approx(p(t0 + theta * h), abs=1e-13)
        assert w == pytest.approx(dp(t0 + theta * h), abs=1e-12)


def test_the_daq_filter_passes_a_sinusoid_by_its_frequency_response():
    # A row sin(2 pi f t) over the period, f = m / P: the output at t_n = n / fs is
    # H(f) sin(2 pi f t_n), H the FIR's zero-phase response at the stored rate, written here
    # as the DTFT of the taps (np.exp), not the cosine sum of the class
    fs, steps = 51200.0, 6827  # the reference rig's steps per revolution
    period = 23 / 690.0  # one pinion revolution of the reference rig [s]
    step = period / steps
    fir = simulate_module._fir(fs, 2)
    plan = dataclasses.make_dataclass("Plan", ["fir", "oversample", "fs", "n_out", "start_time",
                                               "params", "table"])(
        fir, 2, fs, 4000, 0.0, np.zeros(K.N_PARAMS), np.zeros((1, 8)))
    t = np.arange(2 * steps + 1) * step
    for m in (1, 23, 460, 690, 800):
        f = m / period
        rows = np.tile(np.sin(2 * math.pi * f * t), (6, 1))
        channels = SteadyChannels(rows, rows, rows, np.zeros(t.size, bool), 0, steps, step,
                                  plan)
        lags = (np.arange(fir.size) - fir.size // 2) / (2 * fs)
        gain = np.real(np.sum(fir * np.exp(-2j * math.pi * f * lags)))
        t_out = np.arange(4000) / fs
        expected = gain * np.sin(2 * math.pi * f * t_out)
        got = channels.row("displacement", 0)
        # 6-point Lagrange on the 16 fs grid: 2e-7 of the amplitude at 800 x 30 Hz = 24 kHz
        assert np.max(np.abs(got - expected)) < 1e-6, m


def test_a_transient_left_after_two_periods_costs_one_period_more():
    # 2700 rpm: the default settle is one revolution (22.2 ms) for a 60 dB decay of 21.6 ms,
    # and two periods after it still differ by 2.3 x the tolerance; the third agrees with the
    # second to 1e-3 of it. The record then matches the integrated one as closely as at other
    # speeds (measured 1.8e-4 of the signal's RMS, the two integrations' own difference)
    system = geardyn.reference_system(pinion_speed_rpm=2700.0)
    tvms = geardyn.mesh_stiffness(system.pair)
    periodic = simulate(system, 0.3, stiffness=tvms)
    integrated = simulate(system, 0.3, stiffness=tvms, periodic=False)
    assert periodic.steady_state_period == pytest.approx(60.0 / 2700.0, rel=1e-12)
    assert _rms_error(periodic.signal(), integrated.signal()) < 5e-4


def test_the_mean_mesh_force_carries_the_torque():
    # Newton on the pinion over whole periods of a periodic motion: without friction
    # I_p theta_p'' = T_p - F R_p averages to zero (the rigid rotation carries no net
    # acceleration with balanced torques), so mean(F) = T_p / R_bp. The record's 30 periods:
    # measured 7.0e-7 (integrated: 2.7e-7)
    system = dataclasses.replace(geardyn.reference_system(), friction_coefficient=0.0)
    response = simulate(system, 1.0)
    assert response.steady_state_period is not None
    load = system.pinion_torque / system.pinion_base_radius
    assert abs(np.mean(response.mesh_force) / load - 1.0) < 5e-6


def test_zero_phase_response_is_the_fir_cosine_sum():
    # Clenshaw's recurrence against the definition, sum over every lag k of h_k cos(k theta),
    # for the DAQ's taps (half-band, 109) and random symmetric taps; and at theta = 0 the DC
    # gain sum h_k = 1 of the DAQ filter
    from geardyn.dynamics.steady_state import zero_phase_response

    simulate_module = importlib.import_module("geardyn.dynamics.simulate")
    rng = np.random.default_rng(3)
    half = rng.standard_normal(20)
    for taps in (simulate_module._fir(51200.0, 2), np.concatenate([half[:0:-1], half])):
        theta = np.linspace(0.0, np.pi, 777)
        lags = np.arange(taps.size) - taps.size // 2
        direct = np.cos(np.outer(theta, lags)) @ taps
        got = zero_phase_response(taps, theta)
        assert np.max(np.abs(got - direct)) <= 1e-14 * np.abs(taps).sum()
    assert zero_phase_response(simulate_module._fir(51200.0, 2), np.zeros(1))[0] == \
        pytest.approx(1.0, abs=1e-15)


@pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")
def test_point_samples_repeat_over_a_whole_number_of_periods_and_samples():
    # 1800 rpm at 51.2 kHz: 3 revolutions = 5120 samples exactly (1200 rpm: 1 = 2560; 1342.1
    # rpm: none within the record), so the mesh force and contact flags of samples n and
    # n + 5120 are one evaluation; against every sample evaluated (steady_samples over the
    # whole record), with contact loss (a missing tooth at 2 N m): the flags identical, the
    # force to the phase's round-off (measured 8.8e-12 of the peak)
    steady = importlib.import_module("geardyn.dynamics.steady_state")
    assert steady._samples_per_repeat(1 / 30, 51200.0, 51200) == 5120
    assert steady._samples_per_repeat(1 / 20, 51200.0, 51200) == 2560
    assert steady._samples_per_repeat(60 / 1342.1, 51200.0, 51200) is None
    assert steady._samples_per_repeat(1 / 30, 51200.0, 10000) is None  # not twice in the record
    system = geardyn.reference_system(pinion_torque=2.0, backlash=1e-4)
    response = simulate(system, 0.5, faults=(geardyn.MissingTooth(gear="pinion", tooth=0),))
    channels = response._channels
    force, loss = channels.point_samples()
    every_force, every_loss = steady.steady_samples(*channels._samples_args)
    assert loss.sum() > 100 and np.array_equal(loss, every_loss)
    assert np.max(np.abs(force - every_force)) < 1e-10 * np.max(np.abs(every_force))


def test_steps_per_mesh_period_have_small_prime_factors_only():
    # simulate._smooth: the least integer >= n whose prime factors are <= 11 (pocketfft's fast
    # passes), checked against trial division over a range; the gaps stay small (at most 6.2 %
    # above 100, at 113 -> 120; the reference rig's 1200-3900 rpm take 0-2.9 % more steps)
    smooth = importlib.import_module("geardyn.dynamics.simulate")._smooth

    def largest_factor(m):
        p, last = 2, 1
        while m > 1:
            while m % p == 0:
                m, last = m // p, p
            p += 1
        return last

    assert smooth(446) == 448 and smooth(297) == 297 and smooth(13) == 14 and smooth(1) == 1
    for n in range(100, 3000):
        m = smooth(n)
        assert largest_factor(m) <= 11 and m >= n and m <= 1.062 * n
        assert all(largest_factor(k) > 11 for k in range(n, m))
