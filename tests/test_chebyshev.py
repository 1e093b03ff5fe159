"""Chebyshev-Lobatto nodes, differentiation, quadrature and interpolation, checked against calculus."""

import numpy as np
import pytest

from elastocap.discretization import chebyshev as cheb


@pytest.mark.parametrize("n", [2, 3, 6, 11])
def test_nodes_ascending_endpoints_and_symmetric(n):
    x = cheb.lobatto_nodes(n)
    assert x[0] == -1.0 and x[-1] == 1.0
    assert np.all(np.diff(x) > 0)
    np.testing.assert_array_equal(x, -x[::-1])
    np.testing.assert_allclose(x, -np.cos(np.pi * np.arange(n) / (n - 1)), atol=1e-15)


@pytest.mark.parametrize("n", [4, 7, 12])
def test_derivatives_exact_on_polynomials(n):
    x = cheb.lobatto_nodes(n)
    mats = cheb.differentiation_matrices(n, 4)
    rng = np.random.default_rng(0)
    coef = rng.standard_normal(n)  # degree n-1
    p = np.polynomial.Polynomial(coef)
    for k, M in enumerate(mats):
        np.testing.assert_allclose(M @ p(x), p.deriv(k)(x), atol=1e-9 * (n ** (2 * k)))


def test_interval_derivatives_exact_on_polynomial():
    n, a, b = 9, 0.3, 0.8
    z = cheb.interval_nodes(n, a, b)
    p = np.polynomial.Polynomial([1.0, -2.0, 0.5, 3.0, 0.0, -7.0])
    mats = cheb.interval_differentiation_matrices(n, 4, a, b)
    for k, M in enumerate(mats):
        np.testing.assert_allclose(M @ p(z), p.deriv(k)(z), rtol=1e-10, atol=1e-8)


def test_spectral_convergence_of_derivative():
    errors = []
    ns = [6, 10, 14, 18]
    for n in ns:
        x = cheb.lobatto_nodes(n)
        f = np.exp(x) * np.sin(2 * x)
        df = np.exp(x) * (np.sin(2 * x) + 2 * np.cos(2 * x))
        errors.append(np.abs(cheb.differentiation_matrix(n) @ f - df).max())
    errors = np.array(errors)
    assert errors[-1] < 1e-11
    # geometric decay: each +4 nodes gains at least two decades until rounding
    assert np.all(errors[1:3] < 1e-2 * errors[0:2])


@pytest.mark.parametrize("n", [2, 3, 5, 8, 9])
def test_clenshaw_curtis_exact_on_polynomials(n):
    x = cheb.lobatto_nodes(n)
    w = cheb.clenshaw_curtis_weights(n)
    for k in range(n):
        exact = 0.0 if k % 2 else 2.0 / (k + 1)
        assert w @ x**k == pytest.approx(exact, abs=1e-14)
    assert np.all(w > 0)


def test_clenshaw_curtis_spectral_and_mapped():
    exact = np.exp(2.0) - np.exp(0.5)
    errs = [abs(cheb.interval_quadrature_weights(n, 0.5, 2.0) @ np.exp(cheb.interval_nodes(n, 0.5, 2.0))
                - exact) for n in (4, 7, 10, 13)]
    assert errs[-1] < 1e-13 * exact
    assert errs[1] < 1e-3 * errs[0]


def test_map_roundtrip():
    z = cheb.map_to_interval(cheb.lobatto_nodes(7), -2.0, 5.0)
    assert z[0] == -2.0 and z[-1] == 5.0
    np.testing.assert_allclose(cheb.map_from_interval(z, -2.0, 5.0), cheb.lobatto_nodes(7), atol=1e-15)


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
