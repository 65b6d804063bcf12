"""Running the seed study: its four cases (:func:`geardyn.case.run_case`), then the claims."""

from __future__ import annotations

import time as _time
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from geardyn.case import CaseResult, run_case
from geardyn.study.cases import CASE_LABELS, SEED_CASES, seed_config
from geardyn.study.claims import CLAIM_THRESHOLDS, Claim, check_claims

__all__ = ["Study", "run_study"]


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
        Passed to :func:`geardyn.case.run_case` (3 steps per case, 12 in all).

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
            cases[name] = run_case(name, config, label=CASE_LABELS[name], progress=progress,
                                   comb_relative=CLAIM_THRESHOLDS["comb_relative"])
    notes = tuple(dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in caught))
    claims = check_claims(cases)
    return Study(cases=cases, claims=claims, duration=duration,
                 wall_time=_time.perf_counter() - t0, warnings=notes)
