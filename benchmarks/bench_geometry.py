"""Speed of the geometry inner loop, as ratios against baselines run in the same process.

``Gear.half_thickness(y)`` is what the stiffness integrals call on tens of thousands of points per
gear. Baselines: (1) the obvious exact method, a bracketing root finder (scipy brentq) per point
on each segment's parameter; (2) the obvious fast approximate method, ``np.interp`` on a dense
polyline of the profile (its error is printed too). Also: constructing a Gear (all derived
geometry, tables included) against one call of half_thickness on 1e5 points.
"""

import time
import warnings

import numpy as np
from scipy.optimize import brentq

from geardyn import GearDesignWarning
from geardyn.geometry import Gear
from geardyn.geometry import fillet as fil
from geardyn.geometry import involute as inv


def best_time(fn, repeat=7):
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def brentq_half_thickness(gear, y):
    f = gear._flank
    out = np.empty_like(y)
    for i, v in enumerate(y):
        if v <= gear.form_point[1]:
            g = brentq(lambda t, v=v: fil.trochoid_point(t, *f.fil_args)[1] - v,
                       gear.form_gamma - 1e-6, np.pi / 2 + 1e-6, xtol=1e-16)
            out[i] = fil.trochoid_point(g, *f.fil_args)[0]
        else:
            r = brentq(lambda s, v=v: inv.involute_point(s, *f.inv_args)[1] - v,
                       gear.base_radius, gear.tip_radius, xtol=1e-16)
            out[i] = inv.involute_point(r, *f.inv_args)[0]
    return out


def main():
    warnings.simplefilter("ignore", GearDesignWarning)
    rng = np.random.default_rng(0)
    print(f"{'gear':>10} {'n':>7} {'t_ours':>9} {'x brentq':>9} {'x interp':>9} "
          f"{'interp err':>11} {'ours err':>9}")
    for teeth in (23, 84, 12):
        gear = Gear(teeth, 2e-3, 20e-3)
        y = rng.uniform(gear.root_section_y, gear.tip_point[1], 100_000)
        t_ours = best_time(lambda: gear.half_thickness(y))  # noqa: B023
        few = y[:500]
        t_brent = best_time(lambda: brentq_half_thickness(gear, few), repeat=1)  # noqa: B023
        t_brent *= y.size / few.size
        exact = brentq_half_thickness(gear, few)
        profile = gear.tooth_profile(points=20_001)
        t_interp = best_time(lambda: np.interp(y, profile.y, profile.x))  # noqa: B023
        err_interp = np.max(np.abs(np.interp(few, profile.y, profile.x) - exact))
        err_ours = np.max(np.abs(gear.half_thickness(few) - exact))
        label = f"z={teeth}"
        print(f"{label:>10} {y.size:>7} {t_ours * 1e3:>7.2f}ms {t_brent / t_ours:>8.0f}x "
              f"{t_interp / t_ours:>8.2f}x {err_interp * 1e6:>9.2e}um {err_ours * 1e6:>7.1e}um")
    t_build = best_time(lambda: Gear(23, 2e-3, 20e-3))
    gear = Gear(23, 2e-3, 20e-3)
    y = rng.uniform(gear.root_section_y, gear.tip_point[1], 100_000)
    t_call = best_time(lambda: gear.half_thickness(y))
    print(f"Gear(23) construction: {t_build * 1e3:.2f} ms = {t_build / t_call:.2f} x "
          "half_thickness on 1e5 points")
    print("x brentq: how many times slower per point the exact root-finder baseline is; "
          "x interp: the same for np.interp on a 20001-point polyline (approximate)")


if __name__ == "__main__":
    main()
