"""Fault specs: root crack, surface pit, missing tooth; and their one-line text form for the CLI.

Each spec is a frozen dataclass validated at construction for everything that needs no gear
(names, signs, ranges). What depends on the gear pair (tooth index below the tooth count, a
crack that cuts the tooth through, a pit off the active flank...) is checked by
:func:`geardyn.faults.check_faults`, which :func:`geardyn.mesh_stiffness` runs on every call.

Text form (``geardyn tvms --fault ...``)::

    crack:pinion:0:depth=1e-3,angle_deg=45
    pit:gear:5:length=2e-3,center_radius=0.08
    missing:pinion:3

that is ``kind:gear:tooth[:key=value,...]`` with ``kind`` one of ``crack``, ``pit``,
``missing``; values are floats, ``none`` for an optional field left at its default.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from geardyn._errors import GearDesignError
from geardyn._schema import check_fields, spec_field
from geardyn._validate import (
    require_choice,
    suggest,
)

__all__ = [
    "FAULT_KINDS",
    "GEAR_NAMES",
    "MissingTooth",
    "RootCrack",
    "SurfacePit",
    "format_fault",
    "parse_fault",
]

GEAR_NAMES = ("pinion", "gear")


@dataclass(frozen=True)
class RootCrack:
    """A straight root crack on one tooth (the seed's model, user guide :doc:`/faults`).

    Parameters
    ----------
    gear : {"pinion", "gear"}
        Which gear of the pair carries the crack.
    tooth : int
        Index of the cracked tooth, in mesh order (tooth 0 enters contact at pinion angle 0).
    depth : float
        Crack length q [m] from its origin to its tip, at the face z = 0.
    angle_deg : float
        Angle alpha_c between the crack and the tooth centre line [deg], in [0, 90]. The crack
        points towards the centre line and towards the gear centre.
    start : float
        Origin of the crack as a fraction of the root fillet's arc length [-]: 0 = root circle,
        1 = form point (fillet/involute junction); 0.5 = middle of the fillet, as in the seed.
    depth_end : float or None
        Crack length [m] at the far end of the cracked face length (linear in between); None
        = uniform depth ``depth``. 0 gives a crack that runs out across the face.
    face_length : float or None
        Length of the crack along the face width [m], from the face z = 0; None = the whole
        face width. The rest of the face is intact.
    slices : int
        Number of face-width slices over the cracked length when ``depth_end`` is given (the
        sliced tooth is that many beams in parallel, each with the depth at its centre);
        unused otherwise, where one slice of uniform depth is exact.

    Examples
    --------
    The seed's crack: 1 mm deep at 45 deg from the middle of the fillet of pinion tooth 0.

    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> pair = geardyn.GearPair(pinion, geardyn.Gear(teeth=84, module=2e-3, face_width=20e-3,
    ...                                              bore_radius=20e-3))
    >>> crack = geardyn.RootCrack(gear="pinion", tooth=0, depth=1e-3, angle_deg=45.0, start=0.5)
    >>> ms = geardyn.mesh_stiffness(pair, faults=[crack], points_per_mesh=50)
    >>> healthy = geardyn.mesh_stiffness(pair, points_per_mesh=50)
    >>> bool(ms.total.min() < healthy.total.min())   # the cracked tooth is softer
    True
    """

    gear: str = spec_field("pinion", kind="str", choices=GEAR_NAMES)
    tooth: int = spec_field(0, kind="int", low=0)
    depth: float = spec_field(1e-3, unit="m", low=0.0, low_open=True)
    angle_deg: float = spec_field(45.0, unit="deg", low=0.0, high=90.0)
    start: float = spec_field(0.5, low=0.0, high=1.0)
    depth_end: float | None = spec_field(None, unit="m", low=0.0, optional=True)
    face_length: float | None = spec_field(None, unit="m", low=0.0, low_open=True,
                                           optional=True)
    slices: int = spec_field(20, kind="int", low=1, high=1000)

    def __post_init__(self) -> None:
        check_fields(self)

    @property
    def is_sliced(self) -> bool:
        """True when the face width is sliced: ``depth_end`` or ``face_length`` is given.

        A crack with neither is uniform across the face and one slice is exact; with
        ``face_length`` only, one cracked and one intact slice.
        """
        return self.depth_end is not None or self.face_length is not None


@dataclass(frozen=True)
class SurfacePit:
    """A rectangular surface pit on the loaded flank of one tooth (seed model).

    Parameters
    ----------
    gear : {"pinion", "gear"}
        Which gear of the pair carries the pit.
    tooth : int
        Index of the pitted tooth, in mesh order.
    length : float
        Extent a_s of the pit along the involute profile (arc length) [m].
    width : float
        Extent W_s of the pit across the face width [m].
    depth : float
        Depth h_s of the pit into the tooth, measured along the tooth's thickness [m].
    center_radius : float or None
        Radius of the pit's centre on the flank [m]; None = the pitch radius (the seed's pit
        "at the pitch point").
    face_center : float or None
        Position of the pit's centre across the face width, from the face z = 0 [m]; None =
        the middle of the face. It matters only on a tooth that is also sliced by a crack of
        varying depth.

    Examples
    --------
    The seed's pit at the pitch point (1 mm x 10 mm x 0.5 mm deep):

    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> pit = geardyn.SurfacePit(gear="pinion", tooth=5, length=1e-3, width=10e-3, depth=0.5e-3)
    >>> from geardyn.faults import contact_width
    >>> r_mid = sum(geardyn.faults.pit_radii(pinion, pit)) / 2
    >>> float(contact_width(pinion, [pit], r_mid)[()])   # 20 mm face minus the 10 mm pit
    0.01
    """

    gear: str = spec_field("pinion", kind="str", choices=GEAR_NAMES)
    tooth: int = spec_field(0, kind="int", low=0)
    length: float = spec_field(1e-3, unit="m", low=0.0, low_open=True)
    width: float = spec_field(10e-3, unit="m", low=0.0, low_open=True)
    depth: float = spec_field(0.5e-3, unit="m", low=0.0, low_open=True)
    center_radius: float | None = spec_field(None, unit="m", low=0.0, low_open=True,
                                             optional=True)
    face_center: float | None = spec_field(None, unit="m", low=0.0, optional=True)

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class MissingTooth:
    """A tooth broken off at the root: every pair it would form carries nothing.

    Parameters
    ----------
    gear : {"pinion", "gear"}
        Which gear of the pair lacks the tooth.
    tooth : int
        Index of the missing tooth, in mesh order.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> pair = geardyn.GearPair(pinion, geardyn.Gear(teeth=84, module=2e-3, face_width=20e-3,
    ...                                              bore_radius=20e-3))
    >>> ms = geardyn.mesh_stiffness(pair, faults=[geardyn.MissingTooth(gear="pinion", tooth=0)],
    ...                             points_per_mesh=50)
    >>> int(ms.pairs_in_contact.min())   # where the missing tooth would carry alone: no contact
    0
    """

    gear: str = spec_field("pinion", kind="str", choices=GEAR_NAMES)
    tooth: int = spec_field(0, kind="int", low=0)

    def __post_init__(self) -> None:
        check_fields(self)


#: The fault registry: the ``type`` name of a fault in configs, sweep specs and the CLI text form
#: -> its spec class.
FAULT_KINDS: dict[str, type] = {"crack": RootCrack, "pit": SurfacePit, "missing": MissingTooth}
Fault = RootCrack | SurfacePit | MissingTooth
_INT_FIELDS = ("slices",)


def parse_fault(text: str) -> Fault:
    """Build a fault spec from its text form ``kind:gear:tooth[:key=value,...]``.

    Parameters
    ----------
    text : str
        E.g. ``"crack:pinion:0:depth=1e-3,angle_deg=45"``, ``"pit:gear:5:length=2e-3"``,
        ``"missing:pinion:3"``. Lengths in metres, angles in degrees (as the key names say).

    Returns
    -------
    RootCrack, SurfacePit or MissingTooth

    Raises
    ------
    GearDesignError
        Naming the bad part (kind, gear, tooth, key or value), with a typo hint where one fits.

    Examples
    --------
    >>> from geardyn.faults import parse_fault
    >>> parse_fault("missing:gear:40")
    MissingTooth(gear='gear', tooth=40)
    >>> parse_fault("crack:pinion:0:depth=1e-3,angle_deg=30").angle_deg
    30.0
    """
    if not isinstance(text, str):
        raise GearDesignError(
            f"fault must be a string 'kind:gear:tooth[:key=value,...]'; got {text!r}"
        )
    parts = text.strip().split(":")
    if len(parts) not in (3, 4):
        raise GearDesignError(
            f"fault must look like 'kind:gear:tooth[:key=value,...]' "
            f"(e.g. 'crack:pinion:0:depth=1e-3'); got {text!r}"
        )
    kind = require_choice("fault kind", parts[0].strip(), tuple(FAULT_KINDS))
    cls = FAULT_KINDS[kind]
    try:
        tooth = int(parts[2])
    except ValueError:
        raise GearDesignError(
            f"tooth must be an integer in [0, inf); got {parts[2]!r} in {text!r}"
        ) from None
    kwargs: dict[str, object] = {"gear": parts[1].strip(), "tooth": tooth}
    allowed = [f.name for f in dataclasses.fields(cls) if f.name not in ("gear", "tooth")]
    if len(parts) == 4 and parts[3].strip():
        for item in parts[3].split(","):
            key, sep, raw = (s.strip() for s in item.partition("="))
            if not sep:
                raise GearDesignError(f"fault option must be key=value; got {item!r} in {text!r}")
            if key not in allowed:
                hint = suggest(key, allowed)
                names = ", ".join(allowed) if allowed else "none"
                raise GearDesignError(
                    f"unknown {kind} option {key!r}{hint}; allowed: {names} (in {text!r})"
                )
            kwargs[key] = _parse_value(key, raw, text)
    return cls(**kwargs)


def _parse_value(key: str, raw: str, text: str) -> object:
    if raw.lower() == "none":
        return None
    try:
        return int(raw) if key in _INT_FIELDS else float(raw)
    except ValueError:
        kind = "an integer" if key in _INT_FIELDS else "a number"
        raise GearDesignError(f"{key} must be {kind}; got {raw!r} in {text!r}") from None


def format_fault(fault: Fault) -> str:
    """The text form of a fault spec, listing the fields that differ from their defaults.

    ``parse_fault(format_fault(f)) == f`` for every valid spec (floats use ``repr``, exact).

    Parameters
    ----------
    fault : RootCrack, SurfacePit or MissingTooth
        The spec.

    Returns
    -------
    str
        ``kind:gear:tooth[:key=value,...]``.

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.faults import format_fault, parse_fault
    >>> crack = geardyn.RootCrack(gear="pinion", tooth=2, depth=1.5e-3)
    >>> format_fault(crack)
    'crack:pinion:2:depth=0.0015'
    >>> parse_fault(format_fault(crack)) == crack
    True
    """
    kinds = {cls: kind for kind, cls in FAULT_KINDS.items()}
    if type(fault) not in kinds:
        raise GearDesignError(
            f"fault must be a RootCrack, SurfacePit or MissingTooth; got {fault!r}"
        )
    options = []
    for f in dataclasses.fields(fault):
        value = getattr(fault, f.name)
        if f.name in ("gear", "tooth") or value == f.default:
            continue
        options.append(f"{f.name}={'none' if value is None else repr(value)}")
    head = f"{kinds[type(fault)]}:{fault.gear}:{fault.tooth}"
    return head + (":" + ",".join(options) if options else "")
