"""Signal files: NetCDF-3 round trip with metadata, readable without geardyn; CSV in and out."""

import numpy as np
import pytest

from geardyn import GearDesignError
from geardyn.io import read_signal, write_signal, write_signal_csv

FS = 51200.0


def _signal(n=4096, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / FS
    return np.sin(2 * np.pi * 690 * t) + 0.1 * rng.standard_normal(n)


def test_netcdf_round_trip_is_exact_with_metadata(tmp_path):
    x = _signal()
    force = np.linspace(900.0, 950.0, x.size)
    loss = x > 0.9
    path = write_signal(
        tmp_path / "crack",
        x,
        FS,
        case="crack",
        time_start=0.05,
        attrs={
            "shaft_frequency_hz": 30.0,
            "pinion_teeth": 23,
            "note": None,
            "flag": True,
            "config_toml": "[simulation]\nduration = 1.0\n",
        },
        companions={"mesh_force": (force, "N"), "contact_loss": (loss, "1")},
    )
    assert path.suffix == ".nc"
    rec = read_signal(path)
    np.testing.assert_array_equal(rec.values, x)  # float64 stored exactly
    assert rec.fs == FS and rec.name == "acceleration" and rec.units == "m/s^2"
    assert rec.attrs["case"] == "crack" and rec.attrs["pinion_teeth"] == 23
    assert rec.attrs["shaft_frequency_hz"] == 30.0
    assert rec.attrs["config_toml"] == "[simulation]\nduration = 1.0\n"
    assert "note" not in rec.attrs and rec.attrs["flag"] == 1
    np.testing.assert_array_equal(rec.companions["mesh_force"], force)
    np.testing.assert_array_equal(rec.companions["contact_loss"].astype(bool), loss)
    assert rec.time[0] == pytest.approx(0.05, abs=1e-15)
    assert rec.time[1] - rec.time[0] == pytest.approx(1 / FS, rel=1e-12)
    assert rec.duration == pytest.approx(x.size / FS, rel=1e-15)


def test_netcdf_opens_with_plain_scipy_as_matlab_and_numpy_users_would(tmp_path):
    from scipy.io import netcdf_file

    x = _signal(1000)
    path = write_signal(tmp_path / "h.nc", x, FS, case="healthy")
    with netcdf_file(path, "r", mmap=False) as f:
        np.testing.assert_array_equal(f.variables["acceleration"][:], x)
        assert f.variables["acceleration"].units == b"m/s^2"
        assert f.fs == FS
        assert f.variables["time"][1] == pytest.approx(1 / FS, rel=1e-12)


def test_other_variable_is_read_with_column(tmp_path):
    x = _signal(500)
    path = write_signal(tmp_path / "s.nc", x, FS, companions={"mesh_force": (2 * x, "N")})
    rec = read_signal(path, column="mesh_force")
    np.testing.assert_array_equal(rec.values, 2 * x)
    assert rec.units == "N"
    with pytest.raises(
        GearDesignError, match=r"channel must be one of .*did you mean 'mesh_force'"
    ):
        read_signal(path, column="mesh_forse")


def test_csv_written_and_read_back_infers_fs(tmp_path):
    x = _signal(2000)
    path = write_signal_csv(tmp_path / "s.csv", x, FS, time_start=0.1)
    rec = read_signal(path)
    assert rec.fs == pytest.approx(FS, rel=1e-9)
    np.testing.assert_allclose(rec.values, x, rtol=1e-9, atol=1e-12)  # 10 significant digits
    assert rec.attrs["time_start"] == pytest.approx(0.1, abs=1e-12)


def test_measured_csv_without_time_needs_fs(tmp_path):
    path = tmp_path / "m.csv"
    path.write_text("ch1,ch2\n1.0,2.0\n1.5,2.5\n2.0,3.0\n")
    with pytest.raises(GearDesignError, match=r"states no sampling rate .*: give it with fs= "
                                              r"\(--fs\)"):
        read_signal(path)
    rec = read_signal(path, fs=1000.0, column="ch2")
    np.testing.assert_array_equal(rec.values, [2.0, 2.5, 3.0])
    np.testing.assert_array_equal(rec.companions["ch1"], [1.0, 1.5, 2.0])
    with pytest.raises(GearDesignError,
                       match=r"channel must be one of 0 'ch1', 1 'ch2'; got 'ch3'"):
        read_signal(path, fs=1000.0, column="ch3")


@pytest.mark.parametrize(
    ("content", "pattern"),
    [
        # 4 decimals: a sample missing after 0.0022 s is far beyond the column's 1e-4 s
        ("time,a\n0,1\n0.0011,2\n0.0022,3\n0.0044,3\n", "time column 'time' is not uniform"),
        ("1,2\n3,4\n", "states no sampling rate"),  # no header: columns ch0, ch1, no rate
        ("time,a\n0,1\n0.001,x\n", "not a numeric CSV table"),
        ("time\n0\n0.001\n", "no signal column"),
        ("time,a\n0,1\n0.001,nan\n", "must be finite"),
    ],
)
def test_bad_csv_is_bad_input(tmp_path, content, pattern):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(GearDesignError, match=pattern):
        read_signal(path)


def test_missing_file_and_unknown_suffix(tmp_path):
    with pytest.raises(GearDesignError, match="does not exist"):
        read_signal(tmp_path / "none.nc")
    other = tmp_path / "x.xyz"
    other.write_bytes(b"\x00RIFF")
    with pytest.raises(GearDesignError, match=r"binary file of a format geardyn does not read"):
        read_signal(other)


def test_write_refuses_nan_and_mismatched_companion(tmp_path):
    with pytest.raises(GearDesignError, match="finite"):
        write_signal(tmp_path / "a.nc", [1.0, np.nan], FS)
    with pytest.raises(GearDesignError, match="companion 'f' must have the signal's shape"):
        write_signal(tmp_path / "a.nc", [1.0, 2.0], FS, companions={"f": ([1.0], "N")})
