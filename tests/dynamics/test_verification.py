"""Physics checks of the 6-DOF response against what the integrator did not produce.

Closed forms (static transmission error, single-DOF frequencies, friction statics), the
eigenvalues of an independently assembled linear model, step convergence, an adaptive
high-order reference integrator (solve_ivp DOP853) on an independently written right-hand side,
and energy conservation.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.integrate
import scipy.interpolate
import scipy.linalg

import geardyn
from geardyn.dynamics.simulate import simulate, static_deflection


def _undamped(system, **changes):
    return dataclasses.replace(system, bearing_damping=0.0, mesh_damping_ratio=0.0,
                               friction_coefficient=0.0, **changes)


def test_static_transmission_error_is_torque_over_base_radius_times_stiffness(system, tables):
    k = 3.0e8
    frictionless = dataclasses.replace(system, friction_coefficient=0.0)
    stiff = tables.constant_stiffness(system.pair, k)
    r = simulate(frictionless, 0.01, stiffness=stiff, settle=0.0)
    # constant stiffness, started at rest in static equilibrium: y = T_p / (R_p k) throughout
    expected = system.pinion_torque / (system.pinion_base_radius * k)
    assert np.max(np.abs(r.transmission_error / expected - 1.0)) < 1e-9
    # and the mesh force is the transmitted load T_p / R_p, the bearing deflects by F / k_py
    force = system.pinion_torque / system.pinion_base_radius
    assert np.max(np.abs(r.mesh_force / force - 1.0)) < 1e-9
    assert r.displacement[1, 0] == pytest.approx(-force / 1e8, rel=1e-9)
    assert r.displacement[4, 0] == pytest.approx(force / 1e8, rel=1e-9)


@pytest.mark.parametrize("offset, sign", [(+1e-3, +1.0), (-1e-3, -1.0)])
def test_friction_force_reverses_at_the_pitch_point(system, tables, offset, sign):
    # one pair at constant stiffness 1 mm past (before) the pitch point: the friction force on
    # the pinion is +mu F (-mu F) along x, so statically x_p = sign mu F / k_px, with
    # F = T_p / R_p to first order in mu s / R_p (about 2 % here, hence the 5 % tolerance)
    s = system.pair.pitch_point_position + offset
    q = static_deflection(system, tables.constant_stiffness(system.pair, 3e8, position=s))
    expected = sign * 0.05 * system.pinion_torque / system.pinion_base_radius / 1e8
    assert q[0] / expected == pytest.approx(1.0, abs=0.05)
    assert q[3] / expected == pytest.approx(-system.pinion_mass / system.pinion_mass, abs=0.05)


def _assembled_frequencies(system, k):
    """Eigenfrequencies of the y-theta block assembled by hand from the equations of motion."""
    r_p, r_g = system.pinion_base_radius, system.gear_base_radius
    m = np.diag([system.pinion_mass, system.gear_mass, system.pinion_inertia, system.gear_inertia])
    g = np.array([1.0, -1.0, r_p, -r_g])  # y = y_p - y_g + R_p th_p - R_g th_g
    stiffness = np.diag([1e8, 1e8, 0.0, 0.0]) + k * np.outer(g, g)
    omega2 = scipy.linalg.eigh(stiffness, m, eigvals_only=True)
    return np.sqrt(omega2[1:]) / (2 * math.pi)  # omega2[0] = 0: the rigid rotation


def _peak_frequency(signal, fs, near):
    """Frequency of the spectral maximum within 1 % of ``near``, parabolic in log power."""
    n = signal.size
    spec = np.abs(np.fft.rfft(signal * np.hanning(n))) ** 2
    freq = np.fft.rfftfreq(n, 1 / fs)
    band = np.flatnonzero(np.abs(freq - near) < 0.01 * near)
    i = band[np.argmax(spec[band])]
    a, b, c = np.log(spec[i - 1 : i + 2])
    peak = freq[i] + 0.5 * (a - c) / (a - 2 * b + c) * (freq[1] - freq[0])
    return peak, spec[i] / np.median(spec)


def test_response_spectrum_peaks_at_the_linear_model_eigenfrequencies(system, tables):
    k = 4.0e8
    free = _undamped(system)
    stiff = tables.constant_stiffness(free.pair, k)
    q0 = static_deflection(free, stiff)
    v0 = np.array([1e-3, 1e-3, 1e-3 / free.pinion_base_radius, -1e-3, -1e-3, 0.0])
    r = simulate(free, 0.25, stiffness=stiff, settle=0.0, initial_state=np.vstack([q0, v0]))
    assert not r.contact_loss.any()  # the kick stays far below the static compression
    expected = np.concatenate([[math.sqrt(1e8 / free.pinion_mass) / (2 * math.pi),
                                math.sqrt(1e8 / free.gear_mass) / (2 * math.pi)],
                               _assembled_frequencies(free, k)])
    # without friction the x modes live in x_p, x_g only; the other three in y and theta
    x_signal = sum(a / np.std(a) for a in r.acceleration[[0, 3]])
    yt_signal = sum(a / np.std(a) for a in r.acceleration[[1, 2, 4, 5]])
    carriers = [x_signal, x_signal, yt_signal, yt_signal, yt_signal]
    for f, signal in zip(expected, carriers, strict=True):
        peak, prominence = _peak_frequency(signal, r.fs, f)
        # 0.25 s Hann record: 4 Hz bins; parabolic interpolation is good to a fraction of a bin
        assert abs(peak - f) / f < 1e-3, (f, peak)
        assert prominence > 1e3
    # the model's own linearisation agrees with the hand assembly to round-off
    assert np.allclose(np.sort(expected), free.natural_frequencies_hz(k), rtol=1e-10)


def test_halving_the_step_changes_rms_acceleration_by_less_than_0p1_percent(system, tables):
    tvms = geardyn.mesh_stiffness(system.pair)
    coarse = simulate(system, 0.1, stiffness=tvms)
    fine = simulate(system, 0.1, stiffness=tvms, time_step=coarse.time_step / 2)
    # the periodic steady state's grid has a whole number of steps per period: at most the
    # step asked for, shorter by less than one step per period (1e-3 here)
    assert coarse.steady_state_period is not None
    assert coarse.time_step / 2 * (1 - 1e-3) < fine.time_step <= coarse.time_step / 2
    rms = [np.sqrt(np.mean(r.signal(location="pinion") ** 2)) for r in (coarse, fine)]
    assert abs(rms[0] / rms[1] - 1.0) < 1e-3


def _friction_table(stiffness, pair):
    """Independent transcription of the friction sums at the table nodes (per pair, by loop)."""
    k_pairs = np.nan_to_num(stiffness.pair_stiffness)
    s_pairs = stiffness.pair_position
    rows = np.zeros((4, stiffness.angle.size))
    rows[0] = stiffness.total
    for n in range(stiffness.angle.size):
        for k_i, s_i in zip(k_pairs[:, n], s_pairs[:, n], strict=True):
            if k_i > 0:
                lam = 1.0 if s_i > pair.pitch_point_position else -1.0
                w = k_i * lam / stiffness.total[n]
                rows[1:, n] += w * np.array([1.0, s_i, pair.line_of_action_length - s_i])
    return rows


def _reference_rhs(system, stiffness):
    """The seed's six equations, with the corrected signs and the rigid mode projected out."""
    rows = _friction_table(stiffness, system.pair)
    period = 2 * math.pi * stiffness.revolutions
    # scipy's PCHIP on three periods: the same monotone C1 cubic as the kernel's table
    nodes = np.concatenate([stiffness.angle - period, stiffness.angle, stiffness.angle + period])
    interpolants = [scipy.interpolate.PchipInterpolator(nodes, np.tile(row, 3)) for row in rows]
    r_p, r_g = system.pinion_base_radius, system.gear_base_radius
    mass = np.array([system.pinion_mass, system.pinion_mass, system.pinion_inertia,
                     system.gear_mass, system.gear_mass, system.gear_inertia])
    (kpx, kpy), (kgx, kgy) = system.bearing_stiffness
    (cpx, cpy), (cgx, cgy) = system.bearing_damping
    k_b = np.array([kpx, kpy, 0, kgx, kgy, 0])
    c_b = np.array([cpx, cpy, 0, cgx, cgy, 0])
    c_m = system.mesh_damping(stiffness.total.mean())
    mu = system.friction_coefficient
    phi = np.array([0, 0, 1 / r_p, 0, 0, 1 / r_g])  # rigid rotation, y unchanged

    def f(t, state):
        q, v = state[:6], state[6:]
        k, a_f, b_p, b_g = (float(p((system.omega_pinion * t) % period)) for p in interpolants)
        y = q[1] - q[4] + r_p * q[2] - r_g * q[5]
        dy = v[1] - v[4] + r_p * v[2] - r_g * v[5]
        force = max(k * y + c_m * dy, 0.0) if y > 0 else 0.0
        friction = mu * force * a_f
        load = np.array([friction, -force, system.pinion_torque - force * r_p - mu * force * b_p,
                         -friction, force, -system.gear_torque + force * r_g + mu * force * b_g])
        load = load - k_b * q - c_b * v
        # Lagrange multiplier of phi^T M q = 0: the drive holds the rigid rotation
        acc = load / mass
        acc -= phi * (phi @ load) / (phi @ (mass * phi))
        return np.concatenate([v, acc])

    return f


def test_rk4_agrees_with_solve_ivp_dop853_on_the_same_equations(system, tables):
    tvms = tables.rectangular_wave(system.pair, points_per_mesh=32)
    fs = 102400.0
    n = 512  # 5 ms: 3.4 mesh periods, 10 stiffness jumps, friction reversals
    q0 = static_deflection(system, tvms)
    state0 = np.vstack([q0, np.zeros(6)])
    r = simulate(system, n / fs, stiffness=tvms, fs=fs, settle=0.0, anti_alias=False,
                 initial_state=state0)
    rhs = _reference_rhs(system, tvms)
    sol = scipy.integrate.solve_ivp(rhs, (0.0, r.time[-1]), state0.ravel(), method="DOP853",
                                    t_eval=r.time, rtol=1e-10, atol=1e-14)
    assert sol.success
    acc = np.array([rhs(t, y)[6:] for t, y in zip(sol.t, sol.y.T, strict=True)]).T
    for dof in (0, 1, 2, 4):
        error = np.sqrt(np.mean((r.acceleration[dof] - acc[dof]) ** 2))
        assert error / np.sqrt(np.mean(acc[dof] ** 2)) < 5e-3, dof


def test_zero_friction_keeps_x_at_rest_and_friction_excites_mesh_harmonics(system, tables):
    tvms = tables.rectangular_wave(system.pair)
    frictionless = simulate(dataclasses.replace(system, friction_coefficient=0.0), 0.05,
                            stiffness=tvms)
    # no force acts along x without friction: the x DOFs stay at rest (round-off of the static
    # solve, 1e-18 of the micrometre deflections)
    assert np.max(np.abs(frictionless.displacement[[0, 3]])) < 1e-22
    r = simulate(system, 0.2, stiffness=tvms)
    a_x = r.acceleration[0] - r.acceleration[0].mean()
    spec = np.abs(np.fft.rfft(a_x)) ** 2
    freq = np.fft.rfftfreq(a_x.size, 1 / r.fs)
    harmonic = np.abs(freq / system.mesh_frequency_hz - np.round(freq / system.mesh_frequency_hz))
    at_harmonics = spec[(harmonic * system.mesh_frequency_hz < 6.0) & (freq > 1.0)].sum()
    # 0.2 s = 6 revolutions exactly: a mesh-periodic steady state puts its power on k f_m bins
    assert at_harmonics / spec[freq > 1.0].sum() > 0.99
    assert np.sqrt(np.mean(a_x**2)) > 1.0  # and it is not nothing [m/s^2]


def test_missing_tooth_loses_contact_and_never_pulls(system, tables):
    # no backlash: the seed's model; the record covers the first zero-stiffness zone, which
    # lies between (eps - 1) and 1 mesh period after pinion angle 0 (REFERENCES section 4)
    seed_model = dataclasses.replace(system, backlash=0.0)
    tvms = tables.rectangular_wave(system.pair, missing_pinion_tooth=0)
    period = 1 / system.mesh_frequency_hz
    r = simulate(seed_model, 1.5 * period, stiffness=tvms, settle=0.0, anti_alias=False,
                 fs=512000.0)
    assert r.mesh_force.min() >= 0.0
    eps = system.pair.contact_ratio
    node = period / 64  # linear interpolation ramps over one table interval at each edge
    in_gap = (r.time > (eps - 1) * period + node) & (r.time < period - node)
    # inside the zone no pair is in contact: the force is exactly zero and flagged as lost
    assert np.all(r.mesh_force[in_gap] == 0.0) and np.all(r.contact_loss[in_gap])
    # before it, the healthy double contact carries the load
    assert not r.contact_loss[r.time < (eps - 1) * period - 1e-5].any()


def test_back_flank_contact_bounds_the_missing_tooth_rebound(system, tables):
    b = 0.1e-3
    tvms = tables.rectangular_wave(system.pair, missing_pinion_tooth=0)
    r = simulate(dataclasses.replace(system, backlash=b), 4 / system.pinion_rotation_hz,
                 stiffness=tvms, anti_alias=False)
    y, force = r.transmission_error, r.mesh_force
    # drive flank pushes (F >= 0) for y > 0, back flank for y < -b (F <= 0), none in between
    assert np.all(force[y > 0] >= 0.0) and np.all(force[y < -b] <= 0.0)
    assert np.all(force[(y <= 0) & (y >= -b)] == 0.0)
    assert (force < 0).any()  # the rebound does reach the back flanks
    # once per revolution an impact: the largest |a| of each revolution is well above the
    # healthy level of the same table without the missing tooth
    healthy = simulate(system, 1 / system.pinion_rotation_hz,
                       stiffness=tables.rectangular_wave(system.pair))
    per_rev = [np.abs(part).max() for part in np.array_split(r.signal(location="pinion"), 4)]
    assert min(per_rev) > 3 * np.abs(healthy.signal(location="pinion")).max()


def test_undamped_constant_stiffness_run_conserves_energy(system, tables):
    free = _undamped(system)
    k = 4.0e8
    stiff = tables.constant_stiffness(free.pair, k)
    q0 = static_deflection(free, stiff)
    v0 = np.array([2e-3, 1e-3, 2e-3 / free.pinion_base_radius, -1e-3, 1e-3, 0.0])
    r = simulate(free, 0.02, stiffness=stiff, settle=0.0, anti_alias=False,
                 initial_state=np.vstack([q0, v0]), time_step=1e-6)
    q, v = r.displacement, r.velocity
    mass = np.array([free.pinion_mass, free.pinion_mass, free.pinion_inertia,
                     free.gear_mass, free.gear_mass, free.gear_inertia])
    kinetic = 0.5 * (mass[:, None] * v**2).sum(axis=0)
    elastic = 0.5 * 1e8 * (q[0] ** 2 + q[1] ** 2 + q[3] ** 2 + q[4] ** 2)
    elastic += 0.5 * k * r.transmission_error**2
    # the constant torques are conservative: potential -T_p theta_p + T_g theta_g
    torque = -free.pinion_torque * q[2] + free.gear_torque * q[5]
    energy = kinetic + elastic + torque
    assert not r.contact_loss.any()
    # RK4 at omega_max dt = 0.08 dissipates ~(omega dt)^6 / 144 per step: ~1e-6 here
    assert np.max(np.abs(energy - energy[0])) / kinetic.max() < 1e-5
