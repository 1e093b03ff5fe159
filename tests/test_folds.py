"""Folds, cusps and the I + I + II coexistence boundary (elastocap.statics.folds) against things folds.py
did not produce: the sympy equilibrium polynomials of derivation.py evaluated in 50-digit arithmetic, the
independent fold parametrisations and the exact-arithmetic enumeration of tests/independent_statics.py,
and the branch counts of elastocap.statics.exact on both sides of every curve."""

import mpmath
import numpy as np
import pytest
import sympy as sp

import independent_statics as independent
from elastocap.statics import derivation as d
from elastocap.statics import exact, folds

FOLD_TOL = 1e-10
"""The accuracy required of a fold: |p| and |dp/ds| at the fold, and its zm."""
SIDE = 1e-6
"""Relative step in E (or B) to either side of a curve at which the branch counts are compared."""
README_LOWEST_B = 6.728228
"""The lowest B of I + I + II coexistence as the README states it (docs/results.md section 6.1), replacing
"B >~ 6.9"; quoted to 7 digits."""

B_ROWS = [7.5, 9.5, 10.0]


def _p(regime):
    H = d.regime_I()["H_s"] if regime == "I" else d.regime_II()["H_s"]
    return sp.lambdify((d.s, d.G, d.B), [d.B * d.s * H - 1, sp.diff(d.B * d.s * H, d.s),
                                         sp.diff(d.B * d.s * H, d.s, 2)], "mpmath")


def _residuals(regime, zm, E, B):
    with mpmath.workdps(50):
        vals = _p(regime)(mpmath.mpf(zm), mpmath.mpf(B) * mpmath.mpf(E), mpmath.mpf(B))
        return [float(abs(v)) for v in vals]


@pytest.fixture(scope="module")
def table():
    return folds.fold_table(B_ROWS)


def test_every_fold_solves_the_equation_and_its_derivative(table):
    assert set(table["regime"]) == {"I", "II"} and len(table) == 2 * 3 + 2 * 2
    for row in table.itertuples():
        p, dp, d2p = _residuals(row.regime, row.zm, row.E, row.B)
        assert p < FOLD_TOL and dp < FOLD_TOL, row
        assert d2p > 1e-3  # a simple fold, not a cusp: the pair exchanges stability
        assert row.stability_change


def test_folds_lie_on_the_independent_fold_parametrisation(table):
    for row in table.itertuples():
        (E, B), = independent.fold_points_I_II(row.regime, [row.zm])
        assert abs(B - row.B) < 1e-9 * row.B and abs(E - row.E) < 1e-9 * row.E


def _near(branches, regime, zm, width=0.05):
    sel = (np.asarray(branches["regime"]) == regime) & (np.abs(np.asarray(branches["zm"]) - zm) < width)
    return sel


@pytest.mark.parametrize("B", B_ROWS)
def test_branch_counts_change_by_the_pair_across_each_fold(table, B):
    """At E_fold (1 -+ 1e-6) the independent enumeration has two more branches of the regime near zm_fold
    on the side pair_side names when the fold is admissible, and the same count otherwise; the stable one of
    the pair is the one stable_branch names; exact.enumerate_equilibria agrees."""
    for row in table[table["B"] == B].itertuples():
        counts, stable_upper = {}, None
        for side, sign in (("E<E_fold", -1), ("E>E_fold", 1)):
            E = row.E * (1 + sign * SIDE)
            ref = independent.equilibria(E, B)
            reg = [r for r in ref if r["regime"] == row.regime]
            near = [r for r in reg if abs(r["zm"] - row.zm) < 0.05]
            counts[side] = len(reg)
            br = exact.enumerate_equilibria(np.array([E]), np.array([B]))
            assert int((br.regime == row.regime).sum()) == len(reg)
            if side == row.pair_side and row.admissible:
                assert len(near) == 2, (row, side, ref)
                stable_upper = near[1]["stable"]
                assert near[0]["stable"] != near[1]["stable"]
        other = "E>E_fold" if row.pair_side == "E<E_fold" else "E<E_fold"
        assert counts[row.pair_side] - counts[other] == (2 if row.admissible else 0), row
        if row.admissible:
            assert stable_upper == (row.stable_branch == "upper")


def test_cusps_are_triple_roots_and_fold_curves_begin_there():
    for regime in ("I", "II"):
        (cusp,) = folds.cusps(regime).itertuples()
        assert max(_residuals(regime, cusp.zm, cusp.E, cusp.B)) < FOLD_TOL
        assert len(folds.folds_at(regime, cusp.B * (1 - SIDE))) == 0
        two = folds.folds_at(regime, cusp.B * (1 + SIDE))
        assert len(two) == 2 and np.allclose(two["E"], cusp.E, rtol=1e-3)
    (cusp,) = folds.cusps("I").itertuples()
    assert abs(cusp.B - 6.72375308642) < 1e-10 and abs(cusp.E - 12.0083329625) < 1e-9


def test_regime_III_fold_curve_against_the_jacobian_bisection():
    """independent.fold_points_III finds the zeros of the Jacobian of (log G, log B) along zm at fixed zc."""
    zc = np.geomspace(1e-3, 0.03, 4)
    ref = independent.fold_points_III(zc)
    curve = folds.fold_curve_III(zc)
    main = curve[curve["zm"] > curve["zc"] + 1e-3].sort_values(["zc", "zm"])  # its zm grid starts at zc + 1e-3
    assert len(ref) == len(main) >= 3
    np.testing.assert_allclose(main["E"], [r[0] for r in ref], rtol=1e-8)
    np.testing.assert_allclose(main["B"], [r[1] for r in ref], rtol=1e-8)
    start = folds.III_fold_start()
    assert start["B"] > 600 and np.all(curve["B"] > start["B"])
    f = folds.folds_III_at(2000.0)
    assert len(f) >= 1
    three = d.regime_III()
    eqs = sp.Matrix([three["P1"] / 360, three["P2"] / 360])
    jac = eqs.jacobian([d.c, d.s])
    with mpmath.workdps(50):
        for row in f.itertuples():  # P1 = P2 = 0 and the Jacobian of (P1, P2) in (zc, zm) singular
            at = {d.c: mpmath.mpf(row.zc), d.s: mpmath.mpf(row.zm), d.B: 2000, d.G: 2000 * mpmath.mpf(row.E)}
            assert max(abs(sp.N(e.subs(at), 30)) for e in eqs) < 1e-8, row
            scale = max(abs(sp.N(v.subs(at), 30)) for v in jac)
            assert abs(sp.N(jac.det().subs(at), 30)) < 1e-8 * scale**2, row
    assert np.all(folds.fold_table([1.0, 10.0])["regime"] != "III")


def test_regime_III_fold_factor_rederived():
    three = d.regime_III()
    p = sp.cancel((three["P1"] + 360) / d.G)
    u = sp.cancel(three["P2"].coeff(d.B) / d.G)
    c, s = d.c, d.s
    D = (1 - c) * (sp.diff(p, c) * sp.diff(u, s) - sp.diff(p, s) * sp.diff(u, c)) - 2 * sp.diff(p, s) * u
    F1 = sum(v * c**i * s**j for (i, j), v in folds.III_FOLD_COFACTOR.items())
    F2 = sum(v * c**i * s**j for (i, j), v in folds.III_FOLD.items())
    assert sp.expand(D + 5 * (s - c) ** 5 * F1 * F2) == 0
    cc, ss = np.meshgrid(np.linspace(0, 1, 201), np.linspace(0, 1, 201))
    f1 = sp.lambdify((c, s), F1)(cc, ss)
    assert np.all(f1[ss > cc] > 0)


def _coexist(ref):
    return sum(r["regime"] == "I" for r in ref) >= 2 and any(r["regime"] == "II" for r in ref)


@pytest.fixture(scope="module")
def lowest():
    return folds.lowest_coexistence_B((6.72, 6.8), xtol=1e-9)


def test_lowest_coexistence_B_bisected_and_solved_agree(lowest):
    assert abs(lowest["B"] - lowest["B_bisected"]) < 1e-8 * lowest["B"]
    assert lowest["hi_edge"] == "fold_I" and "edge_h_tip" in lowest["lo_edge"]
    (cusp,) = folds.cusps("I").itertuples()
    assert cusp.B < lowest["B"]


def test_readme_coexistence_statement_against_the_independent_enumeration(lowest):
    """The README's coexistence statement, now its lowest B, at the quoted figure; independent
    enumeration: coexistence just above it (inside the exact interval), none just below (across the whole
    wedge of three I roots between the two I folds), and the old "B >~ 6.9" contradicted at B = 6.8."""
    assert abs(lowest["B"] - README_LOWEST_B) < 5e-7
    above = folds.coexistence_at(lowest["B"] * (1 + SIDE))
    assert len(above) == 1
    E_mid = 0.5 * (above["E_lo"][0] + above["E_hi"][0])
    assert _coexist(independent.equilibria(E_mid, lowest["B"] * (1 + SIDE)))
    B_below = lowest["B"] * (1 - SIDE)
    assert len(folds.coexistence_at(B_below)) == 0
    wedge = folds.folds_at("I", B_below)["E"].to_numpy()
    for E in np.linspace(wedge.min(), wedge.max(), 9)[1:-1]:
        assert not _coexist(independent.equilibria(E, B_below)), E
    assert _coexist(independent.equilibria(11.99, 6.8))


@pytest.mark.parametrize("B", [7.5, 10.0])
def test_coexistence_boundary_counts_change_across_each_edge(B):
    (row,) = folds.coexistence_at(B).itertuples()
    for E, kind in ((row.E_lo, row.lo_edge), (row.E_hi, row.hi_edge)):
        inside = _coexist(independent.equilibria(E * (1 + SIDE), B)) if E == row.E_lo else \
            _coexist(independent.equilibria(E * (1 - SIDE), B))
        outside = _coexist(independent.equilibria(E * (1 - SIDE), B)) if E == row.E_lo else \
            _coexist(independent.equilibria(E * (1 + SIDE), B))
        assert inside and not outside, (B, E, kind)


def test_fold_table_contract(table):
    assert list(table.columns[:7]) == ["B", "E", "zm", "zc", "regime", "admissible", "stability_change"]
    assert table["B"].is_monotonic_increasing


@pytest.fixture(scope="module")
def diagram():
    from elastocap.statics.branch_diagram import branch_diagram

    return branch_diagram([2.0, 7.5], (1.0, 300.0), n_zm=401)


def test_branch_diagram_admissible_points_are_the_enumerated_branches(diagram):
    """Each admissible diagram point is an equilibrium of exact.enumerate_equilibria at its (E, B), with
    the same stability; each inadmissible one is not among its branches."""
    rng = np.random.default_rng(16)
    pick = diagram.iloc[np.sort(rng.choice(len(diagram), 120, replace=False))]
    br = exact.enumerate_equilibria(pick["E"].to_numpy(), pick["B"].to_numpy())
    for i, row in enumerate(pick.itertuples()):
        sel = (br.point == i) & (br.regime == row.regime) & (np.abs(br.zm - row.zm) < 1e-8)
        assert sel.sum() == (1 if row.admissible else 0), row
        if row.admissible:
            assert bool(br.stable[sel][0]) == row.stable, row


def test_branch_diagram_figure_and_fig2_overlay_draw(tmp_path, diagram):
    import pandas as pd

    from elastocap.plotting.branch_diagrams import branch_diagrams
    from elastocap.plotting.figures import fig2_regime_map
    from elastocap.statics.conventions import Convention, regime_map

    table = folds.fold_table([2.0, 7.5])
    dyn = pd.DataFrame({"E": [5.0, 12.0], "B": [2.1, 7.0], "final_regime": ["I", "II"], "zm_end": [0.5, 0.3],
                        "h_tip_end": [0.6, 0.0], "run_status": ["equilibrium", "max_steps"]})
    caption = branch_diagrams(diagram, table, tmp_path / "bd", dynamic_map=dyn, formats=("png",))
    assert (tmp_path / "bd.png").stat().st_size > 0
    assert "row B = 2.1" in caption and "row B = 7" in caption and "2 folds" in caption
    E, B = np.meshgrid(np.geomspace(1, 100, 12), np.geomspace(1, 10, 8))
    m = regime_map(E.ravel(), B.ravel(), Convention())
    points = pd.DataFrame({"kind": ["cusp"], "E": [12.0], "B": [6.72]})
    fig2_regime_map(m, tmp_path / "fig2", fold_curves=folds.curves(n=201), fold_points=points, formats=("png",))
    assert (tmp_path / "fig2.png").stat().st_size > 0


@pytest.mark.parametrize("dB", [1e-6, 1e-5, 1e-4])
def test_enumeration_has_the_three_I_roots_next_to_the_cusp(dB):
    """Within 1e-3 of the cusp in B the three regime-I roots share one cell of the bracketing grid of
    exact.py (spread < 0.01); the enumeration splits such a cell at both extrema of p
    (roots._split_two_extrema) and finds all three, as the independent exact count does."""
    (cusp,) = folds.cusps("I").itertuples()
    B = cusp.B * (1 + dB)
    E = float(folds.folds_at("I", B)["E"].mean())
    ref = independent.equilibria(E, B)
    assert [r["regime"] for r in ref] == ["I"] * 3
    br = exact.enumerate_equilibria(np.array([E]), np.array([B]))
    assert independent.mismatches(np.array([E]), np.array([B]), br, [ref], zm_tol=1e-9, zc_tol=1e-9) == []


def test_the_map_grid_points_of_coexistence_are_those_inside_the_exact_intervals():
    """On the default 400 x 300 grid's rows above the cusp, a point has I + I + II in the enumeration iff
    its E lies in the exact interval at its B: 178 points, the README's count, the first at B = 7.126."""
    Eg, Bg = np.geomspace(0.1, 1000.0, 400), np.geomspace(1.0, 10.0, 300)
    rows = Bg[Bg > 6.72]
    E, B = np.meshgrid(Eg, rows)
    br = exact.branches_I_II(E.ravel(), B.ravel())
    n_I = np.bincount(br.point[br.regime == "I"], minlength=E.size)
    n_II = np.bincount(br.point[br.regime == "II"], minlength=E.size)
    found = ((n_I >= 2) & (n_II >= 1)).reshape(E.shape)
    exact_inside = np.zeros_like(found)
    for i, b in enumerate(rows):
        for r in folds.coexistence_at(b).itertuples():
            exact_inside[i] |= (Eg > r.E_lo) & (Eg < r.E_hi)
    assert np.array_equal(found, exact_inside)
    assert found.sum() == 178
    assert abs(rows[np.flatnonzero(found.any(axis=1))[0]] - 7.126) < 1e-3
