"""The quadrature machinery of the potential energy method on beams with closed forms."""

import numpy as np
import pytest

from geardyn.stiffness.potential_energy import (
    beam_compliance,
    gauss_grid,
    locate,
    section_integrals,
)

E, G, W = 206e9, 206e9 / 2.6, 0.02


def _integrals(breaks, half_thickness, n_gauss=8, sqrt_first=False):
    y, jac = gauss_grid(breaks, n_gauss, sqrt_first)
    x = half_thickness(y)
    area = (2 * x * W)[None]
    inertia = ((2 * x) ** 3 * W / 12)[None]
    return section_integrals(y, jac, area, inertia, breaks[0], [W])


def test_rectangular_tooth_matches_cantilever_closed_form():
    # Uniform cantilever loaded at its end, force perpendicular to the axis (alpha_1 = 0):
    # 1/k = L^3 / (3 E I) + 1.2 L / (G A)  (Timoshenko beam, REFERENCES section 3 / STYLE 6).
    half, length = 2e-3, 5e-3
    breaks = np.array([0.0, 1.3e-3, 2.9e-3, length])
    ints = _integrals(breaks, lambda y: np.full_like(y, half))
    seg, xi = locate(breaks, [length])
    b, s, a = beam_compliance(ints.at(seg, xi), np.array([length]), np.array([half]),
                              np.array([0.0]), E, G)
    inertia, area = (2 * half) ** 3 * W / 12, 2 * half * W
    assert b[0, 0] == pytest.approx(length**3 / (3 * E * inertia), rel=1e-12)
    assert s[0, 0] == pytest.approx(1.2 * length / (G * area), rel=1e-12)
    assert a[0, 0] == pytest.approx(0.0, abs=1e-30)


@pytest.mark.parametrize("d", [0.7e-3, 2.9e-3, 4.1e-3])
def test_rectangular_tooth_oblique_load_inside_a_segment(d):
    # alpha_1 != 0 and a load point inside a segment (partial-segment integral):
    # int_0^d [(d-u) cos a - h sin a]^2 du = cos^2 d^3/3 - cos sin h d^2 + sin^2 h^2 d.
    half, alpha = 2e-3, 0.3
    breaks = np.array([0.0, 1.3e-3, 2.9e-3, 5e-3])
    ints = _integrals(breaks, lambda y: np.full_like(y, half))
    seg, xi = locate(breaks, [d])
    b, s, a = beam_compliance(ints.at(seg, xi), np.array([d]), np.array([half]),
                              np.array([alpha]), E, G)
    inertia, area = (2 * half) ** 3 * W / 12, 2 * half * W
    c, sn = np.cos(alpha), np.sin(alpha)
    expected = (c**2 * d**3 / 3 - c * sn * half * d**2 + sn**2 * half**2 * d) / (E * inertia)
    assert b[0, 0] == pytest.approx(expected, rel=1e-11)
    assert s[0, 0] == pytest.approx(1.2 * c**2 * d / (G * area), rel=1e-11)
    assert a[0, 0] == pytest.approx(sn**2 * d / (E * area), rel=1e-11)


@pytest.mark.parametrize("d", [2.2e-3, 6e-3])
def test_tapered_beam_matches_closed_form(d):
    # h(u) = a0 - b0 u. With I = 2 h^3 W / 3:
    # int_0^d (d-u)^2 / h^3 du = [ln(a0/h_d) - 3/2 + 2 h_d/a0 - h_d^2/(2 a0^2)] / b0^3
    # and int_0^d du / A = ln(a0 / h_d) / (2 W b0)  (derived by v = a0 - b0 u).
    a0, b0 = 2.5e-3, 0.25
    breaks = np.linspace(0.0, 6e-3, 5)
    ints = _integrals(breaks, lambda y: a0 - b0 * y)
    seg, xi = locate(breaks, [d])
    b, s, _ = beam_compliance(ints.at(seg, xi), np.array([d]), np.array([0.0]),
                              np.array([0.0]), E, G)
    h_d = a0 - b0 * d
    bend = (np.log(a0 / h_d) - 1.5 + 2 * h_d / a0 - h_d**2 / (2 * a0**2)) / b0**3
    assert b[0, 0] == pytest.approx(3 * bend / (2 * E * W), rel=1e-9)
    assert s[0, 0] == pytest.approx(1.2 * np.log(a0 / h_d) / (2 * W * b0 * G), rel=1e-9)


def test_sqrt_substitution_integrates_a_section_opening_like_sqrt():
    # h(u) = h0 + c sqrt(u), as the fillet leaves the root: int_0^L du / h =
    # (2/c) [sqrt(L) - (h0/c) ln(1 + c sqrt(L)/h0)]  (substitution s = sqrt(u)).
    h0, c, length = 1e-3, 0.05, 1e-3  # half thickness 1.0 -> 2.6 mm, as on a fillet
    exact = 2 / c * (np.sqrt(length) - h0 / c * np.log1p(c * np.sqrt(length) / h0))
    breaks = np.array([0.0, length])

    def relative_error(sqrt_first):
        ints = _integrals(breaks, lambda y: h0 + c * np.sqrt(y), sqrt_first=sqrt_first)
        n_area = ints.cumulative[0, 3, -1]  # integral of 1/A = (1 / 2W) int du / h
        return abs(n_area * 2 * W / exact - 1)

    assert relative_error(True) < 1e-9   # smooth in tau: spectral accuracy
    assert relative_error(False) > 1e-5  # the plain rule converges only algebraically
