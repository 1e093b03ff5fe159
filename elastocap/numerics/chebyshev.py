"""Chebyshev-Gauss-Lobatto points, barycentric interpolation and repeated-integration matrices on [-1, 1]
(Trefethen, Spectral Methods in MATLAB, ch. 6; Berrut & Trefethen 2004; Greengard 1991), for the integral
form of the collocation in :mod:`elastocap.statics.collocation`.

Nodes are returned in ascending order, x_j = -cos(pi j / (n-1)), j = 0..n-1, on [-1, 1], so that index 0
is the left end of the mapped interval. ``n`` is always the number of nodes (polynomial degree n-1).
"""

from __future__ import annotations

import numpy as np


def _check_n(n: int) -> int:
    n = int(n)
    if n < 2:
        raise ValueError(f"need at least 2 Chebyshev-Lobatto nodes, got {n}")
    return n


def lobatto_nodes(n: int) -> np.ndarray:
    """The n Chebyshev-Gauss-Lobatto points -cos(pi j/(n-1)) on [-1, 1], ascending.

    Computed as a sine of a symmetric argument so that the nodes are exactly antisymmetric.
    """
    n = _check_n(n)
    j = np.arange(n)
    return np.sin(np.pi * (2 * j - (n - 1)) / (2 * (n - 1)))


def barycentric_weights(n: int) -> np.ndarray:
    """Barycentric weights of the Lobatto points (Berrut & Trefethen 2004, eq. 5.4): (-1)^j, halved at the ends."""
    n = _check_n(n)
    w = (-1.0) ** np.arange(n)
    w[0] *= 0.5
    w[-1] *= 0.5
    return w


def map_from_interval(z, a, b):
    """The affine map of z in [a, b] to [-1, 1]: 2 (z - a)/(b - a) - 1."""
    return 2.0 * (np.asarray(z, dtype=float) - a) / (b - a) - 1.0


def barycentric_interpolate(values, x, n: int | None = None) -> np.ndarray:
    """Evaluate at x in [-1, 1] the interpolant through ``values`` at the Lobatto points (last axis).

    Second (true) barycentric formula with the Lobatto weights; exact at the nodes. ``values`` may carry
    leading batch axes: shape (..., n) -> (..., len(x)).
    """
    values = np.asarray(values, dtype=float)
    n = values.shape[-1] if n is None else n
    xn = lobatto_nodes(n)
    w = barycentric_weights(n)
    x = np.atleast_1d(np.asarray(x, dtype=float))
    diff = x[:, None] - xn[None, :]
    exact = diff == 0.0
    diff[exact] = 1.0
    c = w[None, :] / diff
    out = (values @ c.T) / c.sum(axis=1)
    hit_rows, hit_cols = np.nonzero(exact)
    if hit_rows.size:
        out[..., hit_rows] = values[..., hit_cols]
    return out


def interpolation_matrix(n: int, x) -> np.ndarray:
    """Matrix P with P @ f(nodes) = interpolant of f at the points x in [-1, 1] (barycentric)."""
    return barycentric_interpolate(np.eye(n), x, n).T


def integration_matrix(n: int, order: int, x=None) -> np.ndarray:
    """Repeated integration from -1: (K f)(x_i) = int_{-1}^{x_i} (x_i - t)^(order-1)/(order-1)! f(t) dt.

    f is the degree n-1 interpolant of its values at the Lobatto points; the result is exact for it
    (Gauss-Legendre quadrature of the polynomial integrand on [-1, x_i]). Rows are the points x (default:
    the nodes). ``order`` = 0 gives the interpolation matrix. Used for the integral (Greengard 1991) form of
    a high-order equation, whose matrices stay O(1) where the differentiation matrices grow like n^(2k).
    """
    n = _check_n(n)
    x = lobatto_nodes(n) if x is None else np.atleast_1d(np.asarray(x, dtype=float))
    if order == 0:
        return interpolation_matrix(n, x)
    t, w = np.polynomial.legendre.leggauss(n // 2 + order + 1)
    K = np.empty((x.size, n))
    fact = float(np.prod(np.arange(1, order)))
    for i, xi in enumerate(x):
        half = (xi + 1.0) / 2.0
        ti = -1.0 + half * (t + 1.0)
        kernel = half * w * (xi - ti) ** (order - 1) / fact
        K[i] = kernel @ interpolation_matrix(n, ti)
    return K
