"""`geardyn analyze` on measured-style files: channels, rates, conflicts, bad files (exit 2, one
line naming the problem and the fix), outputs named after file and channel."""

import numpy as np
import pytest

from geardyn.cli import main

FS = 51200.0
F_SHAFT, Z = 30.0, 23


def _error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def _mesh(n=int(0.25 * FS), phase=0.0):
    t = np.arange(n) / FS
    return t, np.cos(2 * np.pi * Z * F_SHAFT * t + phase) + 0.2 * np.cos(
        2 * np.pi * (Z + 1) * F_SHAFT * t)


def _csv(path, header, columns, fmt="%.10g"):
    np.savetxt(path, np.column_stack(columns), delimiter=",", header=header, comments="",
               fmt=fmt)
    return path


ARGS = ["--shaft-hz", "30", "--teeth", "23", "--quiet"]


def test_fs_against_the_time_column_is_refused(tmp_path, capsys):
    """Issue 13 item 5: --fs 20000 on a 51.2 kHz time column analysed at 20 kHz with exit 0."""
    t, x = _mesh()
    path = _csv(tmp_path / "ok.csv", "time,acc", [t, x])
    assert main(["analyze", str(path), "--fs", "20000", *ARGS]) == 2
    line = _error_line(capsys)
    assert "fs=20000 Hz (--fs) disagrees with the file's time column 'time', 51200 Hz" in line
    assert "omit --fs" in line
    assert main(["analyze", str(path), "--fs", "51200", *ARGS]) == 0


def test_time_time_header_and_tacho_with_shaft_hz_are_refused(tmp_path, capsys):
    t, x = _mesh()
    path = _csv(tmp_path / "tt.csv", "time,time", [t, x])
    assert main(["analyze", str(path), *ARGS]) == 2
    assert "column name 'time' appears twice (columns 0 and 1): rename one" in _error_line(capsys)
    tacho = (np.arange(t.size) % int(FS / F_SHAFT) < 20).astype(float)
    path = _csv(tmp_path / "k.csv", "time,acc,key", [t, x, tacho])
    assert main(["analyze", str(path), "--tacho", "key", *ARGS]) == 2
    assert "give either --tacho or --shaft-hz, not both" in _error_line(capsys)


def test_damaged_or_foreign_files_exit_2_with_the_fix(tmp_path, capsys):
    """Issue 13 item 6 (reading part): a latin-1 CSV, an .nc cut to 32 bytes."""
    from geardyn.io import write_signal

    t, x = _mesh(2000)
    body = "".join(f"{a:.10g},{b:.10g}\n" for a, b in zip(t, x, strict=True))
    latin = tmp_path / "latin.csv"
    latin.write_bytes(("time,Beschl. (m/s²)\n" + body).encode("latin-1"))
    assert main(["analyze", str(latin), *ARGS]) == 2
    line = _error_line(capsys)
    assert "latin.csv is not utf-8-sig text (byte 0xb2" in line and "--encoding" in line
    whole = write_signal(tmp_path / "whole.nc", x, FS)
    cut = tmp_path / "cut.nc"
    cut.write_bytes(whole.read_bytes()[:32])
    assert main(["analyze", str(cut), *ARGS]) == 2
    line = _error_line(capsys)
    assert "cut.nc is not a readable NetCDF-3 file (truncated or damaged?" in line
    assert "check that the copy is complete" in line


def test_bom_and_other_encodings_are_read(tmp_path, capsys):
    t, x = _mesh()
    body = "".join(f"{a:.10g},{b:.10g}\n" for a, b in zip(t, x, strict=True))
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + ("time,acc\n" + body).encode())
    assert main(["analyze", str(bom), *ARGS]) == 0
    latin = tmp_path / "latin.csv"
    latin.write_bytes(("time,Beschl. (m/s²)\n" + body).encode("latin-1"))
    assert main(["analyze", str(latin), "--encoding", "latin-1", *ARGS]) == 0


def test_fs_attribute_that_is_not_a_number(tmp_path, capsys):
    import xarray as xr

    _, x = _mesh()
    path = tmp_path / "fast.nc"
    xr.Dataset({"acc": ("n", x)}, attrs={"fs": "fast"}).to_netcdf(path, engine="scipy")
    assert main(["analyze", str(path), *ARGS]) == 2
    line = _error_line(capsys)
    assert "the fs attribute must be a positive number [Hz]; got 'fast'" in line
    assert "--fs" in line
    assert main(["analyze", str(path), "--fs", "51200", *ARGS]) == 0


def test_several_channels_need_a_choice_and_outputs_are_named_per_channel(tmp_path, capsys):
    t, x = _mesh()
    _, y = _mesh(phase=1.0)
    path = _csv(tmp_path / "two.csv", "Time (s),acc x,acc y", [t, x, 3 * y])
    assert main(["analyze", str(path), *ARGS]) == 2
    line = _error_line(capsys)
    assert "two.csv has 2 channels: 0 'acc x', 1 'acc y'" in line and "--channel" in line
    out = tmp_path / "o"
    assert main(["analyze", str(path), "--channel", "all", "--out", str(out), *ARGS]) == 0
    import pandas as pd

    a = pd.read_csv(out / "two_acc_x_indicators.csv", index_col=0)["value"]
    b = pd.read_csv(out / "two_acc_y_indicators.csv", index_col=0)["value"]
    # same waveform, 3 x the amplitude: RMS scales by 3 exactly, the moment ratios do not move
    assert b["rms"] == pytest.approx(3 * a["rms"], rel=1e-4)
    assert b["kurtosis"] == pytest.approx(a["kurtosis"], rel=1e-3)
    assert main(["analyze", str(path), "-c", "1", "--out", str(tmp_path / "p"), *ARGS]) == 0
    assert (tmp_path / "p" / "two_acc_y_indicators.csv").is_file()
