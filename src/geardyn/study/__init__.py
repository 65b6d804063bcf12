"""The seed study: healthy pair and the seed's three pinion faults, from TVMS to checked claims.

:func:`run_study` computes, for each case of :data:`SEED_CASES` on the reference rig, the mesh
stiffness, the 6-DOF response, the sensor signal and its analysis (:func:`geardyn.case.run_case`,
through :class:`geardyn.Scenario` and :func:`geardyn.signals.analyze_signal`); :func:`check_claims`
then states, with the measured numbers, whether each qualitative claim of the seed paper
(:doc:`/references`) holds in the simulation, and :func:`write_study_outputs` writes the
figures, tables, signals and ``report.html`` of ``geardyn demo``.

- :mod:`geardyn.study.cases`: the four cases as configs (:func:`seed_config`);
- :mod:`geardyn.study.run`: :func:`run_study` and its :class:`Study`;
- :mod:`geardyn.study.claims`: the nine claims, by name (:data:`CLAIM_NAMES`), and the
  thresholds that read the seed's words (:data:`CLAIM_THRESHOLDS`), fixed before looking at any
  result and printed with it; a claim that does not hold is reported as such;
- :mod:`geardyn.study.report`: the report (figures by :mod:`geardyn.plots`, files by
  :mod:`geardyn.report`).

The generic parts the study uses live below it and are re-exported here: the signal analysis in
:mod:`geardyn.signals` (``analyze_signal``, ``SignalAnalysis``, ``mesh_harmonics``) and one
analysed case in :mod:`geardyn.case` (``run_case``, ``CaseResult``, ``analysis_shaft``).
"""

from geardyn.case import CaseResult, analysis_shaft, run_case
from geardyn.signals.analysis import SignalAnalysis, analyze_signal, mesh_harmonics
from geardyn.study.cases import CASE_LABELS, SEED_CASES, seed_config
from geardyn.study.claims import CLAIM_NAMES, CLAIM_THRESHOLDS, Claim, check_claims
from geardyn.study.report import write_study_outputs
from geardyn.study.run import Study, run_study

__all__ = [
    "CASE_LABELS",
    "CLAIM_NAMES",
    "CLAIM_THRESHOLDS",
    "SEED_CASES",
    "CaseResult",
    "Claim",
    "SignalAnalysis",
    "Study",
    "analysis_shaft",
    "analyze_signal",
    "check_claims",
    "mesh_harmonics",
    "run_case",
    "run_study",
    "seed_config",
    "write_study_outputs",
]
