"""One simulated measurement: the dynamics at the fluctuating speed, then the chain."""

from __future__ import annotations

from typing import Any

import numpy as np

from geardyn.measurement.chain import MeasuredSignal, MeasurementChain, apply_chain

__all__ = ["simulate_measurement"]


def simulate_measurement(system: Any, duration: float, chain: MeasurementChain | None = None, *,
                         seed: Any = 0, fs: float = 51200.0, location: str = "housing",
                         direction_deg: float | None = None, quantity: str = "acceleration",
                         faults=(), settle: float | None = None) -> MeasuredSignal:
    """Simulate ``system`` and record it through ``chain`` (all parts optional).

    A shortcut for ``geardyn.Scenario(..., chain=chain, noise=Noise(None, seed)).run()``: the
    speed fluctuation drives the dynamics (``simulate(..., speed_ratio=...)``, the mesh
    stiffness read at the integrated shaft angle), then the chain's lines, impacts, sensor
    path and floor are drawn from ``seed`` (``geardyn.scenario.chain_seed``).

    Parameters
    ----------
    system : GearSystem
    duration : float
        Length of the record [s].
    chain : MeasurementChain, optional
        Default: the empty chain (the plain simulated signal, its nominal angle and tacho).
    seed : int or tuple of int
        Seed of the random parts.
    fs : float
        Sampling rate [Hz].
    location, direction_deg, quantity
        The sensor (``geardyn.scenario.Sensor``).
    faults, settle
        As in ``geardyn.Scenario``.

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
    from geardyn.scenario import Noise, Scenario, Sensor

    scenario = Scenario(system=system, faults=tuple(faults),
                        sensor=Sensor(location, direction_deg, quantity), duration=duration,
                        fs=fs, settle=settle, noise=Noise(None, seed), chain=chain)
    result = scenario.run()
    if result.recorded is not None:
        return result.recorded
    pair = system.pair
    clean = result.clean_signal
    return apply_chain(MeasurementChain(), clean, fs,
                       np.asarray(result.response.pinion_angle)[: clean.size],
                       gear_ratio=pair.gear.teeth / pair.pinion.teeth, seed=seed,
                       speed_ratio_used=np.ones(clean.size))
