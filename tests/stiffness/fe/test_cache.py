"""The FE disk cache: hits, relocation, corrupt and stale entries rebuilt, clearing."""

import multiprocessing
import os

import numpy as np
import pytest

from geardyn import Gear
from geardyn.stiffness.fe import FEMeshOptions, cache_dir, cache_info, clear_cache, influence_table
from geardyn.stiffness.fe import cache as fe_cache

COARSE = FEMeshOptions(flank_size=0.12, body_size=2.0, tooth_size=0.5, interior_size=0.2)


@pytest.fixture
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("GEARDYN_CACHE_DIR", str(tmp_path))
    return tmp_path


@pytest.fixture(scope="module")
def gear():
    return Gear(23, 2e-3, 20e-3, bore_radius=10e-3)


def _build(gear):
    return influence_table(gear, [0.022, 0.024], teeth=(0, 1), mesh=COARSE)


def test_second_call_is_served_from_the_cache(own_cache, gear):
    first = _build(gear)
    assert not first.from_cache and cache_info()["entries"] == 1
    assert cache_dir() == own_cache / "fe"
    second = _build(gear)
    assert second.from_cache
    np.testing.assert_array_equal(second.compliance, first.compliance)
    assert second.build_seconds == first.build_seconds


def test_a_different_design_is_a_different_entry(own_cache, gear):
    _build(gear)
    influence_table(Gear(23, 2e-3, 20e-3, bore_radius=12e-3), [0.022, 0.024], teeth=(0, 1),
                    mesh=COARSE)
    assert cache_info()["entries"] == 2


def _only_entry(folder):
    (path,) = (folder / "fe").glob("*.npz")
    return path


def test_corrupt_entry_is_rebuilt_not_trusted(own_cache, gear):
    reference = _build(gear)
    path = _only_entry(own_cache)
    path.write_bytes(path.read_bytes()[:200])  # truncated file
    rebuilt = _build(gear)
    assert not rebuilt.from_cache
    np.testing.assert_allclose(rebuilt.compliance, reference.compliance, rtol=1e-12)
    assert _build(gear).from_cache  # and stored again


def test_stale_or_invalid_entries_are_rebuilt(own_cache, gear):
    reference = _build(gear)
    path = _only_entry(own_cache)
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    key = str(arrays["key"])
    # written by another version of the FE code: stale
    np.savez(path, **{**arrays, "version": np.array("fe-0")})
    assert not _build(gear).from_cache
    # right key and version, but a NaN in the compliance: invalid
    bad = arrays["compliance"].copy()
    bad[0, 0, 0, 0] = np.nan
    np.savez(path, **{**arrays, "compliance": bad})
    table = _build(gear)
    assert not table.from_cache and np.isfinite(table.compliance).all()
    assert fe_cache.load_entry(key, lambda a: True) is not None
    np.testing.assert_allclose(table.compliance, reference.compliance, rtol=1e-12)


def test_clear_cache(own_cache, gear):
    _build(gear)
    assert clear_cache() == 1
    assert cache_info()["entries"] == 0
    assert not _build(gear).from_cache


def test_a_fault_shifted_round_the_gear_is_the_same_entry(own_cache, gear):
    # the table is relative to the faulted tooth: tooth 7 (or the other gear's label) reuses
    # tooth 0's model
    from geardyn import RootCrack

    first = influence_table(gear, [0.022, 0.024], teeth=(0, 1), mesh=COARSE,
                            faults=(RootCrack("pinion", 0),))
    again = influence_table(gear, [0.022, 0.024], teeth=(0, 1), mesh=COARSE,
                            faults=(RootCrack("gear", 7),))
    assert again.from_cache and again.center_tooth == 7 and first.center_tooth == 0
    np.testing.assert_array_equal(again.compliance, first.compliance)


def _build_in_child(queue):
    table = _build(Gear(23, 2e-3, 20e-3, bore_radius=10e-3))
    queue.put((table.from_cache, table.compliance))


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the build lock is fcntl's (POSIX)")
def test_processes_asking_at_once_build_the_table_once(own_cache):
    # a dataset's workers ask for the same design together: one builds, the others wait for
    # the build lock and read the entry it wrote (same numbers, one entry)
    context = multiprocessing.get_context("fork")
    queue = context.Queue()
    children = [context.Process(target=_build_in_child, args=(queue,)) for _ in range(3)]
    for child in children:
        child.start()
    results = [queue.get(timeout=120) for _ in children]
    for child in children:
        child.join(timeout=30)
    assert sorted(from_cache for from_cache, _ in results) == [False, True, True]
    for _, compliance in results[1:]:
        np.testing.assert_array_equal(compliance, results[0][1])
    assert cache_info()["entries"] == 1
