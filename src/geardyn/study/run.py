"""Running cases: a config through :class:`geardyn.Scenario`, then :func:`analyze_signal`.

:func:`run_case` is one case (also what ``geardyn simulate`` runs); :func:`run_study` the seed
study's four, with the claims checked on them.
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from geardyn.config import SimulationConfig
from geardyn.signals.analysis import HARMONICS, ORDERS, SignalAnalysis, analyze_signal
from geardyn.study.cases import CASE_LABELS, SEED_CASES, seed_config
from geardyn.study.claims import CLAIM_THRESHOLDS, Claim, check_claims

__all__ = ["CaseResult", "Study", "analysis_shaft", "run_case", "run_study"]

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
    >>> from geardyn.study import run_case, seed_config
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
        """Unit of the signal (from the sensor quantity of the config)."""
        return self.config.simulation.units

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
    >>> from geardyn.study import analysis_shaft
    >>> analysis_shaft([]), analysis_shaft([geardyn.MissingTooth(gear="gear", tooth=5)])
    ('pinion', 'gear')
    """
    return "gear" if faults and all(f.gear == "gear" for f in faults) else "pinion"


def run_case(name: str, config: SimulationConfig, *, label: str | None = None,
             progress: Callable[[str, bool], None] | None = None,
             base_system: Any = None) -> CaseResult:
    """Run one config through :class:`geardyn.Scenario` and analyse its signal.

    The analysis (:func:`geardyn.signals.analyze_signal`) follows the shaft of
    :func:`analysis_shaft`, from the first revolution boundary after the record's start, and
    counts comb lines at the seed study's ``CLAIM_THRESHOLDS["comb_relative"]``.

    Parameters
    ----------
    name : str
        The case's key (and its label when it is a seed case and ``label`` is not given).
    config : SimulationConfig
        What to run (:func:`geardyn.config.load_simulation_config`, :func:`seed_config`).
    label : str, optional
        How figures label the case (default: the seed's label of ``name``, else ``name``).
    progress : callable, optional
        ``progress(message, done)``, called before (``done=False``) and after
        (``done=True``) each of the three steps (stiffness, dynamics, analysis), for a
        progress bar.
    base_system : GearSystem, optional
        The system the config's settings are applied to (default: the reference system).

    Returns
    -------
    CaseResult
        The signal, its companions, the stiffness record and the analysis.

    Examples
    --------
    >>> from geardyn.study import run_case, seed_config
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
    analysis = analyze_signal(signal, scenario.fs, shaft_hz, getattr(pair, shaft).teeth,
                              time_start=time_start, harmonics=HARMONICS, orders=ORDERS,
                              comb_relative=CLAIM_THRESHOLDS["comb_relative"])
    timings["analysis"] = _time.perf_counter() - started[-1][1]
    report(f"{name}: done", True)
    companions = {
        "mesh_force": (np.asarray(response.mesh_force), "N"),
        "transmission_error": (np.asarray(response.transmission_error), "m"),
        "contact_loss": (np.asarray(response.contact_loss), "1"),
    }
    return CaseResult(
        name=name, label=label or CASE_LABELS.get(name, name), config=config, system=system,
        faults=faults, stiffness=stiffness, shaft=shaft, signal=signal, fs=scenario.fs,
        time_start=time_start,
        companions=companions,
        contact_loss_fraction=float(np.mean(np.asarray(response.contact_loss))),
        analysis=analysis, timings=timings,
    )


@dataclass(frozen=True, eq=False)
class Study:
    """The four seed cases and the claims checked on them (:func:`run_study`).

    Attributes
    ----------
    cases : mapping of str to CaseResult
        ``"healthy"``, ``"crack"``, ``"pit"``, ``"missing"``.
    claims : tuple of Claim
        The seed's claims in the order of :data:`CLAIM_NAMES`; look one up with :meth:`claim`.
    duration : float
        Signal length per case [s].
    wall_time : float
        Seconds the whole study took.
    warnings : tuple of str
        The warnings the stages raised, once each (e.g. a fit used outside its range).

    Examples
    --------
    >>> from geardyn.study import run_study
    >>> study = run_study(0.2, fs=12800.0)
    >>> list(study.cases)
    ['healthy', 'crack', 'pit', 'missing']
    >>> study.claim("missing_tvms_near_zero").verdict
    'holds'
    """

    cases: Mapping[str, CaseResult]
    claims: tuple[Claim, ...]
    duration: float
    wall_time: float
    warnings: tuple[str, ...] = ()

    def claim(self, name: str) -> Claim:
        """The claim named ``name``.

        Parameters
        ----------
        name : str
            One of :data:`CLAIM_NAMES`.

        Returns
        -------
        Claim
            That claim, its evidence and verdict.

        Raises
        ------
        GearDesignError
            ``name`` is not a claim of the study (the message lists them).
        """
        from geardyn._validate import require_choice

        require_choice("claim", name, tuple(c.name for c in self.claims))
        return next(c for c in self.claims if c.name == name)


def run_study(duration: float = 1.0, *, fs: float = 51200.0, snr_db: float | None = None,
              seed: int = 0, contact: str | None = None, model: str | None = None,
              progress: Callable[[str, bool], None] | None = None) -> Study:
    """Run the seed study: TVMS, dynamics and analysis of the four cases, then the claims.

    Parameters
    ----------
    duration : float
        Signal length per case after settling [s].
    fs : float
        Sampling rate [Hz].
    snr_db : float, optional
        White noise at this SNR [dB]; None: none.
    seed : int
        Seed of the noise generator.
    contact : str, optional
        Tooth-contact model (``"geometric"`` or ``"extended"``); None: the reference system's.
    model : str, optional
        Stiffness model of every case: ``"pe"`` (the seed's, by default) or ``"fe"`` (plane FE
        with coupled load sharing).
    progress : callable, optional
        Passed to :func:`run_case` (3 steps per case, 12 in all).

    Returns
    -------
    Study
        The cases, the claims (:func:`check_claims`), the wall time and the warnings raised.

    Examples
    --------
    >>> from geardyn.study import CLAIM_NAMES, run_study
    >>> study = run_study(0.2, fs=12800.0)
    >>> len(study.claims) == len(CLAIM_NAMES) == 9
    True
    >>> study.claim("ordering_sideband_energy").case
    'all'
    """
    import warnings

    t0 = _time.perf_counter()
    cases = {}
    # Warnings of the stages (e.g. a fit used outside its range) go into the report, once each.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for name in SEED_CASES:
            config = seed_config(name, duration=duration, fs=fs, snr_db=snr_db, seed=seed,
                                 contact=contact, model=model)
            cases[name] = run_case(name, config, progress=progress)
    notes = tuple(dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in caught))
    claims = check_claims(cases)
    return Study(cases=cases, claims=claims, duration=duration,
                 wall_time=_time.perf_counter() - t0, warnings=notes)
