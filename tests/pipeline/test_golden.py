"""Golden tests: the one ``Scenario`` pipeline reproduces what the three copies it replaced
computed (the four seed cases through ``study.run_case``, a noisy case, and a small dataset).

The truth of the refactor is ``tests/data/pipeline_golden_rk4.npz``, written by
``make_golden.py`` on main at commit 4f4d695, before the pipeline was rewritten, with the
integrator of that time (plain RK4, now ``simulate(..., integrator="rk4")``): the seed cases
are run with that integrator against it. ``tests/data/pipeline_golden.npz`` is the same
written with today's default integrator ("events", issue 15: it moved the signals by 6e-3
relative RMS, the RK4 error it removes), against which the default pipeline is checked.
Rewritten again (2026-12-21) when the events kernel began to use fused multiply-adds (issue
15): a round-off change, at most 9e-11 of the value it moved (a seed summary entry, 9678.6)
and 6.8e-12 of a record's peak, with the error against a step/16 reference unchanged to 12
digits (2.6352e-3); the RK4 file still reproduces (that kernel is unchanged).
Rewritten again (2026-12-21) when the default record became the periodic steady state (issue
15, ``simulate(periodic=True)``): the file before is kept as
``tests/data/pipeline_golden_integrated.npz`` and the integrated path (``periodic=False``) still
reproduces it to 1e-14; the default moved the seed cases' signals by at most 5.7e-4 of their
RMS (the transmission error; the sensor signals less), the crack's sideband energies by
<= 0.5 %, and the healthy case's shaft-order sidebands down (5.8e-11 -> 3.8e-11,
8.4e-10 -> 8.3e-11 at h1, h5: numerical zero against the crack's 6.4e-6, 7.8e-5). And once
more for a round-off change of its read-out (the Lagrange weights' order of operations): 8.4e-13
of a signal's peak, 2.9e-11 of the healthy summary's largest entry (M8A of a noise-free healthy
record, which measures numerical noise).

Compiled float results differ by ~1e-14 relative
between CPUs, so values are compared to 1e-11 of each record's peak (HELPERS.md), sums to that
times the number of samples summed.
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
GOLDEN = HERE.parent / "data" / "pipeline_golden.npz"
GOLDEN_RK4 = HERE.parent / "data" / "pipeline_golden_rk4.npz"
GOLDEN_INTEGRATED = HERE.parent / "data" / "pipeline_golden_integrated.npz"
RTOL = 1e-11

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")


def _maker():
    spec = importlib.util.spec_from_file_location("make_golden", HERE / "make_golden.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _compare(now: dict, golden) -> None:
    names = [k for k in golden.files if k.split("/")[0] in {k2.split("/")[0] for k2 in now}]
    assert sorted(now) == sorted(names)
    for name in names:
        want, got = golden[name], now[name]
        if want.dtype.kind in "US":
            assert list(got) == list(want), name
            continue
        assert got.shape == want.shape, name
        base = name.rsplit("_sum", 1)[0] if name.endswith(("_sum", "_sumsq")) else name
        peak = float(np.max(np.abs(golden[base]))) if base in golden.files else 0.0
        if name.endswith("_sumsq"):
            scale = peak**2 * golden[base].shape[-1] * 8  # 8 = STRIDE: the whole record's length
        elif name.endswith("_sum"):
            scale = peak * golden[base].shape[-1] * 8
        else:
            scale = np.maximum(np.max(np.abs(want), axis=-1, keepdims=True), 1e-300)
        finite = np.isfinite(want)
        assert np.array_equal(finite, np.isfinite(got)), name
        err = np.abs(np.where(finite, got, 0.0) - np.where(finite, want, 0.0))
        assert np.all(err <= RTOL * scale), f"{name}: max error {err.max():.3g}"


def test_seed_cases_are_unchanged():
    maker = _maker()
    with np.load(GOLDEN) as golden:
        _compare(maker.study_arrays(), golden)


def test_small_dataset_is_unchanged():
    maker = _maker()
    with np.load(GOLDEN) as golden:
        _compare(maker.dataset_arrays(), golden)


def test_rk4_path_reproduces_the_pipeline_before_scenario(monkeypatch):
    import sys

    simulate_module = sys.modules["geardyn.dynamics.simulate"]
    # every simulate call of the pipeline (study.run_case -> Scenario -> simulate) with RK4,
    # integrated throughout as then
    monkeypatch.setitem(simulate_module.simulate.__kwdefaults__, "integrator", "rk4")
    monkeypatch.setitem(simulate_module.simulate.__kwdefaults__, "periodic", False)
    maker = _maker()
    with np.load(GOLDEN_RK4) as golden:
        _compare(maker.study_arrays(), golden)


def test_integrated_path_reproduces_the_default_before_the_steady_state(monkeypatch):
    import sys

    simulate_module = sys.modules["geardyn.dynamics.simulate"]
    monkeypatch.setitem(simulate_module.simulate.__kwdefaults__, "periodic", False)
    maker = _maker()
    with np.load(GOLDEN_INTEGRATED) as golden:
        _compare(maker.study_arrays(), golden)
