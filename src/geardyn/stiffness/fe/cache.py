"""Disk cache of FE influence tables, keyed by a content hash of everything they depend on.

Folder: ``$GEARDYN_CACHE_DIR`` if set, else the user cache folder (``$XDG_CACHE_HOME/geardyn``
or ``~/.cache/geardyn`` on Linux, ``~/Library/Caches/geardyn`` on macOS, ``%LOCALAPPDATA%/
geardyn/Cache`` on Windows), subfolder ``fe``. One ``.npz`` file per table, written atomically
(temporary file, then rename). An entry is trusted only if it loads, carries the same key and
model version, and has the expected shapes with finite values where finite values are due;
anything else is deleted and rebuilt.

Several processes (the workers of a dataset) asking for the same table build it once: the
builder holds an exclusive lock on ``<key>.lock`` beside the entry (``fcntl.flock``, released
by the system if the process dies); the others wait on that lock and then read the entry.
Where locking is unavailable (no ``fcntl``, a folder that is not writable) each builds its own.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

__all__ = ["CACHE_ENV", "FE_MODEL_VERSION", "build_lock", "cache_dir", "cache_info",
           "clear_cache", "load_entry", "store_entry", "table_key"]

CACHE_ENV = "GEARDYN_CACHE_DIR"
#: Bumped whenever a change of the FE code changes its numbers: old entries become stale.
FE_MODEL_VERSION = "fe-2"


def cache_dir() -> Path:
    """The folder of the FE cache (created on first write)."""
    root = os.environ.get(CACHE_ENV)
    if root:
        return Path(root).expanduser() / "fe"
    if sys.platform == "win32":
        base = Path(os.environ.get("LOCALAPPDATA", Path.home() / "AppData" / "Local"))
        return base / "geardyn" / "Cache" / "fe"
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches" / "geardyn" / "fe"
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "geardyn" / "fe"


def _gear_record(gear) -> dict:
    mat = gear.material
    return {"teeth": gear.teeth, "module": repr(gear.module), "face_width": repr(gear.face_width),
            "pressure_angle_deg": repr(gear.pressure_angle_deg),
            "profile_shift": repr(gear.profile_shift), "addendum_coef": repr(gear.addendum_coef),
            "dedendum_coef": repr(gear.dedendum_coef),
            "tip_radius_coef": repr(gear.tip_radius_coef), "bore": repr(gear.rim_radius),
            "E": repr(mat.youngs_modulus), "nu": repr(mat.poisson_ratio)}


def table_key(gear, radii, teeth, elasticity, faults, options, driving, center) -> str:
    """SHA-256 of the model version, geometry, material, bore, loads, faults and mesh."""
    from dataclasses import asdict

    from geardyn.faults import format_fault

    record = {
        "version": FE_MODEL_VERSION,
        "gear": _gear_record(gear),
        "radii": [repr(float(r)) for r in np.asarray(radii, float).ravel()],
        "teeth": [int(t) for t in teeth],
        "elasticity": elasticity,
        "faults": sorted(format_fault(f) for f in faults),
        "mesh": {k: repr(v) for k, v in asdict(options).items()},
        "driving": bool(driving),
        "center": int(center),
    }
    text = json.dumps(record, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _path(key: str) -> Path:
    return cache_dir() / f"{key}.npz"


def load_entry(key: str, check) -> dict | None:
    """The stored arrays for ``key``, or None (missing, corrupt or stale entries are removed).

    ``check(arrays) -> bool`` validates shapes and values; a False deletes the entry.
    """
    path = _path(key)
    if not path.exists():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {name: data[name] for name in data.files}
        ok = (str(arrays.pop("key")) == key and str(arrays.pop("version")) == FE_MODEL_VERSION
              and check(arrays))
    except Exception:  # unreadable, truncated, wrong format: never trusted
        ok = False
    if not ok:
        path.unlink(missing_ok=True)
        return None
    return arrays


def store_entry(key: str, arrays: dict) -> Path | None:
    """Write the arrays atomically; returns the path (None if the folder is not writable)."""
    folder = cache_dir()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        handle, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
        with os.fdopen(handle, "wb") as stream:
            np.savez(stream, key=np.array(key), version=np.array(FE_MODEL_VERSION), **arrays)
        os.replace(tmp, _path(key))
    except OSError:
        return None
    return _path(key)


@contextmanager
def build_lock(key: str) -> Iterator[None]:
    """Hold the exclusive build lock of ``key`` (blocks while another process builds it).

    The caller re-reads the entry inside the lock: whoever waited finds it built.
    """
    try:
        import fcntl
    except ImportError:  # Windows: no advisory locks here, each process builds its own
        yield
        return
    folder = cache_dir()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        handle = os.open(folder / f"{key}.lock", os.O_CREAT | os.O_RDWR, 0o644)
    except OSError:
        yield
        return
    try:
        fcntl.flock(handle, fcntl.LOCK_EX)
        yield
    finally:
        os.close(handle)  # releases the lock


def cache_info() -> dict:
    """Folder, number of entries and their total size [bytes]."""
    folder = cache_dir()
    files = sorted(folder.glob("*.npz")) if folder.exists() else []
    return {"path": str(folder), "entries": len(files),
            "bytes": int(sum(f.stat().st_size for f in files))}


def clear_cache() -> int:
    """Delete every FE cache entry (and leftover temporary files); returns how many entries."""
    folder = cache_dir()
    if not folder.exists():
        return 0
    count = 0
    for f in [*folder.glob("*.npz"), *folder.glob("*.tmp"), *folder.glob("*.lock")]:
        count += f.suffix == ".npz"
        f.unlink(missing_ok=True)
    return count
