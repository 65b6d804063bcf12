"""Extended (corner) contact: each pair carries K_i max(0, y - e_i) with its no-load gap e_i.

Checks against what the kernel did not produce: the previous (geometric) model's stored
output, an independently written right-hand side under solve_ivp, energy, the light-load
limit, and the missing-tooth re-engagement measured from the response and the geometry.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.interpolate

import geardyn
from geardyn.dynamics import _kernels as K
from geardyn.dynamics.simulate import _plan, simulate, static_deflection
from geardyn.faults import MissingTooth
from geardyn.geometry.contact import DEFAULT_GAP_LIMIT, extension_limits, no_load_gap
from geardyn.stiffness.tvms import pair_stiffness_at

pytestmark = pytest.mark.filterwarnings("ignore:fillet-foundation fit")
GOLDEN = Path(__file__).parents[1] / "data" / "geometric_golden.npz"


def test_geometric_mode_reproduces_the_previous_model_to_rounding(system):
    # tests/data/geometric_golden.npz: written by the code before extended contact existed
    # (commit 2828cd6, reference_system(), 40 points per mesh, settle 1/30 s, 4 ms), healthy
    # and missing tooth; the geometric mode must give the same floats up to rounding, also from
    # a record that carries extension slots (they are ignored by the geometric table). The
    # golden file was written on another CPU: the compiled loop's floating-point contraction
    # differs by ~1e-14 relative between x86 machines (measured 1.3e-14 on an AMD EPYC), so the
    # comparison allows 1e-11 of the peak, far below any modelling change (>= 1e-6).
    golden = np.load(GOLDEN)
    for name, faults in (("healthy", ()), ("missing", (MissingTooth(),))):
        for gap in (0.0, DEFAULT_GAP_LIMIT):
            tvms = geardyn.mesh_stiffness(system.pair, faults=faults, points_per_mesh=40,
                                          extension_gap=gap)
            r = simulate(system, 0.004, stiffness=tvms, settle=1 / 30)
            for field, value in (("acceleration", r.acceleration), ("force", r.mesh_force)):
                expected = golden[f"{name}_{field}"]
                np.testing.assert_allclose(value, expected, rtol=0,
                                           atol=1e-11 * np.abs(expected).max(),
                                           err_msg=f"{name}, gap {gap}, {field}")


def test_contact_model_choice_and_unknown_models_are_refused(extended_system):
    # extended (corner) contact is the default: under load the teeth meet before the path of
    # contact; geometric (the seed's model) is one field away
    assert geardyn.reference_system().contact == "extended"
    assert geardyn.reference_system(contact="geometric").contact == "geometric"
    assert extended_system.contact == "extended"
    with pytest.raises(geardyn.GearDesignError,
                       match="contact must be one of 'geometric', 'extended'; got 'corner'"):
        dataclasses.replace(extended_system, contact="corner")


def test_extended_mode_refuses_records_off_the_roll_angle_kinematics(extended_system, tables):
    # a fixed contact position is not a pair moving along the line of action
    with pytest.raises(geardyn.GearDesignError, match="contact='extended' needs a record"):
        simulate(extended_system, 0.001, stiffness=tables.constant_stiffness(
            extended_system.pair))


@pytest.fixture(scope="module")
def tvms(system):
    return geardyn.mesh_stiffness(system.pair)


def _pair_loads(pair, record, angle, y):
    """Independent per-pair elastic forces K_i max(0, y - e_i) at a nominal pinion angle.

    K_i from the healthy record's slots on [A, E] (the nearest in-path node outside), e_i
    from the geometry, pairs found by the roll-angle relation s_k = s_A + r_bp (phi - 2 pi k/z_p).
    """
    z_p, r_bp = pair.pinion.teeth, pair.pinion.base_radius
    a, step = pair.contact_start_position, r_bp * (record.angle[1] - record.angle[0])
    before, after = extension_limits(pair, DEFAULT_GAP_LIMIT)
    nodes = np.rint((record.pair_position - a) / step)
    k_of_node = {}
    for value, node in zip(record.pair_stiffness.ravel(), nodes.ravel(), strict=True):
        if np.isfinite(node):
            k_of_node[int(node)] = value
    last = max(k_of_node)
    out = []
    for k in range(-3, z_p + 3):
        s = a + r_bp * (angle - 2 * math.pi * k / z_p)
        lo, hi = a - math.floor((a - before) / step) * step, a + last * step + math.floor(
            (after - a - last * step) / step) * step
        if not lo <= s <= hi:
            continue
        node = min(max((s - a) / step, 0), last)
        # linear between nodes: the kernel's cubic agrees to the curvature of K
        i0 = int(math.floor(node))
        i1 = min(i0 + 1, last)
        k_i = k_of_node[i0] + (node - i0) * (k_of_node[i1] - k_of_node[i0])
        out.append((s, k_i, max(0.0, y - float(no_load_gap(pair, s)))))
    return out


def test_no_tensile_pair_force_and_forces_match_the_pair_sum(extended_system, tvms):
    plan = _plan(extended_system, 0.001, (), 51200.0, 0.0, tvms, None, False, None)
    rng = np.random.default_rng(3)
    a = np.empty(6)
    r_p = extended_system.pinion_base_radius
    checked = 0
    for _ in range(200):
        angle = rng.uniform(0, 2 * math.pi)
        y = rng.uniform(-20e-6, 60e-6)
        q = np.array([0, y, 0, 0, 0, 0.0])
        v = np.array([0, 0, rng.uniform(-1, 1) / r_p, 0, 0, 0])  # y' up to 1 m/s either way
        t = angle / extended_system.omega_pinion
        force, _ = K.rhs(t, q, v, plan.params, plan.table, plan.table.shape[0], a)
        assert force >= 0.0 or y < -extended_system.backlash
        elastic = sum(k * d for _, k, d in _pair_loads(extended_system.pair, tvms, angle, y))
        c_m = plan.params[K.P_C_MESH]
        expected = max(elastic + c_m * v[2] * r_p, 0.0) if elastic > 0 else 0.0
        # the kernel interpolates K and e by monotone cubics on the 200-per-mesh grid: the
        # linear K and exact e here agree to ~1e-4 of the force (measured max 2e-5 relative)
        assert force == pytest.approx(expected, rel=2e-3, abs=1e-3), (angle, y)
        checked += expected > 0
    assert checked > 50  # the draws do load the mesh


def _run_pair(system, tvms, duration=0.1):
    ext = simulate(system, duration, stiffness=tvms)
    geo = simulate(dataclasses.replace(system, contact="geometric"), duration, stiffness=tvms)
    return ext, geo


def test_at_light_load_extended_tends_to_geometric(extended_system, tvms):
    # the engagement before A lasts while e(s) < y: e ~ 0.041 mm^-1 (A - s)^2 (geometry
    # tests) and y ~ T / (R_p k), so the early-engagement zone shrinks like sqrt(T). Measured
    # relative RMS difference of a_y (extended - geometric) / geometric: 1.14 at 20 N m (the
    # 0.29 mm zone is as long as the contact runs in one period of the 13 kHz mesh mode),
    # 0.95 at 2 N m, 0.17 at 0.2 N m: slope 0.41 in log-log. Below ~0.2 N m the zone is one
    # grid cell (29.5 um) and both models are limited by the table's one-cell ramps (0.20 at
    # 0.02 N m), so the check stops there.
    diffs = []
    torques = (20.0, 2.0, 0.2)
    for torque in torques:
        ext, geo = _run_pair(dataclasses.replace(extended_system, pinion_torque=torque), tvms,
                             0.05)
        d = ext.signal(location="pinion") - geo.signal(location="pinion")
        diffs.append(math.sqrt(np.mean(d**2) / np.mean(geo.signal(location="pinion") ** 2)))
    slope = np.polyfit(np.log(torques), np.log(diffs), 1)[0]
    assert diffs[0] > diffs[1] > diffs[2]
    assert diffs[2] == pytest.approx(0.17, abs=0.03)
    assert slope == pytest.approx(0.41, abs=0.05)


def test_missing_tooth_re_engages_with_a_few_static_deflections_of_overlap(system,
                                                                            extended_system):
    pair = system.pair
    record = geardyn.mesh_stiffness(pair, faults=(MissingTooth(),))
    a_pos, e_pos, r_bp = (pair.contact_start_position, pair.contact_end_position,
                          pair.pinion.base_radius)
    static = system.pinion_torque / (r_bp * float(
        pair_stiffness_at(pair, pair.pitch_point_position)))  # 3.54 um, one pair
    out = {}
    for name, chosen in (("geometric", system), ("extended", extended_system)):
        r = simulate(chosen, 1 / 30, stiffness=record, fs=409600.0, anti_alias=False)
        s = a_pos + r_bp * (np.mod(r.pinion_angle, 2 * math.pi) - 2 * math.pi / 23)  # tooth 1
        if name == "geometric":
            e = np.where((s >= a_pos) & (s <= e_pos), 0.0, np.nan)
        else:
            e = np.where(s < 0.5 * (a_pos + e_pos), no_load_gap(pair, s), np.nan)
        out[name] = (np.nanmax(r.transmission_error - e), np.abs(r.signal(location="pinion")).max())
    # geometric: the pinion runs ~0.9 mm ahead in the free flight (docs/dynamics.md); measured
    # 920 um. Extended: the next pair's gear tip corner is met 0.6 mm before A, measured
    # overlap 8.7 um = 2.4 static deflections; peak |a| 7.5e5 -> 4.0e3 m/s^2 (x 187)
    assert out["geometric"][0] > 200 * static
    assert out["extended"][0] < 4 * static
    assert out["geometric"][1] / out["extended"][1] > 100


def test_healthy_high_mesh_harmonics_fall(system, extended_system, tvms):
    # 0.2 s records: 5 Hz bins, 20 f_m = 13.8 kHz (the mesh mode, 13.1 kHz at k_mean) on bin
    # 2760. Measured 360.5 -> 99.3 m/s^2 (1 s, docs/dynamics.md); the corner contact rounds
    # the single/double-contact steps that excite it
    ext, geo = _run_pair(extended_system, tvms, 0.2)
    f_m = system.mesh_frequency_hz

    def line(signal, order):
        spec = 2 * np.abs(np.fft.rfft(signal)) / signal.size
        return spec[round(order * f_m * 0.2)]

    assert line(geo.signal(location="pinion"), 20) == pytest.approx(360.5, rel=0.02)
    assert line(ext.signal(location="pinion"), 20) == pytest.approx(99.3, rel=0.05)
    # the low harmonics, set by the static transmission error, barely move (measured 2 f_m
    # 8.2 -> 7.1 m/s^2)
    ratio = line(ext.signal(location="pinion"), 2) / line(geo.signal(location="pinion"), 2)
    assert ratio == pytest.approx(0.87, abs=0.08)


def _reference_rhs_extended(system, record, revolutions=1):
    """The seed's equations with per-pair corner contact, written independently: pairs from
    the roll-angle relation, K_i from the record's nodes (PCHIP in s, clamped to the ends),
    e_i from a dense cubic spline of no_load_gap (not the kernel's table)."""
    pair = system.pair
    a_pos, r_bp, z_p = pair.contact_start_position, pair.pinion.base_radius, pair.pinion.teeth
    step = r_bp * (record.angle[1] - record.angle[0])
    nodes = np.rint((record.pair_position - a_pos) / step)
    values = {}
    for k_i, node in zip(record.pair_stiffness.ravel(), nodes.ravel(), strict=True):
        if np.isfinite(node):
            values[int(node)] = k_i
    last = max(values)
    s_nodes = a_pos + step * np.arange(last + 1)
    k_curve = scipy.interpolate.PchipInterpolator(s_nodes, [values[j] for j in range(last + 1)])
    before, after = extension_limits(pair, DEFAULT_GAP_LIMIT)
    lo = a_pos - math.floor((a_pos - before) / step) * step
    hi = s_nodes[-1] + math.floor((after - s_nodes[-1]) / step) * step
    dense = np.linspace(lo, hi, 40001)
    e_curve = scipy.interpolate.CubicSpline(dense, no_load_gap(pair, dense))
    r_p, r_g = system.pinion_base_radius, system.gear_base_radius
    mass = np.array([system.pinion_mass, system.pinion_mass, system.pinion_inertia,
                     system.gear_mass, system.gear_mass, system.gear_inertia])
    (kpx, kpy), (kgx, kgy) = system.bearing_stiffness
    (cpx, cpy), (cgx, cgy) = system.bearing_damping
    k_b = np.array([kpx, kpy, 0, kgx, kgy, 0])
    c_b = np.array([cpx, cpy, 0, cgx, cgy, 0])
    c_m = system.mesh_damping(record.total.mean())
    mu, length = system.friction_coefficient, pair.line_of_action_length
    pitch = pair.pitch_point_position
    phi_r = np.array([0, 0, 1 / r_p, 0, 0, 1 / r_g])

    def f(t, state):
        q, v = state[:6], state[6:]
        angle = system.omega_pinion * t
        y = q[1] - q[4] + r_p * q[2] - r_g * q[5]
        dy = v[1] - v[4] + r_p * v[2] - r_g * v[5]
        loads = []
        base = math.floor(angle / (2 * math.pi / z_p))
        for k in range(base - 3, base + 3):
            s = a_pos + r_bp * (angle - 2 * math.pi * k / z_p)
            if lo <= s <= hi:
                k_i = float(k_curve(min(max(s, a_pos), s_nodes[-1])))
                gap = 0.0 if a_pos <= s <= s_nodes[-1] else float(e_curve(s))
                if y > gap:
                    loads.append((s, k_i * (y - gap)))
        elastic = sum(f_i for _, f_i in loads)
        force = max(elastic + c_m * dy, 0.0) if elastic > 0 else 0.0
        ff = fp = fg = 0.0
        for s, f_i in loads:
            lam = math.copysign(1.0, s - pitch) * force / elastic
            ff += mu * lam * f_i
            fp += mu * lam * f_i * s
            fg += mu * lam * f_i * (length - s)
        load = np.array([ff, -force, system.pinion_torque - force * r_p - fp,
                         -ff, force, -system.gear_torque + force * r_g + fg])
        load = load - k_b * q - c_b * v
        acc = load / mass
        acc -= phi_r * (phi_r @ load) / (phi_r @ (mass * phi_r))
        return np.concatenate([v, acc])

    return f


@pytest.mark.parametrize("integrator", ["events", "rk4"])
def test_rk4_agrees_with_solve_ivp_on_independent_extended_equations(extended_system, tables,
                                                                      integrator):
    # rectangular wave of constant pairs (K = 2e8 N/m, 200 points per mesh), so that the
    # reference needs no stiffness interpolation; the corner gaps come from the geometry.
    record = tables.rectangular_wave(extended_system.pair, points_per_mesh=200)
    fs = 102400.0
    n = 410  # 4 ms: 2.8 mesh periods, each pair engaging before A and leaving after E
    q0 = static_deflection(extended_system, record)
    state0 = np.vstack([q0, np.zeros(6)])
    r = simulate(extended_system, n / fs, stiffness=record, fs=fs, settle=0.0,
                 anti_alias=False, initial_state=state0, integrator=integrator)
    rhs = _reference_rhs_extended(extended_system, record)
    sol = scipy.integrate.solve_ivp(rhs, (0.0, r.time[-1]), state0.ravel(), method="DOP853",
                                    t_eval=r.time, rtol=1e-10, atol=1e-14)
    assert sol.success
    acc = np.array([rhs(t, y)[6:] for t, y in zip(sol.t, sol.y.T, strict=True)]).T
    # the right-hand sides at the reference's states: the kernel's cubic interpolation of e on
    # the 29.5 um grid against the exact gap, measured 4e-5 RMS (6e-4 max) of the scales
    plan = _plan(extended_system, n / fs, (), fs, 0.0, record, None, False, state0)
    a = np.empty(6)
    scale = np.array([2e2, 4e3, 4e3 / extended_system.pinion_base_radius])
    mismatch = []
    for t, y in zip(sol.t, sol.y.T, strict=True):
        K.rhs(t, y[:6], y[6:], plan.params, plan.table, plan.table.shape[0], a)
        mismatch.append(np.abs(a - rhs(t, y)[6:])[:3] / scale)
    assert np.sqrt(np.mean(np.square(mismatch))) < 2e-4
    for dof in (0, 1, 2, 4):
        error = np.sqrt(np.mean((r.acceleration[dof] - acc[dof]) ** 2))
        # rk4: measured 7.7e-3 (x, friction), 3.6e-3 (y), 4.0e-3 (theta_p), 3.6e-3 (y_g): RK4
        # over the friction reversals (first order) and the kinks of max(0, y - e) at every
        # engagement, and the interpolated e above (a floor: dt/4 gives 4.4e-3 / 2.1e-3).
        # events (the reversals as step boundaries): 1.0e-4 (x), 2.2e-3, 2.5e-3, 2.2e-3
        tolerance = 1e-3 if integrator == "events" and dof == 0 else 1e-2
        assert error / np.sqrt(np.mean(acc[dof] ** 2)) < tolerance, dof


def test_undamped_extended_run_conserves_energy_through_corner_contact(extended_system, tvms):
    # at 1e-6 rpm the mesh is frozen over the run (the contact positions move 1e-13 m), so the
    # system is conservative: pairs at s = A (e = 0), A + p_b and A + 2 p_b (after E, corner
    # gap 64 um) at angle 0. A kick of y' = 6 m/s makes y swing beyond that gap and below 0
    # (separation; no back flanks): every contact change of the model happens in the run
    free = dataclasses.replace(extended_system, bearing_damping=0.0, mesh_damping_ratio=0.0,
                               friction_coefficient=0.0, pinion_speed_rpm=1e-6, backlash=0.0)
    q0 = static_deflection(free, tvms)
    v0 = np.array([0.0, 0.0, 6.0 / free.pinion_base_radius, 0.0, 0.0, 0.0])
    drift = []
    for dt in (0.5e-6, 0.25e-6):
        r = simulate(free, 0.005, stiffness=tvms, settle=0.0, anti_alias=False, fs=409600.0,
                     initial_state=np.vstack([q0, v0]), time_step=dt)
        drift.append(_energy_drift(free, tvms, r))
    # RK4's energy error at this violent kick (y' = 6 m/s, 2.6 um per step): measured 2.5e-4
    # and 1.5e-5 of the kinetic energy, ratio 16.8 -- fourth order: the kinks of
    # max(0, y - e) at each engagement and separation do not spoil the convergence
    assert drift[0] < 5e-4
    assert drift[0] / drift[1] == pytest.approx(16.0, rel=0.3)


def _energy_drift(free, tvms, r):
    pair = free.pair
    y = r.transmission_error
    a_pos, r_bp = pair.contact_start_position, pair.pinion.base_radius
    positions = a_pos + np.array([0.0, 1.0, 2.0]) * r_bp * 2 * math.pi / 23
    gaps = np.array([0.0, 0.0, float(no_load_gap(pair, positions[2]))])
    step = r_bp * (tvms.angle[1] - tvms.angle[0])
    last = a_pos + math.floor((pair.contact_end_position - a_pos) / step * (1 + 1e-12)) * step
    stiff = pair_stiffness_at(pair, np.minimum(positions, last))  # end value after E
    assert 60e-6 < gaps[2] < 68e-6 and y.max() > gaps[2] and y.min() < 0
    mass = np.array([free.pinion_mass, free.pinion_mass, free.pinion_inertia,
                     free.gear_mass, free.gear_mass, free.gear_inertia])
    q, v = r.displacement, r.velocity
    kinetic = 0.5 * (mass[:, None] * v**2).sum(axis=0)
    elastic = 0.5 * 1e8 * (q[0] ** 2 + q[1] ** 2 + q[3] ** 2 + q[4] ** 2)
    compression = np.maximum(y[None, :] - gaps[:, None], 0.0)
    elastic += 0.5 * (stiff[:, None] * compression**2).sum(axis=0)
    energy = kinetic + elastic - free.pinion_torque * q[2] + free.gear_torque * q[5]
    return float(np.max(np.abs(energy - energy[0])) / kinetic.max())


def test_batch_mixes_contact_models_and_equals_single_runs(system, extended_system, tvms):
    # the packed extended table and the geometric one share a padded batch array; each run
    # picks its loop from its own parameters
    runs = geardyn.simulate_batch([system, extended_system], 0.005, stiffness=tvms)
    for r, chosen in zip(runs, (system, extended_system), strict=True):
        single = simulate(chosen, 0.005, stiffness=tvms)
        assert np.array_equal(r.acceleration, single.acceleration)
    assert not np.allclose(runs[0].acceleration, runs[1].acceleration)
