"""One self-contained HTML page (:func:`write_report`): figures embedded as base64 PNG, so the
report is one file that can be mailed or archived."""

from __future__ import annotations

import base64
import datetime as _dt
import html
import io as _io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from geardyn.report.tables import format_value

__all__ = ["write_report"]

CLAIM_HEADER = ("case", "claim", "measured", "verdict")

_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.8em}
table{border-collapse:collapse;margin:.8em 0;font-size:.85em}
td,th{border:1px solid #ccc;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#f3f3f3}tr.holds td:last-child{background:#e3f5e1;font-weight:600}
tr.fails td:last-child{background:#fbe3e1;font-weight:600}img{max-width:100%;margin:.5em 0}
code{background:#f5f5f5;padding:0 .2em}.note{color:#555;font-size:.9em}
"""


def png(fig: Any) -> bytes:
    """The figure as PNG bytes (110 dpi); the figure is closed (pyplot drew it)."""
    import matplotlib.pyplot as plt

    buf = _io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return buf.getvalue()


def html_table(header: Sequence[str], rows: Sequence[Sequence[Any]],
               classes: Sequence[str] = ()) -> str:
    """An HTML table, cells escaped and numbers formatted; ``classes[i]`` on row i."""
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = []
    for i, row in enumerate(rows):
        cls = f' class="{classes[i]}"' if i < len(classes) and classes[i] else ""
        cells = "".join(f"<td>{html.escape(format_value(v))}</td>" for v in row)
        body.append(f"<tr{cls}>{cells}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def claims_rows(claims: Sequence[Any]) -> list[list[str]]:
    """``[case, claim, measured, verdict]`` per claim (terminal, Markdown and HTML tables)."""
    return [[c.case, c.statement, c.measured, c.verdict] for c in claims]


def claims_html(claims: Sequence[Any]) -> str:
    """The claims as an HTML table, each verdict coloured by whether it holds."""
    return html_table(CLAIM_HEADER, claims_rows(claims),
                      ["holds" if c.holds else "fails" for c in claims])


def write_report(path: Path, *, title: str, intro: str, claims: Sequence[Any] | None = None,
                 figures: Sequence[tuple[str, bytes, str]] = (),
                 tables: Sequence[tuple[str, str]] = (), files: Sequence[str] = (),
                 claims_title: str = "Claims, checked") -> Path:
    """Write one self-contained HTML page: intro, claims, tables (HTML) and base64 figures.

    Parameters
    ----------
    path : path-like
        The file to write (UTF-8).
    title : str
        Page title and first heading (escaped).
    intro : str
        HTML put under the title as it is (the caller escapes what it interpolates).
    claims : sequence of Claim, optional
        Checked claims (``case``, ``statement``, ``measured``, ``verdict``, ``holds``), shown
        as a table with each verdict coloured.
    figures : sequence of (str, bytes, str)
        (heading, PNG bytes, caption) of each figure, embedded in that order.
    tables : sequence of (str, str)
        (heading, HTML table) after the figures.
    files : sequence of str
        Names listed at the end under "Files".
    claims_title : str
        The heading of the claims table.

    Returns
    -------
    pathlib.Path
        ``path``.

    Examples
    --------
    >>> from pathlib import Path
    >>> from geardyn.report import write_report
    >>> page = write_report(Path("run.html"), title="one run", intro="<p>hello</p>",
    ...                     files=["run.nc"])
    >>> text = page.read_text(encoding="utf-8")
    >>> "<h1>one run</h1>" in text, "<code>run.nc</code>" in text
    (True, True)
    """
    from geardyn import __version__

    path = Path(path)
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
             f"<style>{_CSS}</style></head><body><h1>{html.escape(title)}</h1>",
             f"<p class='note'>geardyn {html.escape(__version__)}, "
             f"{_dt.datetime.now(_dt.UTC):%Y-%m-%d %H:%M UTC}</p>", intro]
    if claims:
        parts.append(f"<h2>{html.escape(claims_title, quote=False)}</h2>")
        parts.append(claims_html(claims))
    for heading, data, caption in figures:
        encoded = base64.b64encode(data).decode("ascii")
        parts.append(f"<h2>{html.escape(heading)}</h2><img alt='{html.escape(heading)}' "
                     f"src='data:image/png;base64,{encoded}'>"
                     f"<p class='note'>{html.escape(caption)}</p>")
    for heading, table_html in tables:
        parts.append(f"<h2>{html.escape(heading)}</h2>{table_html}")
    if files:
        parts.append("<h2>Files</h2><ul>" + "".join(f"<li><code>{html.escape(f)}</code></li>"
                                                   for f in files) + "</ul>")
    parts.append("</body></html>")
    path.write_text("\n".join(parts), encoding="utf-8")
    return path
