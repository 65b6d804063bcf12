"""Signal files: geardyn's own NetCDF-3 records, and measured recordings as they come.

- :func:`read_recording` reads a file once, with all its channels, into a :class:`Recording`:
  MATLAB v4/v5/v7 (scipy.io) and v7.3 (HDF5, h5py), any HDF5 file, WAV, NetCDF-3, and delimited
  text (CSV, TSV, semicolon, pipe, whitespace; gzip or not; with or without a header row, a
  units row, a time column). ``Recording.channel(name_or_index)`` gives one
  :class:`SignalRecord`.
- :func:`read_signal` is the one-channel shortcut (the file's main signal, or the first channel).
- :func:`write_signal` / :func:`write_signal_csv` write a simulated signal (see ``_netcdf``).

The sampling rate comes from the file (a header field such as ``SampFreq``, an ``fs``
attribute, a time column checked to its own precision) or from ``fs=``; when both are there they
must agree, else the read is refused: an analysis at a rate the file contradicts would mislabel
every frequency.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from geardyn._errors import GearDesignError
from geardyn._validate import require_positive
from geardyn.io._netcdf import write_signal, write_signal_csv
from geardyn.io._record import Recording, SignalRecord, safe_stem

__all__ = [
    "FORMATS",
    "Recording",
    "SignalRecord",
    "read_recording",
    "read_signal",
    "safe_stem",
    "write_signal",
    "write_signal_csv",
]

FORMATS = ("MATLAB .mat (v4-v7.3)", "HDF5 .h5", "WAV", "NetCDF-3 .nc",
           "CSV/TSV/delimited text", "any of these text tables gzipped (.gz)")
_HDF5 = b"\x89HDF\r\n\x1a\n"


def _kind(path: Path, head: bytes) -> str:
    if head[:2] == b"\x1f\x8b":
        return "gzip"
    if head[:3] == b"CDF" and head[3:4] in (b"\x01", b"\x02", b"\x05"):
        return "netcdf"
    if head.startswith(_HDF5) or head[512:520] == _HDF5:
        return "hdf5"
    if head[:6] == b"MATLAB" or path.suffix.lower() == ".mat":
        return "mat5"
    if head[:4] in (b"RIFF", b"RF64") or path.suffix.lower() == ".wav":
        return "wav"
    if path.suffix.lower() in (".nc", ".cdf", ".netcdf"):
        return "netcdf"
    if b"\x00" in head[:4096]:
        return "binary"
    return "text"


def read_recording(
    path: str | Path,
    *,
    channels: str | int | Iterable[str | int] | None = None,
    fs: float | None = None,
    encoding: str = "utf-8-sig",
) -> Recording:
    """Read every channel of a recording (or those asked for), once.

    Parameters
    ----------
    path : str or Path
        The file; its format is recognised from its first bytes (then its suffix), not from the
        suffix alone: ``.mat`` (v5 or v7.3), ``.h5``, ``.wav``, ``.nc``, ``.csv``, ``.tsv``,
        ``.txt``, ``.csv.gz``...
    channels : name, index, list of them, or "all", optional
        Channels to keep (default all); names or indices as :attr:`Recording.names` lists them.
    fs : float, optional
        Sampling rate [Hz]: required when the file states none; when it does, ``fs`` must agree
        with it (within the precision of a time column), else :class:`GearDesignError`.
    encoding : str
        Text encoding of a delimited file (default UTF-8, with or without a byte-order mark).

    Returns
    -------
    Recording

    Raises
    ------
    GearDesignError
        A missing, damaged or unsupported file; no rate or a conflicting one; a non-uniform time
        column; an unknown channel (the message lists the channels).

    Examples
    --------
    A WAV file: the rate from its header, the channels ``ch0``, ``ch1``..., integer PCM in
    fractions of full scale:

    >>> import numpy as np, tempfile, pathlib
    >>> from scipy.io import wavfile
    >>> from geardyn import read_recording
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "rec.wav"
    >>> wavfile.write(path, 8000, np.array([[0, 16384], [-16384, 0]] * 8, dtype=np.int16))
    >>> rec = read_recording(path)
    >>> rec.format, rec.fs, rec.names, float(rec.data["ch1"][0]), rec.units["ch1"]
    ('WAV (int16)', 8000.0, ('ch0', 'ch1'), 0.5, 'FS')

    A rate given that the file contradicts is refused:

    >>> try:
    ...     read_recording(path, fs=44100.0)
    ... except ValueError as exc:  # GearDesignError
    ...     print(str(exc)[:64])
    rec.wav: fs=44100 Hz (--fs) disagrees with the file's WAV header
    """
    path = Path(path)
    if not path.is_file():
        raise GearDesignError(f"signal file {str(path)!r} does not exist"
                              + (" (it is a folder)" if path.is_dir() else ""))
    if fs is not None:
        fs = require_positive("fs", fs)
    with open(path, "rb") as handle:
        head = handle.read(4096)
    if not head:
        raise GearDesignError(f"{path.name} is empty")
    kind = _kind(path, head)
    if kind == "gzip":
        return _read_gzip(path, fs=fs, channels=channels, encoding=encoding)
    if kind == "netcdf":
        from geardyn.io._netcdf import read_netcdf

        return read_netcdf(path, fs=fs, channels=channels)
    if kind == "hdf5":
        from geardyn.io._matlab import read_hdf5

        return read_hdf5(path, fs=fs, channels=channels)
    if kind == "mat5":
        from geardyn.io._matlab import read_mat5

        return read_mat5(path, fs=fs, channels=channels)
    if kind == "wav":
        from geardyn.io._wav import read_wav

        return read_wav(path, fs=fs, channels=channels)
    if kind == "binary":
        raise GearDesignError(
            f"{path.name} is a binary file of a format geardyn does not read: the formats are "
            f"{', '.join(FORMATS)}"
        )
    from geardyn.io._table import read_table

    recording = read_table(path, compressed=False, fs=fs, encoding=encoding)
    return _keep(recording, channels)


def _read_gzip(path: Path, *, fs, channels, encoding) -> Recording:
    import gzip

    try:
        with gzip.open(path, "rb") as handle:
            inner = handle.read(4096)
    except (OSError, EOFError) as exc:
        raise GearDesignError(f"{path.name} is not a readable gzip file: {exc}") from None
    if b"\x00" in inner:
        raise GearDesignError(
            f"{path.name}: a gzipped binary file; only text tables are read compressed: "
            "decompress it first (gunzip)"
        )
    from geardyn.io._table import read_table

    return _keep(read_table(path, compressed=True, fs=fs, encoding=encoding), channels)


def _keep(recording: Recording, channels) -> Recording:
    if channels is None:
        return recording
    chosen = recording.select(channels)
    from dataclasses import replace

    return replace(recording, data={n: recording.data[n] for n in chosen},
                   units={n: recording.units.get(n, "") for n in chosen})


def read_signal(
    path: str | Path, *, fs: float | None = None, column: str | int | None = None,
    encoding: str = "utf-8-sig",
) -> SignalRecord:
    """Read one signal of a file.

    Parameters
    ----------
    path : str or Path
        The file (any format of :func:`read_recording`).
    fs : float, optional
        Sampling rate [Hz], as in :func:`read_recording`.
    column : str or int, optional
        A channel name or index; default the file's main signal (NetCDF ``signal``
        attribute), else its first channel.
    encoding : str
        Text encoding of a delimited file.

    Returns
    -------
    SignalRecord
        The other channels of the same length are its ``companions``.

    Examples
    --------
    >>> import numpy as np, tempfile, pathlib
    >>> from geardyn.io import read_signal, write_signal
    >>> path = write_signal(pathlib.Path(tempfile.mkdtemp()) / "s.nc", np.ones(8), 1000.0,
    ...                     companions={"force": (2 * np.ones(8), "N")})
    >>> rec = read_signal(path)
    >>> rec.name, rec.units, rec.fs, sorted(rec.companions)
    ('acceleration', 'm/s^2', 1000.0, ['force'])
    """
    recording = read_recording(path, fs=fs, encoding=encoding)
    if column is None:
        column = recording.main if recording.main in recording else recording.names[0]
    return recording.channel(column)
