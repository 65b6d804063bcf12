"""Delimited text tables (CSV, TSV, semicolon, pipe or whitespace; gzip or not), as measurement
software exports them: with or without a header row, a units row, a time column or comment
lines (``# fs = 25600``) before the table, decimal commas with a semicolon delimiter."""

from __future__ import annotations

import codecs
import gzip
import re
from pathlib import Path
from typing import cast

import numpy as np

from geardyn._errors import GearDesignError
from geardyn.io import _rate
from geardyn.io._record import Recording

_SAMPLE_BYTES = 1 << 18  # enough lines to sniff the layout; the table itself is read by pandas
_COMMENT = ("#", "%", "//", "!")
_PREAMBLE_RATE = re.compile(
    r"(?:\bfs\b|sampl\w*[\s_-]*(?:rate|freq\w*)|sample[\s_-]*rate)\s*[:=,;\t ]\s*"
    r"([0-9]*\.?[0-9]+(?:[eE][+-]?\d+)?)\s*(k?hz)?",
    re.IGNORECASE,
)
_DELIMITERS = {"\t": "TSV", ";": "semicolon-separated", ",": "CSV", "|": "pipe-separated"}


def decode_error(source: str, exc: UnicodeDecodeError, encoding: str) -> GearDesignError:
    byte = exc.object[exc.start:exc.start + 1]
    return GearDesignError(
        f"{source} is not {encoding} text (byte 0x{byte.hex()} at offset {exc.start}): "
        "re-save it as UTF-8, or give its encoding with encoding= (--encoding), e.g. latin-1"
    )


def _is_number(text: str, decimal: str) -> bool:
    text = text.strip().strip('"').strip("'")
    if decimal == ",":
        text = text.replace(",", ".")
    try:
        float(text)
    except ValueError:
        return False
    return True


def _split(line: str, sep: str | None) -> list[str]:
    fields = line.split() if sep is None else line.split(sep)
    return [f.strip().strip('"').strip("'").strip() for f in fields]


def _sniff(lines: list[str]) -> str | None:
    """The delimiter that splits every line into the same number (> 1) of fields; None for
    whitespace; "" for a single column."""
    probe = lines[:50]
    for sep in _DELIMITERS:
        counts = {line.rstrip(sep).count(sep) for line in probe}
        if len(counts) == 1 and counts.pop() > 0:
            return sep
    widths = {len(line.split()) for line in probe}
    if len(widths) == 1 and widths.pop() > 1:
        return None
    return ""


def read_table(path: Path, *, compressed: bool, fs: float | None, encoding: str) -> Recording:
    import pandas as pd

    source = path.name
    opener = gzip.open if compressed else open
    try:
        with opener(path, "rb") as handle:
            head = handle.read(_SAMPLE_BYTES)
            whole = len(head) < _SAMPLE_BYTES
    except (OSError, EOFError) as exc:
        raise GearDesignError(f"{source} cannot be read as a gzip file: {exc}") from None
    try:
        text = codecs.getincrementaldecoder(encoding)().decode(head, final=whole)
    except UnicodeDecodeError as exc:
        raise decode_error(source, exc, encoding) from None
    except LookupError:
        raise GearDesignError(f"encoding must be a Python codec name such as 'utf-8' or "
                              f"'latin-1'; got {encoding!r}") from None
    raw_lines = text.splitlines()
    if not whole:
        raw_lines = raw_lines[:-1]  # possibly cut mid-line
    first = 0  # index of the first table line (header or data)
    preamble: list[str] = []
    while first < len(raw_lines) and (not raw_lines[first].strip()
                                      or raw_lines[first].lstrip().startswith(_COMMENT)):
        preamble.append(raw_lines[first])
        first += 1
    body = [line for line in raw_lines[first:] if line.strip()]
    if not body:
        raise GearDesignError(f"{source} holds no table (empty, or comment lines only)")
    sep = _sniff(body)
    kind = _DELIMITERS.get(sep, "whitespace-separated") if sep else (
        "whitespace-separated" if sep is None else "one-column")
    sample_fields = _split(body[min(len(body) - 1, 2)], sep or None) if sep != "" else [body[0]]
    decimal = "," if (sep not in (",", "") and any("," in f and "." not in f
                                                   for f in sample_fields)) else "."

    def fields(line: str) -> list[str]:
        return _split(line, sep) if sep != "" else [line.strip().strip('"')]

    header: list[str] | None = None
    units_row: list[str] | None = None
    skip = first
    row0 = fields(body[0])
    if not all(_is_number(f, decimal) for f in row0):
        header, skip = row0, skip + 1
        if len(body) > 1:
            row1 = fields(body[1])
            if not all(_is_number(f, decimal) for f in row1) and len(row1) == len(row0):
                units_row, skip = row1, skip + 1
    if header is not None and len(body) <= (2 if units_row else 1):
        raise GearDesignError(f"{source} has a header row but no data rows")

    try:
        frame = pd.read_csv(
            path, sep=r"\s+" if sep is None else (sep or "\x1f"), header=None,
            skiprows=skip, decimal=decimal, encoding=encoding, skip_blank_lines=True,
            compression="gzip" if compressed else None, engine="c",
            quotechar='"', comment=None, skipinitialspace=True,
        )
    except UnicodeDecodeError as exc:
        raise decode_error(source, exc, encoding) from None
    except (ValueError, pd.errors.ParserError) as exc:
        message = str(exc).strip().splitlines()[-1]
        raise GearDesignError(f"{source}: not a numeric {kind} table: {message}") from None
    if header is not None and frame.shape[1] == len(header) + 1 and frame.iloc[:, -1].isna().all():
        frame = frame.iloc[:, :-1]  # a trailing delimiter on every data row
    names = list(header) if header is not None else [f"ch{j}" for j in range(frame.shape[1])]
    if frame.shape[1] != len(names):
        raise GearDesignError(
            f"{source}: {len(names)} column names but {frame.shape[1]} columns of data"
        )
    names = [n if n else f"ch{j}" for j, n in enumerate(names)]
    seen: dict[str, int] = {}
    for j, name in enumerate(names):
        if name in seen:
            raise GearDesignError(
                f"{source}: column name {name!r} appears twice (columns {seen[name]} and {j}): "
                "rename one, so that it is clear which is the time or the signal"
            )
        seen[name] = j
    for j in range(frame.shape[1]):
        column = frame.iloc[:, j]
        if column.dtype.kind not in "fiu":
            numbers = pd.to_numeric(column.astype(str).str.replace(",", ".") if decimal == ","
                                    else column, errors="coerce")
            bad = int(np.argmax(numbers.isna().to_numpy() & column.notna().to_numpy()))
            raise GearDesignError(
                f"{source}: not a numeric {kind} table: column {names[j]!r} holds "
                f"{column.iloc[bad]!r} at data row {bad + 1} (line {skip + bad + 1})"
            )
    data = frame.to_numpy(dtype=float)
    units = {}
    for j, name in enumerate(names):
        unit = _rate.split_unit(name)[1] if header is not None else ""
        units[name] = units_row[j] if units_row else unit
    notes: list[str] = []

    time_col = None
    scale = None
    if header is not None:
        for j, name in enumerate(names):
            scale = _rate.time_scale(name)
            if scale is not None:
                time_col = j
                break
        if time_col is not None and scale is not None and not np.isfinite(scale):
            unit = _rate.split_unit(names[time_col])[1]
            raise GearDesignError(
                f"{source}: time column {names[time_col]!r} is in {unit!r}; the unit must be "
                "one of s, ms, us, ns (or none: seconds)"
            )
    elif data.shape[1] > 1 and data.shape[0] >= 4 and np.all(np.diff(data[:, 0]) > 0):
        probe = _rate.rate_from_time(data[:, 0], source, "ch0")
        if probe.uniform:
            time_col, scale = 0, 1.0
            names[0] = "time"
            units = {"time": "s", **{n: u for n, u in units.items() if n != "ch0"}}
            notes.append("first column read as time [s]: it increases uniformly (a header row "
                         "naming it 'time' makes this explicit)")
    stated = None
    how = "no time column, no fs comment"
    time_start = 0.0
    tolerance = 0.0
    if time_col is not None:
        column_name = names[time_col]
        rate = _rate.rate_from_time(data[:, time_col] * scale, source, column_name)
        time_start = rate.start
        if not rate.uniform:
            if fs is None or abs(fs - rate.fs) > 1e-3 * rate.fs:
                raise GearDesignError(_rate.nonuniform_message(rate, source, column_name))
            notes.append(f"time column {column_name!r} is not uniform to its precision; "
                         f"fs={fs:g} Hz given and used (its mean rate is {rate.fs:.8g} Hz)")
            stated, how = None, ""
        else:
            stated, how = rate.fs, f"time column {column_name!r}"
            tolerance = rate.uncertainty_hz
    else:
        match = next((m for m in map(_PREAMBLE_RATE.search, preamble) if m), None)
        if match:
            stated = float(match.group(1)) * (1e3 if (match.group(2) or "").lower() == "khz"
                                              else 1.0)
            how = f"comment line {match.group(0).strip()!r}"
    fs_value, fs_source = _rate.resolve(fs, stated, how, source, tolerance_hz=tolerance)
    channels = {n: data[:, j] for j, n in enumerate(names) if j != time_col}
    if not channels:
        raise GearDesignError(f"{source}: no signal column besides "
                              f"{names[cast(int, time_col)]!r}")
    return Recording(
        path, (kind if kind in ("CSV", "TSV") else kind + " text")
        + (" (gzip)" if compressed else ""),
        fs_value, fs_source, channels, {n: units[n] for n in channels},
        {}, time_start, None, tuple(notes),
    )
