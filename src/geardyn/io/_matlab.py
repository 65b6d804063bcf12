"""MATLAB files (v4/v5/v7 through scipy.io, v7.3 and any other HDF5 file through h5py), read as
their writers use them: one vector variable per channel (or the columns of a matrix), a header
struct beside it with the rate (``Head_1.SampFreq``) and units, maybe a time vector.

Files that hold a variable name twice (libmatio appends, as in the Gear0 recordings) are read
variable by variable: the last copy that holds data wins -- MATLAB's ``load`` and scipy keep the
last copy, but Gear0 writes an all-zero placeholder first and the data second, and a file written
the other way round must not lose its data to a trailing placeholder.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn.io import _rate
from geardyn.io._record import Recording

_UNIT_NAMES = frozenset({"unit", "units", "yunit", "unitname", "eu", "engunit", "yunits"})
_MIN_SAMPLES = 8  # a numeric vector shorter than this is a parameter, not a channel


def read_mat5(path: Path, *, fs: float | None, channels) -> Recording:
    import scipy.io as sio
    from scipy.io.matlab import varmats_from_mat

    source = path.name
    entries: list[tuple[str, Any]] = []
    try:
        with open(path, "rb") as handle, warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the duplicate-name warning: handled below
            pieces = varmats_from_mat(handle)
            for name, stream in pieces:
                loaded = sio.loadmat(stream, simplify_cells=True)
                entries.append((name, loaded.get(name)))
    except Exception as exc:  # noqa: BLE001 - scipy raises many types for damaged files
        raise GearDesignError(
            f"{source} is not a readable MATLAB v5 file ({type(exc).__name__}: {exc}); if it "
            "was saved with -v7.3 it is HDF5 and read as such: re-save it, or check that it is "
            "complete"
        ) from None
    return build(path, "MATLAB v5", entries, fs=fs, channels=channels)


def read_hdf5(path: Path, *, fs: float | None, channels) -> Recording:
    import h5py

    source = path.name
    notes: list[str] = []
    try:
        with h5py.File(path, "r") as handle:
            is_matlab = any("MATLAB_class" in item.attrs for item in handle.values())
            entries = _hdf5_entries(handle, is_matlab, notes)
            file_attrs = {k: _plain(v) for k, v in handle.attrs.items()}
    except OSError as exc:
        raise GearDesignError(f"{source} is not a readable HDF5 file: {exc}") from None
    fmt = "MATLAB v7.3 (HDF5)" if is_matlab else "HDF5"
    if file_attrs:
        entries.insert(0, ("@file", file_attrs))
    return build(path, fmt, entries, fs=fs, channels=channels, notes=notes)


def _plain(value):
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.size == 1:
        return value.reshape(-1)[0].item() if value.dtype.kind in "fiub" else _plain(
            value.reshape(-1)[0])
    if isinstance(value, np.generic):
        return value.item()
    return value


def _hdf5_entries(group, is_matlab: bool, notes: list[str], prefix: str = "") -> list:
    import h5py

    entries: list[tuple[str, Any]] = []
    for name, item in group.items():
        if name.startswith("#"):  # MATLAB's #refs# / #subsystem#
            continue
        full = prefix + name
        cls = _plain(item.attrs.get("MATLAB_class", b""))
        if isinstance(item, h5py.Group):
            if is_matlab and cls == "struct":
                fields = dict(_hdf5_entries(item, True, notes))
                entries.append((full, fields))
            else:
                entries.extend(_hdf5_entries(item, is_matlab, notes, prefix=full + "/"))
            continue
        if is_matlab and cls == "char":  # uint16 code units
            entries.append((full, "".join(map(chr, np.asarray(item).T.ravel()))))
            continue
        if item.dtype.kind not in "fiub" or item.attrs.get("MATLAB_empty", 0):
            if item.dtype.kind in "SUO":
                entries.append((full, _plain(item[()])))
            else:
                notes.append(f"{full!r} skipped ({cls or item.dtype}: not a numeric array)")
            continue
        value = np.asarray(item)
        if is_matlab:
            value = value.T  # MATLAB writes column-major: h5py sees the dimensions reversed
            if cls == "logical":
                value = value.astype(bool)
        meta = {k: _plain(v) for k, v in item.attrs.items() if not k.startswith("MATLAB_")}
        entries.append((full, value))
        if meta:
            entries.append((full + "@", meta))
    return entries


def _is_data(value) -> bool:
    return isinstance(value, np.ndarray) and value.dtype.kind in "fiub" and value.size >= 2 \
        and np.ptp(value) > 0


def _dedupe(entries: list, notes: list[str]) -> dict[str, Any]:
    chosen: dict[str, Any] = {}
    counts: dict[str, int] = {}
    for name, value in entries:
        counts[name] = counts.get(name, 0) + 1
        if name not in chosen or _is_data(value) or not _is_data(chosen[name]):
            chosen[name] = value
    for name, count in counts.items():
        copies = [v for n, v in entries if n == name]
        if count > 1 and isinstance(chosen[name], np.ndarray) and not all(
                isinstance(c, np.ndarray) and np.array_equal(c, chosen[name]) for c in copies):
            data = [i for i, v in enumerate(copies) if _is_data(v)]
            which = (f"copy {data[-1] + 1} (the last that holds data; "
                     f"{count - len(data)} constant)" if data and len(data) < count
                     else "the last copy")
            notes.append(f"variable {name!r} appears {count} times in the file: {which} is used")
    return chosen


def _digits(name: str) -> str:
    match = re.search(r"(\d+)\D*$", name)
    return match.group(1) if match else ""


def _flatten(prefix: str, struct: dict, out: dict) -> None:
    for field, value in struct.items():
        if isinstance(value, dict):
            _flatten(f"{prefix}{field}.", value, out)
        elif isinstance(value, str) or np.ndim(value) == 0 or np.size(value) == 1:
            out[f"{prefix}{field}"] = _plain(np.asarray(value)) if not isinstance(
                value, str) else value


def _header_rate(fields: dict, label: str, source: str):
    """(rate [Hz], "header X.SampFreq") from a header's fields, or None."""
    for field, value in fields.items():
        folded = _rate.key(field.rsplit(".", 1)[-1])
        if folded in _rate.RATE_NAMES:
            return _rate.parse_rate(value, source, f"{label}{field}"), f"header {label}{field}"
    for field, value in fields.items():
        if _rate.key(field.rsplit(".", 1)[-1]) in _rate.STEP_NAMES:
            step = _rate.parse_rate(value, source, f"{label}{field}", step=True)
            return step, f"header {label}{field} (1 / step)"
    return None


def _header_unit(fields: dict, label: str, notes: list[str]) -> str:
    for field, value in fields.items():
        if _rate.key(field.rsplit(".", 1)[-1]) in _UNIT_NAMES:
            if isinstance(value, str) and value.strip():
                return value.strip()
            notes.append(f"unit not stated as text (header {label}{field} = {value!r}, a code "
                         "this reader does not decode)")
    return ""


def build(path: Path, fmt: str, entries: list, *, fs: float | None, channels,
          notes: Iterable[str] = ()) -> Recording:
    """A :class:`Recording` from a file's variables, in file order (shared by v5 and HDF5)."""
    source = path.name
    notes = list(notes)
    variables = _dedupe(entries, notes)
    attrs: dict[str, Any] = {}
    headers: dict[str, dict] = {}
    candidates: dict[str, np.ndarray] = {}
    owner: dict[str, str] = {}
    for name, value in variables.items():
        if isinstance(value, dict):
            fields: dict[str, Any] = {}
            _flatten("", value, fields)
            base = name[:-1] if name.endswith("@") else name
            headers[base] = fields
            attrs.update({f"{base}.{k}": v for k, v in fields.items()} if base != "@file"
                         else fields)
        elif isinstance(value, (str, int, float, complex, np.generic)):
            attrs[name] = _plain(value)
        elif isinstance(value, np.ndarray) and value.dtype.kind in "fiub":
            array = np.squeeze(value)
            if array.size < _MIN_SAMPLES:
                attrs[name] = _plain(array) if array.size == 1 else array.tolist()
            elif array.ndim == 1:
                candidates[name], owner[name] = array, name
            elif array.ndim == 2:
                series = array if array.shape[0] >= array.shape[1] else array.T
                for j in range(series.shape[1]):
                    candidates[f"{name}[{j}]"], owner[f"{name}[{j}]"] = series[:, j], name
            else:
                notes.append(f"{name!r} skipped: {array.ndim}-D array of shape {array.shape}")
        elif value is not None:
            notes.append(f"{name!r} skipped: {type(value).__name__}")

    time_name = next((n for n in candidates if _rate.time_scale(n.rsplit("/", 1)[-1])
                      is not None), None)
    time_scale = _rate.time_scale(time_name.rsplit("/", 1)[-1]) if time_name else None
    if time_scale is not None and not np.isfinite(time_scale):
        time_scale = 1.0
    data = {n: v for n, v in candidates.items() if n != time_name}
    if not data:
        raise GearDesignError(
            f"{source} ({fmt}) holds no numeric vector of at least {_MIN_SAMPLES} samples to "
            f"analyse; variables: {', '.join(map(repr, variables)) or 'none'}"
        )
    probe = Recording(path, fmt, float("nan"), "", data, {})
    chosen = probe.select(channels)

    # Which header belongs to which channel: the one whose name ends in the same number
    # (Data1 <-> Head_1), else the only one.
    real_headers = {k: v for k, v in headers.items() if k != "@file"}

    def header_for(name: str):
        var = owner[name]
        if var in headers:  # HDF5 dataset attributes
            return var, headers[var]
        same = [h for h in real_headers if _digits(h) and _digits(h) == _digits(var)]
        if len(same) == 1:
            return same[0], real_headers[same[0]]
        if len(real_headers) == 1:
            name0 = next(iter(real_headers))
            return name0, real_headers[name0]
        if "@file" in headers:
            return "", headers["@file"]
        return None, {}

    top_level = {k: v for k, v in attrs.items() if "." not in k}
    rates: dict[str, tuple[float, str]] = {}
    units: dict[str, str] = {}
    for name in chosen:
        label, fields = header_for(name)
        prefix = f"{label}." if label else ""
        found = _header_rate(fields, prefix, source) if fields else None
        found = found or _header_rate(top_level, "", source)
        if found:
            rates[name] = found
        units[name] = _header_unit(fields, prefix, notes) if fields else ""
    stated = {round(r, 6) for r, _ in rates.values()}
    if len(stated) > 1:
        listing = ", ".join(f"{n!r} {r:g} Hz" for n, (r, _) in rates.items())
        raise GearDesignError(
            f"{source}: its channels have different sampling rates ({listing}): choose channels "
            "of one rate with channels= (--channel)"
        )
    if rates and len(rates) < len(chosen):
        missing = [n for n in chosen if n not in rates]
        notes.append(f"no rate of its own for {', '.join(map(repr, missing))}: the others' used")
    stated_rate, how = next(iter(rates.values()), (None, "no rate field in any header"))
    tolerance = 0.0
    time_start = 0.0
    if time_name is not None:
        rate = _rate.rate_from_time(candidates[time_name] * time_scale, source, time_name)
        if not rate.uniform:
            raise GearDesignError(_rate.nonuniform_message(rate, source, time_name))
        time_start = rate.start
        if stated_rate is not None and abs(rate.fs - stated_rate) > rate.uncertainty_hz:
            raise GearDesignError(
                f"{source}: the time vector {time_name!r} ({rate.fs:.8g} Hz) and the {how} "
                f"({stated_rate:.8g} Hz) disagree: correct the file"
            )
        if stated_rate is None:
            stated_rate, how = rate.fs, f"time vector {time_name!r}"
            tolerance = rate.uncertainty_hz
    fs_value, fs_source = _rate.resolve(fs, stated_rate, how, source, tolerance_hz=tolerance)
    lengths = {data[n].size for n in chosen}
    if len(lengths) > 1:
        notes.append("channels differ in length: " + ", ".join(
            f"{n!r} {data[n].size}" for n in chosen))
    return Recording(path, fmt, fs_value, fs_source, {n: data[n] for n in chosen},
                     units, attrs, time_start, None, tuple(notes))
