"""geardyn signal files: write a simulated signal with its metadata as NetCDF-3, and read it back.

The format is NetCDF-3 (classic), with CF-style attributes. Why: it is one self-describing,
open, binary format that every user of geardyn already has a reader for, with no extra package:

- MATLAB: ``ncread("healthy.nc", "acceleration")``, ``ncreadatt("healthy.nc", "/", "fs")``
  (built in since R2008b, no toolbox);
- Python/numpy: ``scipy.io.netcdf_file("healthy.nc", mmap=False).variables["acceleration"][:]``;
- pandas/xarray: ``xarray.open_dataset("healthy.nc").to_dataframe()``;
- and R, Julia, ncdump, Panoply... Float64 data is stored exactly.

A file holds one record: the coordinate ``time`` [s] and the main signal (by default
``acceleration`` [m/s^2], named by the global attribute ``signal``) plus optional companion series
(mesh force, transmission error...). Global attributes: ``fs`` [Hz], ``case``,
``shaft_frequency_hz``, ``mesh_frequency_hz``, ``pinion_teeth``, ``geardyn_version``, and
``config_toml`` (the full config text) -- every parameter needed to reproduce or analyse it.

It is written through xarray's scipy engine, so geardyn needs no netCDF4 package (h5py, a
dependency for MATLAB v7.3 files, is not used for writing).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._validate import require_finite_array, require_positive
from geardyn.io import _rate
from geardyn.io._record import Recording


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

    Examples
    --------
    >>> import numpy as np, tempfile, pathlib
    >>> from geardyn.io import read_signal, write_signal
    >>> path = write_signal(pathlib.Path(tempfile.mkdtemp()) / "healthy", np.zeros(4), 51200.0,
    ...                     case="healthy", attrs={"shaft_frequency_hz": 30.0})
    >>> path.name, read_signal(path).attrs["shaft_frequency_hz"]
    ('healthy.nc', 30.0)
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
    """Write ``time,<name>`` columns as CSV (for spreadsheets; the metadata is not kept).

    Parameters
    ----------
    path : str or Path
        Output file.
    values : array_like, shape (n,)
        The signal.
    fs : float
        Sampling rate [Hz].
    name : str
        Column name of the signal.
    time_start : float
        Time of the first sample [s].

    Returns
    -------
    Path
        The file written.

    Examples
    --------
    >>> import numpy as np, tempfile, pathlib
    >>> from geardyn.io import write_signal_csv
    >>> path = write_signal_csv(pathlib.Path(tempfile.mkdtemp()) / "s.csv", [1.0, 2.0], 1000.0)
    >>> path.read_text().splitlines()
    ['time,acceleration', '0,1', '0.001,2']
    """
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




def read_netcdf(path: Path, *, fs: float | None, channels) -> Recording:
    """Every 1-D variable along the time axis of a NetCDF-3 file as a channel."""
    import xarray as xr

    source = path.name
    try:
        ds = xr.open_dataset(path, engine="scipy")
        with ds:
            ds = ds.load()
    except Exception as exc:  # noqa: BLE001 - truncated files raise IndexError, ValueError...
        raise GearDesignError(
            f"{source} is not a readable NetCDF-3 file (truncated or damaged? "
            f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}): "
            "write it again or check that the copy is complete"
        ) from None
    attrs = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in ds.attrs.items()}
    series = {str(v): ds[v] for v in ds.data_vars if ds[v].ndim == 1}
    if not series:
        raise GearDesignError(f"{source} holds no 1-D variable to analyse")
    data = {name: np.asarray(var.values) for name, var in series.items()}
    units = {name: str(var.attrs.get("units", "")) for name, var in series.items()}
    probe = Recording(path, "NetCDF-3", float("nan"), "", data, units)
    chosen = probe.select(channels)
    stated, how, tolerance = None, "no fs attribute, no time coordinate", 0.0
    bad_attribute = None
    if "fs" in attrs:
        try:
            stated, how = _rate.parse_rate(attrs["fs"], source, "the fs attribute"), "fs attribute"
        except GearDesignError as exc:
            bad_attribute = exc
    time_start = float(attrs.get("time_start", 0.0)) if _is_number(attrs.get("time_start")) \
        else 0.0
    if "time" in ds.coords and ds["time"].size >= 2:
        rate = _rate.rate_from_time(ds["time"].values, source, "time")
        time_start = rate.start
        if stated is None and rate.uniform:
            stated, how, tolerance = rate.fs, "time coordinate", rate.uncertainty_hz
        elif stated is None and fs is None:
            raise GearDesignError(_rate.nonuniform_message(rate, source, "time"))
    if bad_attribute is not None and stated is None and fs is None:
        raise bad_attribute
    fs_value, fs_source = _rate.resolve(fs, stated, how, source, tolerance_hz=tolerance)
    main = attrs.get("signal") if attrs.get("signal") in chosen else None
    return Recording(path, "NetCDF-3", fs_value, fs_source, {n: data[n] for n in chosen},
                     {n: units[n] for n in chosen}, attrs, time_start, main)


def _is_number(value) -> bool:
    try:
        float(value)
    except (TypeError, ValueError):
        return False
    return True
