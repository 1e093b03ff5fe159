"""The CasADi collocation statics checked against things it did not produce.

References: the rigid limit, a closed form for regime I derived by hand below, scipy's solve_bvp on the
same BVP (all three regimes), the observed order of convergence of the film problem, and the sharp limit
of the film problem.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from helpers import static_bvp
from elastocap.statics import collocation as col


# ---------------------------------------------------------------- independent references

def regime_one_closed_form(E, B, s_guess):
    """Regime I by hand. Wet: H = a0 + a1 Z - G Z^5/120 (H''(0) = H'''(0) = 0), so H''(s) = -G s^3/6,
    H'''(s) = -G s^2/2. Dry: the cubic Taylor series at s; the clamp with L = 1 - s gives
    H'(s) = G s^3 L/6 + G s^2 L^2/4 and H(s) = 1 - H'(s) L + G s^3 L^2/12 + G s^2 L^3/12.
    Laplace B s H(s) = 1 is then one equation in s."""
    G = B * E

    def parts(s):
        L = 1 - s
        dH = G * s**3 * L / 6 + G * s**2 * L**2 / 4
        H = 1 - dH * L + G * s**3 * L**2 / 12 + G * s**2 * L**3 / 12
        return H, dH

    f = lambda s: B * s * parts(s)[0] - 1
    grid = np.linspace(1e-3, 1 - 1e-3, 2001)
    vals = np.array([f(s) for s in grid])
    roots = [brentq(f, a, b, xtol=1e-15, rtol=1e-15)
             for a, b, fa, fb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]) if fa * fb < 0]
    s = min(roots, key=lambda r: abs(r - s_guess))
    H, dH = parts(s)
    a1 = dH + G * s**4 / 24
    a0 = H - a1 * s + G * s**5 / 120
    return s, a0, a1, (lambda Z: np.where(Z <= s, a0 + a1 * Z - G * Z**5 / 120, np.nan))


def solve_bvp_reference(regime, E, B, s_guess, zc_guess=0.0):
    """The same BVP with scipy's solve_bvp (helpers.static_bvp, tol 1e-10, bc_tol 1e-12): zm, zc and the tip
    values."""
    sol = static_bvp(regime, E, B, s_guess, zc_guess, n=41, bc_tol=1e-12)
    assert sol.success, sol.message
    s, a = sol.p[0], (sol.p[1] if regime == "III" else 0.0)
    return dict(zm=s, zc=a, h_tip=sol.sol(0.0)[0], slope_tip=sol.sol(0.0)[1], tip_force=sol.sol(0.0)[3])


# ---------------------------------------------------------------- (1) rigid limit

@pytest.mark.parametrize("B", [1.5, 2.0, 4.0, 10.0])
def test_rigid_limit(B):
    E = np.array([1e-3, 1e-6, 1e-9])
    r = col.polish("I", E, B, 0.9 / B, 0.0)
    assert np.all(r.converged)
    dz = np.abs(r.zm - 1 / B)
    assert dz[-1] < 1e-8
    assert np.all(dz[1:] < 1e-2 * dz[:-1])  # deviation O(E)
    assert np.all(np.abs(r.h_tip - 1) < E)
    assert abs(r.h_tip[-1] - 1) < 1e-9


# ---------------------------------------------------------------- (2) closed form and solve_bvp

@pytest.mark.parametrize("E,B,s_guess", [(5.0, 2.0, 0.5), (7.2, 1.7, 0.6), (0.5, 1.2, 0.8), (20.0, 2.0, 0.6),
                                         (2.0, 8.0, 0.13)])
@pytest.mark.parametrize("n_nodes", [2, 4])
def test_regime_one_matches_closed_form(E, B, s_guess, n_nodes):
    s, a0, a1, H = regime_one_closed_form(E, B, s_guess)
    r = col.polish("I", [E], [B], [s_guess], [0.0], n_nodes=n_nodes)
    assert r.converged[0] and r.status[0] == "ok"
    assert abs(r.zm[0] - s) < 1e-12
    assert abs(r.h_tip[0] - a0) < 1e-12
    assert abs(r.slope_tip[0] - a1) < 1e-11
    assert abs(r.tip_force[0]) < 1e-9
    Z = np.linspace(0, s, 23)
    np.testing.assert_allclose(col.profile(r, Z, branch=0), H(Z), atol=1e-12)


def test_profile_is_continuous_and_clamped():
    r = col.polish("II", [20.0], [2.0], [0.62], [0.0])
    s = r.zm[0]
    eps = 1e-7
    below, above, top = col.profile(r, [s - eps, s + eps, 1.0], branch=0)
    assert abs(below - above) < 1e-5
    assert top == pytest.approx(1.0, abs=1e-13)
    h_slope = (col.profile(r, [1.0], branch=0) - col.profile(r, [1 - 1e-6], branch=0))[0] / 1e-6
    assert abs(h_slope) < 1e-5


@pytest.mark.parametrize("regime,E,B,s_guess,zc_guess", [
    ("I", 5.0, 2.0, 0.55, 0.0),
    ("I", 12.0, 1.9, 0.6, 0.0),
    ("II", 12.0, 1.9, 0.62, 0.0),
    ("II", 20.0, 2.0, 0.62, 0.0),
    ("III", 192.0, 3.9, 0.64, 0.27),
    ("III", 100.0, 3.0, 0.63, 0.08),
])
def test_agrees_with_solve_bvp(regime, E, B, s_guess, zc_guess):
    ref = solve_bvp_reference(regime, E, B, s_guess, zc_guess)
    r = col.polish(regime, [E], [B], [s_guess * 1.03], [zc_guess * 1.05])
    assert r.converged[0]
    # the exact solution is piecewise polynomial, so solve_bvp (tol 1e-10) is itself far more accurate
    # than its tolerance here; 1e-9 keeps a margin above its stated tolerance
    assert abs(r.zm[0] - ref["zm"]) < 1e-9
    if regime == "III":
        assert abs(r.zc[0] - ref["zc"]) < 1e-9
    for key in ("h_tip", "slope_tip", "tip_force"):
        assert getattr(r, key)[0] == pytest.approx(ref[key], abs=1e-8 * max(1.0, abs(ref[key])))


def test_polish_exact_for_every_node_count():
    # the sharp solution is a quintic: node count changes nothing beyond rounding
    runs = [col.polish("III", [192.0], [3.9], [0.66], [0.28], n_nodes=n) for n in (2, 4, 8, 16)]
    zm = np.array([r.zm[0] for r in runs])
    zc = np.array([r.zc[0] for r in runs])
    assert np.ptp(zm) < 1e-13 and np.ptp(zc) < 1e-13


# ---------------------------------------------------------------- (4) failures stay local

def test_bad_guess_in_batch_fails_alone():
    E = np.array([5.0, 5.0, 7.2, 20.0, 5.0])
    B = np.array([2.0, 2.0, 1.7, 2.0, 2.0])
    zm = np.array([0.5, 1.0, 0.6, 0.6, np.nan])  # s = 1: empty dry region; NaN: no guess at all
    r = col.polish("II", E, B, zm, 0.0)
    good = np.array([True, False, True, True, False])
    np.testing.assert_array_equal(r.converged, good)
    assert list(r.status[~good]) == ["invalid_guess", "invalid_guess"]
    assert np.all(np.isnan(r.zm[~good]))
    assert np.all(r.status[good] == "ok")
    alone = col.polish("II", E[good], B[good], zm[good], 0.0)
    np.testing.assert_array_equal(r.zm[good], alone.zm)


def test_regime_three_domain_violation_is_reported():
    # a Zc guess above s cannot give a coalesced zone inside the wet region
    r = col.polish("III", [192.0, 192.0], [3.9, 3.9], [0.66, 0.3], [0.28, 0.6])
    assert r.converged[0] and not r.converged[1]
    assert r.status[1] == "invalid_guess"


DIVERGENCE_REASONS = {"max_iter", "nonfinite"}
"""How a Newton iteration that does not converge is reported: out of iterations, or its iterates overflowed first.
Which of the two comes first from a given far guess depends on the rounding of the machine's BLAS kernel (at 8
nodes: "nonfinite" with OpenBLAS's Sandybridge, Nehalem or Prescott kernels, "max_iter" with Haswell or Zen)."""


def assert_divergence_reported(r, i):
    """Point `i` of `r` is not converged, and its status is a divergence whose reason its own numbers show."""
    assert not r.converged[i] and r.status[i] in DIVERGENCE_REASONS, (r.status[i], r.residual[i])
    if r.status[i] == "nonfinite":
        unknowns = np.concatenate([r.q_wet[i], r.c_wet[i], r.c_dry[i], [r.zm[i], r.zc[i]]])
        assert not (np.isfinite(r.residual[i]) and np.all(np.isfinite(unknowns)))
    else:
        assert np.isfinite(r.residual[i]) and r.residual[i] > 1e-11
        assert r.iterations[i] == col.MAX_ITER


def test_newton_divergence_inside_batch_is_reported():
    """A far guess between two good ones in one batch: that point is not converged and is reported with a
    divergence status whose reason its numbers bear out, and its neighbours converge to the root the good guess
    reaches on its own."""
    alone = {n: col.polish("III", 192.0, 3.9, 0.66, 0.28, n_nodes=n) for n in (4, 8)}
    for n_nodes in (4, 8):
        r = col.polish("III", np.full(3, 192.0), 3.9, [0.66, 0.3, 0.66], [0.28, 0.29, 0.28], n_nodes=n_nodes)
        np.testing.assert_array_equal(r.converged, [True, False, True])
        assert r.status[0] == r.status[2] == "ok"
        assert_divergence_reported(r, 1)
        assert alone[n_nodes].converged[0] and np.all(r.residual[[0, 2]] <= 1e-11)
        np.testing.assert_allclose(r.zm[[0, 2]], alone[n_nodes].zm[0], rtol=1e-12, atol=0)
        np.testing.assert_allclose(r.zc[[0, 2]], alone[n_nodes].zc[0], rtol=1e-12, atol=0)
    assert_divergence_reported(col.polish("III", 192.0, 3.9, 0.3, 0.29, n_nodes=4), 0)


def test_far_guesses_fail_visibly_or_land_on_a_true_root():
    # far guesses (near the clamp, near the bath): each is either reported as failed or has converged to a
    # root of the hand closed form (today all four converge to the one regime-I root at (5, 2))
    zm = np.array([0.55, 0.999999, 0.02, 0.6])
    r = col.polish("I", np.full(4, 5.0), 2.0, zm, 0.0)
    assert r.converged[0] and r.converged[3]
    for i in range(4):
        assert r.converged[i] == (r.status[i] == "ok")
        if r.converged[i]:
            s = regime_one_closed_form(5.0, 2.0, r.zm[i])[0]
            assert r.residual[i] <= 1e-11 and abs(r.zm[i] - s) < 1e-12
        else:
            assert r.status[i] in {"residual", "max_iter", "nonfinite", "out_of_domain", "evaluation_error"}


# ---------------------------------------------------------------- (3) film: spectral convergence

def test_film_converges_geometrically_with_nodes():
    E, B, delta = 20.0, 2.0, 0.1
    ref = col.solve_film_continued([E], [B], [delta], [E], n_nodes=64)
    assert ref.converged[0]
    ns = np.array([12, 16, 20, 24, 28])
    err = np.array([abs(col.solve_film_continued([E], [B], [delta], [E], n_nodes=n).zm[0] - ref.zm[0])
                    for n in ns])
    assert np.all(np.diff(err) < 0)
    rate = np.polyfit(ns, np.log(err), 1)[0]
    assert rate < -0.35  # observed about -0.55 per node for this case
    assert err[-1] < 1e-8


# ---------------------------------------------------------------- (5) film versus sharp statics

def test_film_tends_to_open_sharp_solution():
    E, B = 5.0, 2.0
    sharp = col.polish("I", [E], [B], [0.55], [0.0])
    deltas = np.array([0.1, 0.03, 0.01, 0.003])
    film = col.solve_film(np.full(4, E), B, deltas, E, 0.55, n_nodes=24)
    assert np.all(film.converged)
    dz = np.abs(film.zm - sharp.zm[0])
    assert np.all(np.diff(dz) < 0)
    assert dz[-1] < 1e-7
    order = np.polyfit(np.log(deltas), np.log(dz), 1)[0]
    assert 2.5 < order < 3.5  # the attractive (delta/H)^3 tail acting on an open gap
    np.testing.assert_allclose(film.h_tip[-1], sharp.h_tip[0], atol=1e-7)


def test_film_keeps_a_gap_of_order_delta_where_sharp_statics_touch():
    E, B = 20.0, 2.0
    sharp_open = col.polish("I", [E], [B], [0.65], [0.0])
    assert sharp_open.converged[0] and sharp_open.h_tip[0] < 0  # regime I would interpenetrate
    sharp_touch = col.polish("II", [E], [B], [0.62], [0.0])
    deltas = np.array([0.03, 0.01, 0.003])
    film = col.solve_film_continued(np.full(3, E), B, deltas, E, n_nodes=48)
    assert np.all(film.converged)
    Z = np.linspace(0, 1, 2001)
    h_min = np.nanmin(col.profile(film, Z), axis=1)
    assert np.all((h_min > 0.2 * deltas) & (h_min < 2 * deltas))
    dz = np.abs(film.zm - sharp_touch.zm[0])
    assert np.all(np.diff(dz) < 0)  # approaches the tip-contact equilibrium
    assert dz[-1] < 1e-3


def test_film_cold_start_failure_is_reported():
    # from a cold start Newton crosses the film singularity for a touching case: a status, no exception,
    # and the open case in the same batch is unaffected
    r = col.solve_film([20.0, 5.0], [2.0, 2.0], [0.01, 0.01], [20.0, 5.0], [0.64, 0.55], n_nodes=32)
    assert not r.converged[0]
    assert r.status[0] in {"nonpositive_gap", "max_iter", "residual", "nonfinite", "out_of_domain"}
    assert r.converged[1]
    alone = col.solve_film([5.0], [2.0], [0.01], [5.0], [0.55], n_nodes=32)
    assert r.zm[1] == alone.zm[0]


def test_threads_do_not_change_results():
    rng = np.random.default_rng(3)
    E, B = rng.uniform(0.5, 8, 50), rng.uniform(1.5, 5, 50)
    one = col.polish("I", E, B, np.minimum(1 / B, 0.95), 0.0, threads=1)
    two = col.polish("I", E, B, np.minimum(1 / B, 0.95), 0.0, threads=2)
    np.testing.assert_array_equal(one.zm, two.zm)
    np.testing.assert_array_equal(one.status, two.status)


def test_disjoining_pressure_is_the_formula_written_out():
    """Pi(H) = A[(delta/H)^9 - (delta/H)^3] (model.md), evaluated here by hand, its zero at H = delta, its
    sign on either side; and the identity Pi(H; delta, A) = Pi(1; delta/H, A) that collocation.py uses."""
    from elastocap.model import disjoining_pressure

    delta, A = 0.01, 20.0
    H = np.array([0.003, 0.007, 0.01, 0.0125, 0.05, 0.7])
    by_hand = np.array([A * ((delta / h) ** 9 - (delta / h) ** 3) for h in H.tolist()])
    np.testing.assert_allclose(disjoining_pressure(H, delta, A), by_hand, rtol=1e-14, atol=0)
    assert disjoining_pressure(delta, delta, A) == 0.0
    assert disjoining_pressure(0.5 * delta, delta, A) == pytest.approx(A * (2**9 - 2**3), rel=1e-14)
    assert disjoining_pressure(2 * delta, delta, A) == pytest.approx(A * (2**-9 - 2**-3), rel=1e-14)
    np.testing.assert_allclose(disjoining_pressure(1.0, delta / H, A), by_hand, rtol=1e-14, atol=0)
