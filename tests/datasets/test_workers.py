"""The worker pool's fork server (``geardyn._workers``): started with Ctrl-C ignored, early,
and with what a worker needs.

The server ignores SIGINT by itself only after its imports (a second or two); a Ctrl-C of a
``geardyn dataset`` run in that window printed the server's KeyboardInterrupt traceback after
the run had already stopped. It is now spawned with SIGINT ignored, which it inherits.

The check runs in a child interpreter of its own: stopping and restarting the fork server of
the test process itself (the servers of earlier dataset tests, their resource tracker) made
the whole suite die once in a full run.
"""

import multiprocessing
import subprocess
import sys

import pytest

CHILD = r"""
import signal
from multiprocessing import forkserver
from pathlib import Path

from geardyn._workers import pool_context

before = signal.getsignal(signal.SIGINT)
pool_context(start=True)
pid = forkserver._forkserver._forkserver_pid
mask = next(int(line.split()[1], 16) for line in Path(f"/proc/{pid}/status").read_text()
            .splitlines() if line.startswith("SigIgn:"))
# read at once: the server is still starting Python or importing the physics
print(bool(mask >> (signal.SIGINT - 1) & 1), signal.getsignal(signal.SIGINT) is before)
forkserver._forkserver._stop()
"""


@pytest.mark.skipif(not sys.platform.startswith("linux")
                    or "forkserver" not in multiprocessing.get_all_start_methods(),
                    reason="the fork server and /proc are Linux's")
def test_fork_server_ignores_ctrl_c_from_its_start():
    out = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True,
                         timeout=120, check=True).stdout.split()
    # the server ignores SIGINT from its start; the parent's own handler is back
    assert out == ["True", "True"]


# --- what the fork server imports, and when the command line starts it ---------------------
# Structural checks of the start-up work of issue 15 (no timings): the fork server's preload
# holds what a worker runs and none of the parent's own libraries, and the ``geardyn`` script
# starts the server before it imports typer and the physics.

PRELOAD_CHILD = r"""
import gc, sys
from importlib import import_module
from geardyn._workers import WORKER_MODULES
for name in (*WORKER_MODULES, "geardyn.cli"):  # what the server imports for the geardyn script
    import_module(name)
parents = ("xarray", "pandas", "dask", "distributed", "zarr", "matplotlib", "rich", "typer",
           "click", "pydantic", "scipy.signal", "scipy.stats")
workers = ("geardyn.datasets.run", "geardyn.datasets.sample", "concurrent.futures.process",
           "numba", "geardyn.signals.indicators")
print(",".join(m for m in parents if m in sys.modules) or "-")
print(",".join(m for m in workers if m not in sys.modules) or "-")
print(gc.isenabled(), gc.get_freeze_count() > 0)
"""


def test_fork_server_preload_holds_what_workers_run_and_not_the_parents_libraries():
    out = subprocess.run([sys.executable, "-c", PRELOAD_CHILD], capture_output=True, text=True,
                         timeout=300, check=True).stdout.split()
    # none of the store's, the progress bar's or the CLI's libraries (the parent's business);
    # every module a worker unpickles or runs is there before it forks; the collector is on
    # again, with the preloaded objects frozen (a worker's collections skip them)
    assert out == ["-", "-", "True", "True"]


EARLY_CHILD = r"""
import sys
import geardyn._workers as workers

def record(start=False):  # instead of starting a server: what is imported at that point
    print(start, "typer" in sys.modules, "numpy" in sys.modules, "scipy" in sys.modules)
    raise SystemExit(0)

workers.pool_context = record
sys.argv = ["geardyn", "dataset", "sweep.toml", "--out", "out.zarr"]
from geardyn.cli import main
main()
"""


@pytest.mark.skipif(multiprocessing.cpu_count() < 2, reason="one core: no worker pool")
def test_geardyn_script_starts_the_fork_server_before_typer_and_the_physics():
    out = subprocess.run([sys.executable, "-c", EARLY_CHILD], capture_output=True, text=True,
                         timeout=120, check=True).stdout.split()
    assert out == ["True", "False", "False", "False"]


@pytest.mark.parametrize(("args", "pool"), [
    (["dataset", "s.toml", "-o", "o.zarr"], True),
    (["--quiet", "dataset", "s.toml", "-o", "o.zarr"], True),
    (["-q", "dataset", "s.toml", "--workers", "2", "-o", "o.zarr"], True),
    (["dataset", "s.toml", "-o", "o.zarr", "-j", "1"], False),
    (["dataset", "s.toml", "-o", "o.zarr", "-j1"], False),
    (["dataset", "s.toml", "-o", "o.zarr", "--workers=1"], False),
    (["dataset", "s.toml", "-o", "o.zarr", "--scheduler", "tcp://h:8786"], False),
    (["dataset", "s.toml", "-o", "o.zarr", "--dask=local"], False),
    (["dataset", "--help"], False),
    (["dataset", "s.toml", "-o", "o.zarr", "-j", "two"], False),  # refused by the command
    (["simulate", "run.toml"], False),
    (["--version"], False),
    ([], False),
])
def test_cli_wants_pool_reads_the_dataset_options(args, pool, monkeypatch):
    from geardyn._workers import cli_wants_pool

    monkeypatch.setattr("os.cpu_count", lambda: 2)  # the default --workers: all cores
    assert cli_wants_pool(args) is pool


def test_cli_wants_pool_with_one_core_and_no_workers_option(monkeypatch):
    from geardyn._workers import cli_wants_pool

    monkeypatch.setattr("os.cpu_count", lambda: 1)
    assert cli_wants_pool(["dataset", "s.toml", "-o", "o.zarr"]) is False
    assert cli_wants_pool(["dataset", "s.toml", "-o", "o.zarr", "-j", "2"]) is True


def test_cli_package_is_light_and_app_has_every_command():
    code = ("import sys, geardyn.cli; print('typer' in sys.modules); commands = "
            "geardyn.cli.app.registered_commands; "
            "print(sorted(c.name or c.callback.__name__ for c in commands))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True).stdout.splitlines()
    assert out[0] == "False"
    assert "dataset" in out[1] and "simulate" in out[1] and "analyze" in out[1]
