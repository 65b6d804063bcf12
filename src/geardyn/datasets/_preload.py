"""Imported once by the worker pool's fork server: load the compiled kernels before forking.

numba loads each kernel from its on-disk cache on first call (~0.5 s for the integrator). Doing
that here, in the fork server, means every worker forked from it starts with the machine code
already in memory. The server is single-threaded at this point, so forking it is safe.

Then ``gc.freeze()``: what is loaded so far (numba, scipy, the models) moves to the collector's
permanent generation, so neither a worker's collections nor the server's exit walk it again,
and a collection does not touch (copy) the pages a worker shares with the server.
"""

import gc
import warnings

from geardyn.dynamics import reference_system, simulate
from geardyn.signals import indicators

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # the workers report the warnings of real samples
    _response = simulate(reference_system(), 0.04, fs=51200.0)
    indicators(_response.signal(location="pinion"), 51200.0, 30.0, teeth=23)
    _response.signal()  # the housing sensor (the default): its own kernel, bearing_force_decimate
    # a record of more than three periods: the periodic steady state's kernels as well
    _steady = simulate(reference_system(), 0.12, fs=51200.0)
    _steady.signal(), _steady.mesh_force  # noqa: B018
del _response, _steady
gc.freeze()
