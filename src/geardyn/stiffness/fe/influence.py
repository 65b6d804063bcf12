r"""Influence coefficients of one whole gear from a plane FE model (see ``docs/fe.md``).

Load b (tooth k, contact radius R_b): a unit force along the line of action of that contact,
direction e_b = -(cos alpha_1, sin alpha_1) in tooth coordinates (alpha_1 = alpha_R - psi(R)),
spread over a Hertz-like patch of half width ``patch_half_width`` centred on the flank point
P_b = (R sin psi, R cos psi). Read-out a (tooth j, radius R_a): the displacement along e_a at
the point Q_a where that line of action crosses tooth j's centre line,
(0, R cos psi - R sin psi tan alpha_1). As in the published FE comparisons (user guide:
references), this deflection is bending + shear + axial + foundation, insensitive to the
patch; the local contact indentation, which is
concentrated under the patch, is not in it. The Hertz term is added once per pair by the pair
model, so nothing is counted twice.

compliance[j, a, k, b] = e_a . u(Q_a) [m/N], face width W: the plane model's compliance per
unit thickness divided by W.
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from dataclasses import dataclass

import numpy as np

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn._validate import require_choice, require_finite_array, require_int
from geardyn.stiffness.fe import cache as _cache
from geardyn.stiffness.fe.mesh import CrackLine, build_mesh, open_seam, tooth_rotation
from geardyn.stiffness.fe.options import FEMeshOptions
from geardyn.stiffness.fe.slices import combine_slices, plane_slices
from geardyn.stiffness.fe.solve import ELASTICITY, patch_load, plane_model

__all__ = ["InfluenceTable", "influence_table", "load_geometry"]

DEFAULT_TEETH = (-2, -1, 0, 1, 2)
DEFAULT_MESH = FEMeshOptions()


@dataclass(frozen=True, eq=False)
class InfluenceTable:
    """Coupled compliance of the loaded teeth of one gear, from one plane FE model.

    Attributes
    ----------
    radii : ndarray, shape (n_r,)
        Contact radii on the loaded flank [m].
    teeth : ndarray of int, shape (n_t,)
        Tooth offsets from ``center_tooth`` in mesh order (+1 = the next tooth to enter the
        mesh; geometry in ``docs/fe.md``).
    compliance : ndarray, shape (n_t, n_r, n_t, n_r)
        [j, a, k, b]: displacement of tooth j along the line of action of radius radii[a],
        read where that line crosses tooth j's centre line, per unit normal load at radius
        radii[b] on tooth k [m/N]. Rows and columns of a missing tooth are NaN.
    present : ndarray of bool, shape (n_t,)
        False for a missing tooth.
    load_angle : ndarray, shape (n_r,)
        alpha_1 of each radius [rad].
    readout_height : ndarray, shape (n_r,)
        u_f: height of the read-out point Q above the root circle [m].
    crack_opening : ndarray, shape (n_r,)
        Smallest opening of the crack faces under a unit load on the cracked tooth at each
        radius [m/N] (> 0: the crack stays open, the traction-free seam is valid); empty
        without a crack.
    elasticity : str
    center_tooth : int
        Tooth index (mesh order) of offset 0: the first fault's tooth, else 0.
    driving : bool
        True for the driving gear's orientation of the offsets.
    n_dofs : int
        Unknowns of the (largest) plane model.
    build_seconds : float
        Wall time of the FE build [s] (of the original build when loaded from the cache).
    from_cache : bool
    """

    radii: np.ndarray
    teeth: np.ndarray
    compliance: np.ndarray
    present: np.ndarray
    load_angle: np.ndarray
    readout_height: np.ndarray
    crack_opening: np.ndarray
    elasticity: str
    center_tooth: int
    driving: bool
    n_dofs: int
    build_seconds: float
    from_cache: bool = False

    @property
    def diagonal(self) -> np.ndarray:
        """(n_t, n_r) compliance of each tooth under its own load [m/N]."""
        n_t, n_r = self.compliance.shape[:2]
        flat = self.compliance.reshape(n_t * n_r, n_t * n_r)
        return np.diagonal(flat).reshape(n_t, n_r).copy()

    def index(self, offset: int) -> int:
        """Position of a tooth offset in ``teeth``."""
        hits = np.flatnonzero(self.teeth == int(offset))
        if hits.size == 0:
            raise GearDesignError(
                f"tooth offset must be one of {self.teeth.tolist()}; got {offset!r}")
        return int(hits[0])


def load_geometry(gear, radii):
    """(alpha_1, P, Q, e) of contacts at ``radii`` in tooth coordinates.

    P (n, 2): flank point; Q (n, 2): where the line of action crosses the centre line;
    e (n, 2): unit direction of the normal load (towards the tooth and the gear centre).
    """
    radii = np.asarray(radii, float)
    psi = np.asarray(gear.half_angle(radii), float)
    alpha = np.arccos(np.clip(gear.base_radius / radii, -1.0, 1.0)) - psi
    h, y = radii * np.sin(psi), radii * np.cos(psi)
    p = np.column_stack([h, y])
    q = np.column_stack([np.zeros_like(h), y - h * np.tan(alpha)])
    e = -np.column_stack([np.cos(alpha), np.sin(alpha)])
    return alpha, p, q, e


def _rotate(points, angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.column_stack([c * points[:, 0] - s * points[:, 1],
                            s * points[:, 0] + c * points[:, 1]])


def _check_inputs(gear, radii, teeth, elasticity, faults, mesh, driving):
    from geardyn.faults import MissingTooth, RootCrack, SurfacePit
    from geardyn.geometry import Gear

    if not isinstance(gear, Gear):
        raise GearDesignError(f"gear must be a geardyn.Gear; got {type(gear).__name__}")
    radii = require_finite_array("radii", radii).ravel()
    low, high = float(gear.form_radius), float(gear.tip_radius)
    if radii.size == 0 or radii.min() < low * (1 - 1e-9) or radii.max() > high * (1 + 1e-9):
        got = f"[{radii.min():.6g}, {radii.max():.6g}]" if radii.size else "none"
        raise GearDesignError(
            f"radii must be in [{low:.6g}, {high:.6g}] m (form radius to tip radius); got {got}")
    radii = np.clip(radii, low, high)
    teeth = [require_int("teeth", t, -(gear.teeth - 1) // 2, gear.teeth // 2) for t in teeth]
    if not teeth or len(set(teeth)) != len(teeth):
        raise GearDesignError(f"teeth must be distinct tooth offsets; got {teeth!r}")
    require_choice("elasticity", elasticity, ELASTICITY)
    if not isinstance(mesh, FEMeshOptions):
        raise GearDesignError(f"mesh must be a FEMeshOptions; got {type(mesh).__name__}")
    faults = tuple(faults)
    for f in faults:
        if not isinstance(f, (RootCrack, SurfacePit, MissingTooth)):
            raise GearDesignError(
                f"faults must be RootCrack, SurfacePit or MissingTooth specs; got {f!r}")
        if f.tooth >= gear.teeth:
            raise GearDesignError(
                f"fault tooth must be in [0, {gear.teeth - 1}] for this gear; got {f.tooth}")
    return radii, tuple(sorted(teeth)), faults, bool(driving)


def _offset(tooth, center, z):
    t = (tooth - center) % z
    return t - z if t > z // 2 else t


def influence_table(gear, radii, *, teeth=DEFAULT_TEETH, elasticity: str = "plane_strain",
                    faults=(), mesh: FEMeshOptions | None = DEFAULT_MESH, driving: bool = True,
                    cache: bool = True, progress: bool | None = None) -> InfluenceTable:
    """Coupled FE compliance of the teeth ``teeth`` of one whole gear (bore clamped).

    Parameters
    ----------
    gear : Gear
        Geometry, face width, material and bore (``gear.rim_radius``, clamped).
    radii : array_like, shape (n_r,)
        Contact radii on the loaded flank [m], in [form radius, tip radius].
    teeth : sequence of int
        Tooth offsets from the center tooth (the first fault's tooth, else tooth 0).
    elasticity : {"plane_strain", "plane_stress"}
    faults : sequence of RootCrack, SurfacePit, MissingTooth
        Faults of this gear (their ``gear`` field is not read; tooth indices in mesh order).
    mesh : FEMeshOptions or None
        None: the default mesh.
    driving : bool
        Orientation: True for a driving gear (pinion), False for a driven one.
    cache : bool
        Read and write the disk cache (:mod:`geardyn.stiffness.fe.cache`).
    progress : bool or None
        Show a progress bar during a build (None: when stderr is a terminal).

    Returns
    -------
    InfluenceTable
    """
    mesh = DEFAULT_MESH if mesh is None else mesh
    radii, teeth, faults, driving = _check_inputs(gear, radii, teeth, elasticity, faults, mesh,
                                                  driving)
    center = faults[0].tooth if faults else 0
    # the table is relative to its center tooth: the same faults shifted round the gear (or on
    # the other gear of a pair with this geometry) are the same model, one cache entry
    relative = tuple(dataclasses.replace(f, gear="pinion", tooth=(f.tooth - center) % gear.teeth)
                     for f in faults)
    key = _cache.table_key(gear, radii, teeth, elasticity, relative, mesh, driving, 0)
    n_t, n_r = len(teeth), radii.size
    if not cache:
        arrays = _build(gear, radii, teeth, elasticity, relative, mesh, driving, 0, progress)
        return _table(arrays, radii, teeth, elasticity, center, driving, from_cache=False)
    stored = _cache.load_entry(key, lambda a: _valid(a, n_t, n_r))
    if stored is None:
        # one build per design across processes: a dataset's workers wait for the first
        with _cache.build_lock(key):
            stored = _cache.load_entry(key, lambda a: _valid(a, n_t, n_r))
            if stored is None:
                arrays = _build(gear, radii, teeth, elasticity, relative, mesh, driving, 0,
                                progress)
                _cache.store_entry(key, arrays)
                return _table(arrays, radii, teeth, elasticity, center, driving,
                              from_cache=False)
    return _table(stored, radii, teeth, elasticity, center, driving, from_cache=True)


def _valid(arrays, n_t, n_r) -> bool:
    c, present = arrays.get("compliance"), arrays.get("present")
    if c is None or present is None or c.shape != (n_t, n_r, n_t, n_r) or present.shape != (n_t,):
        return False
    live = c[present][:, :, present]
    return bool(np.all(np.isfinite(live)) and np.all(np.diagonal(
        live.reshape(live.shape[0] * n_r, -1)) > 0))


def _table(arrays, radii, teeth, elasticity, center, driving, from_cache):
    fields = {}
    for name in ("compliance", "present", "load_angle", "readout_height", "crack_opening"):
        value = np.array(arrays[name])
        value.flags.writeable = False
        fields[name] = value
    r = np.array(radii)
    t = np.array(teeth, dtype=int)
    r.flags.writeable = t.flags.writeable = False
    return InfluenceTable(r, t, elasticity=elasticity, center_tooth=int(center),
                          driving=bool(driving), n_dofs=int(arrays["n_dofs"]),
                          build_seconds=float(arrays["build_seconds"]), from_cache=from_cache,
                          **fields)


def _progress_bar(enabled):
    import sys

    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    if enabled is None:
        enabled = sys.stderr.isatty()
    return Progress(TextColumn("FE model: {task.description}"), BarColumn(),
                    TimeElapsedColumn(), transient=True, disable=not enabled)


def _build(gear, radii, teeth, elasticity, faults, options, driving, center, progress):
    from geardyn.faults import MissingTooth, crack_slices, pit_radii

    start = time.perf_counter()
    z = gear.teeth
    missing = sorted({_offset(f.tooth, center, z) for f in faults
                      if isinstance(f, MissingTooth)})
    present = np.array([t not in missing for t in teeth])
    alpha, p_local, q_local, e_local = load_geometry(gear, radii)
    n_t, n_r = len(teeth), radii.size
    slices = plane_slices(gear, faults, options.face_slices)
    planes, loadable, openings, n_dofs = [], [], [], 0
    with _progress_bar(progress) as bar:
        task = bar.add_task("meshing", total=4 * len(slices))
        for piece in slices:
            line = pit = None
            if piece.crack is not None:
                spec = piece.crack
                tip = crack_slices(gear, spec)
                mouth = tuple(float(v) for v in gear.fillet_point(spec.start))
                _check_crack_tip(gear, spec, float(tip.tip_x[0]), float(tip.tip_y[0]))
                line = CrackLine(_offset(spec.tooth, center, z), spec.start, mouth,
                                 (float(tip.tip_x[0]), float(tip.tip_y[0])))
            ok = np.broadcast_to(present[:, None], (n_t, n_r)).copy()
            recess = np.zeros((n_t, n_r))
            if piece.pit is not None:
                low, high = pit_radii(gear, piece.pit)
                pit = (_offset(piece.pit.tooth, center, z), low, high, piece.pit.depth)
                if pit[0] in teeth:  # loaded on the recessed flank (slices.py)
                    recess[teeth.index(pit[0])] = np.where((radii >= low) & (radii <= high),
                                                           piece.pit.depth, 0.0)
            fe_mesh = build_mesh(gear, window=[t for t in teeth if t not in missing],
                                 options=options, driving=driving, missing=missing, crack=line,
                                 pit=pit)
            if line is not None:
                beta = tooth_rotation(z, line.offset, driving)
                mouth_g = _rotate(np.array([line.mouth]), beta)[0]
                tip_g = _rotate(np.array([line.tip]), beta)[0]
                fe_mesh = open_seam(fe_mesh, mouth_g, tip_g)
            bar.update(task, advance=1, description="assembling and factorising")
            model = plane_model(fe_mesh.nodes, fe_mesh.triangles, fe_mesh.bore_nodes,
                                gear.material.youngs_modulus, gear.material.poisson_ratio,
                                elasticity)
            n_dofs = max(n_dofs, model.n_dofs)
            bar.update(task, advance=1, description=f"solving {int(ok.sum())} loads")
            points = [(k, b) for k in range(n_t) for b in range(n_r) if ok[k, b]]
            loads = []
            for k, b in points:
                beta = tooth_rotation(z, teeth[k], driving)
                centre = p_local[b:b + 1] - [[recess[k, b], 0.0]]
                loads.append(patch_load(model, fe_mesh.nodes, fe_mesh.flank_lines[teeth[k]],
                                        _rotate(centre, beta)[0],
                                        _rotate(e_local[b:b + 1], beta)[0],
                                        options.patch_half_width * gear.module))
            loads = np.array(loads).T  # (n_dofs, n_loads)
            u = model.solve(loads)
            bar.update(task, advance=1, description="reading out")
            at_q = np.empty((len(points), len(points)))
            for k in range(n_t):
                rows = [i for i, (kk, _) in enumerate(points) if kk == k]
                if rows:
                    beta = tooth_rotation(z, teeth[k], driving)
                    radii_k = [points[i][1] for i in rows]
                    read = model.probe(_rotate(q_local[radii_k], beta),
                                       _rotate(e_local[radii_k], beta))
                    at_q[rows] = read @ u
            at_p = loads.T @ u  # patch-weighted flank displacement (work conjugate of the load)
            tooth_of = np.array([k for k, _ in points])
            own = tooth_of[:, None] == tooth_of[None, :]
            # own tooth: read at Q (no indentation); other teeth: at their contact patch
            plane = np.full((n_t * n_r, n_t * n_r), np.nan)
            flat = np.array([k * n_r + b for k, b in points], dtype=int)
            plane[np.ix_(flat, flat)] = np.where(own, at_q, at_p)
            planes.append(plane)
            loadable.append(ok.ravel())
            if line is not None and line.offset in teeth:
                cols = [i for i, (k, _) in enumerate(points) if teeth[k] == line.offset]
                opening = np.full(n_r, np.nan)
                opening[[points[i][1] for i in cols]] = _crack_opening(
                    model, fe_mesh, u[:, cols], mouth_g, tip_g)
                openings.append(opening)
            bar.update(task, advance=1, description="done")
    tooth_index = np.repeat(np.arange(n_t), n_r)
    same = tooth_index[:, None] == tooth_index[None, :]
    compliance = combine_slices(planes, loadable, [p.fraction for p in slices],
                                float(gear.face_width), same).reshape(n_t, n_r, n_t, n_r)
    compliance[~present] = np.nan
    compliance[:, :, ~present] = np.nan
    opening = (np.nanmin(openings, axis=0) / gear.face_width if openings else np.zeros(0))
    if opening.size and np.any(opening <= 0):
        warnings.warn(
            "the crack closes under part of the loads (negative opening): a traction-free seam "
            "then understates the stiffness", GearDesignWarning, stacklevel=3)
    return {"compliance": compliance, "present": present, "load_angle": alpha,
            "readout_height": q_local[:, 1] - gear.root_radius, "crack_opening": opening,
            "n_dofs": np.array(n_dofs), "build_seconds": np.array(time.perf_counter() - start)}


def _check_crack_tip(gear, crack, x, y):
    """The crack tip must lie in the material: in the tooth, or in the body above the bore."""
    radius = math.hypot(x, y)
    in_body = gear.rim_radius + 0.25 * gear.module < radius < gear.root_radius
    in_tooth = (gear.root_section_y <= y <= gear.tip_point[1]
                and abs(x) < float(gear.half_thickness(y)))
    if not (in_body or in_tooth):
        raise GearDesignError(
            f"crack depth={crack.depth!r} m at angle_deg={crack.angle_deg!r} leaves the gear "
            f"(tip at x={x:.4g} m, y={y:.4g} m in tooth coordinates: through the tooth or into "
            "the bore); shorten the crack or change its angle")


def _crack_opening(model, mesh, u, mouth, tip):
    """Smallest normal opening of the crack faces [m per unit load per unit thickness]."""
    d = (tip - mouth) / np.linalg.norm(tip - mouth)
    normal = np.array([-d[1], d[0]])  # towards the duplicated (left) faces
    orig, dup = mesh.crack_pairs[:, 0], mesh.crack_pairs[:, 1]
    jump_x = u[model.node_dofs[dup, 0]] - u[model.node_dofs[orig, 0]]
    jump_y = u[model.node_dofs[dup, 1]] - u[model.node_dofs[orig, 1]]
    opening = normal[0] * jump_x + normal[1] * jump_y  # (n_pairs, n_loads)
    return opening.min(axis=0)
