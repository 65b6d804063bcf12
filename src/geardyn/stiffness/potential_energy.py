"""Tooth compliance by the potential energy method: the tooth as a non-uniform cantilever.

The beam integrals of the potential-energy model (user guide: stiffness) are written through
four cumulative section integrals along the centre line, measured from the root section y0
(u = y - y0):

    M_k(d) = integral_0^d u^k / I(u) du   (k = 0, 1, 2),     N(d) = integral_0^d 1 / A(u) du.

Expanding [(d - u) cos a - h sin a]^2 = c^2 - 2 c cos(a) u + cos(a)^2 u^2 with
c = d cos a - h sin a turns every compliance into a combination of these, so a tooth is
integrated once, on a fixed piecewise-Gauss grid, and each contact position then costs a
partial integral over one grid segment (the Lagrange interpolant of the integrand on the
segment's Gauss nodes, integrated exactly): O(1) per position, no quadrature per position.

The grid follows the tooth: on the fillet the parameter is y (the first segment with
y = y0 + (y1 - y0) tau^2, which absorbs the steep start of the trochoid); on the involute
it is the pressure angle alpha_R at the radius (R = r_b / cos alpha_R), in which the flank
is smooth down to the base circle, and the half thickness is R sin psi(R) without inversion.
Breakpoints (root, form point, fault edges) sit on segment ends.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from geardyn._errors import GearDesignError
from geardyn._validate import require_choice, require_finite_array, require_instance, require_int
from geardyn.geometry.spec import Gear, Material
from geardyn.stiffness.foundation import foundation_compliance

__all__ = [
    "ELASTICITY",
    "ROOT_MODELS",
    "SectionIntegrals",
    "ToothCompliance",
    "beam_compliance",
    "effective_moduli",
    "gauss_grid",
    "locate",
    "section_integrals",
    "tooth_compliance",
    "tooth_compliance_quad",
]

ROOT_MODELS = ("trochoid", "simplified")
ELASTICITY = ("plane_strain", "plane_stress")
SHEAR_FACTOR = 1.2  # Timoshenko shear coefficient of a rectangular section

# Default grid: converged to < 1e-6 relative on the reference pair (tests/stiffness).
GAUSS_POINTS = 8
FILLET_SEGMENTS = 6
INVOLUTE_SEGMENTS = 16


# --------------------------------------------------------------------------- quadrature
@lru_cache(maxsize=8)
def _gauss_rule(n: int):
    """Gauss-Legendre nodes, weights and the matrix giving integral_{-1}^{t} l_i(xi) dxi.

    The partial integrals of the Lagrange basis l_i on the nodes are polynomials of degree n
    in t; their power-basis coefficients come from the inverse Vandermonde matrix.
    """
    nodes, weights = np.polynomial.legendre.leggauss(n)
    lagrange = np.linalg.inv(np.vander(nodes, n, increasing=True))  # (power m, basis i)
    return nodes, weights, lagrange


def _partial_weights(t: np.ndarray, n: int) -> np.ndarray:
    """Weights P_i(t) with integral_{-1}^{t} f = sum_i P_i(t) f(xi_i) for polynomial f (deg < n)."""
    _, _, lagrange = _gauss_rule(n)
    powers = np.arange(1, n + 1)
    primitive = (t[:, None] ** powers - (-1.0) ** powers) / powers  # (n_pos, n)
    return primitive @ lagrange


@dataclass(frozen=True)
class SectionIntegrals:
    """Cumulative section integrals of one tooth (or of a generic beam) on a Gauss grid.

    Attributes
    ----------
    y_root : float
        y0, centre-line coordinate of the clamped root section [m].
    y : ndarray, shape (n_seg, n_gauss)
        Node coordinates along the centre line [m].
    integrand : ndarray, shape (n_slices, 4, n_seg, n_gauss)
        {1/I, u/I, u^2/I, 1/A} times dy/dxi at the nodes [m^-3, m^-2, m^-1, m^-1] (xi the
        local Gauss coordinate on [-1, 1]).
    cumulative : ndarray, shape (n_slices, 4, n_seg + 1)
        The four integrals from the root section to the start of each segment (last column:
        to the end of the grid) [m^-3, m^-2, m^-1, m^-1].
    slice_width : ndarray, shape (n_slices,)
        Face width of each slice [m] (one slice for a healthy tooth).
    """

    y_root: float
    y: np.ndarray
    integrand: np.ndarray
    cumulative: np.ndarray
    slice_width: np.ndarray

    def at(self, segment: np.ndarray, local: np.ndarray) -> np.ndarray:
        """The four integrals from the root to points given by segment index and xi [-1, 1].

        Returns an array of shape (n_slices, 4, n_points).
        """
        n_gauss = self.y.shape[1]
        weights = _partial_weights(np.asarray(local, float), n_gauss)  # (n_pos, n_gauss)
        values = self.integrand[:, :, segment, :]  # (n_slices, 4, n_pos, n_gauss)
        partial = np.einsum("skpg,pg->skp", values, weights)
        return self.cumulative[:, :, segment] + partial


def section_integrals(y, jacobian, area, inertia, y_root, slice_width) -> SectionIntegrals:
    """Build :class:`SectionIntegrals` from section properties at the Gauss nodes.

    Parameters
    ----------
    y, jacobian : ndarray, shape (n_seg, n_gauss)
        Node coordinates y [m] and dy/dxi [m] on each segment.
    area, inertia : ndarray, shape (n_slices, n_seg, n_gauss)
        Section area A [m^2] and second moment I [m^4] of each slice at the nodes.
    y_root : float
        y0 [m].
    slice_width : array_like, shape (n_slices,)
        [m].
    """
    _, weights, _ = _gauss_rule(y.shape[1])
    u = y - y_root
    kernels = np.stack(
        [1.0 / inertia, u / inertia, u**2 / inertia, 1.0 / area], axis=1
    )  # (n_slices, 4, n_seg, n_gauss)
    integrand = kernels * jacobian
    per_segment = integrand @ weights  # (n_slices, 4, n_seg)
    cumulative = np.concatenate(
        [np.zeros(per_segment.shape[:2] + (1,)), np.cumsum(per_segment, axis=2)], axis=2
    )
    return SectionIntegrals(
        float(y_root), y, integrand, cumulative, np.asarray(slice_width, float).reshape(-1)
    )


def beam_compliance(integrals: np.ndarray, d, h, load_angle, youngs_modulus, shear_modulus):
    r"""Bending, shear and axial compliances of each slice from its section integrals.

    Parameters
    ----------
    integrals : ndarray, shape (n_slices, 4, n)
        M_0, M_1, M_2 and N at the load points (see :meth:`SectionIntegrals.at`).
    d : ndarray, shape (n,)
        Distance from the root section to the load point along the centre line [m].
    h : ndarray, shape (n,)
        Distance of the load point from the centre line [m].
    load_angle : ndarray, shape (n,)
        alpha_1 [rad].
    youngs_modulus, shear_modulus : float
        E (effective) and G [Pa].

    Returns
    -------
    tuple of ndarray, each (n_slices, n)
        1/k_b, 1/k_s, 1/k_a [m/N].

    Notes
    -----
    .. math:: \frac{1}{k_b} = \frac{c^2 M_0 - 2 c\cos\alpha_1 M_1 + \cos^2\alpha_1 M_2}{E},\quad
              c = d\cos\alpha_1 - h\sin\alpha_1,\qquad
              \frac{1}{k_s} = \frac{1.2\cos^2\alpha_1 N}{G},\quad
              \frac{1}{k_a} = \frac{\sin^2\alpha_1 N}{E}
    """
    cos_a, sin_a = np.cos(load_angle), np.sin(load_angle)
    c = d * cos_a - h * sin_a
    m0, m1, m2, n_area = integrals[:, 0], integrals[:, 1], integrals[:, 2], integrals[:, 3]
    bending = (c**2 * m0 - 2.0 * c * cos_a * m1 + cos_a**2 * m2) / youngs_modulus
    shear = SHEAR_FACTOR * cos_a**2 * n_area / shear_modulus
    axial = sin_a**2 * n_area / youngs_modulus
    return bending, shear, axial


def effective_moduli(material: Material, elasticity: str = "plane_strain") -> tuple[float, float]:
    """(E', G) [Pa]: E' = E / (1 - nu^2) in plane strain, E in plane stress; G = E / (2(1 + nu)).

    The in-plane shear modulus is the same in both states (epsilon_z = 0 does not couple to
    in-plane shear), so only the normal-stress terms (bending, axial, foundation) change.

    Parameters
    ----------
    material : Material
        E and nu of the gear.
    elasticity : {"plane_strain", "plane_stress"}, optional
        The plane state of the tooth slice (plane strain for a face width large against the
        module, the default).

    Returns
    -------
    e_eff, g : float
        Effective Young's modulus E' and shear modulus G [Pa].

    Examples
    --------
    >>> from geardyn.geometry import STEEL
    >>> from geardyn.stiffness import effective_moduli
    >>> e_eff, g = effective_moduli(STEEL)
    >>> round(e_eff / 206e9 * (1 - 0.3**2), 12), round(g / 1e9, 3)   # E / (1 - nu^2); G
    (1.0, 79.231)
    >>> effective_moduli(STEEL, "plane_stress")[0] == STEEL.youngs_modulus
    True
    """
    require_choice("elasticity", elasticity, ELASTICITY)
    e, nu = material.youngs_modulus, material.poisson_ratio
    e_eff = e / (1.0 - nu**2) if elasticity == "plane_strain" else e
    return e_eff, float(material.shear_modulus)


# --------------------------------------------------------------------------- tooth grid
def _inv(alpha):
    return np.tan(alpha) - alpha


@dataclass(frozen=True)
class _Involute:
    """The flank's involute, parametrised by the pressure angle alpha at the radius."""

    base_radius: float
    alpha_tip: float  # pressure angle at the tip circle [rad]
    psi_tip: float    # half angle of the tooth at the tip [rad]

    def psi(self, alpha):
        """Half angle of the tooth at pressure angle alpha [rad]: psi_tip + inv a_tip - inv a."""
        return self.psi_tip + _inv(self.alpha_tip) - _inv(alpha)

    def point(self, alpha):
        """(x, y, dy/dalpha) of the flank point at pressure angle alpha [m, m, m/rad]."""
        radius = self.base_radius / np.cos(alpha)
        psi = self.psi(alpha)
        # dR/dalpha = R tan(alpha) and dpsi/dR = -tan(alpha) / R
        dy = radius * np.tan(alpha) * (np.cos(psi) + np.sin(psi) * np.tan(alpha))
        return radius * np.sin(psi), radius * np.cos(psi), dy


@dataclass(frozen=True)
class _ToothGrid:
    """Where the beam of one tooth lies: segments, nodes, and the involute's parametrisation."""

    y_root: float          # clamped section [m]
    y: np.ndarray          # (n_seg, n_gauss) [m]
    jacobian: np.ndarray   # (n_seg, n_gauss) dy/dxi [m]
    half_thickness: np.ndarray  # (n_seg, n_gauss) x [m] of the healthy tooth
    involute: _Involute
    involute_bounds: np.ndarray  # pressure angles at the ends of the involute segments [rad]
    first_involute: int    # index of the first involute segment
    clamp_radius: float    # radius of the foundation's root circle (r_f, or min(r_f, r_b))
    clamp_half_angle: float  # its theta_f [rad]

    def locate(self, alpha):
        """Segment index and local xi of flank points given by their pressure angle."""
        bounds = self.involute_bounds
        j = np.clip(np.searchsorted(bounds, alpha, side="right") - 1, 0, len(bounds) - 2)
        xi = 2.0 * (alpha - bounds[j]) / (bounds[j + 1] - bounds[j]) - 1.0
        return self.first_involute + j, xi


def gauss_grid(breaks, n_gauss: int = GAUSS_POINTS, sqrt_first: bool = False):
    """Gauss nodes y [m] and dy/dxi [m] on the segments between consecutive ``breaks`` [m].

    With ``sqrt_first`` the first segment is mapped by y = a + (b - a) tau^2 (tau in [0, 1]),
    which integrates a section that opens like sqrt(y - a) (the start of the fillet) exactly
    enough. Returns two arrays of shape (len(breaks) - 1, n_gauss).
    """
    xi, _, _ = _gauss_rule(n_gauss)
    a, b = np.asarray(breaks[:-1], float)[:, None], np.asarray(breaks[1:], float)[:, None]
    y = a + (b - a) * (xi + 1.0) / 2.0
    jac = np.broadcast_to((b - a) / 2.0, y.shape).copy()
    if sqrt_first and len(a):
        tau = (xi + 1.0) / 2.0
        y[0] = a[0] + (b[0] - a[0]) * tau**2
        jac[0] = (b[0] - a[0]) * tau  # d/dxi of (b - a) tau^2 with dtau/dxi = 1/2
    return y, jac


def locate(breaks, y):
    """Segment index and local Gauss coordinate xi in [-1, 1] of points y on a linear grid."""
    breaks = np.asarray(breaks, float)
    y = np.asarray(y, float)
    j = np.clip(np.searchsorted(breaks, y, side="right") - 1, 0, len(breaks) - 2)
    return j, 2.0 * (y - breaks[j]) / (breaks[j + 1] - breaks[j]) - 1.0


def _refine(breaks, extra):
    """Sorted union of breakpoints with extra breaks strictly inside, without near-duplicates."""
    lo, hi = breaks[0], breaks[-1]
    inside = [v for v in extra if lo < v < hi]
    merged = np.unique(np.concatenate([breaks, inside]))
    keep = np.concatenate([[True], np.diff(merged) > 1e-12 * max(abs(hi - lo), 1e-30)])
    merged = merged[keep]
    merged[-1] = hi
    return merged


def _tooth_grid(gear, root, fault_breaks=(), n_gauss=GAUSS_POINTS,
                fillet_segments=FILLET_SEGMENTS, involute_segments=INVOLUTE_SEGMENTS):
    r_b, r_a, r_f = gear.base_radius, gear.tip_radius, gear.root_radius
    alpha_tip = float(np.arccos(r_b / r_a))
    involute = _Involute(float(r_b), alpha_tip, float(gear.half_angle(r_a)))
    psi_base = float(involute.psi(0.0))

    if root == "trochoid":
        y_root = float(gear.root_section_y)
        r_form = float(gear.form_radius)
        alpha_start = float(np.arccos(min(r_b / r_form, 1.0)))
        y_form = float(involute.point(alpha_start)[1])
        # graded towards the root, where the fillet turns fastest
        grading = (np.arange(fillet_segments + 1) / fillet_segments) ** 2
        low_breaks = y_root + (y_form - y_root) * grading
        clamp_radius, clamp_angle = r_f, float(gear.root_half_angle)
        low_thickness = gear.half_thickness
        sqrt_first = True
    else:  # simplified: involute down to the base circle, radial flank below it
        alpha_start = 0.0
        clamp_radius, clamp_angle = min(r_f, r_b), psi_base
        y_root = clamp_radius * np.cos(psi_base)
        y_base = r_b * np.cos(psi_base)
        n_low = 2 if r_b > r_f else 0
        low_breaks = np.linspace(y_root, y_base, n_low + 1)
        low_thickness = lambda y: y * np.tan(psi_base)  # noqa: E731  radial line
        sqrt_first = False

    # fault breaks: those below the involute go to the low part, the others to alpha
    y_inv_start = low_breaks[-1]
    low_extra = [v for v in fault_breaks if v < y_inv_start]
    high_extra = [v for v in fault_breaks if v > y_inv_start]
    if len(low_breaks) > 1:
        low_breaks = _refine(np.asarray(low_breaks, float), low_extra)
    alpha_bounds = np.linspace(alpha_start, alpha_tip, involute_segments + 1)
    extra_alpha = []
    for y_break in high_extra:
        f = lambda a, yb=y_break: involute.point(a)[1] - yb  # noqa: E731
        if f(alpha_start) < 0 < f(alpha_tip):
            extra_alpha.append(brentq(f, alpha_start, alpha_tip, xtol=1e-15, rtol=1e-14))
    alpha_bounds = _refine(alpha_bounds, extra_alpha)

    if len(low_breaks) > 1:
        y_low, jac_low = gauss_grid(low_breaks, n_gauss, sqrt_first)
        x_low = np.asarray(low_thickness(y_low.ravel()), float).reshape(y_low.shape)
    else:
        y_low = jac_low = x_low = np.empty((0, n_gauss))
    xi, _, _ = _gauss_rule(n_gauss)
    a, b = alpha_bounds[:-1, None], alpha_bounds[1:, None]
    alpha_nodes = a + (b - a) * (xi + 1.0) / 2.0
    x_inv, y_inv, dy_da = involute.point(alpha_nodes)
    return _ToothGrid(
        y_root=float(y_root),
        y=np.vstack([y_low, y_inv]),
        jacobian=np.vstack([jac_low, dy_da * (b - a) / 2.0]),
        half_thickness=np.vstack([x_low, x_inv]),
        involute=involute,
        involute_bounds=alpha_bounds,
        first_involute=y_low.shape[0],
        clamp_radius=float(clamp_radius),
        clamp_half_angle=float(clamp_angle),
    )


def _healthy_sections(grid, face_width):
    thickness = 2.0 * grid.half_thickness
    area = (thickness * face_width)[None]
    inertia = (thickness**3 * face_width / 12.0)[None]
    return area, inertia, np.array([face_width])


@lru_cache(maxsize=128)
def _healthy_tooth(gear, root, n_gauss=GAUSS_POINTS, fillet_segments=FILLET_SEGMENTS,
                   involute_segments=INVOLUTE_SEGMENTS):
    """Grid and section integrals of a healthy tooth: geometric only, cached per gear."""
    grid = _tooth_grid(gear, root, (), n_gauss, fillet_segments, involute_segments)
    area, inertia, widths = _healthy_sections(grid, gear.face_width)
    return grid, section_integrals(grid.y, grid.jacobian, area, inertia, grid.y_root, widths)


def _faulted_tooth(gear, faults, root, grid_size):
    """Grid and section integrals of a tooth carrying faults (the faults stage gives sections)."""
    from geardyn import faults as fault_models

    breaks = tuple(fault_models.section_breaks(gear, faults))
    grid = _tooth_grid(gear, root, breaks, *grid_size)
    area, inertia, widths = fault_models.tooth_sections(gear, faults, grid.y.ravel())
    area = np.asarray(area, float).reshape((-1,) + grid.y.shape)
    inertia = np.asarray(inertia, float).reshape((-1,) + grid.y.shape)
    return grid, section_integrals(grid.y, grid.jacobian, area, inertia, grid.y_root, widths)


# --------------------------------------------------------------------------- public API
@dataclass(frozen=True)
class ToothCompliance:
    """Compliances of one tooth for a unit normal force along the line of action.

    All arrays have the shape of the contact radii given.

    Attributes
    ----------
    bending, shear, axial : ndarray
        1/k_b, 1/k_s, 1/k_a of the beam [m/N]. For a tooth sliced across the face width (a
        fault), the slices act in parallel and each term is its share of the beam's
        deflection energy, sum_i f_i^2 c_i with load shares f_i = k_i / sum k_i, so that
        ``bending + shear + axial`` is the beam compliance 1 / sum_i k_i.
    foundation : ndarray
        1/k_f, fillet-foundation compliance [m/N].
    load_angle : ndarray
        alpha_1 = alpha_R - psi(R) [rad].
    d, h : ndarray
        Load point: distance from the root section along the centre line, and from the
        centre line [m].
    u_f : ndarray
        Height above the root circle where the load line crosses the centre line [m].

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> c = geardyn.tooth_compliance(pinion, 0.023)
    >>> f"{float(c.total):.4e} m/N"
    '1.4926e-09 m/N'
    """

    bending: np.ndarray
    shear: np.ndarray
    axial: np.ndarray
    foundation: np.ndarray
    load_angle: np.ndarray
    d: np.ndarray
    h: np.ndarray
    u_f: np.ndarray

    @property
    def beam(self) -> np.ndarray:
        """Bending + shear + axial [m/N]."""
        return self.bending + self.shear + self.axial

    @property
    def total(self) -> np.ndarray:
        """Beam + foundation compliance of the tooth [m/N] (Hertz is added once per pair)."""
        return self.beam + self.foundation


def _compliance_from(gear, grid, integrals, contact_radius, elasticity):
    e_eff, g_mod = effective_moduli(gear.material, elasticity)
    alpha_r = np.arccos(np.clip(grid.involute.base_radius / contact_radius, -1.0, 1.0))
    psi = grid.involute.psi(alpha_r)
    h = contact_radius * np.sin(psi)
    d = contact_radius * np.cos(psi) - grid.y_root
    load_angle = alpha_r - psi
    segment, xi = grid.locate(alpha_r)
    moments = integrals.at(segment, xi)
    bending, shear, axial = beam_compliance(moments, d, h, load_angle, e_eff, g_mod)
    if bending.shape[0] > 1:  # slices in parallel: energy shares of each term
        stiffness = 1.0 / (bending + shear + axial)
        share = stiffness / stiffness.sum(axis=0)
        bending, shear, axial = ((share**2 * c).sum(axis=0) for c in (bending, shear, axial))
    else:
        bending, shear, axial = bending[0], shear[0], axial[0]
    u_f = contact_radius * np.cos(psi) - h * np.tan(load_angle) - grid.clamp_radius
    rim_ratio = grid.clamp_radius / gear.rim_radius
    foundation = foundation_compliance(
        load_angle, u_f, 2.0 * grid.clamp_radius * grid.clamp_half_angle, gear.face_width,
        e_eff, grid.clamp_half_angle, rim_ratio,
    )
    return ToothCompliance(bending, shear, axial, np.asarray(foundation), load_angle, d, h, u_f)


def tooth_compliance(gear: Gear, contact_radius: ArrayLike, *, root: str = "trochoid",
                     elasticity: str = "plane_strain", faults: Any = (),
                     gauss_points: int = GAUSS_POINTS,
                     fillet_segments: int = FILLET_SEGMENTS,
                     involute_segments: int = INVOLUTE_SEGMENTS, model: str = "pe",
                     mesh=None) -> ToothCompliance:
    r"""Compliance terms of one tooth loaded at contact radii on its involute flank.

    Parameters
    ----------
    gear : Gear
        The gear (geometry, face width, material, bore).
    contact_radius : float or array_like
        Radii R of the contact points [m], in [form radius, tip radius] (``root="trochoid"``)
        or [base radius, tip radius] (``root="simplified"``).
    root : {"trochoid", "simplified"}
        ``"trochoid"``: the beam runs from the root section ``gear.root_section_y`` through the
        rack-generated fillet and the involute (the seed paper's model). ``"simplified"``: the
        common model, with the involute down to the base circle and a radial flank from the
        root circle when r_b > r_f (clamped at the base circle when r_f > r_b), no fillet.
    elasticity : {"plane_strain", "plane_stress"}
        ``"plane_strain"`` (default) uses E / (1 - nu^2) in the bending, axial and foundation
        terms: the face width of spur gears is several tooth heights (W / m = 10 for the
        reference rig), so the section cannot contract across the face. ``"plane_stress"``
        uses E (thin gears, W of the order of the tooth thickness).
    faults : tuple of faults, optional
        Faults of this tooth (``geardyn.faults``): sections come from
        ``geardyn.faults.tooth_sections`` on a grid that includes ``section_breaks``.
    gauss_points, fillet_segments, involute_segments : int
        Quadrature grid: Gauss points per segment, segments on the fillet (graded towards the
        root) and on the involute (uniform in pressure angle). The defaults are converged to
        better than 1e-6 relative (``tests/stiffness``).
    model : {"pe", "fe"}
        ``"pe"`` (default): this potential-energy beam + Sainsot foundation (the seed's model).
        ``"fe"``: the plane finite-element model of the whole gear, bore clamped
        (:func:`geardyn.stiffness.fe.fe_tooth_compliance`, ``docs/fe.md``): ``.total`` is the
        deflection along the line of action where it crosses the tooth centre line, per unit
        load, without the local contact indentation; the four terms are the PE terms scaled to
        that total (the FE does not split it). Needs ``root="trochoid"``; cached on disk.
    mesh : FEMeshOptions or None
        Mesh of the FE model (``model="fe"`` only); None: the default mesh.

    Returns
    -------
    ToothCompliance

    Notes
    -----
    With F along the line of action at (h, y0 + d) and alpha_1 = alpha_R - psi(R):

    .. math:: \frac{1}{k_b} = \int_0^d \frac{[(d-u)\cos\alpha_1 - h\sin\alpha_1]^2}{E I(u)}du,\
              \frac{1}{k_s} = \int_0^d \frac{1.2\cos^2\alpha_1}{G A(u)}du,\
              \frac{1}{k_a} = \int_0^d \frac{\sin^2\alpha_1}{E A(u)}du

    and the fillet-foundation term of Sainsot et al. (2004) with u_f, S_f = 2 r_f theta_f and
    h_fi = r_f / r_int (see :func:`geardyn.stiffness.foundation.foundation_compliance`).

    References
    ----------
    .. [1] D. C. H. Yang and Q. T. Lin, "An energy method for the calculation of the
       time-varying mesh stiffness of spur gears," 1987; X. Tian, "Dynamic simulation of
       spur gear with tooth root crack," MSc thesis, U. Alberta, 2004.
    .. [2] P. Sainsot, P. Velex and O. Duverger, J. Mech. Des. 126:748-752, 2004.

    Examples
    --------
    The compliance of the seed's pinion tooth grows as the load moves out to the tip:

    >>> import numpy as np
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> c = geardyn.tooth_compliance(pinion, np.array([0.0218, 0.023, 0.0245]))
    >>> bool(np.all(np.diff(c.total) > 0))
    True
    >>> bool(np.allclose(c.total, c.bending + c.shear + c.axial + c.foundation))
    True
    """
    from geardyn.faults import as_faults

    require_instance("gear", gear, Gear, "a geardyn.Gear (one gear; a GearPair has .pinion and "
                     ".gear)")
    faults = as_faults(faults)
    require_choice("root", root, ROOT_MODELS)
    require_choice("elasticity", elasticity, ELASTICITY)
    if require_choice("model", model, ("pe", "fe")) == "fe":
        if root != "trochoid":
            raise GearDesignError(
                f"model='fe' meshes the real tooth: root must be 'trochoid'; got {root!r}")
        from geardyn.stiffness.fe.compliance import fe_tooth_compliance

        return fe_tooth_compliance(gear, contact_radius, elasticity=elasticity, faults=faults,
                                   mesh=mesh)
    if mesh is not None:
        raise GearDesignError("mesh is an option of model='fe'; got model='pe' with a mesh")
    grid_size = (require_int("gauss_points", gauss_points, 2, 64),
                 require_int("fillet_segments", fillet_segments, 1, 1000),
                 require_int("involute_segments", involute_segments, 1, 1000))
    radius = require_finite_array("contact_radius", contact_radius)
    low = float(gear.form_radius) if root == "trochoid" else float(gear.base_radius)
    high = float(gear.tip_radius)
    tol = 1e-9 * high
    bad = (radius < low - tol) | (radius > high + tol)
    if bad.any():
        raise GearDesignError(
            f"contact_radius must be in [{low:.6g}, {high:.6g}] m (the involute of this gear, "
            f"root={root!r}); got {radius[bad].ravel()[0]!r}"
        )
    shape = radius.shape
    flat = np.clip(radius.ravel(), low, high)
    if faults:
        if root != "trochoid":
            raise GearDesignError(
                "faults are modelled on the real tooth: root must be 'trochoid' with faults; "
                f"got {root!r}"
            )
        grid, integrals = _faulted_tooth(gear, faults, root, grid_size)
    else:
        grid, integrals = _healthy_tooth(gear, root, *grid_size)
    result = _compliance_from(gear, grid, integrals, flat, elasticity)
    fields = ("bending", "shear", "axial", "foundation", "load_angle", "d", "h", "u_f")
    return ToothCompliance(*(np.asarray(getattr(result, f)).reshape(shape) for f in fields))


def _quad_beam(gear, radius, e_eff, g_mod):
    """(bending, shear, axial, load angle, d, h) at one radius by adaptive quadrature in y."""
    from scipy.integrate import quad

    width, y0 = gear.face_width, float(gear.root_section_y)
    psi = float(gear.half_angle(radius))
    alpha = float(np.arccos(gear.base_radius / radius)) - psi
    h, y_load = radius * np.sin(psi), radius * np.cos(psi)
    breaks = [y0, min(float(gear.form_point[1]), y_load), y_load]  # fillet | involute
    cos_a, sin_a = np.cos(alpha), np.sin(alpha)

    def thickness(y):
        return 2.0 * float(gear.half_thickness(y))

    def integral(f):
        return sum(quad(f, lo, hi, epsabs=0.0, epsrel=1e-11, limit=200)[0]
                   for lo, hi in zip(breaks[:-1], breaks[1:], strict=True) if hi > lo)

    bending = integral(lambda y: ((y_load - y) * cos_a - h * sin_a) ** 2
                       / (e_eff * thickness(y) ** 3 * width / 12.0))
    n_area = integral(lambda y: 1.0 / (thickness(y) * width))
    return (bending, SHEAR_FACTOR * cos_a**2 * n_area / g_mod, sin_a**2 * n_area / e_eff,
            alpha, y_load - y0, h)


def tooth_compliance_quad(gear: Gear, contact_radius: ArrayLike, *,
                          elasticity: str = "plane_strain") -> ToothCompliance:
    """Straightforward reference: every beam integral by ``scipy.integrate.quad`` in y.

    Integrates the beam terms of the potential-energy model (user guide, :doc:`/stiffness`)
    one by one at each contact radius with ``gear.half_thickness(y)`` (the geometry's own
    inversion), splitting at the form point. Slow (hundreds of integrand calls per term and
    position); an independent check of :func:`tooth_compliance` (``root="trochoid"``, healthy
    tooth) and the baseline of ``benchmarks/bench_tvms.py``.

    Parameters
    ----------
    gear : Gear
        The gear whose tooth is loaded.
    contact_radius : float or array_like
        Radii of the contact point on the involute [m].
    elasticity : {"plane_strain", "plane_stress"}, optional
        As for :func:`tooth_compliance`.

    Returns
    -------
    ToothCompliance
        The same terms as :func:`tooth_compliance`.

    Examples
    --------
    The Gauss-Legendre rule of :func:`tooth_compliance` agrees with adaptive quadrature:

    >>> import numpy as np
    >>> import geardyn
    >>> from geardyn.stiffness import tooth_compliance, tooth_compliance_quad
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> radii = np.array([0.022, 0.024])
    >>> exact = tooth_compliance_quad(pinion, radii).beam
    >>> bool(np.allclose(tooth_compliance(pinion, radii).beam, exact, rtol=1e-8))
    True
    """
    e_eff, g_mod = effective_moduli(gear.material, elasticity)
    radii = np.atleast_1d(np.asarray(contact_radius, float)).ravel()
    rows = np.array([_quad_beam(gear, float(r), e_eff, g_mod) for r in radii])
    bending, shear, axial, alpha, d, h = rows.T
    u_f = d + gear.root_section_y - h * np.tan(alpha) - gear.root_radius
    r_f, theta_f = float(gear.root_radius), float(gear.root_half_angle)
    foundation = np.asarray(foundation_compliance(
        alpha, u_f, 2 * r_f * theta_f, gear.face_width, e_eff, theta_f, r_f / gear.rim_radius))
    shape = np.shape(contact_radius)
    return ToothCompliance(*(v.reshape(shape) for v in
                             (bending, shear, axial, foundation, alpha, d, h, u_f)))
