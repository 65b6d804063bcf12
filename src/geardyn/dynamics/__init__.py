"""6-DOF dynamics of a spur gear pair: ``GearSystem`` -> ``simulate`` -> ``Response``.

``model`` holds the validated system spec and the linearised model, ``simulate`` the run
preparation, batch runs and the result type, ``housing`` the housing transfer path (the bearing
forces through a rigid housing on its mounts), ``_kernels`` every numba kernel.
"""

from geardyn.dynamics.errors import GearErrors
from geardyn.dynamics.housing import (
    Housing,
    bearing_force,
    gear_interface_stiffness,
    housing_acceleration,
)
from geardyn.dynamics.model import DOF_NAMES, GearSystem, reference_system
from geardyn.dynamics.simulate import (
                                       Response,
                                       SimulationDivergedError,
                                       mesh_table,
                                       simulate,
                                       simulate_batch,
                                       static_deflection,
)

__all__ = ["DOF_NAMES", "GearErrors", "GearSystem", "Housing", "Response",
           "SimulationDivergedError", "bearing_force", "gear_interface_stiffness",
           "housing_acceleration", "mesh_table",
           "reference_system", "simulate", "simulate_batch", "static_deflection"]
