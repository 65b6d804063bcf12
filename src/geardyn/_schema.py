"""Names and defaults shared by every stage that has to agree on them (no imports of stages).

Sensor: where a signal is measured when nobody says -- on the housing, as the seed measured
("radially on the gearbox housing"). The one default of ``Response.signal``, ``Scenario``'s
``Sensor``, configs (``[simulation] sensor_location``) and dataset specs.
"""

DEFAULT_SENSOR_LOCATION = "housing"
SENSOR_LOCATIONS = ("housing", "pinion", "gear")
SENSOR_UNITS = {"acceleration": "m/s^2", "velocity": "m/s", "displacement": "m"}
SENSOR_QUANTITIES = tuple(SENSOR_UNITS)
