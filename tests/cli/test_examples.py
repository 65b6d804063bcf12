"""Every example runs (as in scikit-fem's test_examples): the configs and the scripts."""

import importlib.util
from pathlib import Path

import numpy as np

from geardyn.config import load_simulation_config

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_example_config_builds():
    configs = sorted(EXAMPLES.glob("*.toml"))
    assert {p.stem for p in configs} >= {"healthy", "crack", "pit", "missing"}
    for path in configs:
        system, faults, settings, _ = load_simulation_config(path).build()
        if path.stem.startswith("gear0"):  # the measured 23/46 rig (tests/calibration)
            assert settings.fs == 25600.0 and system.pinion_speed_rpm == 2000.0, path.name
        else:  # the seed's cases
            assert settings.fs == 51200.0 and system.pinion_speed_rpm == 1800.0, path.name


def test_crack_growth_series_is_monotonic(tmp_path):
    """A deeper crack never stiffens the tooth (REFERENCES section 4: h_q = h_c - q sin alpha_c
    shrinks with q), so the minimum TVMS falls and the pinion-synchronous sidebands grow."""
    module = _load("crack_growth")
    frame = module.crack_series((0.5, 1.0, 2.0), duration=0.2)
    assert list(frame.index) == [0.0, 0.5, 1.0, 2.0]
    assert np.all(np.diff(frame["tvms_min"].to_numpy()) < 0)
    assert np.all(np.diff(frame["sideband_energy"].to_numpy()) > 0)
    assert frame.loc[2.0, "sideband_energy_db"] > 10.0  # measured +17 dB at 0.3 s
    fig = module.plot(frame)
    fig.savefig(tmp_path / "cg.png")
    assert (tmp_path / "cg.png").stat().st_size > 1000
