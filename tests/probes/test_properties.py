"""Fuzzed designs, faults and runs: any input is either refused cleanly or gives a sane result.

Hypothesis draws gear pairs, fault combinations on any tooth of either gear, and operating
points. The laws checked come from the physics, not from the code: a stiffness is finite and
non-negative, a healthy mesh is never without a loaded pair (contact ratio >= 1) and repeats
every mesh period 2 pi / z_p, a fault only removes material or contact width (never stiffer,
and only on the pairs that carry the faulted tooth), and a run stays finite with no tensile
mesh force (a negative force is the back flanks' push across the backlash). The example
budgets are fixed and small, so the file runs in seconds.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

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
)
from geardyn.faults import fault_period_revolutions

POINTS = 16  # angle steps per mesh: coarse, the laws hold at any resolution
FAST = settings(max_examples=30, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])


@pytest.fixture(autouse=True)
def _quiet_design_warnings():
    with warnings.catch_warnings():  # undercut, fit-range notes: expected for random designs
        warnings.simplefilter("ignore", geardyn.GearDesignWarning)
        yield


designs = st.fixed_dictionaries({
    "z_p": st.integers(8, 60), "ratio": st.floats(1.0, 5.0),
    "module": st.sampled_from([1e-3, 2e-3, 5e-3]), "width": st.floats(5e-3, 60e-3),
    "angle": st.sampled_from([14.5, 20.0, 25.0]), "x_p": st.floats(-0.3, 0.6),
    "x_g": st.floats(-0.3, 0.6), "rho": st.floats(0.1, 0.38),
})


def _pair(d) -> GearPair:
    common = dict(module=d["module"], face_width=d["width"], pressure_angle_deg=d["angle"],
                  tip_radius_coef=d["rho"])
    z_g = max(8, round(d["z_p"] * d["ratio"]))
    return GearPair(Gear(d["z_p"], profile_shift=d["x_p"], **common),
                    Gear(z_g, profile_shift=d["x_g"], **common))


@FAST
@given(d=designs)
def test_any_accepted_design_has_a_finite_positive_mesh_periodic_tvms(d):
    try:
        pair = _pair(d)
        ms = mesh_stiffness(pair, points_per_mesh=POINTS)
    except GearDesignError:
        return  # refused cleanly (pointed tip, interference, contact ratio < 1...)
    assert np.all(np.isfinite(ms.total)) and np.all(np.isfinite(ms.pair_stiffness))
    assert np.all(ms.pair_stiffness >= 0.0)
    # contact ratio >= 1: some pair is always loaded, so the healthy TVMS never drops to 0
    assert ms.total.min() > 0.0
    assert np.all(ms.pairs_in_contact >= 1)
    # every pair meshes alike, so the healthy TVMS repeats each mesh period (POINTS steps)
    per_mesh = ms.total.reshape(pair.pinion.teeth, POINTS)
    np.testing.assert_allclose(per_mesh, np.broadcast_to(per_mesh[0], per_mesh.shape),
                               rtol=1e-12)


def _fault(kind, side, tooth, a, b, c):
    if kind == "crack":
        return RootCrack(gear=side, tooth=tooth, depth=0.2e-3 + 2.5e-3 * a,
                         angle_deg=20.0 + 50.0 * b, start=c)
    if kind == "pit":
        return SurfacePit(gear=side, tooth=tooth, length=0.2e-3 + 1.5e-3 * a,
                          width=1e-3 + 12e-3 * b, depth=0.05e-3 + 0.6e-3 * c)
    return MissingTooth(gear=side, tooth=tooth)


faults_st = st.lists(
    st.builds(_fault, st.sampled_from(["crack", "pit", "missing"]),
              st.sampled_from(["pinion", "gear"]), st.integers(0, 22),
              st.floats(0, 1), st.floats(0, 1), st.floats(0, 1)),
    min_size=1, max_size=3)


@pytest.fixture(scope="module")
def pair():
    return geardyn.reference_system().pair


@pytest.fixture(scope="module")
def healthy(pair):
    return mesh_stiffness(pair, points_per_mesh=POINTS)


@FAST
@given(faults=faults_st)
def test_a_fault_never_stiffens_and_changes_only_the_pairs_of_its_tooth(pair, healthy, faults):
    try:
        faulty = mesh_stiffness(pair, faults=faults, points_per_mesh=POINTS,
                                revolutions=fault_period_revolutions(pair, faults))
    except GearDesignError:
        return  # a fault that does not fit this tooth (through the tooth, off the flank...)
    reps = faulty.revolutions
    k0 = np.tile(healthy.pair_stiffness, reps)
    assert np.all(np.isfinite(faulty.pair_stiffness)) and np.all(faulty.pair_stiffness >= 0.0)
    # a crack or a pit removes material (or contact width), a missing tooth its pairs: never
    # stiffer, pair by pair and in total
    assert np.all(faulty.pair_stiffness <= k0 * (1.0 + 1e-12))
    assert np.all(faulty.total <= np.tile(healthy.total, reps) * (1.0 + 1e-12))
    # the pairs whose two teeth are healthy keep the healthy stiffness exactly
    faulted = np.zeros(k0.shape, dtype=bool)
    for f in faults:
        teeth = faulty.pinion_tooth if f.gear == "pinion" else faulty.gear_tooth
        faulted |= teeth == f.tooth
    np.testing.assert_array_equal(faulty.pair_stiffness[~faulted], k0[~faulted])
    # ... and every faulted tooth is visibly softer somewhere: its label is in the record
    for f in faults:
        teeth = faulty.pinion_tooth if f.gear == "pinion" else faulty.gear_tooth
        hit = teeth == f.tooth
        assert np.any(faulty.pair_stiffness[hit] < k0[hit] * (1.0 - 1e-9)), f


@pytest.fixture(scope="module")
def records(pair):
    """A few mesh records (healthy, cracked, pitted, missing tooth) with their corner zones."""
    cases = [(), (RootCrack(depth=1.5e-3),), (SurfacePit(),), (MissingTooth(tooth=4),)]
    return [mesh_stiffness(pair, faults=f, points_per_mesh=POINTS, extension_gap=200e-6)
            for f in cases]


runs = st.fixed_dictionaries({
    "record": st.integers(0, 3), "contact": st.sampled_from(["geometric", "extended"]),
    "pinion_speed_rpm": st.floats(300.0, 6000.0), "pinion_torque": st.floats(1.0, 200.0),
    "friction_coefficient": st.floats(0.0, 0.1), "mesh_damping_ratio": st.floats(0.02, 0.15),
})


@FAST
@given(run=runs)
def test_any_run_stays_finite_pushes_only_and_carries_its_records_faults(records, run):
    run = dict(run)
    record = records[run.pop("record")]
    system = dataclasses.replace(geardyn.reference_system(), **run)
    r = simulate(system, 0.01, stiffness=record, settle=0.0)
    x = r.signal()
    assert x.shape == (round(0.01 * r.fs),) and np.all(np.isfinite(x))
    assert np.all(np.isfinite(r.transmission_error))
    # teeth push, never pull: F >= 0 on the drive flanks; F < 0 only as the push of the back
    # flanks, once the rebound has closed the backlash (y < -b; found by this test: a missing
    # tooth makes the pinion fly through the gap)
    assert np.all(np.isfinite(r.mesh_force))
    back = r.mesh_force < 0.0
    if back.any():
        assert system.backlash > 0.0
        assert np.all(r.transmission_error[back] < 0.0)
    assert r.faults == record.faults  # the label is the record's, whatever the call
    # the static load T_p / R_bp is carried on average (force balance over whole meshes)
    mean_force = r.mesh_force.mean()
    static = system.pinion_torque / system.pinion_base_radius
    n_mesh = 0.01 * system.pinion_speed_rpm / 60.0 * system.pair.pinion.teeth
    if n_mesh >= 3 and not record.faults:  # several meshes: the dynamic part averages out
        assert math.isclose(mean_force, static, rel_tol=0.25)
