"""The reference pair of the seed's rig, with the bores of ``reference_system`` (10 / 20 mm)."""

import pytest

from geardyn.geometry.spec import Gear, GearPair


@pytest.fixture(scope="session")
def reference_pair():
    return GearPair(Gear(23, 2e-3, 20e-3, bore_radius=10e-3),
                    Gear(84, 2e-3, 20e-3, bore_radius=20e-3))
