"""Trajectory measures and the rigid-sheet rise, checked on closed forms and synthetic trajectories."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy.integrate import quad

from helpers import classical_zhat
from elastocap.analysis import crossover as xo, measures as ms, measures_row as mr, primitives as pr
from elastocap import rigid
from elastocap.model import rigid_rise_time_hat, tanner_angle


def trajectory(T, zm, regime="I", speed=None):
    data = {"T": T, "zm": zm, "regime": regime, "status": "ok"}
    if speed is not None:
        data["dzm_dT"] = speed
    return pd.DataFrame(data)


# --- rigid-sheet rise -------------------------------------------------------------------------------

@pytest.mark.parametrize("E,B", [(2.0, 1.7), (0.05, 4.0), (11.4, 2.0)])
def test_rigid_rise_k0_matches_eq_4_3(E, B):
    T = np.concatenate(([0.0], np.geomspace(1e-9, 25.0, 120) / (E * B**2)))
    zm = rigid.rigid_rise(E, B, 0.0, T)
    np.testing.assert_allclose(zm, classical_zhat(T * E * B**2) / B, rtol=0, atol=1e-8)


def test_rigid_rise_fills_when_bond_below_one():
    E, B = 1.0, 0.6
    t_fill = rigid_rise_time_hat(B) / (E * B**2)
    T = np.array([0.3, 0.9, 0.999, 1.01, 3.0]) * t_fill
    zm = rigid.rigid_rise(E, B, 0.0, T)
    np.testing.assert_allclose(zm[:3], classical_zhat(T[:3] * E * B**2) / B, atol=1e-8)
    np.testing.assert_array_equal(zm[3:], 1.0)


def parametric_rise_with_tanner(theta, K):
    """Exact parametric rigid rise with Tanner's law in hat variables (K = k E B), not using rigid.py:
    theta^3 = K (cos theta / Zhat - 1) gives Zhat(theta) = K cos theta / (K + theta^3) and
    dThat = dZhat / (cos theta / Zhat - 1) = K dZhat / theta^3."""
    zhat = lambda th: K * math.cos(th) / (K + th**3)
    dzhat = lambda th: -K * (math.sin(th) * (K + th**3) + 3 * th**2 * math.cos(th)) / (K + th**3) ** 2
    that = quad(lambda th: -K * dzhat(th) / th**3, theta, math.pi / 2, epsabs=0, epsrel=1e-13, limit=200)[0]
    return zhat(theta), that


@pytest.mark.parametrize("E,B,k", [(11.4, 2.0, 0.0126), (43.9, 2.8, 0.0023), (1.0, 1.5, 0.5)])
def test_rigid_rise_with_tanner_matches_parametric_quadrature(E, B, k):
    thetas = np.linspace(0.02, 1.55, 25)
    ref = np.array([parametric_rise_with_tanner(th, k * E * B) for th in thetas])
    T = ref[:, 1] / (E * B**2)
    np.testing.assert_allclose(rigid.rigid_rise(E, B, k, T), ref[:, 0] / B, rtol=1e-8, atol=1e-10)


def test_meniscus_speed_satisfies_tanner_law():
    E, B, k = 11.4, 2.0, 0.0126
    for zm in (1e-6, 1e-3, 0.1, 0.4, 0.499):
        v = rigid.meniscus_speed(zm, E, B, k)
        theta = tanner_angle(v, k)
        assert 0 < theta < math.pi / 2
        # the residual is measured on the scale E/zm of the speed's sensitivity to theta
        assert abs(v - (E * math.cos(theta) / zm - E * B)) < 1e-14 * E / zm + 1e-12 * v


def test_start_from_initial_height_is_a_time_shift():
    E, B, zm0 = 3.0, 1.8, 1e-3
    T = np.geomspace(1e-6, 3.0, 40)
    shift = rigid_rise_time_hat(B * zm0) / (E * B**2)
    np.testing.assert_allclose(rigid.rigid_rise(E, B, 0.0, T, zm0=zm0),
                               classical_zhat((T + shift) * E * B**2) / B, atol=1e-8)


def test_gravity_free_closed_form_matches_quadrature_and_ode():
    k, E = 0.0126, 11.4
    thetas = np.array([0.3, 0.6, 0.9, 1.2, 1.5])
    zeta, tau = rigid.gravity_free_rise(thetas)
    integrand = lambda p: math.sin(p) / p**6 + 3 * math.cos(p) / p**7
    tau_quad = [quad(integrand, th, math.pi / 2, epsabs=0, epsrel=1e-13)[0] for th in thetas]
    np.testing.assert_allclose(tau, tau_quad, rtol=1e-10)
    np.testing.assert_allclose(zeta, np.cos(thetas) / thetas**3, rtol=1e-15)
    inside = k * E * zeta < 1
    zm = rigid.rigid_rise(E, 0.0, k, tau[inside] * k**2 * E)
    np.testing.assert_allclose(zm, k * E * zeta[inside], rtol=1e-8)


def test_early_prefactor_asymptotes():
    small = np.array([1e-6, 1e-5])
    np.testing.assert_allclose(rigid.early_prefactor(small) ** 2, (math.pi / 2) ** 6 * small / 2, rtol=1e-3)
    # alpha^2 = 1 - (3/4)(2 tau)^(-1/3) + O(tau^(-2/3)): the remainder shrinks like tau^(-2/3)
    big = np.array([1e6, 1e9])
    rem = np.abs(rigid.early_prefactor(big) ** 2 - (1 - 0.75 * (2 * big) ** (-1 / 3)))
    assert rem[0] < 1e-3 and rem[1] / rem[0] == pytest.approx(1e-2, rel=0.3)
    assert np.all(np.diff(rigid.early_prefactor(np.geomspace(1e-4, 1e4, 30))) > 0)


def test_early_law_of_rigid_rise_with_gravity():
    """Zm / sqrt(2 E T) = alpha(T / (k^2 E)) (1 - c(tau) B Zm + O(B^2)): the gravity correction is linear
    in B at fixed T, and with k = 0 it is c = 1/3 (eq. 4.3: That = Zhat^2/2 + Zhat^3/3 + ...)."""
    E, k = 11.4, 0.0126
    T = np.geomspace(1e-6, 1e-4, 5)
    alpha = rigid.early_prefactor(T / (k**2 * E))
    c = []
    for B in (0.2, 0.02):
        zm = rigid.rigid_rise(E, B, k, T)
        c.append((1 - zm / np.sqrt(2 * E * T) / alpha) / (B * zm))
    np.testing.assert_allclose(c[0], c[1], rtol=2e-3)
    assert np.all((c[1] > 0.3) & (c[1] < 1.0))
    zm = rigid.rigid_rise(E, 0.02, 0.0, T)
    np.testing.assert_allclose((1 - zm / np.sqrt(2 * E * T)) / (0.02 * zm), 1 / 3, rtol=1e-3)


# --- t* ---------------------------------------------------------------------------------------------

def classical_trajectory(E, B, that_max=40.0, n=2000):
    zhat = np.concatenate(([0.0], np.geomspace(1e-6, 0.5, n), 1.0 - np.geomspace(0.5, 1e-16, n)[1:]))
    that = rigid_rise_time_hat(zhat)
    keep = that <= that_max
    return trajectory(that[keep] / (E * B**2), zhat[keep] / B)


def test_t_star_of_classical_rise_is_3_6_tau_r():
    E, B = 0.5, 2.0
    traj = classical_trajectory(E, B)
    exact = -0.99 - math.log(0.01)
    supplied = ms.t_star(traj, zm_final=1.0 / B)
    own = ms.t_star(traj)
    for m in (supplied, own):
        assert m.ok
        assert m.value * E * B**2 == pytest.approx(exact, abs=1e-3)
        assert abs(m.value * E * B**2 - 3.6) < 0.02
    assert own.details["zm_final_source"] == "last_row"


def test_t_star_reports_why_it_fails():
    E, B = 0.5, 2.0
    unsettled = classical_trajectory(E, B, that_max=2.0)
    m = ms.t_star(unsettled)
    assert math.isnan(m.value) and "not settled" in m.reason
    m = ms.t_star(unsettled, zm_final=1.0 / B)
    assert math.isnan(m.value) and "never reaches 99 %" in m.reason
    assert ms.t_star(unsettled, zm_final=1.0 / B, fraction=0.8).ok


# --- T' ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("sign,direction", [(1, "above"), (-1, "below")])
def test_t_prime_on_synthetic_departure(sign, direction):
    E, B, T_dep = 4.0, 1.5, 0.05
    T = np.geomspace(1e-6, 0.5, 3000)
    zr = classical_zhat(T * E * B**2) / B
    zm = zr * (1 + sign * 0.05 * (T / T_dep) ** 2)
    m = xo.t_prime(trajectory(T, zm), {"E": E, "B": B, "k": 0.0})
    assert m.ok and m.details["direction"] == direction
    assert m.value == pytest.approx(T_dep, rel=1e-3)
    m10 = xo.t_prime(trajectory(T, zm), {"E": E, "B": B, "k": 0.0}, departure=0.2)
    assert m10.value == pytest.approx(2 * T_dep, rel=1e-3)


def test_t_prime_uses_the_initial_state_and_the_same_contact_law():
    E, B, k, zm0, T_dep = 11.4, 2.0, 0.0126, 1e-3, 2e-3
    T = np.concatenate(([0.0], np.geomspace(1e-7, 0.05, 2000)))
    zr = rigid.rigid_rise(E, B, k, T, zm0=zm0)
    assert zr[0] == pytest.approx(zm0, rel=1e-9)
    zm = zr * (1 - 0.05 * (T / T_dep) ** 3)
    m = xo.t_prime(trajectory(T, zm), {"E": E, "B": B, "k": k})
    assert m.value == pytest.approx(T_dep, rel=1e-3) and m.details["direction"] == "below"
    rigid_itself = xo.t_prime(trajectory(T, zr), {"E": E, "B": B, "k": k})
    assert math.isnan(rigid_itself.value) and "never departs" in rigid_itself.reason


# --- exponents and fits -----------------------------------------------------------------------------

E_FIG6 = 11.4
C1, C2 = 0.65, 0.28
T_CROSS = (C2 / C1) ** 6


def broken_law(T):
    return np.sqrt(2 * E_FIG6) * np.where(T < T_CROSS, C1 * T**0.5, C2 * T ** (1 / 3))


def jittered_times(n=600, lo=1e-6, hi=1.0, seed=1):
    rng = np.random.default_rng(seed)
    return np.sort(np.exp(rng.uniform(math.log(lo), math.log(hi), n)))


def test_broken_power_law_recovered():
    T = jittered_times()
    zm = broken_law(T)
    assert np.allclose(C1 * T_CROSS**0.5, C2 * T_CROSS ** (1 / 3))
    Tn, n = pr.local_exponent(T, zm)
    np.testing.assert_allclose(n[Tn < T_CROSS / 1.5], 0.5, atol=1e-3)
    np.testing.assert_allclose(n[Tn > T_CROSS * 1.5], 1 / 3, atol=1e-3)

    early = pr.fit_power_law(T, zm, (1e-5, T_CROSS / 2), E_FIG6)
    wedge = pr.fit_power_law(T, zm, (2 * T_CROSS, 0.5), E_FIG6)
    assert early.exponent == pytest.approx(0.5, abs=1e-3) and early.prefactor == pytest.approx(C1, abs=1e-3)
    assert wedge.exponent == pytest.approx(1 / 3, abs=1e-3) and wedge.prefactor == pytest.approx(C2, abs=1e-3)
    assert pr.crossover_time(early, wedge).value == pytest.approx(T_CROSS, rel=1e-3)
    fixed = pr.fit_power_law(T, zm, (2 * T_CROSS, 0.5), E_FIG6, exponent=1 / 3)
    assert fixed.prefactor == pytest.approx(C2, abs=1e-3)

    broken = pr.fit_broken_power_law(T, zm, E_FIG6)
    assert broken.ok
    np.testing.assert_allclose(broken.exponents, (0.5, 1 / 3), atol=1e-3)
    np.testing.assert_allclose(broken.prefactors, (C1, C2), atol=1e-3)
    assert broken.crossover == pytest.approx(T_CROSS, rel=1e-3)


def test_broken_power_law_with_small_noise():
    T = jittered_times(seed=2)
    noise = 1 + 1e-4 * np.random.default_rng(3).standard_normal(T.size)
    broken = pr.fit_broken_power_law(T, broken_law(T) * noise, E_FIG6)
    np.testing.assert_allclose(broken.exponents, (0.5, 1 / 3), atol=1e-3)
    np.testing.assert_allclose(broken.prefactors, (C1, C2), rtol=1e-3)
    assert broken.crossover == pytest.approx(T_CROSS, rel=1e-2)


def test_fit_reports_empty_window():
    T = jittered_times(n=50)
    fit = pr.fit_power_law(T, broken_law(T), (2.0, 3.0), E_FIG6)
    assert not fit.ok and math.isnan(fit.exponent) and "samples in window" in fit.reason
    assert not pr.crossover_time(fit, fit).ok


def test_local_exponent_second_order_on_nonuniform_samples():
    """n = That (1/Zhat - 1)/Zhat along eq. 4.3; the error of the finite difference falls as h^2."""
    errors = []
    for n_samples in (200, 400, 800):
        rng = np.random.default_rng(n_samples)
        x = np.sort(np.concatenate(([-6.0, 1.0], rng.uniform(-6.0, 1.0, n_samples - 2))))
        zhat = np.array([classical_zhat([10**xi])[0] for xi in x])
        that = 10**x
        Tn, n = pr.local_exponent(that, zhat)
        exact = that * (1 / zhat - 1) / zhat
        errors.append(np.max(np.abs(n - exact)[5:-5]))
    assert errors[-1] < 1e-3
    assert errors[0] / errors[-1] > 8


def test_local_exponent_from_speed_is_exact_and_skips_bad_rows():
    T = np.array([0.0, 1e-3, 1e-3, 2e-3, np.nan, 4e-3])
    zm = np.array([0.0, 0.1, 0.1, 0.2, 0.3, 0.4])
    speed = np.array([np.inf, 100.0, 100.0, 100.0, 1.0, 100.0])
    Tn, n = pr.local_exponent(T, zm, dzm_dT=speed)
    np.testing.assert_array_equal(Tn, [1e-3, 2e-3, 4e-3])
    np.testing.assert_allclose(n, 1.0)


def test_smoothed_exponent_tames_noise():
    T = jittered_times(n=2000, lo=1e-4, hi=1e-1, seed=5)
    zm = T**0.25 * (1 + 1e-4 * np.random.default_rng(6).standard_normal(T.size))
    raw = pr.local_exponent(T, zm)[1]
    smooth = pr.local_exponent(T, zm, smoothing=0.5)[1]
    assert np.std(smooth - 0.25) < 0.1 * np.std(raw - 0.25)
    assert abs(np.mean(smooth) - 0.25) < 1e-3


def test_fit_scaling_prefactor():
    E = np.array([5.0, 10.0, 20.0, 40.0])
    m = pr.fit_scaling(E, 0.25 * E**-1.5, -1.5)
    assert m.value == pytest.approx(0.25, rel=1e-12)
    assert not pr.fit_scaling([np.nan], [1.0], -1.5).ok


# --- tau_wait ---------------------------------------------------------------------------------------

def plateau_trajectory(with_final_approach=True):
    """n(ln T) piecewise linear through the knots; contact at T = 0.1; a plateau between T = 0.1 and 0.6,
    a re-acceleration, then a final approach (n -> 0); ln zm is the exact (trapezoid) integral of n."""
    knots_T = np.array([1e-4, 0.01, 0.1, 0.2, 0.5, 0.6, 1.0, 3.0, 10.0])
    knots_n = np.array([0.5, 1 / 3, 0.25, -1 / 60, -1 / 60, 0.2, 0.2, 0.0, 0.0])
    if not with_final_approach:
        knots_T, knots_n = knots_T[:7], knots_n[:7]
    x = np.unique(np.concatenate((np.linspace(np.log(knots_T[0]), np.log(knots_T[-1]), 3000),
                                  np.log(knots_T))))
    n = np.interp(x, np.log(knots_T), knots_n)
    lnz = np.concatenate(([0.0], np.cumsum(0.5 * (n[1:] + n[:-1]) * np.diff(x)))) + math.log(1e-3)
    T, zm = np.exp(x), np.exp(lnz)
    regime = np.where(T < 0.1 * (1 - 1e-12), "I", "II")
    return T, zm, n, regime


def test_tau_wait_on_synthetic_plateau():
    T, zm, n, regime = plateau_trajectory()
    # n falls linearly in ln T from 0.25 at T = 0.1 to -1/60 at 0.2: 0.05 is reached at fraction
    # (0.25 - 0.05) / (0.25 + 1/60) = 0.75; it rises from -1/60 at 0.5 to 0.2 at 0.6, reaching 0.05 at
    # fraction (0.05 + 1/60) / (0.2 + 1/60) = 4/13
    a = math.exp(math.log(0.1) + 0.75 * math.log(2.0))
    b = math.exp(math.log(0.5) + (4 / 13) * math.log(1.2))
    with_speed = ms.tau_wait(trajectory(T, zm, regime, speed=n * zm / T))
    assert with_speed.ok and with_speed.details["n_plateaux"] == 1
    assert with_speed.value == pytest.approx(b - a, rel=1e-9)
    from_differences = ms.tau_wait(trajectory(T, zm, regime))
    assert from_differences.value == pytest.approx(b - a, rel=1e-3)


def test_tau_wait_without_contact_and_unsettled():
    T, zm, n, regime = plateau_trajectory()
    none = ms.tau_wait(trajectory(T, zm, "I", speed=n * zm / T))
    assert none.value == 0.0 and "never touch" in none.note
    T, zm, n, regime = plateau_trajectory(with_final_approach=False)
    unsettled = ms.tau_wait(trajectory(T, zm, regime, speed=n * zm / T))
    assert math.isnan(unsettled.value) and "not settled" in unsettled.reason
    assert unsettled.details["lower_bound"] > 0
    no_regime = ms.tau_wait(pd.DataFrame({"T": T, "zm": zm}))
    assert math.isnan(no_regime.value) and "no regime column" in no_regime.reason


def test_t_contact():
    T, zm, n, regime = plateau_trajectory()
    assert ms.t_contact(trajectory(T, zm, regime)).value == pytest.approx(0.1, rel=1e-12)
    film = pd.DataFrame({"T": T, "zm": zm, "h_tip": np.where(T < 0.3, 0.5, 0.01)})
    assert ms.t_contact(film, contact_gap=0.02).value == pytest.approx(T[T >= 0.3][0])


# --- measures_row --------------------------------------------------------------------------------------

def test_measures_row_classical_rise():
    E, B = 0.5, 2.0
    traj = classical_trajectory(E, B)
    tau_r = 40.0
    params = {"case": "rigid", "E": E, "B": B, "k": 0.0, "tau_r": tau_r, "tau_ve": B**2 * E * tau_r,
              "length": 0.01, "h0": 1.8e-4, "fluid": "V100"}
    row = mr.measures_row(traj, params, {"t_star_fraction": 0.99, "fits": {"early": [1e-9, 1e-7]}})
    assert row["t_star_over_tau_r"] == pytest.approx(3.615, abs=1e-3)
    assert row["t_star_s"] == pytest.approx(row["t_star_over_tau_r"] * tau_r)
    assert row["t_star_reason"] == ""
    assert math.isnan(row["t_prime"]) and "never departs" in row["t_prime_reason"]
    assert row["tau_wait"] == 0.0 and math.isnan(row["t_contact"]) and row["t_contact_reason"]
    assert row["fit_early_exponent"] == pytest.approx(0.5, abs=1e-3)
    assert row["fit_early_prefactor"] == pytest.approx(1.0, abs=1e-3)
    with pytest.raises(ValueError, match="analysis.t_star_fractoin: unknown key"):
        mr.measures_row(traj, params, {"t_star_fractoin": 0.9})
    row_eq = mr.measures_row(traj, dict(params, zm_equilibrium=1 / B), {"final_value": "equilibrium"})
    assert row_eq["zm_final_source"] == "supplied"
    missing = mr.measures_row(traj, params, {"final_value": "equilibrium"})
    assert math.isnan(missing["t_star"]) and "zm_equilibrium" in missing["t_star_reason"]


def test_measures_row_has_the_same_columns_whatever_the_case_gives():
    E, B = 0.5, 2.0
    traj = classical_trajectory(E, B)
    dimensional = {"E": E, "B": B, "k": 0.0, "tau_ve": 20.0, "tau_r": 40.0}
    for params, config in (({"E": E, "B": B}, {}), (dimensional, {}), (dimensional, {"fits": {"late": [0.3, 3.0]}})):
        row = mr.measures_row(traj, params, config)
        assert list(row) == mr.row_columns(config)
    bare = mr.measures_row(traj, {"E": E, "B": B}, {"fits": {"late": [0.3, 3.0]}})
    assert math.isnan(bare["t_star_s"]) and math.isnan(bare["alpha"]) and "early" in bare["alpha_reason"]


def test_matching_equilibrium_picks_the_nearest_branch():
    eq = pd.DataFrame({"E": [12.0, 12.0, 12.0, 7.2], "B": [1.9, 1.9, 1.9, 1.7], "regime": ["I", "II", "II", "I"],
                       "zm": [0.45, 0.52, 0.60, 0.55], "stable": [True, True, False, True]})
    m = ms.matching_equilibrium(eq, 12.0, 1.9, 0.58)
    assert m.value == 0.60 and m.details["regime"] == "II" and m.details["n_candidates"] == 3
    assert ms.matching_equilibrium(eq, 12.0, 1.9, 0.58, stable_only=True).value == 0.52
    assert not ms.matching_equilibrium(eq, 100.0, 1.9, 0.5).ok


def test_measures_row_ignores_the_infinite_speed_of_the_start_row():
    E, B = 0.5, 2.0
    traj = classical_trajectory(E, B)
    zhat = traj["zm"] * B
    traj["dzm_dT"] = np.where(zhat > 0, E * B * (1 / np.where(zhat > 0, zhat, 1) - 1), np.inf)
    row = mr.measures_row(traj, {"E": E, "B": B, "k": 0.0})
    assert row["exponent_source"] == "speed" and row["t_star_reason"] == ""


def test_film_study_pairs_each_film_run_with_its_sharp_twin():
    from elastocap.analysis.film_study import film_study

    m = pd.DataFrame({"case": ["b", "b_f1", "b_f2", "c_f1"], "E": [11.4, 11.4, 11.4, 44.0], "B": [2.0] * 4,
                      "k": [0.0126, 0.0126, 0.0126, 0.003], "contact": ["sharp", "film", "film", "film"],
                      "delta": [np.nan, 1e-3, 1e-2, 1e-2], "run_status": ["equilibrium"] * 4,
                      "t_contact": [0.1, 0.2, 0.1, 0.01], "tau_wait": [np.nan] * 4, "t_star": [1.0, 2.0, 3.0, 4.0],
                      "zm_end": [0.5, 0.51, 0.52, 0.6], "final_regime": ["I"] * 4})
    T = np.linspace(0.0, 1.0, 101)
    trajectories = {"b": pd.DataFrame({"T": T, "zm": T}), "b_f1": pd.DataFrame({"T": T, "zm": T + 0.01 * T**2})}
    events = {"b_f1": pd.DataFrame({"T": [0.2, 0.3, 0.9], "kind": ["I->II", "II->III", "III->II"]}),
              "c_f1": pd.DataFrame({"T": [0.01, 5.0], "kind": ["I->III", "III->II"]})}
    out = film_study(m, trajectories, events)
    assert list(out["case"]) == ["b_f2", "b_f1", "c_f1"]
    assert list(out["sharp_case"]) == ["b", "b", ""]
    assert "no sharp run" in out["sharp_run_status"].iloc[2]
    f1 = out.set_index("case").loc["b_f1"]
    assert f1["t_coalesce"] == 0.3 and f1["zone_lifetime"] == pytest.approx(0.6)
    direct = out.set_index("case").loc["c_f1"]
    assert direct["t_coalesce"] == 0.01 and direct["zone_lifetime"] == pytest.approx(4.99)
    assert f1["dzm_half_contact"] == pytest.approx(0.01 * 0.05**2)
    assert f1["dzm_twice_contact"] == pytest.approx(0.01 * 0.2**2)


def test_delta_fits_recover_a_power_law():
    from elastocap.analysis.film_study import delta_fits

    delta = np.array([1e-2, 3e-3, 1e-3, 3e-4])
    study = pd.DataFrame({"E": 44.0, "B": 2.8, "k": 0.002, "delta": delta, "tau_wait": 0.05 * delta**-3.0,
                          "zone_lifetime": [np.nan, 1.0, 2.0, np.nan], "t_contact": 0.003})
    untouched = pd.DataFrame({"E": 5.0, "B": 2.0, "k": 0.01, "delta": delta, "tau_wait": 0.0, "zone_lifetime": np.nan,
                              "t_contact": np.nan})
    study = pd.concat([study, untouched], ignore_index=True)
    fits = delta_fits(study).set_index("quantity")
    assert fits.loc["tau_wait", "exponent"] == pytest.approx(-3.0, abs=1e-12)
    assert fits.loc["tau_wait", "prefactor"] == pytest.approx(0.05, rel=1e-10)
    assert fits.loc["zone_lifetime", "status"] == "too_few_runs"
    assert set(delta_fits(study)["E"]) == {44.0}


def test_time_to_reach_refuses_heights_the_rigid_rise_never_reaches():
    with pytest.raises(ValueError, match="never reaches"):
        rigid.time_to_reach(0.6, 1.0, 2.0, 0.01)
