"""simulate / simulate_batch / Response: the API, the anti-alias filter, errors, the real TVMS."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import geardyn
from geardyn import GearDesignError
from geardyn.dynamics import _integrate as KI
from geardyn.dynamics.simulate import (
    SimulationDivergedError,
    _allocate,
    _plan,
    _raise_if_diverged,
    simulate,
    simulate_batch,
)
from geardyn.faults import MissingTooth, RootCrack, fault_period_revolutions


@pytest.fixture(scope="module")
def tvms(system):
    return geardyn.mesh_stiffness(system.pair)


def test_response_shapes_time_and_angle(system, tvms):
    r = simulate(system, 0.01, stiffness=tvms)
    n = round(0.01 * 51200)
    assert r.time.shape == (n,) and r.acceleration.shape == (6, n)
    assert r.displacement.shape == r.velocity.shape == (6, n)
    assert r.mesh_force.shape == r.transmission_error.shape == r.contact_loss.shape == (n,)
    assert r.time[1] - r.time[0] == pytest.approx(1 / 51200, rel=1e-12)
    # the default settle is whole pinion revolutions: the record starts at pinion angle 0
    turns = r.start_time * system.pinion_rotation_hz
    assert turns == pytest.approx(round(turns), abs=1e-9) and round(turns) >= 1
    assert abs(math.remainder(r.pinion_angle[0], 2 * math.pi)) < 1e-9


def test_signal_projects_bearing_motion_on_a_direction(system, tvms):
    r = simulate(system, 0.005, stiffness=tvms)
    # default direction: along the line of action (90 deg from x); default location: housing
    assert np.array_equal(r.signal(location="pinion"), r.signal(90.0, "pinion"))
    assert np.array_equal(r.signal(), r.signal(90.0, "housing"))
    scale = np.abs(r.acceleration[1]).max()
    assert np.allclose(r.signal(location="pinion"), r.acceleration[1], rtol=0, atol=1e-12 * scale)
    a45 = r.signal(45.0, location="gear", quantity="velocity")
    assert np.allclose(a45, (r.velocity[3] + r.velocity[4]) / math.sqrt(2), rtol=1e-12)
    with pytest.raises(GearDesignError, match="location must be one of 'housing', 'pinion', "
                                              "'gear'; got 'casing'"):
        r.signal(location="casing")
    with pytest.raises(GearDesignError, match="quantity must be one of"):
        r.signal(quantity="jerk")


def test_to_xarray_carries_axes_and_units(system, tvms):
    ds = simulate(system, 0.002, stiffness=tvms).to_xarray()
    assert list(ds.dof.values) == ["x_p", "y_p", "theta_p", "x_g", "y_g", "theta_g"]
    assert ds.acceleration.dims == ("dof", "time") and ds.attrs["fs"] == 51200.0
    assert ds.time.attrs["units"] == "s" and ds.mesh_force.attrs["units"] == "N"
    # nominal pinion angle: omega_p (start + t); 1800 rpm = 60 pi rad/s
    assert float(ds.pinion_angle[1] - ds.pinion_angle[0]) == pytest.approx(60 * math.pi / 51200)


def test_the_real_mesh_stiffness_path(system, tvms):
    computed = simulate(system, 0.005)
    given = simulate(system, 0.005, stiffness=tvms)
    assert np.array_equal(computed.acceleration, given.acceleration)
    faulted = simulate(system, 0.005, faults=(MissingTooth(),))
    assert faulted.faults == (MissingTooth(),)
    # a gear-tooth fault repeats over the hunting period: 84 / gcd(23, 84) = 84 revolutions
    assert fault_period_revolutions(system.pair, (RootCrack(gear="gear"),)) == 84
    assert fault_period_revolutions(system.pair, (RootCrack(),)) == 1


def test_anti_alias_filter_removes_a_mode_above_nyquist(system, tables):
    # free vibration with a 12.8 kHz mode sampled at 10.24 kHz: without the filter it folds to
    # |12.84 - 10.24| = 2.6 kHz; the 80 dB FIR leaves it at <= 1e-4 of its unfiltered amplitude,
    # while the in-band modes (1.1-3.4 kHz, below 0.453 fs) pass within the 1e-4 ripple
    free = dataclasses.replace(system, bearing_damping=0.0, mesh_damping_ratio=0.0,
                               friction_coefficient=0.0)
    k = 4.0e8
    stiff = tables.constant_stiffness(free.pair, k)
    f_top = free.natural_frequencies_hz(k)[-1]
    fs = 10240.0
    from geardyn.dynamics.simulate import static_deflection

    state = np.vstack([static_deflection(free, stiff),
                       [0.0, 1e-3, 1e-3 / free.pinion_base_radius, 0.0, -1e-3, 0.0]])
    runs = [simulate(free, 0.5, stiffness=stiff, fs=fs, settle=0.1, initial_state=state,
                     anti_alias=aa) for aa in (False, True)]
    freq = np.fft.rfftfreq(runs[0].time.size, 1 / fs)
    spectra = [np.abs(np.fft.rfft(r.acceleration[1] * np.hanning(r.time.size))) for r in runs]
    alias = np.abs(freq - abs(f_top - fs)) < 15.0
    assert spectra[1][alias].max() < 1e-4 * spectra[0][alias].max()
    low = np.abs(freq - free.natural_frequencies_hz(k)[0]) < 15.0
    assert spectra[1][low].max() == pytest.approx(spectra[0][low].max(), rel=2e-3)


@pytest.mark.parametrize("kwargs, match", [
    (dict(duration=0.0), r"duration must be in \(0, 3600\]; got 0.0"),
    (dict(duration=0.01, fs=-1.0), r"fs must be in \(0, 1e\+08\]; got -1.0"),
    (dict(duration=0.01, settle=-0.1), r"settle must be in \[0, 3600\]; got -0.1"),
    (dict(duration=0.01, time_step=1e-4), r"time_step must be in \(0, \d\.\d+e-05\] s .*"
                                          r"highest natural frequency \d+ Hz.*got 0.0001"),
    (dict(duration=0.01, initial_state=np.zeros(6)), r"initial_state must be a 2-D array"),
])
def test_bad_run_parameters_are_refused(system, tvms, kwargs, match):
    with pytest.raises(GearDesignError, match=match):
        simulate(system, stiffness=tvms, **kwargs)


def test_bad_stiffness_records_are_refused(system, tables):
    good = tables.rectangular_wave(system.pair, points_per_mesh=8)
    negative = dataclasses.replace(good, total=-good.total)
    with pytest.raises(GearDesignError, match=r"stiffness.total must be >= 0 and not all zero"):
        simulate(system, 0.01, stiffness=negative)
    uneven = dataclasses.replace(good, angle=good.angle ** 1.01)
    with pytest.raises(GearDesignError, match=r"stiffness.angle must be uniform"):
        simulate(system, 0.01, stiffness=uneven)
    nan = dataclasses.replace(good, total=np.where(good.angle > 1, np.nan, good.total))
    with pytest.raises(GearDesignError, match=r"stiffness.total must be finite everywhere; got "):
        simulate(system, 0.01, stiffness=nan)
    with pytest.raises(GearDesignError, match=r"system must be a GearSystem; got str"):
        simulate("reference", 0.01, stiffness=good)


def test_divergence_names_the_dof_and_the_time(system, tvms):
    plan = _plan(system, 0.01, (), 51200.0, 0.0, tvms, None, False, None)
    # bypass the step check: 3.2x the RK4 stability limit for the 12.8 kHz mode
    coarse = dataclasses.replace(plan, dt=plan.dt * 80 / plan.n_sub, n_sub=1)
    q, v, a, force, loss = (x[0] for x in _allocate(1, coarse.n_store))
    status = KI.integrate(coarse.q0, coarse.v0, coarse.t0, coarse.dt, 1, coarse.n_store,
                         coarse.params, coarse.table, coarse.table.shape[0], coarse.speed, q, v,
                         a, force, loss)
    assert status[0] == 1
    with pytest.raises(SimulationDivergedError,
                       match=r"diverged in (x|y|theta)_(p|g) at t = \d\.\d+e?-?\d* s of the "
                             r"record"):
        _raise_if_diverged(status, coarse)


def test_batch_equals_single_runs(system, tvms):
    systems = [system, dataclasses.replace(system, pinion_torque=10.0, pinion_speed_rpm=1200.0)]
    batch = simulate_batch(systems, 0.01, stiffness=tvms, workers=2)
    for one, many in zip((simulate(s, 0.01, stiffness=tvms) for s in systems), batch, strict=True):
        assert np.array_equal(one.acceleration, many.acceleration)
        assert one.start_time == many.start_time
    with pytest.raises(GearDesignError, match=r"systems must hold at least one GearSystem"):
        simulate_batch([], 0.01)
    with pytest.raises(GearDesignError, match=r"stiffness must be one value or one per system"):
        simulate_batch(systems, 0.01, stiffness=[tvms])


def test_batch_with_tables_of_different_lengths(system, tables):
    # padded tables in one batch array: each run reads only its own n_table columns
    records = [tables.rectangular_wave(system.pair, points_per_mesh=p) for p in (16, 40)]
    batch = simulate_batch([system, system], 0.005, stiffness=records, settle=0.0)
    for record, many in zip(records, batch, strict=True):
        one = simulate(system, 0.005, stiffness=record, settle=0.0)
        assert np.array_equal(one.acceleration, many.acceleration)


def test_default_settle_of_an_undamped_system_is_capped_with_a_warning(system, tables):
    free = dataclasses.replace(system, bearing_damping=0.0, mesh_damping_ratio=0.0)
    with pytest.warns(geardyn.GearDesignWarning, match=r"settle capped at 1 s"):
        r = simulate(free, 0.001, stiffness=tables.constant_stiffness(system.pair))
    # 1 s rounded up to whole pinion revolutions (30 of them at 1800 rpm)
    assert r.start_time == pytest.approx(1.0, rel=1e-9)


@pytest.mark.parametrize("fs", [51200.0, 20000.0, 44100.0])
def test_anti_alias_taps_are_scipys_kaiser_design(fs):
    # simulate._fir writes Kaiser's design out (no scipy.signal import in a simulation); the
    # truth is scipy.signal's kaiserord + firwin with the same specification (80 dB, band
    # edges 0.453 fs and 0.547 fs at the stored rate 2 fs)
    import scipy.signal

    from geardyn.dynamics.simulate import _fir

    numtaps, beta = scipy.signal.kaiserord(80.0, 0.094 * fs / fs)
    numtaps |= 1
    want = scipy.signal.firwin(numtaps, 0.5 * fs, window=("kaiser", beta), fs=2 * fs)
    want[np.abs(want) < 1e-12 * want.max()] = 0.0
    got = _fir(fs, 2)
    assert got.shape == want.shape
    assert np.array_equal(got == 0.0, want == 0.0)  # the half-band zeros
    assert np.max(np.abs(got - want)) < 1e-14 * want.max()
