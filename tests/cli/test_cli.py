"""The command line as a user runs it: demo, simulate from each example, analyze, bad input.

Exit codes: 0 success, 2 bad input with one line on stderr (no traceback), as docs/cli.md says.
"""

import re
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from geardyn.cli import main
from geardyn.config import parse_simulation_text
from geardyn.io import read_signal

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
GEARDYN = Path(sys.executable).parent / "geardyn"  # the entry point of this venv


def _error_line(capsys):
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("geardyn: error: ")
    assert "Traceback" not in err
    return lines[0]


def test_version(capsys):
    from importlib.metadata import version

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"geardyn {version('geardyn')}"


@pytest.mark.parametrize("command", ["demo", "simulate", "analyze"])
def test_help_has_examples(command, capsys):
    assert main([command, "--help"]) == 0
    out = capsys.readouterr().out
    assert "Examples:" in out and f"geardyn {command}" in out
    assert "--quiet" in out


def test_unknown_command_and_option_are_usage_errors(capsys):
    assert main(["simulat"]) == 2
    assert "No such command 'simulat'" in _error_line(capsys)
    assert main(["demo", "--durration", "1"]) == 2
    assert "--durration" in _error_line(capsys)


@pytest.fixture(scope="module")
def demo_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    assert main(["demo", "--out", str(out), "--duration", "0.3", "--quiet"]) == 0
    return out


def test_demo_writes_the_report_and_everything_in_it(demo_dir):
    for name in (
        "tvms.png",
        "waveforms.png",
        "spectra.png",
        "zoom_2fm.png",
        "tsa_residual.png",
        "indicators.png",
        "indicators.csv",
        "indicators.md",
        "claims.md",
        "tvms.csv",
        "sidebands.csv",
        "report.html",
    ):
        assert (demo_dir / name).stat().st_size > 100, name
    html = (demo_dir / "report.html").read_text()
    assert html.count("data:image/png;base64,") == 7  # self-contained: figures embedded
    assert "src='http" not in html and 'src="http' not in html
    assert html.count("<tr class=") == 9  # the claims table
    assert "holds" in html and "690" in html


def test_demo_tables(demo_dir):
    import pandas as pd

    frame = pd.read_csv(demo_dir / "indicators.csv", index_col="case")
    assert list(frame.index) == ["healthy", "crack", "pit", "missing"]
    assert frame.loc["healthy", "sideband_energy_db_re_healthy"] == 0.0
    assert frame.loc["missing", "tvms_min"] == 0.0
    tvms = pd.read_csv(demo_dir / "tvms.csv", index_col=0)
    assert list(tvms.columns) == [f"{c}_N_per_m" for c in ("healthy", "crack", "pit", "missing")]
    assert tvms.index[0] == 0.0 and tvms.index[-1] < 360.0  # one revolution, endpoint excluded
    side = pd.read_csv(demo_dir / "sidebands.csv")
    assert len(side) == 4 * 5 * 13 and set(side["case"]) == {"healthy", "crack", "pit", "missing"}
    md = (demo_dir / "claims.md").read_text().splitlines()
    assert len(md) == 2 + 9 and md[0] == "| case | claim | measured | verdict |"
    for row in md:  # 4 cells each: a "|" inside a cell (e.g. "|a|") must be escaped
        assert len(re.findall(r"(?<!\\)\|", row)) == 5, row


def test_demo_signals_carry_their_metadata(demo_dir):
    for case in ("healthy", "crack", "pit", "missing"):
        rec = read_signal(demo_dir / "signals" / f"{case}.nc")
        assert rec.fs == 51200.0 and rec.values.size == round(0.3 * 51200)
        assert rec.attrs["case"] == case and rec.units == "m/s^2"
        assert rec.attrs["shaft_frequency_hz"] == 30.0 and rec.attrs["pinion_teeth"] == 23
        cfg = parse_simulation_text(rec.attrs["config_toml"])  # the parameters, re-usable
        assert cfg.simulation.duration == 0.3
        assert {"mesh_force", "transmission_error", "contact_loss"} <= set(rec.companions)


@pytest.mark.parametrize("name", ["healthy", "crack", "pit", "missing"])
def test_simulate_each_example(name, tmp_path, capsys):
    args = [
        "simulate",
        str(EXAMPLES / f"{name}.toml"),
        "--out",
        str(tmp_path),
        "--duration",
        "0.2",
        "--quiet",
    ]
    if name != "crack":
        args.append("--no-plots")  # figures once are enough for the test time
    assert main(args) == 0
    assert capsys.readouterr().out == ""  # --quiet
    rec = read_signal(tmp_path / f"{name}.nc")
    assert rec.values.size == round(0.2 * 51200) and rec.attrs["case"] == name
    stated = tomllib.loads((EXAMPLES / f"{name}.toml").read_text())
    saved = tomllib.loads(rec.attrs["config_toml"])
    assert saved.get("faults", []) == [
        {"gear": "pinion", "tooth": 0, **f} | {"type": f["type"]} for f in stated.get("faults", [])
    ]
    assert saved["simulation"]["duration"] == 0.2  # the override
    if name == "crack":
        for suffix in (
            "tvms.png",
            "waveform.png",
            "spectrum.png",
            "zoom_2fm.png",
            "tsa.png",
            "report.html",
        ):
            assert (tmp_path / f"crack_{suffix}").exists(), suffix


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("sim")
    assert (
        main(
            [
                "simulate",
                str(EXAMPLES / "crack.toml"),
                "--out",
                str(out),
                "--duration",
                "0.3",
                "--csv",
                "--no-plots",
                "--quiet",
            ]
        )
        == 0
    )
    return out


def test_analyze_saved_file_and_its_csv_agree(written, tmp_path, capsys):
    import pandas as pd

    assert main(["analyze", str(written / "crack.nc"), "--out", str(tmp_path / "a")]) == 0
    out = capsys.readouterr().out
    assert "na4" in out and "690" in out
    assert "acceleration [m/s^2]" in out  # units survive rich markup
    # the CSV has no metadata: the teeth must be given (the speed could be estimated)
    assert main(["analyze", str(written / "crack.csv"), "--quiet"]) == 2
    assert "--teeth is required" in _error_line(capsys)
    assert (
        main(
            [
                "analyze",
                str(written / "crack.csv"),
                "--shaft-hz",
                "30",
                "--teeth",
                "23",
                "--out",
                str(tmp_path / "b"),
                "--quiet",
            ]
        )
        == 0
    )
    a = pd.read_csv(tmp_path / "a" / "crack_indicators.csv", index_col=0)["value"]
    b = pd.read_csv(tmp_path / "b" / "crack_indicators.csv", index_col=0)["value"]
    # same signal, CSV keeps 10 significant digits; time_start read from its time column
    np.testing.assert_allclose(b.to_numpy(), a.to_numpy(), rtol=1e-5)
    side = pd.read_csv(tmp_path / "a" / "crack_sidebands.csv")
    assert len(side) == 5 * 13  # 5 harmonics x (harmonic + 12 sidebands)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("[system]\npinon_mass = 0.2\n", "unknown key 'system.pinon_mass'"),
        ("[system]\npinion_mass = 'x'\n", "system.pinion_mass must be a finite number"),
        ("[simulation]\nfs = -1\n", "simulation.fs must be in (0, 1e+08]; got -1.0"),
        (
            "[[faults]]\ntype = 'broken'\n",
            "faults[0].type must be one of 'crack', 'pit', 'missing'",
        ),
        ("[gears.pinion]\nbore_radius = 0.03\n", "[gears.pinion]"),
    ],
)
def test_bad_config_exits_2_with_one_line(text, expected, tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    assert main(["simulate", str(path), "--out", str(tmp_path)]) == 2
    line = _error_line(capsys)
    assert "bad.toml" in line and expected in line


def test_missing_config_file_exits_2(tmp_path, capsys):
    assert main(["simulate", str(tmp_path / "none.toml")]) == 2
    assert "cannot be read" in _error_line(capsys)


def test_real_entry_point_in_a_subprocess(tmp_path, written):
    assert GEARDYN.exists(), GEARDYN
    bad = tmp_path / "bad.toml"
    bad.write_text("[simulation]\nduraton = 1\n")
    run = subprocess.run(
        [str(GEARDYN), "simulate", str(bad)], capture_output=True, text=True, timeout=120
    )
    assert run.returncode == 2
    assert run.stderr.strip().splitlines() == [
        "geardyn: error: bad.toml: unknown key 'simulation.duraton'; allowed keys in "
        "[simulation]: duration, fs, seed, sensor_direction_deg, sensor_location, "
        "sensor_quantity, settle, snr_db (did you mean 'duration'?)"
    ]
    run = subprocess.run(
        [str(GEARDYN), "analyze", str(written / "crack.nc"), "--quiet"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0 and run.stdout == "" and run.stderr == ""


def test_global_quiet_and_failure_exit_code(monkeypatch, tmp_path, capsys, written):
    assert main(["--quiet", "analyze", str(written / "crack.nc")]) == 0
    assert capsys.readouterr().out == ""
    assert main(["analyze", str(written / "crack.nc")]) == 0  # quiet does not stick
    assert "na4" in capsys.readouterr().out

    import geardyn.study

    def boom(*args, **kwargs):
        raise RuntimeError("integrator exploded")

    monkeypatch.setattr(geardyn.study, "run_study", boom)
    assert main(["demo", "--out", str(tmp_path), "--quiet"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "geardyn: failed: RuntimeError: integrator exploded (set GEARDYN_DEBUG=1 for the traceback)"
    ]


def test_demo_duration_below_what_the_analysis_resolves_is_a_usage_error(capsys):
    assert main(["demo", "--duration", "0.1"]) == 2
    assert "--duration" in _error_line(capsys)


def test_analyze_measured_csv_with_a_tacho(tmp_path, capsys):
    """A 'measured' record: speed wobbling +-3 % around 30 Hz, a key-phasor column."""
    fs = 51200.0
    t = np.arange(int(0.8 * fs)) / fs
    w = 2 * np.pi * 1.5
    revs = 30.0 * (t - 0.03 * (np.cos(w * t) - 1) / w)
    accel = np.cos(2 * np.pi * 23 * revs) + 0.01 * np.random.default_rng(1).standard_normal(t.size)
    tacho = ((revs % 1.0) < 0.1).astype(float)
    path = tmp_path / "rig.csv"
    np.savetxt(path, np.column_stack([t, accel, tacho]), delimiter=",",
               header="time,accel,keyphasor", comments="", fmt="%.12g")
    assert main(["analyze", str(path), "--teeth", "23", "--tacho", "keyphasr"]) == 2
    assert "did you mean 'keyphasor'" in _error_line(capsys)
    assert main(["analyze", str(path), "--teeth", "23", "--tacho", "keyphasor",
                 "--out", str(tmp_path / "a")]) == 0
    out = capsys.readouterr().out
    assert "rig: accel" in out
    import pandas as pd

    row = pd.read_csv(tmp_path / "a" / "rig_indicators.csv", index_col=0)["value"]
    # a pure mesh tone followed in angle: its TSA is that tone, crest factor sqrt(2)
    assert row["crest_factor"] == pytest.approx(np.sqrt(2), rel=0.02)


def test_sensor_keys_set_the_saved_quantity_and_unit(tmp_path, capsys):
    path = tmp_path / "disp.toml"
    path.write_text("[simulation]\nduration = 0.2\nsensor_quantity = 'displacement'\n"
                    "sensor_location = 'gear'\n")
    assert main(["simulate", str(path), "--out", str(tmp_path), "--no-plots", "--quiet"]) == 0
    rec = read_signal(tmp_path / "disp.nc")
    assert rec.name == "displacement" and rec.units == "m"
    assert "gear bearing" in rec.attrs["sensor"]
    # the mean mesh force T_p / R_bp = 20 N m / 21.613 mm = 925 N loads the gear bearing
    # (1e8 N/m, reference_system) along the line of action: a mean deflection of 9.25 um
    assert abs(np.mean(rec.values)) == pytest.approx(925.4 / 1e8, rel=0.05)


def test_simulate_several_configs_checks_all_first(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[operation]\npinion_speed_rpm = -5\n")
    args = ["simulate", str(EXAMPLES / "pit.toml"), str(bad), "--out", str(tmp_path / "o")]
    assert main(args) == 2
    assert "operation.pinion_speed_rpm must be in (0, 100000]" in _error_line(capsys)
    assert not (tmp_path / "o").exists()  # nothing simulated before every config was checked
    args = ["simulate", str(EXAMPLES / "pit.toml"), str(EXAMPLES / "missing.toml"), "--out",
            str(tmp_path / "o"), "--duration", "0.2", "--no-plots", "--quiet"]
    assert main(args) == 0
    assert {p.name for p in (tmp_path / "o").iterdir()} == {"pit.nc", "missing.nc"}


def test_demo_contact_option_is_validated_like_the_config(capsys, tmp_path):
    assert main(["demo", "--contact", "extnded", "--out", str(tmp_path)]) == 2
    line = _error_line(capsys)
    assert "system.contact must be one of 'geometric', 'extended'" in line
    assert "did you mean 'extended'?" in line
