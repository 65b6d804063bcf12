"""Time-varying mesh stiffness by the potential energy method (user guide: :doc:`/stiffness`).

- :func:`tooth_compliance` -- bending, shear, axial and fillet-foundation compliance of one
  tooth at contact radii on its flank;
- :func:`mesh_stiffness` -> :class:`MeshStiffness` -- the TVMS over pinion rotation, per pair
  and in total, healthy or faulted;
- :func:`hertz_stiffness`, :func:`foundation_compliance` -- the contact and gear-body terms;
  :mod:`~geardyn.stiffness.iso6336` -- the ISO 6336-1 cross-check.
"""

from geardyn.stiffness import iso6336
from geardyn.stiffness.foundation import foundation_coefficients, foundation_compliance
from geardyn.stiffness.hertz import hertz_stiffness
from geardyn.stiffness.potential_energy import (
    ToothCompliance,
    effective_moduli,
    tooth_compliance,
    tooth_compliance_quad,
)
from geardyn.stiffness.tvms import MeshStiffness, mesh_stiffness, pair_stiffness_at

__all__ = [
    "MeshStiffness",
    "ToothCompliance",
    "effective_moduli",
    "foundation_coefficients",
    "foundation_compliance",
    "hertz_stiffness",
    "iso6336",
    "mesh_stiffness",
    "pair_stiffness_at",
    "tooth_compliance",
    "tooth_compliance_quad",
]
