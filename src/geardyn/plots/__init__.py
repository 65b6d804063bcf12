"""Matplotlib figures for every result type; each function returns the Figure it drew.

One module per stage (``plots/geometry.py``, ``plots/stiffness.py``, ``plots/dynamics.py``,
``plots/signals.py``, ``plots/calibration.py``) and ``plots/cases.py`` for analysed cases
side by side (the ``figure_*`` functions); the names are re-exported here lazily so that
importing geardyn does not import matplotlib.
"""

from __future__ import annotations

from importlib import import_module

_EXPORTS = {
    "plot_tooth": "geardyn.plots.geometry",
    "plot_mesh_stiffness": "geardyn.plots.stiffness",
    "plot_tooth_compliance": "geardyn.plots.stiffness",
    "plot_stiffness_models": "geardyn.plots.stiffness",
    "plot_response": "geardyn.plots.dynamics",
    "plot_waveform": "geardyn.plots.signals",
    "plot_spectrum": "geardyn.plots.signals",
    "plot_tsa": "geardyn.plots.signals",
    "plot_speed": "geardyn.plots.signals",
    "plot_indicators": "geardyn.plots.signals",
    # analysed cases side by side (the seed study's report, geardyn simulate and analyze)
    **{name: "geardyn.plots.cases" for name in (
        "figure_indicators", "figure_sideband_energy", "figure_spectra",
        "figure_stiffness_models", "figure_tsa", "figure_tvms", "figure_waveforms",
        "figure_zoom")},
}

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    try:
        module = import_module(_EXPORTS[name])
    except KeyError:
        raise AttributeError(f"module 'geardyn.plots' has no attribute {name!r}") from None
    return getattr(module, name)
