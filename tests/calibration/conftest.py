"""The 23/46 rig of the gear0 example (examples/gear0_rig.toml), as a factory fixture."""

from __future__ import annotations

import warnings

import pytest

import geardyn
from geardyn.dynamics import Housing


def _rig_23_46(**overrides):
    pinion = geardyn.Gear(23, 2e-3, 20e-3, bore_radius=10e-3)
    gear = geardyn.Gear(46, 2e-3, 20e-3, bore_radius=15e-3)
    values = dict(pair=geardyn.GearPair(pinion, gear), pinion_mass=0.5, gear_mass=1.5,
                  pinion_inertia=1.5e-4, gear_inertia=2.0e-3, bearing_stiffness=1e8,
                  bearing_damping=1000.0, pinion_torque=10.0, pinion_speed_rpm=2000.0,
                  backlash=1e-4, housing=Housing(15.0, mount_frequency_hz=300.0))
    values.update(overrides)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", geardyn.GearDesignWarning)
        return geardyn.GearSystem(**values)


@pytest.fixture(scope="session")
def rig_23_46():
    """``rig_23_46(**GearSystem overrides)`` -> GearSystem (23/46, 2000 rpm, housing 15 kg)."""
    return _rig_23_46
