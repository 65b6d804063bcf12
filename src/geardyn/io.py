"""Signal files: write a simulated signal with its metadata, read it (or a measured one) back.

The format is NetCDF-3 (classic), with CF-style attributes. Why: it is one self-describing,
open, binary format that every user of geardyn already has a reader for, with no extra package:

- MATLAB: ``ncread("healthy.nc", "acceleration")``, ``ncreadatt("healthy.nc", "/", "fs")``
  (built in since R2008b, no toolbox);
- Python/numpy: ``scipy.io.netcdf_file("healthy.nc", mmap=False).variables["acceleration"][:]``;
- pandas/xarray: ``xarray.open_dataset("healthy.nc").to_dataframe()``;
- and R, Julia, ncdump, Panoply... It is written through ``xarray.to_netcdf(engine="scipy")``, so
  geardyn needs neither netCDF4 nor h5py. Float64 data is stored exactly.

A file holds one record: the coordinate ``time`` [s] and the main signal (by default
``acceleration`` [m/s^2], named by the global attribute ``signal``) plus optional companion series
(mesh force, transmission error...). Global attributes: ``fs`` [Hz], ``case``,
``shaft_frequency_hz``, ``mesh_frequency_hz``, ``pinion_teeth``, ``geardyn_version``, and
``config_toml`` (the full config text) -- every parameter needed to reproduce or analyse it.

CSV files (``time`` and signal columns, or signal columns only with ``fs`` given) are read too,
so that measured signals go through the same analysis.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._validate import require_finite_array, require_positive, suggest

__all__ = ["SignalRecord", "read_signal", "write_signal", "write_signal_csv"]

_SUFFIXES = (".nc", ".csv")


@dataclass(frozen=True)
class SignalRecord:
    """A uniformly sampled signal with what is known about it.

    Attributes
    ----------
    values : ndarray, shape (n,)
        The signal.
    fs : float
        Sampling rate [Hz].
    name, units : str
        Name and unit of the signal (``"acceleration"``, ``"m/s^2"``); units ``""`` if unknown.
    attrs : dict
        Metadata read from the file (``case``, ``shaft_frequency_hz``, ``pinion_teeth``...).
    companions : dict
        Other series of the same length in the file, by name.
    """

    values: np.ndarray
    fs: float
    name: str = "signal"
    units: str = ""
    attrs: Mapping[str, Any] = field(default_factory=dict)
    companions: Mapping[str, np.ndarray] = field(default_factory=dict)

    @property
    def time(self) -> np.ndarray:
        """Sample times [s] (from 0, or from the file's first time stamp)."""
        start = float(self.attrs.get("time_start", 0.0))
        return start + np.arange(self.values.size) / self.fs

    @property
    def duration(self) -> float:
        """Length of the record [s]."""
        return self.values.size / self.fs


def write_signal(
    path: str | Path,
    values: np.ndarray,
    fs: float,
    *,
    name: str = "acceleration",
    units: str = "m/s^2",
    long_name: str | None = None,
    case: str = "",
    attrs: Mapping[str, Any] | None = None,
    companions: Mapping[str, tuple[np.ndarray, str]] | None = None,
    time_start: float = 0.0,
) -> Path:
    """Write one signal and its metadata as a NetCDF-3 file (see the module docstring).

    Parameters
    ----------
    path : str or Path
        Output file; ``.nc`` is appended when it has no suffix.
    values : array_like, shape (n,)
        The signal.
    fs : float
        Sampling rate [Hz].
    name, units, long_name : str
        Variable name, unit and description of the signal.
    case : str
        Label of the case (``"healthy"``, ``"crack"``...).
    attrs : Mapping, optional
        More global attributes: str, int, float or bool values (None values are skipped).
    companions : Mapping of name -> (array, units), optional
        Other series with the same time axis (mesh force, transmission error...).
    time_start : float
        Time of the first sample [s] (e.g. the settling time that was discarded).

    Returns
    -------
    Path
        The file written.
    """
    import xarray as xr

    from geardyn import __version__

    values = require_finite_array(name, values, ndim=1)
    fs = require_positive("fs", fs)
    path = Path(path)
    if not path.suffix:
        path = path.with_suffix(".nc")
    time = time_start + np.arange(values.size) / fs
    data_vars = {name: ("time", values, {"units": units, "long_name": long_name or name})}
    for other, (array, unit) in (companions or {}).items():
        array = np.asarray(array)
        if array.shape != values.shape:
            raise GearDesignError(
                f"companion {other!r} must have the signal's shape {values.shape}; "
                f"got {array.shape}"
            )
        if array.dtype == bool:  # NetCDF-3 has no boolean type
            array = array.astype(np.int8)
        data_vars[other] = ("time", array, {"units": unit, "long_name": other})
    meta: dict[str, Any] = {
        "Conventions": "CF-1.8",
        "title": f"geardyn signal: {case}" if case else "geardyn signal",
        "source": f"geardyn {__version__}",
        "geardyn_version": __version__,
        "signal": name,
        "fs": fs,
        "case": case,
        "time_start": float(time_start),
    }
    for key, value in (attrs or {}).items():
        if value is None:
            continue
        if isinstance(value, bool):
            value = int(value)
        if not isinstance(value, (str, int, float, np.integer, np.floating)):
            value = str(value)
        meta[key] = value
    ds = xr.Dataset(
        data_vars,
        coords={"time": ("time", time, {"units": "s", "long_name": "time", "axis": "T"})},
        attrs=meta,
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path, engine="scipy", format="NETCDF3_64BIT")
    return path


def write_signal_csv(
    path: str | Path,
    values: np.ndarray,
    fs: float,
    *,
    name: str = "acceleration",
    time_start: float = 0.0,
) -> Path:
    """Write ``time,<name>`` columns as CSV (for spreadsheets; the metadata is not kept)."""
    values = require_finite_array(name, values, ndim=1)
    fs = require_positive("fs", fs)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    time = time_start + np.arange(values.size) / fs
    np.savetxt(
        path,
        np.column_stack([time, values]),
        delimiter=",",
        header=f"time,{name}",
        comments="",
        fmt=["%.15g", "%.10g"],
    )
    return path


def read_signal(
    path: str | Path, *, fs: float | None = None, column: str | None = None
) -> SignalRecord:
    """Read a signal from a geardyn NetCDF file or a CSV file.

    Parameters
    ----------
    path : str or Path
        ``.nc`` (written by :func:`write_signal`, or any NetCDF-3 file with a time series) or
        ``.csv`` (header row; a ``time``/``t`` column gives fs, else ``fs`` is required).
    fs : float, optional
        Sampling rate [Hz]; overrides the file's, required for a CSV without a time column.
    column : str, optional
        Which variable/column to read; default the file's main signal (NetCDF attribute
        ``signal``), or the first non-time column.

    Raises
    ------
    GearDesignError
        Missing file, unknown suffix or column, non-uniform time, no way to know fs.
    """
    path = Path(path)
    if not path.is_file():
        raise GearDesignError(f"signal file {str(path)!r} does not exist")
    if fs is not None:
        fs = require_positive("fs", fs)
    suffix = path.suffix.lower()
    if suffix == ".csv":
        return _read_csv(path, fs, column)
    if suffix in (".nc", ".cdf", ".netcdf"):
        return _read_netcdf(path, fs, column)
    raise GearDesignError(
        f"signal file suffix must be one of {', '.join(_SUFFIXES)}; "
        f"got {path.suffix!r} ({path.name})"
    )


def _read_netcdf(path: Path, fs: float | None, column: str | None) -> SignalRecord:
    import xarray as xr

    try:
        ds = xr.open_dataset(path, engine="scipy")
    except (OSError, ValueError, TypeError) as exc:
        raise GearDesignError(f"{path.name} is not a readable NetCDF-3 file: {exc}") from None
    with ds:
        ds = ds.load()
    attrs = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in ds.attrs.items()}
    series = [v for v in ds.data_vars if ds[v].ndim == 1]
    name = column or attrs.get("signal") or (series[0] if series else None)
    if name not in ds.data_vars or ds[name].ndim != 1:
        raise GearDesignError(
            f"{path.name}: variable must be one of {', '.join(map(repr, series))}; got {name!r}"
            f"{suggest(str(name), series)}"
        )
    if fs is None:
        fs = attrs.get("fs")
        if fs is None and "time" in ds.coords:
            fs = _fs_from_time(ds["time"].values, path.name)
        if fs is None:
            raise GearDesignError(f"{path.name} has no fs attribute or time coordinate: give --fs")
    fs = float(fs)
    if "time" in ds.coords and ds["time"].size:
        attrs.setdefault("time_start", float(ds["time"].values[0]))
    values = np.asarray(ds[name].values, dtype=float)
    companions = {v: np.asarray(ds[v].values) for v in series if v != name}
    return SignalRecord(values, fs, name, str(ds[name].attrs.get("units", "")), attrs, companions)


def _read_csv(path: Path, fs: float | None, column: str | None) -> SignalRecord:
    with path.open(newline="", encoding="utf-8") as handle:
        header = next(csv.reader(handle), None)
    if not header:
        raise GearDesignError(f"{path.name} is empty")
    header = [h.strip() for h in header]
    if _is_number(header[0]):
        raise GearDesignError(
            f"{path.name}: the first row must name the columns (e.g. time,signal)"
        )
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except ValueError as exc:
        raise GearDesignError(f"{path.name}: not a numeric CSV table: {exc}") from None
    if data.shape[1] != len(header):
        raise GearDesignError(
            f"{path.name}: {len(header)} column names but {data.shape[1]} columns of data"
        )
    lower = [h.lower() for h in header]
    time_names = ("time", "t", "time_s", "time [s]", "t [s]")
    time_col = next((i for i, h in enumerate(lower) if h in time_names), None)
    signal_cols = [h for i, h in enumerate(header) if i != time_col]
    if not signal_cols:
        raise GearDesignError(f"{path.name}: no signal column besides {header[time_col]!r}")
    name = column or signal_cols[0]
    if name not in signal_cols:
        raise GearDesignError(
            f"{path.name}: column must be one of {', '.join(map(repr, signal_cols))}; got {name!r}"
            f"{suggest(name, signal_cols)}"
        )
    attrs: dict[str, Any] = {}
    if fs is None:
        if time_col is None:
            raise GearDesignError(f"{path.name} has no time column: give the sampling rate (--fs)")
        fs = _fs_from_time(data[:, time_col], path.name)
    if time_col is not None and data.shape[0]:
        attrs["time_start"] = float(data[0, time_col])
    values = require_finite_array(f"{path.name} column {name!r}", data[:, header.index(name)])
    companions = {h: data[:, header.index(h)] for h in signal_cols if h != name}
    return SignalRecord(values, float(fs), name, "", attrs, companions)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _fs_from_time(time: np.ndarray, source: str) -> float:
    """Sampling rate from a time column, refusing a non-uniform one (1e-4 relative jitter)."""
    time = np.asarray(time, dtype=float)
    if time.size < 2:
        raise GearDesignError(f"{source}: at least 2 samples are needed to infer fs")
    step = np.diff(time)
    mean = (time[-1] - time[0]) / (time.size - 1)
    if not mean > 0 or np.max(np.abs(step - mean)) > 1e-4 * mean + 1e-12:
        raise GearDesignError(
            f"{source}: the time column must increase uniformly to infer fs; steps range "
            f"{step.min():.6g} to {step.max():.6g} s"
        )
    return 1.0 / mean
