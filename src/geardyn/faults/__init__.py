"""Faults in the mesh stiffness: root crack, surface pit, missing tooth (seed model).

Specs (frozen, validated): :class:`RootCrack`, :class:`SurfacePit`, :class:`MissingTooth`;
:func:`parse_fault` / :func:`format_fault` for their text form. The stiffness stage calls, per
faulted tooth, :func:`section_breaks`, :func:`tooth_sections` and :func:`contact_width`, and
validates a scenario against the pair with :func:`check_faults`. See ``docs/faults.md``.
"""

from geardyn.faults.check import (
    as_faults,
    check_faults,
    fault_period_revolutions,
    faults_by_tooth,
    hunting_period_revolutions,
)
from geardyn.faults.crack import CrackSlices, crack_slices
from geardyn.faults.pitting import contact_width, pit_radii, pit_y_range
from geardyn.faults.sections import section_breaks, strip_section, tooth_sections
from geardyn.faults.spec import (
    FAULT_KINDS,
    MissingTooth,
    RootCrack,
    SurfacePit,
    format_fault,
    parse_fault,
)

__all__ = [
    "FAULT_KINDS",
    "CrackSlices",
    "MissingTooth",
    "RootCrack",
    "SurfacePit",
    "as_faults",
    "check_faults",
    "contact_width",
    "crack_slices",
    "fault_period_revolutions",
    "faults_by_tooth",
    "format_fault",
    "hunting_period_revolutions",
    "parse_fault",
    "pit_radii",
    "pit_y_range",
    "section_breaks",
    "strip_section",
    "tooth_sections",
]
