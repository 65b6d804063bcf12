"""Quadratic meshes of simple shapes for the closed-form checks of the FE solver.

An annulus (Lame's thick-walled cylinder) and a rectangle (Timoshenko's cantilever), meshed by
gmsh exactly like the gear (same element order and extraction), so that the checks exercise the
same path from gmsh to the solver.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["annulus_mesh", "rectangle_mesh"]


def _mesh(build, size):
    from geardyn.stiffness.fe._gmsh import gmsh_session

    with gmsh_session() as gmsh:
        gmsh.model.add("shape")
        groups = build(gmsh.model.geo)
        gmsh.model.geo.synchronize()
        gmsh.option.setNumber("Mesh.MeshSizeMax", size)
        gmsh.option.setNumber("Mesh.MeshSizeMin", size)
        gmsh.model.mesh.generate(2)
        gmsh.model.mesh.setOrder(2)
        tags, coords, _ = gmsh.model.mesh.getNodes()
        index = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
        index[tags.astype(np.int64)] = np.arange(tags.size)
        nodes = coords.reshape(-1, 3)[:, :2].copy()
        types, _, conn = gmsh.model.mesh.getElements(2)
        tri = np.concatenate([c for t, c in zip(types, conn, strict=True) if t == 9])
        triangles = index[tri.astype(np.int64)].reshape(-1, 6)
        lines = {}
        for name, curves in groups.items():
            parts = []
            for c in curves:
                ty, _, cc = gmsh.model.mesh.getElements(1, c)
                parts.append(np.concatenate([x for t, x in zip(ty, cc, strict=True) if t == 8]))
            lines[name] = index[np.concatenate(parts).astype(np.int64)].reshape(-1, 3)
        return nodes, triangles, lines


def annulus_mesh(inner: float, outer: float, size: float):
    """(nodes, triangles, {"inner": lines, "outer": lines}) of a full annulus [m]."""

    def build(geo):
        centre = geo.addPoint(0, 0, 0)
        loops = {}
        for name, r in (("inner", inner), ("outer", outer)):
            pts = [geo.addPoint(r * math.cos(a), r * math.sin(a), 0)
                   for a in np.linspace(0, 2 * math.pi, 5)[:-1]]
            loops[name] = [geo.addCircleArc(pts[k], centre, pts[(k + 1) % 4]) for k in range(4)]
        geo.addPlaneSurface([geo.addCurveLoop(loops["outer"]), geo.addCurveLoop(loops["inner"])])
        return loops

    return _mesh(build, size)


def rectangle_mesh(length: float, height: float, size: float):
    """(nodes, triangles, {"base", "tip", "top", "bottom"}) of [0, L] x [-H/2, H/2] [m]."""

    def build(geo):
        p = [geo.addPoint(x, y, 0) for x, y in
             ((0, -height / 2), (length, -height / 2), (length, height / 2), (0, height / 2))]
        c = [geo.addLine(p[k], p[(k + 1) % 4]) for k in range(4)]
        geo.addPlaneSurface([geo.addCurveLoop(c)])
        return {"bottom": [c[0]], "tip": [c[1]], "top": [c[2]], "base": [c[3]]}

    return _mesh(build, size)
