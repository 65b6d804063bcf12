"""gmsh leaves the process's signals as Python set them (``stiffness.fe._gmsh``).

gmsh's first ``initialize`` in a process sets SIGPIPE back to terminate; before the fix a write
to a pipe without a reader, after any FE mesh, killed the interpreter with exit status 141
instead of raising ``BrokenPipeError`` (``make test`` died that way at random in the dataset
tests that stop worker pools, after the FE tests had run). Checked in a new interpreter: the
reset happens once per process.
"""

from __future__ import annotations

import subprocess
import sys

CHILD = """
import os
from geardyn.stiffness.fe.shapes import annulus_mesh
annulus_mesh(0.01, 0.02, 0.004)  # gmsh initialised and finalised
read, write = os.pipe()
os.close(read)
try:
    os.write(write, b"x")  # no reader: SIGPIPE, which must stay ignored
except BrokenPipeError:
    print("BrokenPipeError")
"""


def test_a_write_to_a_closed_pipe_after_an_fe_mesh_raises_instead_of_killing():
    run = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, (run.returncode, run.stderr[-2000:])  # -13: killed by SIGPIPE
    assert run.stdout.strip() == "BrokenPipeError"
