"""Faults against a gear pair: validation, grouping per tooth, and the periods they repeat with.

Periodicity
-----------
The k-th tooth pair to enter the mesh is pinion tooth k mod z_p with gear tooth k mod z_g
(``docs/architecture.md``). A pinion-tooth fault therefore returns every z_p meshes (once per
pinion revolution); a gear-tooth fault every z_g meshes (once per gear revolution, z_g / z_p
pinion revolutions). The same two teeth meet again after lcm(z_p, z_g) meshes: the hunting
period, lcm(z_p, z_g) / z_p = z_g / gcd(z_p, z_g) pinion revolutions (84 for the reference pair,
23 x 84 coprime). A TVMS record of R pinion revolutions is periodic with a gear-tooth fault only
when R is a multiple of that number; it contains the gear tooth j's first pass once
R >= (j + contact ratio) / z_p.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn.faults.crack import crack_slices
from geardyn.faults.pitting import pit_face_range, pit_radii, pit_y_range
from geardyn.faults.spec import FAULT_KINDS, MissingTooth, RootCrack, SurfacePit

if TYPE_CHECKING:
    from geardyn.geometry.spec import GearPair

__all__ = [
    "as_faults",
    "check_faults",
    "fault_period_revolutions",
    "faults_by_tooth",
    "hunting_period_revolutions",
]

_FAULT_TYPES: tuple[type[RootCrack | SurfacePit | MissingTooth], ...] = tuple(
    FAULT_KINDS.values())  # the fault registry
_OVERLAP_TOL = 1e-12  # relative to the face width / tip radius: edges that touch do not overlap


def as_faults(faults: Any, name: str = "faults") -> tuple:
    """The faults of a call as a tuple of fault specs: the one door every public call passes.

    ``None`` and ``()`` mean no fault, one fault spec means that fault; any other sequence must
    hold fault specs only. Text, dicts and other objects are refused naming ``name`` (text is
    parsed by :func:`geardyn.faults.parse_fault`, never guessed).

    Parameters
    ----------
    faults : RootCrack, SurfacePit, MissingTooth, sequence of them, or None
        The faults as a caller gave them.
    name : str, optional
        The caller's parameter name, used in the error message.

    Returns
    -------
    tuple
        The fault specs, in the order given (empty: healthy).

    Raises
    ------
    GearDesignError
        If ``faults`` or one of its items is not a fault spec.

    Examples
    --------
    >>> from geardyn.faults import MissingTooth, as_faults
    >>> as_faults(None)
    ()
    >>> as_faults(MissingTooth(gear="pinion", tooth=3))
    (MissingTooth(gear='pinion', tooth=3),)
    >>> as_faults("missing:pinion:3")
    Traceback (most recent call last):
    ...
    geardyn._errors.GearDesignError: faults must be a RootCrack, ... got str 'missing:pinion:3' ...
    """
    if faults is None:
        return ()
    if isinstance(faults, _FAULT_TYPES):
        return (faults,)
    if isinstance(faults, (str, bytes)) or not isinstance(faults, Sequence):
        hint = (" (use geardyn.faults.parse_fault for text such as 'missing:pinion:0')"
                if isinstance(faults, (str, bytes)) else "")
        raise GearDesignError(
            f"{name} must be a RootCrack, SurfacePit, MissingTooth or a list of them; got "
            f"{type(faults).__name__} {faults!r:.60}{hint}")
    faults = tuple(faults)
    for i, fault in enumerate(faults):
        if not isinstance(fault, _FAULT_TYPES):
            hint = " (use geardyn.faults.parse_fault for text)" if isinstance(fault, str) else ""
            raise GearDesignError(
                f"{name}[{i}] must be a RootCrack, SurfacePit or MissingTooth; got "
                f"{type(fault).__name__} {fault!r:.60}{hint}")
    return faults


def hunting_period_revolutions(pair: GearPair) -> int:
    """Pinion revolutions after which the same pinion and gear teeth meet again.

    lcm(z_p, z_g) meshes = z_g / gcd(z_p, z_g) pinion revolutions (84 for 23 x 84).

    Parameters
    ----------
    pair : GearPair
        The meshing pair.

    Returns
    -------
    int
        Pinion revolutions.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> pair = geardyn.GearPair(pinion, geardyn.Gear(teeth=84, module=2e-3, face_width=20e-3,
    ...                                              bore_radius=20e-3))
    >>> from geardyn.faults import hunting_period_revolutions
    >>> hunting_period_revolutions(pair)   # 23 and 84 share no factor
    84
    """
    z_p, z_g = pair.pinion.teeth, pair.gear.teeth
    return z_g // math.gcd(z_p, z_g)


def fault_period_revolutions(pair: GearPair, faults: Sequence) -> int:
    """Smallest whole number of pinion revolutions over which the faulted TVMS is periodic.

    1 when every fault is on the pinion (or there is none); the hunting period
    (:func:`hunting_period_revolutions`) as soon as one fault is on the gear.

    Parameters
    ----------
    pair : GearPair
        The meshing pair.
    faults : sequence of RootCrack, SurfacePit, MissingTooth
        The faults (empty: healthy).

    Returns
    -------
    int
        Pinion revolutions.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> pair = geardyn.GearPair(pinion, geardyn.Gear(teeth=84, module=2e-3, face_width=20e-3,
    ...                                              bore_radius=20e-3))
    >>> from geardyn.faults import fault_period_revolutions
    >>> fault_period_revolutions(pair, [geardyn.MissingTooth(gear="pinion", tooth=0)])
    1
    >>> fault_period_revolutions(pair, [geardyn.MissingTooth(gear="gear", tooth=40)])
    84
    """
    on_gear = any(f.gear == "gear" for f in faults)
    return hunting_period_revolutions(pair) if on_gear else 1


def faults_by_tooth(faults: Sequence) -> dict[tuple[str, int], tuple]:
    """Group fault specs per tooth: ``{("pinion", 0): (RootCrack(...), SurfacePit(...)), ...}``.

    Parameters
    ----------
    faults : sequence of RootCrack, SurfacePit, MissingTooth
        The faults.

    Returns
    -------
    dict
        ``(gear, tooth)`` -> the faults on that tooth, in the order given.

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.faults import faults_by_tooth
    >>> groups = faults_by_tooth([geardyn.MissingTooth(gear="gear", tooth=40),
    ...                           geardyn.MissingTooth(gear="pinion", tooth=3)])
    >>> sorted(groups)
    [('gear', 40), ('pinion', 3)]
    """
    groups: dict[tuple[str, int], list] = defaultdict(list)
    for f in faults:
        groups[(f.gear, f.tooth)].append(f)
    return {key: tuple(value) for key, value in groups.items()}


def _label(i: int, fault) -> str:
    return f"faults[{i}] ({type(fault).__name__} on {fault.gear} tooth {fault.tooth})"


def _check_crack(label: str, gear, crack: RootCrack) -> None:
    width = float(gear.face_width)
    if crack.face_length is not None and crack.face_length > width:
        raise GearDesignError(
            f"{label}: face_length must be in (0, {width:g}] (the face width); "
            f"got {crack.face_length!r}"
        )
    cs = crack_slices(gear, crack)
    h_tip = float(gear.tip_point[0])  # half-thickness at the tooth tip corner
    alpha = math.radians(crack.angle_deg)
    worst = float(np.max(cs.depth))
    names = "depth" if crack.depth_end is None else "depth and depth_end"
    # the seed's section keeps h_x + h_q; with h_q < 0 it is thinnest at the tooth tip
    if float(np.min(cs.tip_x)) + h_tip <= 0.0:
        limit = (cs.start[0] + h_tip) / math.sin(alpha)
        raise GearDesignError(
            f"{label} cuts the tooth through: {names} must be < {limit:.4g} m at angle_deg="
            f"{crack.angle_deg:g}, start={crack.start:g} (crack tip beyond the centre line by "
            f"more than the tooth tip's half-thickness {h_tip:.4g} m); got {worst!r}"
        )
    tip_radius = np.hypot(cs.tip_x, cs.tip_y)
    if float(np.min(tip_radius)) <= float(gear.rim_radius):
        raise GearDesignError(
            f"{label}: the crack tip must stay outside the rim radius "
            f"{float(gear.rim_radius):.4g} m; "
            f"got a tip at radius {float(np.min(tip_radius)):.4g} m ({names}: deepest {worst!r})"
        )


def _check_pit(label: str, gear, active: tuple[float, float], pit: SurfacePit) -> None:
    width = float(gear.face_width)
    if pit.width >= width:
        raise GearDesignError(
            f"{label}: width must be in (0, {width:g}) (below the face width, so that some "
            f"contact width remains); got {pit.width!r}"
        )
    z_low, z_high = pit_face_range(gear, pit)
    if z_low < 0.0 or z_high > width:
        raise GearDesignError(
            f"{label}: face_center must be in [{pit.width / 2:g}, {width - pit.width / 2:g}] "
            f"(the pit must lie within the face width); got {pit.face_center!r}"
        )
    a_low, a_high = active
    r_b = float(gear.base_radius)
    r_c = float(gear.pitch_radius if pit.center_radius is None else pit.center_radius)
    where = f"center_radius={r_c:.6g} m" + (" (the pitch radius)" if pit.center_radius is None
                                            else "")
    if not a_low <= r_c <= a_high:  # checked first: pit_radii squares it
        raise GearDesignError(
            f"{label} must lie on the active flank, radii [{a_low:.6g}, {a_high:.6g}] m: "
            f"center_radius must be in that range; got {where}")
    r_low, r_high = pit_radii(gear, pit)
    if not (r_low >= a_low and r_high <= a_high):  # NaN (below the base circle) fails too
        def arc(r):  # involute arc length from the base circle [m]
            return (r * r - r_b * r_b) / (2.0 * r_b)

        longest = 2.0 * min(arc(r_c) - arc(a_low), arc(a_high) - arc(r_c))
        low = "below the base circle" if math.isnan(r_low) else f"r = {r_low:.6g} m"
        raise GearDesignError(
            f"{label} must lie on the active flank, radii [{a_low:.6g}, {a_high:.6g}] m: length "
            f"must be in (0, {longest:.4g}] m at {where}; got length={pit.length!r}, which "
            f"reaches from {low} to r = {r_high:.6g} m")
    h_edge = float(gear.half_thickness(pit_y_range(gear, pit)[1]))
    if pit.depth >= h_edge:
        raise GearDesignError(
            f"{label}: depth must be < {h_edge:.4g} m (the half-thickness at the pit's upper "
            f"edge: a surface pit stays on its side of the centre line); got {pit.depth!r}"
        )


def _check_pits_together(key, gear, pits) -> None:
    def overlap(a, b, scale):
        return min(a[1], b[1]) - max(a[0], b[0]) > _OVERLAP_TOL * scale

    width, tip = float(gear.face_width), float(gear.tip_radius)
    for a_i, a in enumerate(pits):
        for b in pits[a_i + 1:]:
            radial = overlap(pit_radii(gear, a), pit_radii(gear, b), tip)
            if radial and overlap(pit_face_range(gear, a), pit_face_range(gear, b), width):
                raise GearDesignError(
                    f"pits on {key[0]} tooth {key[1]} overlap both along the profile and across "
                    f"the face; merge them into one pit (or move face_center)"
                )
    for pit in pits:  # the pits that share a contact radius must leave some contact width
        low, high = pit_radii(gear, pit)
        shared = sum(p.width for p in pits
                     if pit_radii(gear, p)[0] <= high and pit_radii(gear, p)[1] >= low)
        if shared >= width * (1.0 - _OVERLAP_TOL):
            raise GearDesignError(
                f"pits on {key[0]} tooth {key[1]} cover the whole face width {width:g} m at one "
                f"radius (total width {shared:g} m); no contact width would remain"
            )


def check_faults(pair: GearPair, faults: Sequence) -> None:
    """Raise :class:`GearDesignError` on any fault that does not fit this gear pair.

    Parameters
    ----------
    pair : geardyn.GearPair
        The gear pair the faults are on.
    faults : sequence of RootCrack, SurfacePit, MissingTooth
        All the faults of a scenario, on any teeth of either gear.

    Raises
    ------
    GearDesignError
        On a non-fault entry, a tooth index beyond the gear's tooth count, a fault listed twice
        or a missing tooth that also carries another fault, two cracks on one tooth, a crack that
        cuts the tooth through (or reaches the rim), a pit off the active flank, outside the face
        width or deeper than the half-thickness, or overlapping pits.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> pair = geardyn.GearPair(pinion, geardyn.Gear(teeth=84, module=2e-3, face_width=20e-3,
    ...                                              bore_radius=20e-3))
    >>> from geardyn.faults import check_faults
    >>> check_faults(pair, [geardyn.MissingTooth(gear="pinion", tooth=3)])   # valid: no error
    >>> check_faults(pair, [geardyn.MissingTooth(gear="pinion", tooth=30)])
    Traceback (most recent call last):
    ...
    geardyn._errors.GearDesignError: ...tooth...
    """
    if isinstance(faults, (str, bytes)) or not isinstance(faults, Sequence):
        raise GearDesignError(
            f"faults must be a list or tuple of fault specs (use geardyn.faults.parse_fault for "
            f"text); got {faults!r}"
        )
    gears = {"pinion": pair.pinion, "gear": pair.gear}
    active = {"pinion": pair.pinion_active_radii, "gear": pair.gear_active_radii}
    for i, fault in enumerate(faults):
        if not isinstance(fault, _FAULT_TYPES):
            hint = " (use geardyn.faults.parse_fault for text)" if isinstance(fault, str) else ""
            raise GearDesignError(
                f"faults[{i}] must be a RootCrack, SurfacePit or MissingTooth; got {fault!r}{hint}"
            )
        teeth = gears[fault.gear].teeth
        if fault.tooth >= teeth:
            raise GearDesignError(
                f"faults[{i}].tooth must be an integer in [0, {teeth - 1}] (the {fault.gear} has "
                f"{teeth} teeth); got {fault.tooth!r}"
            )
    for key, group in faults_by_tooth(faults).items():
        gear = gears[key[0]]
        where = f"{key[0]} tooth {key[1]}"
        if len(set(group)) < len(group):
            raise GearDesignError(f"the same fault is listed twice on {where}: faults must list "
                                  f"each fault once; got {group!r}")
        if any(isinstance(f, MissingTooth) for f in group):
            if len(group) > 1:
                raise GearDesignError(
                    f"{where} is missing (MissingTooth); it cannot carry other faults too: "
                    f"{group!r}"
                )
            continue
        if sum(isinstance(f, RootCrack) for f in group) > 1:
            raise GearDesignError(f"a tooth carries at most one RootCrack; got several on {where}")
        for fault in group:
            label = _label(list(faults).index(fault), fault)
            if isinstance(fault, RootCrack):
                _check_crack(label, gear, fault)
            else:
                _check_pit(label, gear, active[key[0]], fault)
        # each check above keeps h_x + t > 0 for its own strip; a pit inside a cracked region
        # keeps min(h_q, h_x - h_s) > -h_x, so the combined sections need no further check
        _check_pits_together(key, gear, [f for f in group if isinstance(f, SurfacePit)])
