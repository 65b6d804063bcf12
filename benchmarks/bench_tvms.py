"""Full-revolution TVMS of the reference 23/84 pair against a straightforward quad baseline.

Fast path: ``mesh_stiffness`` (cumulative section moments, one healthy evaluation per contact
position, reused by every pair). Baseline, in the same process: ``scipy.integrate.quad`` of
every beam term of both teeth at every distinct contact position (``tooth_compliance_quad``,
with the geometry's own half_thickness(y) inversion), plus Sainsot and Hertz. The baseline is
given the same reuse of positions, so the ratio is conservative: a baseline that integrated
every pair at every angle would do about points_per_mesh * z_p * eps / n_positions = 23 times
more work. Usage: ``python benchmarks/bench_tvms.py [--points-per-mesh 100] [--quick]``
(``--quick`` times the baseline on every 8th position and scales).
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from geardyn._errors import GearDesignWarning
from geardyn.geometry.contact import gear_contact_radius, mesh_grid, pinion_contact_radius
from geardyn.geometry.spec import Gear, GearPair
from geardyn.stiffness.hertz import hertz_stiffness
from geardyn.stiffness.potential_energy import _healthy_tooth, tooth_compliance_quad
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
    parser.add_argument("--points-per-mesh", type=int, default=100)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    warnings.simplefilter("ignore", GearDesignWarning)  # pinion theta_f = 0.131 > 0.12: known

    pair = GearPair(Gear(23, 2e-3, 20e-3, bore_radius=10e-3),
                    Gear(84, 2e-3, 20e-3, bore_radius=20e-3))
    ppm = args.points_per_mesh

    def cold():
        _healthy_tooth.cache_clear()  # rebuild both teeth's grids and moments every call
        return mesh_stiffness(pair, points_per_mesh=ppm)

    def warm():
        return mesh_stiffness(pair, points_per_mesh=ppm)

    ms = cold()
    t_cold, t_cold_med = _best(cold, 20)
    warm()
    t_warm, t_warm_med = _best(warm, 50)

    grid = mesh_grid(pair, 1, ppm)
    s = grid.positions
    every = 8 if args.quick else 1
    sample = np.arange(0, len(s), every)
    t0 = time.perf_counter()
    c_p = tooth_compliance_quad(pair.pinion, pinion_contact_radius(pair, s[sample]))
    c_g = tooth_compliance_quad(pair.gear, gear_contact_radius(pair, s[sample]))
    k_h = hertz_stiffness(20e-3, 206e9, 0.3)
    k_base = 1.0 / (1.0 / k_h + c_p.total + c_g.total)
    # gather onto the angle grid as the fast path does (negligible next to quad)
    t_base = (time.perf_counter() - t0) * len(s) / len(sample)

    occupied = grid.position_index >= 0
    fast_at_sample = np.empty(len(sample))
    j = grid.position_index
    for n, idx in enumerate(sample):
        fast_at_sample[n] = ms.pair_stiffness[occupied & (j == idx)][0]
    deviation = np.max(np.abs(fast_at_sample / k_base - 1.0))

    n_angles = len(ms.angle)
    n_contacts = int(occupied.sum())
    print(f"reference pair 23/84, {ppm} points per mesh period: {n_angles} angles, "
          f"{len(s)} distinct contact positions, {n_contacts} pair contacts per revolution")
    print(f"fast, cold (grids + moments rebuilt): best {1e3 * t_cold:.3f} ms, "
          f"median {1e3 * t_cold_med:.3f} ms")
    print(f"fast, warm (healthy teeth cached):    best {1e3 * t_warm:.3f} ms, "
          f"median {1e3 * t_warm_med:.3f} ms")
    sampled = " (1/8 sampled, scaled)" if args.quick else ""
    print(f"baseline quad at every distinct position{sampled}: "
          f"{t_base:.2f} s ({1e3 * t_base / len(s):.1f} ms per position, both teeth)")
    print(f"ratio baseline / fast cold: {t_base / t_cold:.0f}x   (warm: {t_base / t_warm:.0f}x)")
    print(f"ratio naive baseline (quad at all {n_contacts} pair contacts) / fast cold: "
          f"{t_base * n_contacts / len(s) / t_cold:.0f}x (extrapolated)")
    print(f"max |K_fast / K_quad - 1| over {len(sample)} positions: {deviation:.2e}")


if __name__ == "__main__":
    main()
