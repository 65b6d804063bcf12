"""The measurement chain: speed fluctuation, extra sources, sensor path and noise floor.

Pure functions on plain arrays and small frozen specs (``docs/measurement.md``):

- :class:`SpeedFluctuation` (the profile: ``geardyn.measurement.chain.speed_profile``)
- :class:`ShaftLine`, :class:`ToneLine`, :class:`ImpulsiveNoise`, :class:`ColouredNoise`
  (the draws: ``geardyn.measurement.sources``)
- :class:`SensorPath` (sensitivity, mounted resonance, anti-alias low-pass)
- :class:`MeasurementChain` -> :func:`apply_chain` -> :class:`MeasuredSignal`;
  :func:`simulate_measurement` runs the dynamics and the chain in one call.
"""

from geardyn.measurement.chain import MeasuredSignal, MeasurementChain, apply_chain
from geardyn.measurement.run import simulate_measurement
from geardyn.measurement.sensor import SensorPath
from geardyn.measurement.sources import ColouredNoise, ImpulsiveNoise, ShaftLine, ToneLine
from geardyn.measurement.speed import SpeedFluctuation

__all__ = [
    "ColouredNoise", "ImpulsiveNoise", "MeasuredSignal", "MeasurementChain", "SensorPath",
    "ShaftLine", "SpeedFluctuation", "ToneLine", "apply_chain", "simulate_measurement",
]
