"""Shared test set-up: a non-interactive matplotlib backend and the reference gears."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
