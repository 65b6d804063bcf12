"""One combination of a sweep: build the system and faults, simulate once, add noise, indicators.

This is the only module of ``geardyn.datasets`` that knows the physics. A *task function* has the
signature ``fn(spec, task) -> list[SampleResult]`` (one result per ``task.samples`` entry);
:func:`simulate_task` is geardyn's, and any picklable function of that signature can replace it
(``make_dataset(..., task_function=...)``), e.g. to store another model's signals in the same kind
of store. :func:`run_task` wraps it so that a failure becomes recorded errors, never a crash.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from geardyn.datasets.plan import Task
from geardyn.datasets.spec import SweepSpec

__all__ = ["SampleResult", "noise_rng", "run_task", "simulate_task", "task_scenario"]


@dataclass(frozen=True)
class SampleResult:
    """What a task function returns for one sample.

    Attributes
    ----------
    index : int
        Sample index in the store.
    signals : dict of str to ndarray
        Each stored signal, shape ``(n_time,)``.
    indicators : dict of str to float
        Each stored indicator.
    error : str
        Empty on success; otherwise the failure, recorded in the store's ``error`` variable.
    warnings : tuple of str
        Warnings raised while computing the sample, shown once by the parent process.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.datasets import SampleResult
    >>> result = SampleResult(0, signals={"acceleration": np.zeros(8)}, indicators={"rms": 0.0})
    >>> result.error == ""
    True
    """

    index: int
    signals: dict = field(default_factory=dict)
    indicators: dict = field(default_factory=dict)
    error: str = ""
    warnings: tuple[str, ...] = ()


def noise_rng(spec: SweepSpec, index: int) -> np.random.Generator:
    """The noise generator of sample ``index``: a function of the spec seed and the index only,
    so the data are bit-identical whatever the number of workers or the order of completion.

    Parameters
    ----------
    spec : SweepSpec
        The sweep (its ``seed``).
    index : int
        The sample index in the store.

    Returns
    -------
    numpy.random.Generator

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({"dataset": {"name": "doc", "duration": 0.1},
    ...                             "cases": [{"label": "healthy"}]})
    >>> datasets.noise_rng(spec, 3).normal() == datasets.noise_rng(spec, 3).normal()
    True
    """
    return np.random.default_rng(np.random.SeedSequence([spec.seed, index]))


def _checked(spec: SweepSpec, task: Task, results: list, n_time: int) -> list[SampleResult]:
    """Turn a task function's output into one valid result per sample (bad ones become errors)."""
    by_index = {r.index: r for r in results}
    out = []
    for index, _, _ in task.samples:
        r = by_index.get(index)
        if r is None:
            out.append(SampleResult(index, error="task function returned no result for sample"))
            continue
        if r.error:
            out.append(SampleResult(index, error=str(r.error)))
            continue
        signals, problem = {}, ""
        for name in spec.signals:
            x = np.asarray(r.signals.get(name, ()), dtype=spec.dtype)
            if x.shape != (n_time,):
                problem = f"signal {name!r} has shape {x.shape}, expected ({n_time},)"
            elif not np.all(np.isfinite(x)):
                problem = f"signal {name!r} is not finite (the simulation diverged)"
            signals[name] = x
        if problem:
            out.append(SampleResult(index, error=problem))
            continue
        values = {k: float(r.indicators.get(k, math.nan)) for k in spec.indicators}
        out.append(SampleResult(index, signals, values))
    return out


def run_task(task_function, spec: SweepSpec, task: Task) -> list[SampleResult]:
    """Run one task in a worker; any exception is returned as the error of each of its samples.

    Parameters
    ----------
    task_function : callable
        ``fn(spec, task) -> list[SampleResult]``, e.g. :func:`simulate_task`.
    spec : SweepSpec
        The sweep.
    task : Task
        The task to run.

    Returns
    -------
    list of SampleResult
        One per sample of the task, checked (a bad result becomes an error).

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({"dataset": {"name": "doc", "duration": 0.1},
    ...                             "cases": [{"label": "healthy"}]})
    >>> def broken(spec, task):
    ...     raise RuntimeError("no such rig")
    >>> task = datasets.plan_sweep(spec).tasks[0]
    >>> [r.error for r in datasets.run_task(broken, spec, task)]
    ['RuntimeError: no such rig']
    """
    from geardyn.datasets.store import n_time

    # Warnings (e.g. a fit range exceeded) go back to the parent, which shows each once,
    # instead of every worker printing them over the progress bar.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            results = _checked(spec, task, list(task_function(spec, task)), n_time(spec))
        except Exception as exc:  # noqa: BLE001 - a failed sample is data, not a crash of the run
            message = " ".join(f"{type(exc).__name__}: {exc}".split())
            results = [SampleResult(index, error=message) for index, _, _ in task.samples]
    messages = tuple(dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in caught))
    if messages and results:
        results[0] = dataclasses.replace(results[0], warnings=messages)
    return results


# --- geardyn's own task function ----------------------------------------------------------


_BASES: dict[str, object] = {}


def _base(spec: SweepSpec):
    """The base :class:`geardyn.Scenario` of a spec (built once per worker and spec)."""
    if spec.hash not in _BASES:
        from geardyn.config import parse_simulation_config
        from geardyn.scenario import Scenario, Sensor, StiffnessOptions

        config = parse_simulation_config(dict(spec.base), source=spec.source)
        _BASES.clear()  # a worker serves one sweep at a time
        _BASES[spec.hash] = Scenario(
            system=config.build_system(), stiffness=StiffnessOptions(**config.stiffness),
            sensor=Sensor(spec.sensor_location, spec.sensor_direction_deg),
            duration=spec.duration, fs=spec.fs, settle=spec.settle, chain=config.build_chain())
    return _BASES[spec.hash]


def task_scenario(spec: SweepSpec, task: Task):
    """The :class:`geardyn.Scenario` of one task: the base with the task's operating point and
    faults, noise-free (each sample adds its own)."""
    from geardyn.datasets.plan import split_operating
    from geardyn.datasets.spec import apply_nested_axes
    from geardyn.faults import FAULT_KINDS

    base = _base(spec)
    system, chain = base.system, base.chain
    fields, nested = split_operating(task.operating)
    if fields:
        system = dataclasses.replace(system, **fields)
    if nested:  # errors.* and chain.* axes: the sample's gear errors and measurement chain
        system, chain = apply_nested_axes(system, chain, nested)
    faults = []
    for fault in task.faults:
        kwargs = dict(fault)
        faults.append(FAULT_KINDS[kwargs.pop("type")](**kwargs))
    return base.replace(system=system, faults=tuple(faults), chain=chain)


def simulate_task(spec: SweepSpec, task: Task) -> list[SampleResult]:
    """geardyn's task function: one :meth:`geardyn.scenario.Scenario.run`, then noise and
    indicators per sample.

    Noise (``geardyn.signals.add_noise`` at the sample's ``snr_db``; none for ``inf``) goes on the
    sensor signal only, and the indicators are computed on that noisy signal, as on a
    measurement. Mesh force and transmission error are stored noise-free.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    task : Task
        The simulation to run and its samples.

    Returns
    -------
    list of SampleResult
        One per sample.

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({"dataset": {"name": "doc", "duration": 0.1},
    ...                             "cases": [{"label": "healthy"}]})
    >>> results = datasets.simulate_task(spec, datasets.plan_sweep(spec).tasks[0])
    >>> results[0].error, results[0].signals["acceleration"].shape
    ('', (5120,))
    """
    from geardyn.scenario import Noise
    from geardyn.signals import indicators

    scenario = task_scenario(spec, task)
    if scenario.chain is not None:  # a chain draws its drift, impacts and floor per sample
        return _chain_samples(spec, task, scenario)
    result = scenario.run()
    n = scenario.n_samples
    # only what is stored or measured: the response filters each state row on first access
    # (the sensor signal needs two of its eighteen rows, the transmission error four)
    clean = {name: np.asarray(getattr(result, name))[:n]
             for name in spec.signals if name != "acceleration"}
    system = scenario.system
    shaft_hz = system.pinion_speed_rpm / 60.0
    teeth = system.pair.pinion.teeth
    results = []
    for index, snr_db, _ in task.samples:
        # the noise of sample `index`: SeedSequence([spec seed, index]) (noise_rng)
        noisy = result.with_noise(Noise(snr_db, (spec.seed, index)))
        # Indicators from the stored (dtype-rounded) signal: recomputing them from the store
        # gives the stored values exactly.
        measured = noisy.signal[:n].astype(spec.dtype)
        signals = {name: measured if name == "acceleration" else clean[name]
                   for name in spec.signals}
        values = {}
        if spec.indicators:
            table = indicators(measured, spec.fs, shaft_hz, teeth=teeth).as_dict()
            values = {name: float(table[name]) for name in spec.indicators}
        results.append(SampleResult(index, signals, values))
    return results


def _chain_samples(spec: SweepSpec, task: Task, scenario) -> list[SampleResult]:
    """One run per sample: the chain's random parts (speed drift, impacts, coloured floor) are
    drawn from the sample's seed (spec seed, index), as its white noise is, so a sample is the
    same whichever worker computes it and in whichever order; the drift changes the dynamics,
    so each sample is its own simulation."""
    from geardyn.scenario import Noise
    from geardyn.signals import indicators

    n = scenario.n_samples
    system = scenario.system
    shaft_hz = system.pinion_speed_rpm / 60.0
    teeth = system.pair.pinion.teeth
    drifting = scenario.chain.speed is not None and not scenario.chain.speed.is_constant
    results = []
    for index, snr_db, _ in task.samples:
        result = scenario.replace(noise=Noise(snr_db, (spec.seed, index))).run()
        measured = result.signal[:n].astype(spec.dtype)
        signals = {name: measured if name == "acceleration" else
                   np.asarray(getattr(result, name))[:n] for name in spec.signals}
        values = {}
        if spec.indicators:
            # the TSA follows the tacho the chain recorded (the speed drifts)
            if drifting:
                table = indicators(measured, spec.fs, teeth=teeth,
                                   tacho=result.recorded.tacho[:n]).as_dict()
            else:
                table = indicators(measured, spec.fs, shaft_hz, teeth=teeth).as_dict()
            values = {name: float(table[name]) for name in spec.indicators}
        results.append(SampleResult(index, signals, values))
    return results
