"""The seed paper's four cases as configs: a healthy pair and three faults on pinion tooth 0."""

from __future__ import annotations

from typing import Any

from geardyn.config import SimulationConfig, parse_simulation_config

__all__ = ["CASE_LABELS", "SEED_CASES", "seed_config"]

#: The seed's cases as config mappings (the same content as ``examples/<name>.toml``).
SEED_CASES: dict[str, dict[str, Any]] = {
    "healthy": {},
    "crack": {"faults": [{"type": "crack", "gear": "pinion", "tooth": 0, "depth": 1e-3,
                          "angle_deg": 45.0, "start": 0.5}]},
    "pit": {"faults": [{"type": "pit", "gear": "pinion", "tooth": 0, "length": 1e-3,
                        "width": 10e-3, "depth": 0.5e-3}]},
    "missing": {"faults": [{"type": "missing", "gear": "pinion", "tooth": 0}]},
}
#: How the figures and tables label each seed case.
CASE_LABELS = {
    "healthy": "healthy",
    "crack": "root crack 1 mm / 45 deg (mid-fillet)",
    "pit": "pit 1 x 10 x 0.5 mm at pitch point",
    "missing": "missing tooth",
}


def seed_config(name: str, *, duration: float = 1.0, fs: float = 51200.0,
                snr_db: float | None = None, seed: int = 0,
                contact: str | None = None, model: str | None = None) -> SimulationConfig:
    """The config of one seed case on the reference rig.

    Parameters
    ----------
    name : str
        ``"healthy"``, ``"crack"``, ``"pit"`` or ``"missing"`` (:data:`SEED_CASES`).
    duration : float
        Signal length after settling [s].
    fs : float
        Sampling rate [Hz].
    snr_db : float, optional
        White noise at this signal-to-noise ratio [dB]; None: no noise.
    seed : int
        Seed of the noise generator.
    contact : str, optional
        The tooth-contact model of ``GearSystem`` (``"geometric"`` or ``"extended"``); None:
        the reference system's.
    model : str, optional
        The stiffness model, ``"pe"`` or ``"fe"``; None: ``"pe"``, the seed's.

    Returns
    -------
    SimulationConfig
        The validated config (its ``source`` is ``"<name>"``).

    Raises
    ------
    GearDesignError
        An unknown case name (the message lists the four), or a setting out of range.

    Examples
    --------
    >>> from geardyn.study import seed_config
    >>> config = seed_config("crack", duration=0.5, contact="geometric")
    >>> config.simulation.duration, config.source
    (0.5, '<crack>')
    >>> scenario = config.scenario()
    >>> scenario.system.contact, scenario.faults[0]
    ('geometric', RootCrack(gear='pinion', tooth=0, depth=0.001, angle_deg=45.0, start=0.5, ...))
    >>> seed_config("chipped")
    Traceback (most recent call last):
    ...
    geardyn._errors.GearDesignError: case must be one of ...
    """
    if name not in SEED_CASES:
        from geardyn._validate import require_choice

        require_choice("case", name, tuple(SEED_CASES))
    sim: dict[str, Any] = {"duration": duration, "fs": fs, "seed": seed}
    if snr_db is not None:
        sim["snr_db"] = snr_db
    mapping = {**SEED_CASES[name], "simulation": sim}
    if contact is not None:
        mapping["system"] = {"contact": contact}
    if model is not None:
        mapping["stiffness"] = {**mapping.get("stiffness", {}), "model": model}
    return parse_simulation_config(mapping, source=f"<{name}>")
