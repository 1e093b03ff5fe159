"""Chebyshev-Gauss-Lobatto collocation on an interval (Trefethen, Spectral Methods in MATLAB, ch. 6, 12).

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


def differentiation_matrix(n: int) -> np.ndarray:
    """First-derivative matrix D on the ascending Lobatto points: (D f)(x_i) = f'(x_i) for deg f <= n-1.

    Off-diagonal entries from the barycentric formula D_ij = (w_j/w_i)/(x_i - x_j); the diagonal by the
    negative-sum trick (rows annihilate constants), which keeps rounding errors small.
    """
    n = _check_n(n)
    x = lobatto_nodes(n)
    w = barycentric_weights(n)
    dx = x[:, None] - x[None, :]
    np.fill_diagonal(dx, 1.0)
    D = (w[None, :] / w[:, None]) / dx
    np.fill_diagonal(D, 0.0)
    np.fill_diagonal(D, -D.sum(axis=1))
    return D


def differentiation_matrices(n: int, max_order: int) -> list[np.ndarray]:
    """[I, D, D^2, ..., D^max_order] on the Lobatto points of [-1, 1]."""
    D = differentiation_matrix(n)
    out = [np.eye(n)]
    for _ in range(int(max_order)):
        out.append(out[-1] @ D)
    return out


def clenshaw_curtis_weights(n: int) -> np.ndarray:
    """Clenshaw-Curtis weights w with sum_j w_j f(x_j) = int_{-1}^{1} f dx exactly for deg f <= n-1.

    Explicit cosine-sum form (Trefethen, Spectral Methods in MATLAB, clencurt.m), in ascending node order
    (the weights are symmetric so the order does not matter).
    """
    n = _check_n(n)
    N = n - 1
    theta = np.pi * np.arange(n) / N
    w = np.zeros(n)
    v = np.ones(N - 1)
    interior = slice(1, N)
    if N % 2 == 0:
        w[0] = w[N] = 1.0 / (N**2 - 1)
        for k in range(1, N // 2):
            v -= 2.0 * np.cos(2 * k * theta[interior]) / (4 * k**2 - 1)
        v -= np.cos(N * theta[interior]) / (N**2 - 1)
    else:
        w[0] = w[N] = 1.0 / N**2
        for k in range(1, (N - 1) // 2 + 1):
            v -= 2.0 * np.cos(2 * k * theta[interior]) / (4 * k**2 - 1)
    w[interior] = 2.0 * v / N
    return w


def map_to_interval(x, a, b):
    """Affine map of x in [-1, 1] to [a, b]: a + (b - a)(x + 1)/2."""
    return a + (b - a) * (np.asarray(x, dtype=float) + 1.0) / 2.0


def map_from_interval(z, a, b):
    """Inverse of :func:`map_to_interval`: 2 (z - a)/(b - a) - 1."""
    return 2.0 * (np.asarray(z, dtype=float) - a) / (b - a) - 1.0


def interval_nodes(n: int, a: float, b: float) -> np.ndarray:
    """The n Lobatto points mapped to [a, b]."""
    return map_to_interval(lobatto_nodes(n), a, b)


def interval_differentiation_matrices(n: int, max_order: int, a: float, b: float) -> list[np.ndarray]:
    """[I, D, ..., D^max_order] for d/dz on the Lobatto points of [a, b] (chain rule: (2/(b-a))^k D^k)."""
    scale = 2.0 / (b - a)
    return [scale**k * M for k, M in enumerate(differentiation_matrices(n, max_order))]


def interval_quadrature_weights(n: int, a: float, b: float) -> np.ndarray:
    """Clenshaw-Curtis weights for int_a^b f dz on the mapped Lobatto points."""
    return 0.5 * (b - a) * clenshaw_curtis_weights(n)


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
