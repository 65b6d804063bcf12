"""check_faults: every fault that does not fit the pair raises, naming what and the bound."""

import math

import numpy as np
import pytest

from geardyn import GearDesignError
from geardyn.faults import (
    MissingTooth,
    RootCrack,
    SurfacePit,
    check_faults,
    fault_period_revolutions,
    faults_by_tooth,
    hunting_period_revolutions,
    pit_radii,
)
from geardyn.geometry.spec import Gear, GearPair


def _max_depth(gear, start=0.5, angle_deg=45.0):
    # independent bound: the seed section h_x + h_q vanishes at the tooth tip when
    # h_q = h_c - q sin(alpha) = -h_tip  =>  q = (h_c + h_tip) / sin(alpha)
    x_c, _ = gear.fillet_point(start)
    return (x_c + gear.tip_point[0]) / math.sin(math.radians(angle_deg))


def test_a_valid_scenario_passes(pair):
    faults = [RootCrack(), SurfacePit(tooth=3), SurfacePit(tooth=3, center_radius=24e-3,
              length=0.4e-3), MissingTooth(gear="gear", tooth=83), RootCrack(gear="gear", tooth=5)]
    assert check_faults(pair, faults) is None
    assert check_faults(pair, ()) is None


@pytest.mark.parametrize(
    "faults, match",
    [
        ([RootCrack(tooth=23)], r"faults\[0\]\.tooth must be an integer in \[0, 22\] "
                                r"\(the pinion has 23 teeth\); got 23"),
        ([SurfacePit(), MissingTooth(gear="gear", tooth=84)],
         r"faults\[1\]\.tooth must be an integer in \[0, 83\] \(the gear has 84 teeth\); got 84"),
        ([RootCrack(), RootCrack(depth=2e-3)],
         r"at most one RootCrack; got several on pinion tooth 0"),
        ([MissingTooth(), RootCrack()], r"pinion tooth 0 is missing \(MissingTooth\); it cannot"),
        ([SurfacePit(), SurfacePit()], r"the same fault is listed twice on pinion tooth 0"),
        (["crack:pinion:0"], r"faults\[0\] must be a RootCrack, SurfacePit or MissingTooth; "
                             r"got 'crack:pinion:0' \(use geardyn.faults.parse_fault"),
        ("crack:pinion:0", r"faults must be a list or tuple of fault specs"),
        ([RootCrack(face_length=25e-3)], r"face_length must be in \(0, 0.02\] \(the face width\)"),
        ([RootCrack(depth=15e-3, angle_deg=0.0)],
         r"crack tip must stay outside the rim radius 0.01 m"),
        ([SurfacePit(width=20e-3)], r"width must be in \(0, 0.02\) .*got 0.02"),
        ([SurfacePit(face_center=3e-3)], r"face_center must be in \[0.005, 0.015\].*got 0.003"),
        # the longest pit centred at 24.9 mm: 2 x (arc(25 mm) - arc(24.9 mm)) = 0.23088 mm of
        # involute arc, arc(r) = (r^2 - r_b^2) / (2 r_b), r_b = 21.6129 mm
        ([SurfacePit(center_radius=24.9e-3)], r"must lie on the active flank, radii "
                                              r"\[0.0217523, 0.025\] m: length must be in "
                                              r"\(0, 0.0002309\] m at center_radius=0.0249 m; "
                                              r"got length=0.001, which reaches from r = "),
        ([SurfacePit(center_radius=21.7e-3)], r"center_radius must be in that range; got "
                                              r"center_radius=0.0217 m"),
        # centred on the pitch circle: 2 x (arc(23 mm) - arc(21.7523 mm)) = 2.5835 mm
        ([SurfacePit(length=20e-3)], r"length must be in \(0, 0.002584\] m at center_radius="
                                     r"0.023 m \(the pitch radius\); got length=0.02, which "
                                     r"reaches from below the base circle"),
        ([SurfacePit(depth=1.6e-3)], r"depth must be < 0.001[0-9]* m \(the half-thickness at the "
                                     r"pit's upper edge"),
        ([SurfacePit(), SurfacePit(center_radius=23.5e-3, width=4e-3)], r"overlap both along"),
        ([SurfacePit(width=10e-3, face_center=5e-3), SurfacePit(width=10e-3, face_center=15e-3,
          center_radius=23.4e-3)], r"cover the whole face width 0.02 m at one radius"),
    ],
)
def test_bad_faults_raise_clear_errors(pair, faults, match):
    with pytest.raises(GearDesignError, match=match):
        check_faults(pair, faults)


def test_crack_through_the_tooth_gives_the_depth_limit(pair):
    limit = _max_depth(pair.pinion)
    assert 2.5e-3 < limit < 4e-3  # h_c ~ 2 mm, h_tip ~ 0.7 mm on the reference pinion
    check_faults(pair, [RootCrack(depth=0.99 * limit)])  # past the centre line but not through
    with pytest.raises(GearDesignError, match=rf"cuts the tooth through: depth must be < "
                                              rf"{limit:.4g} m at angle_deg=45"):
        check_faults(pair, [RootCrack(depth=1.01 * limit)])
    # the same limit for one slice of a sliced crack
    with pytest.raises(GearDesignError, match="cuts the tooth through"):
        check_faults(pair, [RootCrack(depth=0.5e-3, depth_end=1.02 * limit, slices=50)])


def test_pit_edges_on_the_active_flank_pass(pair):
    low, high = pair.pinion_active_radii
    s = lambda r: (r**2 - pair.pinion.base_radius**2) / (2 * pair.pinion.base_radius)  # noqa: E731
    # a pit whose lower edge is 1 nm above the start of active profile: allowed
    s_centre = s(low) + 0.5e-3 + 1e-9
    centre = math.sqrt(pair.pinion.base_radius**2 + 2 * pair.pinion.base_radius * s_centre)
    pit = SurfacePit(center_radius=centre, depth=0.2e-3)
    assert pit_radii(pair.pinion, pit)[0] == pytest.approx(low, abs=1e-8)
    check_faults(pair, [pit])


def test_hunting_period_and_fault_period():
    # 23 and 84 are coprime: lcm = 1932 meshes = 84 pinion revolutions
    ref = GearPair(Gear(23, 2e-3, 20e-3), Gear(84, 2e-3, 20e-3))
    assert hunting_period_revolutions(ref) == 84
    assert fault_period_revolutions(ref, [RootCrack(), MissingTooth(tooth=4)]) == 1
    assert fault_period_revolutions(ref, [RootCrack(), SurfacePit(gear="gear")]) == 84
    # 20 x 50: gcd 10, lcm 100 meshes = 5 pinion revolutions = 2 gear revolutions
    assert hunting_period_revolutions(GearPair(Gear(20, 2e-3, 20e-3), Gear(50, 2e-3, 20e-3))) == 5


def test_faults_by_tooth_groups_per_gear_and_tooth():
    groups = faults_by_tooth([RootCrack(), SurfacePit(gear="gear"), SurfacePit()])
    assert groups == {("pinion", 0): (RootCrack(), SurfacePit()),
                      ("gear", 0): (SurfacePit(gear="gear"),)}
    assert np.all([isinstance(v, tuple) for v in groups.values()])
