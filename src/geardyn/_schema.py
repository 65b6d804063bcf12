"""One schema: the unit, range and default of every spec field, declared once beside the field.

A spec field is declared with :func:`spec_field`, which stores a :class:`Param` in the dataclass
field's metadata. From it:

- the spec's own ``__post_init__`` checks the value (:func:`check_fields`, :meth:`Param.check`:
  the message names the field, the allowed range with its unit and the value given);
- the TOML config (``geardyn.config``) derives its tables' checks, key paths and typo hints
  (:func:`params` of ``Gear``, ``Material``, ``GearSystem``, ``Housing``, the faults,
  ``StiffnessOptions``, ``Scenario``, ``Sensor``, ``Noise``);
- the dataset sweep axes (``geardyn.datasets.spec.AXES``) are every ``GearSystem`` field with a
  numeric range, plus the noise level.

Checks that relate two fields (a dedendum below the addendum, a bore beyond the root circle) stay
in the spec; the schema holds the bounds that hold whatever the other fields are.

This module also holds the names every stage has to agree on and imports no stage.

Sensor: where a signal is measured when nobody says -- on the housing, as the seed measured
("radially on the gearbox housing"). The one default of ``Response.signal``, ``Scenario``'s
``Sensor``, configs (``[simulation] sensor_location``) and dataset specs.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import MISSING, dataclass
from typing import Any

from geardyn._validate import require_choice, require_in_range, require_int

DEFAULT_SENSOR_LOCATION = "housing"
SENSOR_LOCATIONS = ("housing", "pinion", "gear")
SENSOR_UNITS = {"acceleration": "m/s^2", "velocity": "m/s", "displacement": "m"}
SENSOR_QUANTITIES = tuple(SENSOR_UNITS)

KINDS = ("real", "int", "str", "real_or_list", "spec")


@dataclass(frozen=True)
class Param:
    """What one spec field accepts.

    Parameters
    ----------
    unit : str
        SI unit of the value (``"-"``: dimensionless; ``"deg"``, ``"rpm"``, ``"Hz"`` where the
        field's name says so).
    low, high : float or None
        Bounds (None: open-ended).
    low_open, high_open : bool
        Whether the bound itself is excluded.
    kind : {"real", "int", "str", "real_or_list", "spec"}
        ``real_or_list``: a number or nested lists of numbers (bearing values per gear and
        direction), each within the bounds; ``spec``: another spec (a table in a config).
    choices : tuple of str
        The allowed values of a ``str`` field.
    optional : bool
        None is accepted (it means "derive it", e.g. ``bore_radius``).
    sweep : bool
        Whether a dataset may sweep it (a ``GearSystem`` field with a numeric range).
    """

    unit: str = "-"
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    kind: str = "real"
    choices: tuple[str, ...] = ()
    optional: bool = False
    sweep: bool = True

    def check(self, name: str, value: Any, units: bool = False) -> Any:
        """Return the validated value of field ``name``, or raise ``GearDesignError``.

        Parameters
        ----------
        name : str
            Field name (or key path) used in the message.
        value : object
        units : bool
            Put the unit after the range in the message (the geometry specs' wording).

        Returns
        -------
        object
            The value (a float for ``real``, an int for ``int``).
        """
        if value is None and self.optional:
            return None
        if self.kind == "str":
            return require_choice(name, value, self.choices)
        if self.kind == "int":
            return require_int(name, value, None if self.low is None else int(self.low),
                               None if self.high is None else int(self.high))
        if self.kind in ("real", "real_or_list"):
            from geardyn._errors import GearDesignError

            try:
                return require_in_range(name, value,
                                        -math.inf if self.low is None else self.low,
                                        math.inf if self.high is None else self.high,
                                        low_open=self.low_open or self.low is None,
                                        high_open=self.high_open or self.high is None)
            except GearDesignError as exc:
                if not units or self.unit in ("-", ""):
                    raise
                raise GearDesignError(str(exc).replace("; got", f" {self.unit}; got", 1)) \
                    from None
        return value

    def config_check(self) -> tuple:
        """The check tuple of ``geardyn.config`` (kind, low, high, brackets) or (kind, choices).

        Returns
        -------
        tuple
        """
        if self.kind == "str":
            return ("str", self.choices)
        if self.kind == "spec":
            return ("spec",)
        brackets = ("(" if self.low_open else "[") + ("<" if self.high_open else "")
        return (self.kind, self.low, self.high, brackets)

    @property
    def numeric(self) -> bool:
        """True for a number with a range (a possible sweep axis)."""
        return self.kind in ("real", "int", "real_or_list")


def spec_field(default: Any = MISSING, *, default_factory: Any = MISSING, **param: Any) -> Any:
    """A dataclass field that carries its :class:`Param` (unit, range...) in its metadata.

    Parameters
    ----------
    default, default_factory
        As ``dataclasses.field``.
    **param
        The :class:`Param` fields.

    Returns
    -------
    dataclasses.Field
    """
    meta = {"param": Param(**param)}
    if default_factory is not MISSING:
        return dataclasses.field(default_factory=default_factory, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def params(cls: Any) -> dict[str, Param]:
    """The :class:`Param` of every schema field of a spec class, in field order.

    Parameters
    ----------
    cls : type or instance
        A dataclass whose fields were declared with :func:`spec_field`.

    Returns
    -------
    dict of str to Param
    """
    return {f.name: f.metadata["param"] for f in dataclasses.fields(cls)
            if "param" in f.metadata}


def check_fields(spec: Any, names: tuple[str, ...] | None = None, prefix: str = "",
                 units: bool = False) -> None:
    """Check (and normalise, e.g. int -> float) the schema fields of a frozen spec in place.

    Parameters
    ----------
    spec : dataclass instance
    names : tuple of str, optional
        Which fields (default: every schema field whose kind is checked here).
    prefix : str
        Put before the field name in messages (``"housing "``).
    units : bool
        Put the unit after the range in messages.
    """
    for name, param in params(spec).items():
        if names is not None and name not in names:
            continue
        if param.kind in ("spec", "real_or_list"):
            continue  # the spec normalises these itself
        object.__setattr__(spec, name, param.check(prefix + name, getattr(spec, name), units))
