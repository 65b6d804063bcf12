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
4. At constant speed the model is periodic with the mesh table's period P, and so is its
   response once the start-up transient has decayed: the settle and two periods are
   integrated on a grid with the same steps in every mesh period, and when the second period
   repeats the first (what is left of the transient below ``PERIODIC_TOLERANCE`` of every
   DOF's motion) the record is read from it (``steady_state``: the DAQ filter harmonic by
   harmonic, the point samples from the interpolated state); otherwise, and for records of
   fewer than ``MIN_PERIODS`` periods after the settle, the whole record is integrated
   (``periodic=False`` always).
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn._validate import (
    require_bool,
    require_choice,
    require_finite_array,
    require_in_range,
    require_memory,
    require_positive,
)
from geardyn.dynamics import _integrate as KI
from geardyn.dynamics import _kernels as K
from geardyn.dynamics.mesh_plan import mesh_plan, mesh_table, static_state
from geardyn.dynamics.model import DOF_NAMES, GearSystem
from geardyn.dynamics.response import Response, _Channels
from geardyn.dynamics.steady_state import SteadyChannels, periods_agree
from geardyn.faults import as_faults, fault_period_revolutions

__all__ = ["Response", "SimulationDivergedError", "check_load", "mesh_table", "simulate",
           "simulate_batch", "static_deflection"]

STEP_OMEGA = 0.5        # omega_max * dt for the default step
STABLE_OMEGA = 2.0      # largest omega_max * dt accepted for a user step (RK4 limit ~2.83)
OVERSAMPLE = 2          # stored rate / fs when anti-aliasing
SETTLE_DECAY = math.log(1e3)  # settle until the slowest mode has decayed by 60 dB
MAX_SETTLE = 1.0        # [s] cap of the default settle
MAX_STEPS_PER_SAMPLE = 1e6  # integration steps per stored sample
PERIODIC_TOLERANCE = 1e-4  # transient left after two periods / the DOF's range
MIN_PERIODS = 3         # record periods after the settle below which tiling saves nothing
MAX_DEFLECTION_MODULES = 0.05  # static mesh deflection / module accepted (see check_load)
# q, v, a (6 rows each) and the mesh force as float64, the contact flag as one byte
_BYTES_PER_STORED_SAMPLE = 19 * 8 + 1


class SimulationDivergedError(GearDesignError):
    """The integration produced a non-finite or runaway state (names the DOF and the time).

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.dynamics import SimulationDivergedError
    >>> issubclass(SimulationDivergedError, geardyn.GearDesignError)
    True
    """


def static_deflection(system: GearSystem, stiffness: Any = None,
                      faults: Any = ()) -> np.ndarray:
    """Static deflection (6,) [m, rad] at pinion angle 0, the default initial state of ``simulate``.

    In contact, y = T_p / (R_p k(0)) when friction is zero (the static transmission error) in
    the geometric model; the extended model adds the pairs whose corner gap y closes.

    Parameters
    ----------
    system : GearSystem
        The system.
    stiffness : MeshStiffness, optional
        Its mesh stiffness record (computed from the pair and ``faults`` if not given).
    faults : sequence of fault specs, optional
        The faults (must be those of ``stiffness`` when both are given).

    Returns
    -------
    ndarray, shape (6,)
        Displacements in the order of ``DOF_NAMES`` [m, m, rad, m, m, rad].

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.dynamics import DOF_NAMES, static_deflection
    >>> system = geardyn.reference_system()
    >>> q = static_deflection(system)
    >>> r_p, r_g = system.pinion_base_radius, system.gear_base_radius
    >>> y = q[1] - q[4] + r_p * q[2] - r_g * q[5]   # mesh compression along the line of action
    >>> bool(0.5e-6 < y < 5e-6)   # about T / (R_p k) = 20 / (0.0216 x 4e8) m
    True
    """
    stiffness, faults = _record_for(system, faults, stiffness)
    mesh, kernel_table = _mesh(system, stiffness)
    params = K.pack_params(system, system.mesh_damping(mesh.k_mean), mesh.period, mesh.layout)
    return static_state(system, mesh, params, kernel_table)


def _mesh(system: GearSystem, stiffness: Any) -> tuple[Any, np.ndarray]:
    """The record's mesh plan (cached on it) and the kernel table with the system's gear
    errors written into each pair's gap curve (the plan's own table when there are none)."""
    errors = system.errors
    if errors is None or errors.is_zero:
        mesh = mesh_plan(stiffness, system.pair, system.contact)
        return mesh, mesh.kernel_table
    from geardyn.dynamics.pair_table import with_errors

    # the errors' period may be longer than the record's: the record is tiled to span it
    revolutions = int(stiffness.revolutions)
    repeat = math.lcm(revolutions, errors.period_revolutions(system.pair)) // revolutions
    mesh = mesh_plan(stiffness, system.pair, system.contact, per_pair=True, repeat=repeat)
    assert mesh.curves is not None  # a per-pair plan of the extended model (GearSystem checks)
    return mesh, with_errors(mesh.kernel_table, mesh.curves, errors, system.pair)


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
    return _fir_taps(float(fs), int(oversample)).copy()


@functools.lru_cache(maxsize=16)
def _fir_taps(fs: float, oversample: int) -> np.ndarray:
    """``_fir`` once per rate (a dataset asks for the same taps at every sample).

    Kaiser's window design (Kaiser 1974; the formulas of ``scipy.signal.kaiserord`` and
    ``firwin``, to 1e-15 of the peak tap: tests/dynamics/test_simulate.py): beta = 0.1102 (A -
    8.7) for A = 80 dB, the length for the transition width, the ideal low-pass at fs/2 times
    the window, scaled to unit gain at DC. Written out so that a simulation does not import
    scipy.signal (seconds of a dataset worker's start-up on a loaded host).
    """
    nyquist = 0.5 * oversample * fs
    attenuation = 80.0
    width = 0.094 * fs / nyquist  # transition band over the stored Nyquist frequency
    beta = 0.1102 * (attenuation - 8.7)
    numtaps = math.ceil((attenuation - 7.95) / 2.285 / (math.pi * width) + 1.0)
    numtaps |= 1  # odd: an integer group delay
    cutoff = 0.5 * fs / nyquist
    m = np.arange(numtaps) - 0.5 * (numtaps - 1)
    taps = cutoff * np.sinc(cutoff * m) * np.kaiser(numtaps, beta)
    taps /= taps.sum()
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
    slowest_decay: float      # decay rate of the slowest linear mode [1/s] (>= 0)
    step_bound: float         # [s] the steady state's step bound: time_step, else dt
    settle_given: bool        # the settle was the caller's (its record keeps what it holds)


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
    mesh, kernel_table = _mesh(system, stiffness)  # the plan once per record (cached on it)
    k_max, k_mean = mesh.k_max, mesh.k_mean
    check_load(system, k_mean)
    c_mesh = system.mesh_damping(k_mean)
    params = K.pack_params(system, c_mesh, mesh.period, mesh.layout)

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

    slowest_decay = max(float(system.decay_rates(k_mean, c_mesh).min()), 0.0)
    settle_given = settle is not None
    if settle is None:
        settle = _default_settle(system, slowest_decay)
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
        q0, v0 = static_state(system, mesh, params, kernel_table), np.zeros(6)
    else:
        state = require_finite_array("initial_state", initial_state, ndim=2)
        if state.shape != (2, 6):
            raise GearDesignError(f"initial_state must be (2, 6) [displacement; velocity]; got "
                                  f"shape {state.shape}")
        q0, v0 = state[0].copy(), state[1].copy()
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
                 n_out, oversample, fir, fs, start_time, speed, pinion_angle, slowest_decay,
                 dt if time_step is None else target, settle_given)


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


def check_load(system: GearSystem, k_mean: float) -> None:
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


def _default_settle(system: GearSystem, slowest: float) -> float:
    """60 dB decay of the slowest linear mode (decay rate ``slowest`` [1/s]), in whole pinion
    revolutions (at least one).

    An (almost) undamped mode would need forever: the settle is then capped at MAX_SETTLE
    with a warning, since the start-up transient will remain in the record.
    """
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


def _steady_state(kernel, plan: _Plan) -> Response | None:
    """The record from the periodic steady state (module notes, step 4), or None to integrate it.

    None when the run is not periodic in time (a speed profile), has no DAQ filter (point
    samples at fs), holds fewer than ``MIN_PERIODS`` table periods after the settle, diverges
    (the integration throughout then reports where), or when its first two periods after a
    settle given by the caller, or any two before the periods integrated outnumber the
    record's after the default settle, do not agree.
    """
    period = plan.params[K.P_PERIOD] / plan.params[K.P_OMEGA]
    if (plan.fir is None or plan.speed.shape[0] > 0 or period * plan.fs < 2.0
            or plan.n_out / plan.fs < MIN_PERIODS * period):
        return None
    # one grid from the start to two periods after the settle, the same whole number of steps
    # in every mesh period: the settle and the periods on the same steps compare the one
    # numerical orbit (RK4's error at a friction reversal depends on where the step falls),
    # and every tooth meshes on the same steps, so that the integration error repeats with
    # the mesh (as a healthy pair's motion does) instead of once per revolution, where it
    # would pose as shaft-order sidebands
    meshes = round(plan.params[K.P_PERIOD] / (2.0 * math.pi) * plan.system.pair.pinion.teeth)
    # steps per mesh period: the fewest within the step bound whose prime factors are at most
    # 11, which the read-out's FFTs over the period take in their fast passes (1200 rpm: 446 =
    # 2 x 223 became 448, +0.4 % steps; a 2-row FFT of the fine period 3.06 -> 1.44 ms)
    steps = meshes * _smooth(math.ceil(period / meshes / plan.step_bound * (1.0 - 1e-12)))
    step = period / steps
    lead = math.ceil(plan.start_time / step * (1.0 - 1e-12))
    n_stored = lead + 2 * steps + 1
    args = (plan.params, plan.table, plan.table.shape[0], plan.speed)
    q, v, a, force, loss = (x[0] for x in _allocate(1, n_stored))
    t_column0 = plan.start_time - lead * step  # time of the stored arrays' first column
    status = kernel(plan.q0, plan.v0, t_column0, step, 1, n_stored, *args, q, v, a, force, loss)
    # a transient decaying as exp(-sigma t) changes by the fraction 1 - exp(-sigma P) from one
    # period to the next: with the slowest mode's sigma, the change bounds what is left of it
    tolerance = PERIODIC_TOLERANCE * (1.0 - math.exp(-plan.slowest_decay * period))
    first = lead
    # Passing, the test bounds the transient left at the start of the first period compared,
    # so two periods right after the settle agreeing make the whole record the steady state.
    # With the default settle (60 dB of the slowest mode, in whole revolutions) one more period
    # at a time while the transient is still there (a settle of barely 60 dB, a DOF whose
    # start-up motion is large against its steady one), as long as the periods integrated stay
    # fewer than the record's; the first periods then differ from an integrated record by what
    # the settle left, which it accepts. A settle the caller gave keeps what it holds: a
    # start-up transient it lets into the record is integrated, not replaced.
    periods = 2
    while status[0] == 0 and not periods_agree(q, v, first, steps, tolerance, plan.params):
        periods += 1
        if plan.settle_given or periods > plan.n_out / plan.fs / period:
            return None
        end = first + 2 * steps
        more = [x[0] for x in _allocate(1, steps + 1)]
        status = kernel(q[:, end].copy(), v[:, end].copy(), t_column0 + end * step, step, 1,
                        steps + 1, *args, *more)
        # the last period and the new one (the new one's first column is the last's end):
        # shifted by whole periods, so the second still starts at the record's phase
        q, v, a, force, loss = (np.concatenate([old[..., first + steps:end], new], axis=-1)
                                for old, new in zip((q, v, a, force, loss), more, strict=True))
        t_column0 += (first + steps) * step
        first = 0
    if status[0] != 0:
        return None
    channels = SteadyChannels(q, v, a, loss, first, steps, step, plan)
    return Response(time=np.arange(plan.n_out) / plan.fs, fs=plan.fs, system=plan.system,
                    faults=plan.faults, start_time=plan.start_time, time_step=step,
                    pinion_angle=plan.pinion_angle,
                    _channels=channels, steady_state_period=period)


def _smooth(n: int) -> int:
    """The least integer >= n with no prime factor above 11: ``scipy.fft.next_fast_len`` for
    complex transforms, the radices pocketfft (numpy's FFT too) has fast passes for."""
    from scipy.fft import next_fast_len

    return int(next_fast_len(n, real=False))


def _finish(plan: _Plan, q, v, a, force, loss) -> Response:
    """The response of an integrated record: filtering and point sampling are lazy."""
    start = plan.n_skip
    channels = _Channels(plan, q[:, start:], v[:, start:], a[:, start:], force[start:],
                         loss[start:])
    return Response(time=np.arange(plan.n_out) / plan.fs, fs=plan.fs, system=plan.system,
                    faults=plan.faults, start_time=plan.start_time, time_step=plan.dt,
                    pinion_angle=plan.pinion_angle, _channels=channels)


# --------------------------------------------------------------------------------------------
# public API
# --------------------------------------------------------------------------------------------
INTEGRATORS = {"events": "integrate_events", "rk4": "integrate"}


def _integrator(name):
    """The kernel of an integrator name (looked up at call time: tests swap kernels)."""
    return getattr(KI, INTEGRATORS[require_choice("integrator", name, tuple(INTEGRATORS))])


def simulate(system: GearSystem, duration: float, faults: Any = (), fs: float = 51200.0,
             settle: float | None = None, stiffness: Any = None, *,
             time_step: float | None = None, anti_alias: bool = True,
             initial_state: Any = None, speed_ratio: Any = None,
             integrator: str = "events", periodic: bool = True) -> Response:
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
    integrator : {"events", "rk4"}
        "events" (default): RK4 with the friction reversals at the pitch point as step
        boundaries (``_kernels.integrate_events``), 2.6x more accurate than plain RK4 at the
        same step in the extended contact model and the same run in the geometric one (whose
        friction factors are smooth); "rk4": plain classical RK4 on the fixed step, the
        previous default, kept as the second path of the verification tests.
    periodic : bool
        True (default): at constant speed and with the DAQ filter, read the record from the
        periodic steady state once two periods after the settle agree (what is left of the
        start-up transient at most ``PERIODIC_TOLERANCE`` = 1e-4 of every DOF's motion; module
        notes, step 4; docs/dynamics.md), instead of integrating all of it: as accurate as the
        integration or more (its DAQ does not fold the content between fs and 2 fs) at a tenth
        of the steps for 1 s at 1800 rpm. A record that is not periodic yet, or has a
        ``speed_ratio``, or fewer than ``MIN_PERIODS`` periods after the settle, is integrated
        throughout; so is one whose ``settle`` lets a start-up transient into the record (its
        first two periods differ). ``Response.steady_state_period`` says which. False: always
        integrate.

    Returns
    -------
    Response

    Raises
    ------
    GearDesignError
        Bad input; ``SimulationDivergedError`` (a subclass) when the state becomes non-finite.

    Examples
    --------
    50 ms of the reference rig with the seed's root crack, sampled at 51.2 kHz after settling:

    >>> import numpy as np
    >>> import geardyn
    >>> crack = geardyn.RootCrack(gear="pinion", tooth=0, depth=1e-3, angle_deg=45.0, start=0.5)
    >>> response = geardyn.simulate(geardyn.reference_system(), duration=0.05, faults=[crack])
    >>> response.fs, response.signal().shape
    (51200.0, (2560,))
    >>> bool(np.all(response.mesh_force >= 0))   # teeth push, never pull
    True
    """
    kernel = _integrator(integrator)
    periodic = require_bool("periodic", periodic)
    plan = _plan(system, duration, faults, fs, settle, stiffness, time_step, anti_alias,
                 initial_state, speed_ratio)
    steady = _steady_state(kernel, plan) if periodic else None
    if steady is not None:
        return steady
    q, v, a, force, loss = (x[0] for x in _allocate(1, plan.n_store))
    status = kernel(plan.q0, plan.v0, plan.t0, plan.dt, plan.n_sub, plan.n_store, plan.params,
                    plan.table, plan.table.shape[0], plan.speed, q, v, a, force, loss)
    _raise_if_diverged(status, plan)
    return _finish(plan, q, v, a, force, loss)


def simulate_batch(systems: Any, duration: float, faults: Any = (), fs: float = 51200.0,
                   settle: float | None = None, stiffness: Any = None, *,
                   anti_alias: bool = True, workers: int | None = None,
                   integrator: str = "events", periodic: bool = True) -> list[Response]:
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
    integrator : {"events", "rk4"}
        As in ``simulate``.
    periodic : bool
        As in ``simulate``: the records that reach a periodic steady state are read from it
        (a tenth of the steps, in threads: the kernels release the GIL), the others
        integrated in the threads of one parallel kernel.

    Returns
    -------
    list of Response, in the order of ``systems``.

    Notes
    -----
    Memory: each run stores 18 rows at 2 fs through its settling time (about 30 MB per
    signal-second), and the responses keep them (views of one batch array) for their lazy
    anti-alias filter; split very large batches.

    Examples
    --------
    Several systems (here two speeds) integrated together:

    >>> import geardyn
    >>> systems = [geardyn.reference_system(pinion_speed_rpm=rpm) for rpm in (1200.0, 1800.0)]
    >>> responses = geardyn.simulate_batch(systems, duration=0.02)
    >>> [r.signal().size for r in responses]
    [1024, 1024]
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
    kernel = _integrator(integrator)
    periodic = require_bool("periodic", periodic)
    if workers is not None:  # checked before any run, whichever way the runs go
        most = numba.config.NUMBA_NUM_THREADS  # type: ignore[attr-defined]  # set at import
        require_in_range("workers", workers, 1, most)
    steady: list[Response | None] = (_steady_states(kernel, plans, workers) if periodic
                                     else [None] * n)
    integrated = [i for i, response in enumerate(steady) if response is None]
    if integrated:
        for i, response in zip(integrated, _integrate_batch([plans[i] for i in integrated],
                                                            workers, kernel), strict=True):
            steady[i] = response
    return steady  # type: ignore[return-value]  # every None was replaced


def _steady_states(kernel, plans: list, workers: int | None) -> list[Response | None]:
    """``_steady_state`` of every plan, in threads: its kernels release the GIL (nogil), so
    the integration of the periods, the check and the read-out run on all cores."""
    from concurrent.futures import ThreadPoolExecutor

    threads = min(len(plans), workers or numba.config.NUMBA_NUM_THREADS)  # type: ignore[attr-defined]
    if threads <= 1:
        return [_steady_state(kernel, p) for p in plans]
    with ThreadPoolExecutor(max_workers=threads) as pool:
        return list(pool.map(lambda p: _steady_state(kernel, p), plans))


def _integrate_batch(plans: list, workers: int | None, kernel) -> list[Response]:
    """Integrate the plans' records in parallel threads (``integrate_batch``)."""
    n = len(plans)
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
        status = KI.integrate_batch(
            np.array([p.q0 for p in plans]), np.array([p.v0 for p in plans]),
            np.array([p.t0 for p in plans]),
            np.array([p.dt for p in plans]), np.array([p.n_sub for p in plans], dtype=np.int64),
            n_store, np.array([p.params for p in plans]), tables, n_table, np.zeros((0, 2)),
            kernel is KI.integrate_events, q, v, a, force, loss)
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
