"""The start method of the dataset worker pool, importable before the physics is.

``geardyn dataset`` calls :func:`pool_context` with ``start=True`` before it imports
``geardyn.datasets`` (numba, scipy and the models: about a second of one core): the fork server
then imports the same modules on the other core at the same time, instead of after the parent
has finished planning. This module imports nothing of geardyn for that reason.
"""

from __future__ import annotations

import multiprocessing
import sys

__all__ = ["WORKER_MODULES", "pool_context"]

#: What the fork server imports before it forks a worker: the task functions and, with
#: ``_preload``, the compiled kernels loaded once (every worker forks with them in memory).
WORKER_MODULES = ("geardyn.datasets", "geardyn.datasets._preload")


def pool_context(start: bool = False):
    """The worker pool's multiprocessing context; ``start``: start its fork server now.

    Not fork: it would copy the parent's threads and locks (zarr's I/O thread, a progress bar).
    A fork server, started clean and with the heavy modules imported once, starts workers in
    milliseconds once it is up; spawn where there is no fork server (Windows). When the main
    module is the ``geardyn`` command, the server imports ``geardyn.cli`` too: each worker
    re-runs the main script (multiprocessing's spawn preparation), which then costs nothing.

    Parameters
    ----------
    start : bool
        Start the fork server now (returns at once; the server imports meanwhile).

    Returns
    -------
    multiprocessing.context.BaseContext
        ``forkserver`` where it exists, else ``spawn``.
    """
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
    if context.get_start_method() == "forkserver":
        entry = getattr(sys.modules.get("__main__"), "main", None)
        from_cli = str(getattr(entry, "__module__", "")).startswith("geardyn.cli")
        context.set_forkserver_preload([*WORKER_MODULES, *(("geardyn.cli",) if from_cli else ())])
        if start:
            _start_fork_server()
    return context


def _start_fork_server() -> None:
    """Start the fork server with SIGINT ignored: it ignores Ctrl-C only once its imports are
    done, and a Ctrl-C of the run during them (the first second or two) would print the
    server's KeyboardInterrupt traceback after the run had stopped. An ignored signal stays
    ignored across exec, and Python keeps it so."""
    import signal
    import threading
    from multiprocessing import forkserver

    if threading.current_thread() is not threading.main_thread():
        forkserver.ensure_running()  # signal handlers can be set in the main thread only
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        forkserver.ensure_running()
    finally:
        signal.signal(signal.SIGINT, previous)
