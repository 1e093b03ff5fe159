"""Chebyshev-Lobatto nodes, interpolation and integration matrices, checked against calculus."""

import numpy as np
import pytest

from elastocap.numerics import chebyshev as cheb


@pytest.mark.parametrize("n", [2, 3, 6, 11])
def test_nodes_ascending_endpoints_and_symmetric(n):
    x = cheb.lobatto_nodes(n)
    assert x[0] == -1.0 and x[-1] == 1.0
    assert np.all(np.diff(x) > 0)
    np.testing.assert_array_equal(x, -x[::-1])
    np.testing.assert_allclose(x, -np.cos(np.pi * np.arange(n) / (n - 1)), atol=1e-15)


def test_map_from_interval_is_affine_onto_minus_one_one():
    z = np.array([-2.0, 1.5, 5.0, -2.0 + 7.0 * 0.3])
    np.testing.assert_allclose(cheb.map_from_interval(z, -2.0, 5.0), [-1.0, 0.0, 1.0, -0.4], atol=1e-15)


def test_barycentric_interpolation():
    n = 16
    x = cheb.lobatto_nodes(n)
    xe = np.linspace(-1, 1, 101)
    vals = np.vstack([np.sin(3 * x), x**15])
    out = cheb.barycentric_interpolate(vals, xe)
    np.testing.assert_allclose(out[0], np.sin(3 * xe), atol=1e-12)
    np.testing.assert_allclose(out[1], xe**15, atol=1e-13)
    np.testing.assert_array_equal(cheb.barycentric_interpolate(vals, x[3:5]), vals[:, 3:5])


def test_too_few_nodes():
    with pytest.raises(ValueError):
        cheb.lobatto_nodes(1)


@pytest.mark.parametrize("n", [2, 5, 10])
def test_integration_matrix_exact_on_polynomials(n):
    x = cheb.lobatto_nodes(n)
    p = np.polynomial.Polynomial(np.random.default_rng(1).standard_normal(n))
    xe = np.array([-1.0, -0.3, 0.2, 1.0])
    for order in range(5):
        q = p
        for _ in range(order):
            q = q.integ(lbnd=-1.0)
        np.testing.assert_allclose(cheb.integration_matrix(n, order) @ p(x), q(x), atol=1e-13)
        np.testing.assert_allclose(cheb.integration_matrix(n, order, xe) @ p(x), q(xe), atol=1e-13)


def test_integration_matrix_stays_bounded():
    # the point of the integral form: no n^(2k) growth
    assert np.abs(cheb.integration_matrix(64, 4)).sum(axis=1).max() < 1.0
