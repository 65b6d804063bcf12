"""Hertz, fillet-foundation and ISO 6336 factors against their published closed forms."""

import warnings

import numpy as np
import pytest

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn.stiffness.foundation import foundation_coefficients, foundation_compliance
from geardyn.stiffness.hertz import hertz_stiffness
from geardyn.stiffness.iso6336 import basic_rack_factor, single_pair_flexibility


def test_hertz_same_material_closed_form():
    # k_h = pi E W / (4 (1 - nu^2)) = pi * 206e9 * 0.02 / (4 * 0.91) = 3.5560e9 N/m
    # (Yang & Lin 1987; hand evaluation).
    assert hertz_stiffness(0.02, 206e9, 0.3) == pytest.approx(3.5560e9, rel=1e-4)


def test_hertz_general_form_and_width_array():
    # pi W / (2 [(1-nu1^2)/E1 + (1-nu2^2)/E2]) for steel on cast iron (E2 = 110 GPa, nu2 = 0.28):
    # pi 0.01 / (2 (4.41748e-12 + 8.37818e-12)) = 1.22760e9 N/m (hand evaluation).
    k = hertz_stiffness(np.array([0.01, 0.02]), 206e9, 0.3, 110e9, 0.28)
    assert k[0] == pytest.approx(1.22760e9, rel=1e-5)
    assert k[1] == pytest.approx(2 * k[0], rel=1e-14)  # linear in the contact width


def test_hertz_rejects_bad_poisson_ratio():
    with pytest.raises(GearDesignError, match=r"poisson_ratio must be in \[0, 0.5\); got 0.7"):
        hertz_stiffness(0.02, 206e9, 0.7)


def test_foundation_coefficients_reference_gear():
    # theta_f = 0.05, h_fi = 2: L* = -5.574e-5/0.0025 - 1.9986e-3*4 - 2.3015e-4*40
    # + 4.7702e-3*20 + 0.0271*2 + 6.8045 = -0.022296 - 0.0079944 - 0.009206 + 0.095404
    # + 0.0542 + 6.8045 = 6.914608 (hand evaluation of Sainsot's table 1).
    l_star, m_star, p_star, q_star = foundation_coefficients(0.05, 2.0)
    assert l_star == pytest.approx(6.914608, rel=1e-6)
    # P* = -50.952e-5/0.0025 + 0.1855*4 + 0.0538e-4*40 + 0.0533*20 + 0.2895*2 + 0.9236
    # = -0.203808 + 0.742 + 0.0002152 + 1.066 + 0.579 + 0.9236 = 3.107007
    assert p_star == pytest.approx(3.107007, rel=1e-6)


def test_foundation_compliance_formula():
    # 1/k_f = cos^2 a / (W E) [L* (u/S)^2 + M* (u/S) + P* (1 + Q* tan^2 a)], evaluated here from
    # the coefficients: checks the assembly (u_f/S_f, the tan^2 term) at two load angles.
    coef = foundation_coefficients(0.05, 2.0)
    alpha, u_f, s_f = np.array([0.1, 0.4]), np.array([3e-3, 1e-3]), 4e-3
    ratio = u_f / s_f
    expected = np.cos(alpha) ** 2 / (0.02 * 206e9) * (
        coef[0] * ratio**2 + coef[1] * ratio + coef[2] * (1 + coef[3] * np.tan(alpha) ** 2)
    )
    got = foundation_compliance(alpha, u_f, s_f, 0.02, 206e9, 0.05, 2.0)
    np.testing.assert_allclose(got, expected, rtol=1e-14)


def test_foundation_warns_once_outside_fit_range():
    # The fit of Sainsot et al. covers 0.01 <= theta_f <= 0.12 (REFERENCES section 3): one
    # vectorised call over many load points gives one warning, naming the parameter.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        foundation_compliance(np.linspace(0.1, 0.5, 50), np.full(50, 2e-3), 4e-3, 0.02, 206e9,
                              0.131, 2.0)
    relevant = [w for w in caught if issubclass(w.category, GearDesignWarning)]
    assert len(relevant) == 1
    assert "root_half_angle = 0.131 (fitted for [0.01, 0.12])" in str(relevant[0].message)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # inside the range: silent
        foundation_compliance(0.2, 2e-3, 4e-3, 0.02, 206e9, 0.05, 2.0)


def test_foundation_rejects_nonpositive_thickness():
    with pytest.raises(GearDesignError, match=r"root_thickness must be in \(0, inf\); got -1.0"):
        foundation_compliance(0.2, 2e-3, -1.0, 0.02, 206e9, 0.05, 2.0)


def test_iso_flexibility_reference_pair():
    # q' = 0.04723 + 0.15551/23 + 0.25791/84 = 0.0570617 mm um/N (ISO 6336-1 method B, x = 0).
    assert single_pair_flexibility(23, 84, 0.0, 0.0) == pytest.approx(0.0570617, rel=1e-6)


def test_iso_basic_rack_factor():
    # C_B = [1 + 0.5 (1.2 - 1.25)] [1 - 0.02 (20 - 20)] = 0.975 for ISO 53 profile A.
    assert basic_rack_factor(1.25, 20.0) == pytest.approx(0.975, rel=1e-14)
    # 25 deg, h_fP/m = 1.2: [1] [1 - 0.02 (20 - 25)] = 1.1
    assert basic_rack_factor(1.2, 25.0) == pytest.approx(1.1, rel=1e-14)
