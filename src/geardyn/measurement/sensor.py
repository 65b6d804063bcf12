r"""The sensor and its path: sensitivity, the mounted resonance, the DAQ's anti-alias filter.

Both filters are analytic frequency responses applied on the record's DFT (the record treated
as periodic, as the housing path does), so a line at f is scaled by exactly |H(f)|:

- mounted resonance (a base-excited accelerometer, Harris' Shock and Vibration Handbook
  ch. 12): H(f) = 1 / (1 - r^2 + i r / Q), r = f / f_r (gain Q at f_r, 1 far below);
- anti-alias: an analog Butterworth low-pass of order N at f_c: |H(f)|^2 = 1 / (1 + (f/f_c)^(2N))
  (its phase too, from ``scipy.signal.butter(..., analog=True)``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geardyn._validate import require_in_range, require_int

__all__ = ["SensorPath", "sensor_response"]


@dataclass(frozen=True)
class SensorPath:
    """Sensitivity, mounted resonance and anti-alias filter of the measurement path.

    Parameters
    ----------
    sensitivity : float
        Output per unit of the measured quantity (e.g. 0.0102 V per m/s^2 = 100 mV/g) [-],
        in (0, 1e6]. Default 1: the signal stays in its physical unit.
    resonance_hz : float, optional
        Mounted resonance f_r [Hz]; None (default): none.
    quality_factor : float
        Q of that resonance [-], in [0.5, 1000]; default 30.
    lowpass_hz : float, optional
        Anti-alias corner f_c [Hz] (-3 dB); None (default): none.
    lowpass_order : int
        Butterworth order N, in [1, 16]; default 8 (48 dB per octave).

    Examples
    --------
    >>> from geardyn.measurement import SensorPath
    >>> path = SensorPath(sensitivity=0.0102, resonance_hz=8000.0, quality_factor=20.0)
    >>> round(abs(complex(path.response(8000.0))), 6)    # gain Q at the resonance
    20.0
    """

    sensitivity: float = 1.0
    resonance_hz: float | None = None
    quality_factor: float = 30.0
    lowpass_hz: float | None = None
    lowpass_order: int = 8

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "sensitivity", require_in_range("sensor.sensitivity", self.sensitivity,
                                                   0.0, 1e6, low_open=True))
        if self.resonance_hz is not None:
            set_(self, "resonance_hz", require_in_range("sensor.resonance_hz", self.resonance_hz,
                                                        0.0, 1e7, low_open=True))
        set_(self, "quality_factor", require_in_range("sensor.quality_factor",
                                                      self.quality_factor, 0.5, 1000.0))
        if self.lowpass_hz is not None:
            set_(self, "lowpass_hz", require_in_range("sensor.lowpass_hz", self.lowpass_hz,
                                                      0.0, 1e7, low_open=True))
        set_(self, "lowpass_order", require_int("sensor.lowpass_order", self.lowpass_order,
                                                1, 16))

    def response(self, frequency_hz) -> np.ndarray:
        """Complex frequency response H(f) of resonance and low-pass (sensitivity excluded).

        Parameters
        ----------
        frequency_hz : float or array_like
            [Hz].

        Returns
        -------
        ndarray of complex
            H(f), shaped like ``frequency_hz``.
        """
        f = np.asarray(frequency_hz, dtype=float)
        h = np.ones(f.shape, dtype=complex)
        if self.resonance_hz is not None:
            r = f / self.resonance_hz
            h = h / (1.0 - r * r + 1j * r / self.quality_factor)
        if self.lowpass_hz is not None:
            from scipy.signal import butter, freqs

            b, a = butter(self.lowpass_order, 2.0 * np.pi * self.lowpass_hz, analog=True)
            h = h * freqs(b, a, worN=2.0 * np.pi * f.ravel())[1].reshape(f.shape)
        return h


def sensor_response(sensor: SensorPath, signal: np.ndarray, fs: float) -> np.ndarray:
    """The signal through the sensor path: H(f) on its DFT, times the sensitivity."""
    x = np.asarray(signal, dtype=float)
    if sensor.resonance_hz is None and sensor.lowpass_hz is None:
        return sensor.sensitivity * x
    freq = np.fft.rfftfreq(x.size, 1.0 / fs)
    h = sensor.response(freq)
    if x.size % 2 == 0:
        h[-1] = h[-1].real  # the Nyquist bin of a real record is real
    return sensor.sensitivity * np.fft.irfft(np.fft.rfft(x) * h, x.size)
