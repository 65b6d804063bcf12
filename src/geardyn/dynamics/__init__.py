"""6-DOF dynamics of a spur gear pair: ``GearSystem`` -> ``simulate`` -> ``Response``.

``model`` holds the validated system spec and the linearised model, ``simulate`` the run
preparation, batch runs and the result type, ``_kernels`` every numba kernel.
"""

from geardyn.dynamics.model import DOF_NAMES, GearSystem, reference_system
from geardyn.dynamics.simulate import (
                                       Response,
                                       SimulationDivergedError,
                                       mesh_table,
                                       simulate,
                                       simulate_batch,
                                       static_deflection,
)

__all__ = ["DOF_NAMES", "GearSystem", "Response", "SimulationDivergedError", "mesh_table",
           "reference_system", "simulate", "simulate_batch", "static_deflection"]
