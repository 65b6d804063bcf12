"""`geardyn tvms` and plot_mesh_stiffness: what they write is the TVMS that was computed."""

import numpy as np
import pandas as pd
import pytest

from geardyn.cli import main
from geardyn.stiffness.tvms import mesh_stiffness

pytestmark = pytest.mark.filterwarnings("ignore:fillet-foundation fit")


def test_cli_writes_csv_and_png_of_the_reference_pair(tmp_path, reference_pair):
    code = main(["tvms", "--out", str(tmp_path), "-n", "40", "--quiet"])
    assert code == 0
    table = pd.read_csv(tmp_path / "tvms.csv", index_col="angle")
    expected = mesh_stiffness(reference_pair, points_per_mesh=40)  # same bores as the CLI's rig
    assert len(table) == 23 * 40
    np.testing.assert_allclose(table["total"].to_numpy(), expected.total, rtol=1e-12)
    assert (tmp_path / "tvms.png").stat().st_size > 10_000


def test_cli_fault_option_softens_the_cracked_tooth(tmp_path):
    code = main(["tvms", "--out", str(tmp_path), "-n", "40", "--quiet", "--no-plot",
                 "--fault", "crack:pinion:0:depth=1e-3"])
    assert code == 0
    table = pd.read_csv(tmp_path / "tvms.csv")
    hit = (table["pinion_tooth_0"] == 0) | (table["pinion_tooth_1"] == 0)
    healthy = table.loc[~hit, "total"]
    # the cracked tooth's meshes lie below the healthy range, the others are untouched
    assert table.loc[hit, "total"].min() < 0.99 * healthy.min()
    assert not (tmp_path / "tvms.png").exists()


def test_cli_bad_option_exits_2_with_one_line(tmp_path, capsys):
    assert main(["tvms", "--out", str(tmp_path), "--root", "simplifed", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "root must be one of 'trochoid', 'simplified'; got 'simplifed'" in err


def test_plot_marks_faulted_teeth_and_zones(reference_pair):
    import matplotlib.pyplot as plt

    from geardyn.faults import MissingTooth
    from geardyn.plots.stiffness import plot_mesh_stiffness

    healthy = mesh_stiffness(reference_pair, points_per_mesh=50)
    faulty = mesh_stiffness(reference_pair, points_per_mesh=50, faults=(MissingTooth("pinion", 4),))
    fig = plot_mesh_stiffness(faulty, healthy, angle_unit="mesh")
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.texts]
    assert labels == ["pinion tooth 4: MissingTooth"]
    # the tooth-4 bar spans its contact period: eps mesh periods from entry at 4 periods
    bar = [line for line in ax.lines if line.get_linewidth() == 3][0]
    start, end = bar.get_xdata()
    assert start == pytest.approx(4.0, abs=1 / 50)
    assert end - start == pytest.approx(reference_pair.contact_ratio, abs=2 / 50)
    plt.close(fig)


def test_plot_tooth_compliance_draws_the_computed_terms():
    import matplotlib.pyplot as plt

    from geardyn.geometry.spec import Gear
    from geardyn.plots.stiffness import plot_tooth_compliance
    from geardyn.stiffness.potential_energy import tooth_compliance

    gear = Gear(84, 2e-3, 20e-3, bore_radius=20e-3)
    fig = plot_tooth_compliance(gear, points=30)
    lines = {line.get_label(): line for line in fig.axes[0].lines}
    assert len(lines) == 10  # five terms x two root models
    tip = float(tooth_compliance(gear, gear.tip_radius, root="simplified").total)
    assert lines["total (simplified)"].get_ydata()[-1] == pytest.approx(tip * 1e9, rel=1e-12)
    plt.close(fig)


def test_cli_revolutions_from_config_and_option(tmp_path):
    # A config's [stiffness] revolutions is used, and the --revolutions option overrides it:
    # the CSV has revolutions x z_p x points_per_mesh rows.
    config = tmp_path / "rig.toml"
    config.write_text("[stiffness]\nrevolutions = 2\npoints_per_mesh = 10\n")
    assert main(["tvms", "-c", str(config), "--out", str(tmp_path), "--no-plot", "--quiet"]) == 0
    assert len(pd.read_csv(tmp_path / "tvms.csv")) == 2 * 23 * 10
    assert main(["tvms", "-c", str(config), "-r", "3", "--out", str(tmp_path), "--no-plot",
                 "--quiet"]) == 0
    assert len(pd.read_csv(tmp_path / "tvms.csv")) == 3 * 23 * 10


def test_cli_model_option_is_validated_and_recorded(tmp_path, capsys, reference_pair):
    # --model pe gives the default (PE) record; a wrong model exits 2 naming the choices
    assert main(["tvms", "--out", str(tmp_path), "-n", "20", "--quiet", "--no-plot",
                 "--model", "pe"]) == 0
    table = pd.read_csv(tmp_path / "tvms.csv", index_col="angle")
    expected = mesh_stiffness(reference_pair, points_per_mesh=20)
    np.testing.assert_allclose(table["total"].to_numpy(), expected.total, rtol=1e-12)
    assert main(["tvms", "--out", str(tmp_path), "--model", "fem", "--quiet"]) == 2
    assert "model must be one of 'pe', 'fe'; got 'fem'" in capsys.readouterr().err
