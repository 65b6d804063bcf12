r"""Plane linear elasticity on a quadratic triangle mesh: stiffness, loads, read-outs.

P2 isoparametric triangles (scikit-fem ``MeshTri2`` + ``ElementVector(ElementTriP2)``) per unit
thickness. Plane strain uses the Lame constants of E, nu; plane stress the same with
E -> E (1 + 2 nu) / (1 + nu)^2 and nu -> nu / (1 + nu), i.e. lambda* = 2 lambda mu / (lambda
+ 2 mu) (the inverse of the plane stress -> plane strain map E -> E/(1 - nu^2),
nu -> nu/(1 - nu)). Clamped nodes are removed; the free block is factorised once (SuperLU)
and every load is a back substitution.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.sparse import csc_matrix, csr_matrix
from scipy.sparse.linalg import splu

from geardyn._validate import require_choice

__all__ = ["ELASTICITY", "PlaneModel", "lame_constants", "patch_load", "plane_model"]

ELASTICITY = ("plane_strain", "plane_stress")
_SOLVE_BLOCK = 4  # right-hand sides per SuperLU back substitution (PlaneModel.solve)


def lame_constants(youngs_modulus: float, poisson_ratio: float,
                   elasticity: str) -> tuple[float, float]:
    r"""(lambda, mu) [Pa] of the in-plane problem.

    .. math:: \mu = \frac{E}{2(1+\nu)},\quad
              \lambda = \frac{E\nu}{(1+\nu)(1-2\nu)}\ \text{(plane strain)},\quad
              \lambda^* = \frac{E\nu}{1-\nu^2}\ \text{(plane stress)}
    """
    require_choice("elasticity", elasticity, ELASTICITY)
    e, nu = youngs_modulus, poisson_ratio
    mu = e / (2.0 * (1.0 + nu))
    if elasticity == "plane_strain":
        lam = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    else:
        lam = e * nu / (1.0 - nu**2)
    return lam, mu


@dataclass
class PlaneModel:
    """An assembled, factorised plane model (unit thickness) and its DOF numbering.

    ``node_dofs[i]`` = (x dof, y dof) of mesh node i; ``free`` the unclamped DOFs.
    """

    basis: object
    node_dofs: np.ndarray
    free: np.ndarray
    n_dofs: int
    lu: Any  # scipy's SuperLU factorisation
    linear: object

    def solve(self, loads: np.ndarray) -> np.ndarray:
        """Displacements (n_dofs, n_loads) [m per unit thickness] for loads (n_dofs, n_loads)."""
        u = np.zeros((self.n_dofs, loads.shape[1]))
        # A few right-hand sides at a time, column-major: SuperLU's block solve on all of them
        # at once is 3-15 times slower on a loaded machine (threaded BLAS on small blocks;
        # measured for the 38,518-unknown z = 84 model, 120 loads: 12-23 s at once, ~1 s in
        # blocks of 4; the results agree to 2e-15).
        rhs = loads[self.free]
        for start in range(0, rhs.shape[1], _SOLVE_BLOCK):
            block = np.asfortranarray(rhs[:, start:start + _SOLVE_BLOCK])
            u[self.free, start:start + _SOLVE_BLOCK] = self.lu.solve(block)
        return u

    def probe(self, points: np.ndarray, directions: np.ndarray) -> csc_matrix:
        """Sparse (n_points, n_dofs) read-out of u(point) . direction."""
        p = _probes(self.basis, self.linear, np.asarray(points, float).T)
        n = points.shape[0]
        dx, dy = directions[:, 0], directions[:, 1]
        return (p[:n].multiply(dx[:, None]) + p[n:].multiply(dy[:, None])).tocsc()


def _skfem_mesh(nodes: np.ndarray, triangles: np.ndarray):
    """MeshTri2 with vertex numbering first and mid-edge nodes in scikit-fem's facet order."""
    from skfem import MeshTri1, MeshTri2

    vertices = np.unique(triangles[:, :3])
    vmap = np.full(nodes.shape[0], -1, dtype=np.int64)
    vmap[vertices] = np.arange(vertices.size)
    t = vmap[triangles[:, :3]].T
    linear = MeshTri1(np.ascontiguousarray(nodes[vertices].T), np.ascontiguousarray(t),
                      sort_t=False)
    facets = linear.t2f  # (3, n_tri): skfem edges 01, 12, 02 = gmsh mid nodes 3, 4, 5
    mid_pos = np.zeros((2, linear.facets.shape[1]))
    mid_node = np.full(linear.facets.shape[1], -1, dtype=np.int64)
    for k in range(3):
        mid_pos[:, facets[k]] = nodes[triangles[:, 3 + k]].T
        mid_node[facets[k]] = triangles[:, 3 + k]
    mesh = MeshTri2(np.ascontiguousarray(np.hstack([nodes[vertices].T, mid_pos])),
                    np.ascontiguousarray(t))
    return mesh, linear, vertices, mid_node


def plane_model(nodes, triangles, clamped, youngs_modulus, poisson_ratio,
                elasticity="plane_strain", fixed=()) -> PlaneModel:
    """Assemble K (unit thickness), clamp ``clamped`` nodes, factorise the free block.

    ``fixed``: extra (node, component) pairs held at zero (symmetry or pin conditions).
    """
    from skfem import Basis, ElementTriP2, ElementVector, asm
    from skfem.models.elasticity import linear_elasticity

    mesh, linear, vertices, mid_node = _skfem_mesh(nodes, triangles)
    basis = Basis(mesh, ElementVector(ElementTriP2()), intorder=4)
    lam, mu = lame_constants(youngs_modulus, poisson_ratio, elasticity)
    stiffness = asm(linear_elasticity(lam, mu), basis)
    node_dofs = np.full((nodes.shape[0], 2), -1, dtype=np.int64)
    node_dofs[vertices] = basis.nodal_dofs.T
    node_dofs[mid_node] = basis.facet_dofs.T
    fixed_pairs = fixed
    fixed = np.zeros(basis.N, dtype=bool)
    fixed[node_dofs[np.asarray(clamped, dtype=np.int64)].ravel()] = True
    for node, comp in fixed_pairs:
        fixed[node_dofs[node, comp]] = True
    free = np.flatnonzero(~fixed)
    block = csc_matrix(stiffness[free][:, free])
    lu = splu(block, permc_spec="MMD_AT_PLUS_A", options={"SymmetricMode": True})
    return PlaneModel(basis, node_dofs, free, basis.N, lu, linear)


def _probes(basis, linear, x: np.ndarray) -> csr_matrix:
    """(2 n, n_dofs) point evaluation of a P2 vector field at points x (2, n): rows x then y.

    scikit-fem's own ``probes`` needs an element finder, which its quadratic mesh lacks: the
    cell is found on the mesh of the vertices, the local coordinates by inverting the
    quadratic mapping of that cell.
    """
    cells = linear.element_finder()(*x)
    local = basis.mapping.invF(x[:, :, np.newaxis], tind=cells)
    n = x.shape[1]
    rows, cols, vals = [], [], []
    for k in range(basis.Nbfun):
        phi = np.array(basis.elem.gbasis(basis.mapping, local, k, tind=cells)[0])[:, :, 0]
        dofs = basis.element_dofs[k, cells]
        for comp in range(2):
            rows.append(comp * n + np.arange(n))
            cols.append(dofs)
            vals.append(phi[comp])
    return csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(2 * n, basis.N))


# 1D quadratic shape functions on [-1, 1]: end 0, end 1, middle
def _shape(xi):
    return np.stack([0.5 * xi * (xi - 1.0), 0.5 * xi * (xi + 1.0), 1.0 - xi**2])


def _dshape(xi):
    return np.stack([xi - 0.5, xi + 0.5, -2.0 * xi])


def boundary_load(model: PlaneModel, nodes, lines, traction, gauss_points=12) -> np.ndarray:
    """Consistent nodal load of a traction on quadratic boundary edges ``lines`` (n, 3).

    ``traction(x)`` maps points (n, q, 2) [m] to the traction (n, q, 2) [N/m^2 per unit
    thickness]; Gauss-Legendre quadrature on each edge. Returns a dense (n_dofs,) vector.
    """
    xi, w = np.polynomial.legendre.leggauss(gauss_points)
    pos = nodes[lines]  # (n, 3, 2)
    n_sh, d_sh = _shape(xi), _dshape(xi)  # (3, q)
    x = np.einsum("iq,eid->eqd", n_sh, pos)
    ds = np.linalg.norm(np.einsum("iq,eid->eqd", d_sh, pos), axis=2) * w[None, :]
    t = traction(x)  # (n, q, 2)
    nodal = np.einsum("iq,eq,eqd->eid", n_sh, ds, t)  # (n, 3, 2)
    load = np.zeros(model.n_dofs)
    dofs = model.node_dofs[lines]  # (n, 3, 2)
    np.add.at(load, dofs.ravel(), nodal.ravel())
    return load


def patch_load(model: PlaneModel, nodes, lines, centre, direction, half_width,
               gauss_points=12) -> np.ndarray:
    r"""Consistent nodal load of a unit force spread over a Hertz-like patch on a boundary.

    Pressure p(s) = p0 sqrt(1 - (s/b)^2) over the boundary edges ``lines`` (quadratic, (n, 3)),
    s = distance from ``centre`` [m], b = ``half_width``; the traction acts along ``direction``
    (unit vector, the line of action) and p0 is set so that the resultant is exactly 1 N
    (per unit thickness). Returns a dense (n_dofs,) vector.
    """
    centre, direction = np.asarray(centre, float), np.asarray(direction, float)
    pos = nodes[lines]
    near = np.linalg.norm(pos - centre[None, None, :], axis=2).min(axis=1)
    edge = np.linalg.norm(pos[:, 1] - pos[:, 0], axis=1)
    lines = lines[near <= half_width + edge]

    def hertz(x):
        s = np.linalg.norm(x - centre, axis=2)
        p = np.sqrt(np.clip(1.0 - (s / half_width) ** 2, 0.0, None))
        return p[..., None] * direction

    load = boundary_load(model, nodes, lines, hertz, gauss_points)
    total = load[model.node_dofs[:, 0]].sum() * direction[0] + load[
        model.node_dofs[:, 1]].sum() * direction[1]
    if not total > 0:
        raise RuntimeError("the load patch meets no boundary edge: mesh too coarse for it")
    return load / total
