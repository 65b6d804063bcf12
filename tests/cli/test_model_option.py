"""--model on demo and simulate: refused before any work when wrong, applied when right."""

import numpy as np
import pytest

from geardyn.cli import main


def test_demo_refuses_an_unknown_model(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path / "d"), "--model", "fem", "--quiet"]) == 2
    assert "model must be one of 'pe', 'fe', 'both'; got 'fem'" in capsys.readouterr().err
    assert not (tmp_path / "d").exists()


def test_simulate_model_override_reaches_the_config(tmp_path, capsys):
    # a wrong value is refused by the config schema with its choices (exit 2, one line)
    config = tmp_path / "rig.toml"
    config.write_text("[simulation]\nduration = 0.3\n", encoding="utf-8")
    assert main(["simulate", str(config), "--out", str(tmp_path), "--model", "fem",
                 "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "model" in err and "'fem'" in err and "'fe'" in err


# A 23/30 pair (gear bore 15 mm): its FE tables take seconds to build and are shared, through
# the test session's disk cache, with tests/datasets/test_fe_dataset.py.
SMALL_PAIR_FE = """
[gears.gear]
teeth = 30
bore_radius = 15e-3

[[faults]]
type = "crack"
depth = 1.0e-3

[stiffness]
model = "fe"
points_per_mesh = 50

[simulation]
duration = 0.15
"""


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")
def test_tvms_and_simulate_with_model_fe_use_the_fe_record(tmp_path, capsys):
    # what the commands write must be the FE model's record: geardyn.mesh_stiffness(...,
    # model="fe") of the config's pair, computed here independently of the CLI; the PE record
    # of the same pair differs (measured: mean -3.9 %, pointwise -11.8 % to +12.4 %), so
    # the comparison can fail
    import pandas as pd

    from geardyn import mesh_stiffness
    from geardyn.config import parse_simulation_config, read_toml
    from geardyn.io import read_signal

    config = tmp_path / "small_fe.toml"
    config.write_text(SMALL_PAIR_FE, encoding="utf-8")
    parsed = parse_simulation_config(read_toml(config), source=str(config))
    system, faults, _, stiffness = parsed.build()
    fe = mesh_stiffness(system.pair, faults=faults, **stiffness)
    pe = mesh_stiffness(system.pair, faults=faults, points_per_mesh=50)
    assert fe.model == "fe" and np.max(np.abs(fe.total / pe.total - 1)) > 0.05
    assert main(["tvms", "--config", str(config), "--out", str(tmp_path), "--no-plot",
                 "--quiet"]) == 0
    table = pd.read_csv(tmp_path / "tvms.csv")
    np.testing.assert_allclose(table["total"].to_numpy(), fe.total, rtol=1e-12)
    # simulate: the signal of the FE scenario (same config through geardyn.Scenario)
    assert main(["simulate", str(config), "--out", str(tmp_path), "--no-plots",
                 "--quiet"]) == 0
    signal = read_signal(tmp_path / "small_fe.nc").values
    expected = parsed.scenario().run().signal
    np.testing.assert_allclose(signal, expected, rtol=0, atol=1e-9 * np.abs(expected).max())
    assert capsys.readouterr().out == ""


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")
def test_simulate_figure_compares_an_fe_fault_with_the_fe_healthy_pair(tmp_path):
    # the grey healthy curve of `geardyn simulate`'s stiffness figure is the case's own model:
    # the FE record of the pair without the crack, computed here by mesh_stiffness directly;
    # the PE record it was before differs from it pointwise by up to 12 % (see above)
    from geardyn import mesh_stiffness
    from geardyn.case import run_case
    from geardyn.cli.simulate import healthy_stiffness
    from geardyn.config import parse_simulation_config

    config = parse_simulation_config(__import__("tomllib").loads(SMALL_PAIR_FE), source="t")
    case = run_case("crack", config)
    healthy = healthy_stiffness(case)
    expected = mesh_stiffness(case.system.pair, model="fe", points_per_mesh=50)
    assert healthy.model == "fe" and healthy.faults == ()
    np.testing.assert_allclose(healthy.total, expected.total, rtol=1e-12)
    # beyond the cracked tooth's pairs and their neighbours (whose FE compliance the crack
    # changes through the rim: measured 1.2e-3 two mesh periods on, 1.4e-4 three) the crack
    # case and its healthy curve are the same FE solves
    z = case.system.pair.pinion.teeth
    far = slice(4 * 50, (z - 3) * 50)
    np.testing.assert_allclose(case.stiffness.total[far], healthy.total[far], rtol=1e-12)
    assert healthy_stiffness(run_case("healthy", parse_simulation_config(
        {"simulation": {"duration": 0.15}}, source="t"))) is None
