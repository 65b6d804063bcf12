"""No public call returns a record whose labels disagree with its signal.

A response or a mesh record carries ``faults``: the label a dataset or a report will attach.
The test regenerates every returned signal from its label alone, through the plainest call
(``simulate(system, duration, faults=label)``), and requires the same signal; and every way of
giving a label that the signal would not carry (faults beside a record that lacks them, a
record of another pair, a gear-tooth record that does not span the hunting period, a fault
that never meshes in the record) must be refused. The issue-13 case: faults given with a
precomputed healthy stiffness were recorded while the healthy signal was returned.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

import geardyn
from geardyn import (
    Gear,
    GearDesignError,
    GearPair,
    MissingTooth,
    RootCrack,
    SurfacePit,
    mesh_stiffness,
    simulate,
    simulate_batch,
)
from geardyn.faults import fault_period_revolutions

DURATION, SETTLE = 0.02, 0.0
LABELS = {
    "healthy": (),
    "pinion-crack": (RootCrack(tooth=2, depth=1.5e-3),),
    "pinion-pit-and-missing": (SurfacePit(tooth=5), MissingTooth(tooth=9)),
    "gear-missing-tooth": (MissingTooth(gear="gear", tooth=0),),
}


@pytest.fixture(autouse=True)
def _quiet_design_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", geardyn.GearDesignWarning)
        yield


@pytest.fixture(scope="module")
def system():
    return geardyn.reference_system(contact="geometric")


def _record(system, faults):
    # what simulate computes from faults alone: the default grid over the fault's period
    return mesh_stiffness(system.pair, faults=faults,
                          revolutions=fault_period_revolutions(system.pair, faults))


def _from_label(system, response):
    return simulate(system, DURATION, faults=response.faults, settle=SETTLE).signal()


def _same(a, b):
    # one computation repeated: equal to rounding (1e-11 of the peak, HELPERS.md)
    np.testing.assert_allclose(a, b, rtol=0.0, atol=1e-11 * np.abs(b).max())


@pytest.mark.parametrize("name", list(LABELS))
def test_every_way_of_giving_faults_returns_the_signal_of_its_label(system, name):
    faults = LABELS[name]
    record = _record(system, faults)
    calls = {
        "faults": lambda: simulate(system, DURATION, faults=faults, settle=SETTLE),
        "record": lambda: simulate(system, DURATION, stiffness=record, settle=SETTLE),
        "both": lambda: simulate(system, DURATION, faults=faults, stiffness=record, settle=SETTLE),
        "both-reordered": lambda: simulate(system, DURATION, faults=tuple(reversed(faults)),
                                           stiffness=record, settle=SETTLE),
        "batch-faults": lambda: simulate_batch([system], DURATION, faults=faults,
                                               settle=SETTLE)[0],
        "batch-record": lambda: simulate_batch([system], DURATION, stiffness=record,
                                               settle=SETTLE)[0],
    }
    for how, call in calls.items():
        r = call()
        assert set(r.faults) == set(faults), how
        _same(r.signal(), _from_label(system, r))
    # and the label changes the signal: a fault is not lost on the way
    if faults:
        healthy = simulate(system, DURATION, settle=SETTLE).signal()
        assert np.abs(calls["record"]().signal() - healthy).max() > 1e-3 * np.abs(healthy).max()


def test_issue_13_faults_beside_a_healthy_record_are_refused_not_ignored(system):
    # before: r.faults == (MissingTooth(),) with the healthy signal (peak 705 m/s^2 vs 4052)
    record = mesh_stiffness(system.pair, points_per_mesh=50)
    with pytest.raises(GearDesignError, match=r"faults must be those of the stiffness record "
                                              r"\(none\) when both are given"):
        simulate(system, 0.05, stiffness=record, faults=[MissingTooth()])
    cracked = mesh_stiffness(system.pair, points_per_mesh=50, faults=[RootCrack()])
    with pytest.raises(GearDesignError, match=r"faults must be those of the stiffness record"):
        simulate(system, 0.05, stiffness=cracked, faults=[RootCrack(depth=2e-3)])
    with pytest.raises(GearDesignError, match=r"faults must be those of the stiffness record"):
        simulate_batch([system], 0.05, stiffness=record, faults=[MissingTooth()])


def test_a_record_of_another_pair_is_refused(system):
    other = GearPair(Gear(30, 2e-3, 0.02), Gear(60, 2e-3, 0.02))
    record = mesh_stiffness(other, points_per_mesh=50)
    for s in (system, dataclasses.replace(system, contact="extended")):
        with pytest.raises(GearDesignError, match=r"stiffness must be a record of the system's "
                                                  r"pair \(23/84 teeth.*got a record of 30/60"):
            simulate(s, 0.02, stiffness=record)
    # an equal pair built again is the same pair: accepted
    again = GearPair(Gear(23, 2e-3, 20e-3, bore_radius=10e-3),
                     Gear(84, 2e-3, 20e-3, bore_radius=20e-3))
    simulate(system, 0.005, stiffness=mesh_stiffness(again, points_per_mesh=20), settle=0.0)


def test_a_gear_fault_record_must_span_the_hunting_period(system):
    # gear tooth 3 meshes in the first pinion revolution, but a 1-revolution table repeated
    # would bring it back every pinion turn instead of every gear turn (84 / 23 times as often)
    # (mesh_stiffness covers the hunting period by default: ask for 1 revolution)
    short = mesh_stiffness(system.pair, revolutions=1, points_per_mesh=8,
                           faults=[MissingTooth(gear="gear", tooth=3)])
    with pytest.raises(GearDesignError, match=r"stiffness.revolutions must be a multiple of 84 "
                                              r".*got 1"):
        simulate(system, 0.02, stiffness=short)


def test_a_fault_that_never_meshes_in_the_record_is_refused(system):
    # gear tooth 40 first meshes at pinion angle 2 pi 40 / 23: in revolution 2
    with pytest.raises(GearDesignError, match=r"revolutions must be >= 2 for faults\[0\] "
                                              r"\(MissingTooth on gear tooth 40\).*got "
                                              r"revolutions=1"):
        mesh_stiffness(system.pair, revolutions=1, points_per_mesh=8,
                       faults=[MissingTooth(gear="gear", tooth=40)])
    ms = mesh_stiffness(system.pair, points_per_mesh=8, revolutions=2,
                        faults=[MissingTooth(gear="gear", tooth=40)])
    assert np.any(ms.pair_stiffness[ms.gear_tooth == 40] == 0.0)
    # by default the record covers the hunting period, 84 = lcm(23, 84) / 23 revolutions
    assert mesh_stiffness(system.pair, points_per_mesh=8,
                          faults=[MissingTooth(gear="gear", tooth=40)]).revolutions == 84
