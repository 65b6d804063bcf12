"""The measurement chain: speed fluctuation, extra sources, sensor path and noise floor.

Pure functions on plain arrays and small frozen specs (``docs/measurement.md``):

- :class:`SpeedFluctuation` -> :func:`speed_profile` (speed ratio, pinion angle, tacho)
- :class:`ShaftLine`, :class:`ToneLine`, :class:`ImpulsiveNoise`, :class:`ColouredNoise`
- :class:`Sensor` (sensitivity, mounted resonance, anti-alias low-pass)
- :class:`MeasurementChain` -> :func:`apply_chain` -> :class:`MeasuredSignal`;
  :func:`simulate_measurement` runs the dynamics and the chain in one call.
"""

from geardyn.measurement.chain import (
    MeasuredSignal,
    MeasurementChain,
    SpeedProfile,
    apply_chain,
    chain_streams,
    speed_profile,
)
from geardyn.measurement.run import simulate_measurement
from geardyn.measurement.sensor import Sensor, sensor_response
from geardyn.measurement.sources import (
    ColouredNoise,
    ImpulsiveNoise,
    ShaftLine,
    ToneLine,
    coloured_noise,
    impulses,
    line_amplitude,
)
from geardyn.measurement.speed import (
    SpeedFluctuation,
    angle_from_speed,
    pulse_signal,
    speed_ratio,
)

__all__ = [
    "ColouredNoise", "ImpulsiveNoise", "MeasuredSignal", "MeasurementChain", "Sensor",
    "ShaftLine", "SpeedFluctuation", "SpeedProfile", "ToneLine", "angle_from_speed",
    "apply_chain", "chain_streams", "coloured_noise", "impulses", "line_amplitude",
    "pulse_signal", "sensor_response", "simulate_measurement", "speed_profile", "speed_ratio",
]
