"""Every numba kernel of the dynamics stage: the 6-DOF right-hand side and the RK4 integrators.

Array rules (one place where "no Python objects" holds):

- ``params`` is a float64 vector laid out by the ``P_*`` indices below (built by
  ``geardyn.dynamics.simulate._pack_params``); SI units.
- ``table`` is a float64 (n_table, 8) periodic mesh table over the nominal pinion angle (the
  transpose of ``geardyn.dynamics.simulate.mesh_table``: one angle's 8 values share a cache
  line). Columns ``TAB_*``: total stiffness [N/m] and the three friction factors [-, m, m], then
  their slopes per table step (``TAB_SLOPE + column``, from ``monotone_slopes``) for the C1 cubic
  Hermite interpolation. Only the first ``n_table`` rows are read, so tables of different
  lengths can share one padded batch array.
- Extended contact (``params[P_MODE] = MODE_EXTENDED``): the same geometric rows first, then
  one row per pair and the per-pair curves (``accel_extended``, built by
  ``geardyn.dynamics.pair_table``); their offsets and sizes live in ``params`` (``P_EXT_*``),
  so the packed table pads into a batch array like a geometric one.
- State: ``q`` = (x_p, y_p, theta_p, x_g, y_g, theta_g) [m, m, rad, m, m, rad], ``v`` = dq/dt.
- ``speed`` is the shaft-angle profile (``shaft_angle``): empty (0, 2) at constant speed, else
  (n, 2) nodes (angle, d angle / dt times the node spacing) on a uniform time grid.
- The right-hand sides take the pinion angle, not the time: the integrator reads it from
  ``shaft_angle`` at each stage's time, so both contact models share one RK4 loop.
- Outputs are preallocated by the caller; a kernel returns a status vector
  ``(code, sample, dof)``: code 0 = success, 1 = a non-finite or runaway state at that output
  sample in that DOF.

Everything is compiled with ``cache=True`` so that a new process (a dataset worker) loads the
machine code instead of compiling it again. The kernels are plain functions: tests run them both
compiled and through ``.py_func``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

# parameter vector layout
P_M_P, P_M_G, P_I_P, P_I_G = 0, 1, 2, 3
P_K_PX, P_K_PY, P_K_GX, P_K_GY = 4, 5, 6, 7
P_C_PX, P_C_PY, P_C_GX, P_C_GY = 8, 9, 10, 11
P_R_P, P_R_G, P_C_MESH, P_MU = 12, 13, 14, 15
P_T_P, P_T_G, P_BACKLASH, P_OMEGA, P_PERIOD = 16, 17, 18, 19, 20
# derived by ``derive_params`` (reciprocals and rigid-mode weights, to keep divisions out of rhs)
P_INV_M_P, P_INV_M_G, P_INV_I_P, P_INV_I_G = 21, 22, 23, 24
P_RIGID_P, P_RIGID_G, P_INV_R_P, P_INV_R_G = 25, 26, 27, 28
# contact model: 0 = geometric (the total-stiffness table), 1 = extended (per-pair curves)
P_MODE = 29
# extended contact (``simulate.pair_table``): rows of the packed table, pair kinematics
P_EXT_MAP, P_EXT_N_PAIRS, P_EXT_POINTS, P_EXT_N_LOC = 30, 31, 32, 33
P_EXT_S0, P_EXT_H, P_EXT_OFFSET, P_LOA, P_PITCH = 34, 35, 36, 37, 38
P_N_ANGLE, P_N_GEOM = 39, 40
P_EXT_LOOKUP, P_EXT_LOOKUP_ROWS = 41, 42
# speed profile (``shaft_angle``): time of its first node [s], nodes per second [1/s]
P_SPEED_T0, P_SPEED_RATE = 43, 44
N_PARAMS = 45
MODE_GEOMETRIC, MODE_EXTENDED = 0.0, 1.0

# mesh table rows
TAB_K, TAB_A, TAB_BP, TAB_BG = 0, 1, 2, 3
TAB_SLOPE = 4  # row offset of the slopes

# contact states returned by the right-hand side
CONTACT_DRIVE, CONTACT_LOST, CONTACT_BACK = 0, 1, 2

# a state beyond 1 m or 1 rad of vibratory motion has diverged, whatever the gears
RUNAWAY = 1.0


@njit(cache=True, inline="always")
def table_position(n_table, period, angle):
    """Column ``i`` and fraction ``frac`` of a pinion ``angle`` [rad] in a periodic table.

    The table's column j sits at angle j period / n_table; ``angle`` lies between columns i
    and i + 1 (wrapping to 0) at the fraction ``frac`` in [0, 1].
    """
    u = angle * (n_table / period)
    u -= math.floor(u / n_table) * n_table
    i = int(u)
    frac = u - i
    if i >= n_table:  # u rounds up to n_table for angles a hair below a whole period
        i = n_table - 1
        frac = 1.0
    return i, frac


@njit(cache=True, inline="always")
def table_value(table, row, i, j, h00, h10, h01, h11):
    """Cubic Hermite value of one table quantity between angles i and j from the basis weights."""
    return (h00 * table[i, row] + h10 * table[i, TAB_SLOPE + row]
            + h01 * table[j, row] + h11 * table[j, TAB_SLOPE + row])


def monotone_slopes(values):
    """Periodic slopes (per column) of a monotone C1 cubic Hermite interpolant (rows, n).

    Fritsch-Butland on a uniform grid: the harmonic mean of the two adjacent secants where they
    have the same sign, zero at a local extremum. The interpolant then never overshoots the
    data -- a zero-stiffness (missing tooth) zone stays exactly zero, a jump does not ring --
    and it is continuous with its first derivative, which keeps RK4 near its fourth order
    across the stiffness steps instead of dropping to second order at every kink of a linear
    interpolation.
    """
    values = np.asarray(values, dtype=float)
    right = np.roll(values, -1, axis=-1) - values
    left = values - np.roll(values, 1, axis=-1)
    same_sign = left * right > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        harmonic = 2.0 * left * right / (left + right)
    return np.where(same_sign, harmonic, 0.0)


def derive_params(params):
    """Fill the derived entries of a parameter vector in place (done once per run, in Python)."""
    i_p, i_g, r_p, r_g = params[P_I_P], params[P_I_G], params[P_R_P], params[P_R_G]
    params[P_INV_M_P] = 1.0 / params[P_M_P]
    params[P_INV_M_G] = 1.0 / params[P_M_G]
    params[P_INV_I_P] = 1.0 / i_p
    params[P_INV_I_G] = 1.0 / i_g
    # rigid rotation (theta_p, theta_g) = (1/R_p, 1/R_g) s: modal inertia I_p/R_p^2 + I_g/R_g^2
    modal = i_p / r_p**2 + i_g / r_g**2
    params[P_RIGID_P] = i_p / r_p / modal
    params[P_RIGID_G] = i_g / r_g / modal
    params[P_INV_R_P] = 1.0 / r_p
    params[P_INV_R_G] = 1.0 / r_g
    return params


@njit(cache=True, inline="always")
def accel(angle, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, params, table, n_table):
    """Accelerations of the 6-DOF pair at pinion ``angle`` [rad] (x: displacements, w: velocities).

    Returns ``(a0, ..., a5, mesh force, contact state)`` as scalars: the integrator keeps the
    whole state in registers (about twice as fast as going through small arrays).

    Notes
    -----
    y = y_p - y_g + R_p theta_p - R_g theta_g is the mesh compression along the line of action
    (theta_g positive in the gear's own direction of rotation). The mesh force is

        F = k(phi) y + c_m y'            for y > 0 (drive flank), never tensile,
        F = k(phi) (y + b) + c_m y'      for y < -b (back flank, only when a backlash b > 0),
        F = 0                            otherwise (teeth separated, or k = 0: no pair),

    with phi the pinion angle (``shaft_angle``: omega_p t at constant speed). Signs follow
    from the mesh potential k y^2 / 2, so F pushes the pinion back (-y) and the gear forward (+y):

        m_p x_p'' + c_px x_p' + k_px x_p = +F_f       F_f = mu F A(phi)
        m_g x_g'' + c_gx x_g' + k_gx x_g = -F_f
        m_p y_p'' + c_py y_p' + k_py y_p = -F
        m_g y_g'' + c_gy y_g' + k_gy y_g = +F
        I_p theta_p'' = T_p - F R_p + M_p             M_p = -mu F B_p(phi)
        I_g theta_g'' = -T_g + F R_g + M_g            M_g = +mu F B_g(phi)

    A, B_p, B_g are the load-share-weighted sums over the tooth pairs in contact of the sliding
    sign and the two moment arms (``simulate.mesh_table``). Friction acts on the drive flank only.
    Finally the rigid-body rotation (theta_p, theta_g) = (1/R_p, 1/R_g) s, which no mesh force
    strains, is removed from the accelerations by the mass-orthogonal projection: a speed-held
    drive absorbs the torque imbalance, and theta_p, theta_g stay vibratory rotations about the
    nominal rotation.
    """
    r_p = params[P_R_P]
    r_g = params[P_R_G]
    i, frac = table_position(n_table, params[P_PERIOD], angle)
    j = i + 1 if i + 1 < n_table else 0
    # cubic Hermite basis on the unit interval
    f2 = frac * frac
    g = 1.0 - frac
    g2 = g * g
    h00 = (1.0 + 2.0 * frac) * g2
    h10 = frac * g2
    h01 = f2 * (3.0 - 2.0 * frac)
    h11 = -f2 * g
    k_mesh = table_value(table, TAB_K, i, j, h00, h10, h01, h11)
    y = x1 - x4 + r_p * x2 - r_g * x5
    dy = w1 - w4 + r_p * w2 - r_g * w5
    c_mesh = params[P_C_MESH]
    backlash = params[P_BACKLASH]
    # contact is lost whenever no force is transmitted: separated flanks, a zero-stiffness
    # (missing-tooth) zone, or damping that would pull separating teeth together
    force = 0.0
    state = CONTACT_LOST
    if k_mesh <= 0.0:
        pass  # no tooth pair on the line of action: neither spring nor damper acts
    elif y > 0.0:
        force = max(k_mesh * y + c_mesh * dy, 0.0)
        if force > 0.0:
            state = CONTACT_DRIVE
    elif backlash > 0.0 and y < -backlash:
        force = min(k_mesh * (y + backlash) + c_mesh * dy, 0.0)
        if force < 0.0:
            state = CONTACT_BACK
    friction = 0.0
    moment_p = 0.0
    moment_g = 0.0
    mu = params[P_MU]
    if mu != 0.0 and force > 0.0:
        mu_f = mu * force
        friction = mu_f * table_value(table, TAB_A, i, j, h00, h10, h01, h11)
        moment_p = -mu_f * table_value(table, TAB_BP, i, j, h00, h10, h01, h11)
        moment_g = mu_f * table_value(table, TAB_BG, i, j, h00, h10, h01, h11)
    inv_m_p = params[P_INV_M_P]
    inv_m_g = params[P_INV_M_G]
    a0 = (friction - params[P_C_PX] * w0 - params[P_K_PX] * x0) * inv_m_p
    a1 = (-force - params[P_C_PY] * w1 - params[P_K_PY] * x1) * inv_m_p
    a3 = (-friction - params[P_C_GX] * w3 - params[P_K_GX] * x3) * inv_m_g
    a4 = (force - params[P_C_GY] * w4 - params[P_K_GY] * x4) * inv_m_g
    a_p = (params[P_T_P] - force * r_p + moment_p) * params[P_INV_I_P]
    a_g = (-params[P_T_G] + force * r_g + moment_g) * params[P_INV_I_G]
    # remove the rigid-body rotation: its generalised force over its modal inertia
    rigid = params[P_RIGID_P] * a_p + params[P_RIGID_G] * a_g
    a2 = a_p - rigid * params[P_INV_R_P]
    a5 = a_g - rigid * params[P_INV_R_G]
    return a0, a1, a2, a3, a4, a5, force, state


@njit(cache=True, inline="always")
def accel_extended(angle, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, params, table,
                   n_table, slide_shift):
    """``accel`` with each tooth pair's own gap: corner contact before A and after E.

    Same arguments as ``accel`` (``n_table``, the packed table's length, is not needed), and
    ``slide_shift`` [m]: the sliding direction of each pair is taken at s + slide_shift (0: at
    its own position; ``integrate_events`` gives the shift to its sub-step's middle so that a
    sub-step ending on a pitch-point crossing uses the one-sided friction direction).

    Notes
    -----
    Pair i (contact position s_i, stiffness K_i, no-load gap e_i >= 0, both interpolated on
    the pair's own curve, so they follow it through slot changes) carries the elastic force
    f_i = K_i max(0, y - e_i): e_i = 0 on the path of contact [A, E], the corner gap outside
    (``geardyn.geometry.contact.no_load_gap``). With f = sum f_i over the loaded pairs,

        F = max(f + c_m y', 0)        while some pair is compressed (f > 0),
        F = k(phi) (y + b) + c_m y'   (<= 0) on the back flank for y < -b, as in ``accel``,

    so the mesh damper acts only while a pair carries load, as in the geometric model, and the
    friction of pair i uses its own share f_i / f of F. With every e_i = 0 this is ``accel``'s
    model (per-pair instead of tabulated load shares).

    Packed ``table`` layout (rows of 8): the geometric table (``params[P_N_GEOM]`` rows, for
    the back flank), then one row per pair of the record (column 0: the first row of its
    curve), then the curves: row j of a curve holds (K, e, K', e') at local node j and at
    node j + 1 (slopes per node step), so one pair costs one cache line; then, per local node
    of pair 0 (from ``params[P_EXT_OFFSET]``), ``params[P_EXT_LOOKUP_ROWS]`` rows listing the
    pairs that can carry load there: (count, curve row, local node, curve row, local node, ...);
    pairs whose stiffness is 0 at both nodes (a missing tooth's, the padding) are left out.
    """
    r_p = params[P_R_P]
    r_g = params[P_R_G]
    y = x1 - x4 + r_p * x2 - r_g * x5
    dy = w1 - w4 + r_p * w2 - r_g * w5
    n_angle = params[P_N_ANGLE]
    u = angle * (n_angle / params[P_PERIOD])
    u -= math.floor(u / n_angle) * n_angle
    v = u + params[P_EXT_OFFSET]  # local node index of pair 0
    base = math.floor(v)
    frac = v - base
    f2 = frac * frac
    g = 1.0 - frac
    g2 = g * g
    h00 = (1.0 + 2.0 * frac) * g2
    h10 = frac * g2
    h01 = f2 * (3.0 - 2.0 * frac)
    h11 = -f2 * g
    s0 = params[P_EXT_S0]
    step = params[P_EXT_H]
    length = params[P_LOA]
    pitch = params[P_PITCH]
    # the pairs whose curve covers local node base (pair k at node base - k points), listed
    # per node by ``pair_table``: a lookup instead of integer divisions in every evaluation
    lookup = (int(params[P_EXT_LOOKUP])
              + (int(base) - int(params[P_EXT_OFFSET])) * int(params[P_EXT_LOOKUP_ROWS]))
    elastic = 0.0
    share_a = 0.0
    share_p = 0.0
    share_g = 0.0
    for slot in range(int(table[lookup, 0])):
        col = 1 + 2 * slot
        row = int(table[lookup + col // 8, col % 8])
        jj = table[lookup + (col + 1) // 8, (col + 1) % 8]
        # the monotone cubic stays between its nodes: a pair whose gap exceeds y at both
        # nodes is open, skip it without interpolating (most pairs in the extension zones)
        if y <= min(table[row, 1], table[row, 5]):
            continue
        k_pair = (h00 * table[row, 0] + h10 * table[row, 2] + h01 * table[row, 4]
                  + h11 * table[row, 6])
        if k_pair <= 0.0:
            continue
        gap = (h00 * table[row, 1] + h10 * table[row, 3] + h01 * table[row, 5]
               + h11 * table[row, 7])
        if y > gap:
            f = k_pair * (y - gap)
            elastic += f
            s = s0 + (jj + frac) * step
            # sliding reverses at the pitch point (``simulate.mesh_table``)
            if s + slide_shift > pitch:
                share_a += f
                share_p += f * s
                share_g += f * (length - s)
            elif s + slide_shift < pitch:
                share_a -= f
                share_p -= f * s
                share_g -= f * (length - s)
    c_mesh = params[P_C_MESH]
    backlash = params[P_BACKLASH]
    force = 0.0
    state = CONTACT_LOST
    if elastic > 0.0:
        force = max(elastic + c_mesh * dy, 0.0)
        if force > 0.0:
            state = CONTACT_DRIVE
    elif backlash > 0.0 and y < -backlash:
        n_geom = int(params[P_N_GEOM])
        i, fr = table_position(n_geom, params[P_PERIOD], angle)
        j = i + 1 if i + 1 < n_geom else 0
        b2 = fr * fr
        c = 1.0 - fr
        c2 = c * c
        k_mesh = table_value(table, TAB_K, i, j, (1.0 + 2.0 * fr) * c2, fr * c2,
                             b2 * (3.0 - 2.0 * fr), -b2 * c)
        if k_mesh > 0.0:
            force = min(k_mesh * (y + backlash) + c_mesh * dy, 0.0)
            if force < 0.0:
                state = CONTACT_BACK
    friction = 0.0
    moment_p = 0.0
    moment_g = 0.0
    mu = params[P_MU]
    if mu != 0.0 and force > 0.0:
        mu_f = mu * force / elastic
        friction = mu_f * share_a
        moment_p = -mu_f * share_p
        moment_g = mu_f * share_g
    inv_m_p = params[P_INV_M_P]
    inv_m_g = params[P_INV_M_G]
    a0 = (friction - params[P_C_PX] * w0 - params[P_K_PX] * x0) * inv_m_p
    a1 = (-force - params[P_C_PY] * w1 - params[P_K_PY] * x1) * inv_m_p
    a3 = (-friction - params[P_C_GX] * w3 - params[P_K_GX] * x3) * inv_m_g
    a4 = (force - params[P_C_GY] * w4 - params[P_K_GY] * x4) * inv_m_g
    a_p = (params[P_T_P] - force * r_p + moment_p) * params[P_INV_I_P]
    a_g = (-params[P_T_G] + force * r_g + moment_g) * params[P_INV_I_G]
    rigid = params[P_RIGID_P] * a_p + params[P_RIGID_G] * a_g
    a2 = a_p - rigid * params[P_INV_R_P]
    a5 = a_g - rigid * params[P_INV_R_G]
    return a0, a1, a2, a3, a4, a5, force, state


@njit(cache=True, inline="always")
def accel_any(angle, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, params, table, n_table,
              slide_shift):
    """``accel`` or ``accel_extended`` by ``params[P_MODE]`` (a branch the CPU predicts)."""
    if params[P_MODE] != MODE_GEOMETRIC:
        return accel_extended(angle, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, params,
                              table, n_table, slide_shift)
    return accel(angle, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, params, table, n_table)


@njit(cache=True, inline="always")
def shaft_angle(t, params, speed):
    """Pinion angle [rad] at time ``t`` [s]: omega_p t, or read from the speed profile.

    ``speed`` is empty at constant speed. Otherwise it holds (n, 2) nodes on a uniform time
    grid (first node at ``params[P_SPEED_T0]``, ``params[P_SPEED_RATE]`` nodes per second):
    the angle and its time derivative times the node spacing, read by a cubic Hermite --
    the same basis as the mesh table, exact for a constant speed and C1 in the angle.
    """
    if speed.shape[0] == 0:
        return params[P_OMEGA] * t
    u = (t - params[P_SPEED_T0]) * params[P_SPEED_RATE]
    j = int(math.floor(u))
    last = speed.shape[0] - 2
    if j > last:  # the last step ends on the last node up to rounding
        j = last
    elif j < 0:
        j = 0
    frac = u - j
    f2 = frac * frac
    g = 1.0 - frac
    g2 = g * g
    return ((1.0 + 2.0 * frac) * g2 * speed[j, 0] + frac * g2 * speed[j, 1]
            + f2 * (3.0 - 2.0 * frac) * speed[j + 1, 0] - f2 * g * speed[j + 1, 1])


@njit(cache=True)
def rhs(t, q, v, params, table, n_table, a):
    """``accel_any`` on arrays at the nominal angle omega_p t: fills ``a`` (6,) and returns
    (mesh force, contact state)."""
    a[0], a[1], a[2], a[3], a[4], a[5], force, state = accel_any(
        params[P_OMEGA] * t, q[0], q[1], q[2], q[3], q[4], q[5], v[0], v[1], v[2], v[3], v[4],
        v[5], params, table, n_table, 0.0)
    return force, state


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


@njit(cache=True)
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


@njit(cache=True)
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
    """
    x0, x1, x2, x3, x4, x5 = q0[0], q0[1], q0[2], q0[3], q0[4], q0[5]
    w0, w1, w2, w3, w4, w5 = v0[0], v0[1], v0[2], v0[3], v0[4], v0[5]
    status = np.zeros(3, dtype=np.int64)
    lost = False
    n_steps = (n_store - 1) * n_sub
    events = params[P_MODE] != MODE_GEOMETRIC
    nodes_per_angle = 0.0
    slide = 0.0   # [m per rad] contact position per pinion angle
    points = 1.0
    u_pitch = 0.0  # angle node of pair 0 at the pitch point (pair k: + k points)
    if events:
        nodes_per_angle = params[P_N_ANGLE] / params[P_PERIOD]
        slide = params[P_EXT_H] * nodes_per_angle
        points = params[P_EXT_POINTS]
        u_pitch = (params[P_PITCH] - params[P_EXT_S0]) / params[P_EXT_H] - params[P_EXT_OFFSET]
    # one sub-step per pass (one right-hand side inlined for stage 1, as in ``integrate``):
    # a grid step, or its part before / after a crossing
    step = 0
    t = t0
    on_grid = True
    while True:
        t_grid = t0 + (step + 1) * dt  # the end of the current grid step
        angle = shaft_angle(t, params, speed)
        t_end = t_grid
        if events and on_grid:  # at most one crossing per step (they are a mesh period apart)
            u = angle * nodes_per_angle
            u_end = shaft_angle(t_grid, params, speed) * nodes_per_angle
            u_cross = u_pitch + (math.floor((u - u_pitch) / points) + 1.0) * points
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
            on_grid = True
        else:
            t = t_end
            on_grid = False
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


@njit(cache=True)
def fir_decimate(x, taps, factor, out):
    """Symmetric (linear-phase) FIR filter and keep every ``factor``-th sample ("valid" part).

    out[r, j] = sum_k taps[k] x[r, factor j + k] for the odd-length symmetric ``taps``. The
    input is split into its ``factor`` polyphase components first, so that every tap reads a
    contiguous run; zero taps are skipped and symmetric pairs share one multiplication (a
    half-band filter costs about a quarter of a plain convolution).
    """
    n_taps = taps.size
    half = n_taps // 2
    n_out = out.shape[1]
    for r in range(x.shape[0]):
        phases = [x[r, p::factor].copy() for p in range(factor)]
        centre = phases[half % factor]
        offset = half // factor
        for j in range(n_out):
            out[r, j] = taps[half] * centre[j + offset]
        for k in range(half):
            wk = taps[k]
            if wk == 0.0:
                continue
            mirror = n_taps - 1 - k
            lo = phases[k % factor]
            hi = phases[mirror % factor]
            lo_off = k // factor
            hi_off = mirror // factor
            for j in range(n_out):
                out[r, j] += wk * (lo[j + lo_off] + hi[j + hi_off])
    return out
