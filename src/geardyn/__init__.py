"""geardyn: vibration of healthy and faulty spur gear pairs, from rack-cut tooth geometry to
housing acceleration.

The public names below are imported lazily, so that ``import geardyn`` (and the command line)
stays fast and a stage is loaded only when it is used.
"""

from __future__ import annotations

from importlib import import_module
from pathlib import Path

from geardyn._kernel_cache import refresh as _refresh_kernel_cache

# before any kernel is compiled or loaded: drop numba's cache if a kernel source changed
_refresh_kernel_cache(Path(__file__).resolve().parent)


def _version() -> str:
    """The installed version; read on first use of ``__version__`` (importlib.metadata is
    about 50 ms of the start of the command line, before a dataset's fork server starts)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("geardyn")
    except PackageNotFoundError:  # running from a source tree that was not installed
        return "0+unknown"


__version__: str  # set by __getattr__ on first use


# public name -> module that defines it; names in _MODULES are the modules themselves
_MODULES = {"iso6336", "signals", "datasets", "plots", "measurement"}
_EXPORTS = {
    "GearDesignError": "geardyn._errors",
    "GearDesignWarning": "geardyn._errors",
    # geometry
    "Material": "geardyn.geometry.spec",
    "STEEL": "geardyn.geometry.spec",
    "Gear": "geardyn.geometry.spec",
    "GearPair": "geardyn.geometry.spec",
    "ToothProfile": "geardyn.geometry.spec",
    # stiffness
    "tooth_compliance": "geardyn.stiffness.potential_energy",
    "ToothCompliance": "geardyn.stiffness.potential_energy",
    "mesh_stiffness": "geardyn.stiffness.tvms",
    "MeshStiffness": "geardyn.stiffness.tvms",
    "iso6336": "geardyn.stiffness.iso6336",
    # faults
    "RootCrack": "geardyn.faults",
    "SurfacePit": "geardyn.faults",
    "MissingTooth": "geardyn.faults",
    # dynamics
    "GearSystem": "geardyn.dynamics.model",
    "GearErrors": "geardyn.dynamics.errors",
    "reference_system": "geardyn.dynamics.model",
    "simulate": "geardyn.dynamics.simulate",
    "simulate_batch": "geardyn.dynamics.simulate",
    "Response": "geardyn.dynamics.simulate",
    # recordings (measured or simulated files)
    "read_recording": "geardyn.io",
    "Recording": "geardyn.io",
    # the pipeline
    "Scenario": "geardyn.scenario",
    "ScenarioResult": "geardyn.scenario",
    "StiffnessOptions": "geardyn.scenario",
    "Sensor": "geardyn.scenario",
    "Noise": "geardyn.scenario",
    # analysis and figures
    "signals": "geardyn.signals",
    "measurement": "geardyn.measurement",
    "MeasurementChain": "geardyn.measurement",
    "datasets": "geardyn.datasets",
    "plots": "geardyn.plots",
    "plot_tooth": "geardyn.plots",
    "plot_mesh_stiffness": "geardyn.plots",
}

__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str):
    if name == "__version__":
        globals()[name] = _version()
        return globals()[name]
    try:
        module_name = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'geardyn' has no attribute {name!r}") from None
    module = import_module(module_name)
    value = module if name in _MODULES else getattr(module, name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)
