"""The numba kernels of the dynamics stage: the 6-DOF right-hand sides and their data layout.

The integrators that call them are in ``_integrate``.

Array rules (one place where "no Python objects" holds):

- ``params`` is a float64 vector laid out by the ``P_*`` indices below, built by
  ``pack_params`` (the layout is this module's: ``pair_table`` hands over an
  ``ExtendedLayout`` by name); SI units.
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
from typing import NamedTuple

import numpy as np
from numba import njit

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
# extended contact (``pair_table``, ``ExtendedLayout``): rows of the packed table, pair kinematics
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
def hermite_basis(frac):
    """Cubic Hermite basis (h00, h10, h01, h11) at ``frac`` in [0, 1] of the unit interval:
    the weights of the values and slopes at its two ends."""
    f2 = frac * frac
    g = 1.0 - frac
    g2 = g * g
    return (1.0 + 2.0 * frac) * g2, frac * g2, f2 * (3.0 - 2.0 * frac), -f2 * g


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


class ExtendedLayout(NamedTuple):
    """Where the extended model's parts of the packed table are (``pair_table``), by name.

    ``pack_params`` writes them into the ``P_EXT_*`` entries: only this module knows the
    parameter vector's layout.
    """
    map_row: int          # first map row (one per pair) = rows of the geometric table
    n_pairs: int          # pairs of the record (pinion teeth x revolutions)
    points: int           # angle steps per mesh period
    n_local: int          # nodes of a pair curve (padding included)
    s_first: float        # [m] contact position of a curve's local node 0 (from T1)
    s_step: float         # [m] contact position per node
    offset: int           # local node of pair 0 at angle node 0
    line_of_action: float  # [m] T1T2
    pitch: float          # [m] pitch point position from T1
    n_angle: int          # angle nodes of the record
    n_geometric: int      # rows of the geometric table
    lookup_row: int       # first row of the per-node pair lookup
    lookup_rows: int      # lookup rows per node


def pack_params(system, mesh_damping, period, layout=None):
    """The parameter vector of one run (``P_*``) from a ``GearSystem``-like spec [SI].

    ``mesh_damping`` c_m [N s/m], ``period`` of the mesh table [rad], ``layout`` the extended
    model's (``ExtendedLayout``; None: geometric).
    """
    p = np.zeros(N_PARAMS)
    p[P_M_P], p[P_M_G] = system.pinion_mass, system.gear_mass
    p[P_I_P], p[P_I_G] = system.pinion_inertia, system.gear_inertia
    (p[P_K_PX], p[P_K_PY]), (p[P_K_GX], p[P_K_GY]) = system.bearing_stiffness
    (p[P_C_PX], p[P_C_PY]), (p[P_C_GX], p[P_C_GY]) = system.bearing_damping
    p[P_R_P], p[P_R_G] = system.pinion_base_radius, system.gear_base_radius
    p[P_C_MESH] = mesh_damping
    p[P_MU] = system.friction_coefficient
    p[P_T_P], p[P_T_G] = system.pinion_torque, system.gear_torque
    p[P_BACKLASH] = system.backlash
    p[P_OMEGA] = system.omega_pinion
    p[P_PERIOD] = period
    if layout is not None:
        p[P_MODE] = MODE_EXTENDED
        (p[P_EXT_MAP], p[P_EXT_N_PAIRS], p[P_EXT_POINTS], p[P_EXT_N_LOC], p[P_EXT_S0],
         p[P_EXT_H], p[P_EXT_OFFSET], p[P_LOA], p[P_PITCH], p[P_N_ANGLE], p[P_N_GEOM],
         p[P_EXT_LOOKUP], p[P_EXT_LOOKUP_ROWS]) = layout
    return derive_params(p)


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
    sign and the two moment arms (``mesh_plan.mesh_table``). Friction acts on the drive flank only.
    Finally the rigid-body rotation (theta_p, theta_g) = (1/R_p, 1/R_g) s, which no mesh force
    strains, is removed from the accelerations by the mass-orthogonal projection: a speed-held
    drive absorbs the torque imbalance, and theta_p, theta_g stay vibratory rotations about the
    nominal rotation.
    """
    r_p = params[P_R_P]
    r_g = params[P_R_G]
    i, frac = table_position(n_table, params[P_PERIOD], angle)
    j = i + 1 if i + 1 < n_table else 0
    h00, h10, h01, h11 = hermite_basis(frac)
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
    h00, h10, h01, h11 = hermite_basis(frac)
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
            # sliding reverses at the pitch point (``mesh_plan.mesh_table``)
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
        b00, b10, b01, b11 = hermite_basis(fr)
        k_mesh = table_value(table, TAB_K, i, j, b00, b10, b01, b11)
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
    h00, h10, h01, h11 = hermite_basis(u - j)
    return (h00 * speed[j, 0] + h10 * speed[j, 1] + h01 * speed[j + 1, 0]
            + h11 * speed[j + 1, 1])


@njit(cache=True)
def rhs(t, q, v, params, table, n_table, a):
    """``accel_any`` on arrays at the nominal angle omega_p t: fills ``a`` (6,) and returns
    (mesh force, contact state)."""
    a[0], a[1], a[2], a[3], a[4], a[5], force, state = accel_any(
        params[P_OMEGA] * t, q[0], q[1], q[2], q[3], q[4], q[5], v[0], v[1], v[2], v[3], v[4],
        v[5], params, table, n_table, 0.0)
    return force, state


# --------------------------------------------------------------------------------------------
# The right-hand side split in two, for ``_integrate.integrate_events``: what depends on the
# pinion angle only (the pairs on the line and their curves: ``mesh_pairs``, ``friction_weights``)
# and what depends on the state (``mesh_force``, ``accel_split``). The integrator evaluates the
# angle part once per distinct angle (RK4's stages 2 and 3 share one, stage 4 is the next step's
# stage 1) and carries the mesh compression y and its rate as scalars from stage to stage, so
# that the chain of dependent operations between two stages is a few scalar steps instead of the
# whole 6-DOF update. The model is that of ``accel`` / ``accel_extended``; only the order of
# the floating-point operations differs (tests: agreement to round-off).
# --------------------------------------------------------------------------------------------
MAX_PAIRS = 4  # pairs per angle node the split right-hand side holds in registers
OPEN_GAP = 1.0  # [m] the gap of an unused pair slot: never closed


@njit(cache=True)
def most_pairs(params, table):
    """Largest number of pairs listed at one angle node (1 for the geometric model)."""
    if params[P_MODE] == MODE_GEOMETRIC:
        return 1
    lookup = int(params[P_EXT_LOOKUP])
    rows = int(params[P_EXT_LOOKUP_ROWS])
    most = 0
    for node in range(int(params[P_N_ANGLE]) + 1):
        most = max(most, int(table[lookup + node * rows, 0]))
    return most


NODE_ROWS = MAX_PAIRS + 1  # rows of ``node_table`` per angle node


@njit(cache=True)
def node_table(params, table):
    """The extended model's pairs per angle node without indirection, for ``mesh_pairs``.

    Per node of the lookup (``accel_extended``), ``NODE_ROWS`` rows of 8: one per pair slot
    with its curve row copied (K, e, K', e' at its local node and the next), unused slots open
    (K = 0, e = ``OPEN_GAP``), then a row with each slot's contact position at the node
    [m]. Built at the start of a run (the curves may carry the run's gear errors); about
    0.3 MB per 1000 nodes, read sequentially as the angle advances. The geometric model: an
    empty table.
    """
    if params[P_MODE] == MODE_GEOMETRIC:
        return np.zeros((0, 8))
    lookup = int(params[P_EXT_LOOKUP])
    rows = int(params[P_EXT_LOOKUP_ROWS])
    n_nodes = int(params[P_N_ANGLE]) + 1
    s0 = params[P_EXT_S0]
    step = params[P_EXT_H]
    out = np.zeros((n_nodes * NODE_ROWS, 8))
    for node in range(n_nodes):
        first = lookup + node * rows
        base = node * NODE_ROWS
        for slot in range(MAX_PAIRS):
            out[base + slot, 1] = OPEN_GAP
            out[base + slot, 5] = OPEN_GAP
        for slot in range(min(int(table[first, 0]), MAX_PAIRS)):
            col = 1 + 2 * slot
            row = int(table[first + col // 8, col % 8])
            jj = table[first + (col + 1) // 8, (col + 1) % 8]
            for c in range(8):
                out[base + slot, c] = table[row, c]
            out[base + MAX_PAIRS, slot] = s0 + jj * step
    return out


@njit(cache=True, inline="always")
def _pair_slot(nodes, row, h00, h10, h01, h11):
    """(K, e) of one slot of ``node_table`` by the cubic Hermite weights of the node."""
    k_pair = (h00 * nodes[row, 0] + h10 * nodes[row, 2] + h01 * nodes[row, 4]
              + h11 * nodes[row, 6])
    gap = h00 * nodes[row, 1] + h10 * nodes[row, 3] + h01 * nodes[row, 5] + h11 * nodes[row, 7]
    return max(k_pair, 0.0), gap


@njit(cache=True, inline="always")
def mesh_pairs(angle, params, table, n_table, nodes):
    """The mesh at pinion ``angle`` [rad], independent of the state, as a tuple of scalars.

    Returns (k_back, A, B_p, B_g, K_0, e_0, s_0, ..., K_3, e_3, s_3): per pair that can carry
    load its stiffness K [N/m], no-load gap e [m] and contact position s [m] (extended model,
    from ``nodes = node_table(params, table)``, at most ``MAX_PAIRS``: ``most_pairs``; unused
    slots K = 0, e = OPEN_GAP), the geometric table's k for the back flank (``k_back``); the
    geometric model has one pair (k, e = 0) and the table's friction factors A, B_p, B_g.
    """
    if params[P_MODE] == MODE_GEOMETRIC:
        i, frac = table_position(n_table, params[P_PERIOD], angle)
        j = i + 1 if i + 1 < n_table else 0
        h00, h10, h01, h11 = hermite_basis(frac)
        k_mesh = table_value(table, TAB_K, i, j, h00, h10, h01, h11)
        f_a = table_value(table, TAB_A, i, j, h00, h10, h01, h11)
        f_p = table_value(table, TAB_BP, i, j, h00, h10, h01, h11)
        f_g = table_value(table, TAB_BG, i, j, h00, h10, h01, h11)
        k_0 = k_mesh if k_mesh > 0.0 else 0.0
        e_0 = 0.0 if k_mesh > 0.0 else OPEN_GAP
        return (k_mesh, f_a, f_p, f_g, k_0, e_0, 0.0, 0.0, OPEN_GAP, 0.0, 0.0, OPEN_GAP, 0.0,
                0.0, OPEN_GAP, 0.0)
    n_angle = params[P_N_ANGLE]
    u = angle * (n_angle / params[P_PERIOD])
    u -= math.floor(u / n_angle) * n_angle
    v = u + params[P_EXT_OFFSET]  # local node index of pair 0
    base = math.floor(v)
    frac = v - base
    h00, h10, h01, h11 = hermite_basis(frac)
    row = (int(base) - int(params[P_EXT_OFFSET])) * NODE_ROWS
    k_0, e_0 = _pair_slot(nodes, row, h00, h10, h01, h11)
    k_1, e_1 = _pair_slot(nodes, row + 1, h00, h10, h01, h11)
    k_2, e_2 = _pair_slot(nodes, row + 2, h00, h10, h01, h11)
    k_3, e_3 = _pair_slot(nodes, row + 3, h00, h10, h01, h11)
    shift = frac * params[P_EXT_H]
    at = row + MAX_PAIRS
    s_0, s_1, s_2, s_3 = (nodes[at, 0] + shift, nodes[at, 1] + shift, nodes[at, 2] + shift,
                          nodes[at, 3] + shift)
    k_back = 0.0
    if params[P_BACKLASH] > 0.0:
        n_geom = int(params[P_N_GEOM])
        i, fr = table_position(n_geom, params[P_PERIOD], angle)
        j = i + 1 if i + 1 < n_geom else 0
        b00, b10, b01, b11 = hermite_basis(fr)
        k_back = table_value(table, TAB_K, i, j, b00, b10, b01, b11)
    return (k_back, 0.0, 0.0, 0.0, k_0, e_0, s_0, k_1, e_1, s_1, k_2, e_2, s_2, k_3, e_3, s_3)


@njit(cache=True, inline="always")
def _direction(s, slide_shift, pitch):
    """Sliding direction of a pair at contact position s (``accel_extended``)."""
    if s + slide_shift > pitch:
        return 1.0
    if s + slide_shift < pitch:
        return -1.0
    return 0.0


@njit(cache=True, inline="always")
def friction_weights(mesh, slide_shift, params):
    """Per pair of ``mesh_pairs`` the friction weights (lambda, lambda s, lambda (T1T2 - s)),
    lambda the sliding direction at s + slide_shift; for the geometric model (A, B_p, B_g).
    Returns the 12 weights of the four slots."""
    if params[P_MODE] == MODE_GEOMETRIC:
        return (mesh[1], mesh[2], mesh[3], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    pitch = params[P_PITCH]
    length = params[P_LOA]
    l0 = _direction(mesh[6], slide_shift, pitch)
    l1 = _direction(mesh[9], slide_shift, pitch)
    l2 = _direction(mesh[12], slide_shift, pitch)
    l3 = _direction(mesh[15], slide_shift, pitch)
    return (l0, l0 * mesh[6], l0 * (length - mesh[6]), l1, l1 * mesh[9], l1 * (length - mesh[9]),
            l2, l2 * mesh[12], l2 * (length - mesh[12]), l3, l3 * mesh[15],
            l3 * (length - mesh[15]))


@njit(cache=True, inline="always")
def mesh_force(y, dy, mesh, weights, params):
    """Mesh force and friction factors at compression ``y`` [m] and its rate ``dy`` [m/s].

    Returns (F [N], the friction force, pinion and gear moments per newton of F (f_a [-],
    f_p, f_g [m]), contact state): the model of ``accel_extended`` (and of ``accel`` for the
    geometric model's single pair), F = max(sum_i K_i max(0, y - e_i) + c_m y', 0) while a
    pair is compressed, the back flank otherwise. Branch-free over the four slots.
    """
    f0 = mesh[4] * max(y - mesh[5], 0.0)
    f1 = mesh[7] * max(y - mesh[8], 0.0)
    f2 = mesh[10] * max(y - mesh[11], 0.0)
    f3 = mesh[13] * max(y - mesh[14], 0.0)
    elastic = (f0 + f1) + (f2 + f3)
    share_a = (f0 * weights[0] + f1 * weights[3]) + (f2 * weights[6] + f3 * weights[9])
    share_p = (f0 * weights[1] + f1 * weights[4]) + (f2 * weights[7] + f3 * weights[10])
    share_g = (f0 * weights[2] + f1 * weights[5]) + (f2 * weights[8] + f3 * weights[11])
    c_mesh = params[P_C_MESH]
    backlash = params[P_BACKLASH]
    force = 0.0
    ratio = 0.0
    if elastic > 0.0:
        force = max(elastic + c_mesh * dy, 0.0)
        ratio = params[P_MU] / elastic
    elif backlash > 0.0 and y < -backlash and mesh[0] > 0.0:
        force = min(mesh[0] * (y + backlash) + c_mesh * dy, 0.0)
    state = CONTACT_LOST
    if force > 0.0:
        state = CONTACT_DRIVE
    elif force < 0.0:
        state = CONTACT_BACK
    return force, ratio * share_a, ratio * share_p, ratio * share_g, state


@njit(cache=True, inline="always")
def accel_split(force, f_a, f_p, f_g, x0, x1, x3, x4, w0, w1, w3, w4, params):
    """Accelerations (6) of ``accel`` from the mesh force and friction factors of ``mesh_force``,
    and d^2y/dt^2 of the mesh compression (the angular DOF need no state: no bearing acts on
    them). Returns (a0, ..., a5, y'')."""
    inv_m_p = params[P_INV_M_P]
    inv_m_g = params[P_INV_M_G]
    inv_i_p = params[P_INV_I_P]
    inv_i_g = params[P_INV_I_G]
    r_p = params[P_R_P]
    r_g = params[P_R_G]
    friction = force * f_a
    bearing_1 = params[P_C_PY] * w1 + params[P_K_PY] * x1
    bearing_4 = params[P_C_GY] * w4 + params[P_K_GY] * x4
    a0 = (friction - params[P_C_PX] * w0 - params[P_K_PX] * x0) * inv_m_p
    a1 = (-force - bearing_1) * inv_m_p
    a3 = (-friction - params[P_C_GX] * w3 - params[P_K_GX] * x3) * inv_m_g
    a4 = (force - bearing_4) * inv_m_g
    a_p = (params[P_T_P] - force * (r_p + f_p)) * inv_i_p
    a_g = (-params[P_T_G] + force * (r_g + f_g)) * inv_i_g
    rigid = params[P_RIGID_P] * a_p + params[P_RIGID_G] * a_g
    a2 = a_p - rigid * params[P_INV_R_P]
    a5 = a_g - rigid * params[P_INV_R_G]
    # y'' = a1 - a4 + r_p a2 - r_g a5 (the rigid rotation cancels), grouped so that the force
    # enters last: the next stage's y' waits for one multiply-add, not for the six DOF
    torque = r_p * params[P_T_P] * inv_i_p + r_g * params[P_T_G] * inv_i_g
    per_force = (-(inv_m_p + inv_m_g) - r_p * (r_p + f_p) * inv_i_p
                 - r_g * (r_g + f_g) * inv_i_g)
    ddy = (torque - bearing_1 * inv_m_p + bearing_4 * inv_m_g) + force * per_force
    return a0, a1, a2, a3, a4, a5, ddy
