"""The kernels' cache is dropped when any kernel source changes (``geardyn._kernel_cache``)."""

from __future__ import annotations

import shutil
from pathlib import Path

import geardyn
from geardyn import _kernel_cache

PACKAGE = Path(geardyn.__file__).resolve().parent


def test_every_module_with_kernels_is_listed():
    with_kernels = {str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py")
                    if "@njit" in p.read_text()}
    assert with_kernels == set(_kernel_cache.KERNEL_SOURCES)


def _copy_sources(tmp_path: Path) -> Path:
    root = tmp_path / "geardyn"
    for name in _kernel_cache.KERNEL_SOURCES:
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(PACKAGE / name, root / name)
    return root


def _cache_file(root: Path, name: str, function: str) -> Path:
    source = root / name
    path = source.parent / "__pycache__" / f"{source.stem}.{function}-10.py311.nbi"
    path.parent.mkdir(exist_ok=True)
    path.write_text("cached")
    return path


def test_a_change_in_one_kernel_source_drops_the_cache_of_all(tmp_path):
    root = _copy_sources(tmp_path)
    assert _kernel_cache.refresh(root)  # nothing recorded yet: start clean, record
    caller = _cache_file(root, "dynamics/_integrate.py", "integrate_events")
    other = _cache_file(root, "signals/tsa.py", "_one_pole")
    unrelated = root / "dynamics" / "__pycache__" / "model.cpython-311.pyc"
    unrelated.write_text("bytecode")
    assert not _kernel_cache.refresh(root)  # unchanged sources: the cache stays
    assert caller.exists() and other.exists()
    # the callee changes, the caller's file does not: numba alone would keep the caller's code
    kernels = root / "dynamics" / "_kernels.py"
    kernels.write_text(kernels.read_text() + "\n# changed\n")
    assert _kernel_cache.refresh(root)
    assert not caller.exists() and not other.exists()
    assert unrelated.exists()  # only numba's files go
    assert not _kernel_cache.refresh(root)  # the new sources are recorded


def test_an_unwritable_or_incomplete_package_is_left_alone(tmp_path):
    root = _copy_sources(tmp_path)
    (root / "signals" / "tsa.py").unlink()
    assert not _kernel_cache.refresh(root)  # no error at import, nothing removed
