"""Time-varying mesh stiffness of a spur pair over pinion rotation, healthy or faulted.

A healthy tooth pair's stiffness depends only on its contact position s on the line of action,
so it is computed once on the positions the uniform angle grid visits
(:func:`geardyn.geometry.contact.mesh_grid`) and gathered for every pair; only the pairs with a
faulted tooth are recomputed, each faulted tooth once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from geardyn._errors import GearDesignError
from geardyn._validate import (
    require_choice,
    require_in_range,
    require_instance,
    require_int,
    require_memory,
)
from geardyn.geometry.contact import (
    MAX_POINTS_PER_MESH,
    MAX_REVOLUTIONS,
    extension_limits,
    gear_contact_radius,
    mesh_grid,
    no_load_gap,
    pinion_contact_radius,
)
from geardyn.geometry.spec import GearPair
from geardyn.stiffness.hertz import hertz_stiffness
from geardyn.stiffness.potential_energy import ELASTICITY, ROOT_MODELS, tooth_compliance

if TYPE_CHECKING:
    from geardyn.geometry.spec import GearPair

__all__ = ["STIFFNESS_MODELS", "MeshStiffness", "mesh_stiffness", "pair_stiffness_at"]

DEFAULT_POINTS_PER_MESH = 200
STIFFNESS_MODELS = ("pe", "fe")  #: potential energy (the seed's), plane finite elements
# working memory per angle point and slot: the grid's indices, the stiffness, positions, teeth
# and gaps of the record plus their temporaries (tracemalloc peak 103 B for the reference pair)
_BYTES_PER_POINT_AND_SLOT = 110


@dataclass(frozen=True)
class MeshStiffness:
    """Mesh stiffness over pinion rotation, per tooth pair and in total.

    Attributes
    ----------
    pair : GearPair
    faults : tuple
        The fault specs applied.
    revolutions : int
        Pinion revolutions covered.
    root : str
        Root model, ``"trochoid"`` or ``"simplified"``.
    angle : ndarray, shape (n,)
        Pinion rotation [rad], uniform from 0, endpoint excluded (the record is periodic).
    total : ndarray, shape (n,)
        k_m, sum of the pair stiffnesses [N/m].
    pair_stiffness : ndarray, shape (n_slots, n)
        K of the j-th pair in contact counted from the one nearest the end of the line of
        action [N/m]; 0 where the slot is empty (or its pair has a missing tooth). In the
        extension zones (``extension_gap > 0``) the stiffness of the pair's nearest end point,
        A or E, for its corner contact.
    pair_position : ndarray, shape (n_slots, n)
        Contact position from T1 [m] (roll-angle relation); NaN where the slot is empty. A pair
        with a missing tooth keeps the position where it would touch.
    pinion_tooth, gear_tooth : ndarray of int, shape (n_slots, n)
        Teeth of the pair in each slot, -1 where empty.
    pairs_in_contact : ndarray of int, shape (n,)
        Number of pairs carrying load (a missing tooth's pair carries none).
    elasticity : str
        ``"plane_strain"`` or ``"plane_stress"``.
    pair_gap : ndarray, shape (n_slots, n)
        No-load gap e of each slot's pair [m] (``geardyn.geometry.contact.no_load_gap``): 0 on
        the path of contact [A, E], e(s) > 0 in the extension zones, NaN where empty. The pair
        carries load only once the mesh compression y exceeds it.
    extension_gap : float
        The largest gap of the extension zones included in the slots [m]; 0: the path of
        contact only (then ``pair_gap`` is 0 wherever a slot is occupied).
    model : str
        Stiffness model that produced the record: ``"pe"`` (potential energy, independent
        pairs) or ``"fe"`` (plane FE influence coefficients, coupled load sharing:
        ``geardyn.stiffness.fe.pair``), or another name for a coupled record built from a
        user's influence tables.

    Notes
    -----
    ``total`` and ``pairs_in_contact`` are the geometric TVMS, on the path of contact only,
    whatever ``extension_gap``: pairs in the extension zones touch only under load.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> gear = geardyn.Gear(teeth=84, module=2e-3, face_width=20e-3, bore_radius=20e-3)
    >>> pair = geardyn.GearPair(pinion, gear)
    >>> ms = geardyn.mesh_stiffness(pair, points_per_mesh=50)
    >>> ms.angle.shape == ms.total.shape, ms.pair_stiffness.shape[1] == ms.angle.size
    (True, True)
    >>> frame = ms.to_pandas()
    >>> list(frame.columns[:2])
    ['total', 'pairs_in_contact']
    """

    pair: GearPair
    faults: tuple
    revolutions: int
    root: str
    angle: np.ndarray
    total: np.ndarray
    pair_stiffness: np.ndarray
    pair_position: np.ndarray
    pinion_tooth: np.ndarray
    gear_tooth: np.ndarray
    pairs_in_contact: np.ndarray
    elasticity: str = "plane_strain"
    pair_gap: np.ndarray | None = None
    extension_gap: float = 0.0
    model: str = "pe"

    def __post_init__(self):
        if self.pair_gap is None:  # a record of the path of contact only
            gap = np.where(np.isfinite(self.pair_position), 0.0, np.nan)
            object.__setattr__(self, "pair_gap", gap)

    @property
    def mean(self) -> float:
        """Mean of ``total`` over the record [N/m]."""
        return float(np.mean(self.total))

    @property
    def mesh_period_angle(self) -> float:
        """2 pi / z_p [rad]."""
        return 2.0 * math.pi / self.pair.pinion.teeth

    def to_xarray(self):
        """An ``xarray.Dataset`` on dims ``(slot, angle)`` with units in the attributes.

        Returns
        -------
        xarray.Dataset
            ``total``, ``pairs_in_contact`` and ``pair_stiffness`` [N/m] over the pinion angle.
        """
        import xarray as xr

        slot = np.arange(self.pair_stiffness.shape[0])
        coords = {"angle": ("angle", self.angle, {"units": "rad", "long_name": "pinion rotation"}),
                  "slot": ("slot", slot)}
        data = {
            "total": ("angle", self.total, {"units": "N/m", "long_name": "mesh stiffness"}),
            "pairs_in_contact": ("angle", self.pairs_in_contact),
            "pair_stiffness": (("slot", "angle"), self.pair_stiffness, {"units": "N/m"}),
            "pair_position": (("slot", "angle"), self.pair_position, {"units": "m"}),
            "pinion_tooth": (("slot", "angle"), self.pinion_tooth),
            "gear_tooth": (("slot", "angle"), self.gear_tooth),
            "pair_gap": (("slot", "angle"), self.pair_gap, {"units": "m"}),
        }
        attrs = {"root": self.root, "elasticity": self.elasticity, "model": self.model,
                 "extension_gap": self.extension_gap,
                 "revolutions": self.revolutions, "faults": repr(self.faults)}
        return xr.Dataset(data, coords=coords, attrs=attrs)

    def to_pandas(self):
        """A ``pandas.DataFrame`` indexed by ``angle`` [rad]: total, pairs, per-slot columns.

        Returns
        -------
        pandas.DataFrame
            Columns ``total``, ``pairs_in_contact`` and ``pair_stiffness_<slot>`` [N/m].
        """
        import pandas as pd

        columns = {"total": self.total, "pairs_in_contact": self.pairs_in_contact}
        for j in range(self.pair_stiffness.shape[0]):
            columns[f"pair_stiffness_{j}"] = self.pair_stiffness[j]
            columns[f"pair_position_{j}"] = self.pair_position[j]
            columns[f"pinion_tooth_{j}"] = self.pinion_tooth[j]
            columns[f"gear_tooth_{j}"] = self.gear_tooth[j]
            columns[f"pair_gap_{j}"] = self.pair_gap[j]
        return pd.DataFrame(columns, index=pd.Index(self.angle, name="angle"))


def _hertz(pair, width):
    p, g = pair.pinion.material, pair.gear.material
    return hertz_stiffness(width, p.youngs_modulus, p.poisson_ratio,
                           g.youngs_modulus, g.poisson_ratio)


def pair_stiffness_at(pair: GearPair, position: ArrayLike, *, root: str = "trochoid",
                      elasticity: str = "plane_strain") -> np.ndarray:
    r"""Stiffness of one healthy tooth pair touching at positions s on the line of action.

    Parameters
    ----------
    pair : GearPair
    position : array_like
        s from T1 [m], within [contact_start_position, contact_end_position].
    root, elasticity : str
        See :func:`geardyn.tooth_compliance`.

    Returns
    -------
    ndarray
        K_pair [N/m], shaped like ``position``.

    Notes
    -----
    .. math:: \frac{1}{K} = \frac{1}{k_h} + \sum_{\text{pinion, gear}}
              \left(\frac{1}{k_b} + \frac{1}{k_s} + \frac{1}{k_a} + \frac{1}{k_f}\right)

    Examples
    --------
    One tooth pair meshing at the pitch point of the seed's pair:

    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> gear = geardyn.Gear(teeth=84, module=2e-3, face_width=20e-3, bore_radius=20e-3)
    >>> pair = geardyn.GearPair(pinion, gear)
    >>> from geardyn.stiffness import pair_stiffness_at
    >>> k = pair_stiffness_at(pair, pair.pitch_point_position)
    >>> f"{float(k):.3e} N/m"
    '2.611e+08 N/m'
    """
    s = np.asarray(position, dtype=float)
    options: dict[str, Any] = {"root": root, "elasticity": elasticity}
    c_p = tooth_compliance(pair.pinion, pinion_contact_radius(pair, s), **options)
    c_g = tooth_compliance(pair.gear, gear_contact_radius(pair, s), **options)
    width = min(pair.pinion.face_width, pair.gear.face_width)
    return 1.0 / (1.0 / _hertz(pair, width) + c_p.total + c_g.total)


def extended_grid(pair, revolutions, points_per_mesh, extension_gap):
    """The mesh grid of a record and its extension steps (before A, after the path).

    Returns ``(grid, (n_before, n_after))``: ``grid.positions[n_before: size - n_after]`` are
    the positions on the path of contact [A, E]; the others lie in the corner-contact zones,
    out to where the no-load gap reaches ``extension_gap`` (none when it is 0). Shared by the
    PE and the coupled (FE) load sharing so that both records have the same slots.
    """
    points = int(points_per_mesh)
    extension = (0, 0)
    if extension_gap > 0.0:
        before, after = extension_limits(pair, extension_gap)
        step = pair.pinion.base_radius * 2.0 * math.pi / pair.pinion.teeth / max(points, 1)
        last_in = float(mesh_grid(pair, 1, max(points, 4)).positions[-1])
        extension = (int(math.floor((pair.contact_start_position - before) / step)),
                     int(math.floor((after - last_in) / step)))
    return mesh_grid(pair, revolutions, points_per_mesh, extension), extension


def mesh_stiffness(pair: GearPair, revolutions: int | None = None,
                   points_per_mesh: int = DEFAULT_POINTS_PER_MESH, faults: Any = (),
                   root: str = "trochoid", elasticity: str = "plane_strain",
                   extension_gap: float = 0.0, model: str = "pe", mesh=None) -> MeshStiffness:
    r"""Time-varying mesh stiffness of a spur pair over whole pinion revolutions.

    Parameters
    ----------
    pair : GearPair
    revolutions : int, optional
        Pinion revolutions, >= 1. Default: the faults' period
        (``geardyn.faults.fault_period_revolutions``): 1, or the hunting period
        (``hunting_period_revolutions(pair)``) as soon as a gear tooth is faulted. A record
        used as periodic (the dynamics) must span that period; an explicit value in which a
        faulted tooth never meshes is refused, naming the fault and the period.
    points_per_mesh : int
        Angle steps per mesh period 2 pi / z_p (default 200).
    faults : RootCrack, SurfacePit, MissingTooth, or a sequence of them
        Faults on any teeth of either gear (checked with ``geardyn.faults.check_faults``); each
        faulted tooth must mesh within ``revolutions`` (gear tooth j needs j // z_p + 1).
    root : {"trochoid", "simplified"}
        Root model (see :func:`geardyn.tooth_compliance`); faults need ``"trochoid"``.
    elasticity : {"plane_strain", "plane_stress"}
        See :func:`geardyn.tooth_compliance`.
    extension_gap : float
        Include in the slots the pairs outside the path of contact whose no-load gap e(s) is
        at most this [m], in [0, 1e-3] (``geardyn.geometry.contact.DEFAULT_GAP_LIMIT`` = 200 um
        is what the dynamics use); 0 (default): the path of contact only.
    model : {"pe", "fe"}
        ``"pe"`` (default): the potential-energy beam on the Sainsot foundation, independent
        pairs (the seed's model, below). ``"fe"``: plane FE influence coefficients of each
        whole gear (built once per design and cached on disk) and the coupled load sharing
        of :mod:`geardyn.stiffness.fe.pair` (neighbouring loaded teeth deflect each other
        through the body); ``root`` must be ``"trochoid"`` (the FE meshes the real tooth).
    mesh : geardyn.stiffness.fe.FEMeshOptions or None
        Mesh of the FE model (``model="fe"`` only); None: its default mesh.

    Returns
    -------
    MeshStiffness

    Notes
    -----
    k_m(theta) = sum over the pairs in contact of K_pair(s_k(theta)), with the roll-angle
    relation s_k = s_start + r_bp (theta - 2 pi k / z_p) and K_pair from
    :func:`pair_stiffness_at` (Hertz once per pair, user guide :doc:`/stiffness`). A faulted tooth
    changes its compliance (sections from ``geardyn.faults``) and, on a pit, the Hertz contact
    width: the narrower of the two flanks' widths is used, the pits' positions across the face
    being unknown to each other. A ``MissingTooth`` makes each of its pairs carry 0.
    Independent pair stiffnesses are summed; the coupling of neighbouring loaded teeth through
    the gear body is not modelled (:doc:`/references`: about 20 % too stiff in double contact).

    **Extension zones** (``extension_gap > 0``): before A the gear's tip corner meets the pinion
    flank, after E the pinion's tip corner the gear flank, once the mesh compression closes
    the gap e(s). Such a pair is given the stiffness of its nearest end point (A or E, with
    its own faults): an approximation -- a corner contact is softer in Hertz terms than the
    involute contact it replaces, and its load point moves beyond the tip (before A along the
    pinion flank below the active profile) -- accepted because these pairs carry load only
    over the small part of the zone where y > e, next to A and E.

    Examples
    --------
    The seed's pair alternates between one and two tooth pairs in contact (contact ratio 1.71):

    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> gear = geardyn.Gear(teeth=84, module=2e-3, face_width=20e-3, bore_radius=20e-3)
    >>> pair = geardyn.GearPair(pinion, gear)
    >>> ms = geardyn.mesh_stiffness(pair, revolutions=1, points_per_mesh=50)
    >>> sorted(set(ms.pairs_in_contact.tolist()))
    [1, 2]
    >>> f"{ms.mean:.3e} N/m"
    '4.058e+08 N/m'

    A missing tooth removes its pair for its whole contact period:

    >>> broken = geardyn.mesh_stiffness(pair, faults=[geardyn.MissingTooth(gear="pinion", tooth=0)],
    ...                                 points_per_mesh=50)
    >>> int(broken.pairs_in_contact.min())
    0
    """
    from geardyn.faults import as_faults

    require_instance("pair", pair, GearPair, "a geardyn.GearPair (a pinion and a gear)")
    points = require_int("points_per_mesh", points_per_mesh, 4, MAX_POINTS_PER_MESH)
    faults = as_faults(faults)
    revolutions = checked_revolutions(pair, faults, revolutions)  # the faults' period by default
    require_choice("root", root, ROOT_MODELS)
    require_choice("elasticity", elasticity, ELASTICITY)
    require_choice("model", model, STIFFNESS_MODELS)
    extension_gap = require_in_range("extension_gap", extension_gap, 0.0, 1e-3)
    n_points = revolutions * pair.pinion.teeth * points
    slots = math.ceil(pair.contact_ratio) + (2 if extension_gap > 0.0 else 1)
    require_memory("mesh_stiffness", float(n_points) * slots * _BYTES_PER_POINT_AND_SLOT,
                   {"revolutions": revolutions, "points_per_mesh": points},
                   f"{n_points:.3g} angle points = revolutions x {pair.pinion.teeth} teeth x "
                   "points_per_mesh")
    grid, extension = extended_grid(pair, revolutions, points_per_mesh, extension_gap)
    if faults:
        from geardyn.faults import check_faults

        check_faults(pair, faults)
        _require_faults_in_record(pair, faults, grid, revolutions)
    if model == "fe":
        if root != "trochoid":
            raise GearDesignError(f"model='fe' meshes the real tooth: root must be 'trochoid'; "
                                  f"got {root!r}")
        from geardyn.stiffness.fe.source import fe_mesh_stiffness

        return fe_mesh_stiffness(pair, revolutions, points_per_mesh, faults=faults,
                                 elasticity=elasticity, extension_gap=extension_gap, mesh=mesh)
    if mesh is not None:
        raise GearDesignError("mesh is an option of model='fe'; got model='pe' with a mesh")
    # stiffness on the path of contact; an extension position takes its nearest end's
    first = extension[0]
    s_all = grid.positions
    s = s_all[first: s_all.size - extension[1]]
    r_pinion, r_gear = pinion_contact_radius(pair, s), gear_contact_radius(pair, s)
    options: dict[str, Any] = {"root": root, "elasticity": elasticity}
    healthy = {"pinion": tooth_compliance(pair.pinion, r_pinion, **options).total,
               "gear": tooth_compliance(pair.gear, r_gear, **options).total}
    width = min(pair.pinion.face_width, pair.gear.face_width)
    k_position = 1.0 / (1.0 / _hertz(pair, width) + healthy["pinion"] + healthy["gear"])

    occupied = grid.position_index >= 0
    j_all = np.where(occupied, grid.position_index, 0)
    j = np.clip(j_all - first, 0, s.size - 1)
    on_path = occupied & (j_all - first == j)
    stiffness = np.where(occupied, k_position[j], 0.0)
    k = grid.pair_index
    z_p, z_g = pair.pinion.teeth, pair.gear.teeth
    pinion_tooth = np.where(occupied, k % z_p, -1)
    gear_tooth = np.where(occupied, k % z_g, -1)

    if faults:
        stiffness = _apply_faults(pair, faults, occupied, j, {"pinion": pinion_tooth,
                                  "gear": gear_tooth}, stiffness, healthy, (r_pinion, r_gear),
                                  width, root, elasticity)

    index = np.arange(s_all.size)
    gap_at = np.where((index >= first) & (index < first + s.size), 0.0, no_load_gap(pair, s_all))
    on_path_k = np.where(on_path, stiffness, 0.0)
    return MeshStiffness(
        pair=pair, faults=faults, revolutions=int(revolutions), root=root,
        angle=grid.angle, total=on_path_k.sum(axis=0), pair_stiffness=stiffness,
        pair_position=np.where(occupied, s_all[j_all], np.nan), pinion_tooth=pinion_tooth,
        gear_tooth=gear_tooth, pairs_in_contact=(on_path_k > 0).sum(axis=0),
        elasticity=elasticity, pair_gap=np.where(occupied, gap_at[j_all], np.nan),
        extension_gap=float(extension_gap),
    )


def _require_faults_in_record(pair, faults, grid, revolutions):
    """A record labelled with a fault must contain it: refuse a faulted tooth that never meshes.

    Gear tooth j enters the mesh first as pair k = j, at pinion angle 2 pi j / z_p, so a record
    of R revolutions shows it only when R > j / z_p; otherwise its label would disagree with
    its stiffness.
    """
    from geardyn.faults import fault_period_revolutions

    k = grid.pair_index[grid.position_index >= 0]  # the pairs in the record's slots
    teeth = {"pinion": k % pair.pinion.teeth, "gear": k % pair.gear.teeth}
    for i, fault in enumerate(faults):
        if not np.any(teeth[fault.gear] == fault.tooth):
            raise GearDesignError(
                f"revolutions must be >= {fault.tooth // pair.pinion.teeth + 1} for faults[{i}] "
                f"({type(fault).__name__} on {fault.gear} tooth {fault.tooth}) to mesh in the "
                f"record ({fault_period_revolutions(pair, faults)}, the hunting period, for a "
                f"periodic one); got revolutions={revolutions}, where it never meshes")


def checked_revolutions(pair, faults, revolutions: int | None) -> int:
    """Pinion revolutions of a record: the faults' period (``fault_period_revolutions``: 1, or
    the hunting period as soon as a gear tooth is faulted) when None, else ``revolutions``."""
    from geardyn.faults import fault_period_revolutions

    if revolutions is None:
        return fault_period_revolutions(pair, tuple(faults))
    return require_int("revolutions", revolutions, 1, MAX_REVOLUTIONS)


def _apply_faults(pair, faults, occupied, j, teeth, stiffness, healthy, radii, width, root,
                  elasticity):
    """Recompute the pairs that have a faulted tooth (each faulted tooth integrated once)."""
    from geardyn import faults as fault_models

    if root != "trochoid":
        raise GearDesignError(f"faults are modelled on the real tooth: root must be 'trochoid' "
                              f"when faults are given; got {root!r}")
    gears = {"pinion": pair.pinion, "gear": pair.gear}
    radius = {"pinion": radii[0], "gear": radii[1]}
    # compliance of each side's tooth in every slot, starting from the healthy one
    compliance = {side: np.where(occupied, healthy[side][j], 0.0) for side in gears}
    contact = np.full(stiffness.shape, float(width))
    affected = np.zeros(stiffness.shape, dtype=bool)
    missing = np.zeros(stiffness.shape, dtype=bool)
    for (side, tooth), group in fault_models.faults_by_tooth(faults).items():
        hit = occupied & (teeth[side] == tooth)
        if any(isinstance(f, fault_models.MissingTooth) for f in group):
            missing |= hit
            continue
        gear = gears[side]
        tooth_c = tooth_compliance(gear, radius[side], root=root, elasticity=elasticity,
                                   faults=group).total
        tooth_w = np.asarray(fault_models.contact_width(gear, group, radius[side]), float)
        compliance[side][hit] = tooth_c[j[hit]]
        # the narrower flank's contact width: pits' positions across the face are not related
        contact[hit] = np.minimum(contact[hit], tooth_w[j[hit]])
        affected |= hit
    stiffness = stiffness.copy()
    stiffness[affected] = 1.0 / (1.0 / _hertz(pair, contact[affected])
                                 + compliance["pinion"][affected] + compliance["gear"][affected])
    stiffness[missing] = 0.0
    return stiffness
