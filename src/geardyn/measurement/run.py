"""One simulated measurement: the dynamics at the fluctuating speed, then the chain."""

from __future__ import annotations

import inspect
from typing import Any

import numpy as np

from geardyn.measurement.chain import MeasuredSignal, MeasurementChain, apply_chain, speed_profile

__all__ = ["simulate_measurement"]


def _supports_speed_ratio() -> bool:
    from geardyn.dynamics.simulate import simulate

    return "speed_ratio" in inspect.signature(simulate).parameters


def simulate_measurement(system: Any, duration: float, chain: MeasurementChain | None = None, *,
                         seed: Any = 0, fs: float = 51200.0, location: str = "housing",
                         direction_deg: float | None = None, quantity: str = "acceleration",
                         faults=(), stiffness: Any = None, settle: float | None = None
                         ) -> MeasuredSignal:
    """Simulate ``system`` and record it through ``chain`` (all parts optional).

    The speed fluctuation is drawn first (``speed_profile``); the dynamics follow it: with
    ``simulate(..., speed_ratio=...)`` the mesh stiffness is read at the integrated shaft
    angle. Without that option the constant-speed response is resampled at the fluctuating
    angle, x(t) = x_c(theta(t) / omega): exact for a vibration locked to the shaft angle, it
    leaves the structural resonances where the nominal speed puts the lines near them (an
    error of the order of the speed deviation over the resonance's relative bandwidth).

    Parameters
    ----------
    system : GearSystem
    duration : float
        Length of the record [s].
    chain : MeasurementChain, optional
        Default: the empty chain (the plain simulated signal, its nominal angle and tacho).
    seed : int or tuple of int
        Seed of the random parts (``geardyn.measurement.chain.chain_streams``).
    fs : float
        Sampling rate [Hz].
    location, direction_deg, quantity
        The sensor (``Response.signal``).
    faults, stiffness, settle
        As in ``geardyn.simulate``.

    Returns
    -------
    MeasuredSignal

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.measurement import MeasurementChain, SpeedFluctuation, simulate_measurement
    >>> chain = MeasurementChain(speed=SpeedFluctuation(drift_std=2e-4))
    >>> record = simulate_measurement(geardyn.reference_system(), 0.1, chain, seed=1)
    >>> record.signal.size, round(float(record.speed_ratio.mean()), 2)
    (5120, 1.0)
    """
    from geardyn.dynamics.simulate import simulate

    chain = MeasurementChain() if chain is None else chain
    n = max(1, round(duration * fs))
    omega = system.omega_pinion
    constant = chain.speed is None or chain.speed.is_constant
    options = {"faults": faults, "stiffness": stiffness, "settle": settle, "fs": fs}
    if constant or _supports_speed_ratio():
        profile = speed_profile(chain, n, fs, system.pinion_speed_rpm, seed)
        if constant:
            response = simulate(system, duration, **options)
        else:
            response = simulate(system, duration, speed_ratio=profile.ratio, **options)
        x = response.signal(direction_deg, location=location, quantity=quantity)
        angle = getattr(response, "pinion_angle", None)
        angle = np.asarray(angle) if angle is not None else profile.angle
        ratio = profile.ratio
    else:
        # the record starts at pinion angle 0 (whole-revolution settle): the profile too
        profile = speed_profile(chain, n, fs, system.pinion_speed_rpm, seed)
        span = float(profile.angle[-1]) / omega
        response = simulate(system, span + 8.0 / fs, **options)
        x_c = response.signal(direction_deg, location=location, quantity=quantity)
        from geardyn.signals.tsa import _spline_coefficients, _spline_evaluate

        position = np.clip(profile.angle / omega * fs, 0.0, x_c.size - 1.0)
        x = _spline_evaluate(_spline_coefficients(x_c), position)
        angle, ratio = profile.angle + response.pinion_angle[0], profile.ratio
    gear_ratio = system.pair.gear.teeth / system.pair.pinion.teeth
    return apply_chain(chain, x, fs, angle, gear_ratio=gear_ratio, seed=seed,
                       speed_ratio_used=ratio)
