"""Model updating against a measured healthy signal (``docs/measurement.md``).

- :func:`calibrate` -> :class:`CalibrationResult` (fitted values, residuals per feature,
  identifiability statement, the fitted rig)
- :class:`Parameter` (what to fit, with bounds; names in ``PARAMETER_NAMES``), :class:`Rig`
  (system + sensor direction; ``geardyn.calibration.parameters.set_value`` changes one)
- :func:`line_features` -> :class:`LineFeatures`, :func:`simulated_features`,
  :func:`tsa_mesh_retention` (``geardyn.calibration.features`` also holds the line estimators
  and ``estimate_mesh_frequency``)
"""

from geardyn.calibration.features import LineFeatures, line_features, tsa_mesh_retention
from geardyn.calibration.fit import CalibrationResult, calibrate, simulated_features
from geardyn.calibration.parameters import PARAMETER_NAMES, Parameter, Rig

__all__ = ["PARAMETER_NAMES", "CalibrationResult", "LineFeatures", "Parameter", "Rig",
           "calibrate", "line_features", "simulated_features", "tsa_mesh_retention"]
