"""numba's on-disk cache of geardyn's kernels, dropped whenever any kernel source changes.

numba keys a cached function on its own file's time stamp only. A kernel that inlines a
function of another module (``dynamics._integrate`` and ``dynamics.steady_state`` inline
``dynamics._kernels``) therefore stays cached as it was compiled when only that other module
changes: an editable install after a ``git pull``, or an upgrade that leaves the caller's file
alone, would run stale machine code. ``refresh`` (called by ``import geardyn``, before any
kernel is compiled or loaded) hashes all kernel sources together and, when the hash differs
from the one recorded beside their cache, removes their cache files, so every kernel is
compiled again from the sources as they are.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

# every module with numba kernels (tests/test_kernel_cache.py checks that none is missing)
KERNEL_SOURCES = ("dynamics/_kernels.py", "dynamics/_integrate.py", "dynamics/_filters.py",
                  "dynamics/steady_state.py", "signals/indicators.py", "signals/tsa.py")
STAMP = "kernel-sources.sha256"  # in the package's own __pycache__


def sources_hash(root: Path) -> str:
    """SHA-256 of the kernel sources under the package folder ``root``, in a fixed order."""
    digest = hashlib.sha256()
    for name in KERNEL_SOURCES:
        digest.update(name.encode())
        digest.update((root / name).read_bytes())
    return digest.hexdigest()


def refresh(root: Path) -> bool:
    """Remove the kernels' cache files under ``root`` if the sources changed since they were
    recorded; True when it removed them (or found none recorded).

    numba writes the cache beside each source (``__pycache__``); where that folder cannot be
    written numba uses its own user-wide folder, which this leaves alone, and nothing is
    recorded (an installed, read-only package does not change under its cache).
    """
    try:
        current = sources_hash(root)
        stamp = root / "__pycache__" / STAMP
        if stamp.is_file() and stamp.read_text() == current:
            return False
        for name in KERNEL_SOURCES:
            source = root / name
            for cached in source.parent.glob(f"__pycache__/{source.stem}.*.nb[ic]"):
                cached.unlink(missing_ok=True)
        stamp.parent.mkdir(exist_ok=True)
        stamp.write_text(current)
    except OSError:  # a read-only install, or sources shipped without these files
        return False
    return True
