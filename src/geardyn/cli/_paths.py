"""Where the commands write: output folders and the files in them, resolved and confined.

Every command that writes goes through these helpers, so that a bad ``--out`` or ``--name``
is refused before any work (exit 2, one line) instead of failing at the end with a raw
``FileExistsError``, and no name can place a file outside the folder the user gave
(``--name ../../x``) or hide it (``--name ""`` writing ``.csv``).
"""

from __future__ import annotations

import os
from pathlib import Path

from geardyn._errors import GearDesignError

__all__ = ["FIGURE_SUFFIXES", "figure_path", "output_file", "output_folder"]

#: Figure formats the commands write (matplotlib's raster and vector formats people open).
FIGURE_SUFFIXES = (".png", ".svg", ".pdf", ".jpg", ".jpeg", ".tif", ".tiff", ".eps")


def output_folder(out: Path, option: str = "--out", *, create: bool = True) -> Path:
    """Return the output folder ``out``, created if needed (``create=False``: only check that it
    could be, so that bad input is refused before the work without leaving an empty folder).

    Refuses a path that is a file, lies under a file, or cannot be written.
    """
    out = Path(out)
    if str(out) == "" or "\0" in str(out):
        raise GearDesignError(f"{option} must be a folder path; got {str(out)!r}")
    if out.exists() and not out.is_dir():
        raise GearDesignError(f"{option} must be a folder; got {str(out)!r}, which is a file")
    existing = out
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if existing.exists() and not existing.is_dir():
        raise GearDesignError(f"{option} must be a folder that can be created; got {str(out)!r} "
                              f"({str(existing)!r} is a file)")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise GearDesignError(f"{option} must be a writable folder; got {str(out)!r} (no write "
                              f"permission in {str(existing)!r})")
    if create:
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise GearDesignError(f"{option} must be a folder that can be created; got "
                                  f"{str(out)!r} ({exc.strerror or exc})") from None
    return out


def output_file(folder: Path, name: str, suffix: str, option: str = "--name") -> Path:
    """``folder / (name + suffix)``, refusing a name that is empty, hidden or leaves ``folder``."""
    text = str(name)
    bad = (not text.strip() or text != text.strip() or text.startswith(".")
           or any(c in text for c in ("/", "\\", "\0")))
    if bad:
        raise GearDesignError(
            f"{option} must be a plain file stem (no folder part, not empty, not starting with "
            f"'.', no leading or trailing spaces); got {text!r}")
    path = Path(folder) / f"{text}{suffix}"
    if path.resolve().parent != Path(folder).resolve():  # belt and braces (symlinked names)
        raise GearDesignError(f"{option} must name a file inside {str(folder)!r}; got {text!r}")
    return path


def figure_path(out: Path, default_name: str, option: str = "--out") -> Path:
    """The figure file of ``--out``: a file with a figure suffix, or a folder (then
    ``folder / default_name``); an existing folder or a path without a suffix is a folder.
    Only checked: the caller creates the folder (:func:`output_folder`) when it writes."""
    out = Path(out)
    if out.is_dir() or not out.suffix:
        return output_folder(out, option, create=False) / default_name
    if out.suffix.lower() not in FIGURE_SUFFIXES:
        raise GearDesignError(f"{option} must end in one of {', '.join(FIGURE_SUFFIXES)} (or be a "
                              f"folder); got {str(out)!r}")
    output_folder(out.parent, option, create=False)
    return out
