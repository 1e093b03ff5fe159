"""The physics-free variable-order BDF stepper (VariableOrderBDF) on problems with known solutions."""

import numpy as np
import scipy.sparse as sp

from elastocap.numerics.bdf import DAEProblem, integrate, lagrange_derivative_weights, lagrange_weights, \
    lagrange_weights_many
from elastocap.numerics.ivp import Event


class Linear(DAEProblem):
    """y' = A y + b(t) written as R = gdot - A y - b with g = y."""

    def __init__(self, A, b):
        self.A = sp.csr_matrix(A)
        self.b = b

    def g(self, t, y):
        return y.copy()

    def g_jacobian(self, t, y):
        return sp.identity(y.size, format="csr")

    def residual(self, t, y, gdot):
        return gdot - self.A @ y - self.b(t)

    def jacobians(self, t, y, gdot):
        return -self.A, sp.identity(y.size, format="csr")


class ProtheroRobinson(DAEProblem):
    """Stiff y' = lam (y - sin t) + cos t, solution sin t (lam = -1e6)."""

    lam = -1e6

    def g(self, t, y):
        return y.copy()

    def g_jacobian(self, t, y):
        return sp.identity(1, format="csr")

    def residual(self, t, y, gdot):
        return gdot - self.lam * (y - np.sin(t)) - np.cos(t)

    def jacobians(self, t, y, gdot):
        return sp.csr_matrix([[-self.lam]]), sp.identity(1, format="csr")


class Conservative(DAEProblem):
    """Index-1 DAE with a nonlinear conserved quantity: d/dt (y0 y1) = -y0 y1, 0 = y1 - exp(-t/2) ... y0 y1 = e^-t."""

    def g(self, t, y):
        return np.array([y[0] * y[1]])

    def g_jacobian(self, t, y):
        return sp.csr_matrix([[y[1], y[0]]])

    def residual(self, t, y, gdot):
        return np.array([gdot[0] + y[0] * y[1], y[1] - np.exp(-0.5 * t)])

    def jacobians(self, t, y, gdot):
        Ry = sp.csr_matrix([[y[1], y[0]], [0.0, 1.0]])
        Rg = sp.csr_matrix([[1.0], [0.0]])
        return Ry, Rg


def test_exponential_decay_accuracy_and_order():
    errors = []
    for rtol in (1e-4, 1e-6, 1e-8):
        res = integrate(Linear([[-1.0]], lambda t: 0.0), 0.0, np.array([1.0]), 5.0, rtol=rtol, atol=1e-12,
                        h0=1e-6)
        assert res.status == "t_end"
        errors.append(abs(res.y[0] - np.exp(-5.0)) / np.exp(-5.0))
    assert errors[0] < 1e-2 and errors[2] < 1e-4
    # local error ~ h^3 and global ~ h^2, so the global error scales like rtol^(2/3)
    ratio = errors[0] / errors[2]
    assert 1e4 ** (2 / 3) / 3 < ratio < 1e4 ** (2 / 3) * 3


def test_fixed_step_order_two():
    """With error control off (huge rtol, h_max fixed) the global error of BDF2 falls as h^2."""
    errs = []
    for h in (0.02, 0.01, 0.005):
        res = integrate(Linear([[0.0, 1.0], [-1.0, 0.0]], lambda t: np.zeros(2)), 0.0, np.array([0.0, 1.0]),
                        2.0, rtol=1e6, atol=1e6, h0=h, h_max=h, max_ratio=1.0)
        errs.append(abs(res.y[0] - np.sin(2.0)))
    p1 = np.log2(errs[0] / errs[1])
    p2 = np.log2(errs[1] / errs[2])
    assert 1.8 < p1 < 2.3 and 1.8 < p2 < 2.3


def test_stiff_prothero_robinson():
    res = integrate(ProtheroRobinson(), 0.0, np.array([0.0]), 10.0, rtol=1e-6, atol=1e-9, h0=1e-6)
    assert res.status == "t_end"
    assert abs(res.y[0] - np.sin(10.0)) < 1e-5
    assert res.n_steps < 2000  # an explicit method would need ~1e7 steps


def test_dae_conserved_form():
    res = integrate(Conservative(), 0.0, np.array([1.0, 1.0]), 3.0, rtol=1e-7, atol=1e-10, h0=1e-6)
    assert res.status == "t_end"
    # the algebraic row holds to the Newton tolerance relative to the magnitudes of its terms
    assert abs(res.y[1] - np.exp(-1.5)) <= 1e-10 * (abs(res.y[1]) + np.exp(-1.5))
    assert abs(res.y[0] - np.exp(-1.5)) < 1e-3 * np.exp(-1.5)


def test_event_location():
    """y = cos t reaches 0 at pi/2."""
    ev = Event(lambda t, y: y[0], direction=-1, name="zero", tol=1e-11)
    res = integrate(Linear([[0.0, 1.0], [-1.0, 0.0]], lambda t: np.zeros(2)), 0.0, np.array([1.0, 0.0]),
                    5.0, rtol=1e-8, atol=1e-11, h0=1e-5, events=[ev])
    assert res.status == "event" and res.event == "zero"
    assert abs(res.t - np.pi / 2) < 1e-5  # global integration error ~3e-6 at rtol 1e-8
    assert abs(res.y[0]) < 1e-10


def test_event_starting_on_its_zero_is_not_armed():
    """y = 1e-12 cos t starts within the tolerance (1e-9) of a falling event's zero and crosses it at pi/2 and
    3 pi/2 without leaving that band: the event is not armed and never fires (armed, it would fire at pi/2)."""
    ev = Event(lambda t, y: y[0], direction=-1, name="zero", tol=1e-9)
    res = integrate(Linear([[0.0, 1.0], [-1.0, 0.0]], lambda t: np.zeros(2)), 0.0, np.array([1e-12, 0.0]),
                    5.0, rtol=1e-8, atol=1e-11, h0=1e-5, events=[ev])
    assert res.status == "t_end" and res.event is None


def test_callback_stops_the_integration():
    seen = []

    def cb(stepper):
        seen.append(stepper.t)
        return "stop" if stepper.t > 1.0 else None

    res = integrate(Linear([[-1.0]], lambda t: 0.0), 0.0, np.array([1.0]), 5.0, rtol=1e-6, h0=1e-4, callback=cb)
    assert res.status == "stop" and res.t == seen[-1] and seen[-2] <= 1.0 < seen[-1]
    assert abs(res.y[0] - np.exp(-res.t)) < 1e-4


def test_weights_of_many_polynomials_are_the_scalar_weights_bit_for_bit():
    """The rows completed in batches take their weights from ``lagrange_weights_many``: the doubles of
    ``lagrange_weights`` and ``lagrange_derivative_weights`` at each row, for every order the stepper uses."""
    rng = np.random.default_rng(7)
    for size in range(2, 7):
        nodes = np.sort(rng.uniform(0.0, 1.0, (50, size)), axis=1)[:, ::-1] * 10.0 ** rng.uniform(-6, 3, (50, 1))
        t = nodes[:, 1] + rng.uniform(0.0, 1.0, 50) * (nodes[:, 0] - nodes[:, 1])
        W, D = lagrange_weights_many(nodes, t)
        for r in range(50):
            w = lagrange_weights(list(nodes[r]), float(t[r]))
            assert W[r].tolist() == w
            assert D[r].tolist() == lagrange_derivative_weights(list(nodes[r]), float(t[r]), w)
