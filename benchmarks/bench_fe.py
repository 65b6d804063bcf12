"""FE influence tables: first build and cached load of the four issue-12 cases, and what they say.

For each gear (z = 23 with bores 10 and 14.5 mm, z = 84 with bores 30 and 75.5 mm; m = 2 mm,
W = 20 mm, plane strain) the table the pair model asks for (teeth -2..2, 24 Chebyshev radii from
the form radius to the tip) is built with the default mesh into an empty temporary cache, then
loaded again from it. Baseline in the same process: the potential-energy ``tooth_compliance``
at the same radii. Also printed: the PE/FE stiffness ratio over the flank (the independent FE of
issue 12 found PE 6-11, 12-23, 4-8, 21-53 % too soft) and the seed crack's cracked/healthy
stiffness ratio (independent FE: 0.77-0.79). ``--plot DIR`` writes ``fe_cases.png`` there.
Usage: ``python benchmarks/bench_fe.py [--plot DIR]``.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from geardyn import Gear, RootCrack
from geardyn._errors import GearDesignWarning
from geardyn.stiffness.fe import influence_table
from geardyn.stiffness.potential_energy import tooth_compliance

CASES = [(23, 10e-3, "6-11 %"), (23, 14.5e-3, "12-23 %"), (84, 30e-3, "4-8 %"),
         (84, 75.5e-3, "21-53 %")]


def chebyshev_radii(gear, n=24):
    x = 0.5 * (1.0 - np.cos(np.pi * np.arange(n) / (n - 1)))
    return gear.form_radius + (gear.tip_radius - gear.form_radius) * x


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", type=Path, default=None)
    args = parser.parse_args()
    warnings.simplefilter("ignore", GearDesignWarning)
    os.environ["GEARDYN_CACHE_DIR"] = tempfile.mkdtemp(prefix="geardyn-bench-fe-")
    curves = []
    for z, bore, issue in CASES:
        gear = Gear(z, 2e-3, 20e-3, bore_radius=bore)
        radii = chebyshev_radii(gear)
        t0 = time.perf_counter()
        table = influence_table(gear, radii)
        build = time.perf_counter() - t0
        t0 = time.perf_counter()
        cached = influence_table(gear, radii)
        load = time.perf_counter() - t0
        t0 = time.perf_counter()
        pe = tooth_compliance(gear, radii).total
        pe_time = time.perf_counter() - t0
        assert cached.from_cache
        fe = table.diagonal[table.index(0)]
        soft = 1.0 - fe / pe  # 1 - k_PE / k_FE
        curves.append((z, bore, radii, fe / pe))
        print(f"z={z:3d} bore={bore * 1e3:5.1f} mm: build {build:5.1f} s ({table.n_dofs} dofs), "
              f"cached {load * 1e3:6.1f} ms, PE {pe_time * 1e3:5.2f} ms (cached/PE "
              f"{load / pe_time:5.1f}x); PE too soft by {soft.min():.1%}..{soft.max():.1%} "
              f"(independent FE: {issue})", flush=True)
    pinion = Gear(23, 2e-3, 20e-3, bore_radius=10e-3)
    radii = chebyshev_radii(pinion, 9)
    crack = RootCrack("pinion", 0, depth=1e-3, angle_deg=45.0, start=0.5)
    t0 = time.perf_counter()
    healthy = influence_table(pinion, radii, teeth=(0,)).diagonal[0]
    cracked_table = influence_table(pinion, radii, teeth=(0,), faults=(crack,))
    crack_time = time.perf_counter() - t0
    ratio = healthy / cracked_table.diagonal[0]
    pe_ratio = tooth_compliance(pinion, radii).total / tooth_compliance(
        pinion, radii, faults=(crack,)).total
    print(f"seed crack, z=23 bore 10 mm: FE cracked/healthy {ratio.min():.3f}..{ratio.max():.3f}"
          f" (independent FE 0.77-0.79), PE {pe_ratio.min():.3f}..{pe_ratio.max():.3f}; "
          f"both tables {crack_time:.1f} s; crack open under every load: "
          f"{bool(np.all(cracked_table.crack_opening > 0))}")
    depth_sweep(pinion)
    if args.plot is not None:
        import matplotlib.pyplot as plt

        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
        for z, bore, r, k_ratio in curves:
            u = (r - r.min()) / (r.max() - r.min())
            ax1.plot(u, k_ratio, label=f"z = {z}, bore {bore * 1e3:g} mm")
        ax1.set(xlabel="position on the flank (form point 0, tip 1)",
                ylabel="k_PE / k_FE", title="PE against the FE model, tooth stiffness")
        ax1.legend()
        u = (radii - radii.min()) / (radii.max() - radii.min())
        ax2.plot(u, ratio, "o-", label="FE")
        ax2.plot(u, pe_ratio, "s-", label="PE")
        ax2.axhspan(0.77, 0.79, color="0.85", label="independent FE (issue 12)")
        ax2.set(xlabel="position on the flank (form point 0, tip 1)",
                ylabel="k_cracked / k_healthy", title="seed crack (1 mm, 45 deg, mid-fillet)")
        ax2.legend()
        fig.tight_layout()
        args.plot.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.plot / "fe_cases.png", dpi=120)
        print(f"figure: {args.plot / 'fe_cases.png'}")


def depth_sweep(pinion) -> None:
    """A sweep over crack depth: one cached model per depth; interpolation over depth measured.

    Tables (tooth alone, 9 radii) at depths 0, 0.5, ..., 2 mm; the compliance at 0.75 and
    1.25 mm by cubic interpolation over depth against a direct FE model at those depths.
    """
    from scipy.interpolate import CubicSpline

    radii = chebyshev_radii(pinion, 9)
    grid = np.arange(0.0, 2.01e-3, 0.5e-3)
    times, tables = [], []
    for depth in grid:
        faults = () if depth == 0 else (RootCrack("pinion", 0, depth=float(depth)),)
        t0 = time.perf_counter()
        tables.append(influence_table(pinion, radii, teeth=(0,), faults=faults).diagonal[0])
        times.append(time.perf_counter() - t0)
    spline = CubicSpline(grid, np.array(tables), axis=0)
    worst = 0.0
    for depth in (0.75e-3, 1.25e-3):
        direct = influence_table(pinion, radii, teeth=(0,),
                                 faults=(RootCrack("pinion", 0, depth=depth),)).diagonal[0]
        worst = max(worst, float(np.max(np.abs(spline(depth) / direct - 1))))
    pitch = tables[0][4] / np.array(tables)[:, 4]
    print("crack depth sweep (z=23, bore 10 mm, mid flank): k/k_healthy "
          + ", ".join(f"{d * 1e3:.1f} mm {k:.3f}" for d, k in zip(grid, pitch, strict=True))
          + f"; {np.mean(times[1:]):.1f} s per depth (one model per depth, cached); cubic "
          f"interpolation over the 0.5 mm depth grid vs direct FE: {worst:.2%} max")


if __name__ == "__main__":
    main()
