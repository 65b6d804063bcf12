"""read_recording on small files written here in each format, and on the shared Gear0 channels.

Every expected number is the one written into the file (rate, values, units), so a reader that
loses, reorders, rescales or mislabels anything fails.
"""

import gzip
import io

import numpy as np
import pytest
import scipy.io as sio

from geardyn import GearDesignError
from geardyn.io import read_recording, read_signal, write_signal

FS = 25600.0


def _wave(n=512, f=766.6, fs=FS, phase=0.0):
    return np.sin(2 * np.pi * f * np.arange(n) / fs + phase)


# --- MATLAB v5 ------------------------------------------------------------------------------


def _mat_bytes(variables):
    stream = io.BytesIO()
    sio.savemat(stream, variables)
    return stream.getvalue()


def test_mat5_header_struct_gives_rate_and_unit(tmp_path):
    x = _wave().astype(np.float32)[None, :]  # 1 x n, as the Gear0 recorder writes
    path = tmp_path / "rec.mat"
    sio.savemat(path, {"Data1": x, "Head_1": {"SampFreq": np.float32(FS), "YUnit": "m/s^2"},
                       "Count": np.int32(1)})
    rec = read_recording(path)
    assert rec.format == "MATLAB v5" and rec.names == ("Data1",)
    assert rec.fs == FS and rec.fs_source == "header Head_1.SampFreq"
    assert rec.units == {"Data1": "m/s^2"} and rec.attrs["Count"] == 1
    one = rec.channel()
    np.testing.assert_array_equal(one.values, x[0].astype(float))  # float32 kept exactly
    assert one.units == "m/s^2" and one.values.dtype == float


@pytest.mark.parametrize("data_first", [False, True])
def test_mat5_duplicate_names_keep_the_copy_that_holds_data(tmp_path, data_first):
    """Gear0's files hold Data1 twice, an all-zero copy first; the reader must not return the
    zeros, whichever order the copies come in."""
    x = _wave().astype(np.float32)[None, :]
    zeros = np.zeros_like(x)
    head = {"SampFreq": np.float32(FS)}
    first, second = (x, zeros) if data_first else (zeros, x)
    one = _mat_bytes({"Data1": first, "Head_1": head})
    two = _mat_bytes({"Data1": second, "Head_1": head})
    path = tmp_path / "dup.mat"
    path.write_bytes(one + two[128:])  # one header, then both variable streams
    assert [v[0] for v in sio.whosmat(path)] == ["Data1", "Head_1", "Data1", "Head_1"]
    rec = read_recording(path)
    np.testing.assert_array_equal(rec.data["Data1"], x[0])
    assert any("appears 2 times" in note for note in rec.notes)


def test_mat5_matrix_columns_time_vector_and_step_field(tmp_path):
    n = 600
    t = (np.arange(n) / 51200.0).astype(np.float32)  # a float32 time vector
    matrix = np.column_stack([_wave(n, fs=51200.0), 2 * _wave(n, fs=51200.0)])
    path = tmp_path / "m.mat"
    sio.savemat(path, {"t": t, "acc": matrix})
    rec = read_recording(path)
    assert rec.names == ("acc[0]", "acc[1]")
    assert rec.fs == 51200.0 and rec.fs_source == "time vector 't'"  # float32 precision passes
    np.testing.assert_allclose(rec.channel(1).values, 2 * _wave(n, fs=51200.0))
    path2 = tmp_path / "dt.mat"
    sio.savemat(path2, {"x": _wave(), "info": {"dt": 1.0 / FS}})
    assert read_recording(path2).fs == pytest.approx(FS, rel=1e-12)


def test_mat5_channels_of_different_rates_are_refused_until_one_is_chosen(tmp_path):
    path = tmp_path / "two.mat"
    sio.savemat(path, {"Data1": _wave(), "Head_1": {"SampFreq": 25600.0},
                       "Data2": _wave(), "Head_2": {"SampFreq": 12800.0}})
    with pytest.raises(GearDesignError, match=r"different sampling rates .*'Data1' 25600 Hz, "
                                              r"'Data2' 12800 Hz.*--channel"):
        read_recording(path)
    assert read_recording(path, channels="Data2").fs == 12800.0
    assert read_recording(path, channels=[0]).fs == 25600.0


def test_mat_without_rate_needs_fs_and_damaged_mat_is_one_clear_error(tmp_path):
    path = tmp_path / "bare.mat"
    sio.savemat(path, {"x": _wave()})
    with pytest.raises(GearDesignError, match=r"states no sampling rate .*give it with fs="):
        read_recording(path)
    assert read_recording(path, fs=1000.0).fs == 1000.0
    cut = tmp_path / "cut.mat"
    cut.write_bytes(path.read_bytes()[:200])
    with pytest.raises(GearDesignError, match="not a readable MATLAB v5 file"):
        read_recording(cut)


# --- MATLAB v7.3 / HDF5 -----------------------------------------------------------------------


def _write_mat73(path, x, fs, unit):
    """A file laid out as MATLAB's save -v7.3 does: a 512-byte user block with the text header,
    column-major arrays (a 1 x n row is stored n x 1), MATLAB_class attributes, a struct as a
    group, char data as uint16."""
    import h5py

    with h5py.File(path, "w", userblock_size=512) as f:
        d = f.create_dataset("Data1", data=x[:, None])
        d.attrs["MATLAB_class"] = np.bytes_("single")
        head = f.create_group("Head_1")
        head.attrs["MATLAB_class"] = np.bytes_("struct")
        s = head.create_dataset("SampFreq", data=np.array([[fs]]))
        s.attrs["MATLAB_class"] = np.bytes_("double")
        u = head.create_dataset("YUnit", data=np.array([[ord(c)] for c in unit], np.uint16))
        u.attrs["MATLAB_class"] = np.bytes_("char")
    with open(path, "r+b") as f:
        f.write(b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created by geardyn tests".ljust(116))


def test_mat73_is_read_through_hdf5(tmp_path):
    x = _wave(700).astype(np.float32)
    path = tmp_path / "v73.mat"
    _write_mat73(path, x, 51200.0, "g")
    rec = read_recording(path)
    assert rec.format == "MATLAB v7.3 (HDF5)" and rec.names == ("Data1",)
    assert rec.fs == 51200.0 and rec.fs_source == "header Head_1.SampFreq"
    assert rec.units["Data1"] == "g"
    np.testing.assert_array_equal(rec.data["Data1"], x)


def test_plain_hdf5_with_attributes(tmp_path):
    import h5py

    path = tmp_path / "rig.h5"
    with h5py.File(path, "w") as f:
        f.attrs["sampling_rate"] = 10000.0
        g = f.create_group("channels")
        for name, scale in (("acc1", 1.0), ("acc2", 3.0)):
            ds = g.create_dataset(name, data=scale * _wave(300, fs=10000.0))
            ds.attrs["units"] = "m/s^2"
    rec = read_recording(path)
    assert rec.format == "HDF5" and rec.names == ("channels/acc1", "channels/acc2")
    assert rec.fs == 10000.0
    assert rec.units == {"channels/acc1": "m/s^2", "channels/acc2": "m/s^2"}
    np.testing.assert_allclose(rec.channel("channels/acc2").values, 3 * _wave(300, fs=1e4))


# --- WAV ----------------------------------------------------------------------------------


def test_wav_int16_two_channels_in_full_scale(tmp_path):
    from scipy.io import wavfile

    pcm = np.column_stack([np.arange(-100, 100), 2 * np.arange(-100, 100)]).astype(np.int16)
    path = tmp_path / "r.wav"
    wavfile.write(path, 8000, pcm)
    rec = read_recording(path)
    assert rec.names == ("ch0", "ch1") and rec.fs == 8000.0 and rec.units["ch1"] == "FS"
    np.testing.assert_array_equal(rec.data["ch1"], pcm[:, 1] / 32768.0)  # 16-bit full scale
    with pytest.raises(GearDesignError, match=r"fs=44100 Hz \(--fs\) disagrees with the file's "
                                              r"WAV header rate, 8000 Hz"):
        read_recording(path, fs=44100.0)
    broken = tmp_path / "b.wav"
    broken.write_bytes(b"RIFF")
    with pytest.raises(GearDesignError, match="not a readable WAV file"):
        read_recording(broken)


# --- delimited text -------------------------------------------------------------------------


def _table(n=400, fs=FS):
    t = np.arange(n) / fs
    return t, _wave(n, fs=fs), 0.5 * _wave(n, fs=fs, phase=1.0)


def _lines(rows, sep, fmt="{:.10g}", decimal="."):
    out = []
    for row in rows:
        cells = [fmt.format(v) for v in row]
        if decimal == ",":
            cells = [c.replace(".", ",") for c in cells]
        out.append(sep.join(cells))
    return "\n".join(out) + "\n"


@pytest.mark.parametrize(
    ("sep", "header", "decimal", "kind"),
    [
        (",", "Time (s),acc (m/s^2),mic", ".", "CSV"),
        ("\t", "time\tacc [m/s^2]\tmic", ".", "TSV"),
        (";", "Zeit [s];acc (m/s^2);mic", ",", "semicolon-separated text"),
        ("|", "t|acc|mic", ".", "pipe-separated text"),
        (" ", "time acc mic", ".", "whitespace-separated text"),
    ],
)
def test_delimited_tables_with_a_time_column(tmp_path, sep, header, decimal, kind):
    t, a, b = _table()
    path = tmp_path / "x.txt"
    path.write_text(header + "\n" + _lines(zip(t, a, b, strict=True), sep, decimal=decimal))
    rec = read_recording(path)
    assert rec.format == kind
    assert rec.fs == FS  # 1 / 3.90625e-5 s, snapped to the integer within its precision
    assert len(rec.names) == 2 and rec.names[1] == "mic"
    np.testing.assert_allclose(rec.data["mic"], b, rtol=1e-9, atol=1e-12)
    if "(m/s^2)" in header or "[m/s^2]" in header:
        assert rec.units[rec.names[0]] == "m/s^2"


def test_gzip_no_header_no_time_with_fs_and_a_units_row(tmp_path):
    _, a, b = _table()
    path = tmp_path / "x.csv.gz"
    with gzip.open(path, "wt") as f:
        f.write(_lines(zip(a, b, strict=True), ","))
    rec = read_recording(path, fs=FS)
    assert rec.format == "CSV (gzip)" and rec.names == ("ch0", "ch1")
    np.testing.assert_allclose(rec.data["ch1"], b, rtol=1e-9, atol=1e-12)
    with pytest.raises(GearDesignError, match=r"states no sampling rate .*--fs"):
        read_recording(path)
    units = tmp_path / "u.csv"
    units.write_text("time,acc\ns,g\n" + _lines(zip(*_table()[:2], strict=True), ","))
    assert read_recording(units).units == {"acc": "g"}


def test_comment_lines_state_the_rate(tmp_path):
    _, a, _ = _table()
    path = tmp_path / "c.csv"
    path.write_text("# exported by a recorder\n# Sampling rate: 25.6 kHz\nacc\n"
                    + _lines(([v] for v in a), ","))
    rec = read_recording(path)
    assert rec.fs == FS and "Sampling rate: 25.6 kHz" in rec.fs_source


def test_headerless_first_column_that_increases_uniformly_is_time(tmp_path):
    t, a, b = _table()
    path = tmp_path / "h.csv"
    path.write_text(_lines(zip(t, a, b, strict=True), ","))
    rec = read_recording(path)
    assert rec.names == ("ch1", "ch2") and rec.fs == FS
    assert any("first column read as time" in note for note in rec.notes)


@pytest.mark.parametrize("time_fmt", ["{:.6f}", "float32"])
def test_time_column_rounded_to_6_decimals_or_float32_is_uniform(tmp_path, time_fmt):
    """The issue's friction point: at 25.6 kHz the step 3.90625e-5 s written with 6 decimals
    varies 3.9e-5 .. 4.0e-5 s; in float32 it carries 1.2e-7 x t of rounding. Both are the
    file's precision, not jitter."""
    n = 30000  # 1.17 s: float32 rounding reaches 5e-8 s
    t, a, _ = _table(n)
    cells = ([f"{v:.6f}" for v in t] if time_fmt != "float32"
             else [repr(float(v)) for v in t.astype(np.float32)])
    path = tmp_path / "r.csv"
    path.write_text("time,a\n" + "".join(f"{c},{v:.8g}\n" for c, v in zip(cells, a, strict=True)))
    rec = read_recording(path)
    assert rec.fs == FS


def test_a_dropped_sample_is_still_refused_with_the_fix(tmp_path):
    t, a, _ = _table(2000)
    keep = np.ones(t.size, bool)
    keep[1000] = False  # one sample missing: an offset of half a step at the middle
    path = tmp_path / "gap.csv"
    path.write_text("time,a\n" + _lines(zip(t[keep], a[keep], strict=True), ",", "{:.6f}"))
    with pytest.raises(GearDesignError, match=r"time column 'time' is not uniform: row \d+ is "
                                              r".*resample it .* or give fs="):
        read_recording(path)


def test_fs_conflicting_with_the_time_column_is_refused(tmp_path):
    """Issue 13 item 5: --fs 20000 on a 51.2 kHz time column analysed at 20 kHz."""
    t, a, _ = _table(1000, fs=51200.0)
    path = tmp_path / "ok.csv"
    path.write_text("time,a\n" + _lines(zip(t, a, strict=True), ","))
    with pytest.raises(GearDesignError, match=r"fs=20000 Hz \(--fs\) disagrees with the file's "
                                              r"time column 'time', 51200 Hz: omit --fs"):
        read_recording(path, fs=20000.0)
    rec = read_recording(path, fs=51200.0)  # agreeing is fine
    assert rec.fs == 51200.0 and "agrees" in rec.fs_source


@pytest.mark.parametrize(
    ("content", "pattern"),
    [
        ("time,time\n0,1\n1,2\n", r"column name 'time' appears twice \(columns 0 and 1\)"),
        ("time,a\n0,1\n0.001,x\n", r"not a numeric CSV table: column 'a' holds 'x' at data row 2"),
        ("time\n0\n0.001\n", "no signal column"),
        ("# only a comment\n", "holds no table"),
        ("time,a\n", "header row but no data rows"),
        ("Time (min),a\n0,1\n1,2\n", r"time column 'Time \(min\)' is in 'min'"),
    ],
)
def test_bad_tables_are_one_clear_error(tmp_path, content, pattern):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(GearDesignError, match=pattern):
        read_recording(path)


def test_text_encodings(tmp_path):
    """Issue 13 item 6: a UTF-8 byte-order mark is read; a latin-1 header is one clear error
    that names the fix, and reads with that encoding."""
    t, a, _ = _table(50)
    body = _lines(zip(t, a, strict=True), ",")
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + ("time,acc\n" + body).encode())
    assert read_recording(bom).names == ("acc",)
    latin = tmp_path / "latin.csv"
    latin.write_bytes(("time,Beschleunigung (m/s²)\n" + body).encode("latin-1"))
    with pytest.raises(GearDesignError, match=r"not utf-8-sig text \(byte 0xb2 at offset \d+\): "
                                              r"re-save it as UTF-8, or give its encoding"):
        read_recording(latin)
    rec = read_recording(latin, encoding="latin-1")
    assert rec.units == {"Beschleunigung (m/s²)": "m/s²"}


# --- NetCDF, channel choice, read_signal ---------------------------------------------------


def test_netcdf_damaged_or_with_a_bad_fs_attribute(tmp_path):
    """Issue 13 item 6: an .nc cut to 32 bytes, an fs attribute "fast"."""
    path = write_signal(tmp_path / "s.nc", _wave(), FS)
    cut = tmp_path / "cut.nc"
    cut.write_bytes(path.read_bytes()[:32])
    with pytest.raises(GearDesignError, match=r"cut.nc is not a readable NetCDF-3 file "
                                              r"\(truncated or damaged"):
        read_recording(cut)
    import xarray as xr

    bad = tmp_path / "fast.nc"
    xr.Dataset({"a": ("n", _wave())}, attrs={"fs": "fast"}).to_netcdf(bad, engine="scipy")
    with pytest.raises(GearDesignError, match=r"the fs attribute must be a positive number "
                                              r"\[Hz\]; got 'fast': correct it .* fs= \(--fs\)"):
        read_recording(bad)
    assert read_recording(bad, fs=FS).fs == FS


def test_channel_choice_by_name_index_and_the_listing_when_ambiguous(tmp_path):
    t, a, b = _table()
    path = tmp_path / "two.csv"
    path.write_text("time,Acc_X,Acc_Y\n" + _lines(zip(t, a, b, strict=True), ","))
    rec = read_recording(path)
    with pytest.raises(GearDesignError, match=r"two.csv has 2 channels: 0 'Acc_X', 1 'Acc_Y'; "
                                              r"choose one .*--channel NAME\|INDEX"):
        rec.channel()
    np.testing.assert_array_equal(rec.channel(1).values, rec.channel("acc y").values)
    assert rec.channel("1").name == "Acc_Y" and rec.channel(-1).name == "Acc_Y"
    with pytest.raises(GearDesignError, match=r"did you mean 'Acc_Y'"):
        rec.channel("Acc_Z")
    with pytest.raises(GearDesignError, match=r"index must be in \[0, 1\]; got 5"):
        rec.channel(5)
    assert rec.select("all") == ("Acc_X", "Acc_Y") and rec.select([1, "Acc_Y"]) == ("Acc_Y",)
    # read_signal keeps its old default (first channel) and companions
    one = read_signal(path)
    assert one.name == "Acc_X" and set(one.companions) == {"Acc_Y"}


def test_a_time_ramp_under_another_name_is_not_analysed_silently(tmp_path):
    """The issue's friction point: a time column the reader does not recognise was analysed as
    a signal (crest factor 1.003) without a word; it now comes with a warning naming the fix."""
    from geardyn import GearDesignWarning

    t, a, _ = _table()
    path = tmp_path / "ramp.csv"
    path.write_text("Zeitstempel,acc\n" + _lines(zip(t, a, strict=True), ","))
    rec = read_recording(path, fs=FS)
    with pytest.warns(GearDesignWarning, match=r"'Zeitstempel' increases at every sample, like "
                                                r"a time column: name it 'time'"):
        rec.channel("Zeitstempel")


def test_unknown_binary_file_names_the_formats(tmp_path):
    path = tmp_path / "x.bin"
    path.write_bytes(b"\x00\x01\x02" * 100)
    with pytest.raises(GearDesignError, match=r"binary file of a format geardyn does not read: "
                                              r"the formats are MATLAB"):
        read_recording(path)


# --- the shared Gear0 recordings ----------------------------------------------------------


def test_gear0_channels(gear0):
    """Measured data: public repository penway/Gear0 (commit 6c1ce66cc9ed), recorded 2020-10-28
    on a test rig; see ../shared/data/measured/README.md. Its README gives the header's rate
    25600 Hz and Data1 as 1 x 282624 float32, written twice (an all-zero copy first)."""
    for name in ("Chan11.mat", "Chan12.mat"):
        rec = read_recording(gear0 / name)
        assert rec.fs == 25600.0 and rec.fs_source == "header Head_1.SampFreq"
        assert rec.names == ("Data1",) and rec.data["Data1"].shape == (282624,)
        assert rec.data["Data1"].dtype == np.float32
        assert rec.attrs["Head_1.Name"] == f"Input{name[4:6]}(t)"
        assert np.std(rec.data["Data1"]) > 1.0  # the data copy, not the zero placeholder
        assert rec.units["Data1"] == ""  # YUnit is a numeric code: not invented
        assert any("YUnit = 12" in note for note in rec.notes)
