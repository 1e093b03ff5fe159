"""Exact static equilibria (elastocap.statics.exact) against things it did not produce: the sympy
re-derivation, the rigid-sheet closed form, scipy's collocation BVP solver on the full wet + dry problem,
CasADi collocation started from a sweep of guesses, a companion-matrix root finder, hand closed forms of
the filled state, R(s) = 1 - B s H(s) solved directly with the meniscus held, and finite differences of R."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq, newton

from helpers import static_bvp
from elastocap.statics import exact as ex
from elastocap.numerics import roots
from elastocap.statics import search
from elastocap.statics.branch import Branches


def _branches_at(E, B, **kw):
    return ex.enumerate_equilibria(np.array([E], float), np.array([B], float), **kw)


# ---------------------------------------------------------------- coefficients cannot drift

def test_hard_coded_coefficients_equal_sympy_derivation():
    from elastocap.statics import derivation

    tables = derivation.coefficient_tables()
    for name in ex.TABLES:
        num, den = ex.dense_table(name)
        ref_num, ref_den = tables[name]
        assert den == ref_den, name
        np.testing.assert_array_equal(num, ref_num, err_msg=name)


# ---------------------------------------------------------------- rigid limit

@pytest.mark.parametrize("B", [1.3, 2.0, 4.0, 9.0])
def test_rigid_limit_jurin_height_and_stable(B):
    br = _branches_at(1e-7, B)
    assert list(br.regime) == ["I"]
    np.testing.assert_allclose(br.zm[0], 1.0 / B, rtol=1e-6)
    np.testing.assert_allclose(br.h_tip[0], 1.0, atol=1e-6)
    np.testing.assert_allclose(br.dR_ds[0], -B, rtol=1e-5)  # R = 1 - B s for rigid sheets
    assert br.stable[0]


# ---------------------------------------------------------------- each branch solves the BVP

BVP_POINTS = [(7.2, 1.7), (43.9, 2.8), (192.0, 3.9), (12.45, 8.38), (600.0, 8.0), (40.0, 50.0)]


@pytest.mark.parametrize("E,B", BVP_POINTS)
def test_every_branch_solves_the_full_bvp(E, B):
    """solve_bvp at tol 1e-10 from a guess 1 % (zc 3 %) off: the exact solution is piecewise polynomial, so
    solve_bvp is far more accurate than its tolerance (observed <= 3.4e-11 in every quantity below); 1e-9
    is the level at which the same BVP matches collocation (test_collocation.py)."""
    br = _branches_at(E, B)
    assert len(br) >= 1
    for k in range(len(br)):
        regime, zm, zc = br.regime[k], br.zm[k], br.zc[k]
        sol = static_bvp(regime, E, B, zm * 1.01, zc * 1.03, tol=1e-10)
        assert sol.status == 0, sol.message
        np.testing.assert_allclose(sol.p[0], zm, rtol=0, atol=1e-9)
        if regime == "III":
            np.testing.assert_allclose(sol.p[1], zc, rtol=0, atol=1e-9)
        Z = zc + (zm - zc) * sol.x
        np.testing.assert_allclose(ex.profile(regime, E, B, zm, zc, Z), sol.y[0], rtol=0, atol=1e-9)
        np.testing.assert_allclose(ex.profile(regime, E, B, zm, zc, Z, order=3), sol.y[3], rtol=0, atol=1e-9)
        Zd = zm + (1 - zm) * sol.x
        np.testing.assert_allclose(ex.profile(regime, E, B, zm, zc, Zd), sol.y[4], rtol=0, atol=1e-9)
        if regime == "I":
            np.testing.assert_allclose(br.h_tip[k], sol.y[0, 0], rtol=0, atol=1e-9)
        elif regime == "II":
            np.testing.assert_allclose(br.tip_force[k], sol.y[3, 0], rtol=0, atol=1e-9)
            np.testing.assert_allclose(br.slope_tip[k], sol.y[1, 0], rtol=0, atol=1e-9)
        else:  # edge force = jump of H''' at Zc; H''' = 0 on the flat contact zone
            np.testing.assert_allclose(br.tip_force[k], sol.y[3, 0], rtol=1e-9)
        assert br.residual[k] < 1e-10


# ---------------------------------------------------------------- a second method, and R(s) directly

def held_meniscus_R(regime, E, B, zm, zc=0.0):
    """R = 1 - B zm H(zm) with the meniscus held at zm (no Laplace condition), and the contact edge zc.

    The shape under the hydrostatic load, solved here from the conditions of model.md section 2 (no Table 1
    formula, no polynomial of exact.py): wet H = sum_k w_k (Z - z0)^k / k! - G Z^5/120 with z0 = 0 (I, II)
    or zc (III), dry H = sum_k d_k (Z - 1)^k / k!; the regime's lower-end conditions, continuity of H to
    H''' at zm and the clamp d0 = 1, d1 = 0 are linear in (w, d). In III the ninth condition H''(zc) = 0
    fixes zc, found by the secant method from the given zc.
    """
    G = B * E

    def wet_row(Z, z0, j):  # d^j/dZ^j of the wet basis and of the particular part, at Z
        return ([(Z - z0) ** (k - j) / math.factorial(k - j) if k >= j else 0.0 for k in range(4)],
                -G * math.factorial(5) / math.factorial(5 - j) * Z ** (5 - j) / 120)

    def solve(z0, lower):
        A, b = [], []
        for j in lower:  # H^(j)(z0) = 0
            row, part = wet_row(z0, z0, j)
            A.append(row + [0.0] * 4)
            b.append(-part)
        for j in range(4):  # H^(j) continuous at zm
            row, part = wet_row(zm, z0, j)
            dry = [(zm - 1.0) ** (k - j) / math.factorial(k - j) if k >= j else 0.0 for k in range(4)]
            A.append(row + [-v for v in dry])
            b.append(-part)
        A += [[0.0] * 4 + [1.0, 0.0, 0.0, 0.0], [0.0] * 4 + [0.0, 1.0, 0.0, 0.0]]
        b += [1.0, 0.0]
        w = np.linalg.solve(np.array(A), np.array(b))
        return w, lambda Z, j=0: float(np.dot(wet_row(Z, z0, j)[0], w[:4]) + wet_row(Z, z0, j)[1])

    if regime == "III":
        zc = newton(lambda c: solve(c, [0, 1])[1](c, 2), zc, tol=1e-15, maxiter=100)
        _, H = solve(zc, [0, 1])
    else:
        _, H = solve(0.0, {"I": [2, 3], "II": [0, 2]}[regime])
    return 1.0 - B * zm * H(zm), zc


# The paper's examples, and points with several branches found on the grid (I+I+II, II+II+III, I+I+II+II+III)
SWEEP_POINTS = [(7.2, 1.7), (12.0, 1.9), (192.0, 3.9), (43.9, 2.8), (0.5, 1.3), (12.74275, 10.0),
                (12.45, 8.38), (47.0, 20.0), (40.0, 50.0)]


@pytest.mark.parametrize("E,B", SWEEP_POINTS)
def test_branches_are_what_collocation_finds_alone_and_stable_where_R_falls(E, B):
    """The enumeration's branches are the ones collocation finds alone, by Newton from a sweep of guesses
    (not from the exact roots), and a branch is stable exactly when R = 1 - B zm H(zm), computed directly
    with the meniscus held at zm - h and zm + h, goes from + to -."""
    br = _branches_at(E, B)
    sweep = search.collocation_branches(E, B, n_guess=24)
    assert list(br.regime) == list(sweep.regime)
    # the agreement tolerances of the map (config statics.agreement), which the grid holds to
    np.testing.assert_allclose(br.zm, sweep.zm, rtol=0, atol=1e-10)
    np.testing.assert_allclose(br.zc, sweep.zc, rtol=0, atol=1e-9)
    # collocation's own stability (two more solves at B (1 -+ 1e-4), fixed G) against the exact slope: the
    # verdict on every branch, the slope to 1e-4 (3.6e-5 measured at (12.45, 8.38), near a fold)
    assert [bool(s) for s in sweep.stable] == [bool(s) for s in br.stable]
    np.testing.assert_allclose(sweep.dR_ds, br.dR_ds, rtol=1e-4, atol=0)
    h = 1e-6  # far below the spacing of the roots here (> 1e-2), far above rounding (|dR/ds| h > 1e-7)
    for k in range(len(br)):
        regime, zm, zc = str(br.regime[k]), br.zm[k], br.zc[k]
        R0, zc0 = held_meniscus_R(regime, E, B, zm, zc)
        assert abs(R0) < 1e-12 and abs(zc0 - zc) < 1e-12  # the held shape at zm is the equilibrium
        below, _ = held_meniscus_R(regime, E, B, zm - h, zc)
        above, _ = held_meniscus_R(regime, E, B, zm + h, zc)
        assert below * above < 0, (regime, zm)
        assert bool(br.stable[k]) == (below > 0 > above), (regime, zm)


# ---------------------------------------------------------------- I / II boundary

@pytest.mark.parametrize("B", [1.5, 3.0])
def test_I_II_boundary_is_continuous(B):
    def tip_force(E):
        br = _branches_at(E, B, allow_tensile=True)
        f = br.tip_force[br.regime == "II"]
        assert len(f) == 1
        return f[0]

    E_star = brentq(tip_force, 2.0, 60.0, xtol=1e-12)
    below, above = _branches_at(E_star * (1 - 1e-6), B), _branches_at(E_star * (1 + 1e-6), B)
    h_tip = below.h_tip[below.regime == "I"]
    assert len(h_tip) == 1 and 0 < h_tip[0] < 1e-4
    assert "I" not in above.regime
    force = above.tip_force[above.regime == "II"]
    assert len(force) == 1 and 0 <= force[0] < 1e-4
    np.testing.assert_allclose(below.zm[below.regime == "I"], above.zm[above.regime == "II"], atol=1e-5)


# ---------------------------------------------------------------- filled

@pytest.mark.parametrize("E,B,shape", [(1e-3, 0.5, "I"), (5.0, 0.9, "I"), (100.0, 0.5, "II"),
                                       (500.0, 0.5, "III")])
def test_filled_below_unit_bond_number(E, B, shape):
    # at s = 1 the wet region is the whole sheet: I is admissible for G < 30 (H(0) = 1 - G/30), II for
    # 30 <= G <= 180 (H'''(0) = G/10 - 3 >= 0, H'(0) = 3/2 - G/120 >= 0), III beyond (hand closed forms).
    br = _branches_at(E, B)
    assert list(br.regime) == ["filled"]
    assert list(br.shape_regime) == [shape]
    assert br.zm[0] == 1.0 and br.stable[0]
    if shape == "I":
        np.testing.assert_allclose(br.h_tip[0], 1 - B * E / 30, rtol=1e-12)
    if shape == "II":
        np.testing.assert_allclose(br.tip_force[0], B * E / 10 - 3, rtol=1e-12)


def test_no_filled_state_above_unit_bond_number():
    br = ex.enumerate_equilibria(np.array([1e-3, 10.0, 300.0]), np.array([1.01, 1.2, 1.5]))
    assert "filled" not in br.regime
    assert set(br.point) == {0, 1, 2}


# ---------------------------------------------------------------- root finding is complete

def test_bracketed_roots_match_companion_eigenvalues():
    rng = np.random.default_rng(1)
    E = 10 ** rng.uniform(-1, 3, 3000)
    B = 10 ** rng.uniform(0, 1, 3000)
    for regime in ("I", "II"):
        coefs = ex._equilibrium_coefficients(regime, B * E, B)
        r1, x1 = roots.bracketed_roots_in(coefs, 0.0, 1.0)
        r2, x2 = roots.companion_roots_in(coefs, 0.0, 1.0)
        np.testing.assert_array_equal(r1, r2)
        np.testing.assert_allclose(x1, x2, atol=1e-10)


def test_regime_III_roots_independent_of_mesh():
    rng = np.random.default_rng(2)
    E = 10 ** rng.uniform(1, 3, 1500)
    B = 10 ** rng.uniform(0, 1, 1500)
    coarse = ex._regime_III_candidates(E, B, mesh_size=(90, 90))
    fine = ex._regime_III_candidates(E, B, mesh_size=(400, 400))
    np.testing.assert_array_equal(coarse[0], fine[0])
    np.testing.assert_allclose(coarse[1], fine[1], atol=1e-9)
    np.testing.assert_allclose(coarse[2], fine[2], atol=1e-9)


# ---------------------------------------------------------------- stability slope

@pytest.mark.parametrize("E,B", [(7.2, 1.7), (43.9, 2.8), (192.0, 3.9), (12.45, 8.38)])
def test_dR_ds_matches_finite_difference_of_quasi_static_shape(E, B):
    br = _branches_at(E, B)
    h = 1e-6
    for k in range(len(br)):
        regime, s, zc = br.regime[k], br.zm[k], br.zc[k]
        R = []
        for sk in (s - h, s + h):
            if regime == "III":
                shape = ex.shape_at("III", E, B, sk)
                c = shape.zc[np.argmin(np.abs(shape.zc - zc))]
            else:
                c = 0.0
            R.append(1.0 - B * sk * ex.profile(regime, E, B, sk, c, sk))
        np.testing.assert_allclose(br.dR_ds[k], (R[1] - R[0]) / (2 * h), rtol=1e-5, atol=1e-6)
        shape = ex.shape_at(regime, E, B, s)
        j = np.argmin(np.abs(shape.zc - zc))
        assert shape.admissible[j]
        np.testing.assert_allclose(shape.R[j], 0.0, atol=1e-10)


# ---------------------------------------------------------------- per-point counts and conventions

def test_per_point_counts_of_a_hand_built_record():
    regime = np.array(["I", "I", "II", "II", "III", "filled", "filled"])
    br = Branches(point=np.array([0, 0, 0, 2, 2, 3, 3]), E=np.ones(7), B=np.ones(7), regime=regime,
                  zm=np.zeros(7), zc=np.zeros(7), h_tip=np.zeros(7), tip_force=np.zeros(7),
                  slope_tip=np.zeros(7), dR_ds=np.zeros(7),
                  stable=np.array([True, False, True, True, True, True, True]), residual=np.zeros(7),
                  shape_regime=np.array(["I", "I", "II", "II", "III", "I", "II"]))
    m = br.per_point(5)
    np.testing.assert_array_equal(m["has_I"], [True, False, False, False, False])
    np.testing.assert_array_equal(m["has_II"], [True, False, True, False, False])
    np.testing.assert_array_equal(m["has_III"], [False, False, True, False, False])
    np.testing.assert_array_equal(m["filled"], [False, False, False, True, False])
    np.testing.assert_array_equal(m["n_branches"], [3, 0, 2, 2, 0])
    np.testing.assert_array_equal(m["n_stable"], [2, 0, 2, 2, 0])
    from elastocap.statics.branch import combinations
    np.testing.assert_array_equal(combinations(br.point[::-1], regime[::-1], 5),
                                  ["I+I+II", "none", "II+III", "filled+filled", "none"])


def test_tensile_convention_changes_regime_II_only():
    # a tensile edge force makes H < 0 next to Zc (module docstring), so regime III is the same under both
    rng = np.random.default_rng(4)
    E, B = 10 ** rng.uniform(0, 3, 3000), 10 ** rng.uniform(0, 1, 3000)
    br, tensile = ex.enumerate_equilibria(E, B), ex.enumerate_equilibria(E, B, allow_tensile=True)
    assert np.all(br.tip_force[br.regime != "I"] >= 0)
    assert np.any(tensile.tip_force[tensile.regime == "II"] < 0)
    for regime in ("I", "III"):
        np.testing.assert_array_equal(tensile.zm[tensile.regime == regime], br.zm[br.regime == regime])
        np.testing.assert_array_equal(tensile.point[tensile.regime == regime], br.point[br.regime == regime])


@pytest.mark.parametrize("regime,E,B,zm,zc", [("III", 192.0, 3.9, 0.66, 0.28)])
def test_fourth_derivative_of_the_profile_is_the_load(regime, E, B, zm, zc):
    # the plate equation: H'''' = -G Z on the wet part, 0 on the dry part and on the contact zone. Only III:
    # in I and II the wet quintic's load coefficient is set to -G/120 directly, so there it holds by construction
    Z = np.linspace(0.0, 1.0, 101)
    wet = (Z >= zc) & (Z <= zm)
    np.testing.assert_allclose(ex.profile(regime, E, B, zm, zc, Z, order=4), np.where(wet, -B * E * Z, 0.0),
                               rtol=1e-12, atol=1e-12)


def test_rejects_bad_input():
    with pytest.raises(ValueError):
        ex.enumerate_equilibria(np.array([1.0, 2.0]), np.array([1.0]))
    with pytest.raises(ValueError):
        ex.enumerate_equilibria(np.array([-1.0]), np.array([2.0]))


def test_stable_minus_unstable_count_is_one_everywhere():
    # With the compressive convention the admissible quasi-static shapes form one path from s = 0
    # (R = 1) to the clamp (R = 1 - B) through I -> II -> III, so roots of R alternate in stability and
    # #stable - #unstable = 1 at every point; a missed or spurious root breaks this parity.
    rng = np.random.default_rng(3)
    E = 10 ** rng.uniform(-1, 4, 20000)
    B = 10 ** rng.uniform(0, 2, 20000)
    m = ex.enumerate_equilibria(E, B).per_point(len(E))
    np.testing.assert_array_equal(2 * m["n_stable"] - m["n_branches"], 1)
