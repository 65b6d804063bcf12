r"""The measurement chain: what happens between the gear mesh and the recorded file.

Every part is optional and off by default (the seed's model is the chain that does nothing).
In the order a rig applies them:

1. input speed fluctuation (``SpeedFluctuation``): the dynamics run at the speed ratio r(t)
   and the shaft angle follows it (``speed_profile``; the stored tacho and angle come from it);
2. mechanical sources added to the vibration: shaft-order lines (``ShaftLine``, locked to the
   shaft angle), non-synchronous lines (``ToneLine``), impacts (``ImpulsiveNoise``);
3. the sensor path (``SensorPath``): mounted resonance and anti-alias low-pass, then sensitivity;
4. the noise floor (``ColouredNoise``), relative to the signal at the sensor's output.

Random parts draw from their own streams of one seed (``numpy.random.SeedSequence(seed)``
spawned into speed, impulses and noise), so switching one part on or off leaves the others'
draws unchanged, and a dataset's sample is the same whatever the worker that ran it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from numbers import Integral
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn.measurement.sensor import SensorPath, sensor_response
from geardyn.measurement.sources import (
    ColouredNoise,
    ImpulsiveNoise,
    ShaftLine,
    ToneLine,
    coloured_noise,
    impulses,
    line_amplitude,
)
from geardyn.measurement.speed import (
    SpeedFluctuation,
    angle_from_speed,
    pulse_signal,
    speed_ratio,
)

__all__ = ["MeasurementChain", "MeasuredSignal", "apply_chain", "chain_streams", "speed_profile"]

STREAMS = ("speed", "impulses", "noise")


def _tuple_of(name: str, values: Any, cls: type) -> tuple:
    if values is None:
        return ()
    if isinstance(values, cls):
        return (values,)
    if not isinstance(values, (list, tuple)):
        raise GearDesignError(f"chain.{name} must be a sequence of {cls.__name__}; got "
                              f"{type(values).__name__}")
    values = tuple(values)
    for i, v in enumerate(values):
        if not isinstance(v, cls):
            raise GearDesignError(f"chain.{name}[{i}] must be a {cls.__name__}; got "
                                  f"{type(v).__name__}")
    return values


def _optional(name: str, value: Any, cls: type):
    if value is not None and not isinstance(value, cls):
        raise GearDesignError(f"chain.{name} must be a {cls.__name__} or None; got "
                              f"{type(value).__name__}")
    return value


@dataclass(frozen=True)
class MeasurementChain:
    """The parts of the measurement chain, each optional (module docstring for their order).

    Parameters
    ----------
    speed : SpeedFluctuation, optional
    shaft_lines : sequence of ShaftLine
    tones : sequence of ToneLine
    impulses : ImpulsiveNoise, optional
    sensor : SensorPath, optional
    noise : ColouredNoise, optional

    Examples
    --------
    >>> from geardyn.measurement import ColouredNoise, MeasurementChain, ShaftLine
    >>> chain = MeasurementChain(shaft_lines=[ShaftLine("pinion", 1.0, -20.0)],
    ...                          noise=ColouredNoise(-60.0, 0.0))
    >>> chain.labels()["chain.noise.level_db"]
    -60.0
    >>> MeasurementChain().is_identity
    True
    """

    speed: SpeedFluctuation | None = None
    shaft_lines: tuple = ()
    tones: tuple = ()
    impulses: ImpulsiveNoise | None = None
    sensor: SensorPath | None = None
    noise: ColouredNoise | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "speed", _optional("speed", self.speed, SpeedFluctuation))
        set_(self, "shaft_lines", _tuple_of("shaft_lines", self.shaft_lines, ShaftLine))
        set_(self, "tones", _tuple_of("tones", self.tones, ToneLine))
        set_(self, "impulses", _optional("impulses", self.impulses, ImpulsiveNoise))
        set_(self, "sensor", _optional("sensor", self.sensor, SensorPath))
        set_(self, "noise", _optional("noise", self.noise, ColouredNoise))

    @property
    def is_identity(self) -> bool:
        """True when the chain changes nothing (every part off)."""
        return ((self.speed is None or self.speed.is_constant) and not self.shaft_lines
                and not self.tones and self.impulses is None and self.sensor is None
                and self.noise is None)

    def check_rate(self, fs: float, n: int) -> None:
        """Refuse, before anything is simulated, a part that a record of ``n`` samples at ``fs``
        cannot hold: a tone or a ring at or above fs / 2, a noise band beyond fs / 2, starting
        at 0 Hz with a coloured exponent, or holding no DFT bin of the record.

        Parameters
        ----------
        fs : float
            Sampling rate of the record [Hz].
        n : int
            Samples in the record.

        Raises
        ------
        GearDesignError
            Naming the part's key path (``chain.tones[0].frequency_hz``...), the allowed range
            and the value.

        Examples
        --------
        >>> import geardyn
        >>> from geardyn.measurement import ColouredNoise, MeasurementChain
        >>> pink = MeasurementChain(noise=ColouredNoise(level_db=-40.0, exponent=1.0))
        >>> try:
        ...     pink.check_rate(25600.0, 25600)
        ... except geardyn.GearDesignError as exc:
        ...     print(str(exc)[:37])
        chain.noise.band_hz[0] must be > 0 Hz
        """
        from geardyn.measurement.sources import _band

        nyquist = fs / 2.0
        for i, tone in enumerate(self.tones):
            if not tone.frequency_hz < nyquist:
                raise GearDesignError(f"chain.tones[{i}].frequency_hz must be < fs / 2 = "
                                      f"{nyquist:g} Hz; got {tone.frequency_hz!r}")
        if self.impulses is not None and not self.impulses.ring_hz < nyquist:
            raise GearDesignError(f"chain.impulses.ring_hz must be < fs / 2 = {nyquist:g} Hz; "
                                  f"got {self.impulses.ring_hz!r}")
        if self.noise is not None:
            try:
                low, high = _band(self.noise, fs)
            except GearDesignError as exc:
                raise GearDesignError(f"chain.{exc}") from None
            resolution = fs / n
            first = math.ceil(max(low, resolution * (1.0 - 1e-12)) / resolution - 1e-9)
            if first * resolution > high * (1.0 + 1e-12):
                raise GearDesignError(
                    f"chain.noise.band_hz must hold a DFT bin of the record ({n} samples at "
                    f"fs = {fs:g} Hz: bins every {resolution:g} Hz); got ({low:g}, {high:g}) Hz")

    def labels(self) -> dict[str, Any]:
        """The parts that are on, flat (dataset labels).

        Returns
        -------
        dict
            ``{"chain.part.field": value}``.
        """
        out: dict[str, Any] = {}
        for name in ("speed", "impulses", "sensor", "noise"):
            part = getattr(self, name)
            if part is not None:
                for key, value in asdict(part).items():
                    if value is not None:
                        out[f"chain.{name}.{key}"] = (list(value) if isinstance(value, tuple)
                                                      else value)
        for name in ("shaft_lines", "tones"):
            for i, part in enumerate(getattr(self, name)):
                for key, value in asdict(part).items():
                    out[f"chain.{name}[{i}].{key}"] = value
        return out


def chain_streams(seed: Any) -> dict[str, np.random.Generator]:
    """Independent generators for the random parts, from one seed: an int >= 0, a tuple of
    them (the entropy of a ``SeedSequence``: a dataset gives (spec seed, sample index)), or a
    ``SeedSequence``."""
    def valid(v):
        return isinstance(v, Integral) and not isinstance(v, bool) and v >= 0

    if isinstance(seed, np.random.SeedSequence):
        sequence = seed
    elif valid(seed):
        sequence = np.random.SeedSequence(int(seed))
    elif isinstance(seed, (tuple, list)) and seed and all(valid(v) for v in seed):
        sequence = np.random.SeedSequence([int(v) for v in seed])
    else:
        raise GearDesignError(f"seed must be an integer >= 0 or a tuple of them (results must "
                              f"be reproducible); got {seed!r}")
    return {name: np.random.default_rng(child)
            for name, child in zip(STREAMS, sequence.spawn(len(STREAMS)), strict=True)}


@dataclass(frozen=True)
class SpeedProfile:
    """The speed ratio r(t) and the pinion angle theta(t) on the output grid."""

    ratio: np.ndarray
    angle: np.ndarray

    @property
    def tacho(self) -> np.ndarray:
        """Once-per-pinion-revolution key-phasor pulse [V] (``speed.pulse_signal``)."""
        return pulse_signal(self.angle)


def speed_profile(chain: MeasurementChain, n: int, fs: float, pinion_speed_rpm: float,
                  seed: Any = 0, start_angle: float = 0.0) -> SpeedProfile:
    """The pinion's speed ratio and angle over the n output samples (constant when no
    fluctuation is set)."""
    f_p = pinion_speed_rpm / 60.0
    if chain.speed is None or chain.speed.is_constant:
        ratio = np.ones(n)
    else:
        ratio = speed_ratio(chain.speed, n, fs, f_p, chain_streams(seed)["speed"])
    return SpeedProfile(ratio, angle_from_speed(ratio, fs, 2.0 * math.pi * f_p, start_angle))


@dataclass(frozen=True)
class MeasuredSignal:
    """What the chain returns: the recorded signal and the references a rig would record.

    Attributes
    ----------
    signal : ndarray (n,)
        The recorded signal (the signal unit times ``sensor.sensitivity``).
    fs : float
    pinion_angle : ndarray (n,)
        Pinion angle [rad] at each sample (follows the speed fluctuation).
    speed_ratio : ndarray (n,)
        omega / omega_nominal at each sample.
    tacho : ndarray (n,)
        Once-per-pinion-revolution pulse [V] (``geardyn.signals.tsa(..., tacho=...)``).
    impulse_times : ndarray
        Times of the impacts added [s] (empty without impulses).
    labels : dict
        ``MeasurementChain.labels()``, plus the seed.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.measurement import MeasurementChain, apply_chain
    >>> t = np.arange(2560) / 25600.0
    >>> record = apply_chain(MeasurementChain(), np.sin(2e3 * t), 25600.0, 209.4 * t,
    ...                      gear_ratio=2.0)
    >>> record.signal.shape, record.tacho.shape
    ((2560,), (2560,))
    """

    signal: np.ndarray
    fs: float
    pinion_angle: np.ndarray
    speed_ratio: np.ndarray
    tacho: np.ndarray
    impulse_times: np.ndarray
    labels: dict


def apply_chain(chain: MeasurementChain, signal, fs: float, pinion_angle, *,
                gear_ratio: float, seed: Any = 0, speed_ratio_used=None) -> MeasuredSignal:
    """Parts 2-4 of the chain on a vibration signal whose pinion angle is known.

    Parameters
    ----------
    chain : MeasurementChain
    signal : array_like (n,)
        The vibration at the sensor location (e.g. ``Response.signal(...)``), signal unit.
    fs : float
        Sampling rate [Hz].
    pinion_angle : array_like (n,)
        Pinion angle [rad] at each sample (``speed_profile(...).angle``, or the nominal
        ``Response.pinion_angle``): the shaft lines and the tacho follow it.
    gear_ratio : float
        z_g / z_p: the gear's angle is the pinion's over it.
    seed : int or SeedSequence
        Seed of the random parts (``chain_streams``).
    speed_ratio_used : array_like (n,), optional
        The speed ratio the signal was simulated with (stored; default: the angle's rate over
        its mean).

    Returns
    -------
    MeasuredSignal

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.measurement import MeasurementChain, ToneLine, apply_chain
    >>> fs = 25600.0
    >>> t = np.arange(25600) / fs
    >>> x = 2.0 * np.sin(2 * np.pi * 766.0 * t)              # RMS sqrt(2)
    >>> chain = MeasurementChain(tones=[ToneLine(171.0, level_db=-20.0)])
    >>> out = apply_chain(chain, x, fs, 2 * np.pi * 33.3 * t, gear_ratio=2.0)
    >>> spectrum = np.abs(np.fft.rfft(out.signal)) * 2 / t.size
    >>> round(float(spectrum[171]), 6)                        # sqrt(2) sqrt(2) 10^(-20/20)
    0.2
    """
    from geardyn.signals._checks import as_signal

    x = as_signal("signal", signal).copy()
    theta = as_signal("pinion_angle", pinion_angle)
    if theta.shape != x.shape:
        raise GearDesignError(f"pinion_angle must have the signal's shape {x.shape}; got "
                              f"{theta.shape}")
    streams = chain_streams(seed)
    reference = float(np.sqrt(np.mean(x * x)))
    if reference == 0.0 and (chain.shaft_lines or chain.tones or chain.impulses or chain.noise):
        raise GearDesignError("signal must have nonzero RMS: the chain's levels are relative "
                              "to it; got all zeros")
    n = x.size
    for line in chain.shaft_lines:
        shaft_angle = theta if line.shaft == "pinion" else theta / gear_ratio
        x += line_amplitude(line.level_db, reference) * np.sin(
            line.order * shaft_angle + math.radians(line.phase_deg))
    t = np.arange(n) / fs
    for tone in chain.tones:
        if not tone.frequency_hz < fs / 2.0:
            raise GearDesignError(f"tone.frequency_hz must be < fs / 2 = {fs / 2:g} Hz; got "
                                  f"{tone.frequency_hz!r}")
        x += line_amplitude(tone.level_db, reference) * np.sin(
            2.0 * math.pi * tone.frequency_hz * t + math.radians(tone.phase_deg))
    times = np.zeros(0)
    if chain.impulses is not None:
        ring, times = impulses(chain.impulses, n, fs, reference, streams["impulses"])
        x += ring
    if chain.sensor is not None:
        x = sensor_response(chain.sensor, x, fs)
    if chain.noise is not None:
        floor_reference = float(np.sqrt(np.mean(x * x)))
        x += coloured_noise(chain.noise, n, fs, floor_reference, streams["noise"])
    if speed_ratio_used is None:
        omega = np.gradient(theta, 1.0 / fs)
        ratio = omega / omega.mean() if omega.mean() != 0 else np.ones(n)
    else:
        ratio = np.asarray(speed_ratio_used, dtype=float)
    if isinstance(seed, np.random.SeedSequence):
        entropy: Any = seed.entropy
        stated = np.atleast_1d(entropy).tolist() + list(seed.spawn_key)
    else:
        stated = int(seed) if isinstance(seed, Integral) else list(seed)
    labels = {**chain.labels(), "chain.seed": stated}
    return MeasuredSignal(x, float(fs), theta, ratio, pulse_signal(theta), times, labels)
