"""FE mesh stiffness (model="fe") of the 23/84 pair against the PE model in the same process.

Measures, for the issue-12 pair (m = 2 mm, W = 20 mm, bores 10 / 30 mm):

- the FE build of each gear's influence table (from the table's own record when it comes from
  the disk cache; ``--build`` rebuilds both in a temporary cache folder: minutes);
- a full revolution of ``mesh_stiffness(model="fe")`` with the tables in memory (a sweep or a
  dataset), and with the tables read from the disk cache (a new process);
- the PE ``mesh_stiffness`` of the same pair (tooth grids warm), and the ratio;
- the coupled load sharing alone on PE stand-in tables (no FE), for the share of the solve.

Usage: ``python benchmarks/bench_fe_pair.py [--points-per-mesh 200] [--build]``
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
import warnings

import numpy as np

from geardyn._errors import GearDesignWarning
from geardyn.geometry.spec import Gear, GearPair
from geardyn.stiffness.tvms import mesh_stiffness


def _best(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points-per-mesh", type=int, default=200)
    parser.add_argument("--build", action="store_true",
                        help="rebuild both FE tables in a temporary cache folder (minutes)")
    args = parser.parse_args()
    warnings.simplefilter("ignore", GearDesignWarning)  # pinion theta_f = 0.131: known

    from geardyn.stiffness import fe
    from geardyn.stiffness.fe import pair as fe_pair
    from geardyn.stiffness.fe import source as fe_source
    from geardyn.stiffness.fe.pe_table import pe_table_source

    if args.build:
        os.environ[fe.CACHE_ENV] = tempfile.mkdtemp(prefix="geardyn-bench-fe-")
    pair = GearPair(Gear(23, 2e-3, 20e-3, bore_radius=10e-3),
                    Gear(84, 2e-3, 20e-3, bore_radius=30e-3))
    ppm = args.points_per_mesh
    t0 = time.perf_counter()
    ms_fe = mesh_stiffness(pair, points_per_mesh=ppm, model="fe")
    first = time.perf_counter() - t0
    tables = {side: fe.influence_table(gear, fe_source.fe_table_radii(gear),
                                       driving=side == "pinion")
              for side, gear in (("pinion", pair.pinion), ("gear", pair.gear))}
    for side, t in tables.items():
        print(f"FE table {side:6s}: {t.n_dofs} dofs, {t.radii.size} radii x {t.teeth.size} "
              f"teeth, build {t.build_seconds:.1f} s")
    print(f"first mesh_stiffness(model='fe') in this process: {first:.2f} s "
          f"({'built' if args.build else 'disk cache or build'})")

    def fe_memory():
        return mesh_stiffness(pair, points_per_mesh=ppm, model="fe")

    def fe_disk():
        fe_source._FE_TABLES.clear()
        return mesh_stiffness(pair, points_per_mesh=ppm, model="fe")

    def pe():
        return mesh_stiffness(pair, points_per_mesh=ppm)

    standin = pe_table_source(radii=fe_source.fe_table_radii)

    def coupled_pe():
        return fe_pair.coupled_mesh_stiffness(pair, standin, points_per_mesh=ppm)

    pe()
    t_fe, t_fe_med = _best(fe_memory, 30)
    t_disk, t_disk_med = _best(fe_disk, 10)
    t_pe, t_pe_med = _best(pe, 30)
    t_cpe, t_cpe_med = _best(coupled_pe, 10)
    n = ms_fe.angle.size
    print(f"one revolution, {n} angles ({ppm} per mesh), best / median of repeats:")
    print(f"  FE, tables in memory : {1e3 * t_fe:7.2f} / {1e3 * t_fe_med:7.2f} ms")
    print(f"  FE, tables from disk : {1e3 * t_disk:7.2f} / {1e3 * t_disk_med:7.2f} ms")
    print(f"  PE (warm)            : {1e3 * t_pe:7.2f} / {1e3 * t_pe_med:7.2f} ms")
    print(f"  coupled on PE tables : {1e3 * t_cpe:7.2f} / {1e3 * t_cpe_med:7.2f} ms "
          f"(stand-in tables built per call)")
    print(f"ratio FE (memory) / PE: {t_fe / t_pe:.2f}x; FE (disk) / PE: {t_disk / t_pe:.2f}x")
    ms_pe = pe()
    double = ms_pe.pairs_in_contact == 2
    print("TVMS [N/m]        max        min       mean  double mean  single mean")
    for name, ms in (("PE", ms_pe), ("FE", ms_fe)):
        print(f"  {name}   {ms.total.max():10.4g} {ms.total.min():10.4g} {ms.mean:10.4g} "
              f"{ms.total[double].mean():12.4g} {ms.total[~double].mean():12.4g}")
    rel = [ms_pe.total.max() / ms_fe.total.max(), ms_pe.total.min() / ms_fe.total.min(),
           ms_pe.mean / ms_fe.mean, ms_pe.total[double].mean() / ms_fe.total[double].mean(),
           ms_pe.total[~double].mean() / ms_fe.total[~double].mean()]
    print("  PE vs FE " + " ".join(f"{100 * (r - 1):+9.1f}%" for r in rel))
    # issue 12's independent coupled FE pair: PE +22 % in double contact (where the maximum
    # is), -8 % in single contact (the minimum), +14 % in the mean; rounded to 1 %
    issue = [1.22, 0.92, 1.14, 1.22, 0.92]
    print("  implied FE_ours / FE_independent - 1 (max~double, min~single, mean, double, "
          "single): " + " ".join(f"{100 * (i / r - 1):+.1f}%" for i, r in zip(issue, rel,
                                                                               strict=True)))


if __name__ == "__main__":
    main()
