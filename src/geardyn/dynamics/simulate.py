r"""Time response of the 6-DOF gear pair: ``simulate``, ``simulate_batch`` and ``Response``.

The flow of one run:

1. The mesh record (a ``MeshStiffness``, computed from the faults or given) becomes a periodic
   table over the nominal pinion angle (``mesh_table``): total stiffness and three friction
   factors, interpolated periodically by a monotone C1 cubic (no overshoot at the stiffness
   steps, so a zero-stiffness zone stays zero).
2. The step comes from the highest natural frequency of the linearised model at the maximum
   stiffness: omega_max dt <= 0.5 (RK4 is stable to 2.8; 0.5 keeps its phase error near 1e-4),
   shortened to an integer number of steps per stored sample.
3. The run starts from the static deflection at rest, integrates through the settling time and
   stores the state at ``oversample * fs``. As a DAQ would, a linear-phase low-pass FIR (Kaiser,
   80 dB, -6 dB at fs/2, transition 0.453-0.547 fs) is applied before keeping every
   ``oversample``-th sample, so content above fs/2 does not fold into the band below 0.453 fs.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
import scipy.signal

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn._validate import (
    require_bool,
    require_finite_array,
    require_in_range,
    require_memory,
    require_positive,
)
from geardyn.dynamics import _kernels as K
from geardyn.dynamics.model import DOF_NAMES, GearSystem
from geardyn.dynamics.response import Response, _Channels
from geardyn.faults import as_faults, fault_period_revolutions

__all__ = ["Response", "SimulationDivergedError", "mesh_table", "simulate", "simulate_batch",
           "static_deflection"]

STEP_OMEGA = 0.5        # omega_max * dt for the default step
STABLE_OMEGA = 2.0      # largest omega_max * dt accepted for a user step (RK4 limit ~2.83)
OVERSAMPLE = 2          # stored rate / fs when anti-aliasing
SETTLE_DECAY = math.log(1e3)  # settle until the slowest mode has decayed by 60 dB
MAX_SETTLE = 1.0        # [s] cap of the default settle
MAX_STEPS_PER_SAMPLE = 1e6  # integration steps per stored sample
MAX_DEFLECTION_MODULES = 0.05  # static mesh deflection / module accepted (see _require_load)
# q, v, a (6 rows each) and the mesh force as float64, the contact flag as one byte
_BYTES_PER_STORED_SAMPLE = 19 * 8 + 1


class SimulationDivergedError(GearDesignError):
    """The integration produced a non-finite or runaway state (names the DOF and the time)."""


# --------------------------------------------------------------------------------------------
# mesh table
# --------------------------------------------------------------------------------------------
def mesh_table(stiffness: Any, pair: Any) -> tuple[np.ndarray, float]:
    r"""Periodic table over the pinion angle for the kernel, from a ``MeshStiffness`` record.

    Parameters
    ----------
    stiffness : MeshStiffness or duck-typed equivalent
        Needs ``angle`` (n,) [rad] uniform from 0 (period excluded), ``total`` (n,) [N/m],
        ``pair_stiffness`` and ``pair_position`` (n_slots, n) [N/m, m from T1, NaN where empty]
        and ``revolutions``.
    pair : GearPair
        For the line of action length T1T2 and the pitch point position [m].

    Returns
    -------
    table : ndarray (8, n)
        Rows: k(phi) [N/m]; A = sum_i K_i lambda_i / k [-]; B_p = sum_i K_i lambda_i s_i / k [m];
        B_g = sum_i K_i lambda_i (T1T2 - s_i) / k [m]; then the four rows' slopes per column
        for the kernel's monotone cubic Hermite interpolation (``_kernels.monotone_slopes``).
    period : float
        The table's period, ``revolutions * 2 pi`` [rad].

    Notes
    -----
    Pair i carries the share K_i / k of the normal force F. Its friction force on the pinion is
    mu lambda_i F K_i / k along +x with lambda_i = sign(s_i - s_pitch): the pinion flank slides
    towards +x relative to the gear before the pitch point and the friction opposes it. Its
    moment arms are s_i (pinion, from T1) and T1T2 - s_i (gear, from T2). Summing over the pairs
    before interpolating makes the table independent of how the pairs are ordered in slots.
    """
    angle = require_finite_array("stiffness.angle", stiffness.angle, ndim=1)
    total = require_finite_array("stiffness.total", stiffness.total, ndim=1)
    revolutions = require_positive("stiffness.revolutions", stiffness.revolutions)
    n = angle.size
    period = 2.0 * math.pi * revolutions
    if n < 4 or total.shape != angle.shape:
        raise GearDesignError(f"stiffness.total must have the shape of stiffness.angle (n >= 4); "
                              f"got {total.shape} and {angle.shape}")
    step = period / n
    if abs(angle[0]) > 1e-9 * period or np.max(np.abs(np.diff(angle) - step)) > 1e-6 * step:
        raise GearDesignError("stiffness.angle must be uniform over [0, revolutions * 2 pi) with "
                              f"the endpoint excluded; got {angle[0]!r} .. {angle[-1]!r} (n = {n})")
    if total.min() < 0.0 or total.max() <= 0.0:
        raise GearDesignError(f"stiffness.total must be >= 0 and not all zero [N/m]; got min "
                              f"{total.min()!r}, max {total.max()!r}")
    k_pairs = np.atleast_2d(np.asarray(stiffness.pair_stiffness, dtype=float))
    s_pairs = np.atleast_2d(np.asarray(stiffness.pair_position, dtype=float))
    if k_pairs.shape != s_pairs.shape or k_pairs.shape[-1] != n:
        raise GearDesignError(f"stiffness.pair_stiffness and pair_position must be (n_slots, {n});"
                              f" got {k_pairs.shape} and {s_pairs.shape}")
    in_contact = np.isfinite(s_pairs) & (k_pairs > 0.0)
    gap = getattr(stiffness, "pair_gap", None)
    if gap is not None:  # a record with extension zones: the geometric model uses [A, E] only
        in_contact &= np.nan_to_num(np.asarray(gap, dtype=float), nan=1.0) == 0.0
    k_pairs = np.where(in_contact, k_pairs, 0.0)
    s_pairs = np.where(in_contact, s_pairs, 0.0)
    sign = np.sign(s_pairs - float(pair.pitch_point_position))
    length = float(pair.line_of_action_length)
    safe_total = np.where(total > 0.0, total, 1.0)
    share = k_pairs * sign / safe_total
    table = np.vstack([total, share.sum(axis=0), (share * s_pairs).sum(axis=0),
                       (share * (length - s_pairs)).sum(axis=0)])
    table[1:, total <= 0.0] = 0.0
    table = np.vstack([table, K.monotone_slopes(table)])
    return np.ascontiguousarray(table), period


# --------------------------------------------------------------------------------------------
# parameters, static state, step
# --------------------------------------------------------------------------------------------
def _pack_params(system: GearSystem, mesh_damping: float, period: float) -> np.ndarray:
    p = np.zeros(K.N_PARAMS)
    p[K.P_M_P], p[K.P_M_G] = system.pinion_mass, system.gear_mass
    p[K.P_I_P], p[K.P_I_G] = system.pinion_inertia, system.gear_inertia
    (p[K.P_K_PX], p[K.P_K_PY]), (p[K.P_K_GX], p[K.P_K_GY]) = system.bearing_stiffness
    (p[K.P_C_PX], p[K.P_C_PY]), (p[K.P_C_GX], p[K.P_C_GY]) = system.bearing_damping
    p[K.P_R_P], p[K.P_R_G] = system.pinion_base_radius, system.gear_base_radius
    p[K.P_C_MESH] = mesh_damping
    p[K.P_MU] = system.friction_coefficient
    p[K.P_T_P], p[K.P_T_G] = system.pinion_torque, system.gear_torque
    p[K.P_BACKLASH] = system.backlash
    p[K.P_OMEGA] = system.omega_pinion
    p[K.P_PERIOD] = period
    return K.derive_params(p)


def _static_state(system: GearSystem, table_column: np.ndarray) -> np.ndarray:
    r"""Static deflection q (6,) for the mesh state ``(k, A, B_p, B_g)`` of one table column.

    Solves P M^-1 (f0 - K_b q - k h g^T q) = 0 with the rigid-mode constraint phi^T M q = 0
    (least squares on the 7 x 6 system), where g maps q to the compression y and h collects the
    normal-force and friction directions: the friction force mu k y A is linear in y, so the
    static problem is linear.
    """
    k, fa, fbp, fbg = table_column
    if k <= 0.0:
        raise GearDesignError("the mesh stiffness at pinion angle 0 is zero (no tooth in contact);"
                              " pass initial_state or a record that starts in contact")
    mu = system.friction_coefficient
    r_p, r_g = system.pinion_base_radius, system.gear_base_radius
    mass, _, _ = system.linear_matrices(k, 0.0)
    stiff = np.diag([system.bearing_stiffness[0][0], system.bearing_stiffness[0][1], 0.0,
                     system.bearing_stiffness[1][0], system.bearing_stiffness[1][1], 0.0])
    g = np.array([0.0, 1.0, r_p, 0.0, -1.0, -r_g])
    h = np.array([-mu * fa, 1.0, r_p + mu * fbp, mu * fa, -1.0, -(r_g + mu * fbg)])
    stiff = stiff + k * np.outer(h, g)
    f0 = np.array([0.0, 0.0, system.pinion_torque, 0.0, 0.0, -system.gear_torque])
    phi = np.array([0.0, 0.0, 1.0 / r_p, 0.0, 0.0, 1.0 / r_g])
    m_diag = np.diag(mass)
    modal = phi @ (m_diag * phi)
    project = np.eye(6) - np.outer(phi, m_diag * phi) / modal  # removes the rigid acceleration
    lhs = np.vstack([project @ (stiff / m_diag[:, None]), (m_diag * phi)[None, :] / modal])
    rhs = np.concatenate([project @ (f0 / m_diag), [0.0]])
    return np.linalg.lstsq(lhs, rhs, rcond=None)[0]


def static_deflection(system: GearSystem, stiffness: Any = None, faults=()) -> np.ndarray:
    """Static deflection (6,) [m, rad] at pinion angle 0, the default initial state of ``simulate``.

    In contact, y = T_p / (R_p k(0)) when friction is zero (the static transmission error) in
    the geometric model; the extended model adds the pairs whose corner gap y closes.
    """
    stiffness, faults = _record_for(system, faults, stiffness)
    if system.contact == "extended":
        return _plan(system, 1e-3, faults, 51200.0, 0.0, stiffness, None, False, None).q0
    table, _ = mesh_table(stiffness, system.pair)
    return _static_state(system, table[:4, 0])


def _compute_stiffness(system: GearSystem, faults) -> Any:
    from geardyn.stiffness.tvms import mesh_stiffness

    return mesh_stiffness(system.pair, revolutions=fault_period_revolutions(system.pair, faults),
                          faults=tuple(faults))


_RECORD_FIELDS = ("angle", "total", "pair_stiffness", "pair_position", "revolutions")


def _same_pair(a, b) -> bool:
    """Same gears and centre distance (a record computed from an equal spec is the same)."""
    return a is b or (a.pinion == b.pinion and a.gear == b.gear
                      and math.isclose(a.center_distance, b.center_distance, rel_tol=1e-12))


def _record_for(system: GearSystem, faults, stiffness) -> tuple[Any, tuple]:
    """The mesh record of a run and the faults it carries: the label of the response.

    A response's ``faults`` must be the faults in its signal. So a given record must be of the
    system's pair, ``faults`` (if any) must be the record's own, and a record with a gear-tooth
    fault must span whole hunting periods (its table repeats every ``revolutions``); anything
    else is refused rather than labelled with faults the signal does not have.
    """
    faults = as_faults(faults)
    if stiffness is None:
        return _compute_stiffness(system, faults), faults
    missing = [name for name in _RECORD_FIELDS if not hasattr(stiffness, name)]
    if missing:
        raise GearDesignError(
            f"stiffness must be a geardyn.MeshStiffness (from geardyn.mesh_stiffness) or None; "
            f"got {type(stiffness).__name__} (no {', '.join(missing)})")
    record_pair = getattr(stiffness, "pair", None)
    if record_pair is not None and not _same_pair(record_pair, system.pair):
        raise GearDesignError(
            f"stiffness must be a record of the system's pair ({_describe(system.pair)}); got a "
            f"record of {_describe(record_pair)}: compute it with "
            "geardyn.mesh_stiffness(system.pair, ...)")
    record_faults = as_faults(getattr(stiffness, "faults", ()), "stiffness.faults")
    if faults and (len(faults) != len(record_faults) or set(faults) != set(record_faults)):
        raise GearDesignError(
            f"faults must be those of the stiffness record ({list(record_faults) or 'none'}) when "
            f"both are given (the signal comes from the record); got {list(faults)}: pass "
            "faults=() to "
            "use the record's, or compute the record with geardyn.mesh_stiffness(pair, "
            "faults=...)")
    period = fault_period_revolutions(system.pair, record_faults)
    revolutions = stiffness.revolutions
    if isinstance(revolutions, (int, np.integer)) and revolutions % period:
        raise GearDesignError(
            f"stiffness.revolutions must be a multiple of {period} (the hunting period: a "
            f"gear-tooth fault returns once per gear revolution, and the record repeats every "
            f"stiffness.revolutions); got {revolutions}")
    return stiffness, record_faults


def _describe(pair) -> str:
    return (f"{pair.pinion.teeth}/{pair.gear.teeth} teeth, module {pair.pinion.module:g} m, "
            f"face widths {pair.pinion.face_width:g}/{pair.gear.face_width:g} m, centre "
            f"distance {pair.center_distance:.6g} m")


def _fir(fs: float, oversample: int) -> np.ndarray:
    """Linear-phase anti-alias FIR at the stored rate: 80 dB, band edges 0.453 fs and 0.547 fs."""
    nyquist = 0.5 * oversample * fs
    numtaps, beta = scipy.signal.kaiserord(80.0, 0.094 * fs / nyquist)
    numtaps |= 1  # odd: an integer group delay
    taps = scipy.signal.firwin(numtaps, 0.5 * fs, window=("kaiser", beta), fs=oversample * fs)
    # a half-band filter when oversample = 2: every other tap is zero in theory; make it exact
    taps[np.abs(taps) < 1e-12 * taps.max()] = 0.0
    return taps


@dataclass(frozen=True)
class _Plan:
    """Everything one kernel run needs, prepared in Python."""
    system: GearSystem
    faults: tuple
    params: np.ndarray
    table: np.ndarray
    q0: np.ndarray
    v0: np.ndarray
    t0: float         # integration start [s]; the record starts at start_time
    dt: float
    n_sub: int
    n_skip: int       # stored samples before the record's filter window
    n_store: int      # stored samples in total
    n_out: int
    oversample: int
    fir: np.ndarray | None
    fs: float
    start_time: float
    speed: np.ndarray         # (n_store, 2) shaft-angle nodes (``_kernels.shaft_angle``), or (0, 2)
    pinion_angle: np.ndarray  # (n_out,) pinion angle of the output samples [rad]


def _plan(system, duration, faults, fs, settle, stiffness, time_step, anti_alias,
          initial_state, speed_ratio=None) -> _Plan:
    if not isinstance(system, GearSystem):
        raise GearDesignError(f"system must be a GearSystem; got {type(system).__name__}")
    duration = require_in_range("duration", duration, 0.0, 3600.0, low_open=True)
    fs = require_in_range("fs", fs, 0.0, 1e8, low_open=True)
    anti_alias = require_bool("anti_alias", anti_alias)
    if round(duration * fs) < 1:
        raise GearDesignError(f"duration must be >= 1 / fs = {1.0 / fs:.4g} s (one sample at fs = "
                              f"{fs:g} Hz); got {duration!r}")
    if settle is not None:
        settle = require_in_range("settle", settle, 0.0, 3600.0)
    _require_run_memory(system, duration, settle, fs, anti_alias)
    stiffness, faults = _record_for(system, faults, stiffness)
    table, period = mesh_table(stiffness, system.pair)
    errors, repeat = _errors_and_repeat(system, stiffness)
    if repeat > 1:  # the errors repeat over more revolutions than the record: tile it
        table, period = np.tile(table, (1, repeat)), period * repeat
    k_max, k_mean = float(table[0].max()), float(table[0].mean())
    _require_load(system, k_mean)
    c_mesh = system.mesh_damping(k_mean)
    params = _pack_params(system, c_mesh, period)

    omega_max = 2.0 * math.pi * system.natural_frequencies_hz(k_max)[-1]
    oversample = OVERSAMPLE if anti_alias else 1
    store_interval = 1.0 / (oversample * fs)
    if time_step is None:
        target = STEP_OMEGA / omega_max
    else:
        target = require_positive("time_step", time_step)
        if omega_max * target > STABLE_OMEGA:
            raise GearDesignError(
                f"time_step must be in (0, {STABLE_OMEGA / omega_max:.4g}] s for this system "
                f"(highest natural frequency {omega_max / (2 * math.pi):.5g} Hz at the maximum "
                f"mesh stiffness, RK4 stability); got {time_step!r}")
    steps = store_interval / target
    if steps > MAX_STEPS_PER_SAMPLE:  # also keeps the step count an integer that fits
        if time_step is None:
            raise GearDesignError(
                f"fs must be >= {1.0 / (oversample * target * MAX_STEPS_PER_SAMPLE):.4g} Hz for "
                f"this system: one stored sample would span {steps:.3g} integration steps of "
                f"{target:.3g} s (at most {MAX_STEPS_PER_SAMPLE:.0e}); got {fs!r}")
        raise GearDesignError(
            f"time_step must be >= {store_interval / MAX_STEPS_PER_SAMPLE:.4g} s at fs = {fs:g} Hz "
            f"(at most {MAX_STEPS_PER_SAMPLE:.0e} steps per stored sample); got {time_step!r}")
    n_sub = max(1, math.ceil(steps * (1.0 - 1e-12)))
    dt = store_interval / n_sub

    if settle is None:
        settle = _default_settle(system, k_mean, c_mesh)
    settle = require_in_range("settle", settle, 0.0, 3600.0)
    fir = _fir(fs, oversample) if anti_alias else None
    half = 0 if fir is None else fir.size // 2
    n_out = max(1, round(duration * fs))
    # the record's first sample falls exactly at t = settle: the run starts at t0 in
    # (-store_interval, 0] (or earlier, to give the filter its history)
    n_lead = max(math.ceil(settle / store_interval * (1.0 - 1e-12)), half)
    n_skip = n_lead - half
    n_store = n_skip + oversample * (n_out - 1) + 1 + 2 * half
    start_time = settle
    t0 = settle - n_lead * store_interval

    if initial_state is None:
        q0, v0 = _static_state(system, table[:4, 0]), np.zeros(6)
    else:
        state = require_finite_array("initial_state", initial_state, ndim=2)
        if state.shape != (2, 6):
            raise GearDesignError(f"initial_state must be (2, 6) [displacement; velocity]; got "
                                  f"shape {state.shape}")
        q0, v0 = state[0].copy(), state[1].copy()
    kernel_table = np.ascontiguousarray(table.T)  # angle-major: one angle per cache line
    if system.contact == "extended":
        from geardyn.dynamics.pair_table import pair_table, static_state_extended

        kernel_table, entries = pair_table(stiffness, system.pair, kernel_table,
                                           errors=errors, repeat=repeat)
        for index, value in entries.items():
            params[index] = value
        if initial_state is None:
            q0 = static_state_extended(system, params, kernel_table, q0)
    record_time = start_time + np.arange(n_out) / fs
    if speed_ratio is None:
        speed = np.zeros((0, 2))
        pinion_angle = system.omega_pinion * record_time
    else:
        node_time = t0 + np.arange(n_store) * store_interval
        angle, rate = _shaft_angle(speed_ratio, record_time, node_time, start_time)
        speed = np.ascontiguousarray(np.stack([system.omega_pinion * angle,
                                               system.omega_pinion * store_interval * rate], -1))
        pinion_angle = system.omega_pinion * _shaft_angle(speed_ratio, record_time, record_time,
                                                          start_time)[0]
        params[K.P_SPEED_T0], params[K.P_SPEED_RATE] = t0, 1.0 / store_interval
    return _Plan(system, faults, params, kernel_table, q0, v0, t0, dt, n_sub, n_skip, n_store,
                 n_out, oversample, fir, fs, start_time, speed, pinion_angle)


MAX_SPEED_RATIO = 10.0


def _shaft_angle(speed_ratio, record_time, t, start_time):
    r"""Integrated speed ratio: (angle / omega_0 [s], ratio [-]) at the times ``t`` [s].

    The ratio r = omega / omega_0 given per output sample (``record_time``) is read between
    the samples by a monotone C1 cubic (PCHIP: no overshoot, so it stays positive) and held at
    its first and last values before and after the record (the settling time runs at r[0]).
    The angle is its exact integral, theta(t) = omega_0 [t_s + int_{t_s}^t r dt'], so that the
    record still starts at the nominal angle omega_0 t_s of the settle t_s (whole revolutions
    by default).
    """
    n_out = record_time.size
    r = require_finite_array("speed_ratio", speed_ratio, ndim=1)
    if r.shape != (n_out,):
        raise GearDesignError(f"speed_ratio must hold one value per output sample "
                              f"(round(duration * fs) = {n_out}); got shape {r.shape}")
    if r.min() <= 0.0 or r.max() > MAX_SPEED_RATIO:
        raise GearDesignError(f"speed_ratio must be in (0, {MAX_SPEED_RATIO:g}] (the pinion speed "
                              f"over its nominal value; the drive flank must stay loaded forward);"
                              f" got min {float(r.min())!r}, max {float(r.max())!r}")
    first, last = record_time[0], record_time[-1]
    before = np.minimum(t - first, 0.0)
    after = np.maximum(t - last, 0.0)
    if n_out == 1:
        return start_time + r[0] * (before + after), np.full(t.shape, r[0])
    import scipy.interpolate

    ratio = scipy.interpolate.PchipInterpolator(record_time, r, extrapolate=False)
    inside = np.clip(t, first, last)
    angle = start_time + ratio.antiderivative()(inside) + r[0] * before + r[-1] * after
    return angle, ratio(inside)


def _require_run_memory(system: GearSystem, duration: float, settle, fs: float,
                        anti_alias: bool) -> None:
    """Refuse a run whose stored states cannot fit, before any stiffness or table is made.

    The default settle is at most MAX_SETTLE plus one revolution, so that bound is used for it.
    """
    oversample = OVERSAMPLE if anti_alias else 1
    lead = MAX_SETTLE + 1.0 / system.pinion_rotation_hz if settle is None else settle
    n_store = (duration + lead) * oversample * fs + 1000.0  # + the FIR's history (< 1000)
    names = {"duration": duration, "fs": fs} if settle is None else {
        "duration": duration, "settle": settle, "fs": fs}
    require_memory("simulate", n_store * _BYTES_PER_STORED_SAMPLE, names,
                   f"{n_store:.3g} stored states = (settle + duration) x {oversample} x fs")


def _require_load(system: GearSystem, k_mean: float) -> None:
    """Refuse a torque whose static mesh deflection y = T_p / (r_bp k_mean) exceeds 5 % of the
    module: the linear elastic tooth of the stiffness model is then far outside its range, and
    a steel tooth has broken long before (a nominal root stress F_t Y_FS / (b m) of 500 MPa,
    about the ISO 6336-3 limit of case-hardened steel, with Y_FS = 4.4 for 23 teeth, deflects
    the reference pair by 12 um = 0.6 % of its module; 5 % allows 875 N m there)."""
    limit = MAX_DEFLECTION_MODULES * system.pair.pinion.module * k_mean * system.pinion_base_radius
    if system.pinion_torque > limit:
        raise GearDesignError(
            f"pinion_torque must be in [0, {limit:.4g}] N m for this pair (static mesh deflection "
            f"<= {MAX_DEFLECTION_MODULES:g} x module = "
            f"{MAX_DEFLECTION_MODULES * system.pair.pinion.module:.3g} m at the mean mesh "
            f"stiffness {k_mean:.4g} N/m); got {system.pinion_torque!r}")


def _errors_and_repeat(system: GearSystem, stiffness: Any) -> tuple[Any, int]:
    """The system's gear errors (None when absent or zero) and how many times the mesh record
    must be repeated to span their period (``GearErrors.period_revolutions``)."""
    errors = system.errors
    if errors is None or errors.is_zero:
        return None, 1
    revolutions = int(stiffness.revolutions)
    need = math.lcm(revolutions, errors.period_revolutions(system.pair))
    return errors, need // revolutions


def _default_settle(system: GearSystem, k_mean: float, c_mesh: float) -> float:
    """60 dB decay of the slowest linear mode, in whole pinion revolutions (at least one).

    An (almost) undamped mode would need forever: the settle is then capped at MAX_SETTLE
    with a warning, since the start-up transient will remain in the record.
    """
    decay = system.decay_rates(k_mean, c_mesh)
    slowest = max(float(decay.min()), 0.0)
    t_settle = SETTLE_DECAY / slowest if slowest > SETTLE_DECAY / MAX_SETTLE else MAX_SETTLE
    if t_settle >= MAX_SETTLE:
        warnings.warn(f"the slowest mode of this system decays by 60 dB only after "
                      f"{SETTLE_DECAY / slowest if slowest > 0 else math.inf:.3g} s; settle "
                      f"capped at {MAX_SETTLE:g} s (pass settle, or add damping)",
                      GearDesignWarning, stacklevel=4)
    rev = 1.0 / system.pinion_rotation_hz  # the record starts at pinion angle 0 (whole turns)
    if rev > 3600.0:
        raise GearDesignError(
            f"settle must be given for pinion_speed_rpm = {system.pinion_speed_rpm:g}: the default "
            f"(whole pinion revolutions) would be {rev:.3g} s, above 3600 s; got settle=None")
    return max(1, math.ceil(t_settle / rev * (1.0 - 1e-12))) * rev


def _raise_if_diverged(status, plan: _Plan):
    if status[0] != 0:
        sample, dof = int(status[1]), int(status[2])
        t = plan.t0 + sample * plan.n_sub * plan.dt
        # t counts from the start of the settling run; the record's t = 0 is t = start_time
        if t < plan.start_time:
            when = (f"during settling, at t = {t:.6g} s (the run starts at t = {plan.t0:.6g} s, "
                    f"the record at t = {plan.start_time:.6g} s)")
        else:
            when = (f"at t = {t - plan.start_time:.6g} s of the record (after "
                    f"{plan.start_time:.6g} s of settling)")
        raise SimulationDivergedError(
            f"the integration diverged in {DOF_NAMES[dof]} {when} (stored sample {sample}, "
            f"step {plan.dt:.4g} s): the state left the finite range (|q| < 1 m or rad). "
            "Check the time step and the system parameters; if the teeth separated (missing "
            "tooth, deep crack), give GearSystem.backlash so that the back flanks stop the "
            "rebound")


def _allocate(n_runs, n_store):
    return (np.empty((n_runs, 6, n_store)), np.empty((n_runs, 6, n_store)),
            np.empty((n_runs, 6, n_store)), np.empty((n_runs, n_store)),
            np.empty((n_runs, n_store), dtype=np.bool_))


def _finish(plan: _Plan, q, v, a, force, loss) -> Response:
    """Point-sample the mesh force and the contact flag; the filtering of the state is lazy."""
    start = plan.n_skip
    q, v, a = q[:, start:], v[:, start:], a[:, start:]
    force, loss = force[start:], loss[start:]
    step = plan.oversample
    half = 0 if plan.fir is None else plan.fir.size // 2
    centre = half + step * np.arange(plan.n_out)
    force_out = force[centre]
    cum = np.concatenate([[0], np.cumsum(loss)])
    loss_out = (cum[centre + 1] - cum[np.maximum(centre + 1 - step, 0)]) > 0
    return Response(time=np.arange(plan.n_out) / plan.fs, mesh_force=force_out,
                    contact_loss=loss_out, fs=plan.fs, system=plan.system, faults=plan.faults,
                    start_time=plan.start_time, time_step=plan.dt,
                    pinion_angle=plan.pinion_angle, _channels=_Channels(plan, q, v, a))


# --------------------------------------------------------------------------------------------
# public API
# --------------------------------------------------------------------------------------------
def simulate(system: GearSystem, duration: float, faults=(), fs: float = 51200.0,
             settle: float | None = None, stiffness: Any = None, *,
             time_step: float | None = None, anti_alias: bool = True,
             initial_state: Any = None, speed_ratio: Any = None) -> Response:
    r"""Vibration of the gear pair over ``duration`` seconds, sampled at ``fs``.

    Parameters
    ----------
    system : GearSystem
    duration : float
        Length of the returned record [s], in (0, 3600].
    faults : fault spec or sequence of fault specs
        ``RootCrack``, ``SurfacePit``, ``MissingTooth`` (None: none); used when ``stiffness``
        is None (``geardyn.mesh_stiffness`` over 1 revolution, or the hunting period for a
        gear fault).
    fs : float
        Output sampling rate [Hz]. Default 51.2 kHz (the seed's accelerometer).
    settle : float, optional
        Time integrated and discarded before the record [s]. Default: until the slowest linear
        mode has decayed by 60 dB, rounded up to whole pinion revolutions so that the record
        starts at pinion angle 0 (tooth 0 entering the mesh).
    stiffness : MeshStiffness, optional
        A precomputed mesh record (``angle``, ``total``, ``pair_stiffness``, ``pair_position``,
        ``revolutions``), e.g. to reuse one record for many systems. It must be of
        ``system.pair``; ``faults``, if given too, must be the record's own (the response is
        labelled with the record's faults, so other faults are refused rather than ignored);
        a record with a gear-tooth fault must span whole hunting periods.
    time_step : float, optional
        Integration step [s]; default omega_max dt = 0.5. It is shortened to an integer number
        of steps per stored sample; a step with omega_max dt > 2 is refused (GearDesignError).
    anti_alias : bool
        Low-pass (DAQ-like FIR) before decimating to fs (default). False returns point samples
        of the integrated state, stored directly at fs.
    initial_state : array (2, 6), optional
        Displacement and velocity at the start of the run (t = 0, or up to one stored sample
        and the filter's half length earlier); default: the static deflection at rest
        (``static_deflection``), which shortens the transient.
    speed_ratio : array (n,), optional
        Instantaneous pinion speed over its nominal value, omega(t) / omega_0, at each output
        sample (n = round(duration * fs)), each in (0, 10]. The mesh table is read at the
        integrated shaft angle theta(t) = omega_0 [settle + int_settle^t r dt'], with r read
        between the samples by a monotone C1 cubic and held at r[0] through the settling time
        (``Response.pinion_angle`` gives theta per sample). The speed is imposed (a rigid-body
        motion that the mass-orthogonal projection keeps out of the vibration); the torques,
        the mesh damping and the default settle and step stay those of ``system``. Default:
        constant nominal speed.

    Returns
    -------
    Response

    Raises
    ------
    GearDesignError
        Bad input; ``SimulationDivergedError`` (a subclass) when the state becomes non-finite.
    """
    plan = _plan(system, duration, faults, fs, settle, stiffness, time_step, anti_alias,
                 initial_state, speed_ratio)
    q, v, a, force, loss = (x[0] for x in _allocate(1, plan.n_store))
    status = K.integrate(plan.q0, plan.v0, plan.t0, plan.dt, plan.n_sub, plan.n_store, plan.params,
                         plan.table, plan.table.shape[0], plan.speed, q, v, a, force, loss)
    _raise_if_diverged(status, plan)
    return _finish(plan, q, v, a, force, loss)


def simulate_batch(systems, duration: float, faults=(), fs: float = 51200.0,
                   settle: float | None = None, stiffness: Any = None, *,
                   anti_alias: bool = True, workers: int | None = None) -> list[Response]:
    """Run many systems in one call, in parallel threads (numba ``prange``) over all cores.

    Parameters
    ----------
    systems : sequence of GearSystem
    duration, fs, settle, anti_alias
        As in ``simulate``, common to all runs.
    faults : tuple of faults, or a sequence of such tuples (one per system)
    stiffness : MeshStiffness, or a sequence (one per system), optional
        Records computed once and reused (mesh records are computed per distinct
        (pair, faults) otherwise).
    workers : int, optional
        Threads; default all cores (``numba.config.NUMBA_NUM_THREADS``).

    Returns
    -------
    list of Response, in the order of ``systems``.

    Notes
    -----
    Memory: each run stores 18 rows at 2 fs through its settling time (about 30 MB per
    signal-second), and the responses keep them (views of one batch array) for their lazy
    anti-alias filter; split very large batches.
    """
    systems = list(systems)
    if not systems:
        raise GearDesignError("systems must hold at least one GearSystem; got an empty sequence")
    n = len(systems)
    per_run_faults = _per_run("faults", faults, n, is_single=lambda f: len(f) == 0 or
                              not isinstance(next(iter(f)), (tuple, list)))
    per_run_stiffness = _per_run("stiffness", stiffness, n,
                                 is_single=lambda s: not isinstance(s, (tuple, list)))
    cache: dict = {}
    plans = []
    runs = zip(systems, per_run_faults, per_run_stiffness, strict=True)
    for system, run_faults, run_stiffness in runs:
        run_faults = tuple(run_faults)
        if run_stiffness is None and isinstance(system, GearSystem):
            key = (system.pair, run_faults, fault_period_revolutions(system.pair, run_faults))
            if key not in cache:
                cache[key] = _compute_stiffness(system, run_faults)
            run_stiffness = cache[key]
        plans.append(_plan(system, duration, run_faults, fs, settle, run_stiffness, None,
                           anti_alias, None))
    n_store = np.array([p.n_store for p in plans], dtype=np.int64)
    n_table = np.array([p.table.shape[0] for p in plans], dtype=np.int64)
    tables = np.zeros((n, n_table.max(), plans[0].table.shape[1]))
    for i, p in enumerate(plans):
        tables[i, : n_table[i]] = p.table
    q, v, a, force, loss = _allocate(n, int(n_store.max()))
    most = numba.config.NUMBA_NUM_THREADS  # type: ignore[attr-defined]  # set at numba import
    threads = most if workers is None else int(require_in_range("workers", workers, 1, most))
    previous = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        status = K.integrate_batch(
            np.array([p.q0 for p in plans]), np.array([p.v0 for p in plans]),
            np.array([p.t0 for p in plans]),
            np.array([p.dt for p in plans]), np.array([p.n_sub for p in plans], dtype=np.int64),
            n_store, np.array([p.params for p in plans]), tables, n_table, np.zeros((0, 2)), q, v,
            a, force, loss)
    finally:
        numba.set_num_threads(previous)
    out = []
    for i, p in enumerate(plans):
        _raise_if_diverged(status[i], p)
        m = p.n_store
        out.append(_finish(p, q[i, :, :m], v[i, :, :m], a[i, :, :m], force[i, :m], loss[i, :m]))
    return out


def _per_run(name, value, n, is_single):
    if value is None or is_single(value):
        return [value if value is not None else () if name == "faults" else None] * n
    value = list(value)
    if len(value) != n:
        raise GearDesignError(f"{name} must be one value or one per system ({n}); got {len(value)}")
    return value
