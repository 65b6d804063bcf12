"""plot_tooth and the `geardyn geometry` command: the figure and the files carry the geometry."""

import math
import warnings

import numpy as np
import pytest

from geardyn import GearDesignWarning
from geardyn.cli import main
from geardyn.geometry import Gear


def test_plot_tooth_draws_both_flanks_in_mm():
    from geardyn.plots import plot_tooth

    gear = Gear(23, 2e-3, 20e-3)
    fig = plot_tooth(gear, points=100)
    ax = fig.axes[0]
    lines = {line.get_label(): line for line in ax.get_lines()}
    fillet, involute = lines["fillet (trochoid)"], lines["involute"]
    # the drawn fillet starts on the root circle and the involute ends on the tip circle [mm]
    assert math.hypot(*fillet.get_xydata()[0]) == pytest.approx(20.5, rel=1e-12)
    assert math.hypot(*involute.get_xydata()[-1]) == pytest.approx(25.0, rel=1e-12)
    # the form point (published 21.707 mm, REFERENCES section 2) is marked on both flanks
    form = lines["form point"].get_xydata()
    np.testing.assert_allclose(np.hypot(form[:, 0], form[:, 1]), 21.707, atol=5e-4)
    assert form[0, 0] == pytest.approx(-form[1, 0])
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_cli_pair_table_png_and_csv(tmp_path, capsys):
    png, csv = tmp_path / "pair.png", tmp_path / "profile.csv"
    assert main(["geometry", "--out", str(png), "--csv", str(csv), "--points", "120"]) == 0
    out = capsys.readouterr().out
    # the reference pair: contact ratio 1.7118 (textbook formula, test_pair.py), form radii
    # 21.707 / 82.184 mm (REFERENCES section 2), tight-mesh centre distance 107 mm
    assert "1.7118" in out and "21.7070" in out and "82.1840" in out and "107.0000" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pinion = np.genfromtxt(tmp_path / "profile_pinion.csv", delimiter=",", skip_header=1,
                           usecols=(0, 1, 2))
    gear = np.genfromtxt(tmp_path / "profile_gear.csv", delimiter=",", skip_header=1,
                         usecols=(0, 1, 2))
    assert pinion.shape == gear.shape == (120, 3)
    assert pinion[0, 2] == pytest.approx(20.5e-3) and gear[-1, 2] == pytest.approx(86e-3)


def test_cli_single_undercut_gear_warns_in_one_line(tmp_path, capsys):
    png, csv = tmp_path / "z12.png", tmp_path / "z12.csv"
    with warnings.catch_warnings():
        warnings.simplefilter("error", GearDesignWarning)  # the CLI reports, never raises it
        code = main(["geometry", "--gear", "--teeth", "12", "--out", str(png), "--csv", str(csv)])
    assert code == 0
    captured = capsys.readouterr()
    assert "geardyn: warning:" in captured.err and "undercut" in captured.err
    assert csv.exists() and png.exists()


def test_cli_bad_input_exits_2_with_the_parameter_named(tmp_path, capsys):
    code = main(["geometry", "--teeth", "3", "--out", str(tmp_path / "x.png")])
    assert code == 2
    assert "teeth must be an integer in [5, 10000]; got 3" in capsys.readouterr().err
    code = main(["geometry", "--teeth", "23", "--center-distance-mm", "106",
                 "--out", str(tmp_path / "x.png")])
    assert code == 2
    assert "center_distance must be in [0.107, 0.214] m; got 0.106" in capsys.readouterr().err
