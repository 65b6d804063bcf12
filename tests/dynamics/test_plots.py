"""plot_response draws its three panels from a Response and returns the Figure."""

from __future__ import annotations

import dataclasses

import matplotlib
import numpy as np

from geardyn.dynamics.simulate import simulate
from geardyn.plots.dynamics import plot_response


def test_plot_response_panels(system, tables):
    free = dataclasses.replace(system, backlash=0.0)
    tvms = tables.rectangular_wave(system.pair, missing_pinion_tooth=0, points_per_mesh=16)
    r = simulate(free, 1.2 / free.mesh_frequency_hz, stiffness=tvms, settle=0.0)
    fig = plot_response(r, max_frequency_hz=10e3)
    assert isinstance(fig, matplotlib.figure.Figure)
    ax_a, ax_f, ax_s, ax_te = fig.axes
    # the first panel is the sensor signal itself, the spectrum stops where asked
    assert np.array_equal(ax_a.lines[0].get_ydata(), r.signal())
    assert ax_s.get_xlim() == (0.0, 10.0)
    assert "contact lost" in [t.get_text() for t in ax_f.get_legend().get_texts()]
    matplotlib.pyplot.close(fig)
