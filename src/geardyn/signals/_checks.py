"""Input checks shared by the signal-analysis functions.

Each raises :class:`geardyn.GearDesignError` naming the parameter, the allowed range and the
value given, so that a measured record with a NaN or a wrong sampling rate fails at the door
rather than as a NaN indicator three calls later.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._validate import require_finite_array, require_int, require_positive


def as_signal(name: str, value: object, *, min_length: int = 2,
              keep_float32: bool = False) -> np.ndarray:
    """Return ``value`` as a finite 1-D float array of at least ``min_length`` samples.

    float64, or a float32 array as it is with ``keep_float32`` (for a caller that converts
    as it reads, instead of a float64 copy of the whole record).
    """
    if isinstance(value, np.ndarray) and np.iscomplexobj(value):
        raise GearDesignError(f"{name} must be real-valued; got a complex array")
    try:
        if keep_float32 and isinstance(value, np.ndarray) and value.dtype == np.float32:
            array = value
        else:
            array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        array = require_finite_array(name, value)  # raises with the helper's message
    if array.ndim != 1:
        raise GearDesignError(
            f"{name} must be a 1-D array (one channel, time on the only axis); "
            f"got shape {array.shape}"
        )
    if array.size < min_length:
        raise GearDesignError(
            f"{name} must have at least {min_length} samples; got {array.size}"
        )
    bad = ~np.isfinite(array)
    if bad.any():
        first = int(np.argmax(bad))
        raise GearDesignError(
            f"{name} must be finite everywhere; got {float(array[first])!r} at index {first} "
            f"({int(bad.sum())} non-finite of {array.size} samples)"
        )
    return array


def require_fs(fs: object) -> float:
    """Return the sampling rate as a float > 0 [Hz]."""
    return require_positive("fs", fs)


def require_below_nyquist(name: str, frequency_hz: float, fs: float, what: str = "") -> None:
    """Raise unless ``fs > 2 * frequency_hz`` (the highest frequency the analysis asks for)."""
    if not fs > 2.0 * frequency_hz:
        detail = f" ({what})" if what else ""
        raise GearDesignError(
            f"fs must be > 2 x the highest requested frequency{detail} = "
            f"{2.0 * frequency_hz:g} Hz, set by {name}; got fs={fs:g}"
        )


def require_positive_ints(name: str, values: Iterable[object]) -> tuple[int, ...]:
    """Return a non-empty, sorted tuple of distinct integers >= 1."""
    try:
        items = tuple(values)
    except TypeError:
        raise GearDesignError(
            f"{name} must be an iterable of integers >= 1; got {values!r}"
        ) from None
    if not items:
        raise GearDesignError(f"{name} must contain at least one integer >= 1; got {values!r}")
    checked = sorted({require_int(name, v, low=1) for v in items})
    return tuple(checked)


def freeze(*arrays: np.ndarray) -> None:
    """Make result arrays read-only, so that a frozen result dataclass is frozen all the way."""
    for array in arrays:
        array.setflags(write=False)
