"""The seed's reference pair (23 x 84 teeth, m = 2 mm, 20 mm face), bores of reference_system."""

import pytest

from geardyn.geometry.spec import Gear, GearPair


@pytest.fixture(scope="session")
def pair():
    return GearPair(Gear(23, 2e-3, 20e-3, bore_radius=10e-3),
                    Gear(84, 2e-3, 20e-3, bore_radius=20e-3))


@pytest.fixture(scope="session")
def pinion(pair):
    return pair.pinion
