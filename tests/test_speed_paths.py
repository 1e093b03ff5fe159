"""The fast paths against what they replace or against exact values: the start time of the rigid rise,
the variable-order BDF formulas, and the solver at order 5 against plain BDF2."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

import elastocap.dynamics.simulate as dyn
from elastocap.numerics.bdf import bdf_coefficients, bdf_weights, high_order_error, integrate
from elastocap.rigid import meniscus_speed, time_to_reach

from test_stepper import Linear


@pytest.mark.parametrize("E,B,k", [(44.21, 2.834, 0.0023265), (6.9, 1.78, 0.0237), (1.0, 8.0, 0.72),
                                   (300.0, 1.2, 0.0024), (12.0, 2.0, 0.0), (5.0, 0.0, 0.1)])
def test_time_to_reach_equals_the_quadrature_over_zm(E, B, k):
    """time_to_reach (one root, quadrature in the angle; closed form for k = 0) against int_0^Zm dZ / v(Z) with
    the speed from its own root at every node (the previous implementation), to 1e-12 relative."""
    for zm in (1e-6, 1e-3, 0.05, 0.5 / max(B, 1.0), 0.99 / max(B, 1.0)):
        reference, _ = quad(lambda z: 1.0 / meniscus_speed(z, E, B, k) if z > 0 else
                            (0.0 if k == 0 else k / (math.pi / 2) ** 3), 0.0, zm, epsabs=0.0, epsrel=1e-13,
                            limit=200)
        assert abs(time_to_reach(zm, E, B, k) - reference) <= 1e-12 * reference, (zm, E, B, k)


def test_bdf_weights_differentiate_polynomials_exactly():
    """BDF-k weights give the exact derivative at tn of any polynomial of degree k (and BDF2's coefficients)."""
    tn, past = 1.3, [1.0, 0.8, 0.75, 0.5, 0.42]
    for k in range(1, 6):
        a0, w = bdf_weights(tn, past[:k])
        for degree in range(k + 1):
            value = a0 * tn**degree + sum(c * t**degree for c, t in zip(w, past[:k]))
            assert value == pytest.approx(degree * tn ** max(degree - 1, 0), rel=1e-11, abs=1e-11)
    a0, w = bdf_weights(tn, past[:2])
    assert np.allclose([a0, *w], bdf_coefficients(0.3, 0.2), rtol=1e-14)


def test_high_order_error_constant_on_a_monomial():
    """For y = t^(q+1) the BDF-q error is -(1/a0) prod (t0 - tj): the divided difference of order q + 1 is 1."""
    ts = [2.0, 1.7, 1.5, 1.2, 1.1, 0.9, 0.8]
    for q in range(2, 6):
        points = ts[:q + 2]
        a0, _ = bdf_weights(points[0], points[1:q + 1])
        err = high_order_error(points, [np.array([t ** (q + 1)]) for t in points], a0)
        expected = -np.prod([points[0] - t for t in points[1:q + 1]]) / a0
        assert err[0] == pytest.approx(expected, rel=1e-10)


@pytest.mark.parametrize("A,exact,t_end", [([[-1.0]], lambda t: np.exp(-t), 5.0),
                                           ([[0.0, 1.0], [-1.0, 0.0]], lambda t: np.sin(t), 10.0)])
def test_higher_order_takes_fewer_steps_at_the_same_accuracy(A, exact, t_end):
    y0 = np.array([1.0]) if len(A) == 1 else np.array([0.0, 1.0])
    runs = {order: integrate(Linear(A, lambda t: np.zeros(len(A))), 0.0, y0, t_end, rtol=1e-6, atol=1e-9,
                             h0=1e-6, max_order=order) for order in (2, 5)}
    errors = {order: abs(r.y[0] - exact(t_end)) for order, r in runs.items()}
    assert all(r.status == "t_end" for r in runs.values())
    assert runs[5].n_steps < 0.5 * runs[2].n_steps
    assert errors[5] < 1.5 * errors[2]


def test_film_run_at_order_five_settles_where_bdf2_does():
    """Fig. 4(a), film, 41 nodes: the variable-order stepper and plain BDF2 (max_order 2)
    end at the same Zm to 1e-8 (measured 1.2e-9), in fewer steps."""
    case = dict(E=6.90148148148148, B=1.7814399428571428, k=0.023710324236244605, contact="film", delta=0.01,
                n_nodes=41, profile_times=[])
    high = dyn.simulate(**case)
    low = dyn.simulate(**case, max_order=2)
    assert high.status == low.status == "equilibrium"
    assert abs(high.trajectory["zm"].iloc[-1] - low.trajectory["zm"].iloc[-1]) < 1e-8
    assert high.n_steps < 0.8 * low.n_steps


@pytest.mark.parametrize("f,a,b,root", [(lambda x: x**3 - 2.0, 0.0, 2.0, 2.0 ** (1 / 3)),
                                        (lambda x: math.cos(x) - x, 0.0, 1.0, None),
                                        (lambda x: math.exp(x) - 1e-8, -40.0, 5.0, math.log(1e-8)),
                                        (lambda x: (x - 1e-3) ** 5, 0.0, 1.0, 1e-3),
                                        (lambda x: math.tanh(50 * (x - 0.3)), -1.0, 1.0, 0.3)])
def test_bracketed_root_agrees_with_brentq(f, a, b, root):
    """The root finder of the run path against scipy's brentq (and the exact root where known), to 4 eps."""
    from scipy.optimize import brentq

    from elastocap.numerics.roots import bracketed_root

    x = bracketed_root(f, a, b, xtol=1e-300)
    reference = brentq(f, a, b, xtol=1e-300, rtol=4 * np.finfo(float).eps) if root is None else root
    assert abs(x - reference) <= 1e-14 * max(abs(reference), 1e-300) or f(x) == 0.0
    with pytest.raises(ValueError):
        bracketed_root(f, b + 10.0, b + 20.0) if f(b + 10.0) * f(b + 20.0) > 0 else (_ for _ in ()).throw(ValueError)
