"""The sampling rate of a file: from a time column (checked to the file's own precision), a
header or attribute, or the caller -- and a refusal when two of them disagree."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from geardyn._errors import GearDesignError

# Header names (case, spaces and underscores ignored) that state a rate [Hz] or a step [s].
RATE_NAMES = frozenset({
    "fs", "sampfreq", "samplefreq", "samplerate", "samplingrate", "samplingfrequency",
    "samplefrequency", "samplingfreq", "srate", "sr", "rate", "fsample", "fsamp",
})
STEP_NAMES = frozenset({"dt", "xinc", "sampleinterval", "samplinginterval", "timestep",
                        "deltat", "tinc", "timeincrement"})
TIME_NAMES = frozenset({"time", "t", "times", "zeit", "tiempo", "temps", "timestamp", "tempo"})
_TIME_UNITS = {"s": 1.0, "sec": 1.0, "secs": 1.0, "second": 1.0, "seconds": 1.0,
               "ms": 1e-3, "msec": 1e-3, "us": 1e-6, "µs": 1e-6, "μs": 1e-6, "ns": 1e-9}


def key(name: str) -> str:
    """A header name folded for matching (``Samp_Freq`` -> ``sampfreq``)."""
    return re.sub(r"[\s_\-.]+", "", str(name)).casefold()


def split_unit(header: str) -> tuple[str, str]:
    """``"Time (s)"`` -> ``("Time", "s")``; ``"accel [m/s^2]"`` -> ``("accel", "m/s^2")``;
    ``"time_ms"`` -> ``("time", "ms")``; a name without a unit -> ``(name, "")``."""
    text = header.strip()
    match = re.fullmatch(r"(.*?)\s*[\(\[\{]\s*([^\)\]\}]*?)\s*[\)\]\}]\s*", text)
    if match and match.group(1):
        return match.group(1), match.group(2)
    match = re.fullmatch(r"(.*?)\s+in\s+(\S+)", text)
    if match:
        return match.group(1), match.group(2)
    match = re.fullmatch(r"(.*?)[_ ](s|ms|us|sec)", text)
    if match and key(match.group(1)) in TIME_NAMES:
        return match.group(1), match.group(2)
    return text, ""


def time_scale(header: str) -> float | None:
    """Seconds per unit if ``header`` names a time column (``time``, ``Time (s)``, ``t_ms``...),
    nan for a time column in an unknown unit, else None."""
    base, unit = split_unit(header)
    if key(base) not in TIME_NAMES:
        return None
    if not unit:
        return 1.0
    return _TIME_UNITS.get(unit.strip().casefold(), math.nan)  # nan: a time, unit unknown


def decimal_quantum(values: np.ndarray) -> float:
    """The spacing of the decimal grid the values were written on (1e-6 for 6 decimals), or 0
    when they carry full binary precision. Judged on the last (largest) values: a ``%g`` column
    loses decimals as the time grows."""
    tail = np.abs(np.asarray(values[-200:], dtype=float))
    eps = np.finfo(float).eps
    for digits in range(0, 16):
        scaled = tail * 10.0**digits
        slack = 8.0 * eps * scaled  # the float64 rounding of a decimal text value
        if slack.max(initial=0.0) > 1e-2:  # past float64's own digits: no decimal grid
            break
        if np.all(np.abs(scaled - np.rint(scaled)) <= np.maximum(1e-6, slack)):
            return 10.0**-digits
    return 0.0


@dataclass(frozen=True)
class TimeRate:
    """A rate measured from a time column: value, its uncertainty, and the column's start."""

    fs: float
    uncertainty_hz: float
    start: float
    step: float
    precision: float
    uniform: bool
    worst_index: int
    worst_offset: float


def rate_from_time(time: np.ndarray, source: str, column: str) -> TimeRate:
    """Rate from a time column [s], checked uniform to the column's own precision.

    The tolerance on each sample's offset from the uniform grid through the end points is the
    column's precision: its decimal quantum (6 decimals: 1e-6 s, since both the sample and the
    grid's end points are rounded by up to half of it) plus 4 units in the last place of its
    storage type (float32, also when its values were written out as float64 or text: 4 x
    1.2e-7 x abs(t), 4.7e-7 s at 1 s) -- so a time column written with 6
    decimals or stored in float32 passes, a dropped sample (an offset of a whole step) does not.
    """
    raw = np.asarray(time)
    eps = np.finfo(raw.dtype).eps if raw.dtype.kind == "f" else np.finfo(float).eps
    t = raw.astype(float)
    if raw.dtype == np.float64 and np.array_equal(t.astype(np.float32).astype(float), t):
        eps = np.finfo(np.float32).eps  # float32 values written out in full (text or float64)
    if t.size < 2:
        raise GearDesignError(f"{source}: at least 2 samples are needed to infer fs from the "
                              f"time column {column!r}; got {t.size}")
    if not np.all(np.isfinite(t)):
        bad = int(np.argmax(~np.isfinite(t)))
        raise GearDesignError(f"{source}: time column {column!r} must be finite; got "
                              f"{t[bad]!r} at row {bad}")
    span = t[-1] - t[0]
    step = span / (t.size - 1)
    if not step > 0:
        raise GearDesignError(
            f"{source}: time column {column!r} must increase; it goes from {t[0]:g} to "
            f"{t[-1]:g} s"
        )
    precision = decimal_quantum(t) + 4.0 * eps * float(np.max(np.abs(t[[0, -1]])))
    offset = t - (t[0] + step * np.arange(t.size))
    worst = int(np.argmax(np.abs(offset)))
    tol = precision + 1e-9 * step
    fs = 1.0 / step
    uncertainty = fs * 2.0 * tol / span
    if abs(fs - round(fs)) <= uncertainty:  # 25600.000003 Hz from a rounded column: 25600
        fs = float(round(fs))
    return TimeRate(fs, uncertainty + 1e-12 * fs, float(t[0]), step, precision,
                    bool(abs(offset[worst]) <= tol), worst, float(offset[worst]))


def nonuniform_message(rate: TimeRate, source: str, column: str) -> str:
    return (
        f"{source}: time column {column!r} is not uniform: row {rate.worst_index} is "
        f"{rate.worst_offset:+.3g} s ({rate.worst_offset / rate.step:+.2g} steps) off the uniform "
        f"grid of step {rate.step:.6g} s, beyond the column's precision {rate.precision:.2g} s "
        "(a gap or jitter); resample it onto a uniform grid, or give fs= (--fs) equal to the "
        f"mean rate {rate.fs:.8g} Hz to accept it as uniform"
    )


def parse_rate(value: object, source: str, what: str, *, step: bool = False) -> float:
    """A rate [Hz] (or a step [s] turned into a rate) from a header value, or raise naming the
    field and the fix."""
    item = value
    if isinstance(item, np.ndarray) and item.size == 1:
        item = item.reshape(-1)[0]
    if isinstance(item, bytes):
        item = item.decode("utf-8", "replace")
    if isinstance(item, str):
        text = re.sub(r"\s*(k?hz|s)\s*$", "", item.strip(), flags=re.IGNORECASE)
        scale = 1e3 if re.search(r"khz\s*$", item.strip(), re.IGNORECASE) else 1.0
        try:
            item = float(text) * scale
        except ValueError:
            item = None
    try:
        number = float(item)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        number = math.nan
    if isinstance(item, bool) or not math.isfinite(number) or number <= 0:
        unit = "s" if step else "Hz"
        raise GearDesignError(
            f"{source}: {what} must be a positive number [{unit}]; got {value!r}: correct it "
            "in the file, or give the rate with fs= (--fs)"
        )
    return 1.0 / number if step else number


def resolve(given: float | None, stated: float | None, how: str, source: str, *,
            tolerance_hz: float = 0.0) -> tuple[float, str]:
    """The rate to use: the caller's and the file's must agree (within ``tolerance_hz`` plus
    1e-9 relative), else refuse -- analysing at a rate the file contradicts mislabels every
    frequency."""
    if given is None and stated is None:
        raise GearDesignError(
            f"{source} states no sampling rate ({how}): give it with fs= (--fs)"
        )
    if given is None:
        return float(stated), how  # type: ignore[arg-type]
    if stated is None:
        return float(given), "given (fs=)"
    if abs(given - stated) > tolerance_hz + 1e-9 * stated:
        raise GearDesignError(
            f"{source}: fs={given:g} Hz (--fs) disagrees with the file's {how}, "
            f"{stated:.8g} Hz: omit --fs to use the file's rate (or correct the file)"
        )
    return float(stated), f"{how} (fs= agrees)"
