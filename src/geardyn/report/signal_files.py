"""The signal of each analysed case as a NetCDF-3 file, with what produced it as metadata."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

__all__ = ["write_case_signals"]


def write_case_signals(out: Path, cases: Mapping[str, Any]) -> list[Path]:
    """One NetCDF signal file per case, with its config and key frequencies as metadata.

    Parameters
    ----------
    out : path-like
        The folder (must exist); case ``name`` goes to ``out/<name>.nc``.
    cases : mapping of str to CaseResult
        Analysed cases by name (:func:`geardyn.case.run_case`).

    Returns
    -------
    list of pathlib.Path
        The files written, in the order of ``cases``.

    Examples
    --------
    >>> from pathlib import Path
    >>> from geardyn.io import read_recording
    >>> from geardyn.report.signal_files import write_case_signals
    >>> from geardyn.case import run_case
    >>> from geardyn.study import seed_config
    >>> case = run_case("crack", seed_config("crack", duration=0.2, fs=12800.0))
    >>> [path] = write_case_signals(Path("."), {"crack": case})
    >>> recording = read_recording(path)
    >>> recording.fs, recording.attrs["teeth"], recording.attrs["faults"]
    (12800.0, 23, 'crack:pinion:0')
    """
    from geardyn.faults import format_fault
    from geardyn.io import write_signal

    paths = []
    for name, case in cases.items():
        pair = case.system.pair
        sim = case.config.simulation
        attrs = {
            "shaft": case.shaft,  # the shaft the analysis follows (TSA, sidebands)
            "shaft_frequency_hz": case.shaft_hz,
            "teeth": case.teeth,
            "mesh_frequency_hz": case.shaft_hz * case.teeth,
            "pinion_speed_rpm": case.system.pinion_speed_rpm,
            "pinion_teeth": pair.pinion.teeth,
            "gear_teeth": pair.gear.teeth,
            "sensor": (f"{sim.sensor_quantity} at the {sim.sensor_location} bearing, "
                       f"{sim.sensor_direction_deg or 90.0:g} deg from the "
                       "friction direction (90 = line of action)"),
            "faults": "; ".join(format_fault(f) for f in case.faults) or "none",
            "config_toml": case.config.to_toml(),
        }
        quantity = sim.sensor_quantity
        paths.append(write_signal(Path(out) / f"{name}.nc", case.signal, case.fs, case=name,
                                  name=quantity, units=case.units,
                                  long_name=f"{sim.sensor_location} bearing {quantity}",
                                  attrs=attrs, companions=case.companions,
                                  time_start=case.time_start))
    return paths
