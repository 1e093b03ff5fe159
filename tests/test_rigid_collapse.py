"""The exact early collapse Zm / sqrt(2 E T) = alpha(T / (k^2 E)) (paper Fig. 5): the ODE for alpha against
the closed-form parametric solution and against limits derived by hand from the ODE."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy.optimize import brentq

from elastocap import rigid
from elastocap.analysis import collapse
from elastocap.model import rigid_rise_time_hat

V0 = (math.pi / 2) ** 3


def test_ode_matches_the_exact_parametric_solution():
    tau = np.geomspace(1e-8, 1e8, 33)
    np.testing.assert_allclose(rigid.early_prefactor_ode(tau), rigid.early_prefactor(tau), rtol=1e-8)


def test_ode_keeps_the_shape_and_order_of_its_argument():
    tau = np.array([[4.0, 1.0], [0.5, 4.0]])          # unsorted, with a repeated value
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


# --- a run against the collapse -----------------------------------------------------------------------

def gravity_free_table(E, k, n=4000):
    """The gravity-free Tanner rise from the closed form (theta as parameter), Zm = k E zeta, T = k^2 E tau."""
    theta = np.linspace(math.pi / 2 - 1e-9, 0.02, n)
    zeta, tau = rigid.gravity_free_rise(theta)
    return k * k * E * tau, k * E * zeta


def table(T, zm, source="solver"):
    return pd.DataFrame({"T": T, "zm": zm, "dzm_dT": np.nan, "regime": "I", "source": source})


def test_early_prefactor_time_is_where_the_closed_form_gives_that_alpha():
    def alpha_of_theta(th):
        zeta, tau = rigid.gravity_free_rise(th)
        return zeta / math.sqrt(2 * tau)
    theta = brentq(lambda th: alpha_of_theta(th) - 0.65, 0.05, 1.5, xtol=1e-15)
    assert rigid.early_prefactor_time(0.65) == pytest.approx(float(rigid.gravity_free_rise(theta)[1]), rel=1e-9)
    assert round(rigid.early_prefactor_time(0.65), 4) == 0.3731      # the README quotes 0.373
    with pytest.raises(ValueError):
        rigid.early_prefactor_time(1.0)


def test_departure_by_bending_from_a_manufactured_run():
    """Zm = (gravity-free rise) (1 - a (T/T1)^2) leaves the collapse by tol at T1 sqrt(tol / a), below it,
    and with B = 0 the whole departure is the bending part."""
    E, k, a, T1, tol = 11.4, 0.0126, 0.05, 2e-2, 0.05
    T, zr = gravity_free_table(E, k)
    keep = T < 0.1
    T, zr = T[keep], zr[keep]
    run = table(T, zr * (1 - a * (T / T1) ** 2), source=np.where(T < 1e-4, "analytic", "solver"))
    m = collapse.departure_from_collapse(run, E, 0.0, k, tol=tol)
    assert m.ok and m.value == pytest.approx(T1 * math.sqrt(tol / a), rel=1e-4)
    d = m.details
    assert d["direction"] == "below" and d["cause"] == "bending"
    assert d["collapse_time"] == pytest.approx(m.value / (k * k * E), rel=1e-12)
    assert d["E_zm"] == pytest.approx(E * d["zm"]) and d["B_zm"] == 0.0
    assert abs(d["gravity"]) < 1e-6 and d["bending"] == pytest.approx(-tol, rel=1e-3)


def test_departure_by_gravity_of_the_classical_rise():
    """k = 0 (alpha = 1): the rise of paper eq. 4.3, That = -Zhat - ln(1 - Zhat), leaves Zm = sqrt(2 E T)
    where Zhat / sqrt(2 That) = 1 - tol, solved here on the closed form; the cause is gravity."""
    E, B, tol = 4.0, 1.5, 0.02
    zhat = np.concatenate((np.geomspace(1e-6, 0.3, 3000), [0.5]))
    that = rigid_rise_time_hat(zhat)
    run = table(that / (E * B**2), zhat / B)
    z_dep = brentq(lambda z: z / math.sqrt(2 * rigid_rise_time_hat(z)) - (1 - tol), 1e-6, 0.3, xtol=1e-15)
    m = collapse.departure_from_collapse(run, E, B, 0.0, tol=tol)
    assert m.value == pytest.approx(rigid_rise_time_hat(z_dep) / (E * B**2), rel=1e-5)
    d = m.details
    assert d["cause"] == "gravity" and d["direction"] == "below" and math.isinf(d["collapse_time"])
    assert d["B_zm"] == pytest.approx(z_dep, rel=1e-4)      # early on Zhat/sqrt(2 That) = 1 - Zhat/3 + ...
    assert abs(d["bending"]) < 1e-4 and d["gravity"] == pytest.approx(-tol, rel=1e-2)


def test_a_run_on_the_collapse_never_leaves_it():
    E, k = 11.4, 0.0126
    T, zm = gravity_free_table(E, k, n=500)
    m = collapse.departure_from_collapse(table(T, zm), E, 0.0, k, tol=1e-3)
    assert not m.ok and "never leaves the collapse by 0.1 %" in m.reason
    assert m.details["max_deviation"] < 1e-6


def test_the_alpha_curve_marks_the_paper_value_where_the_closed_form_gives_it():
    """The marked t' comes from the ODE's terminal event; alpha there is the closed form's (two methods)."""
    curve = collapse.alpha_curve()
    marked = curve[curve["at_paper_alpha"]]
    assert len(marked) == 1 and len(curve) == 162 and curve["t_prime"].is_monotonic_increasing
    assert abs(float(marked["alpha"].iloc[0]) - 0.65) < 1e-9
