"""The ``geardyn`` command line: one module per command, all registered on one typer app."""

# Importing a command module registers its command(s) on ``app`` (defined in _app first).
from geardyn.cli import (  # noqa: F401
    analyze,
    cache,
    calibrate,
    compare,
    dataset,
    demo,
    geometry,
    simulate,
    tvms,
)
from geardyn.cli._app import app, main

__all__ = ["app", "main"]
