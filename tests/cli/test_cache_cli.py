"""`geardyn cache`: reports the FE cache folder and clears it."""

import numpy as np

from geardyn.cli import main


def test_cache_reports_and_clears(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("GEARDYN_CACHE_DIR", str(tmp_path))
    folder = tmp_path / "fe"
    folder.mkdir()
    for name in ("a", "b"):  # two entries (their content is not read by info or clear)
        np.savez(folder / f"{name}.npz", x=np.zeros(3))
    assert main(["cache"]) == 0
    out = capsys.readouterr().out
    assert str(folder) in out and "entries: 2" in out
    assert main(["cache", "--clear"]) == 0
    out = capsys.readouterr().out
    assert "removed 2 cached FE tables" in out and "entries: 0" in out
    assert not list(folder.glob("*.npz"))
