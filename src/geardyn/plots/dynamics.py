"""Figures of the 6-DOF response: sensor signal, mesh force and transmission error, spectrum."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from geardyn._schema import DEFAULT_SENSOR_LOCATION
from geardyn._validate import require_instance
from geardyn.dynamics.response import Response

if TYPE_CHECKING:  # matplotlib is imported when a figure is drawn
    from matplotlib.figure import Figure

__all__ = ["plot_response"]


def plot_response(response: Response, direction_deg: float | None = None,
                  location: str = DEFAULT_SENSOR_LOCATION,
                  max_frequency_hz: float | None = None,
                  figsize: tuple[float, float] = (9.0, 8.0)) -> Figure:
    """Three panels: the sensor acceleration, the mesh force with the dynamic transmission error,
    and the amplitude spectrum of the acceleration with the mesh harmonics marked.

    Parameters
    ----------
    response : Response
        From ``geardyn.simulate``.
    direction_deg, location
        Sensor direction and bearing, as in ``Response.signal``.
    max_frequency_hz : float, optional
        Upper limit of the spectrum [Hz]; default fs / 2.
    figsize : tuple
        Figure size [in].

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.plots import plot_response
    >>> response = geardyn.simulate(geardyn.reference_system(), duration=0.05)
    >>> fig = plot_response(response)
    >>> len(fig.axes)   # acceleration, mesh force with its transmission-error twin axis, spectrum
    4
    """
    require_instance("response", response, Response, "a geardyn.Response (from geardyn.simulate)")
    import matplotlib.pyplot as plt

    signal = response.signal(direction_deg, location=location)
    time_ms = response.time * 1e3
    fig, (ax_a, ax_f, ax_s) = plt.subplots(3, 1, figsize=figsize, constrained_layout=True)

    ax_a.plot(time_ms, signal, lw=0.6, color="C0")
    ax_a.set_xlabel("time [ms]")
    ax_a.set_ylabel("acceleration [m/s$^2$]")
    direction = 90.0 if direction_deg is None else direction_deg
    rms, peak = np.sqrt(np.mean(signal**2)), np.abs(signal).max()
    ax_a.set_title(f"{location} bearing, {direction:g} deg from x (line of action = 90 deg); "
                   f"RMS {rms:.4g}, peak {peak:.4g} m/s$^2$")

    ax_f.plot(time_ms, response.mesh_force, lw=0.6, color="C1")
    ax_f.set_xlabel("time [ms]")
    ax_f.set_ylabel("mesh force [N]", color="C1")
    if response.contact_loss.any():
        top = response.mesh_force.max()
        ax_f.fill_between(time_ms, 0, top, where=response.contact_loss, color="0.85",
                          step="mid", label="contact lost", zorder=0)
        ax_f.legend(loc="upper right")
    ax_te = ax_f.twinx()
    ax_te.plot(time_ms, response.transmission_error * 1e6, lw=0.6, color="C2")
    ax_te.set_ylabel("dynamic TE [$\\mu$m]", color="C2")

    n = signal.size
    window = np.hanning(n)
    amplitude = 2.0 * np.abs(np.fft.rfft((signal - signal.mean()) * window)) / window.sum()
    freq = np.fft.rfftfreq(n, 1.0 / response.fs)
    ax_s.semilogy(freq / 1e3, np.maximum(amplitude, 1e-300), lw=0.6, color="C0")
    f_mesh = response.system.mesh_frequency_hz
    f_top = response.fs / 2 if max_frequency_hz is None else max_frequency_hz
    for k in range(1, int(f_top // f_mesh) + 1):
        ax_s.axvline(k * f_mesh / 1e3, color="0.7", lw=0.5, zorder=0)
    ax_s.set_xlim(0, f_top / 1e3)
    positive = amplitude[freq > 0]
    ax_s.set_ylim(max(positive.max() * 1e-6, positive.min()), positive.max() * 2)
    ax_s.set_xlabel(f"frequency [kHz] (grey: mesh harmonics of f_m = {f_mesh:g} Hz)")
    ax_s.set_ylabel("amplitude [m/s$^2$]")
    return fig
