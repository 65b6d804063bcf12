"""The numba kernels, compiled and as plain Python (``.py_func``), on the same short run."""

from __future__ import annotations

import math

import numpy as np
import pytest

from geardyn.dynamics import _integrate as KI
from geardyn.dynamics import _kernels as K
from geardyn.dynamics.simulate import _allocate, _plan


@pytest.fixture(params=["geometric", "extended"])
def short_plan(request, system, extended_system, tables):
    chosen = system if request.param == "geometric" else extended_system
    tvms = tables.rectangular_wave(chosen.pair, points_per_mesh=16)
    return _plan(chosen, 0.002, (), 51200.0, 0.0, tvms, None, False, None)


def _run(integrate, plan):
    q, v, a, force, loss = (x[0] for x in _allocate(1, plan.n_store))
    status = integrate(plan.q0, plan.v0, plan.t0, plan.dt, plan.n_sub, plan.n_store, plan.params,
                       plan.table, plan.table.shape[0], plan.speed, q, v, a, force, loss)
    return status, q, v, a, force, loss


@pytest.mark.parametrize("integrator", ["integrate", "integrate_events"])
def test_compiled_and_python_kernels_agree(short_plan, integrator, monkeypatch):
    status_c, *compiled = _run(getattr(KI, integrator), short_plan)
    # the pure-Python path: every kernel it calls replaced by its Python source too
    from numba.core.registry import CPUDispatcher

    for module in (K, KI):
        for name, value in list(vars(module).items()):
            if isinstance(value, CPUDispatcher):
                monkeypatch.setattr(module, name, value.py_func)
    status_p, *python = _run(getattr(KI, integrator), short_plan)
    assert list(status_c) == list(status_p) == [0, 0, 0]
    for c, p in zip(compiled, python, strict=True):
        if integrator == "integrate":
            # same operations in the same order: agreement to a few ulps
            assert np.allclose(c, p, rtol=1e-12, atol=0.0)
        else:
            # compiled with fused multiply-adds (fastmath "contract"), Python rounds each
            # product: round-off apart, measured <= 2e-14 of each output's peak here
            c, p = np.asarray(c, dtype=float), np.asarray(p, dtype=float)  # the loss flags too
            assert np.max(np.abs(c - p)) <= 1e-12 * max(np.max(np.abs(p)), 1e-300)
    assert np.abs(compiled[2]).max() > 0.0  # a real run, not a trivial rest state


def test_static_state_is_an_equilibrium_of_the_right_hand_side(short_plan):
    a = np.empty(6)
    force, state = K.rhs(0.0, short_plan.q0, np.zeros(6), short_plan.params, short_plan.table,
                         short_plan.table.shape[0], a)
    assert state == K.CONTACT_DRIVE
    # accelerations vanish at the static deflection, against F / m_p ~ 4e3 m/s^2 scale
    # (extended: the least-squares refinement of pair_table.static_state_extended)
    scale = force / short_plan.params[K.P_M_P]
    assert np.max(np.abs(a)) < 1e-9 * scale


@pytest.mark.filterwarnings("ignore::geardyn.GearDesignWarning")
@pytest.mark.parametrize("overrides, fault", [
    ({"pinion_torque": 40.0}, None),
    ({"pinion_torque": 2.0, "backlash": 1e-4}, "missing"),
    ({}, "crack"),
    ({"pinion_speed_rpm": 3900.0, "friction_coefficient": 0.1}, None),
    ({"errors": "runout"}, None),
])
def test_newton_static_state_is_an_equilibrium_with_faults_friction_and_errors(overrides,
                                                                                fault):
    # pair_table.static_state_extended (Newton on the piecewise-linear residual): the
    # accelerations vanish against the F / m_p scale, and the constraint phi^T M q = 0 holds
    # (phi = (1 / r_p, 1 / r_g) on the rotations: the rigid rotation no mesh force strains)
    import geardyn

    if overrides.get("errors") == "runout":
        overrides = {"errors": geardyn.GearErrors(pinion_runout=5e-6)}
    faults = {None: (), "missing": (geardyn.MissingTooth(gear="pinion", tooth=0),),
              "crack": (geardyn.RootCrack(gear="pinion", tooth=0, depth=2e-3),)}[fault]
    system = geardyn.reference_system(**overrides)
    plan = _plan(system, 0.01, faults, 51200.0, None, None, None, True, None)
    a = np.empty(6)
    force, state = K.rhs(0.0, plan.q0, np.zeros(6), plan.params, plan.table,
                         plan.table.shape[0], a)
    assert state == K.CONTACT_DRIVE and force > 0.0
    assert np.max(np.abs(a)) < 1e-9 * force / plan.params[K.P_M_P]
    mass = np.array([system.pinion_mass, system.pinion_mass, system.pinion_inertia,
                     system.gear_mass, system.gear_mass, system.gear_inertia])
    phi = np.array([0.0, 0.0, 1.0 / system.pinion_base_radius, 0.0, 0.0,
                    1.0 / system.gear_base_radius])
    rotation = abs(phi @ (mass * plan.q0))
    assert rotation < 1e-12 * np.max(np.abs(phi * mass * plan.q0))


@pytest.mark.parametrize("kernel", [K.table_position, K.table_position.py_func])
def test_table_position_is_periodic_and_linear(kernel):
    n, period = 8, 2 * math.pi
    # column j at angle j period / n; angles a period apart give the same position
    for angle, expected in [(0.0, (0, 0.0)), (period / n * 2.5, (2, 0.5)),
                            (period * 3 + period / n * 7.25, (7, 0.25)),
                            (-period / n * 0.5, (7, 0.5))]:
        i, frac = kernel(n, period, angle)
        assert i == expected[0] and frac == pytest.approx(expected[1], abs=1e-9)
    # just below a whole period the position is the last column, fraction <= 1
    i, frac = kernel(n, period, np.nextafter(period, 0.0))
    assert i == n - 1 and 0.0 <= frac <= 1.0


@pytest.mark.parametrize("kernel", [KI.fir_decimate, KI.fir_decimate.py_func])
def test_fir_decimate_equals_a_plain_convolution(kernel):
    rng = np.random.default_rng(5)
    x = rng.standard_normal((3, 401))
    taps = np.hanning(21)
    taps[1::2] = 0.0  # half-band-like zeros are skipped by the kernel
    taps[10] = 1.0
    expected = np.array([np.convolve(row, taps[::-1], mode="valid")[::2] for row in x])
    out = kernel(x, taps, 2, np.empty((3, expected.shape[1])))
    assert np.allclose(out, expected, rtol=1e-12, atol=1e-12)


def _hermite(table_rows, angle, period):
    """Evaluate the stiffness of a kernel table (n, 8) the way rhs does, through the kernels."""
    rows = np.zeros((4, table_rows.shape[-1]))
    rows[K.TAB_K] = table_rows[0]
    table = np.ascontiguousarray(np.vstack([rows, K.monotone_slopes(rows)]).T)
    n = table.shape[0]
    out = []
    for a in angle:
        i, t = K.table_position(n, period, a)
        j = (i + 1) % n
        h = ((1 + 2 * t) * (1 - t) ** 2, t * (1 - t) ** 2, t * t * (3 - 2 * t), -t * t * (1 - t))
        out.append(K.table_value(table, 0, i, j, *h))
    return np.array(out)


def test_monotone_cubic_table_is_exact_on_lines_and_never_overshoots_a_step():
    period = 2 * math.pi
    n = 16
    angle = np.linspace(1.0, 14.0, 200) * period / n  # intervals 1..13: no wrap neighbour
    # a linear stretch (away from the periodic wrap) is reproduced exactly: Hermite with the
    # secant slopes is exact on polynomials of degree 1
    line = 3.0 + 2.0 * np.arange(n)
    assert np.allclose(_hermite(line[None, :], angle, period),
                       3.0 + 2.0 * angle * n / period, rtol=1e-12)
    # a stiffness step from 0 to 1 (missing tooth edge): values stay in [0, 1] and the flat
    # parts stay exactly flat (zero slopes at the extrema of the data)
    step = (np.arange(n) >= 8).astype(float)
    fine = np.linspace(0.0, period, 2001)[:-1]
    values = _hermite(step[None, :], fine, period)
    assert values.min() >= 0.0 and values.max() <= 1.0 + 1e-15  # round-off of the basis
    flat_zero = (fine > period * 0.5 / n) & (fine < period * 7 / n)
    assert np.all(values[flat_zero] == 0.0)
