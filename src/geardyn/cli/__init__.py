"""The ``geardyn`` command line: one module per command, all registered on one typer app."""

from geardyn.cli._app import app, main

# Importing a command module registers its command(s) on ``app``.
from geardyn.cli import analyze, dataset, demo, geometry, simulate, tvms  # noqa: E402,F401

__all__ = ["app", "main"]
