"""The sweep spec: which labelled signals a dataset holds, as TOML or as Python objects.

A sweep spec is a simulation config (``geardyn simulate``: ``[gears]``, ``[system]``,
``[operation]``, ``[stiffness]``, all optional, over the reference rig) plus what to vary::

    [dataset]      name, seed, duration, fs, settle, samples_per_combination,
                   signals, indicators, dtype
    [axes]         pinion_speed_rpm, pinion_torque, friction_coefficient, snr_db, and any other
                   GearSystem field with a range (bearing_stiffness, mesh_damping_ratio...);
                   gear errors errors.<field> (errors.gear_runout...) and the measurement
                   chain's parts chain.<part>.<field> (chain.speed.drift_std,
                   chain.noise.level_db...), each a label column of its own
    [[cases]]      label, and its faults:
    [[cases.faults]]  type = "crack" | "pit" | "missing", plus that fault's fields

An axis or a fault field is a number, a list of numbers (a grid) or a seeded random draw
``{ random = "uniform" | "loguniform" | "integers", low = .., high = .., count = .. }``. The dataset
is the full product: cases x fault-field grids x speed x torque x friction x SNR x
``samples_per_combination`` (replicates that differ only in their noise). Every key is validated
when the spec is constructed, with the key path, the allowed values and the value found, so that a
bad spec is refused before any work starts.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from geardyn._errors import GearDesignError
from geardyn._schema import DEFAULT_SENSOR_LOCATION, SENSOR_LOCATIONS, params
from geardyn._validate import suggest
from geardyn.config import (
    _check_value,
    dump_toml,
    fault_types,
    parse_simulation_config,
    read_toml,
)

__all__ = [
    "AXES",
    "INDICATORS",
    "SIGNALS",
    "FaultCase",
    "Random",
    "SweepSpec",
    "load_spec",
    "parse_spec",
]

#: Signals a dataset can store, with their units. Noise is added to the sensor signal only: the
#: mesh force and the transmission error are model quantities, not measurements.
SIGNALS = {"acceleration": "m/s^2", "mesh_force": "N", "transmission_error": "m"}

#: Condition indicators a dataset can store: ``geardyn.signals.indicators(...).as_dict()`` of the
#: noisy sensor signal, all computed on its time-synchronous average over the pinion revolution
#: (``ser_hN``: sideband energy ratio around the N-th mesh harmonic, sidebands 1..6).
INDICATORS = ("rms", "peak", "crest_factor", "kurtosis", "fm0", "fm4", "na4", "m6a", "m8a",
              "energy_ratio", "ser_h1", "ser_h2", "ser_h3")

#: Sweepable axes: (check as in geardyn.config, unit), derived from the field metadata of
#: ``GearSystem`` (every field with a numeric range: speed, torque and friction first, as the
#: samples are ordered, then the others in field order; a bearing value sweeps all four supports
#: at once) and of ``Noise`` (snr_db). Not given = the base system's value; snr_db not given = no
#: noise (``inf``).
_FIRST_AXES = ("pinion_speed_rpm", "pinion_torque", "friction_coefficient")


def _axes() -> dict[str, tuple[tuple, str]]:
    from geardyn.dynamics.model import GearSystem
    from geardyn.scenario import Noise

    fields = {name: p for name, p in params(GearSystem).items() if p.numeric and p.sweep}
    order = [*_FIRST_AXES, *(name for name in fields if name not in _FIRST_AXES)]
    out = {}
    for name in order:
        check = fields[name].config_check()
        if check[0] == "real_or_list":  # swept as one number
            check = ("real", *check[1:])
        out[name] = (check, fields[name].unit)
    out.update(_nested_axes())
    snr = params(Noise)["snr_db"]
    out["snr_db"] = (snr.config_check(), snr.unit)
    return out


def _unit(name: str) -> str:
    for suffix, unit in (("_hz", "Hz"), ("_deg", "deg"), ("_db", "dB"), ("_runout", "m"),
                         ("_eccentricity", "m"), ("_time_constant", "s")):
        if name.endswith(suffix):
            return unit
    return "-"


def nested_axis_classes() -> dict[str, type]:
    """``{"errors": GearErrors, "chain.speed": SpeedFluctuation, ...}``: the specs whose scalar
    fields are sweep axes ``errors.<field>`` and ``chain.<part>.<field>`` (the chain's parts
    of which there is one; its lists of lines are not swept)."""
    from geardyn.dynamics.errors import GearErrors
    from geardyn.measurement.tables import _SINGLE

    return {"errors": GearErrors, **{f"chain.{part}": cls for part, cls in _SINGLE.items()}}


_INT_BOUNDS = {"lowpass_order": (1, 16)}  # SensorPath's


def _nested_axes() -> dict[str, tuple[tuple, str]]:
    """The gear errors' and the chain parts' number fields as axes. Their ranges are checked by
    building the spec with each value (``SweepSpec._check_nested_axes``), so the check here
    is only the kind of number."""
    out = {}
    for prefix, cls in nested_axis_classes().items():
        for f in dataclasses.fields(cls):
            kind = str(f.type).split(" ")[0]
            if kind in ("float", "int"):
                # an int field's bounds here too, so that a fraction is refused with them
                check = (("int", *_INT_BOUNDS[f.name], "[") if kind == "int"
                         else ("real", None, None, "["))
                out[f"{prefix}.{f.name}"] = (check, _unit(f.name))
    return out


def _refuse_varied_base(source: str, base: Mapping) -> None:
    """A list or random draw in the base's [system.errors] or [chain.<part>] table would be
    read as one value: point to the axis that varies it."""
    tables = {}
    system = base.get("system", {})
    if isinstance(system, Mapping) and isinstance(system.get("errors"), Mapping):
        tables["errors"] = system["errors"]
    chain = base.get("chain", {})
    if isinstance(chain, Mapping):
        tables.update({f"chain.{part}": table for part, table in chain.items()
                       if isinstance(table, Mapping)})
    for prefix, table in tables.items():
        for key, value in table.items():
            axis = f"{prefix}.{key}"
            if axis in AXES and isinstance(value, (list, tuple, Mapping)):
                where = "system.errors" if prefix == "errors" else prefix
                raise GearDesignError(
                    f"{source}: [{where}] {key} must be one number (the base of every sample); "
                    f"got {value!r}: to vary it over the samples, make it an axis: [axes] "
                    f"{axis} = {_values_hint(value)}")


def _values_hint(value: Any) -> str:
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k} = {v!r}" for k, v in value.items()) + "}"
    return repr(list(value))


def _flatten_axes(axes: Mapping) -> dict[str, Any]:
    """``[axes] errors.pinion_runout = ...`` and ``chain.speed.drift_std = ...`` arrive from
    TOML as nested tables: their leaves (a value, a list or a random draw) get dotted keys."""
    out: dict[str, Any] = {}
    for key, value in axes.items():
        if key in ("errors", "chain") and isinstance(value, Mapping):
            for sub, inner in value.items():
                name = f"{key}.{sub}"
                if key == "chain" and isinstance(inner, Mapping) and "random" not in inner:
                    out.update({f"{name}.{leaf}": v for leaf, v in inner.items()})
                else:
                    out[name] = inner
        else:
            out[key] = value
    return out


AXES = _axes()
_SNR_CHECK = AXES["snr_db"][0]  # and inf: no noise
_DISTRIBUTIONS = ("uniform", "loguniform", "integers")
_DTYPES = ("float32", "float64")
_BASE_TABLES = ("gears", "system", "operation", "stiffness", "chain")
_TOP_KEYS = ("dataset", "axes", "cases", *_BASE_TABLES)
_DATASET_KEYS = ("name", "seed", "duration", "fs", "settle", "samples_per_combination",
                 "signals", "indicators", "dtype", "sensor_location", "sensor_direction_deg")
# Bounds of the lowest sampling rate: the indicators use the mesh harmonics up to the third.
_MIN_HARMONICS_RESOLVED = 3
_REFERENCE_PINION_TEETH = 23  # the seed's rig, when [gears.pinion] does not say otherwise


@dataclass(frozen=True)
class Random:
    """A seeded random draw of ``count`` values (the spec seed and the key path fix them).

    Parameters
    ----------
    low, high : float
        Bounds of the draw (``integers``: both included).
    count : int
        Number of values drawn; they are crossed with the other axes like a grid.
    distribution : {"uniform", "loguniform", "integers"}
        ``loguniform`` is uniform in log(value) (needs ``low > 0``), the natural choice for
        severities spanning decades.

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({
    ...     "dataset": {"name": "random speeds", "seed": 7, "duration": 0.1},
    ...     "axes": {"pinion_speed_rpm": {"random": "uniform", "low": 1000.0, "high": 2000.0,
    ...                                   "count": 3}},
    ...     "cases": [{"label": "healthy"}]})
    >>> draw = spec.axes["pinion_speed_rpm"]
    >>> draw.count, draw.to_dict()["random"]
    (3, 'uniform')
    >>> speeds = datasets.plan_sweep(spec).coords["pinion_speed_rpm"]
    >>> bool(((speeds >= 1000.0) & (speeds <= 2000.0)).all()), len(set(speeds.tolist()))
    (True, 3)
    """

    low: float
    high: float
    count: int
    distribution: str = "uniform"

    def to_dict(self) -> dict[str, Any]:
        """The draw as its TOML table.

        Returns
        -------
        dict
        """
        return {"random": self.distribution, "low": self.low, "high": self.high,
                "count": self.count}


Values = float | int | str | Sequence | Random


@dataclass(frozen=True)
class FaultCase:
    """One labelled fault condition of the sweep: no, one or several faults (a combination).

    Parameters
    ----------
    label : str
        Class label stored with every sample of this case (``"healthy"``, ``"crack"``...).
    faults : sequence of mapping
        Each ``{"type": "crack" | "pit" | "missing", field: Values, ...}`` with the fields of
        ``RootCrack``, ``SurfacePit`` or ``MissingTooth``; a list or :class:`Random` sweeps that
        field. At most one fault of each type per case (each type has its own label columns).

    Examples
    --------
    >>> from geardyn.datasets import FaultCase
    >>> case = FaultCase("cracked", ({"type": "crack", "depth": 1e-3},))
    >>> case.label, case.faults[0]["type"]
    ('cracked', 'crack')
    """

    label: str
    faults: tuple[Mapping[str, Any], ...] = ()


def _path_error(source: str, path: str, message: str) -> GearDesignError:
    return GearDesignError(f"{source}: {path} {message}")


def _check_keys(source: str, path: str, table: Mapping, allowed: Sequence[str]) -> None:
    for key in table:
        if key not in allowed:
            where = f"[{path}]" if path else "the top level"
            raise GearDesignError(
                f"{source}: unknown key {(path + '.' + key) if path else key!r}; allowed keys in "
                f"{where}: {', '.join(allowed)}{suggest(str(key), allowed)}"
            )


def _normalise_values(source: str, path: str, value: Any, check: tuple) -> Any:
    """Validate an axis or fault field: a scalar, a non-empty list, or a Random draw."""
    if isinstance(value, Mapping):
        _check_keys(source, path, value, ("random", "low", "high", "count"))
        if "random" not in value:
            raise _path_error(source, path, "as a table must be a random draw "
                              "{random = 'uniform', low = .., high = .., count = ..}; "
                              f"got {dict(value)!r}")
        missing = [k for k in ("low", "high", "count") if k not in value]
        if missing:
            raise _path_error(source, path, f"random draw needs {', '.join(missing)}")
        value = Random(value["low"], value["high"], value["count"], value["random"])
    if isinstance(value, Random):
        _check_value(f"{path}.random", value.distribution, ("str", _DISTRIBUTIONS), source)
        if check[0] not in ("real", "int"):
            raise _path_error(source, path, f"cannot be drawn at random (a {check[0]})")
        if value.distribution == "integers" or check[0] == "int":
            low = _check_value(f"{path}.low", value.low, ("int", *check[1:]), source)
            high = _check_value(f"{path}.high", value.high, ("int", *check[1:]), source)
        else:
            low = _check_value(f"{path}.low", value.low, check, source)
            high = _check_value(f"{path}.high", value.high, check, source)
        if not low < high:
            raise _path_error(source, f"{path}.high", f"must be > low = {low!r}; got {high!r}")
        if value.distribution == "loguniform" and low <= 0:
            raise _path_error(source, f"{path}.low",
                              f"must be > 0 for a loguniform draw; got {low!r}")
        count = _check_value(f"{path}.count", value.count, ("int", 1, 1_000_000, "["), source)
        return Random(low, high, count, value.distribution)
    if isinstance(value, (list, tuple)):
        if not value:
            raise _path_error(source, path, "must be a value or a non-empty list of values; got []")
        values = tuple(_normalise_values(source, f"{path}[{i}]", v, check)
                       for i, v in enumerate(value))
        if any(isinstance(v, (tuple, Random)) for v in values):
            raise _path_error(source, path, "must be a flat list of values; got a nested list")
        if len(set(values)) != len(values):
            raise _path_error(source, path, f"must not repeat a value; got {list(values)!r}")
        return values
    if check is _SNR_CHECK and value == math.inf:
        return math.inf  # inf dB: no noise
    return _check_value(path, value, check, source)


def _values_to_toml(value: Any) -> Any:
    if isinstance(value, Random):
        return value.to_dict()
    return list(value) if isinstance(value, tuple) else value


@dataclass(frozen=True)
class SweepSpec:
    """A validated dataset description; see the module docstring for the TOML form.

    Parameters
    ----------
    cases : sequence of FaultCase
        The labelled fault conditions (default: only ``healthy``).
    axes : mapping
        Operating axes among :data:`AXES` -> Values.
    samples_per_combination : int
        Replicates of every combination; they differ only in their noise seed.
    duration : float
        Signal length after settling [s].
    fs : float
        Sampling rate [Hz].
    settle : float or None
        Discarded start-up time [s]; None lets ``geardyn.simulate`` choose.
    signals : sequence of str
        Among :data:`SIGNALS`.
    indicators : sequence of str
        Among :data:`INDICATORS` (may be empty).
    dtype : {"float32", "float64"}
        Storage type of the signals (float32 halves the store; its 7 digits exceed any sensor's).
    sensor_location : {"housing", "pinion", "gear"}
        Where the ``acceleration`` signal is measured (``Response.signal(location=...)``).
    sensor_direction_deg : float or None
        Its direction in the x-y plane [deg]; None = along the line of action.
    seed : int
        Root of every random number: random axes and the noise of sample ``i``
        (``SeedSequence([seed, i])``), so the data do not depend on the number of workers.
    name : str
        Title of the dataset.
    base : mapping
        Tables ``gears``, ``system``, ``operation``, ``stiffness`` of a ``geardyn simulate``
        config: the base system as overrides of ``geardyn.reference_system()``.
    source : str
        Name used in error messages (the file name); not part of the spec's identity.

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({
    ...     "dataset": {"name": "doc", "seed": 1, "duration": 0.1, "samples_per_combination": 2},
    ...     "axes": {"pinion_speed_rpm": [1200.0, 1800.0]},
    ...     "cases": [{"label": "healthy"}, {"label": "missing", "faults": [{"type": "missing"}]}]})
    >>> spec.axis_values("pinion_speed_rpm"), spec.axis_values("snr_db")   # None: not swept
    ([1200.0, 1800.0], None)
    >>> datasets.parse_spec(spec.to_dict()) == spec   # the TOML form reads back equal
    True
    """

    cases: tuple[FaultCase, ...] = (FaultCase("healthy"),)
    axes: Mapping[str, Values] = field(default_factory=dict)
    samples_per_combination: int = 1
    duration: float = 1.0
    fs: float = 51200.0
    settle: float | None = None
    signals: tuple[str, ...] = ("acceleration",)
    indicators: tuple[str, ...] = INDICATORS
    dtype: str = "float32"
    sensor_location: str = DEFAULT_SENSOR_LOCATION
    sensor_direction_deg: float | None = None
    seed: int = 0
    name: str = "geardyn dataset"
    base: Mapping[str, Any] = field(default_factory=dict)
    source: str = field(default="<spec>", compare=False)

    def __post_init__(self):
        src = self.source
        put = object.__setattr__  # frozen: normalise once, here
        if not isinstance(self.name, str):
            raise _path_error(src, "dataset.name", f"must be a string; got {self.name!r}")
        put(self, "seed", _check_value("dataset.seed", self.seed, ("int", 0, None, "["), src))
        put(self, "duration", _check_value("dataset.duration", self.duration,
                                           ("real", 0.0, 3600.0, "("), src))
        put(self, "fs", _check_value("dataset.fs", self.fs, ("real", 0.0, 1e8, "("), src))
        if self.settle is not None:
            put(self, "settle", _check_value("dataset.settle", self.settle,
                                             ("real", 0.0, 3600.0, "["), src))
        put(self, "samples_per_combination", _check_value(
            "dataset.samples_per_combination", self.samples_per_combination,
            ("int", 1, 1_000_000, "["), src))
        put(self, "dtype", _check_value("dataset.dtype", self.dtype, ("str", _DTYPES), src))
        put(self, "sensor_location", _check_value("dataset.sensor_location", self.sensor_location,
                                                  ("str", SENSOR_LOCATIONS), src))
        if self.sensor_direction_deg is not None:
            put(self, "sensor_direction_deg", _check_value(
                "dataset.sensor_direction_deg", self.sensor_direction_deg,
                ("real", -360.0, 360.0, "["), src))
        for key, allowed, minimum in (("signals", tuple(SIGNALS), 1),
                                      ("indicators", INDICATORS, 0)):
            names = getattr(self, key)
            if isinstance(names, str) or not isinstance(names, Sequence):
                raise _path_error(src, f"dataset.{key}", f"must be a list of names; got {names!r}")
            if len(names) < minimum:
                raise _path_error(src, f"dataset.{key}", f"must name at least one of "
                                  f"{', '.join(map(repr, allowed))}; got []")
            for i, name in enumerate(names):
                _check_value(f"dataset.{key}[{i}]", name, ("str", allowed), src)
            if len(set(names)) != len(names):
                raise _path_error(src, f"dataset.{key}",
                                  f"must not repeat a name; got {list(names)!r}")
            put(self, key, tuple(names))

        if not isinstance(self.axes, Mapping):
            raise _path_error(src, "axes", f"must be a table; got {self.axes!r}")
        axes = _flatten_axes(self.axes)
        _check_keys(src, "axes", axes, tuple(AXES))
        put(self, "axes", {key: _normalise_values(src, f"axes.{key}", axes[key], AXES[key][0])
                           for key in AXES if key in axes})

        if not isinstance(self.base, Mapping):
            raise _path_error(src, "base", f"must be a mapping of tables; got {self.base!r}")
        _check_keys(src, "", self.base, _BASE_TABLES)
        _refuse_varied_base(src, self.base)
        # The simulate config's parser checks the base tables (keys, types, ranges, typos).
        config = parse_simulation_config(dict(self.base), source=src)
        put(self, "base", {k: v for k, v in config.to_dict().items() if k in _BASE_TABLES})

        put(self, "cases", self._normalise_cases(self.cases))
        self._check_sampling()
        self._check_nested_axes(config)

    # -- validation helpers --------------------------------------------------------------------
    def _normalise_cases(self, cases: Any) -> tuple[FaultCase, ...]:
        src = self.source
        if isinstance(cases, (str, Mapping)) or not isinstance(cases, Sequence) or not cases:
            raise _path_error(src, "cases", f"must be a non-empty list of cases ([[cases]]); "
                              f"got {cases!r}")
        out, labels = [], set()
        for i, case in enumerate(cases):
            path = f"cases[{i}]"
            if isinstance(case, Mapping):
                _check_keys(src, path, case, ("label", "faults"))
                if "label" not in case:
                    raise _path_error(src, f"{path}.label", "is required (the class label)")
                case = FaultCase(case["label"], tuple(case.get("faults", ())))
            if not isinstance(case, FaultCase):
                raise _path_error(src, path, f"must be a table or a FaultCase; got {case!r}")
            if not isinstance(case.label, str) or not case.label.strip():
                raise _path_error(src, f"{path}.label",
                                  f"must be a non-empty string; got {case.label!r}")
            if case.label in labels:
                raise _path_error(src, f"{path}.label",
                                  f"must be unique; {case.label!r} is repeated")
            labels.add(case.label)
            faults, types = [], []
            if isinstance(case.faults, (str, Mapping)) or not isinstance(case.faults, Sequence):
                raise _path_error(src, f"{path}.faults", f"must be a list of fault tables; got "
                                  f"{case.faults!r}")
            for j, fault in enumerate(case.faults):
                fpath = f"{path}.faults[{j}]"
                if not isinstance(fault, Mapping):
                    raise _path_error(src, fpath, f"must be a table; got {fault!r}")
                if "type" not in fault:
                    raise _path_error(src, f"{fpath}.type", "is required: one of "
                                      f"{', '.join(map(repr, fault_types()))}")
                kind = _check_value(f"{fpath}.type", fault["type"],
                                    ("str", tuple(fault_types())), src)
                if kind in types:
                    raise _path_error(src, f"{fpath}.type", f"{kind!r} appears twice in this case; "
                                      "a case holds at most one fault of each type")
                types.append(kind)
                schema = fault_types()[kind][1]
                fields = {k: v for k, v in fault.items() if k != "type"}
                _check_keys(src, fpath, fields, tuple(schema))
                faults.append({"type": kind, **{
                    k: _normalise_values(src, f"{fpath}.{k}", v, schema[k])
                    for k, v in fields.items()}})
            out.append(FaultCase(case.label, tuple(faults)))
        return tuple(out)

    def _check_sampling(self) -> None:
        """fs must resolve the mesh harmonics the indicators use, at the fastest speed."""
        speeds = self.axis_values("pinion_speed_rpm")
        if speeds is None:
            speeds = [self.base.get("operation", {}).get("pinion_speed_rpm", 1800.0)]
        teeth = self.base.get("gears", {}).get("pinion", {}).get("teeth", _REFERENCE_PINION_TEETH)
        f_mesh = max(speeds) / 60.0 * teeth
        need = 2.0 * _MIN_HARMONICS_RESOLVED * f_mesh
        if self.fs < need:
            raise _path_error(self.source, "dataset.fs", f"must be >= {need:g} Hz (Nyquist above "
                              f"{_MIN_HARMONICS_RESOLVED} x the mesh frequency {f_mesh:g} Hz at "
                              f"{max(speeds):g} rpm); got {self.fs!r}")
        if self.indicators:
            rev = 60.0 / min(speeds)
            if self.duration < rev:
                raise _path_error(self.source, "dataset.duration", f"must be >= one pinion "
                                  f"revolution ({rev:g} s at {min(speeds):g} rpm) when indicators "
                                  f"are stored; got {self.duration!r}")

    def _check_nested_axes(self, config) -> None:
        """The base chain, and every value of an ``errors.*`` or ``chain.*`` axis (a grid's
        values, a draw's bounds), built into the base system or chain they change: the specs'
        own checks (ranges, errors need the extended contact, a tone below fs / 2, a noise band
        with a bin) refuse a value now, naming the axis, rather than as failed samples."""
        system, chain = config.build_system(), config.build_chain()
        n = max(1, round(self.duration * self.fs))
        if chain is not None and not chain.is_identity:
            try:
                chain.check_rate(self.fs, n)
            except GearDesignError as exc:
                raise GearDesignError(f"{self.source}: [chain] {exc}") from None
        for key in self.axes:
            if not key.startswith(("errors.", "chain.")):
                continue
            for v in self.axis_values(key) or ():
                try:
                    apply_nested_axes(system, chain, {key: v}, fs=self.fs, n=n)
                except GearDesignError as exc:
                    raise GearDesignError(f"{self.source}: axes.{key} = {v!r}: {exc}") from None

    def axis_values(self, key: str) -> list[Any] | None:
        """Bounds-relevant values of an axis (draw bounds for a Random), None if not swept.

        Parameters
        ----------
        key : str
            An axis name (one of ``AXES``).

        Returns
        -------
        list or None
        """
        value = self.axes.get(key)
        if value is None:
            return None
        if isinstance(value, Random):
            return [value.low, value.high]
        return list(value) if isinstance(value, tuple) else [value]

    # -- identity and text ---------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The normalised spec as nested TOML tables (defaults filled in).

        Returns
        -------
        dict
        """
        dataset = {"name": self.name, "seed": self.seed, "duration": self.duration, "fs": self.fs,
                   "samples_per_combination": self.samples_per_combination,
                   "signals": list(self.signals), "indicators": list(self.indicators),
                   "dtype": self.dtype, "sensor_location": self.sensor_location}
        if self.settle is not None:
            dataset["settle"] = self.settle
        if self.sensor_direction_deg is not None:
            dataset["sensor_direction_deg"] = self.sensor_direction_deg
        out: dict[str, Any] = {"dataset": dataset}
        out.update(self.base)
        if self.axes:
            out["axes"] = {k: _values_to_toml(v) for k, v in self.axes.items()}
        out["cases"] = [{"label": c.label,
                         **({"faults": [{k: _values_to_toml(v) for k, v in f.items()}
                                        for f in c.faults]} if c.faults else {})}
                        for c in self.cases]
        return out

    def to_toml(self) -> str:
        """TOML text that :func:`parse_spec` reads back to an equal spec.

        Returns
        -------
        str
        """
        return dump_toml(self.to_dict())

    @property
    def hash(self) -> str:
        """SHA-256 of the normalised spec: a store written by another spec is refused."""
        text = json.dumps(self.to_dict(), sort_keys=True, allow_nan=True)
        return hashlib.sha256(text.encode()).hexdigest()


def apply_nested_axes(system, chain, values: Mapping[str, Any], *, fs: float | None = None,
                      n: int | None = None):
    """The system and chain with the values of ``errors.*`` and ``chain.*`` axes set.

    Parameters
    ----------
    system : GearSystem
        The base system (its ``errors``, or none).
    chain : MeasurementChain or None
        The base chain (a part not in it starts from its defaults).
    values : mapping
        Axis name -> value, e.g. ``{"errors.gear_runout": 2e-6, "chain.speed.drift_std": 1e-3}``;
        other names are left out.
    fs, n : float and int, optional
        Sampling rate [Hz] and record length: the chain is then checked against them
        (``MeasurementChain.check_rate``).

    Returns
    -------
    (GearSystem, MeasurementChain or None)

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.datasets.spec import apply_nested_axes
    >>> system, chain = apply_nested_axes(geardyn.reference_system(), None,
    ...                                   {"errors.gear_runout": 2e-6,
    ...                                    "chain.speed.drift_std": 1e-3})
    >>> system.errors.gear_runout, chain.speed.drift_std
    (2e-06, 0.001)
    """
    from geardyn.dynamics.errors import GearErrors
    from geardyn.measurement.chain import MeasurementChain

    classes = nested_axis_classes()
    errors = {k.split(".", 1)[1]: v for k, v in values.items() if k.startswith("errors.")}
    if errors:
        base = system.errors if system.errors is not None else GearErrors()
        system = dataclasses.replace(system, errors=dataclasses.replace(base, **errors))
    parts: dict[str, dict[str, Any]] = {}
    for key, v in values.items():
        if key.startswith("chain."):
            _, part, name = key.split(".")
            parts.setdefault(part, {})[name] = v
    if parts:
        chain = chain if chain is not None else MeasurementChain()
        changed = {}
        for part, fields in parts.items():
            current = getattr(chain, part)
            changed[part] = (dataclasses.replace(current, **fields) if current is not None
                             else classes[f"chain.{part}"](**fields))
        chain = dataclasses.replace(chain, **changed)
        if fs is not None and n is not None and not chain.is_identity:
            chain.check_rate(fs, n)
    return system, chain


def parse_spec(mapping: Mapping[str, Any], source: str = "<spec>") -> SweepSpec:
    """Validate a parsed TOML mapping (see the module docstring) and return a :class:`SweepSpec`.

    Parameters
    ----------
    mapping : mapping
        The spec's tables: ``dataset``, ``axes``, ``cases`` (and optional ``system``).
    source : str, optional
        Where the mapping came from, for error messages.

    Returns
    -------
    SweepSpec

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({
    ...     "dataset": {"name": "doc", "seed": 1, "duration": 0.1, "samples_per_combination": 2},
    ...     "axes": {"pinion_speed_rpm": [1200.0, 1800.0]},
    ...     "cases": [{"label": "healthy"}, {"label": "missing", "faults": [{"type": "missing"}]}]})
    >>> spec.samples_per_combination, [case.label for case in spec.cases]
    (2, ['healthy', 'missing'])
    """
    if not isinstance(mapping, Mapping):
        raise GearDesignError(f"{source}: a sweep spec must be a table; "
                              f"got {type(mapping).__name__}")
    _check_keys(source, "", mapping, _TOP_KEYS)
    dataset = mapping.get("dataset", {})
    if not isinstance(dataset, Mapping):
        raise _path_error(source, "dataset", f"must be a table; got {dataset!r}")
    _check_keys(source, "dataset", dataset, _DATASET_KEYS)
    cases = mapping.get("cases", [{"label": "healthy"}])
    return SweepSpec(
        cases=cases, axes=mapping.get("axes", {}),
        base={k: mapping[k] for k in _BASE_TABLES if k in mapping},
        source=source, **dataset,
    )


def load_spec(path: str | Path) -> SweepSpec:
    """Read and validate a sweep spec TOML file; syntax errors become ``GearDesignError``.

    Parameters
    ----------
    path : str or Path
        The TOML file (see ``examples/datasets`` and the user guide, :doc:`/datasets`).

    Returns
    -------
    SweepSpec

    Examples
    --------
    >>> from pathlib import Path
    >>> from geardyn import datasets
    >>> _ = Path("spec.toml").write_text('''
    ... [dataset]
    ... name = "two speeds"
    ... duration = 0.1
    ... [axes]
    ... pinion_speed_rpm = [1200.0, 1800.0]
    ... [[cases]]
    ... label = "healthy"
    ... ''')
    >>> datasets.load_spec("spec.toml").axis_values("pinion_speed_rpm")
    [1200.0, 1800.0]
    """
    return parse_spec(read_toml(path, kind="spec"), source=Path(path).name)
