"""The seed study's report: every file ``geardyn demo`` writes (:func:`write_study_outputs`).

The figures are drawn by :mod:`geardyn.plots` and the tables, page and signal files written by
:mod:`geardyn.report`; this module chooses them, captions them and writes the introduction,
with the rig's figures read from the cases themselves.
"""

from __future__ import annotations

import html
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from geardyn import plots
from geardyn.report.page import (
    CLAIM_HEADER,
    claims_html,
    claims_rows,
    html_table,
    png,
    write_report,
)
from geardyn.report.signal_files import write_case_signals
from geardyn.report.tables import (
    indicator_table,
    markdown_table,
    parameter_rows,
    sideband_rows,
    write_data_tables,
    write_indicator_tables,
)
from geardyn.signals.analysis import ORDERS
from geardyn.study.claims import CLAIM_THRESHOLDS

__all__ = ["write_study_outputs"]


def _model_name(study: Any) -> str:
    """The stiffness model of a study's records (``"pe"`` or ``"fe"``)."""
    return str(getattr(next(iter(study.cases.values())).stiffness, "model", "pe"))


def _figures(cases: Mapping[str, Any], rows: Mapping[str, Any]) -> list[tuple]:
    """(heading, figure, file name, caption) of each figure of the report."""
    first = next(iter(cases.values()))
    quantity = first.config.simulation.sensor_quantity.capitalize()
    shaft = first.shaft if len({c.shaft for c in cases.values()}) == 1 else "shaft"
    orders = f"+-{ORDERS[0]}..{ORDERS[-1]}"
    return [
        ("Mesh stiffness", plots.figure_tvms(cases), "tvms.png",
         "Healthy (grey) against each fault; the shaded band is the faulted tooth's mesh period."),
        ("Waveforms", plots.figure_waveforms(cases), "waveforms.png",
         f"{quantity} over four {shaft} revolutions (dotted lines: one revolution = 1/f_p)."),
        ("Spectra", plots.figure_spectra(cases), "spectra.png",
         f"Dashed: mesh harmonics k f_m; triangles: the {orders} f_p sidebands read by the "
         "analysis."),
        ("Zoom around 2 f_m", plots.figure_zoom(cases), "zoom_2fm.png",
         "Flat-top spectrum around the second mesh harmonic, in dB re that harmonic."),
        ("Sideband energy per harmonic", plots.figure_sideband_energy(cases),
         "sideband_energy.png",
         "The seed: crack sidebands strongest around 2 f_m; pit much weaker than crack."),
        ("TSA residual", plots.figure_tsa(cases), "tsa_residual.png",
         f"Average over {shaft} revolutions with the mesh harmonics removed."),
        ("Indicators", plots.figure_indicators(rows, shaft=shaft), "indicators.png",
         "Condition indicators on the TSA (see the table)."),
    ]


def _intro(study: Any) -> str:
    """The report's first paragraphs: the rig, the cases, the settings and the verdict count."""
    first = next(iter(study.cases.values()))
    pair = first.system.pair
    teeth = {(f.gear, f.tooth) for c in study.cases.values() for f in c.faults}
    where = ""
    if len(teeth) == 1:  # every fault on one tooth, as in the seed
        ((gear, tooth),) = teeth
        where = f" on {gear} tooth {tooth}"
    return (
        f"<p>The seed study on the reference rig ({pair.pinion.teeth}/{pair.gear.teeth} teeth, "
        f"m = {pair.pinion.module * 1e3:g} mm, pinion at "
        f"{first.system.pinion_speed_rpm:g} rpm: f_p = {first.shaft_hz:g} Hz, f_m = "
        f"{first.shaft_hz * first.teeth:g} Hz): healthy pair, root crack, "
        f"surface pit and missing tooth{where}; {study.duration:g} s of signal per case "
        f"at {first.fs:g} Hz, sensor: {html.escape(first.config.simulation.sensor_location)}, "
        f"tooth contact: {html.escape(first.system.contact)}; "
        f"whole study in {study.wall_time:.1f} s. "
        f"<b>{sum(c.holds for c in study.claims)} of {len(study.claims)} claims hold.</b></p>"
        "<p class='note'>Verdicts use fixed thresholds that read the seed's words; they are listed "
        "under <code>geardyn.study.CLAIM_THRESHOLDS</code> (table below) and in docs/cli.md. A "
        "claim that does not hold is reported as such.</p>"
        "<p class='note'>Reproduce: "
        f"<code>geardyn demo --duration {study.duration:g} --out DIR</code>; "
        "the signals are in <code>signals/*.nc</code> with their full config as metadata.</p>")


def _tables(study: Any, rows: Mapping[str, Mapping[str, float]]) -> list[tuple[str, str]]:
    """(heading, HTML table) of the report's tables after the figures."""
    from geardyn.faults import format_fault

    cases = study.cases
    metrics = list(next(iter(rows.values())))
    timing = [[n, c.timings.get("tvms", 0.0), c.timings.get("dynamics", 0.0),
               c.timings.get("analysis", 0.0)] for n, c in cases.items()]
    return [
        ("Sidebands around 2 f_m (flat-top, dB re the harmonic)",
         html_table(["line", *cases], sideband_rows(cases, harmonic=2))),
        ("Indicators", html_table(["metric", *rows],
                                  [[m, *(rows[c][m] for c in rows)] for m in metrics])),
        ("Claim thresholds", html_table(["threshold", "value"],
                                        [[k, v] for k, v in CLAIM_THRESHOLDS.items()])),
        ("Parameters", html_table(["parameter", "value"],
                                  parameter_rows(next(iter(cases.values()))))),
        ("Faults", html_table(["case", "faults"],
                              [[n, "; ".join(format_fault(f) for f in c.faults) or "none"]
                               for n, c in cases.items()])),
        ("Timing", html_table(["case", "tvms [s]", "dynamics [s]", "analysis [s]"], timing)),
    ]


def _write_claims(path: Path, claims: Any) -> Path:
    path.write_text(markdown_table(CLAIM_HEADER, claims_rows(claims)), encoding="utf-8")
    return path


def write_study_outputs(study: Any, out: Path,
                        compare: Mapping[str, Any] | None = None) -> dict[str, Path]:
    """Everything the demo writes: figures, tables, signals and ``report.html``.

    Parameters
    ----------
    study : Study
        The seed study (:func:`run_study`).
    out : path-like
        The folder to write into (created, with ``signals/``).
    compare : mapping of str to Study, optional
        Studies of the same cases under other stiffness models, by model name; the report
        then adds the TVMS of every model overlaid (``tvms_models.png``) and each model's
        claims (``claims_<model>.md``).

    Returns
    -------
    dict of str to pathlib.Path
        Every file written, by its path relative to ``out`` (``"tvms.png"``,
        ``"signals/crack.nc"``, ..., ``"report.html"``).

    Examples
    --------
    >>> from geardyn.study import run_study, write_study_outputs
    >>> written = write_study_outputs(run_study(0.2, fs=12800.0), "demo-output")
    >>> sorted(written)[:4]
    ['claims.md', 'indicators.csv', 'indicators.md', 'indicators.png']
    >>> written["report.html"].name, "signals/missing.nc" in written
    ('report.html', True)
    """
    out = Path(out)
    (out / "signals").mkdir(parents=True, exist_ok=True)
    cases = study.cases
    rows = indicator_table(cases)
    written: dict[str, Path] = {}
    embedded = []
    for heading, fig, filename, caption in _figures(cases, rows):
        data = png(fig)
        (out / filename).write_bytes(data)
        written[filename] = out / filename
        embedded.append((heading, data, caption))
    for p in [*write_indicator_tables(out, rows), *write_data_tables(out, cases)]:
        written[p.name] = p
    for p in write_case_signals(out / "signals", cases):
        written[f"signals/{p.name}"] = p
    written["claims.md"] = _write_claims(out / "claims.md", study.claims)

    intro = _intro(study)
    extra_tables = []
    if compare:
        studies = {_model_name(study): study, **dict(compare)}
        data = png(plots.figure_stiffness_models(studies))
        (out / "tvms_models.png").write_bytes(data)
        written["tvms_models.png"] = out / "tvms_models.png"
        embedded.insert(0, ("Mesh stiffness by model", data,
                            "PE: potential-energy teeth, independent pairs (the seed's model); "
                            "FE: plane FE of each whole gear, coupled load sharing."))
        for model, other in studies.items():
            name = f"claims_{model}.md"
            written[name] = _write_claims(out / name, other.claims)
            held = sum(c.holds for c in other.claims)
            extra_tables.append((f"Claims with the {model.upper()} stiffness model "
                                 f"({held} of {len(other.claims)} hold)",
                                 claims_html(other.claims)))
        intro += ("<p>Stiffness models compared: " + ", ".join(
            f"{m.upper()} {sum(c.holds for c in st.claims)} of {len(st.claims)} claims hold"
            for m, st in studies.items()) + " (the claims above are the "
            f"{_model_name(study).upper()} study's; each model's table below).</p>")
    if study.warnings:
        intro += ("<p><b>Warnings raised by the model:</b></p><ul>"
                  + "".join(f"<li>{html.escape(w)}</li>" for w in study.warnings) + "</ul>")
    written["report.html"] = write_report(
        out / "report.html", title="geardyn: the seed study", intro=intro, claims=study.claims,
        claims_title="The seed's claims, checked", figures=embedded,
        tables=[*extra_tables, *_tables(study, rows)], files=[*sorted(written), "report.html"])
    return written
