"""The DAQ filter of the stored record, compiled: linear-phase FIR and decimation (numba).

``fir_decimate`` filters stored rows; ``bearing_force_decimate`` forms the housing's drive (the
bearing forces, ``housing.bearing_force``) from the stored state while splitting it into its
polyphase components, so the (2, n_stored) force record is never built. Both share one filter
loop (``_filter_phases``), which per output sample adds the taps in the order of the plain
formulation (the centre tap, then the symmetric pairs outwards in): the same floating-point
result, only faster (blocks of outputs that stay in L1 cache, a vectorisable inner loop, the
polyphase buffers allocated once per call instead of copied per row).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["bearing_force_decimate", "fir_decimate"]

# Outputs per pass over the taps: the accumulator and the windows of the phases it reads
# (~3 x 8 kB) stay in L1 cache, and a pass is long enough to amortise the tap set-up.
BLOCK = 1024


@njit(cache=True)
def _split(x, factor, phases):
    """Polyphase components of one row: phases[p, i] = x[p + factor i]."""
    n = x.size
    if factor == 2:  # the simulation's rate: both phases in one pass in memory order (~1.5x)
        for i in range(n // 2):
            phases[0, i] = x[2 * i]
            phases[1, i] = x[2 * i + 1]
        if n % 2:
            phases[0, n // 2] = x[n - 1]
        return
    for p in range(factor):
        for i in range((n - p + factor - 1) // factor):
            phases[p, i] = x[p + factor * i]


@njit(cache=True, inline="always")
def _force(q, v, s, u, k_p, c_p, k_g, c_g):
    """Bearing force in direction u (DOF u of the pinion, 3 + u of the gear) at sample s,
    left to right as ``housing.bearing_force``."""
    return k_p * q[u, s] + c_p * v[u, s] + k_g * q[3 + u, s] + c_g * v[3 + u, s]


@njit(cache=True, inline="always")
def _projected_force(q, v, s, bearing, w_x, w_y):
    """w_x F_x + w_y F_y at sample s; a zero weight leaves its direction out (w_x = 1, w_y = 0:
    F_x exactly)."""
    if w_y == 0.0:
        return w_x * _force(q, v, s, 0, bearing[0], bearing[1], bearing[2], bearing[3])
    f_y = _force(q, v, s, 1, bearing[4], bearing[5], bearing[6], bearing[7])
    if w_x == 0.0:
        return w_y * f_y
    return w_x * _force(q, v, s, 0, bearing[0], bearing[1], bearing[2], bearing[3]) + w_y * f_y


@njit(cache=True)
def _split_force(q, v, bearing, w_x, w_y, factor, phases):
    """``_split`` of the projected bearing force w_x F_x + w_y F_y (``_projected_force``)."""
    n = q.shape[1]
    if factor == 2:
        for i in range(n // 2):
            phases[0, i] = _projected_force(q, v, 2 * i, bearing, w_x, w_y)
            phases[1, i] = _projected_force(q, v, 2 * i + 1, bearing, w_x, w_y)
        if n % 2:
            phases[0, n // 2] = _projected_force(q, v, n - 1, bearing, w_x, w_y)
        return
    for p in range(factor):
        for i in range((n - p + factor - 1) // factor):
            phases[p, i] = _projected_force(q, v, p + factor * i, bearing, w_x, w_y)


@njit(cache=True)
def _filter_phases(phases, taps, factor, out, acc):
    """out[j] = sum_k taps[k] x[factor j + k] from the polyphase components of x.

    The centre tap first, then each nonzero symmetric pair (k, n_taps - 1 - k) for k = 0, 1,
    ... as taps[k] (x[.. + k] + x[.. + mirror]): a half-band filter costs about a quarter of a
    plain convolution. The order of the additions per output is fixed by that sum, whatever
    the block length.
    """
    n_taps = taps.size
    half = n_taps // 2
    n_out = out.size
    centre_phase = half % factor
    centre_offset = half // factor
    centre_tap = taps[half]
    for start in range(0, n_out, acc.size):
        m = min(acc.size, n_out - start)
        centre = phases[centre_phase, start + centre_offset:start + centre_offset + m]
        for j in range(m):
            acc[j] = centre_tap * centre[j]
        for k in range(half):
            weight = taps[k]
            if weight == 0.0:
                continue
            mirror = n_taps - 1 - k
            lo = phases[k % factor, start + k // factor:start + k // factor + m]
            hi = phases[mirror % factor, start + mirror // factor:start + mirror // factor + m]
            for j in range(m):
                acc[j] += weight * (lo[j] + hi[j])
        out[start:start + m] = acc[:m]


@njit(cache=True)
def _buffers(n_in, factor):
    """The polyphase components (factor, ceil(n_in / factor)) and one block's accumulator."""
    return np.empty((factor, (n_in + factor - 1) // factor)), np.empty(BLOCK)


@njit(cache=True, nogil=True)
def fir_decimate(x, taps, factor, out):
    """Symmetric (linear-phase) FIR filter and keep every ``factor``-th sample ("valid" part).

    out[r, j] = sum_k taps[k] x[r, factor j + k] for the odd-length symmetric ``taps``
    (``out`` (m, n_out) with n_out <= (n_in - n_taps) // factor + 1). Each row is split into its
    ``factor`` polyphase components first, so that every tap reads a contiguous run; zero taps
    are skipped and symmetric pairs share one multiplication. Returns ``out``.
    """
    phases, acc = _buffers(x.shape[1], factor)
    for r in range(x.shape[0]):
        _split(x[r], factor, phases)
        _filter_phases(phases, taps, factor, out[r], acc)
    return out


@njit(cache=True, nogil=True)
def bearing_force_decimate(q, v, stiffness, damping, projection, taps, factor, out):
    """``fir_decimate`` of projections of ``housing.bearing_force(system, q, v)``, without
    forming the force record.

    ``q``, ``v`` (6, n_in): the stored state; ``stiffness``, ``damping`` (2, 2): rows pinion,
    gear, columns x, y (``GearSystem.bearing_stiffness`` / ``bearing_damping``);
    ``projection`` (m, 2) and ``out`` (m, n_out): row r filters
    projection[r, 0] F_x + projection[r, 1] F_y, with F_u = k_pu q_u + c_pu v_u + k_gu q_g,u
    + c_gu v_g,u evaluated left to right as ``bearing_force`` does, formed while splitting
    the record into its polyphase components. With ``projection`` the identity the rows are
    F_x and F_y to the bit (a zero weight leaves its direction out). Returns ``out``.
    """
    bearing = np.empty(8)  # k_p, c_p, k_g, c_g of x, then of y
    for u in range(2):
        bearing[4 * u] = stiffness[0, u]
        bearing[4 * u + 1] = damping[0, u]
        bearing[4 * u + 2] = stiffness[1, u]
        bearing[4 * u + 3] = damping[1, u]
    phases, acc = _buffers(q.shape[1], factor)
    for r in range(projection.shape[0]):
        _split_force(q, v, bearing, projection[r, 0], projection[r, 1], factor, phases)
        _filter_phases(phases, taps, factor, out[r], acc)
    return out
