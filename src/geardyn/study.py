"""The seed study: healthy pair and the seed's three pinion faults, from TVMS to checked claims.

``run_study()`` computes, for each case of :data:`SEED_CASES` on the reference rig, the mesh
stiffness over one pinion revolution, the 6-DOF response, the sensor signal and its analysis
(:func:`analyze_signal`); ``check_claims()`` then states, with the measured numbers, whether each
qualitative claim of the seed paper (:doc:`/references`) holds in the simulation. The
thresholds that turn the seed's words ("dominate", "much weaker", "comparable") into a verdict are
given in :data:`CLAIM_THRESHOLDS`, fixed before looking at any result, and printed with it; a
claim that does not hold is reported as such.
"""

from __future__ import annotations

import itertools
import time as _time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn.config import SimulationConfig, parse_simulation_config

__all__ = [
    "CLAIM_THRESHOLDS",
    "CaseResult",
    "Claim",
    "SEED_CASES",
    "SignalAnalysis",
    "Study",
    "analyze_signal",
    "check_claims",
    "mesh_harmonics",
    "analysis_shaft",
    "run_case",
    "run_study",
    "seed_config",
]

# The seed's cases as config mappings (the same content as examples/<name>.toml).
SEED_CASES: dict[str, dict[str, Any]] = {
    "healthy": {},
    "crack": {"faults": [{"type": "crack", "gear": "pinion", "tooth": 0, "depth": 1e-3,
                          "angle_deg": 45.0, "start": 0.5}]},
    "pit": {"faults": [{"type": "pit", "gear": "pinion", "tooth": 0, "length": 1e-3,
                        "width": 10e-3, "depth": 0.5e-3}]},
    "missing": {"faults": [{"type": "missing", "gear": "pinion", "tooth": 0}]},
}
CASE_LABELS = {
    "healthy": "healthy",
    "crack": "root crack 1 mm / 45 deg (mid-fillet)",
    "pit": "pit 1 x 10 x 0.5 mm at pitch point",
    "missing": "missing tooth",
}
HARMONICS = (1, 2, 3, 4, 5)
ORDERS = tuple(range(1, 7))


def mesh_harmonics(fs: float, mesh_hz: float, shaft_hz: float, teeth: int | None = None,
                   ) -> tuple[tuple[int, ...], str]:
    """The mesh harmonics analysed at a rate: those whose sidebands stay below Nyquist.

    The harmonics of ``HARMONICS`` whose +``ORDERS`` sidebands stay below fs/2, and a note
    saying which limit cut the others. When even the first does not fit, the message names both
    possible causes: a rate too low, or a tooth count / speed that misplaces the mesh.

    Parameters
    ----------
    fs : float
        Sampling rate [Hz].
    mesh_hz, shaft_hz : float
        Mesh and shaft frequency [Hz].
    teeth : int, optional
        Tooth count, named in the message.

    Returns
    -------
    (harmonics, note) : (tuple of int, str)
        The harmonics to analyse and the reason fewer than all (``""`` when none was cut).

    Examples
    --------
    >>> from geardyn.study import mesh_harmonics
    >>> mesh_harmonics(6400.0, 690.0, 30.0)[0]
    (1, 2, 3, 4)
    >>> mesh_harmonics(51200.0, 690.0, 30.0)
    ((1, 2, 3, 4, 5), '')
    """
    nyquist = fs / 2.0
    top = ORDERS[-1] * shaft_hz
    fit = tuple(h for h in HARMONICS if h * mesh_hz + top < nyquist)
    if not fit:
        teeth_text = f"{teeth} teeth x {shaft_hz:.6g} Hz = " if teeth else ""
        raise GearDesignError(
            f"the mesh frequency ({teeth_text}{mesh_hz:.6g} Hz) plus {ORDERS[-1]} shaft-order "
            f"sidebands ({mesh_hz + top:.6g} Hz) is above the Nyquist frequency fs/2 = "
            f"{nyquist:g} Hz: check the tooth count (--teeth) and the speed (--shaft-hz) -- a "
            "wrong one misplaces the mesh -- or record at a higher rate"
        )
    if len(fit) == len(HARMONICS):
        return fit, ""
    cut = fit[-1] + 1
    return fit, (
        f"mesh harmonics {fit[0]}..{fit[-1]} analysed: harmonic {cut} "
        f"({cut * mesh_hz:.6g} Hz) + {ORDERS[-1]} sidebands ({cut * mesh_hz + top:.6g} Hz) would "
        f"pass the Nyquist frequency {nyquist:g} Hz of fs = {fs:g} Hz"
    )

# How the seed's qualitative words are read (chosen before running; printed with the verdicts).
CLAIM_THRESHOLDS = {
    "healthy_mesh_power_fraction": 0.9,  # "dominate": >= 90 % of the spectral power at k f_m
    "pit_vs_crack_sideband_db": -6.0,    # "much weaker": pit sideband energy <= crack - 6 dB
    "missing_tvms_fraction": 0.05,       # "near zero": min TVMS <= 5 % of the healthy mean
    "missing_shock_ratio": 3.0,          # "large shocks": peak |a| >= 3 x the healthy peak
    "periodic_fraction": 0.8,            # once per revolution in >= 80 % of the revolutions
    "dominance": 2.0,                    # ... standing out: >= 2 x the rest of the revolution
    "comb_relative": 0.1,                # a comb line counts when >= 10 % of the largest k f_m
    "comb_min_lines": 20,                # "wide comb": >= 20 such f_p lines besides k f_m
    "comparable_ratio": 0.5,             # "comparable": largest sideband >= 0.5 x its harmonic
}


def seed_config(name: str, *, duration: float = 1.0, fs: float = 51200.0,
                snr_db: float | None = None, seed: int = 0,
                contact: str | None = None, model: str | None = None) -> SimulationConfig:
    """The config of one seed case (``"healthy"``, ``"crack"``, ``"pit"``, ``"missing"``);
    ``contact`` = the tooth-contact model of ``GearSystem`` (None: the reference's);
    ``model`` = the stiffness model, ``"pe"`` or ``"fe"`` (None: ``"pe"``, the seed's)."""
    if name not in SEED_CASES:
        from geardyn._validate import require_choice

        require_choice("case", name, tuple(SEED_CASES))
    sim = {"duration": duration, "fs": fs, "seed": seed}
    if snr_db is not None:
        sim["snr_db"] = snr_db
    mapping = {**SEED_CASES[name], "simulation": sim}
    if contact is not None:
        mapping["system"] = {"contact": contact}
    if model is not None:
        mapping["stiffness"] = {**mapping.get("stiffness", {}), "model": model}
    return parse_simulation_config(mapping, source=f"<{name}>")


# --- analysis ---------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SignalAnalysis:
    """What the demo and ``geardyn analyze`` compute from one signal.

    Attributes
    ----------
    fs, shaft_hz, mesh_hz : float
        Sampling rate, shaft (sideband spacing) and mesh frequency [Hz].
    spectrum : geardyn.signals.Spectrum
        Hann spectrum of the whole record (for plots).
    sidebands : geardyn.signals.SidebandTable
        Mesh harmonics 1..5 (``HARMONICS``) and their +-1..6 shaft-order sidebands (flat-top).
    harmonic_amplitude : ndarray, shape (n_harmonics,)
        Amplitude of each mesh harmonic.
    sideband_energy : ndarray, shape (n_harmonics,)
        Sum of the squared sideband amplitudes around each harmonic, in the spectrum of the
        whole record [unit^2].
    sync_sideband_energy : ndarray, shape (n_harmonics,)
        The same on the TSA's order spectrum (orders h z +- 1..6): only what is synchronous
        with the shaft, so non-synchronous lines and noise do not count [unit^2]. The claims and
        orderings use this one, as a diagnostician would.
    mesh_power_fraction : float
        Share of the spectral power (DC excluded) within +-2 bins of the mesh harmonics.
    comb_lines : int
        Number of shaft-order lines (not mesh harmonics) up to the last analysed harmonic that
        reach ``CLAIM_THRESHOLDS["comb_relative"]`` of the largest mesh harmonic.
    tsa : object
        The time-synchronous average (``geardyn.signals.tsa``) over shaft revolutions.
    indicators : dict
        Condition indicators (``geardyn.signals.indicators``) by name.
    residual_peak_angle : float
        Shaft angle of the largest absolute TSA residual [rad], 0 = start of a revolution.
    periodic_fraction : float
        Share of revolutions whose largest event starts (first sample at half the revolution's
        largest absolute value) within one mesh period of the median onset angle: 1 for one
        impact per revolution at a fixed angle. A deterministic periodic signal repeats every
        revolution, so this alone does not make an impact: see ``dominance``.
    dominance : float
        Median over revolutions of the largest absolute value over the largest one farther than
        a quarter revolution from it: about 1 when every mesh looks alike, >> 1 for one shock
        per revolution.
    residual_dominance : float
        The same on the TSA residual: how much the largest residual event stands out.
    rms, peak : float
        Of the whole signal.
    harmonics : tuple of int
        The mesh harmonics analysed (those of ``HARMONICS`` below Nyquist with their
        sidebands, see :func:`mesh_harmonics`); the per-harmonic arrays follow it.
    notes : tuple of str
        What limited the analysis (harmonics cut by the rate...), for the user.
    """

    fs: float
    shaft_hz: float
    mesh_hz: float
    spectrum: Any
    sidebands: Any
    harmonic_amplitude: np.ndarray
    sideband_energy: np.ndarray
    sync_sideband_energy: np.ndarray
    mesh_power_fraction: float
    comb_lines: int
    tsa: Any
    indicators: Mapping[str, float]
    residual_peak_angle: float
    periodic_fraction: float
    dominance: float
    residual_dominance: float
    rms: float
    peak: float
    harmonics: tuple[int, ...] = HARMONICS
    notes: tuple[str, ...] = ()

    @property
    def total_sideband_energy(self) -> float:
        """Synchronous (TSA) sideband energy summed over the analysed harmonics [unit^2]."""
        return float(np.sum(self.sync_sideband_energy))

    @property
    def residual_kurtosis(self) -> float:
        """Kurtosis of the TSA residual (NA4 of one record)."""
        return float(self.indicators["na4"])

    def summary(self) -> dict[str, float]:
        """The numbers of one row of the indicators table."""
        row = {"rms": self.rms, "peak": self.peak}
        row.update({k: float(v) for k, v in self.indicators.items()})
        row["sideband_energy_tsa"] = self.total_sideband_energy
        for h, e in zip(self.harmonics, self.sync_sideband_energy, strict=True):
            row[f"sideband_energy_tsa_h{h}"] = float(e)
        row["sideband_energy_spectrum"] = float(np.sum(self.sideband_energy))
        row["dominance"] = self.dominance
        row["residual_dominance"] = self.residual_dominance
        row["mesh_power_fraction"] = self.mesh_power_fraction
        row["comb_lines"] = self.comb_lines
        return row


def _dominance(rows: np.ndarray) -> float:
    """Median over rows (revolutions) of max / max farther than a quarter revolution from it."""
    n = rows.shape[1]
    peak_at = np.argmax(rows, axis=1)
    lag = np.abs((np.arange(n)[None, :] - peak_at[:, None] + n / 2) % n - n / 2)
    far = np.where(lag > n / 4, rows, 0.0).max(axis=1)
    return float(np.median(rows.max(axis=1) / np.maximum(far, np.finfo(float).tiny)))


def analyze_signal(values, fs: float, shaft_hz: float | None, teeth: int, *,
                   time_start: float = 0.0, tacho=None, pulses=None) -> SignalAnalysis:
    """Spectrum, sidebands, TSA, indicators and impact periodicity of one signal.

    Parameters
    ----------
    values : array_like, shape (n,)
        The signal (e.g. housing acceleration [m/s^2]).
    fs : float
        Sampling rate [Hz].
    shaft_hz : float or None
        Rotation frequency of the shaft of interest [Hz] (pinion: 30 Hz on the reference rig);
        None with ``tacho`` = its mean speed.
    teeth : int
        Teeth of the gear on that shaft (mesh frequency = teeth x shaft_hz).
    time_start : float
        Time of the first sample [s]. Without a tacho the shaft is taken at angle 0 at t = 0
        (constant speed), so the record is trimmed to start on a whole revolution.
    tacho : array_like, optional
        Once-per-revolution pulse signal sampled with ``values`` (e.g. a key-phasor): the TSA
        then follows the measured speed and its angle 0 is the pulse's rising edge.
    pulses : array_like, optional
        Or the once-per-revolution times themselves [s from the first sample], e.g.
        ``geardyn.signals.estimate_speed(...).pulses`` (computed order tracking).
    """
    from geardyn import signals
    from geardyn._validate import require_int, require_positive

    fs = require_positive("fs", fs)
    teeth = require_int("teeth", teeth, 1, None)
    values = np.asarray(values, dtype=float)
    if tacho is not None and pulses is not None:
        raise GearDesignError("give tacho (a pulse signal) or pulses (pulse times), not both")
    if tacho is not None:
        pulses = signals.pulse_times(np.asarray(tacho, dtype=float), fs)
    if pulses is not None:
        pulses = np.asarray(pulses, dtype=float)
        if shaft_hz is None:  # the mean speed over the whole revolutions seen
            shaft_hz = (pulses.size - 1) / (pulses[-1] - pulses[0])
    shaft_hz = require_positive("shaft_hz", shaft_hz)
    mesh_hz = teeth * shaft_hz
    if pulses is None:
        # Start on a revolution boundary, so that TSA angles are shaft angles.
        start_rev = np.ceil(time_start * shaft_hz - 1e-9) / shaft_hz
        skip = int(round((start_rev - time_start) * fs))
    else:
        skip = int(np.floor(pulses[0] * fs))  # the first pulse at t in [0, 1/fs)
        pulses = pulses - skip / fs
    x = values[skip:]
    n_rev = int(np.floor(x.size * shaft_hz / fs + 1e-9)) if pulses is None else pulses.size - 1
    if n_rev < 2:
        raise GearDesignError(
            f"signal must cover at least 2 shaft revolutions ({2 / shaft_hz:.4g} s) after the "
            f"first revolution boundary; got {x.size / fs:.4g} s"
        )

    harmonics, limit = mesh_harmonics(fs, mesh_hz, shaft_hz, teeth)
    spec = signals.spectrum(x, fs, "hann")
    table = signals.sidebands(x, fs, mesh_hz, shaft_hz, harmonics=harmonics, orders=ORDERS)
    per = table.amplitude.reshape(len(harmonics), 2 * len(ORDERS) + 1)
    harmonic_amp = per[:, len(ORDERS)].copy()
    side = np.delete(per, len(ORDERS), axis=1)
    sideband_energy = np.sum(side**2, axis=1)

    # Power share of the mesh harmonics up to Nyquist (+-2 bins holds a Hann line).
    power = spec.amplitude[1:] ** 2
    freqs = spec.frequency_hz[1:]
    k = np.rint(freqs / mesh_hz)
    near = (k >= 1) & (np.abs(freqs - k * mesh_hz) <= 2.0 * spec.resolution_hz + 1e-9)
    mesh_fraction = float(power[near].sum() / power.sum()) if power.sum() > 0 else 0.0

    # Shaft-order comb up to the last analysed harmonic, mesh harmonics excluded.
    n_lines = int((harmonics[-1] * mesh_hz + ORDERS[-1] * shaft_hz) // shaft_hz)
    orders_all = np.arange(1, n_lines + 1)
    orders_all = orders_all[orders_all % teeth != 0]
    _, line_amp = table.spectrum.peak(orders_all * shaft_hz, table.tolerance_hz)
    comb = int(np.sum(line_amp >= CLAIM_THRESHOLDS["comb_relative"] * harmonic_amp.max()))

    if pulses is None:
        sync = signals.tsa(x, fs, shaft_hz, teeth=teeth)  # all whole revolutions
    else:
        sync = signals.tsa(x, fs, tacho=pulses[pulses <= (x.size - 1) / fs], teeth=teeth)
    residual = np.asarray(sync.residual)
    angle = 2 * np.pi * np.argmax(np.abs(residual)) / residual.size
    residual_dominance = _dominance(np.abs(residual)[None, :])
    inds = signals.indicators(sync, ser_harmonics=harmonics).as_dict()
    order_amp = sync.order_amplitudes()
    side_orders = np.array([[h * teeth + sgn * o for sgn in (-1, 1) for o in ORDERS]
                            for h in harmonics])
    if side_orders.max() >= order_amp.size:
        raise GearDesignError(
            f"the TSA resolves orders up to {order_amp.size - 1}; harmonic {harmonics[-1]} "
            f"+ {ORDERS[-1]} sidebands needs {side_orders.max()}: raise fs"
        )
    sync_energy = np.sum(order_amp[side_orders] ** 2, axis=1)

    # Once-per-revolution events: in each revolution, the onset of its largest event (first
    # sample reaching half the revolution's max |x|). The onset, not the max: after a shock
    # the structure rings for several mesh periods and the largest sample wanders among them.
    per_rev = int(round(fs / shaft_hz))
    usable = np.abs(x[: (x.size // per_rev) * per_rev].reshape(-1, per_rev))
    onset = np.argmax(usable >= 0.5 * usable.max(axis=1, keepdims=True), axis=1)
    mesh_samples = per_rev / teeth
    centre = np.median(onset)
    dist = np.abs((onset - centre + per_rev / 2) % per_rev - per_rev / 2)
    periodic = float(np.mean(dist <= mesh_samples))
    dominance = _dominance(usable)

    return SignalAnalysis(
        fs=fs, shaft_hz=shaft_hz, mesh_hz=mesh_hz, spectrum=spec, sidebands=table,
        harmonic_amplitude=harmonic_amp, sideband_energy=sideband_energy,
        sync_sideband_energy=sync_energy, mesh_power_fraction=mesh_fraction, comb_lines=comb,
        tsa=sync, indicators=inds,
        residual_peak_angle=float(angle), periodic_fraction=periodic, dominance=dominance,
        residual_dominance=residual_dominance,
        rms=float(np.sqrt(np.mean(x**2))), peak=float(np.max(np.abs(x))),
        harmonics=harmonics, notes=(limit,) if limit else (),
    )


# --- cases ------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class CaseResult:
    """One simulated and analysed case."""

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


def analysis_shaft(faults) -> str:
    """The shaft whose revolutions the TSA and sidebands follow: the gear when every fault is
    on the gear, else the pinion (healthy, pinion faults, or both)."""
    return "gear" if faults and all(f.gear == "gear" for f in faults) else "pinion"


def run_case(name: str, config: SimulationConfig, *, label: str | None = None,
             progress: Callable[[str, bool], None] | None = None, base_system=None) -> CaseResult:
    """Run one config through :class:`geardyn.Scenario` and analyse its signal.

    ``progress(message, done)`` is called before (``done=False``) and after (``done=True``) each
    of the three steps (stiffness, dynamics, analysis), for a progress bar.
    """
    report = progress or (lambda _msg, _done: None)
    timings: dict[str, float] = {}
    started: list = []

    def step(what: str) -> None:
        now = _time.perf_counter()
        if started:  # the previous step is done
            timings[started[-1][0]] = now - started[-1][1]
            report(f"{name}: {started[-1][2]}", True)
        key, text = {"stiffness": ("tvms", "mesh stiffness"), "dynamics": ("dynamics", "dynamics"),
                     "analysis": ("analysis", "analysis")}[what]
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
                              time_start=time_start)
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
    """The four seed cases and the claims checked on them."""

    cases: Mapping[str, CaseResult]
    claims: tuple
    duration: float
    wall_time: float
    warnings: tuple[str, ...] = ()


def run_study(duration: float = 1.0, *, fs: float = 51200.0, snr_db: float | None = None,
              seed: int = 0, contact: str | None = None, model: str | None = None,
              progress: Callable[[str, bool], None] | None = None) -> Study:
    """Run the seed study: TVMS, dynamics and analysis of the four cases, then the claims.

    ``model``: the stiffness model of every case (``"pe"``, the seed's, by default; ``"fe"``:
    plane FE with coupled load sharing). ``progress`` is passed to :func:`run_case` (3 steps
    per case, 12 in all).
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


# --- claims -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Claim:
    """One claim of the seed, its measured evidence and the verdict."""

    case: str
    statement: str
    measured: str
    holds: bool

    @property
    def verdict(self) -> str:
        return "holds" if self.holds else "does not hold"


def _floor(analysis) -> float:
    """Sideband energy of a case, floored so that ratios to it stay finite."""
    return max(analysis.total_sideband_energy, 1e-300)


def _db(ratio: float) -> float:
    return float(10 * np.log10(max(ratio, 1e-300)))


def _faulty_window(stiffness, fault_tooth: int = 0) -> np.ndarray:
    """Mask of the TVMS angles at which pinion tooth ``fault_tooth`` is (or would be) in mesh."""
    pair = stiffness.pair
    mesh = 2 * np.pi / pair.pinion.teeth
    start = fault_tooth * mesh
    length = pair.contact_ratio * mesh
    phase = (stiffness.angle - start) % (2 * np.pi)
    return phase <= length


def _ser_top(analysis) -> int:
    """Harmonic with the largest TSA sideband energy ratio."""
    sers = [analysis.indicators.get(f"ser_h{h}", np.nan) for h in HARMONICS]
    return HARMONICS[int(np.nanargmax(sers))]


def _modes_text(case: CaseResult) -> str:
    """``; modes at ... kHz`` of the linearised system at the mean stiffness, when available."""
    try:
        modes = case.system.natural_frequencies_hz(case.stiffness.mean)
    except (AttributeError, TypeError, ValueError):
        return ""
    listed = ", ".join(f"{f / 1e3:.2f}" for f in modes)
    return f"; the rig's modes (mean stiffness): {listed} kHz"


def _excitation_top(case: CaseResult) -> int:
    """Harmonic with the largest shaft-order sidebands in the TVMS itself (the excitation)."""
    k = case.stiffness
    revs = int(k.revolutions)
    amp = np.abs(np.fft.rfft(k.total)) * 2 / k.total.size
    z = case.system.pair.pinion.teeth
    energy = [sum(amp[(h * z + sgn * o) * revs] ** 2 for sgn in (-1, 1) for o in ORDERS)
              for h in HARMONICS]
    return HARMONICS[int(np.argmax(energy))]


def check_claims(cases: Mapping[str, CaseResult]) -> tuple[Claim, ...]:
    """Check each claim of the seed on the four cases; see :data:`CLAIM_THRESHOLDS`."""
    th = CLAIM_THRESHOLDS
    h, c, p, m = (cases[k] for k in ("healthy", "crack", "pit", "missing"))
    A = {k: v.analysis for k, v in cases.items()}
    claims: list[Claim] = []
    fm = A["healthy"].mesh_hz
    fp = A["healthy"].shaft_hz

    # Healthy: f_m and harmonics dominate.
    frac = A["healthy"].mesh_power_fraction
    spec = A["healthy"].spectrum
    band = spec.frequency_hz > 0.5 * fp
    f_top = float(spec.frequency_hz[band][np.argmax(spec.amplitude[band])])
    k_top = round(f_top / fm)
    top_is_mesh = k_top >= 1 and abs(f_top - k_top * fm) <= 2 * spec.resolution_hz
    claims.append(Claim(
        "healthy", f"the mesh frequency {fm:g} Hz and its harmonics dominate the spectrum",
        f"{100 * frac:.1f} % of the spectral power within +-2 bins of k x {fm:g} Hz "
        f"(threshold {100 * th['healthy_mesh_power_fraction']:.0f} %); largest line "
        f"{f_top:.1f} Hz = {f_top / fm:.2f} f_m",
        bool(frac >= th["healthy_mesh_power_fraction"] and top_is_mesh)))

    # Crack: once-per-revolution impacts at f_p at the cracked tooth.
    mesh_angle = 2 * np.pi / c.system.pair.pinion.teeth
    window = c.system.pair.contact_ratio * mesh_angle
    ang = A["crack"].residual_peak_angle
    in_window = (ang <= window + mesh_angle) or (ang >= 2 * np.pi - mesh_angle)
    kurt = {k: A[k].residual_kurtosis for k in A}
    claims.append(Claim(
        "crack",
        f"periodic impacts once per pinion revolution (f_p = {fp:g} Hz) at the cracked tooth",
        f"TSA residual peak at {np.degrees(ang):.1f} deg (cracked tooth in mesh 0-"
        f"{np.degrees(window):.1f} deg, +-1 mesh period allowed), "
        f"{A['crack'].residual_dominance:.1f} x the residual a quarter revolution away "
        f"(healthy {A['healthy'].residual_dominance:.1f}; threshold {th['dominance']:g}); "
        f"residual kurtosis {kurt['crack']:.2f} vs healthy {kurt['healthy']:.2f}; in the raw "
        f"waveform the event is {A['crack'].dominance:.2f} x the rest of the revolution",
        bool(in_window and A["crack"].residual_dominance >= th["dominance"]
             and kurt["crack"] > kurt["healthy"])))

    # Crack: f_p sidebands, strongest around 2 f_m.
    e = A["crack"].sync_sideband_energy
    e0 = A["healthy"].sync_sideband_energy
    strongest = HARMONICS[int(np.argmax(e))]
    gain = _db(A["crack"].total_sideband_energy / max(A["healthy"].total_sideband_energy, 1e-300))
    claims.append(Claim(
        "crack", "f_p sidebands around the mesh harmonics, strongest around 2 f_m",
        f"synchronous (TSA) sideband energy {gain:+.1f} dB vs healthy; per harmonic 1..5: "
        + ", ".join(f"{_db(v / max(e0.sum(), 1e-300)):+.1f}" for v in e)
        + f" dB re healthy total; strongest around {strongest} f_m (relative to its harmonic, "
        f"TSA SER: around {_ser_top(A['crack'])} f_m; in the TVMS itself, the excitation: "
        f"around {_excitation_top(c)} f_m){_modes_text(c)}",
        bool(gain > 0 and strongest == 2)))

    # Pit: sidebands much weaker than for the crack.
    ratio = _db(A["pit"].total_sideband_energy / max(A["crack"].total_sideband_energy, 1e-300))
    claims.append(Claim(
        "pit", "f_p sidebands present but much weaker than for the crack",
        f"pit synchronous sideband energy {ratio:+.1f} dB re crack (threshold "
        f"{th['pit_vs_crack_sideband_db']:+.0f} dB); "
        f"{_db(A['pit'].total_sideband_energy / _floor(A['healthy'])):+.1f} dB re healthy",
        bool(ratio <= th["pit_vs_crack_sideband_db"]
             and A["pit"].total_sideband_energy > A["healthy"].total_sideband_energy)))

    # Missing tooth: near-zero TVMS over its period.
    mask = _faulty_window(m.stiffness)
    kmin = float(np.min(m.stiffness.total[mask]))
    kmean = float(h.stiffness.mean)
    claims.append(Claim(
        "missing", "near-zero TVMS over the missing tooth's mesh period",
        f"min TVMS {kmin:.3g} N/m = {100 * kmin / kmean:.1f} % of the healthy mean "
        f"{kmean:.3g} N/m (threshold {100 * th['missing_tvms_fraction']:.0f} %)",
        bool(kmin <= th["missing_tvms_fraction"] * kmean)))

    # Missing tooth: large shocks once per revolution.
    shock = A["missing"].peak / A["healthy"].peak
    per = A["missing"].periodic_fraction
    dom = A["missing"].dominance
    claims.append(Claim(
        "missing", "very large shocks once per pinion revolution",
        f"peak |a| {A['missing'].peak:.3g} = {shock:.1f} x healthy (threshold "
        f"{th['missing_shock_ratio']:g}); the largest event of {100 * per:.0f} % of the "
        f"revolutions "
        f"starts within one mesh period of the same angle (healthy: "
        f"{100 * A['healthy'].periodic_fraction:.0f} %; threshold "
        f"{100 * th['periodic_fraction']:.0f} %); it is {dom:.1f} x the largest |a| a quarter "
        f"revolution away (healthy {A['healthy'].dominance:.2f}; threshold "
        f"{th['dominance']:g}); contact lost {100 * m.contact_loss_fraction:.2f} % of the time",
        bool(shock >= th["missing_shock_ratio"] and per >= th["periodic_fraction"]
             and dom >= th["dominance"])))

    # Missing tooth: wide comb with amplitudes comparable to the mesh harmonics.
    tab = A["missing"].sidebands
    per_h = tab.amplitude.reshape(len(HARMONICS), -1)
    carrier = per_h[:, len(ORDERS)]
    side_max = np.delete(per_h, len(ORDERS), axis=1).max(axis=1)
    comparable = float(np.max(side_max / carrier))
    lines = A["missing"].comb_lines
    claims.append(Claim(
        "missing", "a wide comb of f_p sidebands with amplitudes comparable to the mesh harmonics",
        f"{lines} f_p lines up to {HARMONICS[-1]} f_m reach "
        f"{100 * th['comb_relative']:.0f} % of the "
        f"largest mesh harmonic (crack: {A['crack'].comb_lines}, healthy: "
        f"{A['healthy'].comb_lines}; threshold {th['comb_min_lines']}); largest sideband / its "
        f"harmonic = {comparable:.2f} (threshold {th['comparable_ratio']:g})",
        bool(lines >= th["comb_min_lines"] and comparable >= th["comparable_ratio"])))

    # Orderings the tests assert too.
    order = ("missing", "crack", "pit", "healthy")
    sbe = [A[k].total_sideband_energy for k in order]
    claims.append(Claim(
        "all", "severity ordering missing > crack > pit > healthy in synchronous sideband energy",
        ", ".join(f"{k} {_db(v / max(sbe[-1], 1e-300)):+.1f} dB"
                  for k, v in zip(order, sbe, strict=True))
        + " (re healthy)",
        bool(all(a > b for a, b in itertools.pairwise(sbe)))))
    ks = [kurt[k] for k in order]
    claims.append(Claim(
        "all", "severity ordering missing > crack > pit > healthy in residual kurtosis (NA4)",
        ", ".join(f"{k} {v:.2f}" for k, v in zip(order, ks, strict=True)),
        bool(all(a > b for a, b in itertools.pairwise(ks)))))
    return tuple(claims)
