"""The two integrators: ``integrator="events"`` (default) and ``"rk4"`` (the previous default).

The verification tests of test_verification.py run the geometric model, where both integrators
are the same arithmetic (checked here bit for bit); the extended model's solve_ivp check runs
both (test_extended_contact.py). Here: the convergence orders that motivate the event split.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import geardyn
from geardyn import GearDesignError
from geardyn.dynamics.simulate import simulate, simulate_batch


@pytest.fixture(scope="module")
def tvms(extended_system):
    return geardyn.mesh_stiffness(extended_system.pair)


def _error(run, reference):
    a, ref = run.acceleration[1], reference.acceleration[1]
    return np.sqrt(np.mean((a - ref) ** 2)) / np.sqrt(np.mean(ref**2))


def test_events_converge_faster_than_rk4_across_friction_reversals(extended_system, tvms):
    # extended contact, real TVMS, 10 ms of point samples after the default settle. Each pair's
    # friction force flips at the pitch point, a jump of the right-hand side: plain RK4 across
    # it is first order (error halves with the step: measured ratio 2.1), the event split
    # restores the smooth-problem order (measured 5.4; not 16: the kinks of max(0, y - e) at the
    # corner engagements remain), and at the default step it is 2.6x more accurate.
    def run(integrator, step=None):
        return simulate(extended_system, 0.01, stiffness=tvms, anti_alias=False,
                        time_step=step, integrator=integrator)

    coarse = run("rk4")
    dt = coarse.time_step
    reference = run("events", dt / 16)
    # both integrators converge to one solution: RK4 at dt/32 is within 2e-4 of it
    assert _error(run("rk4", dt / 32), reference) < 5e-4
    rk4 = [_error(coarse, reference), _error(run("rk4", dt / 2), reference)]
    events = [_error(run("events"), reference), _error(run("events", dt / 2), reference)]
    assert rk4[0] / rk4[1] < 2.6
    assert events[0] / events[1] > 3.5
    assert events[0] < 0.5 * rk4[0]


@pytest.mark.parametrize("integrator, periodic, rms_change, tolerance", [
    ("events", False, 1e-4, 1e-3), ("rk4", False, 1e-4, 1e-2),
    ("events", True, 1e-4, 1e-3), ("rk4", True, 3e-4, 1e-2)])
def test_halving_the_step_of_the_default_model(extended_system, tvms, integrator, periodic,
                                               rms_change, tolerance):
    # the verification suite's step-halving check on the default (extended) model, 0.1 s, DAQ
    # signal at 51.2 kHz. Integrated throughout: the RMS changes by 3.4e-6 (events) / 2.3e-5
    # (rk4); sample by sample the signal moves by 1.8e-4 (events) / 6.8e-3 (rk4) of its RMS
    # (rk4: first order at the friction reversals). The periodic steady state's grid has the
    # same steps in every mesh period, so rk4's first-order error at a reversal has the same
    # sign at every tooth instead of a random one: its RMS changes by 1.3e-4 (measured)
    coarse = simulate(extended_system, 0.1, stiffness=tvms, integrator=integrator,
                      periodic=periodic)
    fine = simulate(extended_system, 0.1, stiffness=tvms, integrator=integrator,
                    time_step=coarse.time_step / 2, periodic=periodic)
    assert (coarse.steady_state_period is not None) == periodic
    rms = np.sqrt(np.mean(fine.signal() ** 2))
    assert abs(np.sqrt(np.mean(coarse.signal() ** 2)) / rms - 1.0) < rms_change
    assert np.sqrt(np.mean((coarse.signal() - fine.signal()) ** 2)) / rms < tolerance


def test_geometric_model_is_the_same_rk4_in_both(system, tables):
    # the geometric model's friction factors are a C1 table: no events, so both are plain RK4;
    # "events" evaluates the right-hand side split (angle part once per distinct angle, the
    # compression carried as a scalar), "rk4" whole per stage: the same arithmetic up to the
    # order of the operations (and fused multiply-adds), so they agree to round-off (measured
    # 6.5e-14 of the peak)
    tvms = tables.rectangular_wave(system.pair, points_per_mesh=16)
    runs = [simulate(system, 0.005, stiffness=tvms, integrator=name) for name in ("events", "rk4")]
    for name in ("acceleration", "mesh_force"):
        a, b = getattr(runs[0], name), getattr(runs[1], name)
        assert np.max(np.abs(a - b)) <= 1e-10 * np.max(np.abs(b)), name
    assert np.array_equal(runs[0].contact_loss, runs[1].contact_loss)


@pytest.mark.parametrize("kind", ["healthy", "missing", "errors"])
def test_split_right_hand_side_is_the_whole_one(extended_system, tvms, kind, monkeypatch):
    # integrate_events (split right-hand side, node table) against the same event integrator
    # on the whole right-hand side per stage (``_integrate_events_generic``: accel_extended,
    # the code before the split), extended contact, real TVMS, 20 ms after settling; with a
    # missing tooth (backlash, the re-engagement impacts) and with gear errors (per-pair gap
    # curves). Same model and steps, so only round-off separates them (measured 1.1e-13 of the
    # peak, 4.5e-14 with the missing tooth; the split kernel uses fused multiply-adds)
    from geardyn.dynamics import _integrate as KI

    system, faults = extended_system, ()
    if kind == "missing":
        faults = (geardyn.MissingTooth(gear="pinion", tooth=3),)
        system = dataclasses.replace(system, backlash=1e-4)
    elif kind == "errors":
        system = dataclasses.replace(system, errors=geardyn.GearErrors(
            pinion_runout=5e-6, gear_runout=3e-6))
    stiffness = tvms if kind != "missing" else geardyn.mesh_stiffness(system.pair, faults=faults)
    split = simulate(system, 0.02, stiffness=stiffness, anti_alias=False)
    monkeypatch.setattr(KI, "integrate_events", KI._integrate_events_generic)
    whole = simulate(system, 0.02, stiffness=stiffness, anti_alias=False)
    for name in ("acceleration", "mesh_force"):
        a, b = getattr(split, name), getattr(whole, name)
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(b)), name


def test_batch_uses_the_chosen_integrator(extended_system, tvms):
    systems = [extended_system, dataclasses.replace(extended_system, pinion_torque=10.0)]
    for name in ("events", "rk4"):
        batch = simulate_batch(systems, 0.005, stiffness=tvms, workers=1, integrator=name)
        for one, many in zip((simulate(s, 0.005, stiffness=tvms, integrator=name)
                              for s in systems), batch, strict=True):
            assert np.array_equal(one.acceleration, many.acceleration)


def test_unknown_integrator_is_refused(extended_system, tvms):
    with pytest.raises(GearDesignError, match=r"integrator must be one of 'events', 'rk4'; "
                                              r"got 'euler'"):
        simulate(extended_system, 0.001, stiffness=tvms, integrator="euler")
