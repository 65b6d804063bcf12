"""The parameters a calibration may fit: names, bounds, scales, and how each is set on a rig.

A name is a path into the rig: ``bearing_stiffness`` (all four supports),
``bearing_stiffness.pinion`` (both directions of one gear), ``bearing_stiffness.gear.y``
(one support), the same for ``bearing_damping``; ``mesh_damping_ratio``,
``friction_coefficient``, ``pinion_torque``; ``housing.mass``, ``housing.mount_frequency_hz``,
``housing.damping_ratio``; ``errors.<field>`` (any scalar of ``GearErrors``); and
``sensor_direction_deg`` (the sensor, not the system).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from geardyn._errors import GearDesignError
from geardyn._validate import require_bool, require_real, suggest

__all__ = ["PARAMETER_NAMES", "Parameter", "Rig", "get_value", "set_value"]

_SIDES = ("pinion", "gear")
_DIRECTIONS = ("x", "y")
_SCALAR_SYSTEM = ("mesh_damping_ratio", "friction_coefficient", "pinion_torque")
_HOUSING = ("mass", "mount_frequency_hz", "damping_ratio")
_ERRORS = ("pinion_runout", "pinion_runout_phase_deg", "gear_runout", "gear_runout_phase_deg",
           "pinion_eccentricity", "pinion_eccentricity_phase_deg", "gear_eccentricity",
           "gear_eccentricity_phase_deg")


def _support_names(kind: str) -> list[str]:
    names = [kind]
    for side in _SIDES:
        names.append(f"{kind}.{side}")
        names += [f"{kind}.{side}.{d}" for d in _DIRECTIONS]
    return names


PARAMETER_NAMES = tuple(
    _support_names("bearing_stiffness") + _support_names("bearing_damping") + list(_SCALAR_SYSTEM)
    + [f"housing.{k}" for k in _HOUSING] + [f"errors.{k}" for k in _ERRORS]
    + ["sensor_direction_deg"])

# log scale for quantities that span decades; linear for ratios, angles and errors (which may
# be fitted down to zero)
_LOG = ("bearing_stiffness", "bearing_damping", "pinion_torque", "housing.mass",
        "housing.mount_frequency_hz")


@dataclass(frozen=True)
class Parameter:
    """One fitted parameter: its name (module docstring), bounds and scale.

    Parameters
    ----------
    name : str
    low, high : float
        Bounds in the parameter's SI unit (degrees for ``*_deg``), low < high.
    log : bool, optional
        Search on a log scale (needs low > 0); default: log for stiffness, damping, torque,
        housing mass and mount frequency, linear otherwise.

    Examples
    --------
    >>> from geardyn.calibration import Parameter
    >>> p = Parameter("bearing_stiffness.pinion", 1e7, 1e9)
    >>> p.log, p.to_unit(1e8), round(p.from_unit(0.5))
    (True, 0.5, 100000000)
    """

    name: str
    low: float
    high: float
    log: bool | None = None

    def __post_init__(self):
        if self.name not in PARAMETER_NAMES:
            raise GearDesignError(f"calibration parameter must be one of "
                                  f"{', '.join(PARAMETER_NAMES)}; got {self.name!r}"
                                  f"{suggest(self.name, PARAMETER_NAMES)}")
        low = require_real(f"{self.name}.low", self.low)
        high = require_real(f"{self.name}.high", self.high)
        if not high > low:
            raise GearDesignError(f"{self.name}: high must be > low; got low={low!r}, "
                                  f"high={high!r}")
        log = self.log
        if log is None:
            log = any(self.name.startswith(p) for p in _LOG)
        log = require_bool(f"{self.name}.log", log)
        if log and low <= 0.0:
            raise GearDesignError(f"{self.name}: a log-scale parameter needs low > 0; got "
                                  f"{low!r}")
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)
        object.__setattr__(self, "log", bool(log))

    def to_unit(self, value: float) -> float:
        """The value on the search scale.

        Parameters
        ----------
        value : float
            In the parameter's unit.

        Returns
        -------
        float
            0 at ``low``, 1 at ``high`` (log or linear in between).
        """
        if self.log:
            return math.log(value / self.low) / math.log(self.high / self.low)
        return (value - self.low) / (self.high - self.low)

    def from_unit(self, u: float) -> float:
        """The value at a point of the search scale.

        Parameters
        ----------
        u : float
            In [0, 1] (clipped).

        Returns
        -------
        float
            The value in the parameter's unit.
        """
        u = min(max(float(u), 0.0), 1.0)
        if self.log:
            return self.low * (self.high / self.low) ** u
        return self.low + u * (self.high - self.low)


@dataclass(frozen=True)
class Rig:
    """What a calibration changes: the gear system and the sensor direction.

    Parameters
    ----------
    system : GearSystem
    sensor_direction_deg : float, optional
        Sensor axis from the x towards the y axis [deg]; None: 90 (the line of action).

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.calibration import Rig
    >>> Rig(geardyn.reference_system(), 45.0).sensor_direction_deg
    45.0
    """

    system: Any
    sensor_direction_deg: float | None = None

    def __post_init__(self):
        from geardyn._validate import require_in_range
        from geardyn.dynamics.model import GearSystem

        if not isinstance(self.system, GearSystem):
            raise GearDesignError(f"system must be a GearSystem (the rig to calibrate); got "
                                  f"{type(self.system).__name__} {self.system!r}"[:200])
        if self.sensor_direction_deg is not None:
            object.__setattr__(self, "sensor_direction_deg", require_in_range(
                "sensor_direction_deg", self.sensor_direction_deg, -360.0, 360.0))


def get_value(rig: Rig, name: str) -> float:
    """The current value of a parameter on a rig (a support group: its first member)."""
    system = rig.system
    head, _, rest = name.partition(".")
    if head in ("bearing_stiffness", "bearing_damping"):
        values = getattr(system, head)
        side, _, direction = rest.partition(".")
        i = _SIDES.index(side) if side else 0
        j = _DIRECTIONS.index(direction) if direction else (1 if side else 1)
        return float(values[i][j])
    if head == "housing":
        return float(getattr(system.housing, rest))
    if head == "errors":
        errors = system.errors
        return 0.0 if errors is None else float(getattr(errors, rest))
    if head == "sensor_direction_deg":
        return 90.0 if rig.sensor_direction_deg is None else float(rig.sensor_direction_deg)
    return float(getattr(system, head))


def set_value(rig: Rig, name: str, value: float) -> Rig:
    """A new rig with one parameter set (validated by the specs themselves)."""
    from geardyn.dynamics.errors import GearErrors

    system = rig.system
    head, _, rest = name.partition(".")
    if head in ("bearing_stiffness", "bearing_damping"):
        values = [list(row) for row in getattr(system, head)]
        side, _, direction = rest.partition(".")
        for i, s in enumerate(_SIDES):
            if side and s != side:
                continue
            for j, d in enumerate(_DIRECTIONS):
                if not direction or d == direction:
                    values[i][j] = value
        system = dataclasses.replace(system, **{head: tuple(tuple(r) for r in values)})
    elif head == "housing":
        if system.housing is None:
            raise GearDesignError(f"{name} needs a housing on the rig; the system has none")
        fields = {"mass": system.housing.mass, "damping_ratio": system.housing.damping_ratio,
                  "mount_frequency_hz": system.housing.mount_frequency_hz}
        fields[rest] = value
        from geardyn.dynamics.housing import Housing

        system = dataclasses.replace(system, housing=Housing(**fields))
    elif head == "errors":
        errors = system.errors if system.errors is not None else GearErrors()
        system = dataclasses.replace(system, errors=dataclasses.replace(errors, **{rest: value}))
    elif head == "sensor_direction_deg":
        return Rig(system, float(value))
    else:
        system = dataclasses.replace(system, **{head: value})
    return Rig(system, rig.sensor_direction_deg)
