"""Validation helpers: each raises GearDesignError naming parameter, allowed range and value.

Every spec validates its fields once, at construction, with these helpers, so that a user
reads ``poisson_ratio must be in [0, 0.5); got 0.7`` instead of a NaN three modules later.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable
from numbers import Integral, Real

import numpy as np

from geardyn._errors import GearDesignError

__all__ = [
    "require_choice",
    "require_finite_array",
    "require_int",
    "require_in_range",
    "require_positive",
    "require_real",
    "suggest",
]


def require_real(name: str, value: object) -> float:
    """Return ``value`` as a finite float, or raise naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise GearDesignError(f"{name} must be a finite real number; got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise GearDesignError(f"{name} must be a finite real number; got {value!r}")
    return value


def require_positive(name: str, value: object, *, allow_zero: bool = False) -> float:
    """Return ``value`` as a float > 0 (>= 0 with ``allow_zero``), or raise."""
    value = require_real(name, value)
    if value < 0 or (value == 0 and not allow_zero):
        bound = "[0, inf)" if allow_zero else "(0, inf)"
        raise GearDesignError(f"{name} must be in {bound}; got {value!r}")
    return value


def require_in_range(
    name: str,
    value: object,
    low: float,
    high: float,
    *,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """Return ``value`` as a float inside the interval, or raise naming the interval."""
    value = require_real(name, value)
    too_low = value <= low if low_open else value < low
    too_high = value >= high if high_open else value > high
    if too_low or too_high:
        left = "(" if low_open else "["
        right = ")" if high_open else "]"
        raise GearDesignError(f"{name} must be in {left}{low:g}, {high:g}{right}; got {value!r}")
    return value


def require_int(name: str, value: object, low: int | None = None, high: int | None = None) -> int:
    """Return ``value`` as an int inside [low, high] (either bound may be None), or raise."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise GearDesignError(f"{name} must be an integer; got {value!r}")
    value = int(value)
    if (low is not None and value < low) or (high is not None and value > high):
        lo = "-inf" if low is None else str(low)
        hi = "inf" if high is None else str(high)
        raise GearDesignError(f"{name} must be an integer in [{lo}, {hi}]; got {value!r}")
    return value


def suggest(value: str, allowed: Iterable[str]) -> str:
    """Return ``" (did you mean 'x'?)"`` for a likely typo of one of ``allowed``, else ``""``."""
    close = difflib.get_close_matches(str(value), list(allowed), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def require_choice(name: str, value: object, allowed: Iterable[str]) -> str:
    """Return ``value`` if it is one of ``allowed``, else raise listing them (with a typo hint)."""
    allowed = tuple(allowed)
    if value not in allowed:
        choices = ", ".join(repr(a) for a in allowed)
        raise GearDesignError(
            f"{name} must be one of {choices}; got {value!r}{suggest(str(value), allowed)}"
        )
    return value  # type: ignore[return-value]


def require_finite_array(name: str, value: object, *, ndim: int | None = None) -> np.ndarray:
    """Return ``value`` as a float array with no NaN/inf (and ``ndim`` dims if given), or raise."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise GearDesignError(
            f"{name} must be an array of real numbers; got {type(value).__name__}") from exc
    if ndim is not None and array.ndim != ndim:
        raise GearDesignError(f"{name} must be a {ndim}-D array; got shape {array.shape}")
    bad = ~np.isfinite(array)
    if bad.any():
        first = int(np.flatnonzero(bad.ravel())[0])
        raise GearDesignError(
            f"{name} must be finite everywhere; got {float(array.ravel()[first])!r} "
            f"at flat index {first}"
        )
    return array
