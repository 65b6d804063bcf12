"""Mesh and load settings of the plane finite-element gear model (one frozen spec).

Sizes are fractions of the module m, so that one setting serves every gear size; the defaults
are the mesh whose compliance is converged to the figures of ``docs/fe.md`` (convergence study
there and in ``tests/stiffness/fe``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from geardyn._validate import require_in_range, require_int

__all__ = ["FEMeshOptions"]


@dataclass(frozen=True)
class FEMeshOptions:
    """How the whole gear is meshed and loaded (all lengths as fractions of the module m).

    Parameters
    ----------
    flank_size : float
        Element size on the flanks, fillets and tips of the loaded teeth (the teeth of the
        table) [m / m], in [0.002, 0.5].
    body_size : float
        Element size in the far body and at the bore [m / m], in [0.05, 5].
    tooth_size : float
        Element size on the boundary of the teeth that are not loaded [m / m], in [0.01, 2].
    interior_size : float
        Element size on the centre lines of the loaded teeth, where the deflections are read
        [m / m], in [0.005, 1].
    growth_distance : float
        Distance from the loaded teeth's boundary over which the size grows from ``flank_size``
        to ``body_size`` [m / m], in [0.1, 20].
    crack_tip_size : float
        Element size at a crack tip [m / m], in [0.0005, 0.2] (the size grows linearly away
        from the tip to ``flank_size`` over ``crack_tip_size * 40``).
    patch_half_width : float
        Half width b of the Hertz-like pressure patch p(s) = p0 sqrt(1 - (s/b)^2) that spreads
        each unit load on the flank [m / m], in [0.005, 0.5] (about the Hertz half-width:
        0.05-0.2 mm).
    face_slices : int
        Number of plane models across the face width for a crack whose depth varies across
        the face (each slice a plane model with the depth at its centre), in [1, 20].
    """

    flank_size: float = 0.06
    body_size: float = 2.0
    tooth_size: float = 0.5
    interior_size: float = 0.1
    growth_distance: float = 2.0
    crack_tip_size: float = 0.004
    patch_half_width: float = 0.05
    face_slices: int = 4

    def __post_init__(self):
        for name, low, high in (("flank_size", 0.002, 0.5), ("body_size", 0.05, 5.0),
                                ("tooth_size", 0.01, 2.0), ("interior_size", 0.005, 1.0),
                                ("growth_distance", 0.1, 20.0),
                                ("crack_tip_size", 0.0005, 0.2),
                                ("patch_half_width", 0.005, 0.5)):
            object.__setattr__(self, name, require_in_range(name, getattr(self, name), low, high))
        object.__setattr__(self, "face_slices", require_int("face_slices", self.face_slices,
                                                            1, 20))

    def scaled(self, factor: float) -> FEMeshOptions:
        """The same mesh with every element size multiplied by ``factor`` (convergence)."""
        values = asdict(self)
        for name in ("flank_size", "body_size", "tooth_size", "interior_size",
                     "crack_tip_size"):
            values[name] = values[name] * factor
        return FEMeshOptions(**values)
