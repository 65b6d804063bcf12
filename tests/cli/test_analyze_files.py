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
    assert "give one of --tacho, --shaft-hz and --nominal-hz" in _error_line(capsys)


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


def test_harmonics_follow_the_rate_and_the_limit_is_named():
    """A 6.4 kHz record of the reference rig: 4 x 690 + 6 x 30 = 2940 Hz < 3200 Hz but
    5 x 690 + 180 = 3630 Hz > 3200 Hz, so harmonics 1..4 are analysed, and the note says why."""
    from geardyn import GearDesignError
    from geardyn.signals import analyze_signal

    fs = 6400.0
    t = np.arange(int(1.0 * fs)) / fs
    x = sum(np.cos(2 * np.pi * h * Z * F_SHAFT * t) / h for h in (1, 2, 3, 4))
    a = analyze_signal(x, fs, F_SHAFT, Z)
    assert a.harmonics == (1, 2, 3, 4)
    # on-bin tones (1 s record): flat-top amplitudes 1/h to its 0.05 % scalloping bound
    np.testing.assert_allclose(a.harmonic_amplitude, [1, 1 / 2, 1 / 3, 1 / 4], rtol=1e-3)
    assert a.notes == ("mesh harmonics 1..4 analysed: harmonic 5 (3450 Hz) + 6 sidebands "
                       "(3630 Hz) would pass the Nyquist frequency 3200 Hz of fs = 6400 Hz",)
    assert "sideband_energy_tsa_h4" in a.summary() and "sideband_energy_tsa_h5" not in a.summary()
    with pytest.raises(GearDesignError, match=r"the mesh frequency \(230 teeth x 30 Hz = 6900 "
                                              r"Hz\) .* check the tooth count \(--teeth\)"):
        analyze_signal(x, fs, F_SHAFT, 230)


def test_gear0_done_when_rate_from_header_speed_estimated(gear0, tmp_path, capsys):
    """Issue 14's done-when, on measured data (public repository penway/Gear0, recorded
    2020-10-28; ../shared/data/measured/README.md): `geardyn analyze Chan12.mat --teeth 23` runs
    with no other option; the speed is 33.33 Hz within 0.01 Hz (the README: mesh line at
    766.6 Hz = 23 x 33.33 Hz); the estimated-speed TSA keeps >= 95 % of the mesh line and the
    nominal-speed (2000 rpm) TSA less. 'Keeps': TSA order-23 amplitude / the raw spectrum's
    mesh-line amplitude (Hann power within +-f_shaft/4, ENBW divided out)."""
    import pandas as pd

    path = gear0 / "Chan12.mat"
    assert main(["analyze", str(path), "--teeth", "23", "--table", str(tmp_path / "e.csv")]) == 0
    out = capsys.readouterr().out
    assert "25600 Hz (header Head_1.SampFreq)" in out and "[unit not stated]" in out
    est = pd.read_csv(tmp_path / "e.csv").iloc[0]
    assert est["shaft_hz"] == pytest.approx(33.33, abs=0.01)
    assert est["speed_source"].startswith("estimated, mesh harmonic 1")
    assert est["tsa_mesh_line_kept"] >= 0.95  # measured 0.999
    assert main(["analyze", str(path), "--teeth", "23", "--shaft-hz", str(2000 / 60),
                 "--table", str(tmp_path / "n.csv")]) == 0
    warning = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert len(warning) == 1 and "766.604 Hz" in warning[0] and "766.667 Hz" in warning[0]
    nominal = pd.read_csv(tmp_path / "n.csv").iloc[0]
    assert nominal["tsa_mesh_line_kept"] < 0.95  # measured 0.25
    # check_speed's closed form |sinc(0.063 Hz x 11.04 s)| = 0.37 bounds it from above (the
    # drift of the speed takes the rest)
    assert nominal["tsa_mesh_line_kept"] < nominal["constant_speed_kept_predicted"] < 0.4


def test_batch_over_a_folder_of_multichannel_files_writes_one_table(tmp_path, capsys):
    import pandas as pd
    import scipy.io as sio

    t, x = _mesh(int(1.0 * FS))  # the speed estimate drops 2 x 0.27 s of band-pass edges
    _, y = _mesh(int(1.0 * FS), phase=0.5)
    folder = tmp_path / "rig"
    folder.mkdir()
    _csv(folder / "a.csv", "time,acc1,acc2", [t, x, 2 * y])
    sio.savemat(folder / "b.mat", {"Data1": x[None, :], "Data2": 4 * y[None, :],
                                   "Head": {"SampFreq": FS}})
    (folder / "notes.md").write_text("not a recording")
    table = tmp_path / "all.csv"
    assert main(["analyze", str(folder), "--channel", "all", "--teeth", "23",
                 "--table", str(table), "--out", str(tmp_path / "o"), "--quiet"]) == 0
    assert (tmp_path / "o" / "b_Data2_speed.png").is_file()  # the estimated speed, drawn
    rows = pd.read_csv(table)
    assert list(zip(rows["file"].map(lambda p: p.split("/")[-1]), rows["channel"],
                    strict=True)) == [("a.csv", "acc1"), ("a.csv", "acc2"),
                                      ("b.mat", "Data1"), ("b.mat", "Data2")]
    # the speed of a steady 30 Hz shaft, estimated on each channel
    np.testing.assert_allclose(rows["shaft_hz"], F_SHAFT, rtol=1e-4)
    # RMS of the same waveform scaled 1, 2, 1, 4 (float32 in the .mat: 1e-7)
    rms = rows["rms"].to_numpy()
    np.testing.assert_allclose(rms / rms[0], [1, 2, 1, 4], rtol=1e-3)


def test_envelope_option_reads_an_amplitude_modulation(tmp_path, capsys):
    """A 3 kHz resonance amplitude-modulated at the shaft rate, A (1 + m cos 2 pi f_p t), reads
    A m at f_p in the envelope spectrum (Randall 2011; envelope_spectrum's docstring)."""
    import pandas as pd

    t, x = _mesh(int(1.0 * FS))
    a, m = 0.5, 0.4
    x = x + a * (1 + m * np.cos(2 * np.pi * F_SHAFT * t)) * np.cos(2 * np.pi * 3000.0 * t)
    path = _csv(tmp_path / "am.csv", "time,acc", [t, x])
    assert main(["analyze", str(path), "--shaft-hz", "30", "--teeth", "23", "--envelope",
                 "2500:3500", "--table", str(tmp_path / "t.csv"), "--out", str(tmp_path / "o"),
                 "--quiet"]) == 0
    row = pd.read_csv(tmp_path / "t.csv").iloc[0]
    assert row["envelope_shaft_order_1"] == pytest.approx(a * m, rel=0.01)
    assert row["envelope_shaft_order_2"] < 0.01 * a * m
    assert (tmp_path / "o" / "am_envelope.png").is_file()
    assert main(["analyze", str(path), "--shaft-hz", "30", "--teeth", "23", "--envelope",
                 "3500", "--quiet"]) == 2
    assert "--envelope must be LOW:HIGH in Hz" in _error_line(capsys)
