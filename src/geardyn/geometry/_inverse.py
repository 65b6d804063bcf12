"""Fast exact inversion y -> x of a flank segment given parametrically as p -> (x(p), y(p)).

The stiffness integrals ask for the half thickness x(y) at tens of thousands of points per gear,
so the inversion must be both exact and cheap. The table is uniform in y (the cell index is an
O(1) floor, no binary search); on it the segment parameter p(y) is a cubic Hermite interpolant
with the exact slopes dp/dy = 1/y'(p) (error ~h^4, about 1e-12 relative for 1025 nodes), and one
Newton step on the segment's own parameter, applied to x to first order, brings the result to
rounding error: x + x'(p) (y - y(p)) / y'(p).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Segment = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]


class UniformInverse:
    """y -> (x, p) for one monotone segment ``p -> (x, y, dx/dp, dy/dp)`` on [p_start, p_end].

    Parameters
    ----------
    segment : callable
        Vectorised ``p -> (x, y, dx/dp, dy/dp)``; y must be strictly monotone on the range.
    p_start, p_end : float
        Parameter range, ordered so that y(p_start) < y(p_end).
    nodes : int
        Table nodes, uniform in y.
    """

    def __init__(self, segment: Segment, p_start: float, p_end: float, nodes: int = 1025):
        self._segment = segment
        p_fine = np.linspace(p_start, p_end, 8 * nodes)
        y_fine = segment(p_fine)[1]
        self.y_start, self.y_end = float(y_fine[0]), float(y_fine[-1])
        y_nodes = np.linspace(self.y_start, self.y_end, nodes)
        p = np.interp(y_nodes, y_fine, p_fine)
        low, high = min(p_start, p_end), max(p_start, p_end)
        for _ in range(4):  # Newton to machine precision on the nodes
            _, y, _, dy = segment(p)
            p = np.clip(p - (y - y_nodes) / dy, low, high)
        p[0], p[-1] = p_start, p_end
        self._step = (self.y_end - self.y_start) / (nodes - 1)
        slope = self._step / segment(p)[3]  # dp/dy, scaled to one cell
        # cubic Hermite per cell in Horner form: p = c0 + u (c1 + u (c2 + u c3)), u in [0, 1]
        p0, p1, m0, m1 = p[:-1], p[1:], slope[:-1], slope[1:]
        self._coef = np.stack([p0, m0, 3 * (p1 - p0) - 2 * m0 - m1, 2 * (p0 - p1) + m0 + m1])

    def __call__(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return (x, p) at ``y`` (inside [y_start, y_end], not checked here)."""
        t = (y - self.y_start) / self._step
        k = np.clip(t.astype(np.intp), 0, self._coef.shape[1] - 1)
        u = t - k
        c0, c1, c2, c3 = self._coef[:, k]
        p = c0 + u * (c1 + u * (c2 + u * c3))
        x, y_p, dx, dy = self._segment(p)
        dp = (y - y_p) / dy
        return x + dx * dp, p + dp
