"""Writing analysed cases out: tables, a self-contained HTML page, signal files.

- :mod:`geardyn.report.tables`: :func:`indicator_table`, :func:`markdown_table`, the CSV and
  Markdown files;
- :mod:`geardyn.report.page`: :func:`write_report`, one HTML page with the figures embedded as
  base64 PNG (one file that can be mailed or archived);
- :mod:`geardyn.report.signal_files`: ``write_case_signals``, one NetCDF-3 file per case.

The figures are drawn by :mod:`geardyn.plots` (``figure_tvms`` ... ``figure_indicators``,
re-exported here); the seed study's report, which puts all of it together, is
:func:`geardyn.study.write_study_outputs`.
"""

from geardyn.plots.cases import (
    figure_indicators,
    figure_sideband_energy,
    figure_spectra,
    figure_tsa,
    figure_tvms,
    figure_waveforms,
    figure_zoom,
)
from geardyn.report.page import write_report
from geardyn.report.signal_files import write_case_signals
from geardyn.report.tables import indicator_table, markdown_table

__all__ = [
    "figure_indicators",
    "figure_sideband_energy",
    "figure_spectra",
    "figure_tsa",
    "figure_tvms",
    "figure_waveforms",
    "figure_zoom",
    "indicator_table",
    "markdown_table",
    "write_case_signals",
    "write_report",
]
