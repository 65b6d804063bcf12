"""What the commands write, where, and what they say: no silent success, no stray files.

Issue 13: `geometry --out DIR` wrote DIR.png next to the folder, the reference rig's warning
came as two raw lines (source path and code) on every run even with -q, and a dataset whose
samples all failed exited 0 saying nothing under -q.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

import geardyn.datasets
from geardyn.cli import main
from geardyn.datasets import SampleResult


def _run(capsys, argv):
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_geometry_out_folder_gets_the_figure_inside_not_beside_it(tmp_path, capsys):
    existing = tmp_path / "figs"
    existing.mkdir()
    def geometry(out):
        return _run(capsys, ["geometry", "-q", "--points", "64", "--out", str(out)])[0]

    assert geometry(existing) == 0
    assert (existing / "tooth.png").is_file()
    assert geometry(tmp_path / "new") == 0
    assert (tmp_path / "new" / "tooth.png").is_file()
    assert geometry(tmp_path / "t.svg") == 0
    assert (tmp_path / "t.svg").read_bytes().lstrip().startswith(b"<?xml")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["figs", "new", "t.svg"]


def test_a_warning_is_one_line_once_and_silenced_by_quiet(tmp_path, capsys):
    # the reference pinion's theta_f = 0.131 lies outside the Sainsot fit [0.01, 0.12]: the
    # stiffness warns for each tooth compliance it computes (several times per run)
    argv = ["tvms", "-n", "8", "--no-plot", "--fault", "crack:pinion:0", "--out", str(tmp_path)]
    code, _, err = _run(capsys, argv)
    assert code == 0
    lines = err.strip().splitlines()
    assert lines == ["geardyn: warning: fillet-foundation fit of Sainsot et al. (2004) "
                     "extrapolated: root_half_angle = 0.131 (fitted for [0.01, 0.12])"]
    for quiet in (["-q", *argv], [argv[0], "-q", *argv[1:]]):  # global and per-command -q
        code, out, err = _run(capsys, quiet)
        assert (code, out, err) == (0, "", "")


_SPEC = """
[dataset]
name = "probe"
duration = 0.05
samples_per_combination = 1
signals = ["acceleration"]
indicators = []
[axes]
pinion_speed_rpm = [1200.0, 1800.0]
[[cases]]
label = "healthy"
"""


def _failing_at(speeds, spec, task):
    """A task function that fails (as a diverged simulation would) at the given speeds."""
    if task.operating.get("pinion_speed_rpm") in speeds:
        raise FloatingPointError("probe: diverged")
    n = int(round(spec.duration * spec.fs))
    return [SampleResult(index, {"acceleration": np.zeros(n)}, {})
            for index, _, _ in task.samples]


@pytest.mark.parametrize("speeds, code, said", [
    ((1200.0,), 0, "geardyn: warning: 1 of 2 samples failed"),
    ((1200.0, 1800.0), 1, "geardyn: failed: all 2 samples failed"),
])
def test_failed_samples_are_said_even_with_quiet_and_all_failing_exits_1(
        tmp_path, capsys, monkeypatch, speeds, code, said):
    real = geardyn.datasets.make_dataset
    monkeypatch.setattr(geardyn.datasets, "make_dataset", functools.partial(
        real, task_function=functools.partial(_failing_at, speeds)))
    (tmp_path / "spec.toml").write_text(_SPEC)
    argv = ["dataset", str(tmp_path / "spec.toml"), "--out", str(tmp_path / "s.zarr"), "-j", "1",
            "-q"]
    got, out, err = _run(capsys, argv)
    assert got == code
    assert out == ""
    [line] = err.strip().splitlines()  # one line, with the first failure's message
    assert line.startswith(said) and "FloatingPointError: probe: diverged" in line


def test_a_config_saved_with_a_byte_order_mark_reads_as_without(tmp_path):
    # Windows editors (Notepad) write UTF-8 with a BOM; tomllib saw "Invalid statement" at 1:1
    from geardyn.config import load_simulation_config

    text = "[simulation]\nduration = 0.25\n[operation]\npinion_speed_rpm = 1200.0\n"
    (tmp_path / "plain.toml").write_bytes(text.encode())
    (tmp_path / "bom.toml").write_bytes(b"\xef\xbb\xbf" + text.encode())
    plain, bom = (load_simulation_config(tmp_path / n) for n in ("plain.toml", "bom.toml"))
    assert bom.to_dict() == plain.to_dict()
    assert bom.simulation.duration == 0.25


def test_a_resume_compares_specs_by_meaning_not_text(tmp_path):
    # issue 13: writing a default out (mesh_damping_ratio = 0.07, the reference rig's) made a
    # resume refuse the spec as changed; a real change must still be refused
    from geardyn import GearDesignError
    from geardyn.datasets import make_dataset, parse_spec

    def spec(extra):
        text = _SPEC + extra
        import tomllib

        return parse_spec(tomllib.loads(text), source="spec.toml")

    fake = functools.partial(_failing_at, ())
    out = tmp_path / "s.zarr"
    first = make_dataset(spec(""), out, workers=1, task_function=fake, progress=False)
    assert (first.done, first.computed) == (2, 2)
    same = spec("[system]\nmesh_damping_ratio = 0.07\n[stiffness]\npoints_per_mesh = 200\n")
    again = make_dataset(same, out, workers=1, task_function=fake, progress=False)
    assert (again.done, again.computed) == (2, 0)  # resumed: nothing to do
    with pytest.raises(GearDesignError, match=r"written by a different spec .*changed: "
                                              r"system.mesh_damping_ratio"):
        make_dataset(spec("[system]\nmesh_damping_ratio = 0.08\n"), out, workers=1,
                     task_function=fake, progress=False)
