r"""The gearbox housing: a rigid mass on its mounts, driven by the two bearing forces.

The seed's signals were "simulated and measured radially on the gearbox housing". The 6-DOF
model gives the motion of the gear bodies on bearings fixed to the ground; a housing
accelerometer sees that motion only through the forces the bearings pass on,

.. math:: F_b = \sum_{i = p, g} (k_{b,i} u_i + c_{b,i} \dot u_i)    \qquad (u = x, y),

filtered by the housing's own dynamics. Here the housing is one rigid body of mass M on
isotropic mounts (stiffness k_h, damping c_h) in x and y:

.. math:: M \ddot u_h + c_h \dot u_h + k_h u_h = F_b(t).

**One-way coupling.** The housing motion is not fed back into the 6 DOF. Written in the gears'
motion relative to the housing, the neglected term is the base excitation -m_i u_h'' of each gear,
so the error is of the order of the mass ratio (m_p + m_g) / M, amplified near the modes it
shifts: the gearbox's rigid-body mode on its mounts (the gears ride on the housing below their
own bearing resonances, so the true mode has the mass M + m_p + m_g) and the gear-on-bearing
modes (the gear sees its bearing in series with the housing). Above the gear-on-bearing modes the
gears are decoupled from the housing and the error falls quickly. ``docs/dynamics.md`` gives the
measured error against a two-way coupled 8-DOF model (``tests/dynamics/test_housing.py``).
``housing_acceleration(..., gears=system, mesh_stiffness=k)`` corrects it for the model
linearised at a constant mesh stiffness (``gear_interface_stiffness``, the blocked-force
formulation of substructuring).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np
from numpy.typing import ArrayLike

from geardyn._errors import GearDesignError
from geardyn._schema import check_fields, spec_field
from geardyn._validate import require_finite_array, require_in_range

if TYPE_CHECKING:  # model.py imports this module
    from geardyn.dynamics.model import GearSystem

__all__ = ["Housing", "bearing_force", "gear_interface_stiffness", "housing_acceleration"]


@dataclass(frozen=True)
class Housing:
    r"""A rigid gearbox housing on isotropic mounts (x and y of the 6-DOF frame).

    Parameters
    ----------
    mass : float
        Mass M of the housing itself (shell, covers, bearing outer rings; not the gears) [kg],
        in (0, 1e4].
    mount_stiffness : float, optional
        Mount stiffness k_h per direction [N/m], in (0, 1e12]. Give this or
        ``mount_frequency_hz``, not both.
    mount_frequency_hz : float, optional
        Undamped natural frequency sqrt(k_h / M) / (2 pi) of the housing on its mounts [Hz], in
        (0, 1e5]; sets ``mount_stiffness = M (2 pi f)^2``.
    damping_ratio : float
        Modal damping ratio zeta of the housing on its mounts [-], in [0, 1]; default 0.05.
        c_h = 2 zeta sqrt(k_h M).

    Notes
    -----
    After construction both fields hold the mount (k_h and sqrt(k_h / M) / 2 pi). Both may be
    given only if they agree (as ``dataclasses.replace`` passes them); to change the mass, pass
    the mount value you mean to keep and ``None`` for the other.

    Examples
    --------
    >>> import math
    >>> from geardyn.dynamics import Housing
    >>> housing = Housing(20.0, mount_frequency_hz=300.0)
    >>> math.isclose(housing.mount_stiffness, 20.0 * (2 * math.pi * 300.0) ** 2)   # M (2 pi f)^2
    True
    >>> round(float(abs(housing.accelerance(30e3))) * 20.0, 3)   # far above the mount: 1 / M
    1.0
    """

    mass: float = spec_field(unit="kg", low=0.0, high=1e4, low_open=True)
    mount_stiffness: float | None = spec_field(None, unit="N/m", low=0.0, high=1e12,
                                               low_open=True, optional=True)
    mount_frequency_hz: float | None = spec_field(None, unit="Hz", low=0.0, high=1e5,
                                                  low_open=True, optional=True)
    damping_ratio: float = spec_field(0.05, low=0.0, high=1.0)

    def __post_init__(self):
        set_ = object.__setattr__
        check_fields(self, prefix="housing ")
        mass = self.mass
        stiffness, frequency = self.mount_stiffness, self.mount_frequency_hz
        if stiffness is None and frequency is None:
            raise GearDesignError("Housing needs mount_stiffness [N/m] or mount_frequency_hz [Hz]; "
                                  "got neither")
        if frequency is not None:
            from_frequency = mass * (2.0 * math.pi * frequency) ** 2
            # both given (e.g. by dataclasses.replace): they must describe the same mount
            if stiffness is not None and abs(stiffness - from_frequency) > 1e-9 * stiffness:
                raise GearDesignError(
                    "Housing: give mount_stiffness or mount_frequency_hz, not two that disagree; "
                    f"got mount_stiffness={stiffness!r} N/m and mount_frequency_hz={frequency!r}"
                    f" Hz, which with mass {mass!r} kg means {from_frequency:.6g} N/m")
            stiffness = from_frequency
        set_(self, "mount_stiffness", stiffness)
        set_(self, "mount_frequency_hz", math.sqrt(stiffness / mass) / (2.0 * math.pi))

    @property
    def _k(self) -> float:
        """k_h [N/m]: always set by __post_init__ (the field is optional only as an input)."""
        return cast(float, self.mount_stiffness)

    @property
    def mount_damping(self) -> float:
        """c_h = 2 zeta sqrt(k_h M) [N s/m]."""
        return 2.0 * self.damping_ratio * math.sqrt(self._k * self.mass)

    def accelerance(self, frequency_hz) -> np.ndarray:
        r"""Acceleration per unit force of the housing at a frequency, H(f) [m/s^2/N].

        Parameters
        ----------
        frequency_hz : float or array
            f [Hz].

        Returns
        -------
        complex ndarray, the shape of ``frequency_hz``

        Notes
        -----
        .. math:: H(\omega) = \frac{-\omega^2}{k_h - M \omega^2 + i \omega c_h}

        (e^{i omega t} convention). H(0) = 0: a static force does not accelerate the housing;
        H -> 1/M far above the mount frequency.
        """
        omega = 2.0 * math.pi * np.asarray(frequency_hz, dtype=float)
        return -omega**2 / (self._k - self.mass * omega**2
                            + 1j * omega * self.mount_damping)


def bearing_force(system: GearSystem, displacement: ArrayLike,
                  velocity: ArrayLike) -> np.ndarray:
    r"""Sum of the two bearing forces on the housing, per direction [N].

    Parameters
    ----------
    system : GearSystem
        For the bearing stiffness and damping.
    displacement, velocity : ndarray (6, n)
        The 6-DOF state in the order ``DOF_NAMES`` [m, rad; m/s, rad/s].

    Returns
    -------
    ndarray (2, n)
        Rows x, y (friction direction, line of action) [N].

    Notes
    -----
    .. math:: F_{b,u} = k_{pu} u_p + c_{pu} \dot u_p + k_{gu} u_g + c_{gu} \dot u_g

    The force a bearing spring passes to the housing is +k u when the gear body is displaced by
    u (the spring pulls the housing along). The mesh force is internal: quasi-statically the two
    bearing forces cancel (-F on the pinion, +F on the gear), and F_b is what remains of the gear
    bodies' inertia, -(m_p u_p'' + m_g u_g'').

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.dynamics import bearing_force
    >>> system = geardyn.reference_system()
    >>> response = geardyn.simulate(system, duration=0.02)
    >>> bearing_force(system, response.displacement, response.velocity).shape
    (2, 1024)
    """
    (k_px, k_py), (k_gx, k_gy) = system.bearing_stiffness
    (c_px, c_py), (c_gx, c_gy) = system.bearing_damping
    q, v = np.asarray(displacement), np.asarray(velocity)  # complex phasors work too
    f_x = k_px * q[0] + c_px * v[0] + k_gx * q[3] + c_gx * v[3]
    f_y = k_py * q[1] + c_py * v[1] + k_gy * q[4] + c_gy * v[4]
    return np.stack([f_x, f_y])


def gear_interface_stiffness(system: GearSystem, frequency_hz: ArrayLike,
                             mesh_stiffness: float) -> np.ndarray:
    r"""Dynamic stiffness of the gears on their bearings seen from the housing, Z_s (n_f, 2, 2).

    The force the bearings pass to the housing per unit rigid displacement of the housing
    (x, y), with the gears free to move, at a constant mesh stiffness (the 6-DOF model
    linearised in contact, friction left out; ``GearSystem.linear_matrices``) [N/m].

    Parameters
    ----------
    system : GearSystem
    frequency_hz : array (n_f,)
        f [Hz], > 0 (at 0 the gears follow the housing rigidly and Z_s = 0).
    mesh_stiffness : float
        Constant mesh stiffness k [N/m], e.g. the mean of the TVMS.

    Returns
    -------
    complex ndarray (n_f, 2, 2)
        Rows and columns x, y.

    Notes
    -----
    With D = K - w^2 M + i w C the 6-DOF dynamic stiffness (bearings to a fixed housing), B the
    bearings' k_b + i w c_b on (x_p, y_p, x_g, y_g) and E (6, 2) the map from the housing's
    (x, y) to those DOFs, a housing displacement u moves the gears by q = D^-1 B E u, and

    .. math:: Z_s = E^T B E - E^T B D^{-1} B E .

    The two-way coupled housing then obeys (Z_h + Z_s) u = F_b with F_b the bearing force of the
    fixed-housing (6-DOF) run -- the blocked force of substructuring -- exactly for the linear
    model; ``housing_acceleration(..., gears=...)`` uses it.

    Examples
    --------
    >>> import numpy as np
    >>> import geardyn
    >>> from geardyn.dynamics import gear_interface_stiffness
    >>> k = gear_interface_stiffness(geardyn.reference_system(), np.array([100.0, 1000.0]), 4e8)
    >>> k.shape[0]
    2
    """
    freq = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    mass, damping, stiffness = system.linear_matrices(mesh_stiffness)
    (k_px, k_py), (k_gx, k_gy) = system.bearing_stiffness
    (c_px, c_py), (c_gx, c_gy) = system.bearing_damping
    e = np.zeros((6, 2))
    e[[0, 3], 0] = 1.0  # housing x moves the bases of the x bearings
    e[[1, 4], 1] = 1.0
    k_b = np.array([k_px, k_py, 0.0, k_gx, k_gy, 0.0])
    c_b = np.array([c_px, c_py, 0.0, c_gx, c_gy, 0.0])
    w = 2.0 * math.pi * freq[:, None, None]
    be = (k_b[:, None] + 1j * w * c_b[:, None]) * e           # (n_f, 6, 2)
    dynamic = stiffness - w**2 * mass + 1j * w * damping      # (n_f, 6, 6)
    return e.T @ be - np.swapaxes(be, 1, 2) @ np.linalg.solve(dynamic, be)


def housing_acceleration(bearing_force: ArrayLike, fs: float, housing: Housing,
                         gears: GearSystem | None = None,
                         mesh_stiffness: float | None = None) -> np.ndarray:
    r"""Steady-state housing acceleration for a periodic record of the bearing force [m/s^2].

    Parameters
    ----------
    bearing_force : array (..., n)
        Force on the housing, time on the last axis [N] (e.g. (2, n) from ``bearing_force``).
    fs : float
        Sampling rate [Hz].
    housing : Housing
    gears : GearSystem, optional
        Two-way correction: the housing carries these gears on their bearings, linearised at
        ``mesh_stiffness`` (``gear_interface_stiffness``); ``bearing_force`` must then be (2, n),
        rows x, y. Default None: one-way, each row driven alone.
    mesh_stiffness : float, optional
        [N/m], required with ``gears`` (e.g. the mean of the TVMS).

    Returns
    -------
    ndarray, the shape of ``bearing_force``
        Housing acceleration [m/s^2], per row.

    Notes
    -----
    The record is taken as one period of a periodic steady state: each DFT bin k (frequency
    k fs / n) is multiplied by the continuous accelerance ``housing.accelerance``. For a
    band-limited periodic record -- the anti-aliased 6-DOF record over whole periods of its mesh
    table (whole pinion revolutions; the hunting period for a gear fault) -- this is the exact
    steady-state response: no frequency warping (bilinear), no aliasing of the feedthrough 1/M
    (impulse invariance), and no start-up transient of the lightly damped mount mode, which a
    causal filter started from rest would leave for ~7 / (zeta omega_h) (60 dB). A record that is
    not periodic wraps around: its end acts as the past of its start, leaving a transient at the
    start of the size of the first mesh harmonics' housing response, decaying as
    exp(-zeta omega_h t). The Nyquist bin (even n) keeps Re(H): a real signal has a real
    Nyquist coefficient.

    Examples
    --------
    A sinusoidal force of amplitude 1 N far above the mount frequency moves the housing as a free
    mass: a = F / M.

    >>> import numpy as np
    >>> from geardyn.dynamics import Housing, housing_acceleration
    >>> fs, housing = 51200.0, Housing(20.0, mount_frequency_hz=300.0)
    >>> t = np.arange(51200) / fs
    >>> force = np.vstack([np.zeros_like(t), np.sin(2 * np.pi * 10e3 * t)])
    >>> a = housing_acceleration(force, fs, housing)
    >>> round(float(np.max(np.abs(a[1]))) * 20.0, 2)
    1.0
    """
    force = require_finite_array("bearing_force", bearing_force)
    if force.ndim == 0 or force.shape[-1] < 2:
        raise GearDesignError(f"bearing_force must have at least 2 samples on its last axis; "
                              f"got shape {force.shape}")
    fs = require_in_range("fs", fs, 0.0, 1e8, low_open=True)
    if not isinstance(housing, Housing):
        raise GearDesignError(f"housing must be a geardyn Housing; got {type(housing).__name__}")
    n = force.shape[-1]
    spectrum = np.fft.rfft(force, axis=-1)
    if gears is None:
        with np.errstate(invalid="ignore", over="ignore"):  # refused below
            spectrum *= _one_way_gain(housing, n, fs)  # in place: one record-sized array less
            acceleration = np.fft.irfft(spectrum, n=n, axis=-1)
        return _finite(acceleration, housing)
    freq = np.fft.rfftfreq(n, 1.0 / fs)
    if force.shape != (2, n):
        raise GearDesignError(f"bearing_force must be (2, n), rows x and y, with gears; got "
                              f"shape {force.shape}")
    if mesh_stiffness is None:
        raise GearDesignError("mesh_stiffness [N/m] is needed with gears (e.g. the mean of the "
                              "TVMS); got None")
    omega = 2.0 * math.pi * freq[1:]  # DC: no acceleration, as one-way
    z_h = housing._k - housing.mass * omega**2 + 1j * omega * housing.mount_damping
    total = (gear_interface_stiffness(gears, freq[1:], mesh_stiffness)
             + z_h[:, None, None] * np.eye(2))
    u = np.linalg.solve(total, spectrum[:, 1:].T[:, :, None])[:, :, 0].T
    accel = np.zeros_like(spectrum)
    accel[:, 1:] = -(omega**2) * u
    if n % 2 == 0:
        accel[:, -1] = accel[:, -1].real
    return np.fft.irfft(accel, n=n, axis=-1)


@functools.lru_cache(maxsize=8)  # 0.4 MB each at 51200 samples
def _one_way_gain(housing: Housing, n: int, fs: float) -> np.ndarray:
    """``housing.accelerance`` at the n-point record's DFT bins (read-only; kept per housing and
    record length: a dataset asks for the same at every sample). The Nyquist bin (even n) keeps
    Re(H)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # refused by _finite
        gain = housing.accelerance(np.fft.rfftfreq(n, 1.0 / fs))
    if n % 2 == 0:
        gain[-1] = gain[-1].real
    gain.flags.writeable = False
    return gain


def _finite(acceleration: np.ndarray, housing: Housing) -> np.ndarray:
    """The periodic (steady-state) housing response exists only where the mount's receptance is
    finite at every record frequency: an undamped mount resonating on a record line, or a mass or
    mount so small that the FRF overflows, gives inf/NaN; refuse it instead of returning NaN."""
    if not np.all(np.isfinite(acceleration)):
        raise GearDesignError(
            f"the housing response is not finite for Housing(mass={housing.mass!r}, "
            f"mount_frequency_hz={housing.mount_frequency_hz!r}, damping_ratio="
            f"{housing.damping_ratio!r}): damping_ratio must be > 0 and mass and "
            "mount_frequency_hz of a real housing (kg, Hz), so that its periodic response at "
            "every record frequency is finite; got non-finite values")
    return acceleration
