"""The start method of the dataset worker pool, importable before the physics is.

The ``geardyn`` script calls :func:`pool_context` with ``start=True`` first thing for a
``geardyn dataset`` run that will use a pool (:func:`cli_wants_pool`), before it imports typer,
the commands and ``geardyn.datasets`` (numba, scipy and the models: about a second of one
core): the fork server then imports the physics on the other core at the same time, instead of
after the parent has finished planning. This module imports nothing of geardyn for that reason.
"""

from __future__ import annotations

import contextlib
import gc
import multiprocessing
import sys

__all__ = ["WORKER_MODULES", "cli_wants_pool", "collector_paused", "pool_context", "wants_pool"]

#: What the fork server imports before it forks a worker: ``_preload`` imports the task
#: functions and loads the compiled kernels once (every worker forks with them in memory).
WORKER_MODULES = ("geardyn.datasets._preload",)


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


def wants_pool(workers: int | None, scheduler: str | None, dask: str | None) -> bool:
    """Whether ``geardyn dataset`` with these options runs on a local worker pool (not on Dask,
    not in its own process), so that its fork server is worth starting early."""
    import os

    return scheduler is None and dask is None and (workers or os.cpu_count() or 1) > 1


#: ``geardyn dataset`` options that take a value (``--opt VALUE`` or ``--opt=VALUE``).
_DATASET_VALUES = {"--out": "out", "-o": "out", "--workers": "workers", "-j": "workers",
                   "--scheduler": "scheduler", "--dask": "dask"}


def cli_wants_pool(args: list[str]) -> bool:
    """Whether the command line ``args`` (without the program name) is a ``geardyn dataset``
    run that :func:`wants_pool`: read without typer, which is not imported yet.

    Only what decides is read (the command, ``--workers``, ``--scheduler``, ``--dask``,
    ``--help``); anything else is left to the command, which starts the server anyway (an
    unneeded server, for a command line it then refuses, exits once its imports are done).

    Parameters
    ----------
    args : list of str
        ``sys.argv[1:]``.

    Returns
    -------
    bool

    Examples
    --------
    >>> from geardyn._workers import cli_wants_pool
    >>> import os
    >>> cli_wants_pool(["dataset", "sweep.toml", "-o", "out.zarr"]) == ((os.cpu_count() or 1) > 1)
    True
    >>> cli_wants_pool(["dataset", "sweep.toml", "-o", "out.zarr", "-j", "1"])
    False
    >>> cli_wants_pool(["--quiet", "simulate", "run.toml"])
    False
    """
    rest = list(args)
    while rest and rest[0] in ("--quiet", "-q"):
        rest.pop(0)
    if not rest or rest[0] != "dataset":
        return False
    options: dict[str, str | None] = {"workers": None, "scheduler": None, "dask": None}
    words = iter(rest[1:])
    for word in words:
        if word == "--":
            break
        if word == "--help":
            return False
        name, eq, value = word.partition("=")
        if name in _DATASET_VALUES:
            options[_DATASET_VALUES[name]] = value if eq else next(words, "")
        elif word.startswith("-j") and len(word) > 2:  # -j2
            options["workers"] = word[2:]
    try:
        workers = None if options["workers"] is None else int(options["workers"])
    except ValueError:
        return False  # refused by the command
    return wants_pool(workers, options["scheduler"], options["dask"])


@contextlib.contextmanager
def collector_paused(freeze: bool = True):
    """The cyclic garbage collector off for a burst of imports; with ``freeze``, what they
    loaded is frozen after (``gc.freeze``).

    Importing numba, scipy and the models allocates hundreds of thousands of long-lived
    objects; the collections that triggers, each a walk of everything loaded so far, are about
    a tenth of the import time. Frozen, the modules are not walked by later collections either:
    for a process that keeps what it imports (the command line's own process; not a caller
    that runs commands in a loop, whose garbage of the moment would be kept too).

    Parameters
    ----------
    freeze : bool
        Freeze every object alive at the end (``gc.freeze``).

    Examples
    --------
    >>> import gc
    >>> from geardyn._workers import collector_paused
    >>> with collector_paused(freeze=False):
    ...     import json
    >>> gc.isenabled()
    True
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if freeze:
            gc.freeze()
        if was_enabled:
            gc.enable()
