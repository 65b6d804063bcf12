"""The ``geardyn`` command line: one module per command, all registered on one typer app."""

# Importing a command module registers its command(s) on ``app`` (defined in _app first).
from geardyn.cli import analyze, cache, dataset, demo, geometry, simulate, tvms  # noqa: F401
from geardyn.cli._app import app, main

__all__ = ["app", "main"]
