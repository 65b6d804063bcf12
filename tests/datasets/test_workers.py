"""The worker pool's fork server (``geardyn._workers``): started with Ctrl-C ignored.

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
