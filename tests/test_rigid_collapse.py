"""The exact early collapse Zm / sqrt(2 E T) = alpha(T / (k^2 E)) (paper Fig. 5): the ODE for alpha against
the closed-form parametric solution and against limits derived by hand from the ODE."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from elastocap import rigid

V0 = (math.pi / 2) ** 3


def test_ode_matches_the_exact_parametric_solution():
    tau = np.geomspace(1e-8, 1e8, 33)
    np.testing.assert_allclose(rigid.early_prefactor_ode(tau), rigid.early_prefactor(tau), rtol=1e-8)


def test_ode_keeps_the_shape_and_order_of_its_argument():
    tau = np.array([[4.0, 1.0], [0.5, 2.0]])
    alpha = rigid.early_prefactor_ode(tau)
    assert alpha.shape == tau.shape
    np.testing.assert_allclose(alpha.ravel(), [rigid.early_prefactor_ode(t) for t in tau.ravel()], rtol=1e-10)
    with pytest.raises(ValueError):
        rigid.early_prefactor_ode([1.0, 0.0])


def test_small_tau_limit_and_its_first_correction():
    """Near zeta = 0, theta = pi/2 - eps with eps = zeta v0 gives v = v0 (1 - 3 (pi/2)^2 zeta), hence
    alpha^2 = (pi/2)^6 tau / 2 (1 - 3 (pi/2)^5 tau + O(tau^2))."""
    tau = np.array([1e-7, 1e-6, 1e-5])
    ratio = rigid.early_prefactor_ode(tau) ** 2 / (V0**2 * tau / 2)
    np.testing.assert_allclose(ratio - 1, -3 * (math.pi / 2) ** 5 * tau, rtol=2e-3)


def test_large_tau_limit_and_its_first_correction():
    """With x = (2 tau)^(-1/3), expanding cos(theta) = 1 - theta^2/2 + theta^4/24 in zeta v = cos(v^(1/3))
    and integrating zeta^2/2 gives alpha^2 = 1 - (3/4) x + (1/4) x^2 + O(ln(tau) / tau)."""
    tau = np.array([1e5, 1e6, 1e9])
    x = (2 * tau) ** (-1 / 3)
    ratio = (1 - rigid.early_prefactor_ode(tau) ** 2) / (0.75 * x)
    np.testing.assert_allclose(ratio - 1, -x / 3, rtol=2e-2)


def test_alpha_is_0_65_at_the_tau_of_the_parametric_solution():
    """The t' at which alpha = 0.65, located on the closed form (theta as the unknown), is where the ODE
    gives 0.65; it is 0.3731 (the issue quotes 0.373)."""
    def alpha_of_theta(th):
        zeta, tau = rigid.gravity_free_rise(th)
        return zeta / math.sqrt(2 * tau)
    theta = brentq(lambda th: alpha_of_theta(th) - 0.65, 0.05, 1.5, xtol=1e-15)
    tau = float(rigid.gravity_free_rise(theta)[1])
    assert rigid.early_prefactor_ode(tau) == pytest.approx(0.65, rel=1e-8)
    assert round(tau, 4) == 0.3731
