"""`geardyn simulate` command (to be written)."""

from geardyn.cli._app import app  # noqa: F401
