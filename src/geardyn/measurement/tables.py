"""The ``[chain]`` table of a config or sweep spec, to and from a ``MeasurementChain``.

::

    [chain.speed]          drift_std, drift_time_constant, periodic_amplitude, periodic_order,
                           periodic_phase_deg
    [[chain.shaft_lines]]  shaft, order, level_db, phase_deg
    [[chain.tones]]        frequency_hz, level_db, phase_deg
    [chain.impulses]       rate_hz, level_db, ring_hz, damping_ratio
    [chain.sensor]         sensitivity, resonance_hz, quality_factor, lowpass_hz, lowpass_order
    [chain.noise]          level_db, exponent, band_hz

Every part is optional; the specs check the values, this module the keys (a typo is refused
with a suggestion, the message names the key path).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from geardyn._errors import GearDesignError
from geardyn._validate import suggest
from geardyn.measurement.chain import MeasurementChain
from geardyn.measurement.sensor import SensorPath
from geardyn.measurement.sources import ColouredNoise, ImpulsiveNoise, ShaftLine, ToneLine
from geardyn.measurement.speed import SpeedFluctuation

__all__ = ["chain_from_table", "chain_to_table"]

_SINGLE = {"speed": SpeedFluctuation, "impulses": ImpulsiveNoise, "sensor": SensorPath,
           "noise": ColouredNoise}
_MANY = {"shaft_lines": ShaftLine, "tones": ToneLine}


def _build(cls, table, path, source):
    if not isinstance(table, Mapping):
        raise GearDesignError(f"{source}: [{path}] must be a table; got {table!r}")
    names = [f.name for f in dataclasses.fields(cls)]
    for key in table:
        if key not in names:
            raise GearDesignError(f"{source}: unknown key {path}.{key}; allowed: "
                                  f"{', '.join(names)}{suggest(key, names)}")
    try:
        return cls(**table)
    except GearDesignError as exc:
        raise GearDesignError(f"{source}: [{path}] {exc}") from None


def chain_from_table(table: Any, source: str = "<config>") -> MeasurementChain:
    """A ``MeasurementChain`` from a parsed ``[chain]`` table (module docstring)."""
    if not isinstance(table, Mapping):
        raise GearDesignError(f"{source}: [chain] must be a table; got {table!r}")
    allowed = [*_SINGLE, *_MANY]
    parts: dict[str, Any] = {}
    for key, value in table.items():
        if key not in allowed:
            raise GearDesignError(f"{source}: unknown table chain.{key}; allowed: "
                                  f"{', '.join(allowed)}{suggest(key, allowed)}")
        if key in _SINGLE:
            parts[key] = _build(_SINGLE[key], value, f"chain.{key}", source)
        else:
            if not isinstance(value, list):
                raise GearDesignError(f"{source}: chain.{key} must be an array of tables "
                                      f"([[chain.{key}]]); got {value!r}")
            parts[key] = tuple(_build(_MANY[key], item, f"chain.{key}[{i}]", source)
                               for i, item in enumerate(value))
    return MeasurementChain(**parts)


def chain_to_table(chain: MeasurementChain) -> dict[str, Any]:
    """The ``[chain]`` table of a chain (parts that are on; ``None`` fields left out)."""
    out: dict[str, Any] = {}
    for key in _SINGLE:
        part = getattr(chain, key)
        if part is not None:
            out[key] = {k: (list(v) if isinstance(v, tuple) else v)
                        for k, v in dataclasses.asdict(part).items() if v is not None}
    for key in _MANY:
        parts = getattr(chain, key)
        if parts:
            out[key] = [dataclasses.asdict(p) for p in parts]
    return out
