r"""The periodic steady state of a run: periods integrated, the record derived from one.

At constant speed the 6-DOF model is periodic in time with the mesh table's period P (the
record's revolutions at the nominal speed), so once the start-up transient has decayed its
response repeats every P. ``simulate(periodic=True)`` integrates the settle and two periods on
a grid with the same whole number of steps in every mesh period, adds periods while the last
two differ (``periods_agree``), and derives the whole record from the last one:

- a DAQ-filtered row (``SteadyChannels``): its samples over the period are a periodic sequence,
  so the DAQ's FIR acts on each harmonic m / P as its frequency response H(m / P) (zero-phase,
  read off the taps at the stored rate). The filtered period is made ``FINE`` = 4x finer than
  the steps (16 fs) by zero-padding its spectrum, and read at the output times
  t_n = n / fs mod P by 6-point Lagrange interpolation: the filtered signal has no content above
  0.547 fs (80 dB down), so the interpolation error is below 3e-7 of a line at fs / 2 (error
  constant 4.9e-3 (2 pi f h)^6, h the grid step) and 1e-11 at 5 kHz. This is the DAQ of the
  integrated path (state stored at 2 fs, FIR, decimation) without its folding of the content
  between fs and 2 fs; the accelerations are the velocity's derivative harmonic by harmonic
  (``SteadyChannels``).
- the mesh force and the contact flag (point samples, ``steady_samples``): the right-hand side's
  mesh part at the state interpolated to t_n by the quintic Hermite interpolant of the
  displacement through (q, v, a) at the two steps around its phase (errors O(h^6) in q, O(h^5) in
  v where the motion is smooth).

Both give the record the integration gives once the transient has gone: the check bounds what
is left of it (``simulate.PERIODIC_TOLERANCE``); docs/dynamics.md has the accuracy measured.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from geardyn.dynamics._kernels import (
    CONTACT_LOST,
    MAX_PAIRS,
    P_OMEGA,
    P_R_G,
    P_R_P,
    accel_any,
    mesh_force,
    mesh_pairs,
    most_pairs,
    node_table,
)

__all__ = ["SteadyChannels", "periods_agree", "steady_samples"]

FIR_CUT = 0.6  # [fs] harmonics above are dropped: the DAQ FIR is 80 dB down from 0.547 fs
FINE = 4  # points of the filtered period per step (16 fs): the read-out's grid (module notes)


@njit(cache=True, nogil=True)
def periods_agree(q, v, first, steps, tolerance, params):
    """True when the second of two integrated periods repeats the first.

    ``q``, ``v`` (6, n) hold the states at the steps of two periods from column ``first``.
    Every DOF is compared in metres of motion (rotations times their base radius): the largest
    difference between the periods, of the displacement and separately of the velocity, must be
    at most ``tolerance`` times the DOF's range over the second period, or times that of the largest
    DOF / 1000 for a DOF that barely moves (a friction-free x DOF stays at rest).
    """
    scale = (1.0, 1.0, params[P_R_P], 1.0, 1.0, params[P_R_G])
    ranges = np.zeros((2, 6))
    deviations = np.zeros((2, 6))
    for part in range(2):
        for d in range(6):
            x = q[d] if part == 0 else v[d]
            lo = x[first + steps]
            hi = x[first + steps]
            worst = 0.0
            for i in range(first, first + steps + 1):
                later = x[i + steps]
                lo = min(lo, later)
                hi = max(hi, later)
                change = abs(later - x[i])
                if change > worst or change != change:  # a NaN stays: it fails below
                    worst = change
            ranges[part, d] = (hi - lo) * scale[d]
            deviations[part, d] = worst * scale[d]
        largest = ranges[part].max()
        for d in range(6):
            if not deviations[part, d] <= tolerance * max(ranges[part, d], 1e-3 * largest):
                return False  # NaN fails too
    return True


@njit(cache=True, inline="always")
def _quintic(theta):
    """Quintic Hermite basis on [0, 1], values and derivatives per theta, for the data
    (p0, h p0', h^2 p0'', p1, h p1', h^2 p1'')."""
    t2 = theta * theta
    t3 = t2 * theta
    t4 = t3 * theta
    t5 = t4 * theta
    value = (1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5, theta - 6.0 * t3 + 8.0 * t4 - 3.0 * t5,
             0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5), 10.0 * t3 - 15.0 * t4 + 6.0 * t5,
             -4.0 * t3 + 7.0 * t4 - 3.0 * t5, 0.5 * (t3 - 2.0 * t4 + t5))
    slope = (-30.0 * t2 + 60.0 * t3 - 30.0 * t4, 1.0 - 18.0 * t2 + 32.0 * t3 - 15.0 * t4,
             0.5 * (2.0 * theta - 9.0 * t2 + 12.0 * t3 - 5.0 * t4),
             30.0 * t2 - 60.0 * t3 + 30.0 * t4, -12.0 * t2 + 28.0 * t3 - 15.0 * t4,
             0.5 * (3.0 * t2 - 8.0 * t3 + 5.0 * t4))
    return value, slope


@njit(cache=True, inline="always")
def _interpolate(value, slope, bq, bv, ba, d, k, step):
    """(q, v) of DOF ``d`` between steps k and k + 1 from the basis of ``_quintic``."""
    h2 = step * step
    p0, s0, c0 = bq[d, k], step * bv[d, k], h2 * ba[d, k]
    p1, s1, c1 = bq[d, k + 1], step * bv[d, k + 1], h2 * ba[d, k + 1]
    x = (value[0] * p0 + value[1] * s0 + value[2] * c0
         + value[3] * p1 + value[4] * s1 + value[5] * c1)
    w = (slope[0] * p0 + slope[1] * s0 + slope[2] * c0
         + slope[3] * p1 + slope[4] * s1 + slope[5] * c1) / step
    return x, w


@njit(cache=True, nogil=True, fastmath={"contract"})
def steady_samples(bq, bv, ba, bloss, first, steps, step, n_out, fs, start_time, params,
                   table, n_table):
    """Mesh force [N] and contact-loss flag at the output samples, from the second period.

    ``bq``, ``bv``, ``ba`` (6, n) and ``bloss`` (n,) hold two periods of steps of length
    ``step`` [s] from column ``first``, at ``start_time`` [s] (output sample 0). Sample n at
    start_time + n / fs reads the second period at its phase; it is lost when no force acts
    there or at an evaluation of a step in the sampling interval before it (as ``simulate``'s
    point samples).
    """
    use_split = most_pairs(params, table) <= MAX_PAIRS
    nodes = node_table(params, table) if use_split else np.zeros((0, 8))
    r_p = params[P_R_P]
    r_g = params[P_R_G]
    omega = params[P_OMEGA]
    force_out = np.empty(n_out)
    loss_out = np.empty(n_out, dtype=np.bool_)
    per_sample = 1.0 / (fs * step)  # steps per output sample (< steps: period >= 2 / fs)
    wrapped = 0.0  # whole periods before sample n, in steps
    no_friction = (0.0,) * 12  # the force does not depend on the friction weights
    for n in range(n_out):
        t = n / fs
        phase = n * per_sample - wrapped
        if phase >= steps:
            wrapped += steps
            phase -= steps
        u = first + steps + phase  # in the second period
        k = min(int(u), first + 2 * steps - 1)
        value, slope = _quintic(u - k)
        x1, w1 = _interpolate(value, slope, bq, bv, ba, 1, k, step)
        x2, w2 = _interpolate(value, slope, bq, bv, ba, 2, k, step)
        x4, w4 = _interpolate(value, slope, bq, bv, ba, 4, k, step)
        x5, w5 = _interpolate(value, slope, bq, bv, ba, 5, k, step)
        angle = omega * (start_time + t)  # the table repeats every period
        if use_split:
            mesh = mesh_pairs(angle, params, table, n_table, nodes)
            force, _, _, _, state = mesh_force(
                x1 - x4 + r_p * x2 - r_g * x5, w1 - w4 + r_p * w2 - r_g * w5, mesh,
                no_friction, params)
        else:
            x0, w0 = _interpolate(value, slope, bq, bv, ba, 0, k, step)
            x3, w3 = _interpolate(value, slope, bq, bv, ba, 3, k, step)
            _, _, _, _, _, _, force, state = accel_any(
                angle, x0, x1, x2, x3, x4, x5, w0, w1, w2, w3, w4, w5, params, table, n_table,
                0.0)
        lost = state == CONTACT_LOST
        # the steps' flags cover their evaluations since the step before
        for i in range(int(math.floor(u - per_sample)) + 1, k + 2):
            lost = lost or bloss[i]
        force_out[n] = force
        loss_out[n] = lost
    return force_out, loss_out


@njit(cache=True, nogil=True)
def _read_periodic(fine, per_sample, out):
    """``out[r, j]``: the 6-point Lagrange interpolant of the periodic row ``fine[r]`` at grid
    position j ``per_sample`` (mod the row's length), nodes i - 2 .. i + 3 around its floor i.

    Weight a is prod_{b != a} (t - b + 2) / (a - b): the products of the other factors from
    the left and from the right over the constant denominators (-120, 24, -12, 12, -24, 120).
    ``per_sample`` must be below the row's length. The weights are recomputed per row rather
    than stored: a record-sized weight array costs more in fresh memory than the arithmetic.
    """
    n_grid = fine.shape[1]
    weight = (-1.0 / 120.0, 1.0 / 24.0, -1.0 / 12.0, 1.0 / 12.0, -1.0 / 24.0, 1.0 / 120.0)
    row = np.empty(n_grid + 5)  # the period with 2 nodes before and 3 after: no modulo
    for r in range(fine.shape[0]):
        row[2:n_grid + 2] = fine[r]
        row[:2] = fine[r, n_grid - 2:]
        row[n_grid + 2:] = fine[r, :3]
        wrapped = 0.0  # whole periods before sample j, in grid steps
        for j in range(out.shape[1]):
            u = j * per_sample - wrapped
            if u >= n_grid:  # per_sample < n_grid: at most one more period per sample
                wrapped += n_grid
                u -= n_grid
            i = min(int(u), n_grid - 1)
            t = u - i
            d0, d1, d2, d3, d4, d5 = t + 2.0, t + 1.0, t, t - 1.0, t - 2.0, t - 3.0
            left = (1.0, d0, d0 * d1, d0 * d1 * d2, d0 * d1 * d2 * d3, d0 * d1 * d2 * d3 * d4)
            right = (d1 * d2 * d3 * d4 * d5, d2 * d3 * d4 * d5, d3 * d4 * d5, d4 * d5, d5, 1.0)
            total = 0.0
            for a in range(6):
                total += left[a] * right[a] * weight[a] * row[i + a]
            out[r, j] = total
    return out


def zero_phase_response(taps: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """The zero-phase response sum_k h_k cos(k theta) of symmetric FIR ``taps`` (odd length,
    lags k from -K to K) at the angles ``theta`` [rad per tap].

    As sum_k c_k T_k(cos theta) (Chebyshev polynomials, c_0 = h_0, c_k = 2 h_k) by Clenshaw's
    recurrence: K vector steps over the angles instead of a table of cosines of every
    (angle, tap), 6-7x cheaper for the DAQ's 109 taps, equal to 4e-16.
    """
    half = taps.size // 2
    c = taps[half:].copy()
    c[1:] *= 2.0
    x = np.cos(theta)
    b1 = np.zeros_like(x)
    b2 = np.zeros_like(x)
    for ck in c[:0:-1]:
        b1, b2 = 2.0 * x * b1 - b2 + ck, b1
    return x * b1 - b2 + c[0]


def _samples_per_repeat(period: float, fs: float, n_out: int) -> int | None:
    """The fewest samples N < n_out / 2 that span a whole number of periods (to 1e-9 of a
    sample), or None."""
    per_period = period * fs
    for periods in range(1, int(n_out / 2 / per_period) + 1):
        samples = per_period * periods
        if abs(samples - round(samples)) < 1e-9 * max(1.0, samples):
            return round(samples)
    return None


class SteadyChannels:
    """The state rows of a periodic steady state at the output samples, filtered on demand.

    The interface of ``response._Channels`` (``row``, ``block``, ``bearing_force``,
    ``projected_bearing_force``, ``point_samples``), from the stored steps ``q``, ``v``, ``a``,
    ``loss`` of a run whose last two periods start at column ``first``
    (``simulate._steady_state``, for the ``plan``); ``raw`` is the last period on its own grid
    (6, steps) and ``decimate`` turns rows on that grid into DAQ-filtered rows at the output
    samples (module notes).

    The acceleration rows are the velocity's derivative, harmonic by harmonic: the stored
    accelerations are the right-hand side at the integrated state, whose error the stiff mesh
    spring multiplies by (2 pi 13 kHz)^2, and on a grid that repeats with the mesh that error
    repeats too and lands on the mesh harmonics (5 % of the pinion bearing's small first
    harmonic on the reference rig, against 1e-5 for i omega V).
    """

    QUANTITIES = ("displacement", "velocity", "acceleration")

    def __init__(self, q, v, a, loss, first, steps, step, plan):
        fir, oversample, fs, n_out = plan.fir, plan.oversample, plan.fs, plan.n_out
        period = steps * step
        self._raw = {name: rows[:, first + steps:first + 2 * steps]
                     for name, rows in zip(self.QUANTITIES, (q, v, a), strict=True)}
        self._samples_args = (q, v, a, loss, first, steps, step, n_out, fs, plan.start_time,
                              plan.params, plan.table, plan.table.shape[0])
        # the FIR's zero-phase response at the harmonics m / P, at the stored rate
        harmonics = np.arange(min(steps // 2, math.ceil(FIR_CUT * fs * period)) + 1)
        self._response = zero_phase_response(fir, harmonics * (
            2.0 * math.pi / (period * oversample * fs)))
        self._n_fine = FINE * steps
        self._per_sample = self._n_fine / (period * fs)  # grid steps per output sample
        self._steps = steps
        self._step = step
        self._n_out = n_out
        self._rows: dict = {}

    def point_samples(self) -> tuple[np.ndarray, np.ndarray]:
        """The mesh force and the contact flag at the output samples (``steady_samples``).

        When a whole number of periods spans a whole number N < n_out of samples (1800 rpm at
        51.2 kHz: 3 revolutions, 5120 samples), sample n + N meets the orbit at sample n's
        phase and the table at its angle plus whole periods: the first N are evaluated and
        repeated.
        """
        args = self._samples_args
        n_out, fs, period = args[7], args[8], self._steps * self._step
        repeat = _samples_per_repeat(period, fs, n_out)
        if repeat is None:
            return steady_samples(*args)
        shortened = list(args)
        shortened[7] = repeat  # n_out
        force, loss = steady_samples(*shortened)
        count = -(-n_out // repeat)
        return np.tile(force, count)[:n_out], np.tile(loss, count)[:n_out]

    def row(self, quantity: str, dof: int) -> np.ndarray:
        """One DOF's filtered record (n_out,)."""
        key = (quantity, dof)
        if key not in self._rows:
            if quantity == "acceleration":
                self._rows[key] = self._filter(self._acceleration_spectrum(dof))[0]
            else:
                self._rows[key] = self.decimate(self._raw[quantity][dof:dof + 1])[0]
        return self._rows[key]

    def _acceleration_spectrum(self, dof: int) -> np.ndarray:
        """The acceleration's harmonics (1, m): the velocity's times i omega_m (class notes)."""
        m = np.arange(self._response.size)
        spectrum = np.fft.rfft(self._raw["velocity"][dof:dof + 1], axis=-1)[:, : m.size]
        return spectrum * (2j * math.pi / (self._steps * self._step) * m)

    def decimate(self, raw: np.ndarray) -> np.ndarray:
        """DAQ-filter rows given over the period's steps (m, steps) -> (m, n_out)."""
        return self._filter(np.fft.rfft(raw, axis=-1)[:, : self._response.size])

    def bearing_force(self, system) -> np.ndarray:
        """The filtered bearing forces (2, n_out) on the housing, x and y [N] (kept)."""
        if "bearing_force" not in self._rows:
            self._rows["bearing_force"] = self.decimate(self._bearing_force(system))
        return self._rows["bearing_force"]

    def projected_bearing_force(self, system, w_x: float, w_y: float) -> np.ndarray:
        """The filtered w_x F_x + w_y F_y (n_out,) [N]: one filtered row for a sensor
        direction."""
        return self.decimate(np.array([[w_x, w_y]]) @ self._bearing_force(system))[0]

    def _bearing_force(self, system) -> np.ndarray:
        """k_b u + c_b u' over the period's steps (2, steps) [N]."""
        from geardyn.dynamics.housing import bearing_force

        return bearing_force(system, self._raw["displacement"], self._raw["velocity"])

    def _filter(self, spectrum: np.ndarray) -> np.ndarray:
        """Rows at the output samples from their harmonics (m, harmonics) over the period."""
        spectrum = spectrum * self._response
        fine = np.fft.irfft(spectrum, n=self._n_fine, axis=-1) * (self._n_fine / self._steps)
        return _read_periodic(np.ascontiguousarray(fine), self._per_sample,
                              np.empty((spectrum.shape[0], self._n_out)))

    def raw(self, quantity: str) -> np.ndarray:
        """The second period's samples (6, steps) of one quantity."""
        return self._raw[quantity]

    def block(self, quantity: str) -> np.ndarray:
        """All six DOF (6, n_out)."""
        return np.stack([self.row(quantity, d) for d in range(6)])
