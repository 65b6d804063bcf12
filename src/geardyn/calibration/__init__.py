"""Model updating against a measured healthy signal (``docs/measurement.md``).

- :func:`calibrate` -> :class:`CalibrationResult` (fitted values, residuals per feature,
  identifiability statement, the fitted rig)
- :class:`Parameter` (what to fit, with bounds; names in ``PARAMETER_NAMES``), :class:`Rig`
  (system + sensor direction; ``geardyn.calibration.parameters.set_value`` changes one)
- :func:`simulated_features`: the features of a simulated record of a rig

What is compared, the line levels (:func:`geardyn.signals.line_features` ->
:class:`geardyn.signals.LineFeatures`, :func:`geardyn.signals.tsa_mesh_retention`), is generic
signal analysis and lives in :mod:`geardyn.signals.lines` (still importable from here).
"""

from geardyn.calibration.fit import CalibrationResult, calibrate, simulated_features
from geardyn.calibration.parameters import PARAMETER_NAMES, Parameter, Rig
from geardyn.signals.lines import (  # noqa: F401  (moved to geardyn.signals; kept importable)
    LineFeatures,
    line_features,
    tsa_mesh_retention,
)

__all__ = ["PARAMETER_NAMES", "CalibrationResult", "Parameter", "Rig", "calibrate",
           "simulated_features"]
