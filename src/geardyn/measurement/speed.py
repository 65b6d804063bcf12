r"""Input speed fluctuation: a slow random drift and a periodic variation of the pinion speed.

A rig's motor does not hold its speed exactly: the measured 23/46 rig's mesh line wanders
between 766.2 and 766.9 Hz in 0.1 s windows (``../shared/data/measured/README.md``). The
speed ratio r(t) = omega(t) / omega_nominal is modelled as

.. math:: r(t) = 1 + d(t) + a \sin(2 \pi f_v t + \phi)

with d an Ornstein-Uhlenbeck process (stationary Gaussian, standard deviation sigma,
autocorrelation exp(-|tau| / T_c)), drawn exactly on the sample grid:

.. math:: d_{n+1} = \rho\, d_n + \sigma \sqrt{1 - \rho^2}\, \xi_n, \qquad
          \rho = e^{-\Delta t / T_c}, \quad d_0 \sim N(0, \sigma^2)

and the shaft angle follows by integration, theta(t) = omega_nominal int r dt (trapezoidal on
the output grid, exact for the piecewise-linear r that the dynamics read).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geardyn._validate import require_in_range, require_int, require_positive, require_real

__all__ = ["SpeedFluctuation", "angle_from_speed", "pulse_signal", "revolution_times",
           "speed_ratio"]


@dataclass(frozen=True)
class SpeedFluctuation:
    """Random drift and periodic variation of the input speed, relative to the nominal speed.

    Parameters
    ----------
    drift_std : float
        Standard deviation sigma of the random drift d(t) [-] (fraction of the nominal speed),
        in [0, 0.1]. The measured rig: about 3e-4 (``docs/measurement.md``).
    drift_time_constant : float
        Correlation time T_c of the drift [s], in (0, 1e4].
    periodic_amplitude : float
        Amplitude a of the periodic speed variation [-], in [0, 0.1].
    periodic_order : float
        Its frequency in orders of the pinion shaft, f_v = order x f_p [-], in (0, 1000]
        (1: once per pinion revolution; z_p / z_g: once per gear revolution).
    periodic_phase_deg : float
        Its phase at t = 0 [deg].

    Examples
    --------
    >>> from geardyn.measurement import MeasurementChain, SpeedFluctuation
    >>> drift = SpeedFluctuation(drift_std=2e-4, drift_time_constant=1.0)
    >>> drift.is_constant
    False
    >>> chain = MeasurementChain(speed=drift)   # simulate_measurement(system, 1.0, chain)
    """

    drift_std: float = 0.0
    drift_time_constant: float = 1.0
    periodic_amplitude: float = 0.0
    periodic_order: float = 1.0
    periodic_phase_deg: float = 0.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "drift_std", require_in_range("speed.drift_std", self.drift_std, 0.0, 0.1))
        set_(self, "drift_time_constant", require_in_range(
            "speed.drift_time_constant", self.drift_time_constant, 0.0, 1e4, low_open=True))
        set_(self, "periodic_amplitude", require_in_range(
            "speed.periodic_amplitude", self.periodic_amplitude, 0.0, 0.1))
        set_(self, "periodic_order", require_in_range(
            "speed.periodic_order", self.periodic_order, 0.0, 1000.0, low_open=True))
        set_(self, "periodic_phase_deg", require_real("speed.periodic_phase_deg",
                                                      self.periodic_phase_deg))

    @property
    def is_constant(self) -> bool:
        return self.drift_std == 0.0 and self.periodic_amplitude == 0.0


def speed_ratio(spec: SpeedFluctuation, n: int, fs: float, pinion_rotation_hz: float,
                rng: np.random.Generator) -> np.ndarray:
    """The speed ratio r = omega / omega_nominal at the samples t = i / fs, i < n; shape (n,).

    The drift draws n standard normals from ``rng`` (none when ``drift_std`` is 0).
    """
    n = require_int("n", n, low=1)
    fs = require_positive("fs", fs)
    t = np.arange(n) / fs
    ratio = np.ones(n)
    if spec.drift_std > 0.0:
        rho = math.exp(-1.0 / (fs * spec.drift_time_constant))
        xi = rng.standard_normal(n)
        # d_0 from the stationary law, then the exact AR(1) recursion (scipy's lfilter: one
        # C loop instead of a Python one)
        from scipy.signal import lfilter

        drive = spec.drift_std * math.sqrt(1.0 - rho * rho) * xi
        drive[0] = spec.drift_std * xi[0]
        ratio += lfilter([1.0], [1.0, -rho], drive)
    if spec.periodic_amplitude > 0.0:
        f_v = spec.periodic_order * pinion_rotation_hz
        ratio += spec.periodic_amplitude * np.sin(2.0 * math.pi * f_v * t
                                                  + math.radians(spec.periodic_phase_deg))
    return ratio


def angle_from_speed(ratio: np.ndarray, fs: float, omega_nominal: float,
                     start_angle: float = 0.0) -> np.ndarray:
    """Shaft angle [rad] at the samples: start + omega_nominal int r dt (trapezoidal)."""
    ratio = np.asarray(ratio, dtype=float)
    steps = 0.5 * (ratio[1:] + ratio[:-1]) * (omega_nominal / fs)
    return start_angle + np.concatenate([[0.0], np.cumsum(steps)])


def revolution_times(angle, fs: float, ratio: float = 1.0) -> np.ndarray:
    """Times at which a shaft completes each whole turn, from the pinion angle at the samples.

    The exact once-per-revolution references of a simulated record (what an ideal tacho on that
    shaft gives): the shaft angle is ``ratio`` x the pinion angle (1 for the pinion, z_p / z_g
    for the gear), each crossing of a multiple of 2 pi interpolated linearly between samples.

    Parameters
    ----------
    angle : array_like (n,)
        Pinion angle at each sample [rad], increasing (``Response.pinion_angle``).
    fs : float
        Sampling rate [Hz].
    ratio : float
        Shaft angle / pinion angle [-].

    Returns
    -------
    ndarray
        Times [s from the first sample] of every whole turn within the record, for the
        ``pulses`` of ``geardyn.study.analyze_signal`` or ``signals.tsa(..., tacho=...)``.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.measurement.speed import revolution_times
    >>> fs = 1000.0
    >>> angle = 2 * np.pi * 10.0 * np.arange(1000) / fs      # 10 Hz: a turn every 0.1 s
    >>> np.round(revolution_times(angle, fs, ratio=0.5), 6).tolist()  # a shaft at 5 Hz
    [0.0, 0.2, 0.4, 0.6, 0.8]
    """
    theta = np.asarray(angle, dtype=float) * float(ratio) / (2.0 * math.pi)
    first = math.ceil(theta[0] - 1e-9)
    last = math.floor(theta[-1] + 1e-9)
    turns = np.arange(first, last + 1, dtype=float)
    return np.interp(turns, theta, np.arange(theta.size) / float(fs))


def pulse_signal(angle: np.ndarray, high: float = 5.0, duty: float = 0.1) -> np.ndarray:
    """A once-per-revolution key-phasor pulse [V] from the shaft angle at the samples.

    The pulse is ``high`` while the angle is within ``duty`` of a revolution after each whole
    turn. The sample at which an edge falls takes the fraction of its half-sample neighbourhood
    the pulse covers (area sampling, the angle interpolated linearly), so the rising edge found
    by ``geardyn.signals.pulse_times`` (midpoint crossing, linear interpolation) lies within
    0.09 of a sample of the true crossing, not up to half a sample off.
    """
    angle = np.asarray(angle, dtype=float)
    turns = angle / (2.0 * math.pi)
    # revolution fraction at the half-sample boundaries
    mid = np.concatenate([[1.5 * turns[0] - 0.5 * turns[1]], 0.5 * (turns[1:] + turns[:-1]),
                          [1.5 * turns[-1] - 0.5 * turns[-2]]])

    def on_time(u):  # measure of {v < u: frac(v) < duty}, an antiderivative of the pulse
        whole = np.floor(u)
        return whole * duty + np.minimum(u - whole, duty)

    covered = (on_time(mid[1:]) - on_time(mid[:-1])) / np.maximum(mid[1:] - mid[:-1], 1e-300)
    return high * np.clip(covered, 0.0, 1.0)
