"""Signal figures: what is drawn where (marks at revolutions, markers on sidebands, panels)."""

import numpy as np
import pytest
from matplotlib.figure import Figure

from geardyn import GearDesignError
from geardyn.plots import plot_indicators, plot_spectrum, plot_tsa, plot_waveform
from geardyn.signals import indicators, spectrum, tsa

FS, F_SHAFT, TEETH = 51200.0, 30.0, 23
T = np.arange(int(FS)) / FS
X = (1 + 0.3 * np.cos(2 * np.pi * F_SHAFT * T)) * np.cos(2 * np.pi * 690.0 * T)


def _vlines(ax):
    # axvline draws a 2-point Line2D with equal x values
    return [line.get_xdata()[0] for line in ax.get_lines()
            if len(line.get_xdata()) == 2 and line.get_xdata()[0] == line.get_xdata()[1]]


def test_waveform_marks_each_revolution():
    fig = plot_waveform(X, FS, F_SHAFT, revolutions=3)
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    # marks at 0, 1/30, 2/30, 3/30 s, drawn in ms
    np.testing.assert_allclose(_vlines(ax), 1e3 * np.arange(4) / F_SHAFT)
    assert ax.get_lines()[0].get_xdata()[-1] == pytest.approx(100.0, abs=1e3 / FS)


def test_waveform_marks_tacho_pulses():
    pulses = np.array([0.01, 0.045, 0.08, 0.115])
    ax = plot_waveform(X, FS, tacho=pulses, revolutions=2).axes[0]
    np.testing.assert_allclose(_vlines(ax), 1e3 * pulses[:3])


def test_spectrum_marks_harmonics_and_sidebands_and_zooms():
    fig = plot_spectrum(X, FS, mesh_frequency_hz=690.0, shaft_frequency_hz=F_SHAFT,
                        harmonics=(1,), orders=(1, 2), zoom=690.0, window="flattop")
    ax = fig.axes[0]
    # default zoom half-width (max order + 1) x f_shaft = 90 Hz
    assert ax.get_xlim() == pytest.approx((600.0, 780.0))
    assert _vlines(ax) == [690.0]
    markers = [line for line in ax.get_lines() if line.get_marker() == "v"][0]
    # at the largest bin within the search tolerance (2 bins = 2 Hz) of each sideband
    np.testing.assert_allclose(markers.get_xdata(), [630.0, 660.0, 720.0, 750.0], atol=2.0)
    # AM index 0.3: first sidebands 0.15, second 0 (closed form m/2)
    np.testing.assert_allclose(markers.get_ydata(), [0.0, 0.15, 0.15, 0.0], atol=1e-3)


def test_spectrum_in_db():
    spec = spectrum(X, FS, "flattop", db=True)
    ax = plot_spectrum(spec, mesh_frequency_hz=690.0).axes[0]
    top = ax.get_lines()[0].get_ydata().max()
    assert top == pytest.approx(0.0, abs=0.01)  # carrier amplitude 1 -> 0 dB re 1
    assert "dB re 1" in ax.get_ylabel()


def test_tsa_has_three_panels_with_tooth_marks():
    fig = plot_tsa(tsa(X, FS, F_SHAFT, teeth=TEETH))
    assert len(fig.axes) == 3
    assert len(_vlines(fig.axes[2])) == TEETH + 1
    assert fig.axes[2].get_xlim() == (0.0, 360.0)


def test_indicators_one_panel_per_indicator_one_bar_per_case():
    healthy = indicators(X, FS, F_SHAFT, teeth=TEETH)
    spiky = X.copy()
    spiky[:: int(FS / F_SHAFT)] += 5.0
    cases = {"healthy": healthy, "impulse": indicators(spiky, FS, F_SHAFT, teeth=TEETH)}
    fig = plot_indicators(cases, ["kurtosis", "fm4", "ser_h1"])
    assert len(fig.axes) == 3
    bars = fig.axes[0].patches
    assert len(bars) == 2
    assert bars[0].get_height() == pytest.approx(healthy.kurtosis)
    with pytest.raises(GearDesignError, match=r"names must be indicators present in every case"):
        plot_indicators(cases, ["nope"])
