"""The Zarr store of a dataset: layout, creation, resume bookkeeping and the single writer.

Layout (``xarray.open_zarr(path)``)::

    dims      sample, time
    coords    sample, time [s], and one label column per sample parameter (case, fault fields,
              speed, torque, friction, snr_db, replicate, combination)
    data      <signal> (sample, time)    chunked (1, n_time): one chunk file per sample and signal
              <indicator> (sample,)      NaN until the sample is done
              status (sample,) int8      0 = pending, 1 = done, 2 = failed
              error (sample,) str        the failure message of a failed sample
    attrs     spec_toml, spec_hash, base_system_json (every GearSystem parameter), geardyn_version,
              created_utc, title

Why it cannot lose or corrupt data: only the parent process writes (workers return arrays), so no
two writers ever share a chunk; zarr's local store writes every chunk file atomically (temporary
file + rename), so a kill -9 leaves each chunk either old or new; a sample's signals and indicators
are written before its ``status`` chunk (status chunks are batched, at most one second behind),
so a sample interrupted mid-write is still pending and is simply recomputed; the empty store is
created under a temporary name and renamed into place, so a half-created store never exists; a
lock (``flock``) keeps a second run from writing the same store at the same time.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import shutil
import time
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

import numpy as np

from geardyn._errors import GearDesignError
from geardyn.datasets.plan import Plan
from geardyn.datasets.spec import AXES, SIGNALS, SweepSpec

__all__ = ["PENDING", "DONE", "FAILED", "ERROR_WIDTH", "StoreLock", "StoreWriter",
           "create_or_resume", "first_failure", "read_status"]

PENDING, DONE, FAILED = 0, 1, 2
#: Characters kept of a failure message (strings are fixed-width: see _quiet_zarr).
ERROR_WIDTH = 240
#: Samples per chunk of the per-sample scalars (indicators, status, error): rewritten whole from
#: memory by the single writer, so their size only trades file count against rewrite cost.
SCALAR_CHUNK = 256

_UNITS = {**SIGNALS, **{k: u for k, (_, u) in AXES.items()}, "time": "s"}


def n_time(spec: SweepSpec) -> int:
    """Number of samples in each stored signal."""
    return int(round(spec.duration * spec.fs))


def _signal_units(spec: SweepSpec, name: str) -> str:
    """A stored signal's unit; the sensor signal's is scaled by the chain's sensitivity (the
    per-sample label column when that is an axis)."""
    units = SIGNALS[name]
    if name != "acceleration":
        return units
    if "chain.sensor.sensitivity" in spec.axes:
        return f"chain.sensor.sensitivity x {units}"
    sensitivity = spec.base.get("chain", {}).get("sensor", {}).get("sensitivity", 1.0)
    return units if sensitivity == 1.0 else f"{sensitivity:g} x {units}"


def _attributes(plan: Plan) -> dict[str, Any]:
    """The store's own attributes (its spec, base system, version and conventions)."""
    from geardyn import __version__

    spec = plan.spec
    return dict(
        title=spec.name,
        spec_toml=spec.to_toml(),
        spec_hash=spec.hash,
        # The resolved base system, so that the data stay interpretable when the defaults of
        # reference_system() change in a later geardyn.
        base_system_json=json.dumps(plan.base_system, sort_keys=True),
        geardyn_version=__version__,
        created_utc=_dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        conventions="status: 0 pending, 1 done, 2 failed; samples of one combination share the "
                    "noise-free simulation and differ only in noise (group splits by combination)",
    )


_Variable = tuple[str, tuple[str, ...], str, tuple[int, ...], dict[str, Any]]


def _variables(plan: Plan) -> list[_Variable]:
    """The data variables, unwritten: (name, dims, dtype, chunks, attributes) each."""
    spec, nt = plan.spec, n_time(plan.spec)
    out: list[_Variable] = [
        (name, ("sample", "time"), spec.dtype, (1, nt), {"units": _signal_units(spec, name)})
        for name in spec.signals]
    out += [(name, ("sample",), "float64", (SCALAR_CHUNK,), {"long_name": name})
            for name in spec.indicators]
    out.append(("status", ("sample",), "int8", (SCALAR_CHUNK,),
                {"flag_values": [PENDING, DONE, FAILED], "flag_meanings": "pending done failed"}))
    out.append(("error", ("sample",), f"<U{ERROR_WIDTH}", (SCALAR_CHUNK,),
                {"long_name": f"failure message of a failed sample (first {ERROR_WIDTH} "
                              "characters)"}))  # "" = no error
    return out


_Coordinate = tuple[str, tuple[str, ...], np.ndarray, dict[str, Any]]


def _coordinates(plan: Plan) -> list[_Coordinate]:
    """The coordinates, with their values: (name, dims, values, attributes) each."""
    spec, n = plan.spec, plan.n_samples
    out: list[_Coordinate] = [
        ("sample", ("sample",), np.arange(n), {}),
        ("time", ("time",), np.arange(n_time(spec)) / spec.fs, {"units": "s"})]
    out += [(name, ("sample",), column, {"units": _UNITS[name]} if name in _UNITS else {})
            for name, column in plan.coords.items()]
    return out


def _template(plan: Plan):
    """The empty store as an xarray Dataset and its encoding (the way of writing it that
    ``_write_empty`` reproduces without xarray; tests/datasets/test_store.py compares them)."""
    import dask.array as da
    import xarray as xr

    n = plan.n_samples
    data: dict[str, tuple] = {}
    # Dask placeholders: with compute=False nothing but metadata and coordinates is written, and
    # unwritten chunks read as the fill value (NaN, status 0 = pending, error "").
    for name, dims, dtype, chunks, attrs in _variables(plan):
        if name == "error":
            data[name] = (dims, np.full(n, "", dtype=dtype), attrs)
        elif name == "status":
            data[name] = (dims, da.zeros(n, dtype=np.int8, chunks=chunks), attrs)
        else:
            shape = (n,) + chunks[1:]
            data[name] = (dims, da.full(shape, np.nan, dtype=dtype, chunks=chunks), attrs)
    coords = {name: (dims, values, attrs) for name, dims, values, attrs in _coordinates(plan)}
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(_attributes(plan))
    encoding = {name: {"chunks": chunks} for name, _, _, chunks, _ in _variables(plan)}
    return ds, encoding


def _write_empty_xarray(plan: Plan, path: Path) -> None:
    """The empty store written by xarray (dask placeholders, ``compute=False``)."""
    ds, encoding = _template(plan)
    with _quiet_zarr():
        ds.to_zarr(str(path), mode="w-", compute=False, encoding=encoding, consolidated=True)


def _zarr_v3() -> bool:
    import zarr

    return int(zarr.__version__.split(".")[0]) >= 3 and zarr.config.get(
        "default_zarr_format") == 3


def _write_empty(plan: Plan, path: Path) -> None:
    """The empty store, written with zarr alone: the same metadata and chunks as
    :func:`_write_empty_xarray` writes (the array JSON, attributes and coordinate chunks are
    compared byte for byte in tests/datasets/test_store.py), without importing xarray, pandas
    and dask (about 1 s of the start-up of a dataset on this 2-core machine, 0.2 s instead).

    The xarray conventions written: ``dimension_names``; the data variables' ``coordinates``
    attribute (the label columns, sorted); the ``_FillValue`` attribute of float arrays (NaN as
    base64 little-endian float64) beside zarr's own fill value (NaN, 0, "").
    """
    import base64

    import zarr

    if not _zarr_v3():  # zarr 2 or a v2 default: xarray knows that format's conventions
        _write_empty_xarray(plan, path)
        return
    nan = base64.b64encode(np.array(np.nan, dtype="<f8").tobytes()).decode()
    labels = " ".join(sorted(plan.coords))

    def create(name, dims, dtype, shape, chunks, attrs, values=None):
        dtype = np.dtype(dtype)
        attrs = dict(attrs)
        fill: Any = 0
        if dtype.kind == "f":
            fill = np.nan
            attrs["_FillValue"] = nan
        elif dtype.kind == "U":
            fill = ""
        array = group.create_array(name, shape=shape, dtype=dtype, chunks=chunks,
                                   fill_value=fill, attributes=attrs, dimension_names=dims)
        if values is not None:
            array[...] = values

    with _quiet_zarr():
        group = zarr.open_group(str(path), mode="w-", zarr_format=3)
        n = plan.n_samples
        for name, dims, dtype, chunks, attrs in _variables(plan):
            shape = (n,) + chunks[1:]
            create(name, dims, dtype, shape, chunks, {**attrs, "coordinates": labels})
        for name, dims, values, attrs in _coordinates(plan):
            create(name, dims, values.dtype, values.shape, "auto", attrs, values)
        group.attrs.update(_attributes(plan))
        zarr.consolidate_metadata(str(path))


class _quiet_zarr(warnings.catch_warnings):
    """Silence zarr's notes on fixed-width strings and consolidated metadata.

    Labels and errors are fixed-width unicode, which zarr 3 stores with a data type not yet in
    the v3 spec (zarr-python and xarray read it); variable-length strings come back as numpy's
    StringDType, which breaks ``Dataset.where``. Consolidated metadata (not in the v3 spec
    either) lets ``xarray.open_zarr`` open the store in one read.
    """

    def __enter__(self):
        super().__enter__()
        warnings.filterwarnings("ignore", message="Consolidated metadata", category=UserWarning)
        warnings.filterwarnings("ignore", message=".*does not have a Zarr V3 specification")
        return self


def _open_group(path: Path, mode: Literal["r", "r+", "a", "w", "w-"]):
    import zarr

    with _quiet_zarr():
        return zarr.open_group(str(path), mode=mode)


def create_or_resume(plan: Plan, path: str | Path) -> Path:
    """Create the empty store for ``plan`` at ``path``, or check that an existing one matches.

    Raises
    ------
    GearDesignError
        If ``path`` exists but is not a geardyn dataset, or was written by a different spec.
    """
    path = Path(path)
    spec = plan.spec
    if path.exists():
        try:
            attrs = dict(_open_group(path, "r").attrs)
        except Exception as exc:  # noqa: BLE001 - any unreadable store gets the same message
            raise GearDesignError(f"--out {str(path)!r} exists and is not a readable Zarr store "
                                  f"({type(exc).__name__}); choose another path") from None
        if "spec_hash" not in attrs:
            raise GearDesignError(f"--out {str(path)!r} exists and is not a geardyn dataset; "
                                  "choose another path")
        if attrs["spec_hash"] != spec.hash and not _same_meaning(attrs, plan):
            raise GearDesignError(
                f"--out {str(path)!r} was written by a different spec (spec hash "
                f"{attrs['spec_hash'][:12]} there, {spec.hash[:12]} now; changed: "
                f"{_changed_keys(attrs.get('spec_toml', ''), spec)}); resume needs the same spec: "
                "restore it, or write to a new --out"
            )
        return path
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.creating-{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)
    _write_empty(plan, tmp)
    try:
        os.rename(tmp, path)
    except OSError:  # another run created it meanwhile: check that one instead
        shutil.rmtree(tmp, ignore_errors=True)
        return create_or_resume(plan, path)
    return path


def _meaning(spec: SweepSpec, base_system: Any) -> str:
    """A spec as what it means: the resolved base system (every GearSystem value) instead of the
    tables that override the reference rig, and the stiffness options with their defaults."""
    import dataclasses

    from geardyn.datasets.spec import _BASE_TABLES
    from geardyn.scenario import StiffnessOptions

    tables = spec.to_dict()
    base = {k: tables.pop(k) for k in _BASE_TABLES if k in tables}
    stiffness = dataclasses.asdict(StiffnessOptions(**base.get("stiffness", {})))
    return json.dumps({**tables, "stiffness": stiffness, "base_system": base_system},
                      sort_keys=True, allow_nan=True)


def _same_meaning(attrs: Mapping[str, Any], plan: Plan) -> bool:
    """Whether the store's spec and ``plan``'s differ only in how they are written: a default
    written out (``mesh_damping_ratio = 0.07``), a value in another notation, an override equal
    to the reference rig's. Compared through the resolved system, never the text."""
    import tomllib

    from geardyn.datasets.spec import parse_spec

    try:
        old = parse_spec(tomllib.loads(attrs.get("spec_toml", "")), source="the stored spec")
        stored_system = json.loads(attrs["base_system_json"])
    except (GearDesignError, KeyError, TypeError, ValueError):
        return False  # unreadable or from an older geardyn: compared by hash only
    now = json.loads(json.dumps(plan.base_system, sort_keys=True))  # tuples as lists, as stored
    return _meaning(old, stored_system) == _meaning(plan.spec, now)


def _changed_keys(old_toml: str, spec: SweepSpec) -> str:
    """Key paths whose values differ between the stored spec and ``spec``."""
    import tomllib

    try:
        old = tomllib.loads(old_toml)
    except tomllib.TOMLDecodeError:
        return "stored spec unreadable"

    def flat(d, prefix=""):
        out = {}
        for k, v in d.items():
            key = f"{prefix}{k}"
            if isinstance(v, dict):
                out.update(flat(v, key + "."))
            elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
                for i, x in enumerate(v):
                    out.update(flat(x, f"{key}[{i}]."))
            else:
                out[key] = v
        return out

    a, b = flat(old), flat(spec.to_dict())
    keys = sorted(k for k in a.keys() | b.keys() if a.get(k) != b.get(k))
    return ", ".join(keys[:8]) + (" ..." if len(keys) > 8 else "") if keys else "formatting only"


class StoreLock:
    """An exclusive lock on a store for one run: a second concurrent run would be a second
    writer. ``flock`` is released by the kernel when its process dies, so a killed run never
    leaves a stale lock. (No-op where ``fcntl`` does not exist.)"""

    def __init__(self, path: str | Path):
        self.path = Path(path) / ".geardyn-lock"
        self.fd: int | None = None

    def __enter__(self):
        try:
            import fcntl
        except ImportError:  # pragma: no cover - Windows
            return self
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
            os.close(fd)
            raise GearDesignError(f"--out {str(self.path.parent)!r} is being written by another "
                                  f"run (pid {holder}); wait for it to finish or stop it") from None
        self.fd = fd
        os.ftruncate(fd, 0)
        os.pwrite(fd, str(os.getpid()).encode(), 0)
        return self

    def __exit__(self, *exc):
        if self.fd is not None:
            os.close(self.fd)  # releases the lock
            self.fd = None
        return False


def read_status(path: str | Path) -> np.ndarray:
    """Per-sample status (PENDING, DONE, FAILED) of a store.

    Parameters
    ----------
    path : str or Path
        The Zarr store.

    Returns
    -------
    ndarray of int8, shape (n_samples,)

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({"dataset": {"name": "doc", "duration": 0.1},
    ...                             "cases": [{"label": "healthy"}]})
    >>> _ = datasets.make_dataset(spec, "small.zarr", workers=1, progress=False)
    >>> (datasets.read_status("small.zarr") == datasets.DONE).all()
    np.True_
    """
    return np.asarray(_open_group(Path(path), "r")["status"][:])


def first_failure(path: str | Path) -> tuple[int, str] | None:
    """(index, error message) of the first failed sample of a store, or None if none failed."""
    group = _open_group(Path(path), "r")
    failed = np.flatnonzero(np.asarray(group["status"][:]) == FAILED)
    if not failed.size:
        return None
    return int(failed[0]), str(group["error"][int(failed[0])])


class StoreWriter:
    """The one writer of a store: signals at once, then (batched) indicators and status.

    Signals are written as each result arrives. The per-sample scalars are kept in memory and
    their chunks rewritten whole, at most every ``flush_interval`` seconds and at the end:
    a scalar chunk costs as much to write as a whole signal, and one per indicator per sample
    would make the writer the bottleneck. The status record is always written after the data it
    vouches for, so a kill -9 costs at most the last interval's records (those samples are
    recomputed on resume), never a sample marked done without its data.
    """

    def __init__(self, path: str | Path, spec: SweepSpec, flush_interval: float = 1.0):
        self.spec = spec
        self.group = _open_group(Path(path), "r+")
        self.status = np.asarray(self.group["status"][:])
        self.error = np.asarray(self.group["error"][:])
        self.indicators = {k: np.asarray(self.group[k][:]) for k in spec.indicators}
        # the arrays opened once: a group lookup reads and parses the array's JSON again
        self.arrays = {name: self.group[name] for name in
                       (*spec.signals, *spec.indicators, "error", "status")}
        self.flush_interval = flush_interval
        self._dirty: set[int] = set()
        self._last_flush = time.monotonic()

    def write(self, results) -> None:
        """Write the results of one task (a list of ``SampleResult``)."""
        results = [r for r in results if self.status[r.index] != DONE]
        for r in results:
            if not r.error:
                for name in self.spec.signals:
                    self.arrays[name][r.index, :] = r.signals[name]
        for r in results:
            for name in self.spec.indicators:
                self.indicators[name][r.index] = (np.nan if r.error
                                                  else r.indicators.get(name, np.nan))
            self.error[r.index] = r.error[:ERROR_WIDTH]
            self.status[r.index] = FAILED if r.error else DONE
            self._dirty.add(r.index // SCALAR_CHUNK)
        if time.monotonic() - self._last_flush >= self.flush_interval:
            self.flush()

    def flush(self) -> None:
        """Write the changed scalar chunks: indicators and errors first, the status last."""
        blocks = sorted(self._dirty)
        for name in (*self.spec.indicators, "error", "status"):
            source = {"error": self.error, "status": self.status}.get(name)
            if source is None:
                source = self.indicators[name]
            for b in blocks:
                sl = slice(b * SCALAR_CHUNK, (b + 1) * SCALAR_CHUNK)
                self.arrays[name][sl] = source[sl]
        self._dirty.clear()
        self._last_flush = time.monotonic()
