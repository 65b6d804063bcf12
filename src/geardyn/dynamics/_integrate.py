"""The integrators of the dynamics kernels (``_kernels``), all numba (the DAQ filter kernel
``fir_decimate`` is in ``_filters``, re-exported here).

``integrate`` (classical RK4) and ``integrate_events`` (RK4 with the friction reversals as step
boundaries) share one step (``rk4_step``) and one store (``_store``); the array rules are those
of ``_kernels``. Everything is compiled with ``cache=True``; tests run them through ``.py_func``
too (swapping the dispatchers of both modules).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from geardyn.dynamics._filters import fir_decimate  # re-exported: the DAQ filter moved there
from geardyn.dynamics._kernels import (
    CONTACT_LOST,
    MAX_PAIRS,
    MODE_GEOMETRIC,
    P_EXT_H,
    P_EXT_OFFSET,
    P_EXT_POINTS,
    P_EXT_S0,
    P_MODE,
    P_N_ANGLE,
    P_PERIOD,
    P_PITCH,
    P_R_G,
    P_R_P,
    RUNAWAY,
    accel_any,
    accel_split,
    friction_weights,
    mesh_force,
    mesh_pairs,
    most_pairs,
    node_table,
    shaft_angle,
)

__all__ = ["fir_decimate", "integrate", "integrate_batch", "integrate_events", "rk4_step"]


@njit(cache=True)
def _runaway(x, w, a):
    """True unless |x| < 1 (m or rad), |w| < 1e12, |a| < 1e18; NaN fails every comparison."""
    return not (abs(x) < RUNAWAY and abs(w) < 1e12 and abs(a) < 1e18)


@njit(cache=True, inline="always")
def rk4_step(t, dt, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, a0, a1, a2, a3, a4, a5,
             slide, params, table, n_table, speed):
    """One classical RK4 step of length ``dt`` from t, given the stage-1 accelerations a.

    Returns the state at t + dt and whether contact was lost at one of stages 2-4. ``slide``
    [m per rad] > 0 takes every stage's sliding directions at the step's middle (``accel_extended``
    slide_shift = slide (angle_mid - angle)); 0 at each stage's own angle.

    x, w = displacements and velocities at t; k, m, n = the velocities of stages 2-4; b, c, d =
    the accelerations of stages 2-4 (the state stays in registers: scalars, not arrays).
    """
    h = 0.5 * dt
    sixth = dt / 6.0
    angle_half = shaft_angle(t + h, params, speed)
    angle_end = shaft_angle(t + dt, params, speed)
    # stage 2 at t + dt/2 from the stage-1 slopes (w, a)
    k0, k1, k2, k3, k4, k5 = (w0 + h * a0, w1 + h * a1, w2 + h * a2,
                              w3 + h * a3, w4 + h * a4, w5 + h * a5)
    b0, b1, b2, b3, b4, b5, force, state = accel_any(
        angle_half, x0 + h * w0, x1 + h * w1, x2 + h * w2, x3 + h * w3, x4 + h * w4,
        x5 + h * w5, k0, k1, k2, k3, k4, k5, params, table, n_table, 0.0)
    lost = state == CONTACT_LOST
    # stage 3 at t + dt/2 from the stage-2 slopes (k, b)
    m0, m1, m2, m3, m4, m5 = (w0 + h * b0, w1 + h * b1, w2 + h * b2,
                              w3 + h * b3, w4 + h * b4, w5 + h * b5)
    c0, c1, c2, c3, c4, c5, force, state = accel_any(
        angle_half, x0 + h * k0, x1 + h * k1, x2 + h * k2, x3 + h * k3, x4 + h * k4,
        x5 + h * k5, m0, m1, m2, m3, m4, m5, params, table, n_table, 0.0)
    lost = lost or state == CONTACT_LOST
    # stage 4 at t + dt from the stage-3 slopes (m, c)
    n0, n1, n2, n3, n4, n5 = (w0 + dt * c0, w1 + dt * c1, w2 + dt * c2,
                              w3 + dt * c3, w4 + dt * c4, w5 + dt * c5)
    d0, d1, d2, d3, d4, d5, force, state = accel_any(
        angle_end, x0 + dt * m0, x1 + dt * m1, x2 + dt * m2, x3 + dt * m3, x4 + dt * m4,
        x5 + dt * m5, n0, n1, n2, n3, n4, n5, params, table, n_table,
        slide * (angle_half - angle_end))
    lost = lost or state == CONTACT_LOST
    return (x0 + sixth * (w0 + 2.0 * (k0 + m0) + n0), x1 + sixth * (w1 + 2.0 * (k1 + m1) + n1),
            x2 + sixth * (w2 + 2.0 * (k2 + m2) + n2), x3 + sixth * (w3 + 2.0 * (k3 + m3) + n3),
            x4 + sixth * (w4 + 2.0 * (k4 + m4) + n4), x5 + sixth * (w5 + 2.0 * (k5 + m5) + n5),
            w0 + sixth * (a0 + 2.0 * (b0 + c0) + d0), w1 + sixth * (a1 + 2.0 * (b1 + c1) + d1),
            w2 + sixth * (a2 + 2.0 * (b2 + c2) + d2), w3 + sixth * (a3 + 2.0 * (b3 + c3) + d3),
            w4 + sixth * (a4 + 2.0 * (b4 + c4) + d4), w5 + sixth * (a5 + 2.0 * (b5 + c5) + d5),
            lost)


@njit(cache=True, inline="always")
def _store(s, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, a0, a1, a2, a3, a4, a5, force,
           lost, out_q, out_v, out_a, out_force, out_loss, status):
    """Write stored sample ``s``; False (and the status set) when a DOF ran away."""
    state_now = ((x0, w0, a0), (x1, w1, a1), (x2, w2, a2),
                 (x3, w3, a3), (x4, w4, a4), (x5, w5, a5))
    for d in range(6):
        x, w, a = state_now[d]
        out_q[d, s] = x
        out_v[d, s] = w
        out_a[d, s] = a
        if _runaway(x, w, a):
            status[0] = 1
            status[1] = s
            status[2] = d
            return False
    out_force[s] = force
    out_loss[s] = lost
    return True


@njit(cache=True, nogil=True)
def integrate(q0, v0, t0, dt, n_sub, n_store, params, table, n_table, speed,
              out_q, out_v, out_a, out_force, out_loss):
    """Classical RK4 with a fixed step ``dt`` [s], storing every ``n_sub`` steps.

    Stores ``n_store`` samples, the first at ``t0`` [s]: displacement, velocity and acceleration
    (6, n_store), the mesh force (n_store,) and a contact-loss flag (n_store,) that is set when
    no mesh force was transmitted at any right-hand-side evaluation since the previous sample.
    The pinion angle of every evaluation comes from ``shaft_angle`` (``speed``: empty at
    constant speed). Returns the status vector (code, sample, dof). ``accel_any`` (both
    contact models) is inlined into each stage.
    """
    x0, x1, x2, x3, x4, x5 = q0[0], q0[1], q0[2], q0[3], q0[4], q0[5]
    w0, w1, w2, w3, w4, w5 = v0[0], v0[1], v0[2], v0[3], v0[4], v0[5]
    status = np.zeros(3, dtype=np.int64)
    lost = False
    n_steps = (n_store - 1) * n_sub
    for step in range(n_steps + 1):
        t = t0 + step * dt  # from the step count: no round-off drift over long runs
        a0, a1, a2, a3, a4, a5, force, state = accel_any(
            shaft_angle(t, params, speed), x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5,
            params, table, n_table, 0.0)
        lost = lost or state == CONTACT_LOST
        if step % n_sub == 0:
            if not _store(step // n_sub, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5,
                          a0, a1, a2, a3, a4, a5, force, lost, out_q, out_v, out_a, out_force,
                          out_loss, status):
                return status
            lost = False
            if step == n_steps:
                break
        x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, lost_step = rk4_step(
            t, dt, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, a0, a1, a2, a3, a4, a5,
            0.0, params, table, n_table, speed)
        lost = lost or lost_step
    return status


@njit(cache=True, inline="always")
def _stages(h, y, dy, ddy1, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5,
            a0, a1, a2, a3, a4, a5, mesh_half, w_half, mesh_end, w_end, params):
    """Stages 2-4 of one RK4 step of length 2 h (``rk4_step``'s arithmetic on the split
    right-hand side): the mesh compression of stage s + 1 is y + c h y'_s and its rate
    y' + c h y''_s, scalars carried from stage to stage (the stage state projected on the line
    of action, without forming it). Returns the state at the step's end and whether contact
    was lost at one of the stages."""
    dt = h + h
    sixth = dt / 6.0
    # stage 2 at the step's middle, from the stage-1 slopes (w, a)
    k0, k1, k3, k4 = w0 + h * a0, w1 + h * a1, w3 + h * a3, w4 + h * a4
    k2, k5 = w2 + h * a2, w5 + h * a5
    y_s = y + h * dy
    dy_s = dy + h * ddy1
    force, f_a, f_p, f_g, state = mesh_force(y_s, dy_s, mesh_half, w_half, params)
    lost = state == CONTACT_LOST
    b0, b1, b2, b3, b4, b5, ddy2 = accel_split(
        force, f_a, f_p, f_g, x0 + h * w0, x1 + h * w1, x3 + h * w3, x4 + h * w4,
        k0, k1, k3, k4, params)
    # stage 3 at the middle, from the stage-2 slopes (k, b)
    m0, m1, m3, m4 = w0 + h * b0, w1 + h * b1, w3 + h * b3, w4 + h * b4
    m2, m5 = w2 + h * b2, w5 + h * b5
    y_s = y + h * dy_s
    dy_s = dy + h * ddy2
    force, f_a, f_p, f_g, state = mesh_force(y_s, dy_s, mesh_half, w_half, params)
    lost = lost or state == CONTACT_LOST
    c0, c1, c2, c3, c4, c5, ddy3 = accel_split(
        force, f_a, f_p, f_g, x0 + h * k0, x1 + h * k1, x3 + h * k3, x4 + h * k4,
        m0, m1, m3, m4, params)
    # stage 4 at the end, from the stage-3 slopes (m, c)
    n0, n1, n3, n4 = w0 + dt * c0, w1 + dt * c1, w3 + dt * c3, w4 + dt * c4
    n2, n5 = w2 + dt * c2, w5 + dt * c5
    y_s = y + dt * dy_s
    dy_s = dy + dt * ddy3
    force, f_a, f_p, f_g, state = mesh_force(y_s, dy_s, mesh_end, w_end, params)
    lost = lost or state == CONTACT_LOST
    d0, d1, d2, d3, d4, d5, _ = accel_split(
        force, f_a, f_p, f_g, x0 + dt * m0, x1 + dt * m1, x3 + dt * m3, x4 + dt * m4,
        n0, n1, n3, n4, params)
    return (x0 + sixth * (w0 + 2.0 * (k0 + m0) + n0), x1 + sixth * (w1 + 2.0 * (k1 + m1) + n1),
            x2 + sixth * (w2 + 2.0 * (k2 + m2) + n2), x3 + sixth * (w3 + 2.0 * (k3 + m3) + n3),
            x4 + sixth * (w4 + 2.0 * (k4 + m4) + n4), x5 + sixth * (w5 + 2.0 * (k5 + m5) + n5),
            w0 + sixth * (a0 + 2.0 * (b0 + c0) + d0), w1 + sixth * (a1 + 2.0 * (b1 + c1) + d1),
            w2 + sixth * (a2 + 2.0 * (b2 + c2) + d2), w3 + sixth * (a3 + 2.0 * (b3 + c3) + d3),
            w4 + sixth * (a4 + 2.0 * (b4 + c4) + d4), w5 + sixth * (a5 + 2.0 * (b5 + c5) + d5),
            lost)


@njit(cache=True)
def _event_grid(params):
    """What the event integrators know of the friction reversals' grid: (extended model?,
    angle nodes per radian, contact position per pinion angle [m/rad], nodes per mesh period,
    angle node of pair 0 at the pitch point -- pair k's is + k points)."""
    if params[P_MODE] == MODE_GEOMETRIC:
        return False, 0.0, 0.0, 1.0, 0.0
    nodes_per_angle = params[P_N_ANGLE] / params[P_PERIOD]
    u_pitch = (params[P_PITCH] - params[P_EXT_S0]) / params[P_EXT_H] - params[P_EXT_OFFSET]
    return True, nodes_per_angle, params[P_EXT_H] * nodes_per_angle, params[P_EXT_POINTS], u_pitch


@njit(cache=True, nogil=True)
def _integrate_events_generic(q0, v0, t0, dt, n_sub, n_store, params, table, n_table, speed,
                     out_q, out_v, out_a, out_force, out_loss):
    """``integrate_events`` on the whole right-hand side per stage (``rk4_step``, ``accel_any``):
    the path for records with more than ``MAX_PAIRS`` pairs at one angle node.
    """
    x0, x1, x2, x3, x4, x5 = q0[0], q0[1], q0[2], q0[3], q0[4], q0[5]
    w0, w1, w2, w3, w4, w5 = v0[0], v0[1], v0[2], v0[3], v0[4], v0[5]
    status = np.zeros(3, dtype=np.int64)
    lost = False
    n_steps = (n_store - 1) * n_sub
    events, nodes_per_angle, slide, points, u_pitch = _event_grid(params)
    # one sub-step per pass (one right-hand side inlined for stage 1, as in ``integrate``):
    # a grid step, or its part before / after a crossing
    inv_points = 1.0 / points
    step = 0
    t = t0
    on_grid = True
    angle = shaft_angle(t, params, speed)
    while True:
        t_grid = t0 + (step + 1) * dt  # the end of the current grid step
        angle_grid = shaft_angle(t_grid, params, speed)  # the next grid step's start angle
        t_end = t_grid
        if events and on_grid:  # at most one crossing per step (they are a mesh period apart)
            u = angle * nodes_per_angle
            u_end = angle_grid * nodes_per_angle
            u_cross = u_pitch + (math.floor((u - u_pitch) * inv_points) + 1.0) * points
            if u_cross < u_end:
                t_end = t + (t_grid - t) * (u_cross - u) / (u_end - u)
        sub = dt if on_grid and t_end == t_grid else t_end - t  # dt: bit for bit ``integrate``
        a0, a1, a2, a3, a4, a5, force, state = accel_any(
            angle, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, params, table, n_table,
            slide * (shaft_angle(t + 0.5 * sub, params, speed) - angle))
        lost = lost or state == CONTACT_LOST
        if on_grid and step % n_sub == 0:
            if not _store(step // n_sub, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5,
                          a0, a1, a2, a3, a4, a5, force, lost, out_q, out_v, out_a, out_force,
                          out_loss, status):
                return status
            lost = False
            if step == n_steps:
                break
        x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, lost_step = rk4_step(
            t, sub, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, a0, a1, a2, a3, a4, a5,
            slide, params, table, n_table, speed)
        lost = lost or lost_step
        if t_end == t_grid:
            step += 1
            t = t0 + step * dt  # from the step count: no round-off drift over long runs
            angle = angle_grid  # shaft_angle(t): the same expression
            on_grid = True
        else:
            t = t_end
            angle = shaft_angle(t, params, speed)
            on_grid = False
    return status


# Fused multiply-adds only (no reassociation, no finite-math assumptions): ~18 % faster, the
# error against a step/16 reference unchanged to 12 digits (2.6352e-3, docs/dynamics.md)
@njit(cache=True, nogil=True, fastmath={"contract"})
def integrate_events(q0, v0, t0, dt, n_sub, n_store, params, table, n_table, speed,
                     out_q, out_v, out_a, out_force, out_loss):
    """``integrate`` with the friction reversals as step boundaries (same arguments).

    In the extended contact model each pair's friction force flips sign where it passes the
    pitch point, a jump of the right-hand side: a step across it is first order (RK4's error
    at the default step halves with the step instead of falling 16-fold). The crossings are
    kinematic, at the pinion angles where pair k's contact point is the pitch point, once per
    mesh period; a step that contains one is split there (the time from the angles at the
    step's ends, linear in between: exact at constant speed) and each part takes its sliding
    directions at its middle, so both sub-steps integrate a smooth right-hand side. The
    geometric model has no jump (its friction factors are a C1 table): plain RK4.

    The right-hand side is evaluated split (``_kernels.mesh_pairs`` once per distinct angle:
    the middle of a step serves stages 2 and 3, its end stage 4 and the next step's stage 1;
    ``_kernels.mesh_force`` and ``accel_split`` per stage; ``_stages``): the same RK4 as
    ``integrate`` in exact arithmetic, about 3x shorter chains of dependent operations.
    """
    x0, x1, x2, x3, x4, x5 = q0[0], q0[1], q0[2], q0[3], q0[4], q0[5]
    w0, w1, w2, w3, w4, w5 = v0[0], v0[1], v0[2], v0[3], v0[4], v0[5]
    status = np.zeros(3, dtype=np.int64)
    lost = False
    n_steps = (n_store - 1) * n_sub
    events, nodes_per_angle, slide, points, u_pitch = _event_grid(params)
    if most_pairs(params, table) > MAX_PAIRS:
        return _integrate_events_generic(q0, v0, t0, dt, n_sub, n_store, params, table, n_table,
                                         speed, out_q, out_v, out_a, out_force, out_loss)
    nodes = node_table(params, table)
    r_p = params[P_R_P]
    r_g = params[P_R_G]
    # one sub-step per pass: a grid step, or its part before / after a crossing
    inv_points = 1.0 / points
    step = 0
    t = t0
    on_grid = True
    angle = shaft_angle(t, params, speed)
    mesh_now = mesh_pairs(angle, params, table, n_table, nodes)
    while True:
        t_grid = t0 + (step + 1) * dt  # the end of the current grid step
        angle_grid = shaft_angle(t_grid, params, speed)  # the next grid step's start angle
        t_end = t_grid
        angle_end = angle_grid
        if events and on_grid:  # at most one crossing per step (they are a mesh period apart)
            u = angle * nodes_per_angle
            u_end = angle_grid * nodes_per_angle
            u_cross = u_pitch + (math.floor((u - u_pitch) * inv_points) + 1.0) * points
            if u_cross < u_end:
                t_end = t + (t_grid - t) * (u_cross - u) / (u_end - u)
                angle_end = shaft_angle(t_end, params, speed)
        sub = dt if on_grid and t_end == t_grid else t_end - t
        h = 0.5 * sub
        angle_half = shaft_angle(t + h, params, speed)
        # stage 1, its sliding directions at the sub-step's middle
        y = x1 - x4 + r_p * x2 - r_g * x5
        dy = w1 - w4 + r_p * w2 - r_g * w5
        force, f_a, f_p, f_g, state = mesh_force(
            y, dy, mesh_now, friction_weights(mesh_now, slide * (angle_half - angle), params),
            params)
        a0, a1, a2, a3, a4, a5, ddy = accel_split(force, f_a, f_p, f_g, x0, x1, x3, x4,
                                                  w0, w1, w3, w4, params)
        lost = lost or state == CONTACT_LOST
        if on_grid and step % n_sub == 0:
            if not _store(step // n_sub, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5,
                          a0, a1, a2, a3, a4, a5, force, lost, out_q, out_v, out_a, out_force,
                          out_loss, status):
                return status
            lost = False
            if step == n_steps:
                break
        mesh_half = mesh_pairs(angle_half, params, table, n_table, nodes)
        mesh_end = mesh_pairs(angle_end, params, table, n_table, nodes)
        x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, lost_step = _stages(
            h, y, dy, ddy, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5,
            a0, a1, a2, a3, a4, a5, mesh_half, friction_weights(mesh_half, 0.0, params),
            mesh_end, friction_weights(mesh_end, slide * (angle_half - angle_end), params),
            params)
        lost = lost or lost_step
        mesh_now = mesh_end  # the end's mesh is the next stage 1's (same angle)
        if t_end == t_grid:
            step += 1
            t = t0 + step * dt  # from the step count: no round-off drift over long runs
            on_grid = True
        else:
            t = t_end
            on_grid = False
        angle = angle_end
    return status


@njit(cache=True, parallel=True)
def integrate_batch(q0, v0, t0, dt, n_sub, n_store, params, tables, n_table, speed, events,
                    out_q, out_v, out_a, out_force, out_loss):
    """``integrate`` over many parameter sets in parallel threads (first axis = run).

    ``t0``, ``dt``, ``n_sub``, ``n_store`` and ``n_table`` are per run (outputs are sized for
    the largest ``n_store``); ``speed`` (constant speed only: empty) is shared; ``events``
    chooses ``integrate_events`` over ``integrate``. Returns the (n_runs, 3) status array.
    """
    n_runs = q0.shape[0]
    status = np.zeros((n_runs, 3), dtype=np.int64)
    for run in prange(n_runs):
        if events:
            status[run] = integrate_events(
                q0[run], v0[run], t0[run], dt[run], n_sub[run], n_store[run], params[run],
                tables[run], n_table[run], speed, out_q[run], out_v[run], out_a[run],
                out_force[run], out_loss[run])
            continue
        status[run] = integrate(q0[run], v0[run], t0[run], dt[run], n_sub[run], n_store[run],
                                params[run], tables[run], n_table[run], speed, out_q[run],
                                out_v[run], out_a[run], out_force[run], out_loss[run])
    return status
