"""TOML configuration of one simulation: gears, system, faults, operating point, sampling, noise.

A config file only states what differs from the reference rig (``geardyn.reference_system()``):
an empty file is the healthy reference. Every key is checked here, once, with a message that
names its key path (``system.pinion_mass``, ``faults[1].depth``), the allowed values and the value
found; unknown keys are errors with a suggestion for a likely typo. Physical consistency (a bore
beyond the root circle, a crack through the tooth...) is checked by the specs themselves when
:meth:`SimulationConfig.build` constructs them; their messages are prefixed with the source and the
table they came from.

Schema (all values SI, as everywhere in geardyn)::

    [gears]             center_distance              (optional; default: from the profile shifts)
    [gears.pinion]      teeth, module, face_width, pressure_angle_deg, profile_shift,
    [gears.gear]        addendum_coef, dedendum_coef, tip_radius_coef, bore_radius
    [gears.*.material]  youngs_modulus, poisson_ratio, density
    [system]            pinion_mass, gear_mass, pinion_inertia, gear_inertia, bearing_stiffness,
                        bearing_damping, mesh_damping_ratio, friction_coefficient, backlash, ...
    [system.housing]    mass, mount_stiffness | mount_frequency_hz, damping_ratio
    [system.errors]     gear errors (geardyn.GearErrors): pinion_runout, gear_runout,
                        *_eccentricity, *_phase_deg, pinion_pitch, gear_pitch
    [operation]         pinion_speed_rpm, pinion_torque
    [[faults]]          type = "crack" | "pit" | "missing", plus that fault's fields
    [stiffness]         revolutions, points_per_mesh, root = "trochoid" | "simplified",
                        elasticity = "plane_strain" | "plane_stress"
    [simulation]        duration, fs, settle, snr_db, seed, sensor_location,
                        sensor_direction_deg, sensor_quantity
    [chain.*]           the measurement chain (geardyn.measurement.tables): speed, shaft_lines,
                        tones, impulses, sensor, noise
    [calibration]       what ``geardyn calibrate`` fits (geardyn.calibration.settings);
                        accepted and checked here, not used by a simulation
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, NamedTuple

from geardyn._errors import GearDesignError
from geardyn._schema import DEFAULT_SENSOR_LOCATION, SENSOR_UNITS, params
from geardyn._validate import suggest

__all__ = [
    "FAULT_TYPES",
    "SimulationConfig",
    "SimulationSettings",
    "BuiltSimulation",
    "load_simulation_config",
    "parse_simulation_config",
    "parse_simulation_text",
    "dump_toml",
]

# --- schema ------------------------------------------------------------------------------------
# A check is (kind, low, high, brackets) or ("str", choices): kind in "int", "real", "str",
# "real_or_list"; low/high are bounds (None = open-ended), checked inclusively unless the bound
# is strict ("(" on the left, "<" for the right). Every table's checks are derived from the specs'
# field metadata (geardyn._schema): the unit, range and default of a field are declared once,
# beside it, so that a config and the spec it builds cannot disagree.

_POS = ("real", 0.0, None, "(")      # > 0
_GEAR_NAMES = ("pinion", "gear")
_OPERATION = ("pinion_speed_rpm", "pinion_torque")
_TOP_KEYS = ("gears", "system", "operation", "faults", "stiffness", "simulation", "chain",
             "calibration")
# [simulation] key -> (spec class, field): the run's Scenario, Sensor and Noise
_SIMULATION_FIELDS = {
    "duration": ("Scenario", "duration"), "fs": ("Scenario", "fs"),
    "settle": ("Scenario", "settle"), "snr_db": ("Noise", "snr_db"), "seed": ("Noise", "seed"),
    "sensor_location": ("Sensor", "location"), "sensor_direction_deg": ("Sensor", "direction_deg"),
    "sensor_quantity": ("Sensor", "quantity"),
}


def _checks(cls, exclude: tuple[str, ...] = (), only: tuple[str, ...] | None = None) -> dict:
    return {name: p.config_check() for name, p in params(cls).items()
            if p.kind != "spec" and name not in exclude and (only is None or name in only)}


@lru_cache(maxsize=1)
def _tables() -> dict[str, dict[str, tuple]]:
    """The check of every key of every table, from the specs' field metadata (built once, on
    first use: the spec classes import the stages)."""
    from geardyn import scenario
    from geardyn.dynamics.housing import Housing
    from geardyn.dynamics.model import GearSystem
    from geardyn.geometry.spec import Gear, Material

    system = _checks(GearSystem, exclude=_OPERATION)
    simulation = {key: params(getattr(scenario, cls))[name].config_check()
                  for key, (cls, name) in _SIMULATION_FIELDS.items()}
    return {"gear": _checks(Gear), "material": _checks(Material), "system": system,
            "housing": _checks(Housing), "operation": _checks(GearSystem, only=_OPERATION),
            "stiffness": _checks(scenario.StiffnessOptions), "simulation": simulation}


@lru_cache(maxsize=1)
def fault_types() -> dict[str, tuple[str, dict[str, tuple]]]:
    """``{type: (class name, {field: check})}`` of the fault registry ``faults.FAULT_KINDS``."""
    from geardyn.faults.spec import FAULT_KINDS

    return {kind: (cls.__name__, _checks(cls)) for kind, cls in FAULT_KINDS.items()}


def _fmt_bounds(low, high, brackets: str) -> str:
    left = "(" if brackets.startswith("(") else "["
    right = ")" if "<" in brackets or high is None else "]"
    lo = "-inf" if low is None else f"{low:g}"
    hi = "inf" if high is None else f"{high:g}"
    return f"{left}{lo}, {hi}{right}"


def _check_value(path: str, value: Any, check: tuple, source: str) -> Any:
    """Return the validated value of one key, or raise naming ``path``, the allowed values, it."""
    kind = check[0]
    if kind == "str":
        allowed = check[1]
        if value not in allowed:
            choices = ", ".join(repr(a) for a in allowed)
            raise GearDesignError(
                f"{source}: {path} must be one of {choices}; got {value!r}"
                f"{suggest(str(value), allowed)}"
            )
        return value
    if kind == "real_or_list" and isinstance(value, list):
        if not value:
            raise GearDesignError(f"{source}: {path} must be a number or a non-empty list; got []")
        # nested lists too: bearing values per gear and per direction, ((px, py), (gx, gy))
        return tuple(_check_value(f"{path}[{i}]", v, check, source) for i, v in enumerate(value))
    low, high, brackets = check[1], check[2], check[3]
    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise GearDesignError(
                f"{source}: {path} must be an integer in {_fmt_bounds(low, high, brackets)}; "
                f"got {value!r}"
            )
    else:
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        if not number or not math.isfinite(value):
            raise GearDesignError(
                f"{source}: {path} must be a finite number in {_fmt_bounds(low, high, brackets)}; "
                f"got {value!r}"
            )
        value = float(value)
    strict_low = brackets.startswith("(")
    strict_high = "<" in brackets
    bad_low = low is not None and (value <= low if strict_low else value < low)
    bad_high = high is not None and (value >= high if strict_high else value > high)
    if bad_low or bad_high:
        raise GearDesignError(
            f"{source}: {path} must be in {_fmt_bounds(low, high, brackets)}; got {value!r}"
        )
    return value


def _check_table(path: str, table: Any, schema: Mapping[str, tuple], source: str,
                 extra: Mapping[str, tuple | None] | None = None,
                 subtables: tuple[str, ...] = ()) -> dict:
    """Validate one TOML table against ``schema``; unknown keys raise with a typo suggestion."""
    if not isinstance(table, Mapping):
        raise GearDesignError(
            f"{source}: [{path}] must be a table; got {type(table).__name__} {table!r}"
        )
    allowed = {**(extra or {}), **schema}
    out: dict[str, Any] = {}
    for key, value in table.items():
        key_path = f"{path}.{key}" if path else key
        if key in subtables:
            continue
        if key not in allowed:
            names = sorted([*allowed, *subtables])
            raise GearDesignError(
                f"{source}: unknown key {key_path!r}; allowed keys in [{path}]: "
                f"{', '.join(names)}{suggest(key, names)}"
            )
        check = allowed[key]
        out[key] = value if check is None else _check_value(key_path, value, check, source)
    return out


# --- the result ------------------------------------------------------------------------------


@dataclass(frozen=True)
class SimulationSettings:
    """How long and how fast to simulate, and the measurement noise.

    Parameters
    ----------
    duration : float
        Length of the output signal after settling [s].
    fs : float
        Sampling rate of the output [Hz] (51.2 kHz: the seed's accelerometer).
    settle : float or None
        Discarded start-up time [s]; None lets ``simulate`` choose.
    snr_db : float or None
        Signal-to-noise ratio of added white Gaussian noise [dB]; None = no noise.
    seed : int
        Seed of the noise generator (the same seed gives the same signal).
    sensor_location : {"housing", "pinion", "gear"}
        Where the accelerometer is: on the housing (default; the seed measured "radially on
        the gearbox housing"; acceleration only), or on a gear's bearing.
    sensor_direction_deg : float or None
        Sensor axis from the x (friction) towards the y (line of action) axis [deg]; None = 90,
        along the line of action.
    sensor_quantity : {"acceleration", "velocity", "displacement"}
        What the sensor measures [m/s^2, m/s, m].

    Examples
    --------
    >>> from geardyn.config import SimulationSettings, parse_simulation_text
    >>> SimulationSettings().units
    'm/s^2'
    >>> settings = parse_simulation_text("[simulation]\\nduration = 0.5\\nsnr_db = 20").simulation
    >>> settings.duration, settings.snr_db, settings.fs
    (0.5, 20.0, 51200.0)
    """

    duration: float = 1.0
    fs: float = 51200.0
    settle: float | None = None
    snr_db: float | None = None
    seed: int = 0
    sensor_location: str = DEFAULT_SENSOR_LOCATION
    sensor_direction_deg: float | None = None
    sensor_quantity: str = "acceleration"

    @property
    def units(self) -> str:
        """Unit of the sensor signal."""
        return SENSOR_UNITS[self.sensor_quantity]


class BuiltSimulation(NamedTuple):
    """What :meth:`SimulationConfig.build` returns: the objects a config describes.

    Attributes
    ----------
    system : GearSystem
        The reference system with the config's gears, system and operation.
    faults : tuple of fault specs
        ``RootCrack``, ``SurfacePit``, ``MissingTooth`` in file order, checked against the pair.
    settings : SimulationSettings
        The ``[simulation]`` table.
    stiffness_options : dict
        The ``[stiffness]`` keys given (``geardyn.StiffnessOptions`` arguments).

    Examples
    --------
    >>> from geardyn.config import parse_simulation_text
    >>> built = parse_simulation_text('[[faults]]\\ntype = "missing"\\ntooth = 3').build()
    >>> built.faults
    (MissingTooth(gear='pinion', tooth=3),)
    >>> system, faults, settings, options = built
    >>> system.pair.pinion.teeth, settings.duration, options
    (23, 1.0, {})
    """

    system: Any
    faults: tuple
    settings: SimulationSettings
    stiffness_options: dict


@dataclass(frozen=True)
class SimulationConfig:
    """One validated simulation config: the overrides of the reference rig that a file states.

    Construct with :func:`parse_simulation_config` or :func:`load_simulation_config`; turn into
    geardyn objects with :meth:`build` or :meth:`scenario`. Mappings hold only the keys that
    were given (already checked against the schema: names, types and ranges).

    Attributes
    ----------
    source : str
        Where it came from (a file name), prefixed to every error message.
    pinion, gear : mapping
        ``[gears.pinion]``, ``[gears.gear]``: ``Gear`` fields to override.
    pinion_material, gear_material : mapping
        ``[gears.*.material]``: ``Material`` fields to override.
    center_distance : float or None
        ``[gears] center_distance`` [m]; None: from the profile shifts.
    system : mapping
        ``[system]``: ``GearSystem`` fields, with ``housing`` and ``errors`` sub-tables.
    operation : mapping
        ``[operation]``: ``pinion_speed_rpm``, ``pinion_torque``.
    faults : tuple of mapping
        ``[[faults]]``, each with its ``type``.
    stiffness : mapping
        ``[stiffness]``: ``geardyn.StiffnessOptions`` fields.
    simulation : SimulationSettings
        ``[simulation]``, with its defaults filled in.
    calibration : mapping
        ``[calibration]``, for ``geardyn calibrate`` (checked, not used by a simulation).
    chain : mapping
        ``[chain.*]``: the measurement chain (:meth:`build_chain`).

    Examples
    --------
    >>> from geardyn.config import parse_simulation_config
    >>> config = parse_simulation_config(
    ...     {"operation": {"pinion_speed_rpm": 1200.0},
    ...      "faults": [{"type": "pit", "tooth": 2}], "simulation": {"duration": 0.5}},
    ...     source="pit.toml")
    >>> config.operation, config.faults[0]["type"]
    ({'pinion_speed_rpm': 1200.0}, 'pit')
    >>> scenario = config.scenario()
    >>> scenario.system.pinion_speed_rpm, scenario.duration, scenario.faults[0].tooth
    (1200.0, 0.5, 2)
    >>> parse_simulation_config(config.to_dict(), source="pit.toml") == config
    True
    """

    source: str = "<config>"
    pinion: Mapping[str, Any] = field(default_factory=dict)
    gear: Mapping[str, Any] = field(default_factory=dict)
    pinion_material: Mapping[str, Any] = field(default_factory=dict)
    gear_material: Mapping[str, Any] = field(default_factory=dict)
    center_distance: float | None = None
    system: Mapping[str, Any] = field(default_factory=dict)
    operation: Mapping[str, Any] = field(default_factory=dict)
    faults: tuple[Mapping[str, Any], ...] = ()
    stiffness: Mapping[str, Any] = field(default_factory=dict)
    simulation: SimulationSettings = field(default_factory=SimulationSettings)
    calibration: Mapping[str, Any] = field(default_factory=dict)
    chain: Mapping[str, Any] = field(default_factory=dict)

    # -- building the objects ---------------------------------------------------------------
    def build_pair(self, base_pair: Any = None) -> Any:
        """The ``GearPair``: the reference pair with this config's gear overrides.

        Parameters
        ----------
        base_pair : GearPair, optional
            The pair the overrides apply to (default: the reference system's).

        Returns
        -------
        GearPair
            ``base_pair`` itself when the config changes no gear.
        """
        from geardyn import GearPair

        if base_pair is None:
            base_pair = _reference().pair
        if not (self.pinion or self.gear or self.pinion_material or self.gear_material
                or self.center_distance is not None):
            return base_pair
        gears = []
        for name, over, mat in (("pinion", self.pinion, self.pinion_material),
                                ("gear", self.gear, self.gear_material)):
            base = getattr(base_pair, name)
            with _context(self.source, f"gears.{name}"):
                kwargs = dict(over)
                if mat:
                    kwargs["material"] = dataclasses.replace(base.material, **mat)
                gears.append(dataclasses.replace(base, **kwargs) if kwargs else base)
        with _context(self.source, "gears"):
            return GearPair(gears[0], gears[1], center_distance=self.center_distance)

    def build_faults(self) -> tuple:
        """The fault specs (``RootCrack``, ``SurfacePit``, ``MissingTooth``) in file order.

        Returns
        -------
        tuple of fault specs
            Each validated by its own class (not yet against a pair: see :meth:`build`).
        """
        from geardyn.faults import FAULT_KINDS

        out = []
        for i, spec in enumerate(self.faults):
            kwargs = dict(spec)
            cls = FAULT_KINDS[kwargs.pop("type")]
            with _context(self.source, f"faults[{i}]"):
                out.append(cls(**kwargs))
        return tuple(out)

    def build_system(self, base_system: Any = None) -> Any:
        """The ``GearSystem``: the reference with this config's pair, system and operation.

        Parameters
        ----------
        base_system : GearSystem, optional
            The system the overrides apply to (default: ``geardyn.reference_system()``).

        Returns
        -------
        GearSystem
            ``base_system`` itself when the config changes nothing of it.
        """
        if base_system is None:
            base_system = _reference()
        pair = self.build_pair(base_system.pair)
        kwargs = {**self.system, **self.operation}
        if "housing" in kwargs:
            with _context(self.source, "system.housing"):
                kwargs["housing"] = _build_housing(getattr(base_system, "housing", None),
                                                   kwargs["housing"])
        if "errors" in kwargs:
            from geardyn.dynamics.errors import GearErrors

            with _context(self.source, "system.errors"):
                base_errors = getattr(base_system, "errors", None)
                kwargs["errors"] = (dataclasses.replace(base_errors, **kwargs["errors"])
                                    if base_errors is not None
                                    else GearErrors(**kwargs["errors"]))
        if pair is not base_system.pair:
            kwargs["pair"] = pair
        if not kwargs:
            return base_system
        with _context(self.source, "system"):
            return dataclasses.replace(base_system, **kwargs)

    def build(self, base_system: Any = None) -> BuiltSimulation:
        """Construct ``(system, faults, settings, stiffness_options)``; their checks apply here.

        Parameters
        ----------
        base_system : GearSystem, optional
            The system the overrides apply to (default: ``geardyn.reference_system()``).

        Returns
        -------
        BuiltSimulation
            The system, the faults (checked against its pair), the settings and the stiffness
            options.
        """
        from geardyn.faults import check_faults

        system = self.build_system(base_system)
        faults = self.build_faults()
        if faults:
            with _context(self.source, "faults"):
                check_faults(system.pair, faults)
        return BuiltSimulation(system, faults, self.simulation, dict(self.stiffness))

    def scenario(self, base_system: Any = None) -> Any:
        """The :class:`geardyn.Scenario` this config describes (every check applies here).

        Parameters
        ----------
        base_system : GearSystem, optional
            The system the overrides apply to (default: ``geardyn.reference_system()``).

        Returns
        -------
        Scenario
            System, faults, stiffness options, sensor, sampling, noise and chain.
        """
        from geardyn.scenario import Noise, Scenario, Sensor, StiffnessOptions

        system, faults, settings, options = self.build(base_system)
        with _context(self.source, "stiffness"):
            stiffness = StiffnessOptions(**options)
        with _context(self.source, "simulation"):
            return Scenario(
                system=system, faults=faults, stiffness=stiffness,
                sensor=Sensor(settings.sensor_location, settings.sensor_direction_deg,
                              settings.sensor_quantity),
                duration=settings.duration, fs=settings.fs, settle=settings.settle,
                noise=Noise(settings.snr_db, settings.seed), chain=self.build_chain())

    def build_chain(self) -> Any:
        """The ``[chain]`` table as a ``geardyn.measurement.MeasurementChain`` (None if absent).

        Returns
        -------
        MeasurementChain or None
            The chain, or None when the config has no ``[chain]`` table.
        """
        if not self.chain:
            return None
        from geardyn.measurement.tables import chain_from_table

        return chain_from_table(self.chain, self.source)

    # -- metadata ----------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The config as a plain nested dict (the TOML tables that were given, plus simulation).

        Returns
        -------
        dict
            Tables by name, as :func:`parse_simulation_config` reads them.
        """
        out: dict[str, Any] = {}
        gears: dict[str, Any] = {}
        for name, over, mat in (("pinion", self.pinion, self.pinion_material),
                                ("gear", self.gear, self.gear_material)):
            if over or mat:
                gears[name] = {**over, **({"material": dict(mat)} if mat else {})}
        if self.center_distance is not None:
            gears["center_distance"] = self.center_distance
        if gears:
            out["gears"] = gears
        for name in ("system", "operation", "stiffness"):
            table = getattr(self, name)
            if table:
                out[name] = {k: _plain(v) for k, v in table.items()}
        if self.faults:
            out["faults"] = [dict(f) for f in self.faults]
        out["simulation"] = {k: v for k, v in dataclasses.asdict(self.simulation).items()
                             if v is not None}
        if self.chain:
            out["chain"] = dict(self.chain)
        if self.calibration:
            out["calibration"] = dict(self.calibration)
        return out

    def to_toml(self) -> str:
        """The config as TOML text that :func:`parse_simulation_text` reads back identically.

        Returns
        -------
        str
            TOML text (:func:`dump_toml` of :meth:`to_dict`).
        """
        return dump_toml(self.to_dict())


# --- parsing ---------------------------------------------------------------------------------


def parse_simulation_config(mapping: Mapping[str, Any],
                            source: str = "<config>") -> SimulationConfig:
    """Validate a parsed TOML mapping and return a :class:`SimulationConfig`.

    Parameters
    ----------
    mapping : Mapping
        The content of a config file, e.g. from ``tomllib.load``.
    source : str
        Name used in error messages (the file name).

    Returns
    -------
    SimulationConfig
        The validated overrides, with the ``[simulation]`` defaults filled in.

    Raises
    ------
    GearDesignError
        On an unknown key (with a suggestion), a wrong type or a value out of range; the
        message names the key path, the allowed values and the value found.

    Examples
    --------
    >>> from geardyn.config import parse_simulation_config
    >>> parse_simulation_config({"system": {"friction_coefficient": 0.05}}).system
    {'friction_coefficient': 0.05}
    >>> parse_simulation_config({"system": {"pinion_mas": 1.0}}, source="rig.toml")
    Traceback (most recent call last):
    ...
    geardyn._errors.GearDesignError: rig.toml: unknown key 'system.pinion_mas'; ...mass'?)
    """
    if not isinstance(mapping, Mapping):
        raise GearDesignError(f"{source}: a config must be a table; got {type(mapping).__name__}")
    for key in mapping:
        if key not in _TOP_KEYS:
            raise GearDesignError(
                f"{source}: unknown table [{key}]; allowed: {', '.join(_TOP_KEYS)}"
                f"{suggest(key, _TOP_KEYS)}"
            )
    tables = _tables()
    gears = mapping.get("gears", {})
    top = _check_table("gears", gears, {"center_distance": _POS}, source,
                       subtables=_GEAR_NAMES)
    parts: dict[str, dict] = {}
    for name in _GEAR_NAMES:
        table = gears.get(name, {})
        parts[name] = _check_table(f"gears.{name}", table, tables["gear"], source,
                                   subtables=("material",))
        parts[name + "_material"] = _check_table(
            f"gears.{name}.material", table.get("material", {}), tables["material"], source)

    system_table = mapping.get("system", {})
    system = _check_table("system", system_table, tables["system"], source,
                          subtables=("housing", "errors"))
    if isinstance(system_table, Mapping) and "housing" in system_table:
        system["housing"] = _check_table("system.housing", system_table["housing"],
                                         tables["housing"], source)
    if isinstance(system_table, Mapping) and "errors" in system_table:
        # GearErrors checks the values (ranges, one pitch deviation per tooth) at build time
        from geardyn.dynamics.errors import GearErrors

        names = {f.name: None for f in dataclasses.fields(GearErrors)}
        system["errors"] = _check_table("system.errors", system_table["errors"], {}, source,
                                        extra=names)
    chain = mapping.get("chain", {})
    if "chain" in mapping:
        from geardyn.measurement.tables import chain_from_table

        chain_from_table(chain, source)  # every key and value checked here
    calibration = mapping.get("calibration", {})
    if "calibration" in mapping:
        from geardyn.calibration.settings import parse_calibration

        parse_calibration(calibration, source)
    operation = _check_table("operation", mapping.get("operation", {}), tables["operation"],
                             source)
    stiffness = _check_table("stiffness", mapping.get("stiffness", {}), tables["stiffness"],
                             source)
    sim = _check_table("simulation", mapping.get("simulation", {}), tables["simulation"], source)
    faults = _parse_faults(mapping.get("faults", []), source)
    return SimulationConfig(
        source=source,
        pinion=parts["pinion"], gear=parts["gear"],
        pinion_material=parts["pinion_material"], gear_material=parts["gear_material"],
        center_distance=top.get("center_distance"),
        system=system, operation=operation, faults=faults, stiffness=stiffness,
        simulation=SimulationSettings(**sim), calibration=dict(calibration), chain=dict(chain),
    )


def _parse_faults(items: Any, source: str) -> tuple[dict, ...]:
    if not isinstance(items, list):
        raise GearDesignError(
            f"{source}: faults must be an array of tables ([[faults]]); got {type(items).__name__}"
        )
    out = []
    for i, item in enumerate(items):
        path = f"faults[{i}]"
        if not isinstance(item, Mapping):
            raise GearDesignError(f"{source}: {path} must be a table; got {item!r}")
        kind = item.get("type")
        if kind is None:
            raise GearDesignError(
                f"{source}: {path}.type is required: one of "
                f"{', '.join(map(repr, fault_types()))}"
            )
        _check_value(f"{path}.type", kind, ("str", tuple(fault_types())), source)
        _, schema = fault_types()[kind]
        fields = _check_table(path, {k: v for k, v in item.items() if k != "type"}, schema,
                              source)
        out.append({"type": kind, **fields})
    return tuple(out)


def read_toml(path: str | Path, kind: str = "config") -> dict:
    """The tables of a TOML file; an unreadable file or a syntax error is a ``GearDesignError``
    naming the file (``kind``: what the file is, for the message)."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise GearDesignError(f"{kind} file {str(path)!r} cannot be read: {exc.strerror}") from None
    return _loads(_decode(data, f"{kind} file {str(path)!r}"), path.name)


def _decode(data: bytes, what: str) -> str:
    """TOML is UTF-8; a UTF-8 byte-order mark (Windows editors write one) is dropped."""
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise GearDesignError(f"{what} must be UTF-8 text; got UTF-16 (it starts with a UTF-16 "
                              "byte-order mark): re-save it as UTF-8")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise GearDesignError(
            f"{what} must be UTF-8 text; got byte 0x{data[exc.start]:02x} at offset {exc.start} "
            f"(line {line}), which is not UTF-8: re-save it as UTF-8") from None


def _loads(text: str, source: str) -> dict:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise GearDesignError(f"{source}: not valid TOML: {exc}") from None


def load_simulation_config(path: str | Path) -> SimulationConfig:
    """Read and validate a TOML config file (see the module docstring for the schema).

    Parameters
    ----------
    path : str or path-like
        The file (UTF-8, a byte-order mark or UTF-16 accepted).

    Returns
    -------
    SimulationConfig
        Its validated content; ``source`` is the file's name.

    Raises
    ------
    GearDesignError
        The file cannot be read or decoded, is not TOML, or fails the schema.

    Examples
    --------
    >>> from pathlib import Path
    >>> from geardyn.config import load_simulation_config
    >>> _ = Path("slow.toml").write_text("[operation]\\npinion_speed_rpm = 600.0\\n")
    >>> config = load_simulation_config("slow.toml")
    >>> config.source, config.operation["pinion_speed_rpm"]
    ('slow.toml', 600.0)
    """
    return parse_simulation_config(read_toml(path), source=Path(path).name)


def parse_simulation_text(text: str, source: str = "<config>") -> SimulationConfig:
    """Parse TOML text and validate it (TOML syntax errors become ``GearDesignError``).

    Parameters
    ----------
    text : str
        The content of a config file.
    source : str
        Name used in error messages.

    Returns
    -------
    SimulationConfig
        The validated config.

    Examples
    --------
    >>> from geardyn.config import parse_simulation_text
    >>> config = parse_simulation_text('[[faults]]\\ntype = "crack"\\ndepth = 2e-3')
    >>> config.faults
    ({'type': 'crack', 'depth': 0.002},)
    >>> parse_simulation_text("[simulation\\n", source="bad.toml")
    Traceback (most recent call last):
    ...
    geardyn._errors.GearDesignError: bad.toml: not valid TOML: ...
    """
    return parse_simulation_config(_loads(text, source), source=source)


# --- helpers ---------------------------------------------------------------------------------


class _context:
    """Prefix GearDesignErrors raised by a spec constructor with the source and table."""

    def __init__(self, source: str, table: str):
        self.prefix = f"{source}: [{table}] "

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None and issubclass(exc_type, GearDesignError):
            raise GearDesignError(self.prefix + str(exc)) from None
        if exc_type is TypeError:  # e.g. a field the installed spec class does not take
            raise GearDesignError(self.prefix + str(exc)) from None
        return False


def _build_housing(base, over: Mapping[str, Any]):
    """The reference housing with the given fields (a new mount value replaces the other)."""
    from geardyn.dynamics.housing import Housing

    fields = dict(over)
    if base is not None:
        keep = {"mass": base.mass, "damping_ratio": base.damping_ratio}
        if "mount_stiffness" not in fields and "mount_frequency_hz" not in fields:
            keep["mount_frequency_hz"] = base.mount_frequency_hz  # the mount as a frequency
        fields = {**keep, **fields}
    return Housing(**fields)


def _reference():
    from geardyn import reference_system

    return reference_system()


def _plain(value: Any) -> Any:
    """Tuples (as the specs store sequences) back to the lists that TOML parsing gives."""
    return [_plain(v) for v in value] if isinstance(value, (list, tuple)) else value


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ("nan" if value != value else
                                                        ("inf" if value > 0 else "-inf"))
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return str(value)


def dump_toml(data: Mapping[str, Any], _prefix: str = "") -> str:
    """Write a nested mapping of scalars, lists, tables and arrays of tables as TOML text.

    Parameters
    ----------
    data : mapping
        Scalars (str, bool, int, float), lists of scalars, mappings (tables) and lists of
        mappings (arrays of tables); scalars of a table come before its sub-tables.

    Returns
    -------
    str
        TOML text that ``tomllib.loads`` reads back as ``data``.

    Examples
    --------
    >>> import tomllib
    >>> from geardyn.config import dump_toml
    >>> data = {"simulation": {"duration": 0.5}, "faults": [{"type": "missing", "tooth": 3}]}
    >>> print(dump_toml(data), end="")
    [simulation]
    duration = 0.5
    <BLANKLINE>
    [[faults]]
    type = "missing"
    tooth = 3
    >>> tomllib.loads(dump_toml(data)) == data
    True
    """
    lines: list[str] = []
    scalars = {k: v for k, v in data.items()
               if not isinstance(v, Mapping) and not (isinstance(v, list) and v
                                                      and all(isinstance(x, Mapping) for x in v))}
    for key, value in scalars.items():
        lines.append(f"{key} = {_toml_value(value)}")
    for key, value in data.items():
        if key in scalars:
            continue
        name = f"{_prefix}{key}"
        if isinstance(value, Mapping):
            body = dump_toml(value, name + ".")
            lines.append(f"\n[{name}]\n{body}".rstrip())
        else:
            for item in value:
                lines.append(f"\n[[{name}]]\n{dump_toml(item, name + '.')}".rstrip())
    return "\n".join(lines).strip() + "\n"


#: ``{type: (class name, {field: check})}``: the fault registry with each field's check.
FAULT_TYPES = fault_types()
