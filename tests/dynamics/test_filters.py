"""The compiled DAQ filter path (``dynamics._filters``) against plain numpy formulations.

Truths used here, none produced by ``_filters``: ``np.convolve`` of the taps (a "valid" FIR,
every other sample kept), the bearing force formed by ``housing.bearing_force`` (numpy), and
the point samples of ``_finish`` written with index arrays (its formulation before issue 15's
signal pass). The kernels add the same terms in another order than ``np.convolve``, so the
FIR is compared to 1e-13 of the output's peak: a sum of the 55 nonzero terms of the half-band
filter (sum |taps| = 1.86) rounds to about 55 x 1.1e-16 x 1.86 = 1.1e-14 of the input's peak
(measured: at most 4e-16 of the output's).
Where the kernel promises the very arithmetic of another function (``bearing_force``, then
``fir_decimate``), equality is exact.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from geardyn.dynamics import _filters as F
from geardyn.dynamics import _integrate as KI
from geardyn.dynamics.housing import Housing, _one_way_gain, bearing_force
from geardyn.dynamics.model import reference_system
from geardyn.dynamics.simulate import _allocate, _finish, _fir, _plan, simulate

TOL = 1e-13  # of the output's peak, from the bound in the module docstring


def _convolve(x, taps, factor, n_out):
    """The plain formulation: out[r, j] = sum_k taps[k] x[r, factor j + k]."""
    return np.array([np.convolve(row, taps[::-1], mode="valid")[::factor][:n_out] for row in x])


def _close(got, want):
    return np.max(np.abs(got - want)) <= TOL * np.max(np.abs(want))


@pytest.mark.parametrize("n_in", [2 * 1024 + 109, 2 * 3000 + 110, 401])  # odd, even, < 1 block
def test_half_band_fir_equals_a_plain_convolution_on_a_strided_view(n_in):
    taps = _fir(51200.0, 2)  # the simulation's half-band filter: 109 taps, 55 nonzero
    assert taps.size == 109 and np.count_nonzero(taps) == 55
    rng = np.random.default_rng(3)
    store = rng.standard_normal((6, n_in + 37))
    x = store[:, 37:]  # the record's rows are views into the stored run (not contiguous)
    n_out = (n_in - taps.size) // 2 + 1
    want = _convolve(x[2:4], taps, 2, n_out)
    got = F.fir_decimate(x[2:4], taps, 2, np.empty((2, n_out)))
    assert _close(got, want)
    # the name the integrator module exported before the kernel moved
    assert KI.fir_decimate is F.fir_decimate


@pytest.mark.parametrize("kernel", [F.fir_decimate, F.fir_decimate.py_func])
def test_fir_of_any_factor_and_dense_taps_equals_a_plain_convolution(kernel):
    rng = np.random.default_rng(5)
    x = rng.standard_normal((2, 3 * 1500 + 2))
    taps = np.hanning(31)
    taps[15] = 1.0  # symmetric, no zeros: every pair is used
    n_out = (x.shape[1] - taps.size) // 3 + 1
    got = kernel(x, taps, 3, np.empty((2, n_out)))
    assert _close(got, _convolve(x, taps, 3, n_out))
    # fewer outputs than the valid part: the first ones, unchanged
    short = kernel(x, taps, 3, np.empty((2, 10)))
    assert np.array_equal(short, got[:, :10])


@pytest.fixture(scope="module")
def stored():
    """A stored 6-DOF run (views as ``_finish`` keeps them) of the reference system: 20 ms."""
    system = reference_system()
    plan = _plan(system, 0.02, (), 51200.0, None, None, None, True, None)
    q, v, a, force, loss = (x[0] for x in _allocate(1, plan.n_store))
    KI.integrate_events(plan.q0, plan.v0, plan.t0, plan.dt, plan.n_sub, plan.n_store,
                        plan.params, plan.table, plan.table.shape[0], plan.speed, q, v, a,
                        force, loss)
    return system, plan, (q, v, a, force, loss)


def test_fused_bearing_force_filter_is_bearing_force_then_the_fir(stored):
    system, plan, (q, v, *_) = stored
    q, v = q[:, plan.n_skip:], v[:, plan.n_skip:]
    stiffness = np.array(system.bearing_stiffness, dtype=float)
    damping = np.array(system.bearing_damping, dtype=float)

    def fused(projection):
        return F.bearing_force_decimate(q, v, stiffness, damping, np.atleast_2d(projection),
                                        plan.fir, 2, np.empty((len(projection), plan.n_out)))

    force = bearing_force(system, q, v)  # numpy, (2, n_stored)
    # identity: the same arithmetic as forming the force, then filtering it
    both = fused(np.eye(2))
    assert np.array_equal(both, KI.fir_decimate(force, plan.fir, 2, np.empty_like(both)))
    assert _close(both, _convolve(force, plan.fir, 2, plan.n_out))
    # one weight zero: that direction alone, to the bit
    assert np.array_equal(fused(np.array([[0.0, 1.0]]))[0], both[1])
    # a sensor direction: the filtered projection, to round-off of the force
    c, s = math.cos(math.radians(30.0)), math.sin(math.radians(30.0))
    want = _convolve((c * force[0] + s * force[1])[None], plan.fir, 2, plan.n_out)[0]
    assert _close(fused(np.array([[c, s]]))[0], want)


def test_housing_signal_is_the_projected_housing_acceleration(stored):
    system, plan, out = stored
    response = _finish(plan, *out)
    a = response.housing_acceleration()
    for direction in (0.0, 90.0, -135.0):
        angle = math.radians(direction)
        want = math.cos(angle) * a[0] + math.sin(angle) * a[1]
        got = response.signal(direction, location="housing")
        # the filter, the FFT and the projection commute: equal to round-off (1e-15 measured)
        assert np.max(np.abs(got - want)) <= TOL * np.max(np.abs(a))


def test_housing_signal_without_the_filter_is_the_projected_housing_acceleration():
    response = simulate(reference_system(), 0.01, anti_alias=False)  # point samples at fs
    a = response.housing_acceleration()
    c, s = math.cos(math.radians(30.0)), math.sin(math.radians(30.0))
    got = response.signal(30.0, location="housing")
    assert np.max(np.abs(got - (c * a[0] + s * a[1]))) <= TOL * np.max(np.abs(a))


def test_point_samples_equal_the_index_array_formulation(stored):
    _, plan, (q, v, a, force, loss) = stored
    rng = np.random.default_rng(8)
    flags = rng.random(loss.size) < 0.3  # random contact-loss flags at the stored rate
    response = _finish(plan, q, v, a, force, flags)
    # centres of the filter windows, and the OR over (centre - step, centre]
    start, step = plan.n_skip, plan.oversample
    centre = plan.fir.size // 2 + step * np.arange(plan.n_out)
    f, lost = force[start:], flags[start:]
    expected = lost[centre].copy()
    for back in range(1, step):
        expected |= lost[centre - back]
    assert np.array_equal(response.mesh_force, f[centre])
    assert np.array_equal(response.contact_loss, expected)


def test_one_way_gain_is_the_accelerance_at_the_bins_and_read_only():
    housing = Housing(20.0, mount_frequency_hz=300.0)
    gain = _one_way_gain(housing, 1024, 51200.0)
    want = housing.accelerance(np.fft.rfftfreq(1024, 1.0 / 51200.0))
    want[-1] = want[-1].real  # the Nyquist bin of a real signal is real
    assert np.array_equal(gain, want)
    assert _one_way_gain(Housing(20.0, mount_frequency_hz=300.0), 1024, 51200.0) is gain
    with pytest.raises(ValueError, match="read-only"):
        gain[0] = 1.0  # the kept array cannot be changed by a caller


def test_a_block_is_its_rows_and_owns_its_memory(stored):
    _, plan, out = stored
    first, second = _finish(plan, *out), _finish(plan, *out)
    row = first.signal(0.0, location="pinion")  # keeps acceleration row 0 (and 1)
    block = first.acceleration  # rows 0, 1 copied in, the others filtered into it
    assert np.array_equal(block, second.acceleration)  # no row read first: all filtered
    raw = out[2][:, plan.n_skip:]
    assert _close(block, _convolve(raw, plan.fir, 2, plan.n_out))
    block[0] = 0.0  # the caller's array: changing it leaves the response's rows alone
    assert np.array_equal(first.signal(0.0, location="pinion"), row)
