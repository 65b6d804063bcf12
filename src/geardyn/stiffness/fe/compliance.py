r"""``tooth_compliance(..., model="fe")``: one tooth's FE compliance as a ``ToothCompliance``.

The FE total is the diagonal of an :func:`~geardyn.stiffness.fe.influence_table` of the tooth
alone (teeth = (0,)), computed on a fixed grid of contact radii over the whole involute
(Chebyshev-Lobatto points from the form radius to the tip, :data:`GRID_POINTS`) and evaluated at
the requested radii by barycentric polynomial interpolation: one cached FE model per gear design
and fault serves every radius. The interpolation error is measured in ``tests/stiffness/fe``.

The FE gives the sum bending + shear + axial + foundation, not the terms. The record's four
compliance fields are the potential-energy terms of the same tooth scaled by one common factor
per radius, FE total / PE total, so that ``.total`` is the FE value and the fields keep the PE's
shares (an apportionment for display, not an FE decomposition); ``load_angle``, ``d``, ``h``,
``u_f`` are the exact load geometry, as in the PE record.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
from scipy.interpolate import BarycentricInterpolator

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn._validate import require_finite_array

__all__ = ["GRID_POINTS", "fe_tooth_compliance", "radius_grid"]

GRID_POINTS = 17


def radius_grid(gear, points: int = GRID_POINTS) -> np.ndarray:
    """Chebyshev-Lobatto contact radii from the form radius to the tip [m]."""
    low, high = float(gear.form_radius), float(gear.tip_radius)
    k = np.arange(points)
    return low + (high - low) * 0.5 * (1.0 - np.cos(np.pi * k / (points - 1)))


def fe_tooth_compliance(gear, contact_radius, *, elasticity="plane_strain", faults=(),
                        mesh=None, cache=True, progress=None):
    """FE compliance of one tooth at contact radii on its flank, as a ``ToothCompliance``.

    Parameters as :func:`geardyn.tooth_compliance`; ``faults`` are faults of this tooth (their
    tooth index is not read). A missing tooth has no compliance (GearDesignError).
    """
    from geardyn.faults import MissingTooth
    from geardyn.stiffness.fe.influence import influence_table
    from geardyn.stiffness.fe.options import FEMeshOptions
    from geardyn.stiffness.potential_energy import ToothCompliance, tooth_compliance

    radius = require_finite_array("contact_radius", contact_radius)
    faults = tuple(faults)
    if any(isinstance(f, MissingTooth) for f in faults):
        raise GearDesignError("a missing tooth has no compliance: remove MissingTooth from faults")
    faults = tuple(dataclasses.replace(f, tooth=0) for f in faults)
    with warnings.catch_warnings():  # the PE terms only apportion the FE total here
        warnings.simplefilter("ignore", GearDesignWarning)
        pe = tooth_compliance(gear, radius, elasticity=elasticity, faults=faults)
    grid = radius_grid(gear)
    table = influence_table(gear, grid, teeth=(0,), elasticity=elasticity, faults=faults,
                            mesh=FEMeshOptions() if mesh is None else mesh, cache=cache,
                            progress=progress)
    fe_total = BarycentricInterpolator(grid, table.diagonal[0])(
        np.clip(radius, grid[0], grid[-1]))
    fe_total = np.asarray(fe_total).reshape(radius.shape)
    scale = fe_total / pe.total
    return ToothCompliance(pe.bending * scale, pe.shear * scale, pe.axial * scale,
                           pe.foundation * scale, pe.load_angle, pe.d, pe.h, pe.u_f)
