"""The worker pool's fork server (``geardyn._workers``): started with Ctrl-C ignored.

The server ignores SIGINT by itself only after its imports (a second or two); a Ctrl-C of a
``geardyn dataset`` run in that window printed the server's KeyboardInterrupt traceback after
the run had already stopped. It is now spawned with SIGINT ignored, which it inherits.
"""

import multiprocessing
import signal
import sys
from pathlib import Path

import pytest

from geardyn._workers import pool_context


def _ignored(pid: int) -> set[int]:
    """Signals ignored by process ``pid`` (the SigIgn mask of /proc/PID/status)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigIgn:"):
            mask = int(line.split()[1], 16)
            return {n for n in range(1, 65) if mask >> (n - 1) & 1}
    raise AssertionError("no SigIgn line")


@pytest.mark.skipif(not sys.platform.startswith("linux")
                    or "forkserver" not in multiprocessing.get_all_start_methods(),
                    reason="the fork server and /proc are Linux's")
def test_fork_server_ignores_ctrl_c_from_its_start():
    from multiprocessing import forkserver

    server = forkserver._forkserver  # type: ignore[attr-defined]
    server._stop()  # a server left by an earlier test has long finished its imports
    before = signal.getsignal(signal.SIGINT)
    pool_context(start=True)
    try:
        # read at once: the server is still starting Python or importing the physics
        assert signal.SIGINT in _ignored(server._forkserver_pid)
        assert signal.getsignal(signal.SIGINT) is before  # this process's handler is back
    finally:
        server._stop()
