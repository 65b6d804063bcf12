"""Validation helpers: each raises GearDesignError naming parameter, allowed range and value.

Every spec validates its fields once, at construction, with these helpers, so that a user
reads ``poisson_ratio must be in [0, 0.5); got 0.7`` instead of a NaN three modules later.
"""

from __future__ import annotations

import difflib
import math
import os
from collections.abc import Iterable, Mapping
from numbers import Integral, Real

import numpy as np

from geardyn._errors import GearDesignError

__all__ = [
    "memory_limit",
    "require_bool",
    "require_choice",
    "require_instance",
    "require_memory",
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


def require_bool(name: str, value: object) -> bool:
    """Return ``value`` if it is True or False (numpy bools too), else raise.

    A string such as ``"no"`` is truthy in Python; taking it as True would silently do the
    opposite of what was asked.
    """
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise GearDesignError(f"{name} must be True or False; got {_short(value)}")


def require_instance(name: str, value: object, types, what: str) -> object:
    """Return ``value`` if it is an instance of ``types``, else raise saying ``what`` it must be."""
    if not isinstance(value, types):
        raise GearDesignError(f"{name} must be {what}; got {type(value).__name__} "
                              f"{_short(value)}")
    return value


def _short(value: object, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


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
    # only text is compared: an array would make `in` ambiguous, a number never matches
    if not isinstance(value, str) or value not in allowed:
        choices = ", ".join(repr(a) for a in allowed)
        raise GearDesignError(
            f"{name} must be one of {choices}; got {value!r}{suggest(str(value), allowed)}"
        )
    return value


def require_finite_array(name: str, value: object, *, ndim: int | None = None) -> np.ndarray:
    """Return ``value`` as a float array with no NaN/inf (and ``ndim`` dims if given), or raise."""
    # np.asarray(..., dtype=float) parses "0.023" and drops an imaginary part: refuse both
    raw = value if isinstance(value, np.ndarray) else None
    if isinstance(value, (str, bytes)) or (raw is not None and raw.dtype.kind not in "iuf"):
        raise GearDesignError(f"{name} must be real numbers [not text, bool or complex]; got "
                              f"{_short(value)}")
    try:
        if raw is None:
            raw = np.asarray(value)
            if raw.dtype.kind not in "iuf":
                raise TypeError(raw.dtype)
        array = np.asarray(raw, dtype=float)
    except (TypeError, ValueError) as exc:
        raise GearDesignError(
            f"{name} must be an array of real numbers; got {type(value).__name__} "
            f"{_short(value)}") from exc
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


# --------------------------------------------------------------------------------------------
# size estimates: refuse an allocation that cannot fit before making it
# --------------------------------------------------------------------------------------------
MEMORY_ENV = "GEARDYN_MAX_MEMORY"


def memory_limit() -> float:
    """The largest working memory one geardyn call may ask for [bytes].

    ``GEARDYN_MAX_MEMORY`` (bytes, e.g. ``4e9``) if set, else half of this machine's physical
    memory (8 GB where it cannot be read): the rest is left to the interpreter, the other
    processes and the copies numpy makes along the way.
    """
    text = os.environ.get(MEMORY_ENV)
    if text:
        try:
            limit = float(text)
        except ValueError:
            limit = math.nan
        if not (math.isfinite(limit) and limit > 0):
            raise GearDesignError(f"{MEMORY_ENV} must be a number of bytes > 0 (e.g. 4e9); "
                                  f"got {text!r}")
        return limit
    try:
        return 0.5 * os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, OSError, ValueError):  # no sysconf (Windows)
        return 8e9


def format_bytes(n: float) -> str:
    """``"3.52 GB"``: decimal units, three significant digits."""
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} B"


def require_memory(what: str, nbytes: float, parameters: Mapping[str, object],
                   detail: str = "") -> None:
    """Raise before ``what`` allocates ``nbytes`` if that exceeds :func:`memory_limit`.

    The message gives the estimate, the limit, and the parameters that set the size with
    their values (the ones to change), e.g.
    ``mesh_stiffness would need about 759 TB (2.3e+12 angle points ...), above the limit of
    12.6 GB (...): lower revolutions or points_per_mesh by a factor of at least 6.01e+04; got
    revolutions=100000, points_per_mesh=1000000``.
    """
    limit = memory_limit()
    if nbytes <= limit:
        return
    given = ", ".join(f"{k}={v!r}" for k, v in parameters.items())
    names = " or ".join(parameters)
    extra = f" ({detail})" if detail else ""
    raise GearDesignError(
        f"{what} would need about {format_bytes(nbytes)}{extra}, above the limit of "
        f"{format_bytes(limit)} (half the memory; {MEMORY_ENV} sets it): lower {names} by a "
        f"factor of at least {nbytes / limit:.3g}; got {given}")
