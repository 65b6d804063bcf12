"""The ``geardyn`` command line: one module per command, all registered on one typer app.

Importing this package is cheap (0.04 s against 0.3 s with typer and the commands): they are
imported by :func:`main`, or on first use of ``app``. A ``geardyn dataset`` run thereby starts
its worker pool's fork server first thing (``geardyn._workers``), about 0.1 s after the command
starts instead of 0.4-0.5 s, and the server imports the physics on the other core while this
process imports typer, pydantic (which typer loads to bind the options) and the commands.
"""

from __future__ import annotations

import sys
from importlib import import_module

__all__ = ["app", "main"]

# Importing a command module registers its command(s) on ``app`` (defined in _app first).
_COMMANDS = ("analyze", "cache", "calibrate", "compare", "dataset", "demo", "geometry", "simulate",
             "tvms")


def _load_commands():
    """The typer app with every command registered on it."""
    for name in _COMMANDS:
        import_module(f"geardyn.cli.{name}")
    return import_module("geardyn.cli._app").app


def main(argv: list[str] | None = None) -> int:
    """Run the CLI and return the exit code (0 success, 2 bad input, 1 failure, 130 interrupt).

    Parameters
    ----------
    argv : list of str, optional
        The arguments (without the program name); default: the process's command line, which
        then ends with this call.

    Returns
    -------
    int

    Examples
    --------
    >>> from geardyn.cli import main
    >>> main(["--version"])  # doctest: +ELLIPSIS
    geardyn ...
    0
    """
    from geardyn._workers import cli_wants_pool, collector_paused, pool_context

    if argv is None and cli_wants_pool(sys.argv[1:]):
        pool_context(start=True)
    with collector_paused(freeze=argv is None):  # the script's process ends with the command
        _load_commands()
    from geardyn.cli._app import main as run

    return run(argv)


def __getattr__(name: str):
    if name == "app":
        return _load_commands()
    raise AttributeError(f"module 'geardyn.cli' has no attribute {name!r}")
