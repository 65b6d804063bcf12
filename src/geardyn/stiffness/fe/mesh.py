r"""The whole gear as a gmsh model and its quadratic triangle mesh.

Frame (the gear's own, at rest): origin at the gear centre; tooth offset ``t`` of the table has
its centre line at the polar angle pi/2 + sigma 2 pi t / z, with sigma = +1 for the driving gear
and -1 for the driven one, so that offset +1 is always the next tooth to enter the mesh
(``docs/fe.md``). Each tooth is drawn in its tooth coordinates (``x`` from the centre line, on
the loaded flank's side, ``y`` along it, :mod:`geardyn.geometry`) and rotated into place: the
loaded flank (x > 0) lies on the clockwise side of its centre line.

The outline is geardyn's own exact flank on every tooth: the trochoid fillet from the root
circle to the form point and the involute to the tip (each a gmsh spline through points of
``Gear.fillet_point`` / ``Gear.involute_point``), the tip circle arc, the mirrored flank, and the
root circle arc to the next tooth; a missing tooth is replaced by the root circle arc. The bore
is a circle, clamped. A root crack is a straight line embedded in the surface from its mouth on
the fillet (which splits the fillet there) to its tip; :func:`open_seam` then duplicates its
nodes so that its faces are free.

gmsh is imported here only (the library is loaded when a model is first built).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["CrackLine", "GearMesh", "build_mesh", "open_seam", "tooth_rotation"]

_FLANK_POINTS = 48  # spline points per fillet and per involute (geometry error < 0.1 um)
_FAR_POINTS = 12    # on teeth far from the loaded ones
ALGORITHM = 5


@dataclass(frozen=True)
class CrackLine:
    """A straight crack in tooth coordinates of its tooth: mouth on the fillet, tip inside.

    ``offset`` is the tooth offset of the cracked tooth in the table's numbering;
    ``start_fraction`` the fillet arc-length fraction of the mouth.
    """

    offset: int
    start_fraction: float
    mouth: tuple[float, float]
    tip: tuple[float, float]


@dataclass
class GearMesh:
    """Quadratic triangle mesh of one gear (compact node numbering, 0-based).

    Attributes
    ----------
    nodes : ndarray, shape (n_nodes, 2)
        Node coordinates in the gear frame [m].
    triangles : ndarray, shape (n_tri, 6)
        Vertices 0-2 (counter-clockwise), then the mid-edge nodes of edges 01, 12, 20.
    bore_nodes : ndarray
        Nodes on the bore circle (clamped).
    flank_lines : dict[int, ndarray]
        Tooth offset -> (n_lines, 3) quadratic boundary edges (end, end, middle) of the loaded
        flank (fillet and involute) of that tooth.
    crack_lines : ndarray, shape (n_lines, 3)
        Quadratic edges on the crack, from the mouth to the tip (empty without a crack).
    crack_tip : int
        Node at the crack tip (-1 without a crack).
    crack_pairs : ndarray, shape (n, 2)
        After :func:`open_seam`: (node, its duplicate) on the crack faces.
    """

    nodes: np.ndarray
    triangles: np.ndarray
    bore_nodes: np.ndarray
    flank_lines: dict = field(default_factory=dict)
    crack_lines: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), int))
    crack_tip: int = -1
    crack_pairs: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), int))


def tooth_rotation(teeth: int, offset: int, driving: bool = True) -> float:
    """Rotation [rad] from tooth 0's frame to tooth ``offset``'s (counter-clockwise positive)."""
    sigma = 1.0 if driving else -1.0
    return sigma * 2.0 * math.pi * offset / teeth


def _rotate(x, y, angle):
    c, s = math.cos(angle), math.sin(angle)
    return c * x - s * y, s * x + c * y


class _Builder:
    """Adds points and curves to the gmsh geo kernel (one model at a time)."""

    def __init__(self, gmsh):
        self.geo = gmsh.model.geo
        self.centre = self.geo.addPoint(0.0, 0.0, 0.0)

    def point(self, xy):
        return self.geo.addPoint(float(xy[0]), float(xy[1]), 0.0)

    def spline(self, xs, ys, first=None, last=None):
        """Spline through the points; ``first``/``last`` reuse existing end point tags."""
        tags = [self.point((x, y)) for x, y in zip(xs[1:-1], ys[1:-1], strict=True)]
        start = first if first is not None else self.point((xs[0], ys[0]))
        end = last if last is not None else self.point((xs[-1], ys[-1]))
        return self.geo.addSpline([start, *tags, end]), start, end

    def arc(self, start, end):
        return self.geo.addCircleArc(start, self.centre, end)


def _flank_points(gear, n_points, split=None, pit=None):
    """Tooth coordinates of the loaded flank: list of (x, y) arrays, root circle to tip.

    Pieces: fillet [0, split] and [split, 1] of the arc length (one piece without a split),
    then the involute form point -> tip (uniform in the roll angle). A pit (``(r_low, r_high,
    depth)``) recesses the involute between its radii by ``depth`` along x: involute, step in,
    recessed involute, step out, involute.
    """
    pieces = []
    bounds = [0.0, 1.0] if split is None else [0.0, split, 1.0]
    for lo, hi in zip(bounds[:-1], bounds[1:], strict=True):
        count = max(6, int(round(n_points * (hi - lo))) + 2)
        x, y = gear.fillet_point(np.linspace(lo, hi, count))
        pieces.append((np.asarray(x), np.asarray(y)))
    r_b, r_form, r_a = gear.base_radius, gear.form_radius, gear.tip_radius

    def involute(r0, r1, count):
        roll = np.linspace(math.sqrt(max(r0**2 - r_b**2, 0.0)), math.sqrt(r1**2 - r_b**2),
                           max(count, 4))
        x, y = gear.involute_point(np.clip(np.sqrt(r_b**2 + roll**2), r_form, r_a))
        return np.asarray(x), np.asarray(y)

    if pit is None:
        pieces.append(involute(r_form, r_a, n_points))
        return pieces
    r_low, r_high, depth = pit
    share = lambda r0, r1: int(n_points * (r1 - r0) / (r_a - r_form)) + 4  # noqa: E731
    below, inside = involute(r_form, r_low, share(r_form, r_low)), involute(
        r_low, r_high, share(r_low, r_high))
    above = involute(r_high, r_a, share(r_high, r_a))
    pieces.append(below)
    pieces.append((np.array([below[0][-1], below[0][-1] - depth]), np.full(2, below[1][-1])))
    pieces.append((inside[0] - depth, inside[1]))
    pieces.append((np.array([above[0][0] - depth, above[0][0]]), np.full(2, above[1][0])))
    pieces.append(above)
    return pieces


def build_mesh(gear, *, window, options, driving=True, missing=(), crack=None,
               pit=None) -> GearMesh:
    """Mesh the whole gear with quadratic triangles.

    Parameters
    ----------
    gear : Gear
    window : sequence of int
        Tooth offsets of the loaded teeth (refined; their loaded flanks are returned).
    options : FEMeshOptions
    driving : bool
        Orientation of the offsets (module docstring).
    missing : sequence of int
        Tooth offsets removed from the model.
    crack : CrackLine or None
    pit : (int, float, float, float) or None
        (tooth offset, r_low, r_high, depth) of a pit recessing that tooth's loaded flank [m].

    Returns
    -------
    GearMesh
    """
    from geardyn.stiffness.fe._gmsh import gmsh_session

    m, z = gear.module, gear.teeth
    window = sorted(set(int(t) for t in window))
    missing = set(int(t) for t in missing)
    offset_of = {}
    for g in range(z):  # geometric index g (CCW) -> table offset in (-z/2, z/2]
        t = g if driving else (-g) % z
        offset_of[g] = t - z if t > z // 2 else t
    r_f, theta_f = gear.root_radius, gear.root_half_angle

    with gmsh_session() as gmsh:
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add("gear")
        b = _Builder(gmsh)
        loop: list = []
        near_curves: list = []
        far_curves: list = []
        flank_curves: dict = {}
        axis_points: list = []
        crack_curve = tip_point = None
        first_root = prev_left = None
        touching = (2 * math.pi / z - 2 * theta_f) * r_f < 1e-9  # full-round rack tip
        for g in range(z):
            t = offset_of[g]
            angle = math.pi / 2 + 2 * math.pi * g / z - math.pi / 2  # rotation from +Y frame
            near = t in window or any(abs(t - w) <= 1 for w in window)
            rot = lambda x, y, a=angle: _rotate(np.asarray(x), np.asarray(y), a)  # noqa: E731
            if touching and prev_left is not None:  # the fillets meet on the root circle
                right_root = prev_left
            else:
                right_root = b.point(rot(r_f * math.sin(theta_f), r_f * math.cos(theta_f)))
            if touching and g == z - 1:
                left_root = first_root
            else:
                left_root = b.point(rot(-r_f * math.sin(theta_f), r_f * math.cos(theta_f)))
            if first_root is None:
                first_root = right_root
            elif not touching:
                c = b.arc(prev_left, right_root)
                loop.append(c)
                (near_curves if near else far_curves).append(c)
            if t in missing:
                c = b.arc(right_root, left_root)
                loop.append(c)
                far_curves.append(c)
                prev_left = left_root
                continue
            n_pts = _FLANK_POINTS if near else _FAR_POINTS
            split = crack.start_fraction if crack is not None and crack.offset == t else None
            pieces = _flank_points(gear, n_pts, split,
                                   pit[1:] if pit is not None and pit[0] == t else None)
            curves, start = [], right_root
            for k, (x, y) in enumerate(pieces):
                xs, ys = rot(x, y)
                c, _, end = b.spline(xs, ys, first=start)
                if split is not None and k == 0:
                    mouth = end
                curves.append(c)
                start = end
            right_tip = start
            flank_curves[t] = list(curves)
            left = _flank_points(gear, n_pts)  # the unloaded flank: the gear's own, mirrored
            lx = np.concatenate([-p[0][::-1] for p in reversed(left)])
            ly = np.concatenate([p[1][::-1] for p in reversed(left)])
            keep = np.r_[True, np.hypot(np.diff(lx), np.diff(ly)) > 1e-12]
            xs, ys = rot(lx[keep], ly[keep])
            left_tip = b.point((xs[0], ys[0]))
            tip_arc = b.arc(right_tip, left_tip)
            left_curve, _, _ = b.spline(xs, ys, first=left_tip, last=left_root)
            if t in window:  # the loaded tooth's centre line, where the read-out points lie
                ys = np.arange(r_f - m, gear.tip_radius, 0.25 * m)
                axis_points.extend(b.point(p) for p in zip(*rot(np.zeros_like(ys), ys),
                                                          strict=True))
            tooth_curves = [*curves, tip_arc, left_curve]
            loop.extend(tooth_curves)
            (near_curves if t in window else far_curves).extend(tooth_curves)
            if split is not None:
                tip_point = b.point(rot(*crack.tip))
                crack_curve = b.geo.addLine(mouth, tip_point)
            prev_left = left_root
        if not touching:
            c = b.arc(prev_left, first_root)
            loop.append(c)
            far_curves.append(c)
        r_i = gear.rim_radius
        bore_pts = [b.point((r_i * math.cos(a), r_i * math.sin(a)))
                    for a in np.linspace(0.0, 2 * math.pi, 5)[:-1]]
        bore = [b.arc(bore_pts[k], bore_pts[(k + 1) % 4]) for k in range(4)]
        outer = b.geo.addCurveLoop(loop)
        inner = b.geo.addCurveLoop(bore)
        surface = b.geo.addPlaneSurface([outer, inner])
        b.geo.synchronize()
        if crack_curve is not None:
            gmsh.model.mesh.embed(1, [crack_curve], 2, surface)
        _size_fields(gmsh, options, m, near_curves, far_curves, crack_curve, tip_point, r_i, r_f,
                     axis_points)
        gmsh.option.setNumber("Mesh.Algorithm", ALGORITHM)
        gmsh.option.setNumber("Mesh.ElementOrder", 1)
        gmsh.model.mesh.generate(2)
        gmsh.model.mesh.setOrder(2)
        return _extract(gmsh, bore, flank_curves, window, crack_curve, tip_point)


def _size_fields(gmsh, options, m, near, far, crack_curve, tip_point, bore_radius, rim_outer,
                 axis_points):
    f = gmsh.model.mesh.field
    # the far body's size, but at least 24 elements round the bore and 3 across a thin rim
    body = min(options.body_size * m, 2 * math.pi * bore_radius / 24,
               (rim_outer - bore_radius) / 3)
    fields = []

    def threshold(curves, size_min, size_max, distance, points=(), sampling=100, stop=False):
        d = f.add("Distance")
        if curves:
            f.setNumbers(d, "CurvesList", curves)
        if points:
            f.setNumbers(d, "PointsList", list(points))
        f.setNumber(d, "Sampling", sampling)
        th = f.add("Threshold")
        f.setNumber(th, "InField", d)
        f.setNumber(th, "SizeMin", size_min)
        f.setNumber(th, "SizeMax", size_max)
        f.setNumber(th, "DistMin", 0.0)
        f.setNumber(th, "DistMax", distance)
        f.setNumber(th, "StopAtDistMax", int(stop))  # no constraint beyond DistMax
        fields.append(th)

    threshold(near, options.flank_size * m, body, options.growth_distance * m)
    threshold(far, options.tooth_size * m, body, options.growth_distance * m, sampling=16)
    if axis_points:
        threshold([], options.interior_size * m, body, options.growth_distance * m,
                  points=axis_points)
    if crack_curve is not None:
        threshold([crack_curve], options.flank_size * m, body, options.growth_distance * m)
        tip = options.crack_tip_size * m
        threshold([], tip, options.flank_size * m, 40 * tip, points=[tip_point], stop=True)
    lowest = f.add("Min")
    f.setNumbers(lowest, "FieldsList", fields)
    f.setAsBackgroundMesh(lowest)
    gmsh.option.setNumber("Mesh.MeshSizeMax", body)
    for name in ("Mesh.MeshSizeExtendFromBoundary", "Mesh.MeshSizeFromPoints",
                 "Mesh.MeshSizeFromCurvature"):
        gmsh.option.setNumber(name, 0)


def _extract(gmsh, bore, flank_curves, window, crack_curve, tip_point) -> GearMesh:
    tags, coords, _ = gmsh.model.mesh.getNodes()
    index = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(tags.size)
    nodes = coords.reshape(-1, 3)[:, :2].copy()
    types, _, conn = gmsh.model.mesh.getElements(2)
    tri = [c for ty, c in zip(types, conn, strict=True) if ty == 9]
    triangles = index[np.concatenate(tri).astype(np.int64)].reshape(-1, 6)

    def lines(curve):
        ty, _, c = gmsh.model.mesh.getElements(1, curve)
        return index[np.concatenate([cc for tt, cc in zip(ty, c, strict=True) if tt == 8])
                     .astype(np.int64)].reshape(-1, 3)

    bore_nodes = np.unique(np.concatenate([lines(c).ravel() for c in bore]))
    flank = {t: np.vstack([lines(c) for c in flank_curves[t]]) for t in window
             if t in flank_curves}
    mesh = GearMesh(nodes, triangles, bore_nodes, flank)
    if crack_curve is not None:
        mesh.crack_lines = lines(crack_curve)
        tip_tags, _, _ = gmsh.model.mesh.getNodes(0, tip_point)
        mesh.crack_tip = int(index[int(tip_tags[0])])
    return mesh


def open_seam(mesh: GearMesh, mouth, tip) -> GearMesh:
    """Duplicate the crack's nodes (all but the tip) on one side: a traction-free seam.

    Every triangle with a node on the crack lies, around that node, on one side of the straight
    crack line (the crack's edges are mesh edges); those on the left of mouth -> tip get the
    duplicates. Returns the mesh with ``crack_pairs`` set (original, duplicate).
    """
    crack_nodes = np.unique(mesh.crack_lines.ravel())
    crack_nodes = crack_nodes[crack_nodes != mesh.crack_tip]
    mouth, tip = np.asarray(mouth, float), np.asarray(tip, float)
    direction = tip - mouth
    centroid = mesh.nodes[mesh.triangles[:, :3]].mean(axis=1)
    rel = centroid - mouth
    left = direction[0] * rel[:, 1] - direction[1] * rel[:, 0] > 0
    new_id = np.full(mesh.nodes.shape[0], -1, dtype=np.int64)
    new_id[crack_nodes] = mesh.nodes.shape[0] + np.arange(crack_nodes.size)
    triangles = mesh.triangles.copy()
    touched = left[:, None] & (new_id[triangles] >= 0)
    triangles[touched] = new_id[triangles[touched]]
    nodes = np.vstack([mesh.nodes, mesh.nodes[crack_nodes]])
    mesh.nodes, mesh.triangles = nodes, triangles
    mesh.crack_pairs = np.column_stack([crack_nodes, new_id[crack_nodes]])
    return mesh
