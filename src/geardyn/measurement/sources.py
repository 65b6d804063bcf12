r"""Additive sources of a measured signal: shaft-order lines, non-synchronous lines, coloured
and impulsive noise.

Levels are relative to the RMS of the signal they are added to (dB re signal RMS), so a chain
means the same on any sensor quantity and any load: a line at ``level_db`` has the RMS
``rms(x) 10^(L/20)``, i.e. the peak amplitude sqrt(2) rms(x) 10^(L/20); a noise at ``level_db``
has that RMS (expected) in its band.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._validate import require_choice, require_in_range, require_real

__all__ = ["ColouredNoise", "ImpulsiveNoise", "ShaftLine", "ToneLine", "coloured_noise",
           "impulses", "line_amplitude"]

SHAFTS = ("pinion", "gear")


def line_amplitude(level_db: float, reference_rms: float) -> float:
    """Peak amplitude of a sinusoid whose RMS is ``level_db`` re ``reference_rms``."""
    return math.sqrt(2.0) * reference_rms * 10.0 ** (level_db / 20.0)


@dataclass(frozen=True)
class ShaftLine:
    """A line locked to a shaft's angle (unbalance: order 1; misalignment: order 2).

    Parameters
    ----------
    shaft : {"pinion", "gear"}
    order : float
        Shaft order [-], in (0, 1000].
    level_db : float
        Line RMS re the signal RMS [dB], in [-200, 40].
    phase_deg : float
        Phase at shaft angle 0 [deg]: A sin(order theta + phase).

    Examples
    --------
    >>> from geardyn.measurement import ShaftLine
    >>> unbalance = ShaftLine("pinion", order=1.0, level_db=-20.0)
    >>> misalignment = ShaftLine("gear", order=2.0, level_db=-26.0, phase_deg=30.0)
    >>> unbalance.level_db
    -20.0
    """

    shaft: str = "pinion"
    order: float = 1.0
    level_db: float = -20.0
    phase_deg: float = 0.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "shaft", require_choice("shaft_line.shaft", self.shaft, SHAFTS))
        set_(self, "order", require_in_range("shaft_line.order", self.order, 0.0, 1000.0,
                                             low_open=True))
        set_(self, "level_db", require_in_range("shaft_line.level_db", self.level_db,
                                                -200.0, 40.0))
        set_(self, "phase_deg", require_real("shaft_line.phase_deg", self.phase_deg))


@dataclass(frozen=True)
class ToneLine:
    """A line of fixed frequency, not locked to either shaft (another machine, the supply).

    Parameters
    ----------
    frequency_hz : float
        [Hz], > 0 (below fs / 2 when applied).
    level_db : float
        Line RMS re the signal RMS [dB], in [-200, 40].
    phase_deg : float
        Phase at t = 0 [deg].

    Examples
    --------
    >>> from geardyn.measurement import ToneLine
    >>> ToneLine(171.6, level_db=-30.0).frequency_hz   # a line no shaft explains (gear0 rig)
    171.6
    """

    frequency_hz: float = 50.0
    level_db: float = -20.0
    phase_deg: float = 0.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "frequency_hz", require_in_range("tone.frequency_hz", self.frequency_hz,
                                                    0.0, 1e7, low_open=True))
        set_(self, "level_db", require_in_range("tone.level_db", self.level_db, -200.0, 40.0))
        set_(self, "phase_deg", require_real("tone.phase_deg", self.phase_deg))


@dataclass(frozen=True)
class ColouredNoise:
    r"""Gaussian noise with a power spectral density ~ f^(-exponent) in a band.

    Parameters
    ----------
    level_db : float
        Expected noise RMS re the signal RMS [dB] (minus the SNR), in [-200, 40].
    exponent : float
        PSD slope: 0 white, 1 pink (-10 dB per decade), 2 brown [-], in [0, 3].
    band_hz : (float, float), optional
        (low, high) edges [Hz] outside which the PSD is zero; default (0, fs/2). With an
        exponent > 0 the low edge must be > 0 (the PSD diverges at 0).

    Examples
    --------
    >>> from geardyn.measurement import ColouredNoise
    >>> floor = ColouredNoise(level_db=-60.0, exponent=1.0, band_hz=(10.0, 12000.0))  # pink
    >>> floor.band_hz
    (10.0, 12000.0)
    """

    level_db: float = -60.0
    exponent: float = 1.0
    band_hz: tuple | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "level_db", require_in_range("noise.level_db", self.level_db, -200.0, 40.0))
        set_(self, "exponent", require_in_range("noise.exponent", self.exponent, 0.0, 3.0))
        if self.band_hz is not None:
            band = tuple(self.band_hz)
            if len(band) != 2:
                raise GearDesignError(f"noise.band_hz must be (low, high) [Hz]; got {band!r}")
            low = require_in_range("noise.band_hz[0]", band[0], 0.0, 1e7)
            high = require_in_range("noise.band_hz[1]", band[1], low, 1e7, low_open=True)
            set_(self, "band_hz", (low, high))


def _band(spec: ColouredNoise, fs: float) -> tuple[float, float]:
    low, high = spec.band_hz if spec.band_hz is not None else (0.0, fs / 2.0)
    if high > fs / 2.0 * (1 + 1e-12):
        raise GearDesignError(f"noise.band_hz[1] must be <= fs / 2 = {fs / 2:g} Hz; got {high!r}")
    if spec.exponent > 0.0 and low <= 0.0:
        raise GearDesignError(f"noise.band_hz[0] must be > 0 Hz for exponent {spec.exponent:g} "
                              f"(the PSD f^-{spec.exponent:g} diverges at 0); got {low!r}")
    return low, high


def coloured_noise(spec: ColouredNoise, n: int, fs: float, reference_rms: float,
                   rng: np.random.Generator) -> np.ndarray:
    r"""One record (n,) of the noise, by shaping white Gaussian noise in the DFT domain.

    With :math:`X_k = H_k W_k` (W complex Gaussian) and :math:`H_k = f_k^{-\alpha/2}` inside the
    band (0 outside), the record's expected mean square is
    :math:`n^{-2} \sum_k |H_k|^2 E|W_k|^2` over all n bins (Parseval); H is scaled so that it
    equals :math:`(x_\mathrm{ref} 10^{L/20})^2`. One record's RMS then deviates from it by the
    usual chi-square spread (about sqrt(1 / bins in the band)).
    """
    low, high = _band(spec, fs)
    freq = np.fft.rfftfreq(n, 1.0 / fs)
    inside = (freq >= low) & (freq <= high) & (freq > 0.0)
    if not inside.any():
        raise GearDesignError(f"noise.band_hz {low:g}-{high:g} Hz holds no DFT bin of a "
                              f"{n}-sample record at fs = {fs:g} Hz")
    shape = np.zeros(freq.size)
    shape[inside] = freq[inside] ** (-0.5 * spec.exponent)
    # weight of each rfft bin in the full DFT: 2, except DC and Nyquist (n even)
    weight = np.full(freq.size, 2.0)
    weight[0] = 1.0
    if n % 2 == 0:
        weight[-1] = 1.0
    white = rng.standard_normal(freq.size) + 1j * rng.standard_normal(freq.size)
    white[weight == 1.0] = white[weight == 1.0].real * math.sqrt(2.0)  # real bins
    # E|W_k|^2 = 2 on every bin; Parseval for irfft: mean x^2 = sum_k weight_k |X_k|^2 / n^2
    expected = float(np.sum(weight * shape**2) * 2.0 / n**2)
    target = reference_rms * 10.0 ** (spec.level_db / 20.0)
    return np.fft.irfft(shape * white * (target / math.sqrt(expected)), n)


@dataclass(frozen=True)
class ImpulsiveNoise:
    r"""Random impacts: Poisson arrivals, each a decaying ring of a random sign.

    Parameters
    ----------
    rate_hz : float
        Mean number of impulses per second lambda [1/s], in (0, 1e4].
    level_db : float
        Peak amplitude of each ring re the signal RMS [dB], in [-200, 60].
    ring_hz : float
        Frequency of the ring (the structure's resonance the impact excites) [Hz], > 0.
    damping_ratio : float
        zeta of the ring, in (0, 1); it decays as exp(-zeta 2 pi f t).

    Examples
    --------
    >>> from geardyn.measurement import ImpulsiveNoise
    >>> ImpulsiveNoise(rate_hz=2.0, level_db=6.0, ring_hz=3000.0).damping_ratio
    0.05
    """

    rate_hz: float = 2.0
    level_db: float = 0.0
    ring_hz: float = 3000.0
    damping_ratio: float = 0.05

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "rate_hz", require_in_range("impulses.rate_hz", self.rate_hz, 0.0, 1e4,
                                               low_open=True))
        set_(self, "level_db", require_in_range("impulses.level_db", self.level_db,
                                                -200.0, 60.0))
        set_(self, "ring_hz", require_in_range("impulses.ring_hz", self.ring_hz, 0.0, 1e7,
                                               low_open=True))
        set_(self, "damping_ratio", require_in_range(
            "impulses.damping_ratio", self.damping_ratio, 0.0, 1.0, low_open=True,
            high_open=True))


def impulses(spec: ImpulsiveNoise, n: int, fs: float, reference_rms: float,
             rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """The impulse record (n,) and the impulse times [s] (Poisson, count ~ Poisson(lambda T)).

    Each impulse at t_i adds s_i A exp(-zeta w tau) sin(w_d tau) / p for tau = t - t_i > 0
    (w = 2 pi ring_hz, w_d = w sqrt(1 - zeta^2), s_i = +-1 with equal probability, p the
    ring's first maximum), so that each ring's peak is A = reference_rms 10^(L/20).
    """
    if not spec.ring_hz < fs / 2.0:
        raise GearDesignError(f"impulses.ring_hz must be < fs / 2 = {fs / 2:g} Hz; got "
                              f"{spec.ring_hz!r}")
    duration = n / fs
    count = int(rng.poisson(spec.rate_hz * duration))
    times = np.sort(rng.uniform(0.0, duration, count))
    signs = rng.choice([-1.0, 1.0], count)
    omega = 2.0 * math.pi * spec.ring_hz
    zeta = spec.damping_ratio
    omega_d = omega * math.sqrt(1.0 - zeta * zeta)
    # ring until it has decayed by 120 dB
    length = min(n, int(math.ceil(math.log(1e6) / (zeta * omega) * fs)) + 2)
    # the ring's peak: first maximum of exp(-a t) sin(w_d t), at tan(w_d t) = w_d / a
    decay = zeta * omega
    t_peak = math.atan2(omega_d, decay) / omega_d
    peak = math.exp(-decay * t_peak) * math.sin(omega_d * t_peak)
    amplitude = reference_rms * 10.0 ** (spec.level_db / 20.0) / peak
    out = np.zeros(n)
    for t_i, s_i in zip(times, signs, strict=True):
        first = int(math.ceil(t_i * fs))
        idx = np.arange(first, min(n, first + length))
        tau = idx / fs - t_i
        out[idx] += s_i * amplitude * np.exp(-decay * tau) * np.sin(omega_d * tau)
    return out, times
