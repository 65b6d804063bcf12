"""One analysed case: a config run through :class:`geardyn.Scenario`, then its signal analysed.

:func:`run_case` gives a :class:`CaseResult`: the signal and its companions, the stiffness
record and :func:`geardyn.signals.analyze_signal` of the signal, on the shaft of
:func:`analysis_shaft`. ``geardyn simulate`` runs it for each config; the seed study
(:mod:`geardyn.study`) for each of its four cases; :mod:`geardyn.plots` (``figure_*``) and
:mod:`geardyn.report` draw and write mappings of case name -> ``CaseResult``.
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from geardyn.config import SimulationConfig
from geardyn.signals.analysis import COMB_RELATIVE, SignalAnalysis, analyze_signal

__all__ = ["CaseResult", "analysis_shaft", "run_case"]

# the steps of a case as the progress callback names them: (timings key, text)
_STEPS = {"stiffness": ("tvms", "mesh stiffness"), "dynamics": ("dynamics", "dynamics"),
          "analysis": ("analysis", "analysis")}


@dataclass(frozen=True, eq=False)
class CaseResult:
    """One simulated and analysed case (:func:`run_case`).

    Attributes
    ----------
    name, label : str
        The case's key and how figures and tables label it.
    config : SimulationConfig
        What was run.
    system : GearSystem
        The system simulated.
    faults : tuple of fault specs
        The faults in the signal.
    stiffness : MeshStiffness
        The mesh stiffness record the dynamics read.
    shaft : str
        ``"pinion"`` or ``"gear"``: the shaft whose revolutions the analysis follows
        (:func:`analysis_shaft`).
    signal : ndarray, shape (n,)
        The sensor signal, in ``units``.
    fs : float
        Its sampling rate [Hz].
    time_start : float
        Time of its first sample [s] (after settling).
    companions : mapping of str to (ndarray, str)
        Other signals of the run with their units: mesh force [N], transmission error [m],
        contact loss [1].
    contact_loss_fraction : float
        Share of the samples in which the teeth lost contact.
    analysis : SignalAnalysis
        The analysis of ``signal``.
    timings : mapping of str to float
        Seconds spent in each step (``tvms``, ``dynamics``, ``analysis``).

    Examples
    --------
    >>> from geardyn.case import run_case
    >>> from geardyn.study import seed_config
    >>> case = run_case("healthy", seed_config("healthy", duration=0.2, fs=12800.0))
    >>> case.shaft, case.shaft_hz, case.teeth, case.units
    ('pinion', 30.0, 23, 'm/s^2')
    >>> case.signal.size == round(0.2 * case.fs)
    True
    """

    name: str
    label: str
    config: SimulationConfig
    system: Any
    faults: tuple
    stiffness: Any
    shaft: str
    signal: np.ndarray
    fs: float
    time_start: float
    companions: Mapping[str, tuple[np.ndarray, str]]
    contact_loss_fraction: float
    analysis: SignalAnalysis
    timings: Mapping[str, float] = field(default_factory=dict)

    @property
    def shaft_hz(self) -> float:
        """Rotation frequency of the analysed shaft [Hz]."""
        return self.analysis.shaft_hz

    @property
    def units(self) -> str:
        """Unit of the signal (the sensor quantity of the config, scaled by its chain's sensor
        sensitivity when that is not 1)."""
        units = self.config.simulation.units
        chain = self.config.build_chain()
        if chain is not None and chain.sensor is not None and chain.sensor.sensitivity != 1.0:
            return f"{chain.sensor.sensitivity:g} x {units}"
        return units

    @property
    def teeth(self) -> int:
        """Teeth on the analysed shaft."""
        return getattr(self.system.pair, self.shaft).teeth


def analysis_shaft(faults: Any) -> str:
    """The shaft whose revolutions the TSA and sidebands follow.

    Parameters
    ----------
    faults : sequence of fault specs
        The faults of the case (each with a ``gear`` of ``"pinion"`` or ``"gear"``).

    Returns
    -------
    str
        ``"gear"`` when every fault is on the gear, else ``"pinion"`` (healthy, pinion faults,
        or both).

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.case import analysis_shaft
    >>> analysis_shaft([]), analysis_shaft([geardyn.MissingTooth(gear="gear", tooth=5)])
    ('pinion', 'gear')
    """
    return "gear" if faults and all(f.gear == "gear" for f in faults) else "pinion"


def run_case(name: str, config: SimulationConfig, *, label: str | None = None,
             progress: Callable[[str, bool], None] | None = None,
             base_system: Any = None, comb_relative: float = COMB_RELATIVE) -> CaseResult:
    """Run one config through :class:`geardyn.Scenario` and analyse its signal.

    The analysis (:func:`geardyn.signals.analyze_signal`, its default harmonics and sideband
    orders) follows the shaft of :func:`analysis_shaft`, from the first revolution boundary
    after the record's start.

    Parameters
    ----------
    name : str
        The case's key.
    config : SimulationConfig
        What to run (:func:`geardyn.config.load_simulation_config`,
        :func:`geardyn.study.seed_config`).
    label : str, optional
        How figures label the case (default: ``name``).
    progress : callable, optional
        ``progress(message, done)``, called before (``done=False``) and after
        (``done=True``) each of the three steps (stiffness, dynamics, analysis), for a
        progress bar.
    base_system : GearSystem, optional
        The system the config's settings are applied to (default: the reference system).
    comb_relative : float
        Passed to :func:`geardyn.signals.analyze_signal`: the fraction of the largest mesh
        harmonic a shaft-order line must reach to count as a comb line.

    Returns
    -------
    CaseResult
        The signal, its companions, the stiffness record and the analysis.

    Examples
    --------
    >>> from geardyn.case import run_case
    >>> from geardyn.study import seed_config
    >>> steps = []
    >>> case = run_case("missing", seed_config("missing", duration=0.2, fs=12800.0),
    ...                 progress=lambda message, done: steps.append((message, done)))
    >>> steps[0], steps[-1]
    (('missing: mesh stiffness', False), ('missing: done', True))
    >>> bool(case.stiffness.total.min() < 0.5 * case.stiffness.mean)  # the tooth is gone
    True
    """
    report = progress or (lambda _msg, _done: None)
    timings: dict[str, float] = {}
    started: list = []

    def step(what: str) -> None:
        now = _time.perf_counter()
        if started:  # the previous step is done
            timings[started[-1][0]] = now - started[-1][1]
            report(f"{name}: {started[-1][2]}", True)
        key, text = _STEPS[what]
        started.append((key, now, text))
        report(f"{name}: {text}", False)

    scenario = config.scenario(base_system)
    result = scenario.run(progress=step)
    system, faults, stiffness = scenario.system, scenario.faults, result.stiffness
    response, signal = result.response, result.signal

    step("analysis")
    time_start = result.time_start  # the pinion is at angle omega t: the TSA aligns with tooth 0
    pair = system.pair
    shaft = analysis_shaft(faults)
    shaft_hz = system.pinion_speed_rpm / 60.0
    if shaft == "gear":
        shaft_hz *= pair.pinion.teeth / pair.gear.teeth
    pulses = None
    recorded = result.recorded
    if recorded is not None and np.any(recorded.speed_ratio != 1.0):
        # the speed fluctuates: the TSA and sidebands follow the shaft's own revolutions (the
        # angle the dynamics integrated), as a tacho on that shaft would give them
        from geardyn.measurement.speed import revolution_times

        ratio = 1.0 if shaft == "pinion" else pair.pinion.teeth / pair.gear.teeth
        pulses = revolution_times(recorded.pinion_angle, scenario.fs, ratio)
    analysis = analyze_signal(signal, scenario.fs, shaft_hz, getattr(pair, shaft).teeth,
                              time_start=time_start, pulses=pulses, comb_relative=comb_relative)
    timings["analysis"] = _time.perf_counter() - started[-1][1]
    report(f"{name}: done", True)
    companions = {
        "mesh_force": (np.asarray(response.mesh_force), "N"),
        "transmission_error": (np.asarray(response.transmission_error), "m"),
        "contact_loss": (np.asarray(response.contact_loss), "1"),
    }
    if recorded is not None:  # what the rig records beside the signal: its key-phasor
        companions["tacho"] = (np.asarray(recorded.tacho), "V")
    return CaseResult(
        name=name, label=label or name, config=config, system=system,
        faults=faults, stiffness=stiffness, shaft=shaft, signal=signal, fs=scenario.fs,
        time_start=time_start,
        companions=companions,
        contact_loss_fraction=float(np.mean(np.asarray(response.contact_loss))),
        analysis=analysis, timings=timings,
    )
