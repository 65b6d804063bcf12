"""FE influence tables: first build and cached load of the four issue-12 cases, and what they say.

For each gear (z = 23 with bores 10 and 14.5 mm, z = 84 with bores 30 and 75.5 mm; m = 2 mm,
W = 20 mm, plane strain) the table the pair model asks for (teeth -2..2, 24 Chebyshev radii from
the form radius to the tip) is built with the default mesh into an empty temporary cache, then
loaded again from it. Baseline in the same process: the potential-energy ``tooth_compliance``
at the same radii. Also printed: the PE/FE stiffness ratio over the flank (the independent FE of
issue 12 found PE 6-11, 12-23, 4-8, 21-53 % too soft) and the seed crack's cracked/healthy
stiffness ratio (independent FE: 0.77-0.79). ``--plot DIR`` writes ``fe_cases.png`` there.

The independent FE's figures are ranges over the flank, rounded to 1 %; the implied agreement
of this FE with it is k_ours / k_indep = (1 - s_indep) / (1 - s_ours) at each end of the range
(s = 1 - k_PE / k_FE, the same PE on both sides), with the rounding as a +-0.5 % band on s.

``--checks`` adds the closed forms (Lame, Timoshenko) and the symmetry of the tables
(Maxwell-Betti, rotation); ``--convergence`` the default mesh against every size halved for
the four cases (minutes). The crack-depth sweep is measured on the pair model's tables (teeth
-2..2, 24 radii): the cost per depth, and ``crack_depth_source`` (cubic in depth over a 0.5 mm
grid) against direct FE, for the tooth and for the pair TVMS.
Usage: ``python benchmarks/bench_fe.py [--plot DIR] [--checks] [--convergence]``.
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
INDEPENDENT = {(23, 10e-3): (0.06, 0.11), (23, 14.5e-3): (0.12, 0.23), (84, 30e-3): (0.04, 0.08),
               (84, 75.5e-3): (0.21, 0.53)}  # PE too soft against the independent FE (issue 12)


def chebyshev_radii(gear, n=24):
    x = 0.5 * (1.0 - np.cos(np.pi * np.arange(n) / (n - 1)))
    return gear.form_radius + (gear.tip_radius - gear.form_radius) * x


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", type=Path, default=None)
    parser.add_argument("--checks", action="store_true")
    parser.add_argument("--convergence", action="store_true")
    args = parser.parse_args()
    warnings.simplefilter("ignore", GearDesignWarning)
    os.environ["GEARDYN_CACHE_DIR"] = tempfile.mkdtemp(prefix="geardyn-bench-fe-")
    curves, tables = [], {}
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
        low, high = INDEPENDENT[(z, bore)]
        agree = [(1 - s_ind) / (1 - s_our) - 1 for s_ind, s_our in ((low, soft.min()),
                                                                      (high, soft.max()))]
        band = max(abs((1 - s_ind + d) / (1 - s_our) - 1)
                   for s_ind, s_our in ((low, soft.min()), (high, soft.max()))
                   for d in (-0.005, 0.005))
        print(f"    implied FE_ours / FE_independent - 1: {agree[0]:+.1%} (low end), "
              f"{agree[1]:+.1%} (high end); at most {band:.1%} with the 1 % rounding", flush=True)
        tables[(z, bore)] = table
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
    if args.checks:
        closed_forms()
        symmetry(tables)
    if args.convergence:
        convergence()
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
    """A sweep over crack depth on the pair model's tables (teeth -2..2, 24 radii).

    Direct FE tables at depths 0.5, ..., 2 mm (the cost of one depth: one model per depth,
    each cached), then ``crack_depth_source`` on that 0.5 mm grid against direct FE at 0.75
    and 1.25 mm: the cracked tooth's own compliance and the TVMS of the 23/84 pair (gear bore
    30 mm).
    """
    from geardyn import GearPair, mesh_stiffness
    from geardyn.stiffness.fe.pair import coupled_mesh_stiffness
    from geardyn.stiffness.fe.source import crack_depth_source, fe_table_radii

    pair = GearPair(pinion, Gear(84, 2e-3, 20e-3, bore_radius=30e-3))
    radii = fe_table_radii(pinion)
    grid = [0.5e-3, 1.0e-3, 1.5e-3, 2.0e-3]
    healthy = influence_table(pinion, radii).diagonal[2]
    times, ratios = [], []
    for depth in grid:
        t0 = time.perf_counter()
        table = influence_table(pinion, radii, faults=(RootCrack("pinion", 0, depth=depth),))
        times.append(time.perf_counter() - t0)
        ratios.append(healthy[12] / table.diagonal[2][12])
    mesh_stiffness(pair, model="fe")  # the gear's table built once
    source = crack_depth_source(grid)
    tooth, tvms, direct_times = 0.0, 0.0, []
    for depth in (0.75e-3, 1.25e-3):
        crack = (RootCrack("pinion", 0, depth=depth),)
        t0 = time.perf_counter()
        direct = influence_table(pinion, radii, faults=crack)
        direct_times.append(time.perf_counter() - t0)
        served = source("pinion", pinion, radii, crack)
        tooth = max(tooth, float(np.max(np.abs(served.compliance[2, :, 2, :].diagonal()
                                                / direct.diagonal[2] - 1))))
        k_direct = mesh_stiffness(pair, faults=crack, model="fe").total
        k_served = coupled_mesh_stiffness(pair, source, faults=crack).total
        tvms = max(tvms, float(np.max(np.abs(k_served / k_direct - 1))))
    t0 = time.perf_counter()
    coupled_mesh_stiffness(pair, source, faults=(RootCrack("pinion", 0, depth=0.6e-3),))
    served_time = time.perf_counter() - t0
    print("crack depth sweep (z=23, bore 10 mm, pair tables, mid flank): k/k_healthy "
          + ", ".join(f"{d * 1e3:.1f} mm {k:.3f}" for d, k in zip(grid, ratios, strict=True))
          + f"; one model per depth: {np.mean(times + direct_times):.1f} s per depth "
          f"(min {min(times + direct_times):.1f}, max {max(times + direct_times):.1f}); "
          f"crack_depth_source over the 0.5 mm grid vs direct FE at 0.75 / 1.25 mm: tooth "
          f"{tooth:.2%}, pair TVMS {tvms:.2%} max; a depth in between {served_time * 1e3:.0f} ms "
          f"(a revolution of the pair)")


def closed_forms() -> None:
    """Lame (ring clamped at the bore, outer pressure) and Timoshenko (cantilever, clamped base)
    through the same gmsh -> scikit-fem path as the gear (tests/stiffness/fe/test_closed_forms)."""
    from geardyn.stiffness.fe.shapes import annulus_mesh, rectangle_mesh
    from geardyn.stiffness.fe.solve import boundary_load, lame_constants, plane_model

    e, nu, a, b, q = 206e9, 0.3, 10e-3, 20e-3, 1e6
    nodes, tri, lines = annulus_mesh(a, b, 1e-3)
    outer = np.unique(lines["outer"])
    for elasticity in ("plane_strain", "plane_stress"):
        model = plane_model(nodes, tri, np.unique(lines["inner"]), e, nu, elasticity)
        u = model.solve(boundary_load(model, nodes, lines["outer"], lambda x: -q * x / np.linalg
                                      .norm(x, axis=2)[..., None])[:, None])[:, 0]
        x, y = nodes[outer, 0], nodes[outer, 1]
        ur = (u[model.node_dofs[outer, 0]] * x + u[model.node_dofs[outer, 1]] * y) / np.hypot(x, y)
        lam, mu = lame_constants(e, nu, elasticity)
        exact = -q / (2 * (lam + mu) + 2 * mu * a * a / (b * b)) * (b - a * a / b)
        print(f"Lame ring clamped at the bore, outer pressure, {elasticity}: "
              f"max |u_r / exact - 1| = {np.max(np.abs(ur / exact - 1)):.1e} (1 mm P2)")
    length, height, g = 20e-3, 2e-3, e / (2 * (1 + nu))
    exact = length**3 / (3 * e * height**3 / 12) + length / (5 / 6 * g * height)
    for size in (0.5e-3, 0.25e-3, 0.125e-3):
        nodes, tri, lines = rectangle_mesh(length, height, size)
        model = plane_model(nodes, tri, np.unique(lines["base"]), e, nu, "plane_stress")

        def traction(x):
            shear = 1.5 / height * (1 - 4 * x[..., 1] ** 2 / height**2)
            return np.stack([np.zeros_like(shear), -shear], axis=-1)

        u = model.solve(boundary_load(model, nodes, lines["tip"], traction)[:, None])[:, 0]
        delta = float((model.probe(np.array([[length, 0.0]]), np.array([[0.0, -1.0]])) @ u)[0])
        print(f"Timoshenko cantilever L/H = 10, {size * 1e3:g} mm: FE / closed form - 1 = "
              f"{delta / exact - 1:+.2%}")


def symmetry(tables) -> None:
    """Maxwell-Betti (cross-tooth blocks) and rotational symmetry of the default tables."""
    for (z, bore), table in tables.items():
        c = table.compliance
        n = c.shape[0]
        betti = max(np.abs(c[j, :, k, :] - c[k, :, j, :].T).max() / np.abs(c[j, :, k, :]).max()
                    for j in range(n) for k in range(n) if j != k)
        diag = table.diagonal
        spread = np.max(np.abs(diag / diag[table.index(0)] - 1))
        print(f"z={z} bore {bore * 1e3:g} mm: Maxwell-Betti {betti:.1e} relative; each tooth of "
              f"the window vs tooth 0: {spread:.2%} max")


def convergence() -> None:
    """Default mesh against every size halved (the pair model's table, tooth 0 and its two
    neighbours' coupling)."""
    from geardyn.stiffness.fe import FEMeshOptions

    for z, bore, _ in CASES:
        gear = Gear(z, 2e-3, 20e-3, bore_radius=bore)
        radii = chebyshev_radii(gear)
        default = influence_table(gear, radii)
        t0 = time.perf_counter()
        finer = influence_table(gear, radii, mesh=FEMeshOptions().scaled(0.5))
        build = time.perf_counter() - t0
        own = np.max(np.abs(default.diagonal[2] / finer.diagonal[2] - 1))
        near = [np.max(np.abs(np.diagonal(default.compliance[j, :, 2, :])
                              / np.diagonal(finer.compliance[j, :, 2, :]) - 1)) for j in (1, 3)]
        print(f"z={z:3d} bore={bore * 1e3:5.1f} mm: default vs finer ({finer.n_dofs} dofs, "
              f"{build:.0f} s): own compliance {own:.3%} max, neighbours {max(near):.3%} max",
              flush=True)


if __name__ == "__main__":
    main()
