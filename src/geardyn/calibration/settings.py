"""The ``[calibration]`` table of a rig config, and the fitted rig written back as TOML.

::

    [calibration]
    harmonics = [1, 2, 3, 4]          # mesh harmonics whose levels (re the largest) are fitted
    sideband_harmonics = [1]          # harmonics whose first sidebands (+-f_p, +-f_g) are fitted
    samples = 40                      # Latin-hypercube points of the global start
    generations = 15                  # differential-evolution generations on them (0: none)
    starts = 2                        # local least-squares runs from the best of them
    max_evaluations = 80              # simulations per local run, at most
    seed = 0
    sigma_db = 1.0                    # feature scatter assumed by the identifiability statement
    [[calibration.parameters]]
    name = "bearing_stiffness.pinion"  # geardyn.calibration.PARAMETER_NAMES
    low = 1e7
    high = 1e9
    log = true                         # optional (default by the parameter's kind)
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from geardyn._errors import GearDesignError
from geardyn._validate import require_in_range, require_int, suggest
from geardyn.calibration.parameters import Parameter

__all__ = ["CalibrationSettings", "fitted_tables", "parse_calibration"]

_KEYS = ("harmonics", "sideband_harmonics", "samples", "generations", "starts",
         "max_evaluations", "seed", "sigma_db", "parameters", "weights")
_PARAMETER_KEYS = ("name", "low", "high", "log")


@dataclass(frozen=True)
class CalibrationSettings:
    """The validated ``[calibration]`` table (module docstring)."""

    parameters: tuple
    harmonics: tuple = (1, 2, 3, 4)
    sideband_harmonics: tuple = (1,)
    samples: int = 40
    generations: int = 15
    starts: int = 2
    max_evaluations: int = 80
    seed: int = 0
    sigma_db: float = 1.0
    weights: Mapping | None = None

    def options(self) -> dict[str, Any]:
        """Keyword arguments of ``geardyn.calibration.calibrate``."""
        return {"harmonics": self.harmonics, "sideband_harmonics": self.sideband_harmonics,
                "samples": self.samples, "generations": self.generations,
                "starts": self.starts,
                "max_evaluations": self.max_evaluations, "seed": self.seed,
                "sigma_db": self.sigma_db, "weights": dict(self.weights or {})}


def _ints(source, key, value, low, high):
    if not isinstance(value, list) or not value:
        raise GearDesignError(f"{source}: calibration.{key} must be a non-empty list of "
                              f"integers; got {value!r}")
    return tuple(require_int(f"{source}: calibration.{key}[{i}]", v, low, high)
                 for i, v in enumerate(value))


def parse_calibration(table: Any, source: str = "<config>") -> CalibrationSettings:
    """Validate a ``[calibration]`` table; messages name the key path and the value found."""
    if not isinstance(table, Mapping):
        raise GearDesignError(f"{source}: [calibration] must be a table; got {table!r}")
    for key in table:
        if key not in _KEYS:
            raise GearDesignError(f"{source}: unknown key calibration.{key}; allowed: "
                                  f"{', '.join(_KEYS)}{suggest(key, _KEYS)}")
    items = table.get("parameters")
    if not isinstance(items, list) or not items:
        raise GearDesignError(f"{source}: calibration.parameters must be a non-empty array of "
                              f"tables ([[calibration.parameters]] name, low, high); got "
                              f"{items!r}")
    parameters = []
    for i, item in enumerate(items):
        path = f"calibration.parameters[{i}]"
        if not isinstance(item, Mapping):
            raise GearDesignError(f"{source}: {path} must be a table; got {item!r}")
        for key in item:
            if key not in _PARAMETER_KEYS:
                raise GearDesignError(f"{source}: unknown key {path}.{key}; allowed: "
                                      f"{', '.join(_PARAMETER_KEYS)}"
                                      f"{suggest(key, _PARAMETER_KEYS)}")
        missing = [k for k in ("name", "low", "high") if k not in item]
        if missing:
            raise GearDesignError(f"{source}: {path} needs {', '.join(missing)}")
        try:
            parameters.append(Parameter(item["name"], item["low"], item["high"],
                                        item.get("log")))
        except GearDesignError as exc:
            raise GearDesignError(f"{source}: {path}: {exc}") from None
    out: dict[str, Any] = {"parameters": tuple(parameters)}
    if "harmonics" in table:
        out["harmonics"] = _ints(source, "harmonics", table["harmonics"], 1, 50)
    if "sideband_harmonics" in table:
        out["sideband_harmonics"] = _ints(source, "sideband_harmonics",
                                          table["sideband_harmonics"], 1, 50)
    for key, low, high in (("samples", 0, 100_000), ("generations", 0, 10_000),
                           ("starts", 1, 100),
                           ("max_evaluations", 1, 100_000), ("seed", 0, 2**63 - 1)):
        if key in table:
            out[key] = require_int(f"{source}: calibration.{key}", table[key], low, high)
    if "sigma_db" in table:
        out["sigma_db"] = require_in_range(f"{source}: calibration.sigma_db", table["sigma_db"],
                                           0.0, 100.0, low_open=True)
    if "weights" in table:
        weights = table["weights"]
        if not isinstance(weights, Mapping):
            raise GearDesignError(f"{source}: calibration.weights must be a table of feature "
                                  f"= weight; got {weights!r}")
        out["weights"] = {str(k): require_in_range(f"{source}: calibration.weights.{k}", v,
                                                   0.0, 1e6) for k, v in weights.items()}
    return CalibrationSettings(**out)


def fitted_tables(config: Mapping[str, Any], result) -> dict[str, Any]:
    """The rig config's tables with the fitted values written in (a deep copy)."""
    import copy

    tables = copy.deepcopy(dict(config))
    system = result.rig.system
    sys_table = tables.setdefault("system", {})
    for p, value in zip(result.parameters, result.fitted, strict=True):
        head, _, rest = p.name.partition(".")
        if head in ("bearing_stiffness", "bearing_damping"):
            values = getattr(system, head)
            sys_table[head] = [[float(v) for v in row] for row in values]
        elif head == "housing":
            housing = sys_table.setdefault("housing", {})
            housing.pop("mount_stiffness", None)
            housing.update(mass=float(system.housing.mass),
                           mount_frequency_hz=float(system.housing.mount_frequency_hz),
                           damping_ratio=float(system.housing.damping_ratio))
        elif head == "errors":
            sys_table.setdefault("errors", {})[rest] = float(value)
        elif head == "sensor_direction_deg":
            tables.setdefault("simulation", {})["sensor_direction_deg"] = float(value)
        elif head == "pinion_torque":
            tables.setdefault("operation", {})["pinion_torque"] = float(value)
        else:
            sys_table[head] = float(value)
    return tables


def strip_calibration(tables: Mapping[str, Any]) -> dict[str, Any]:
    """The config's tables without ``[calibration]`` (which ``geardyn simulate`` ignores)."""
    return {k: v for k, v in tables.items() if k != "calibration"}
