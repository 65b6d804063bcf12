"""The seed paper's nine qualitative claims, each a named check on the four analysed cases.

Each claim is one function below, registered under its name (:data:`CLAIM_NAMES`); it reads
the cases' analyses and states, with the measured numbers, whether the claim holds. The
thresholds that turn the seed's words ("dominate", "much weaker", "comparable") into a verdict
are :data:`CLAIM_THRESHOLDS`, fixed before looking at any result and printed with it; a claim
that does not hold is reported as such.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from geardyn.signals.analysis import ORDERS

__all__ = ["CLAIM_NAMES", "CLAIM_THRESHOLDS", "Claim", "check_claims"]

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
_ORDER = ("missing", "crack", "pit", "healthy")  # the severity ordering the seed reports


@dataclass(frozen=True)
class Claim:
    """One claim of the seed, its measured evidence and the verdict.

    Attributes
    ----------
    case : str
        The case it is about (``"all"`` for the orderings).
    statement : str
        The claim, in the seed's words with this rig's frequencies.
    measured : str
        The numbers it was checked on, with the thresholds.
    holds : bool
        Whether the simulation bears it out.
    name : str
        Its key in :data:`CLAIM_NAMES` (``Study.claim(name)``).

    Examples
    --------
    >>> from geardyn.study import Claim
    >>> claim = Claim("pit", "sidebands weaker than the crack's", "-8 dB re crack", True,
    ...               "pit_sidebands_weaker_than_crack")
    >>> claim.verdict
    'holds'
    """

    case: str
    statement: str
    measured: str
    holds: bool
    name: str

    @property
    def verdict(self) -> str:
        """``"holds"`` or ``"does not hold"``."""
        return "holds" if self.holds else "does not hold"


_Cases = Mapping[str, Any]  # case name -> CaseResult
_CLAIMS: dict[str, Callable[[_Cases], Claim]] = {}


def _claim(name: str) -> Callable[[Callable[[_Cases, str], Claim]], Callable[[_Cases], Claim]]:
    """Register a claim check under ``name``; checks run in the order they are defined."""
    def register(check: Callable[[_Cases, str], Claim]) -> Callable[[_Cases], Claim]:
        def run(cases: _Cases) -> Claim:
            return check(cases, name)

        _CLAIMS[name] = run
        return run
    return register


def _db(ratio: float) -> float:
    return float(10 * np.log10(max(ratio, 1e-300)))


def _energy(analysis: Any) -> float:
    """Synchronous sideband energy of a case, floored so that ratios to it stay finite."""
    return max(analysis.total_sideband_energy, 1e-300)


def _fault_tooth(case: Any) -> int:
    """The faulted pinion tooth of a seed case (its first fault's)."""
    return int(case.faults[0].tooth) if case.faults else 0


def _faulty_window(stiffness: Any, fault_tooth: int) -> np.ndarray:
    """Mask of the TVMS angles at which pinion tooth ``fault_tooth`` is (or would be) in mesh."""
    pair = stiffness.pair
    mesh = 2 * np.pi / pair.pinion.teeth
    start = fault_tooth * mesh
    length = pair.contact_ratio * mesh
    phase = (stiffness.angle - start) % (2 * np.pi)
    return phase <= length


def _ser_top(analysis: Any) -> int:
    """Harmonic with the largest TSA sideband energy ratio."""
    sers = [analysis.indicators.get(f"ser_h{h}", np.nan) for h in analysis.harmonics]
    return analysis.harmonics[int(np.nanargmax(sers))]


def _modes_text(case: Any) -> str:
    """``; modes at ... kHz`` of the linearised system at the mean stiffness, when available."""
    try:
        modes = case.system.natural_frequencies_hz(case.stiffness.mean)
    except (AttributeError, TypeError, ValueError):
        return ""
    listed = ", ".join(f"{f / 1e3:.2f}" for f in modes)
    return f"; the rig's modes (mean stiffness): {listed} kHz"


def _excitation_top(case: Any) -> int:
    """Harmonic with the largest shaft-order sidebands in the TVMS itself (the excitation)."""
    k = case.stiffness
    revs = int(k.revolutions)
    amp = np.abs(np.fft.rfft(k.total)) * 2 / k.total.size
    z = case.system.pair.pinion.teeth
    harmonics = case.analysis.harmonics
    energy = [sum(amp[(h * z + sgn * o) * revs] ** 2 for sgn in (-1, 1) for o in ORDERS)
              for h in harmonics]
    return harmonics[int(np.argmax(energy))]


# --- the claims, in the seed's order ----------------------------------------------------------


@_claim("healthy_mesh_dominates")
def _healthy_mesh_dominates(cases: _Cases, name: str) -> Claim:
    """Healthy: f_m and its harmonics dominate the spectrum."""
    th, a = CLAIM_THRESHOLDS, cases["healthy"].analysis
    fm, fp = a.mesh_hz, a.shaft_hz
    frac = a.mesh_power_fraction
    band = a.spectrum.frequency_hz > 0.5 * fp
    f_top = float(a.spectrum.frequency_hz[band][np.argmax(a.spectrum.amplitude[band])])
    k_top = round(f_top / fm)
    top_is_mesh = k_top >= 1 and abs(f_top - k_top * fm) <= 2 * a.spectrum.resolution_hz
    return Claim(
        "healthy", f"the mesh frequency {fm:g} Hz and its harmonics dominate the spectrum",
        f"{100 * frac:.1f} % of the spectral power within +-2 bins of k x {fm:g} Hz "
        f"(threshold {100 * th['healthy_mesh_power_fraction']:.0f} %); largest line "
        f"{f_top:.1f} Hz = {f_top / fm:.2f} f_m",
        bool(frac >= th["healthy_mesh_power_fraction"] and top_is_mesh), name)


@_claim("crack_impacts_once_per_revolution")
def _crack_impacts(cases: _Cases, name: str) -> Claim:
    """Crack: periodic impacts once per pinion revolution, at the cracked tooth."""
    th, c = CLAIM_THRESHOLDS, cases["crack"]
    a, healthy = c.analysis, cases["healthy"].analysis
    mesh_angle = 2 * np.pi / c.system.pair.pinion.teeth
    start = _fault_tooth(c) * mesh_angle
    window = c.system.pair.contact_ratio * mesh_angle
    ang = (a.residual_peak_angle - start) % (2 * np.pi)  # from the cracked tooth's entry
    in_window = (ang <= window + mesh_angle) or (ang >= 2 * np.pi - mesh_angle)
    kurt, kurt_h = a.residual_kurtosis, healthy.residual_kurtosis
    return Claim(
        "crack",
        f"periodic impacts once per pinion revolution (f_p = {healthy.shaft_hz:g} Hz) at the "
        "cracked tooth",
        f"TSA residual peak at {np.degrees(a.residual_peak_angle):.1f} deg (cracked tooth in "
        f"mesh {np.degrees(start):g}-{np.degrees(start + window):.1f} deg, +-1 mesh period "
        f"allowed), {a.residual_dominance:.1f} x the residual a quarter revolution away "
        f"(healthy {healthy.residual_dominance:.1f}; threshold {th['dominance']:g}); "
        f"residual kurtosis {kurt:.2f} vs healthy {kurt_h:.2f}; in the raw "
        f"waveform the event is {a.dominance:.2f} x the rest of the revolution",
        bool(in_window and a.residual_dominance >= th["dominance"] and kurt > kurt_h), name)


@_claim("crack_sidebands_strongest_at_2fm")
def _crack_sidebands(cases: _Cases, name: str) -> Claim:
    """Crack: f_p sidebands around the mesh harmonics, strongest around 2 f_m."""
    c = cases["crack"]
    a, healthy = c.analysis, cases["healthy"].analysis
    e, e0 = a.sync_sideband_energy, healthy.sync_sideband_energy
    strongest = a.harmonics[int(np.argmax(e))]
    gain = _db(a.total_sideband_energy / _energy(healthy))
    return Claim(
        "crack", "f_p sidebands around the mesh harmonics, strongest around 2 f_m",
        f"synchronous (TSA) sideband energy {gain:+.1f} dB vs healthy; per harmonic "
        f"{a.harmonics[0]}..{a.harmonics[-1]}: "
        + ", ".join(f"{_db(v / max(e0.sum(), 1e-300)):+.1f}" for v in e)
        + f" dB re healthy total; strongest around {strongest} f_m (relative to its harmonic, "
        f"TSA SER: around {_ser_top(a)} f_m; in the TVMS itself, the excitation: "
        f"around {_excitation_top(c)} f_m){_modes_text(c)}",
        bool(gain > 0 and strongest == 2), name)


@_claim("pit_sidebands_weaker_than_crack")
def _pit_sidebands(cases: _Cases, name: str) -> Claim:
    """Pit: f_p sidebands present but much weaker than for the crack."""
    th = CLAIM_THRESHOLDS
    pit, crack, healthy = (cases[k].analysis for k in ("pit", "crack", "healthy"))
    ratio = _db(pit.total_sideband_energy / _energy(crack))
    return Claim(
        "pit", "f_p sidebands present but much weaker than for the crack",
        f"pit synchronous sideband energy {ratio:+.1f} dB re crack (threshold "
        f"{th['pit_vs_crack_sideband_db']:+.0f} dB); "
        f"{_db(pit.total_sideband_energy / _energy(healthy)):+.1f} dB re healthy",
        bool(ratio <= th["pit_vs_crack_sideband_db"]
             and pit.total_sideband_energy > healthy.total_sideband_energy), name)


@_claim("missing_tvms_near_zero")
def _missing_tvms(cases: _Cases, name: str) -> Claim:
    """Missing tooth: near-zero TVMS over its mesh period."""
    th, m = CLAIM_THRESHOLDS, cases["missing"]
    mask = _faulty_window(m.stiffness, _fault_tooth(m))
    kmin = float(np.min(m.stiffness.total[mask]))
    kmean = float(cases["healthy"].stiffness.mean)
    return Claim(
        "missing", "near-zero TVMS over the missing tooth's mesh period",
        f"min TVMS {kmin:.3g} N/m = {100 * kmin / kmean:.1f} % of the healthy mean "
        f"{kmean:.3g} N/m (threshold {100 * th['missing_tvms_fraction']:.0f} %)",
        bool(kmin <= th["missing_tvms_fraction"] * kmean), name)


@_claim("missing_shocks_once_per_revolution")
def _missing_shocks(cases: _Cases, name: str) -> Claim:
    """Missing tooth: very large shocks once per pinion revolution."""
    th, m = CLAIM_THRESHOLDS, cases["missing"]
    a, healthy = m.analysis, cases["healthy"].analysis
    shock = a.peak / healthy.peak
    per, dom = a.periodic_fraction, a.dominance
    return Claim(
        "missing", "very large shocks once per pinion revolution",
        f"peak |a| {a.peak:.3g} = {shock:.1f} x healthy (threshold "
        f"{th['missing_shock_ratio']:g}); the largest event of {100 * per:.0f} % of the "
        f"revolutions starts within one mesh period of the same angle (healthy: "
        f"{100 * healthy.periodic_fraction:.0f} %; threshold "
        f"{100 * th['periodic_fraction']:.0f} %); it is {dom:.1f} x the largest |a| a quarter "
        f"revolution away (healthy {healthy.dominance:.2f}; threshold "
        f"{th['dominance']:g}); contact lost {100 * m.contact_loss_fraction:.2f} % of the time",
        bool(shock >= th["missing_shock_ratio"] and per >= th["periodic_fraction"]
             and dom >= th["dominance"]), name)


@_claim("missing_wide_comb")
def _missing_comb(cases: _Cases, name: str) -> Claim:
    """Missing tooth: a wide comb of f_p sidebands comparable to the mesh harmonics."""
    th = CLAIM_THRESHOLDS
    a = cases["missing"].analysis
    per_h = a.sidebands.amplitude.reshape(len(a.harmonics), -1)
    centre = per_h.shape[1] // 2  # each harmonic's row: -orders .. 0 .. +orders
    side_max = np.delete(per_h, centre, axis=1).max(axis=1)
    comparable = float(np.max(side_max / per_h[:, centre]))
    lines = a.comb_lines
    return Claim(
        "missing", "a wide comb of f_p sidebands with amplitudes comparable to the mesh harmonics",
        f"{lines} f_p lines up to {a.harmonics[-1]} f_m reach "
        f"{100 * th['comb_relative']:.0f} % of the "
        f"largest mesh harmonic (crack: {cases['crack'].analysis.comb_lines}, healthy: "
        f"{cases['healthy'].analysis.comb_lines}; threshold {th['comb_min_lines']}); largest "
        f"sideband / its harmonic = {comparable:.2f} (threshold {th['comparable_ratio']:g})",
        bool(lines >= th["comb_min_lines"] and comparable >= th["comparable_ratio"]), name)


@_claim("ordering_sideband_energy")
def _ordering_sidebands(cases: _Cases, name: str) -> Claim:
    """All: severity ordering in synchronous sideband energy."""
    sbe = [cases[k].analysis.total_sideband_energy for k in _ORDER]
    return Claim(
        "all", "severity ordering missing > crack > pit > healthy in synchronous sideband energy",
        ", ".join(f"{k} {_db(v / max(sbe[-1], 1e-300)):+.1f} dB"
                  for k, v in zip(_ORDER, sbe, strict=True))
        + " (re healthy)",
        bool(all(a > b for a, b in itertools.pairwise(sbe))), name)


@_claim("ordering_kurtosis")
def _ordering_kurtosis(cases: _Cases, name: str) -> Claim:
    """All: severity ordering in residual kurtosis (NA4)."""
    ks = [cases[k].analysis.residual_kurtosis for k in _ORDER]
    return Claim(
        "all", "severity ordering missing > crack > pit > healthy in residual kurtosis (NA4)",
        ", ".join(f"{k} {v:.2f}" for k, v in zip(_ORDER, ks, strict=True)),
        bool(all(a > b for a, b in itertools.pairwise(ks))), name)


#: The names of the seed's claims, in the order :func:`check_claims` returns them.
CLAIM_NAMES = tuple(_CLAIMS)


def check_claims(cases: Mapping[str, Any]) -> tuple[Claim, ...]:
    """Check each claim of the seed on the four cases; see :data:`CLAIM_THRESHOLDS`.

    Parameters
    ----------
    cases : mapping of str to CaseResult
        The analysed ``"healthy"``, ``"crack"``, ``"pit"`` and ``"missing"`` cases
        (:func:`geardyn.case.run_case`; ``Study.cases``).

    Returns
    -------
    tuple of Claim
        One per name of :data:`CLAIM_NAMES`, in that order.

    Examples
    --------
    >>> from geardyn.case import run_case
    >>> from geardyn.study import CLAIM_NAMES, check_claims, seed_config
    >>> cases = {name: run_case(name, seed_config(name, duration=0.2, fs=12800.0))
    ...          for name in ("healthy", "crack", "pit", "missing")}
    >>> claims = check_claims(cases)
    >>> [c.name for c in claims] == list(CLAIM_NAMES)
    True
    >>> {c.name: c.verdict for c in claims}["missing_tvms_near_zero"]
    'holds'
    """
    missing = [k for k in _ORDER if k not in cases]
    if missing:
        from geardyn._errors import GearDesignError

        raise GearDesignError("cases must hold the seed's four cases 'healthy', 'crack', "
                              f"'pit' and 'missing'; missing {missing}")
    return tuple(check(cases) for check in _CLAIMS.values())
