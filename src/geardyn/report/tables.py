"""The numbers of analysed cases as tables: rows of floats, Markdown, CSV files.

:func:`indicator_table` gives one row of numbers per case; :func:`markdown_table` formats any
rows for people and READMEs; the ``write_*`` helpers write the CSV (for programs) and Markdown
files of the demo and of ``geardyn simulate``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["indicator_table", "markdown_table"]


def indicator_table(cases: Mapping[str, Any]) -> dict[str, dict[str, float]]:
    """One row of numbers per case: indicators, sideband energy, TVMS and contact figures.

    Parameters
    ----------
    cases : mapping of str to CaseResult
        Analysed cases by name (:func:`geardyn.case.run_case`). When one is named
        ``"healthy"``, every row also gets its sideband energy in dB re that case's.

    Returns
    -------
    dict of str to dict of str to float
        By case: :meth:`SignalAnalysis.summary <geardyn.signals.SignalAnalysis.summary>`, then
        ``sideband_energy_db_re_healthy``, ``tvms_min``, ``tvms_mean``, ``tvms_max`` [N/m] and
        ``contact_loss_percent``.

    Examples
    --------
    >>> from geardyn.report import indicator_table
    >>> from geardyn.case import run_case
    >>> from geardyn.study import seed_config
    >>> cases = {name: run_case(name, seed_config(name, duration=0.2, fs=12800.0))
    ...          for name in ("healthy", "crack")}
    >>> rows = indicator_table(cases)
    >>> rows["healthy"]["sideband_energy_db_re_healthy"]
    0.0
    >>> rows["crack"]["tvms_min"] < rows["healthy"]["tvms_min"]   # the crack softens a tooth
    True
    """
    rows = {}
    base = cases.get("healthy")
    for name, case in cases.items():
        row = case.analysis.summary()
        if base is not None:
            ref = max(base.analysis.total_sideband_energy, 1e-300)
            row["sideband_energy_db_re_healthy"] = float(
                10 * np.log10(max(case.analysis.total_sideband_energy, 1e-300) / ref))
        k = case.stiffness
        row["tvms_min"] = float(np.min(k.total))
        row["tvms_mean"] = float(k.mean)
        row["tvms_max"] = float(np.max(k.total))
        row["contact_loss_percent"] = 100.0 * case.contact_loss_fraction
        rows[name] = row
    return rows


def format_value(value: Any) -> str:
    """A number as a table shows it: integers whole, 4 significant digits in 1e-3..1e5, else
    scientific; anything else as ``str``."""
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, float) and (value == 0 or 1e-3 <= abs(value) < 1e5):
        return f"{value:.4g}"
    return f"{value:.3e}" if isinstance(value, float) else str(value)


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A GitHub-flavoured Markdown table.

    Parameters
    ----------
    header : sequence of str
        The column titles.
    rows : sequence of sequence
        The cells, row by row; numbers are formatted (4 significant digits in 1e-3..1e5, else
        scientific), a ``|`` in a cell is escaped.

    Returns
    -------
    str
        The table, one line per row, ending with a newline.

    Examples
    --------
    >>> from geardyn.report import markdown_table
    >>> print(markdown_table(["case", "rms"], [["healthy", 1.23456], ["a|b", 2]]), end="")
    | case | rms |
    |---|---|
    | healthy | 1.235 |
    | a\\|b | 2 |
    """
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(format_value(v).replace("|", "\\|") for v in row) + " |"
              for row in rows]
    return "\n".join(lines) + "\n"


def write_indicator_tables(out: Path, rows: Mapping[str, Mapping[str, float]]) -> list[Path]:
    """``indicators.csv`` (a row per case) and ``indicators.md`` (a column per case)."""
    import pandas as pd

    frame = pd.DataFrame(rows).T
    frame.index.name = "case"
    csv_path = out / "indicators.csv"
    frame.to_csv(csv_path, float_format="%.6g")
    md_path = out / "indicators.md"
    cols = list(frame.columns)
    md_path.write_text(markdown_table(["metric", *frame.index],
                                      [[c, *frame[c].tolist()] for c in cols]), encoding="utf-8")
    return [csv_path, md_path]


def write_data_tables(out: Path, cases: Mapping[str, Any]) -> list[Path]:
    """``tvms.csv`` (one column per case, when they share a grid) and ``sidebands.csv``."""
    import pandas as pd

    paths = []
    same_grid = len({c.stiffness.angle.size for c in cases.values()}) == 1
    if same_grid:
        first = next(iter(cases.values())).stiffness
        frame = pd.DataFrame({f"{n}_N_per_m": c.stiffness.total for n, c in cases.items()},
                             index=pd.Index(np.degrees(first.angle), name="pinion_angle_deg"))
        frame.to_csv(out / "tvms.csv", float_format="%.8g")
        paths.append(out / "tvms.csv")
    tables = []
    for name, case in cases.items():
        table = case.analysis.sidebands.to_pandas()
        table.insert(0, "case", name)
        tables.append(table)
    pd.concat(tables).to_csv(out / "sidebands.csv", index=False, float_format="%.6g")
    paths.append(out / "sidebands.csv")
    return paths


def sideband_rows(cases: Mapping[str, Any], harmonic: int = 2) -> list[list[Any]]:
    """Rows ``[label, level per case]`` for the lines around one mesh harmonic [dB re it]."""
    first = next(iter(cases.values())).analysis.sidebands
    pick = first.harmonic == harmonic
    rows = []
    for order, freq in zip(first.order[pick], first.expected_hz[pick], strict=True):
        label = f"{harmonic} f_m {'+' if order >= 0 else '-'} {abs(order)} f_p ({freq:g} Hz)"
        levels = []
        for case in cases.values():
            tab = case.analysis.sidebands
            sel = (tab.harmonic == harmonic) & (tab.order == order)
            levels.append(float(tab.relative_db[sel][0]))
        rows.append([label, *levels])
    return rows


def parameter_rows(case: Any) -> list[list[str]]:
    """``[name, value]`` of every gear, system and simulation setting of a case."""
    rows = []
    system = case.system
    for gear_name in ("pinion", "gear"):
        gear = getattr(system.pair, gear_name)
        for f in dataclasses.fields(gear):
            if f.name.startswith("_"):  # internal state (a cached flank), not a parameter
                continue
            value = getattr(gear, f.name)
            if dataclasses.is_dataclass(value):
                value = ", ".join(f"{g.name}={getattr(value, g.name)!r}"
                                  for g in dataclasses.fields(value))
            rows.append([f"gears.{gear_name}.{f.name}", str(value)])
    rows.append(["gears.center_distance [m]", f"{system.pair.center_distance:.6g}"])
    rows.append(["contact ratio", f"{system.pair.contact_ratio:.4f}"])
    for f in dataclasses.fields(system):
        if f.name == "pair" or not f.init:
            continue
        rows.append([f"system.{f.name}", str(getattr(system, f.name))])
    sim = case.config.simulation
    for f in dataclasses.fields(sim):
        rows.append([f"simulation.{f.name}", str(getattr(sim, f.name))])
    return rows
