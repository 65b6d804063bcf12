"""Imported once by the worker pool's fork server: the workers' modules and compiled kernels.

The server imports this module first (``geardyn._workers.WORKER_MODULES``; ``geardyn.datasets``
itself imports nothing), so that what follows runs with the cyclic collector off: numba's and
scipy's imports allocate hundreds of thousands of objects, and the collections they trigger
(each a walk of everything loaded so far) are about a tenth of the server's start-up.

numba loads each kernel from its on-disk cache on first call (~0.3 s, most of it numba's
target set-up on the first). Doing that here, in the fork server, means every worker forked
from it starts with the machine code already in memory. The server is single-threaded at this
point, so forking it is safe.

Then ``gc.freeze()``: what is loaded so far (numba, scipy, the models) moves to the collector's
permanent generation, so neither a worker's collections nor the server's exit walk it again,
and a collection does not touch (copy) the pages a worker shares with the server. The
collector is then on again, for the workers' own objects.
"""

import warnings

from geardyn._workers import collector_paused

with collector_paused():  # off for the imports and the kernels, then gc.freeze()
    # what a worker unpickles and runs: its set-up, the task functions and their modules
    import concurrent.futures.process  # noqa: F401 - the executor's worker loop

    import geardyn.datasets.run  # noqa: F401 - the workers' initializer
    from geardyn.datasets.sample import run_task  # noqa: F401
    from geardyn.dynamics import reference_system, simulate
    from geardyn.signals import indicators

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the workers report the warnings of real samples
        _response = simulate(reference_system(), 0.04, fs=51200.0)
        indicators(_response.signal(location="pinion"), 51200.0, 30.0, teeth=23)
        _response.signal()  # the housing sensor (the default): its own kernel
        # a record of more than three periods: the periodic steady state's kernels as well
        _steady = simulate(reference_system(), 0.12, fs=51200.0)
        _steady.signal(), _steady.mesh_force  # noqa: B018
    del _response, _steady
