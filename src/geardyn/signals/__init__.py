"""Signal analysis as gear diagnostics does it: spectra, sidebands, TSA, condition indicators.

Plain numpy arrays in, frozen results out: no dependency on the other stages of geardyn, so
measured records go through exactly the same analysis as simulated ones.

- :func:`spectrum`, :func:`order_spectrum`, :func:`envelope_spectrum` -> :class:`Spectrum`
- :func:`sidebands` -> :class:`SidebandTable` (mesh harmonics, sidebands, SER)
- :func:`tsa` -> :class:`TSA` (average, regular, residual, difference); :func:`pulse_times`
- :func:`indicators` -> :class:`Indicators` (RMS ... SER), and the single indicators
- :func:`estimate_speed` -> :class:`SpeedEstimate` (shaft speed and synthetic tacho pulses from
  a mesh harmonic's phase), :func:`check_speed`, :func:`mesh_from_spectrum`
- :func:`analyze_signal` -> :class:`SignalAnalysis`: all of the above on one signal, as a
  diagnostician reads it (:func:`mesh_harmonics`: which harmonics a rate allows)
- :func:`line_features` -> :class:`LineFeatures` (mesh-harmonic and sideband levels in dB, as a
  calibration compares them), :func:`tsa_mesh_retention`
- :func:`add_noise`
"""

from geardyn.signals.analysis import SignalAnalysis, analyze_signal, mesh_harmonics
from geardyn.signals.indicators import (
    Indicators,
    crest_factor,
    energy_ratio,
    fm0,
    fm4,
    indicators,
    kurtosis,
    m6a,
    m8a,
    na4,
    normalized_moment,
    rms,
    tsa_sideband_energy_ratio,
)
from geardyn.signals.lines import LineFeatures, line_features, tsa_mesh_retention
from geardyn.signals.noise import add_noise
from geardyn.signals.sidebands import SidebandTable, sidebands
from geardyn.signals.spectrum import WINDOWS, Spectrum, envelope_spectrum, order_spectrum, spectrum
from geardyn.signals.speed import (
    SpeedCheck,
    SpeedEstimate,
    check_speed,
    estimate_speed,
    line_amplitude,
    mesh_from_spectrum,
)
from geardyn.signals.tsa import TSA, decompose, pulse_times, tsa

__all__ = [
    "TSA",
    "WINDOWS",
    "Indicators",
    "LineFeatures",
    "SidebandTable",
    "SignalAnalysis",
    "SpeedCheck",
    "SpeedEstimate",
    "Spectrum",
    "add_noise",
    "analyze_signal",
    "check_speed",
    "crest_factor",
    "decompose",
    "energy_ratio",
    "envelope_spectrum",
    "estimate_speed",
    "fm0",
    "fm4",
    "indicators",
    "kurtosis",
    "line_amplitude",
    "line_features",
    "m6a",
    "m8a",
    "mesh_from_spectrum",
    "mesh_harmonics",
    "na4",
    "normalized_moment",
    "order_spectrum",
    "pulse_times",
    "rms",
    "sidebands",
    "spectrum",
    "tsa",
    "tsa_mesh_retention",
    "tsa_sideband_energy_ratio",
]
