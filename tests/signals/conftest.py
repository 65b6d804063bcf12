"""Closed forms shared by the signal tests."""

import numpy as np
import pytest
from scipy.integrate import quad


@pytest.fixture(scope="session")
def spline_noise_gain():
    """Mean variance gain of cubic B-spline interpolation of unit white noise, at uniformly
    spread fractional positions: integral of the squared cardinal spline phi, by Parseval
    (1/2 pi) int |Phi(w)|^2 dw with Phi(w) = sinc^4(w / 2 pi) / ((2 + cos w) / 3)
    (Unser 1999, the cubic B-spline over its interpolation prefilter). About 0.874."""

    def integrand(w):
        return (np.sinc(w / (2 * np.pi)) ** 4 / ((2 + np.cos(w)) / 3)) ** 2

    return 2 * quad(integrand, 0, np.inf, limit=500)[0] / (2 * np.pi)
