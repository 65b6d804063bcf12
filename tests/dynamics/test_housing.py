"""The housing transfer path: the SDOF in closed form, one-way vs two-way coupling, the signal.

Truths used here, none produced by ``geardyn.dynamics.housing``: the steady-state response of a
damped single-DOF oscillator to a sinusoidal force (textbook closed form, real amplitude and
phase); a two-way coupled 8-DOF linear model (6 gear DOFs + housing x, y) assembled by hand in
this file; Newton's second law for the two gear bodies (the bearing forces are what the gear
bodies' inertia leaves of the internal mesh force).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg

from geardyn import GearDesignError
from geardyn.dynamics.housing import (
    Housing,
    bearing_force,
    gear_interface_stiffness,
    housing_acceleration,
)
from geardyn.dynamics.simulate import simulate

FS = 51200.0


@pytest.fixture(scope="module")
def healthy(system):
    """The reference healthy run, 1 s = 30 pinion revolutions (a periodic record), with the
    seed's contact model (F = k_m(t) y), for which docs/dynamics.md gives the figures."""
    if "contact" in {f.name for f in dataclasses.fields(system)}:  # the extended-contact change
        system = dataclasses.replace(system, contact="geometric")
    return simulate(system, 1.0)


def test_sdof_matches_the_closed_form_steady_state_from_100_hz_to_20_khz():
    housing = Housing(20.0, mount_frequency_hz=300.0, damping_ratio=0.05)
    k, c, m = housing.mount_stiffness, housing.mount_damping, housing.mass
    # k = M (2 pi f)^2 and c = 2 zeta sqrt(k M), from the definitions
    assert k == pytest.approx(20.0 * (2 * math.pi * 300.0) ** 2, rel=1e-12)
    assert c == pytest.approx(2 * 0.05 * math.sqrt(k * m), rel=1e-12)
    n = 51200  # 1 s: 1 Hz bins; the frequencies below are whole periods of the record
    t = np.arange(n) / FS
    freqs = np.unique(np.round(np.geomspace(100.0, 20000.0, 40)))
    force = np.array([np.cos(2 * math.pi * f * t + 0.3) for f in freqs])  # 1 N
    accel = housing_acceleration(force, FS, housing)
    worst = 0.0
    for f, a in zip(freqs, accel, strict=True):
        w = 2 * math.pi * f
        # M x'' + c x' + k x = cos(w t + 0.3): x = X cos(w t + 0.3 - phi), a = -w^2 x
        amplitude = 1.0 / math.hypot(k - m * w**2, c * w)
        phi = math.atan2(c * w, k - m * w**2)
        exact = -(w**2) * amplitude * np.cos(w * t + 0.3 - phi)
        worst = max(worst, np.max(np.abs(a - exact)) / (w**2 * amplitude))
    # required < 0.5 %; for a periodic record the DFT method is exact: measured 7.5e-12
    assert worst < 1e-9


def test_housing_acceleration_of_a_static_force_is_zero_and_tends_to_force_over_mass():
    housing = Housing(20.0, mount_stiffness=7e7)
    # a constant force only deflects the mounts: no acceleration (H(0) = 0)
    assert np.max(np.abs(housing_acceleration(np.full(1024, 500.0), FS, housing))) < 1e-9
    # far above the mount resonance a rigid mass responds as F / M (Newton): at 20 kHz the
    # correction (f_h / f)^2 = (297 / 20000)^2 = 2.2e-4 and the damping term 1.5e-3 in phase
    h = housing.accelerance(20000.0)
    assert abs(h) * housing.mass == pytest.approx(1.0, abs=3e-4)


@pytest.mark.parametrize("periodic, tolerance", [(False, 1e-10), (True, 2e-4)])
def test_bearing_force_is_minus_the_gear_bodies_momentum_rate(system, healthy, periodic,
                                                              tolerance):
    # Newton on both gear bodies: the mesh force and friction act on them in opposite
    # directions, so what the bearings pass on is -(m_p u_p'' + m_g u_g''), u = x, y; the
    # force from k_b u + c_b u'. Integrated throughout, the accelerations are the kernel's
    # right-hand side: measured 2.5e-16 (x) and 6.6e-15 (y) of the RMS force (63.6 N, 33.6 N),
    # round-off. The periodic steady state's are the velocity's derivative (steady_state.py):
    # Newton then holds to the integration error, measured 1.0e-6 (x), 5.0e-5 (y).
    record = healthy if periodic else simulate(healthy.system, 1.0, periodic=False)
    assert (record.steady_state_period is not None) == periodic
    force = bearing_force(system, record.displacement, record.velocity)
    a = record.acceleration
    momentum = -(system.pinion_mass * a[[0, 1]] + system.gear_mass * a[[3, 4]])
    rms = np.sqrt(np.mean(force**2, axis=1))
    assert np.all(np.sqrt(np.mean((force - momentum) ** 2, axis=1)) < tolerance * rms)


def _eight_dof(system, housing, k_mesh):
    """Two-way coupled linear model: the 6 DOFs plus housing (x_h, y_h); bearings k_b (u - u_h)."""
    m6, c6, k6 = system.linear_matrices(k_mesh)
    m, c, k = (np.zeros((8, 8)) for _ in range(3))
    m[:6, :6], c[:6, :6], k[:6, :6] = m6, c6, k6
    m[6, 6] = m[7, 7] = housing.mass
    (k_px, k_py), (k_gx, k_gy) = system.bearing_stiffness
    (c_px, c_py), (c_gx, c_gy) = system.bearing_damping
    # gear DOF, housing DOF, bearing stiffness, damping; linear_matrices already holds the
    # gear-side diagonal k_b, c_b
    for dof, h, kb, cb in ((0, 6, k_px, c_px), (3, 6, k_gx, c_gx),
                           (1, 7, k_py, c_py), (4, 7, k_gy, c_gy)):
        for matrix, value in ((k, kb), (c, cb)):
            matrix[h, h] += value
            matrix[dof, h] -= value
            matrix[h, dof] -= value
    for matrix, value in ((k, housing.mount_stiffness), (c, housing.mount_damping)):
        matrix[6, 6] += value
        matrix[7, 7] += value
    return m, c, k


def _one_way_and_two_way(system, housing, excitation, freqs):
    """Housing acceleration (2, n_f) per unit excitation: one-way (6-DOF -> bearing forces ->
    Housing.accelerance) and two-way (8-DOF solve)."""
    k_mesh = 4.048e8  # mean TVMS of the reference pair (docs/dynamics.md)
    m6, c6, k6 = system.linear_matrices(k_mesh)
    m8, c8, k8 = _eight_dof(system, housing, k_mesh)
    one, two = [], []
    for f in freqs:
        w = 2 * math.pi * f
        q6 = np.linalg.solve(k6 - w**2 * m6 + 1j * w * c6, excitation)
        force = bearing_force(system, q6, 1j * w * q6)
        one.append(housing.accelerance(f) * force)
        q8 = np.linalg.solve(k8 - w**2 * m8 + 1j * w * c8, np.concatenate([excitation, [0, 0]]))
        two.append(-(w**2) * q8[6:])
    return np.array(one).T, np.array(two).T


def test_one_way_coupling_error_is_of_the_order_of_the_mass_ratio(system):
    housing = system.housing
    r_p, r_g = system.pinion_base_radius, system.gear_base_radius
    # a transmission-error excitation along the line of action (y, theta), and a friction-like
    # force pair along x (+ on the pinion, - on the gear): the two paths of the real run
    mesh = np.array([0.0, -1.0, -r_p, 0.0, 1.0, r_g])
    friction = np.array([1.0, 0.0, 0.0, -1.0, 0.0, 0.0])
    harmonics = 690.0 * np.arange(1, 30)  # 1..29 f_m, below 20 kHz
    ratio = (system.pinion_mass + system.gear_mass) / housing.mass  # 0.106
    errors = {}
    for name, excitation, row in (("y", mesh, 1), ("x", friction, 0)):
        one, two = _one_way_and_two_way(system, housing, excitation, harmonics)
        errors[name] = np.abs(one[row] - two[row]) / np.abs(two[row])
    # measured, y: 0.197 at 1 f_m, 0.162 at 2 f_m, 0.151 at 4 f_m (next to the 2.86 kHz
    # gear-pair mode); x: 0.196 at 1 f_m, 0.213 at 2 f_m (gear x mode 1155 Hz), 0.111 at 5 f_m
    # (pinion x mode 3393 Hz); from 10 f_m (6.9 kHz) on both < 0.7 %: far above their bearing
    # modes the gears are decoupled from the housing. Below, the error is O(mass ratio).
    assert errors["y"].max() < 2.0 * ratio and errors["x"].max() < 2.5 * ratio
    assert errors["y"][9:].max() < 0.01 and errors["x"][9:].max() < 0.01
    # the error is of the order of the mass ratio: a housing twice as heavy (same mount
    # frequency) halves it at the low harmonics where it is largest: measured 0.197 / 0.0985
    heavy = Housing(2 * housing.mass, mount_frequency_hz=housing.mount_frequency_hz)
    one, two = _one_way_and_two_way(system, heavy, mesh, harmonics[:4])
    heavy_error = np.abs(one[1] - two[1]) / np.abs(two[1])
    assert errors["y"][:4].max() / heavy_error.max() == pytest.approx(2.0, rel=0.25)
    # the mechanism at the mount: below their bearing modes the gears ride on the housing, so the
    # coupled gearbox mode is at f_h sqrt(M / (M + m_p + m_g)) = 285.3 Hz (measured 284.5)
    m8, _, k8 = _eight_dof(system, housing, 4.048e8)
    modes = np.sqrt(np.clip(scipy.linalg.eigh(k8, m8, eigvals_only=True), 0, None)) / (2 * math.pi)
    total = housing.mass + system.pinion_mass + system.gear_mass
    riding = housing.mount_frequency_hz * math.sqrt(housing.mass / total)
    assert modes[1] == pytest.approx(riding, rel=0.005)


def _lines(signal, f_m, harmonics):
    """Amplitudes of the mesh harmonics; 1 s record at 1 Hz bins: k f_m falls on bin 690 k."""
    spectrum = 2 * np.abs(np.fft.rfft(signal)) / signal.size
    return spectrum[np.round(harmonics * f_m).astype(int)]


def test_two_way_correction_reproduces_the_8_dof_model(system):
    # blocked force F_b of the 6-DOF phasor, through housing_acceleration(gears=...), as a
    # periodic time record; truth: the hand-built 8-DOF model at the same constant stiffness
    housing, k_mesh = system.housing, 4.048e8
    r_p, r_g = system.pinion_base_radius, system.gear_base_radius
    n = 51200
    t = np.arange(n) / FS
    m6, c6, k6 = system.linear_matrices(k_mesh)
    m8, c8, k8 = _eight_dof(system, housing, k_mesh)
    for excitation in (np.array([0.0, -1.0, -r_p, 0.0, 1.0, r_g]),
                       np.array([1.0, 0.0, 0.0, -1.0, 0.0, 0.0])):
        for f in (150.0, 284.0, 690.0, 1380.0, 2760.0, 13800.0):  # 284 Hz: the coupled mount mode
            w = 2 * math.pi * f
            q6 = np.linalg.solve(k6 - w**2 * m6 + 1j * w * c6, excitation)
            force = bearing_force(system, q6, 1j * w * q6)
            record = np.real(force[:, None] * np.exp(1j * w * t))
            a = housing_acceleration(record, FS, housing, gears=system, mesh_stiffness=k_mesh)
            q8 = np.linalg.solve(k8 - w**2 * m8 + 1j * w * c8, np.concatenate([excitation, [0, 0]]))
            exact = np.real(-(w**2) * q8[6:, None] * np.exp(1j * w * t))
            # exact for the linear model (substructuring with the blocked force): measured < 4e-10
            assert np.max(np.abs(a - exact)) < 1e-7 * np.max(np.abs(exact))
    # far below their bearing modes the gears follow the housing rigidly: Z_s = -(m_p + m_g) w^2
    # (their inertia), to O((f / 1127 Hz)^2) = 8e-5 at 10 Hz; no x-y coupling without friction
    w = 2 * math.pi * 10.0
    z_low = gear_interface_stiffness(system, [10.0], k_mesh)[0]
    riding = -(system.pinion_mass + system.gear_mass) * w**2
    assert z_low[0, 0].real == pytest.approx(riding, rel=1e-3)
    assert z_low[1, 1].real == pytest.approx(riding, rel=1e-3)
    assert abs(z_low[0, 1]) < 1e-12 * abs(riding)


def test_housing_over_bearing_line_ratio_is_the_sdof_transfer_path(system, healthy):
    # Above the run, independent of the mesh (TVMS, contact model): along y each gear body is an
    # SDOF on its bearing driven by -F (pinion) and +F (gear), so per harmonic
    # y_p = -F / D_p, y_g = F / D_g with D = k_b - m w^2 + i w c_b, and the housing line over the
    # bearing line is |H_h(w) ((k_p + i w c_p) y_p + (k_g + i w c_g) y_g)| / |w^2 y_p|.
    harmonics = np.arange(1, 30)
    ratio = (_lines(healthy.signal(location="housing"), 690.0, harmonics)
             / _lines(healthy.signal(location="pinion"), 690.0, harmonics))
    (_, k_p), (_, k_g) = system.bearing_stiffness
    (_, c_p), (_, c_g) = system.bearing_damping
    w = 2 * math.pi * 690.0 * harmonics
    z_p, z_g = k_p + 1j * w * c_p, k_g + 1j * w * c_g
    y_p = -1.0 / (z_p - system.pinion_mass * w**2)
    y_g = 1.0 / (z_g - system.gear_mass * w**2)
    k_h, c_h, m_h = (system.housing.mount_stiffness, system.housing.mount_damping,
                     system.housing.mass)
    expected = np.abs(-(w**2) / (k_h - m_h * w**2 + 1j * w * c_h) * (z_p * y_p + z_g * y_g)
                      / (w**2 * y_p))
    # measured within 0.1 % at all 29 harmonics (RK4 phase error at the top); 0.198 at 2 f_m
    # falling to 6.19e-4 at 20 f_m: the bearing forces fall as 1 / f^2 above the bearing modes
    assert np.max(np.abs(ratio / expected - 1)) < 0.01
    assert ratio[19] / ratio[1] == pytest.approx(0.00312, rel=0.02)


def test_housing_signal_peaks_at_a_low_mesh_harmonic_unlike_the_bearing(system, healthy):
    harmonics = np.arange(1, 37)  # up to 24.8 kHz < fs / 2
    bearing = _lines(healthy.signal(location="pinion"), system.mesh_frequency_hz, harmonics)
    housing = _lines(healthy.signal(location="housing"), system.mesh_frequency_hz, harmonics)
    # the bearing signal is the mesh force over the pinion mass above the gear-on-bearing
    # modes: largest line 20 f_m = 13.8 kHz, 360 m/s^2 (docs/dynamics.md, measured)
    assert harmonics[bearing.argmax()] == 20
    assert bearing.max() == pytest.approx(360.5, rel=0.02)
    # the housing hears the bearing forces, which fall as 1/f^2 above those modes: measured
    # largest line 2 f_m (1.62 m/s^2), then 4, 3, 5 f_m
    assert harmonics[housing.argmax()] <= 5
    assert housing.max() == pytest.approx(1.62, rel=0.05)
    # and the housing level is two orders below the bearing's: measured RMS 1.73 vs 558 m/s^2
    rms = math.sqrt(np.mean(healthy.signal(location="housing") ** 2))
    assert rms == pytest.approx(1.733, rel=0.05)


def test_signal_direction_and_xarray_carry_the_housing(system, healthy):
    a = healthy.housing_acceleration()
    assert a.shape == (2, healthy.time.size)
    # radial: any direction of the x-y plane, as for the bearings
    expected = (a[0] + a[1]) / math.sqrt(2)
    assert np.allclose(healthy.signal(45.0, location="housing"), expected, rtol=0,
                       atol=1e-12 * np.abs(a).max())
    ds = healthy.to_xarray()
    assert ds.housing_acceleration.dims == ("housing_direction", "time")
    assert ds.housing_acceleration.attrs["units"] == "m/s^2"
    assert np.array_equal(ds.housing_acceleration.values, a)
    bare = simulate(dataclasses.replace(system, housing=None), 0.002)
    assert "housing_acceleration" not in bare.to_xarray()
    with pytest.raises(GearDesignError, match=r"needs a housing on the system; got "
                                              r"system.housing = None. Give one"):
        bare.signal(location="housing")
    with pytest.raises(GearDesignError, match="quantity must be 'acceleration' for location"):
        healthy.signal(location="housing", quantity="velocity")


def test_a_record_of_whole_revolutions_is_a_steady_state_and_a_partial_one_wraps(system, healthy):
    reference = healthy.housing_acceleration()[1]
    scale = math.sqrt(np.mean(reference**2))
    # 0.5 s = 15 revolutions: the same steady state as the 1 s record (measured 7.7e-10 of peak)
    whole = simulate(system, 0.5).housing_acceleration()[1]
    assert np.max(np.abs(whole - reference[: whole.size])) < 1e-6 * np.abs(reference).max()
    # 0.49 s = 14.7 revolutions: the wrap leaves a transient at the start that decays as
    # exp(-zeta omega_h t), 1 / (zeta omega_h) = 10.6 ms. Measured relative RMS error: 5.8 %
    # over the first 10 ms, 0.06 % over 40-100 ms, 3.5e-6 after 100 ms
    partial = simulate(system, 0.49).housing_acceleration()[1]
    error = partial - reference[: partial.size]

    def rms(a, b):
        return math.sqrt(np.mean(error[a:b] ** 2)) / scale

    assert 0.01 < rms(0, 512) < 0.2
    assert rms(2048, 5120) < 3e-3
    assert rms(5120, partial.size) < 1e-4


@pytest.mark.parametrize("kwargs, match", [
    (dict(mass=0.0, mount_frequency_hz=300.0), r"housing mass must be in \(0, 10000\]; got 0.0"),
    (dict(mass=-5.0, mount_frequency_hz=300.0), r"housing mass must be in \(0, 10000\]; got -5.0"),
    (dict(mass=20.0, mount_frequency_hz=0.0),
     r"housing mount_frequency_hz must be in \(0, 100000\]; got 0.0"),
    (dict(mass=20.0, mount_stiffness=-1e7),
     r"housing mount_stiffness must be in \(0, 1e\+12\]; got -10000000.0"),
    (dict(mass=20.0, mount_frequency_hz=300.0, damping_ratio=1.5),
     r"housing damping_ratio must be in \[0, 1\]; got 1.5"),
    (dict(mass=float("nan"), mount_frequency_hz=300.0),
     r"housing mass must be a finite real number; got nan"),
    (dict(mass=20.0), r"Housing needs mount_stiffness \[N/m\] or mount_frequency_hz \[Hz\]"),
    (dict(mass=20.0, mount_stiffness=1e7, mount_frequency_hz=300.0),
     r"not two that disagree; got mount_stiffness=10000000.0 N/m and mount_frequency_hz=300.0"),
])
def test_bad_housing_specs_name_parameter_range_and_value(kwargs, match):
    with pytest.raises(GearDesignError, match=match):
        Housing(**kwargs)


def test_housing_spec_round_trips_and_is_validated_on_the_system(system):
    housing = system.housing
    # replace passes both mount fields; they agree, so the spec is rebuilt unchanged
    assert dataclasses.replace(housing) == housing
    assert dataclasses.replace(housing, damping_ratio=0.1).mount_stiffness == \
        housing.mount_stiffness
    with pytest.raises(GearDesignError, match="housing must be a geardyn.dynamics.housing."
                                              "Housing or None; got float"):
        dataclasses.replace(system, housing=20.0)
    with pytest.raises(GearDesignError, match=r"bearing_force must have at least 2 samples"):
        housing_acceleration(np.zeros((2, 1)), FS, housing)
    with pytest.raises(GearDesignError, match=r"housing must be a geardyn Housing; got dict"):
        housing_acceleration(np.zeros((2, 8)), FS, {"mass": 20.0})
