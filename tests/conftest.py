"""Shared test set-up: a non-interactive matplotlib backend and the reference gears."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")

from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

_REPO = Path(__file__).resolve().parents[1]


def _measured_dir() -> Path | None:
    """``../shared/data/measured`` beside the clone (CI), or beside a folder above it (a
    worktree under /work/wt)."""
    for parent in _REPO.parents:
        candidate = parent / "shared" / "data" / "measured"
        if candidate.is_dir():
            return candidate
    return None


@pytest.fixture(scope="session")
def gear0() -> Path:
    """Folder of the two Gear0 channels (public repository penway/Gear0, recorded 2020-10-28;
    see the README there): real MATLAB v5 files with duplicate variable names."""
    root = _measured_dir()
    if root is None or not (root / "gear0" / "Chan12.mat").is_file():
        pytest.skip("measured data ../shared/data/measured/gear0 is absent beside the clone")
    return root / "gear0"


@pytest.fixture(autouse=True, scope="session")
def _fe_cache_in_tmp(tmp_path_factory):
    # FE influence tables are cached on disk: the tests never write to the user's cache
    os.environ["GEARDYN_CACHE_DIR"] = str(tmp_path_factory.mktemp("fe-cache"))
