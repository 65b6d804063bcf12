"""One gmsh session (initialise, build a model, finalise) that leaves the process's signals as
they were.

gmsh's first ``initialize`` in a process sets SIGPIPE back to its default action, terminate.
Python ignores SIGPIPE, so that a write to a pipe whose reader has gone raises
``BrokenPipeError``; after gmsh, the same write killed the process outright, silently, with exit
status 141: a dataset run whose worker had stopped, or the test suite (``make test`` died that
way at random after the FE tests, in the pool-stopping dataset tests).
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

__all__ = ["gmsh_session"]


@contextmanager
def gmsh_session() -> Iterator[Any]:
    """``gmsh`` initialised (not interruptible, no terminal output), finalised on exit, and
    SIGPIPE's disposition put back as it was before (in the main thread, the only one that may
    set it; gmsh resets it on its first initialisation, usually in the main thread too)."""
    import gmsh

    previous = signal.getsignal(signal.SIGPIPE)
    gmsh.initialize(interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        yield gmsh
    finally:
        gmsh.finalize()
        if previous is not None and threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGPIPE, previous)
