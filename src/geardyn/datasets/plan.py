"""Expanding a sweep spec into samples and simulation tasks, with every label of every sample.

The sample order is fixed by the spec alone: cases, then their fault-field grids (fields in the
order written), then speed, torque, friction, SNR and replicate (fastest). Samples that differ only
in SNR and replicate share one simulation (a *combination*, one :class:`Task`): noise is the only
thing that differs between them, so the dynamics run once per combination. Random draws come from
``SeedSequence([seed, crc32(key path)])``, so they depend on the spec only.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import zlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._validate import require_memory
from geardyn.config import fault_types
from geardyn.datasets.spec import AXES, Random, SweepSpec

__all__ = ["Plan", "Task", "check_plan", "count_samples", "plan_sweep", "split_operating"]

_OPERATING = ("pinion_speed_rpm", "pinion_torque", "friction_coefficient")
# memory of the plan per sample while it is built: its label row (a dict of ~15 entries) and
# its share of the task tuples (tracemalloc peak 487 B for a one-case spec)
_BYTES_PER_SAMPLE = 600


@dataclass(frozen=True)
class Task:
    """One simulation (a combination) and the samples drawn from it.

    Attributes
    ----------
    index : int
        Combination number (the ``combination`` coordinate of its samples).
    case : str
        Case label.
    faults : tuple of dict
        Concrete fault fields, ``{"type": "crack", "depth": 1e-3, ...}``.
    operating : dict
        ``pinion_speed_rpm``, ``pinion_torque``, ``friction_coefficient`` that are swept (others
        keep the base system's value).
    samples : tuple of (int, float, int)
        ``(sample index, snr_db, replicate)``; ``snr_db = inf`` means no noise.

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({
    ...     "dataset": {"name": "doc", "seed": 1, "duration": 0.1, "samples_per_combination": 2},
    ...     "axes": {"pinion_speed_rpm": [1200.0, 1800.0]},
    ...     "cases": [{"label": "healthy"}, {"label": "missing", "faults": [{"type": "missing"}]}]})
    >>> task = datasets.plan_sweep(spec).tasks[0]
    >>> task.case, task.operating, len(task.samples)
    ('healthy', {'pinion_speed_rpm': 1200.0}, 2)
    """

    index: int
    case: str
    faults: tuple[dict, ...]
    operating: dict
    samples: tuple[tuple[int, float, int], ...]


@dataclass(frozen=True)
class Plan:
    """The expanded sweep: tasks in order, one label column per sample parameter, and every
    parameter of the base system (``GearSystem`` fields, nested) as plain data.

    Attributes
    ----------
    spec : SweepSpec
        The sweep.
    tasks : tuple of Task
        One per simulation, in store order.
    coords : dict of str to ndarray
        One label column per sample (``case``, the axes, the fault fields...).
    base_system : dict
        The resolved base system, as stored in the dataset's attributes.

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({
    ...     "dataset": {"name": "doc", "seed": 1, "duration": 0.1, "samples_per_combination": 2},
    ...     "axes": {"pinion_speed_rpm": [1200.0, 1800.0]},
    ...     "cases": [{"label": "healthy"}, {"label": "missing", "faults": [{"type": "missing"}]}]})
    >>> plan = datasets.plan_sweep(spec)
    >>> plan.coords["case"].tolist()[:4]
    ['healthy', 'healthy', 'healthy', 'healthy']
    """

    spec: SweepSpec
    tasks: tuple[Task, ...]
    coords: dict[str, np.ndarray]
    base_system: dict[str, Any] = dataclasses.field(default_factory=dict)

    @property
    def n_samples(self) -> int:
        return len(self.coords["case"])


def _draw(spec: SweepSpec, path: str, value: Any) -> tuple:
    """The values of an axis or field: a grid as given, or the seeded random draw."""
    if not isinstance(value, Random):
        return value if isinstance(value, tuple) else (value,)
    rng = np.random.default_rng(np.random.SeedSequence([spec.seed, zlib.crc32(path.encode())]))
    if value.distribution == "integers":
        whole = rng.integers(int(value.low), int(value.high), value.count, endpoint=True)
        return tuple(int(v) for v in whole)
    if value.distribution == "loguniform":
        draws = np.exp(rng.uniform(math.log(value.low), math.log(value.high), value.count))
    else:
        draws = rng.uniform(value.low, value.high, value.count)
    return tuple(float(v) for v in draws)


def _fault_defaults(kind: str) -> dict[str, Any]:
    """Defaults of the fault class, for the label columns of fields a spec leaves out."""
    from geardyn.faults import FAULT_KINDS

    return {f.name: f.default for f in dataclasses.fields(FAULT_KINDS[kind])
            if f.default is not dataclasses.MISSING}


def _plain(value: Any) -> Any:
    """A spec object as plain JSON-able data: init fields of dataclasses, lists for tuples."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)
                if f.init and not f.name.startswith("_")}
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    return value


def _base(spec: SweepSpec) -> tuple[dict[str, float], dict[str, Any]]:
    """The base system's speed, torque and friction, and all its parameters as plain data
    (NaN and {} when the dynamics stage is absent)."""
    from geardyn.config import parse_simulation_config

    system = parse_simulation_config(dict(spec.base), source=spec.source).build_system()
    return ({k: _label_value(getattr(system, k)) for k in operating_axes() if "." not in k},
            _plain(system))


def _label_value(value: Any) -> float:
    """A system field as one label number: a bearing value the same at all four supports is
    that number; one that differs between supports has none (NaN)."""
    if isinstance(value, tuple):
        flat = [v for row in value for v in row]
        return float(flat[0]) if len(set(flat)) == 1 else math.nan
    return float(value)


def operating_axes() -> tuple[str, ...]:
    """The axes of a simulation: every axis of ``AXES`` but the noise level, in ``AXES`` order
    (``GearSystem`` fields, then ``errors.*`` and ``chain.*``: ``split_operating``)."""
    return tuple(k for k in AXES if k != "snr_db")


def split_operating(operating: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """A task's operating values as (``GearSystem`` fields, ``errors.*`` / ``chain.*`` axes).

    Parameters
    ----------
    operating : dict
        ``Task.operating``.

    Returns
    -------
    (dict, dict)

    Examples
    --------
    >>> from geardyn.datasets.plan import split_operating
    >>> split_operating({"pinion_torque": 20.0, "chain.noise.level_db": -40.0})
    ({'pinion_torque': 20.0}, {'chain.noise.level_db': -40.0})
    """
    nested = {k: v for k, v in operating.items() if "." in k}
    return {k: v for k, v in operating.items() if k not in nested}, nested


def _count(value: Any) -> int:
    if isinstance(value, Random):
        return int(value.count)
    return len(value) if isinstance(value, tuple) else 1


def count_samples(spec: SweepSpec) -> int:
    """Samples in the dataset of ``spec``, counted without expanding it."""
    per_case = 0
    for case in spec.cases:
        grid = 1
        for fault in case.faults:
            for name, value in fault.items():
                if name != "type":
                    grid *= _count(value)
        per_case += grid
    axes = math.prod(_count(spec.axes[k]) for k in AXES if k in spec.axes)
    return per_case * axes * spec.samples_per_combination


def plan_sweep(spec: SweepSpec) -> Plan:
    """Expand ``spec`` into its tasks and per-sample label columns (cheap: no simulation).

    Parameters
    ----------
    spec : SweepSpec
        The sweep.

    Returns
    -------
    Plan
        One task per simulation (a combination of case and operating point); its samples
        differ only in noise.

    Raises
    ------
    GearDesignError
        If the plan alone would not fit in memory (``geardyn._validate.memory_limit``).

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({
    ...     "dataset": {"name": "doc", "seed": 1, "duration": 0.1, "samples_per_combination": 2},
    ...     "axes": {"pinion_speed_rpm": [1200.0, 1800.0]},
    ...     "cases": [{"label": "healthy"}, {"label": "missing", "faults": [{"type": "missing"}]}]})
    >>> plan = datasets.plan_sweep(spec)
    >>> len(plan.tasks), plan.n_samples   # 2 cases x 2 speeds, 2 samples each
    (4, 8)
    """
    n = count_samples(spec)
    require_memory("the dataset plan", float(n) * _BYTES_PER_SAMPLE,
                   {"samples_per_combination": spec.samples_per_combination},
                   f"{n:.3g} samples = cases x fault-field grids x axes x "
                   "samples_per_combination: the axes' counts count too")
    axes = {k: _draw(spec, f"axes.{k}", spec.axes[k]) if k in spec.axes else (None,) for k in AXES}
    if "snr_db" not in spec.axes:
        axes["snr_db"] = (math.inf,)
    base, base_system = _base(spec)
    operating = operating_axes()
    # label columns: speed, torque and friction always (what every sample is run at), and any
    # other system field the spec sweeps
    columns = tuple(k for k in operating if k in _OPERATING or k in spec.axes)
    kinds = sorted({f["type"] for case in spec.cases for f in case.faults})
    fault_columns = {kind: tuple(fault_types()[kind][1]) for kind in kinds}
    defaults = {kind: _fault_defaults(kind) for kind in kinds}

    rows: list[dict[str, Any]] = []
    tasks: list[Task] = []
    for case_index, case in enumerate(spec.cases):
        # Every (fault, field) of the case is one grid axis, in the order written.
        keys, grids = [], []
        for j, fault in enumerate(case.faults):
            for name, value in fault.items():
                if name != "type":
                    keys.append((j, name))
                    grids.append(_draw(spec, f"cases[{case_index}].faults[{j}].{name}", value))
        for fault_values in itertools.product(*grids):
            faults = [{"type": f["type"]} for f in case.faults]
            for (j, name), v in zip(keys, fault_values, strict=True):
                faults[j][name] = v
            for op in itertools.product(*(axes[k] for k in operating)):
                chosen = {k: v for k, v in zip(operating, op, strict=True) if v is not None}
                samples = []
                for snr in axes["snr_db"]:
                    for replicate in range(spec.samples_per_combination):
                        index = len(rows)
                        samples.append((index, float(snr), replicate))
                        row = {"case": case.label, "case_index": case_index,
                               "combination": len(tasks), "replicate": replicate,
                               "snr_db": float(snr),
                               "fault_types": "+".join(f["type"] for f in faults) or "none"}
                        row.update({k: float(chosen[k] if k in chosen else base[k])
                                    for k in columns})
                        present = {f["type"]: f for f in faults}
                        for kind, names in fault_columns.items():
                            for name in names:
                                if kind in present:
                                    v = present[kind].get(name, defaults[kind].get(name))
                                else:
                                    v = None
                                row[f"{kind}_{name}"] = v
                        rows.append(row)
                tasks.append(Task(len(tasks), case.label, tuple(faults), chosen, tuple(samples)))

    coords: dict[str, np.ndarray] = {}
    for name in rows[0]:
        column = [row[name] for row in rows]
        kind = name.split("_", 1)[0]
        field_check = (fault_types()[kind][1].get(name.split("_", 1)[1])
                       if kind in fault_columns else None)
        if isinstance(column[0], str) or (field_check is not None and field_check[0] == "str"):
            # Fixed-width unicode: xarray's where/groupby work on it (numpy's StringDType, which
            # zarr returns for variable-length strings, does not promote with NaN).
            coords[name] = np.array(["" if v is None else str(v) for v in column], dtype=str)
        elif field_check is not None and field_check[0] == "int" or name in (
                "case_index", "combination", "replicate"):
            coords[name] = np.array([-1 if v is None else int(v) for v in column], dtype=np.int64)
        else:
            coords[name] = np.array([math.nan if v is None else float(v) for v in column])
    return Plan(spec, tuple(tasks), coords, base_system)


def check_plan(plan: Plan) -> None:
    """Refuse, before any store or worker exists, a sample that could only fail.

    Every distinct fault combination is checked against the gear pair (tooth numbers, a crack
    through the tooth, a pit off the flank...: ``geardyn.faults.check_faults``) and every
    distinct operating point against the system's limits (``GearSystem`` ranges, and the
    torque whose static mesh deflection exceeds 5 % of the module: ``simulate`` refuses it),
    so that a spec with ``tooth = [0, 50]`` on a 23-tooth pinion, a 9 mm crack or a torque of
    1e9 N m is an error now rather than a store of failed samples.
    """
    import geardyn.faults as fault_specs
    from geardyn.config import parse_simulation_config
    from geardyn.dynamics.simulate import check_load
    from geardyn.faults import check_faults
    from geardyn.scenario import StiffnessOptions
    from geardyn.stiffness.tvms import mesh_stiffness

    spec = plan.spec
    config = parse_simulation_config(dict(spec.base), source=spec.source)
    system = config.build_system()
    # the samples' stiffness model (an FE record is ~18 % softer than the PE one on the
    # reference pair, so its torque limit is lower), over one healthy revolution
    record_options = StiffnessOptions(**config.stiffness).as_kwargs()
    record_options["revolutions"] = 1
    k_mean = None
    seen_faults: set = set()
    seen_operating: set = set()
    for task in plan.tasks:
        where = f"{spec.source}: cases[{_case_index(spec, task.case)}] ({task.case!r})"
        key = tuple(tuple(sorted(f.items())) for f in task.faults)
        if key not in seen_faults:
            seen_faults.add(key)
            try:
                built = tuple(getattr(fault_specs, fault_types()[f["type"]][0])(
                    **{k: v for k, v in f.items() if k != "type"}) for f in task.faults)
                check_faults(system.pair, built)
            except GearDesignError as exc:
                raise GearDesignError(f"{where} with {_fields(task.faults)}: {exc}") from None
        fields, _ = split_operating(task.operating)  # errors.*, chain.*: checked by the spec
        op = tuple(sorted(fields.items()))
        if op not in seen_operating:
            seen_operating.add(op)
            try:
                run = dataclasses.replace(system, **fields)
                if k_mean is None:  # the healthy record's mean: faults only lower it
                    k_mean = mesh_stiffness(system.pair, **record_options).mean
                check_load(run, k_mean)
            except GearDesignError as exc:
                given = ", ".join(f"{k} = {v:g}" for k, v in fields.items())
                raise GearDesignError(f"{spec.source}: axes ({given}): {exc}") from None


def _case_index(spec: SweepSpec, label: str) -> int:
    return next(i for i, case in enumerate(spec.cases) if case.label == label)


def _fields(faults: tuple[dict, ...]) -> str:
    return "; ".join(", ".join(f"{k} = {v!r}" for k, v in f.items()) for f in faults) or "none"
