"""Model updating against a measured healthy signal (``docs/measurement.md``).

- :func:`calibrate` -> :class:`CalibrationResult` (fitted values, residuals per feature,
  identifiability statement, the fitted rig)
- :class:`Parameter` (what to fit, with bounds), :class:`Rig` (system + sensor direction)
- :func:`line_features`, :func:`estimate_mesh_frequency`, :func:`tsa_mesh_retention`
"""

from geardyn.calibration.features import (
    LineFeatures,
    estimate_mesh_frequency,
    line_amplitudes,
    line_features,
    tsa_mesh_retention,
)
from geardyn.calibration.fit import CalibrationResult, calibrate, simulated_features
from geardyn.calibration.parameters import PARAMETER_NAMES, Parameter, Rig, get_value, set_value

__all__ = ["PARAMETER_NAMES", "CalibrationResult", "LineFeatures", "Parameter", "Rig",
           "calibrate", "estimate_mesh_frequency", "get_value", "line_amplitudes",
           "line_features", "set_value", "simulated_features", "tsa_mesh_retention"]
