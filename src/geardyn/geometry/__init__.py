"""Rack-cut spur gear geometry: specs, involute, trochoidal fillet (see docs/geometry.md)."""

from geardyn.geometry.spec import (
    FILLET,
    INVOLUTE,
    STEEL,
    Gear,
    GearPair,
    Material,
    ToothProfile,
)

__all__ = ["FILLET", "INVOLUTE", "STEEL", "Gear", "GearPair", "Material", "ToothProfile"]
