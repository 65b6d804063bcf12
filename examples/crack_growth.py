"""Crack-growth series on the reference rig: how the seed's root crack shows as it deepens.

The seed's conclusion points to prognostics: simulate the fault's progression and its signature.
This script runs the seed's 45 deg mid-fillet crack on pinion tooth 0 at several depths, and
tabulates and plots the TVMS drop, the synchronous sideband energy and NA4 against depth.

    python examples/crack_growth.py --out crack-growth      # writes crack_growth.csv / .png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

DEPTHS_MM = (0.25, 0.5, 1.0, 1.5, 2.0)


def crack_series(depths_mm=DEPTHS_MM, duration: float = 0.5):
    """One row per depth (0 = healthy): TVMS minimum, sideband energy re healthy, NA4, FM4."""
    import pandas as pd

    from geardyn.case import run_case
    from geardyn.config import parse_simulation_config

    rows = []
    for depth in (0.0, *depths_mm):
        faults = [{"type": "crack", "depth": depth * 1e-3, "angle_deg": 45.0, "start": 0.5}]
        config = parse_simulation_config(
            {"faults": faults if depth else [], "simulation": {"duration": duration}},
            source=f"crack {depth} mm",
        )
        case = run_case(f"{depth:g} mm", config)
        a = case.analysis
        rows.append(
            {
                "depth_mm": depth,
                "tvms_min": float(np.min(case.stiffness.total)),
                "sideband_energy": a.total_sideband_energy,
                "na4": a.residual_kurtosis,
                "fm4": a.indicators["fm4"],
                "rms": a.rms,
            }
        )
    frame = pd.DataFrame(rows).set_index("depth_mm")
    base = frame.iloc[0]
    frame["tvms_min_change_percent"] = 100 * (frame["tvms_min"] / base["tvms_min"] - 1)
    frame["sideband_energy_db"] = 10 * np.log10(frame["sideband_energy"] / base["sideband_energy"])
    return frame


def plot(frame):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(11, 3.2))
    for ax, col, label in zip(
        axes,
        ("tvms_min_change_percent", "sideband_energy_db", "na4"),
        ("min TVMS change [%]", "sideband energy re healthy [dB]", "NA4 (residual kurtosis)"),
        strict=True,
    ):
        ax.plot(frame.index, frame[col], "o-", color="tab:red")
        ax.set_xlabel("crack depth [mm]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    fig.suptitle("Seed root crack (45 deg, mid-fillet, pinion tooth 0) against depth")
    fig.tight_layout()
    return fig


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("."))
    parser.add_argument("--duration", type=float, default=0.5)
    args = parser.parse_args(argv)
    frame = crack_series(duration=args.duration)
    args.out.mkdir(parents=True, exist_ok=True)
    frame.to_csv(args.out / "crack_growth.csv", float_format="%.6g")
    plot(frame).savefig(args.out / "crack_growth.png", dpi=110)
    print(frame.round(4).to_string())


if __name__ == "__main__":
    main()
