"""The FE solver (gmsh P2 mesh -> scikit-fem) against closed forms: Lame, Timoshenko, PE beam."""

import numpy as np
import pytest

from geardyn.stiffness.fe.shapes import annulus_mesh, rectangle_mesh
from geardyn.stiffness.fe.solve import boundary_load, lame_constants, plane_model
from geardyn.stiffness.potential_energy import (
    beam_compliance,
    gauss_grid,
    locate,
    section_integrals,
)

E, NU = 206e9, 0.3


@pytest.fixture(scope="module")
def annulus():
    return annulus_mesh(10e-3, 20e-3, 1e-3)


def _radial(nodes, u, model, ids):
    x, y = nodes[ids, 0], nodes[ids, 1]
    return (u[model.node_dofs[ids, 0]] * x + u[model.node_dofs[ids, 1]] * y) / np.hypot(x, y)


@pytest.mark.parametrize("elasticity", ["plane_strain", "plane_stress"])
def test_lame_cylinder_under_inner_pressure(annulus, elasticity):
    # Lame, inner pressure p, outer surface free (Timoshenko & Goodier, sec. 28):
    # plane strain u_r = (1+nu) a^2 p / (E (b^2-a^2)) [(1-2nu) r + b^2/r],
    # plane stress u_r = a^2 p / (E (b^2-a^2)) [(1-nu) r + (1+nu) b^2/r].
    # Rigid motions held by three pins where the exact field has those components zero.
    a, b, p = 10e-3, 20e-3, 1e6
    nodes, tri, lines = annulus
    inner, outer = np.unique(lines["inner"]), np.unique(lines["outer"])

    def nearest(point):
        return inner[np.argmin(np.linalg.norm(nodes[inner] - point, axis=1))]

    pins = [(nearest((a, 0)), 1), (nearest((-a, 0)), 1), (nearest((0, a)), 0)]
    model = plane_model(nodes, tri, [], E, NU, elasticity, fixed=pins)
    load = boundary_load(model, nodes, lines["inner"],
                         lambda x: p * x / np.linalg.norm(x, axis=2)[..., None])
    u = model.solve(load[:, None])[:, 0]
    for ids, r in ((inner, a), (outer, b)):
        if elasticity == "plane_strain":
            exact = (1 + NU) * a * a * p / (E * (b * b - a * a)) * ((1 - 2 * NU) * r + b * b / r)
        else:
            exact = a * a * p / (E * (b * b - a * a)) * ((1 - NU) * r + (1 + NU) * b * b / r)
        # 1 mm P2 elements: measured 1.0e-4 (strain) / 8e-5 (stress) at the bore
        assert _radial(nodes, u, model, ids) == pytest.approx(exact, rel=3e-4)


@pytest.mark.parametrize("elasticity", ["plane_strain", "plane_stress"])
def test_lame_ring_clamped_at_the_bore_under_outer_pressure(annulus, elasticity):
    # The gear's boundary condition: u = 0 at r = a, pressure q on r = b. u_r = A (r - a^2/r)
    # with sigma_rr(b) = 2 (lambda + mu) A + 2 mu A a^2 / b^2 = -q (u = A r + B / r, B = -A a^2).
    a, b, q = 10e-3, 20e-3, 1e6
    nodes, tri, lines = annulus
    outer = np.unique(lines["outer"])
    model = plane_model(nodes, tri, np.unique(lines["inner"]), E, NU, elasticity)
    load = boundary_load(model, nodes, lines["outer"],
                         lambda x: -q * x / np.linalg.norm(x, axis=2)[..., None])
    u = model.solve(load[:, None])[:, 0]
    lam, mu = lame_constants(E, NU, elasticity)
    amp = -q / (2 * (lam + mu) + 2 * mu * a * a / (b * b))
    assert _radial(nodes, u, model, outer) == pytest.approx(amp * (b - a * a / b), rel=3e-4)


def _cantilever(size, angle):
    """FE tip displacement along the load (unit force, angle to the perpendicular) [m/N]."""
    length, height = 20e-3, 2e-3
    nodes, tri, lines = rectangle_mesh(length, height, size)
    model = plane_model(nodes, tri, np.unique(lines["base"]), E, NU, "plane_stress")
    c, s = np.cos(angle), np.sin(angle)

    def traction(x):  # parabolic shear (Timoshenko's end load) + uniform axial part
        shear = 1.5 / height * (1 - 4 * x[..., 1] ** 2 / height**2)
        return np.stack([-s * np.ones_like(shear) / height, -c * shear], axis=-1)

    u = model.solve(boundary_load(model, nodes, lines["tip"], traction)[:, None])[:, 0]
    read = model.probe(np.array([[length, 0.0]]), np.array([[-s, -c]]))
    return float((read @ u)[0]), length, height


def test_timoshenko_cantilever_on_a_clamped_base():
    # delta = F L^3 / (3 E I) + F L / (k G A), k = 5/6, unit thickness, plane stress.
    # The FE base is clamped over its whole height (no warping), which stiffens it a little:
    # measured -0.21 % / -0.19 % / -0.18 % at 0.5 / 0.25 / 0.125 mm for L/H = 10 (converged).
    delta, length, height = _cantilever(0.25e-3, 0.0)
    g = E / (2 * (1 + NU))
    inertia, area = height**3 / 12, height
    timoshenko = length**3 / (3 * E * inertia) + length / (5 / 6 * g * area)
    assert delta == pytest.approx(timoshenko, rel=5e-3)
    assert delta < timoshenko  # the clamped base is the stiffer end condition


def test_pe_beam_matches_fe_where_the_beam_is_exact():
    # A uniform bar under an oblique end load through its centroid: the potential-energy
    # machinery (bending + shear + axial) is exact beam theory there; FE within 0.5 %.
    angle = 0.35
    delta, length, height = _cantilever(0.25e-3, angle)
    breaks = np.array([0.0, length / 2, length])
    y, jac = gauss_grid(breaks, 8)
    half = np.full_like(y, height / 2)
    ints = section_integrals(y, jac, (2 * half)[None], ((2 * half) ** 3 / 12)[None], 0.0, [1.0])
    seg, xi = locate(breaks, [length])
    b, s, a = beam_compliance(ints.at(seg, xi), np.array([length]), np.array([0.0]),
                              np.array([angle]), E, E / (2 * (1 + NU)))
    assert delta == pytest.approx(float(b[0, 0] + s[0, 0] + a[0, 0]), rel=5e-3)
