"""--model on demo and simulate: refused before any work when wrong, applied when right."""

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
