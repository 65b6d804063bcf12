"""The gear0 examples: the rig config and the config its calibration produced, both run.

The measured record is ../shared/data/measured/gear0/Chan12.mat (public repository
penway/Gear0, commit 6c1ce66cc9ed, 20201028/Throughput), beside the clone in CI; the checks
that need it are skipped when it is absent.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from geardyn.calibration import Rig, simulated_features
from geardyn.config import load_simulation_config
from geardyn.signals import line_features
from geardyn.signals.lines import estimate_mesh_frequency

ROOT = Path(__file__).resolve().parents[2]
RIG = ROOT / "examples" / "gear0_rig.toml"
FITTED = ROOT / "examples" / "gear0_rig_fitted.toml"
MEASURED = ROOT.parent / "shared" / "data" / "measured" / "gear0" / "Chan12.mat"
needs_data = pytest.mark.skipif(not MEASURED.exists(),
                                reason=f"the measured record {MEASURED} is not beside the clone")


def _cli(*args, cwd=ROOT):
    code = "import sys; from geardyn.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.run([sys.executable, "-c", code, *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("config", [RIG, FITTED], ids=["rig", "fitted"])
def test_gear0_configs_simulate(config, tmp_path):
    run = _cli("simulate", config, "--duration", "0.2", "--no-plots", "--out", tmp_path)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / f"{config.stem}.nc").exists()


def test_fitted_config_says_how_it_was_made():
    header = FITTED.read_text().splitlines()[0]
    assert header.startswith("# Fitted by geardyn") and "geardyn calibrate" in header
    assert "--config examples/gear0_rig.toml" in header
    assert "penway/Gear0" in FITTED.read_text()  # the data's provenance travels with it


@needs_data
def test_fitted_rig_meets_the_measured_levels_within_3_db():
    from geardyn.io import read_signal

    record = read_signal(MEASURED)
    built = load_simulation_config(FITTED).build()
    z = (built.system.pair.pinion.teeth, built.system.pair.gear.teeth)
    f_m = estimate_mesh_frequency(record.values, record.fs, built.system.mesh_frequency_hz)
    measured = line_features(record.values, record.fs, f_m, z)
    rig = Rig(built.system, built.settings.sensor_direction_deg)
    fitted, _ = simulated_features(rig, record.fs, location=built.settings.sensor_location)
    before, _ = simulated_features(Rig(load_simulation_config(RIG).build().system), record.fs)
    # issue 17: harmonics 1-4 (re the largest) and the first sidebands within 3 dB (measured
    # max 1.8 dB: the model's sidebands come in near-symmetric pairs, the record's are
    # asymmetric by 1.4 and 5.2 dB), from a misfit of up to 34 dB before
    assert np.max(np.abs(fitted.values_db - measured.values_db)) < 3.0
    assert np.max(np.abs(before.values_db - measured.values_db)) > 20.0


@needs_data
@pytest.mark.slow
def test_calibrate_cli_writes_the_fitted_rig(tmp_path):
    run = _cli("calibrate", MEASURED, "--config", RIG, "--out", tmp_path, "--samples", "6",
               "--generations", "0", "--max-evaluations", "6", "-q")
    assert run.returncode == 0, run.stderr
    for name in ("gear0_rig_fitted.toml", "gear0_rig_calibration.csv",
                 "gear0_rig_calibration.txt", "gear0_rig_calibration.png"):
        assert (tmp_path / name).stat().st_size > 100, name
    # the written rig is a config that simulate reads back
    load_simulation_config(tmp_path / "gear0_rig_fitted.toml").build()
