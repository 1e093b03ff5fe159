"""The regime map: exact enumeration against collocation and against an independent exact root count, one
row per point, failures kept, the closed form at small E, the CLI."""

import json
import subprocess
import sys

import numpy as np
import pytest

import independent_statics as independent
from conftest import subprocess_env
from helpers import assert_usage_error, rounds_to
from elastocap.statics import edge, exact, grid


def test_one_row_per_point_and_zero_disagreements():
    rng = np.random.default_rng(3)
    E = np.exp(rng.uniform(np.log(0.1), np.log(1000), 400))
    B = np.exp(rng.uniform(0, np.log(10), 400))
    points = np.arange(1000, 1400)
    equilibria, regime_map = grid.solve_points(points, E, B)
    assert regime_map["point"].tolist() == points.tolist()
    assert (regime_map["n_branches"] == equilibria.groupby("point").size().reindex(points, fill_value=0).values).all()
    assert (equilibria["status"] == "ok").all()
    # README: max |dzm| 8.7e-13, max |dzc| 6.4e-13 on the default grid (status "ok" only needs 1e-10, 1e-9)
    assert equilibria["dzm"].max() <= 8.7e-13 and equilibria["dzc"].max() <= 6.4e-13
    assert set(regime_map["status"]) <= {"ok", "no_equilibrium"}


@pytest.mark.parametrize("regime", ["I", "II", "III"])
def test_collocation_finds_the_exact_root_from_a_perturbed_guess(regime):
    """The map's verification starts Newton from the exact root; here collocation starts 5 % low in zm (10 %
    in zc) and must find the root itself, to the README's agreement level (8.7e-13 in zm, 6.4e-13 in zc)."""
    from elastocap.statics import collocation

    E, B = _random_points(60, 3)
    br = exact.enumerate_equilibria(E, B)
    sel = np.flatnonzero(br.regime == regime)
    assert sel.size >= 10
    res = collocation.polish(regime, br.E[sel], br.B[sel], 0.95 * br.zm[sel], 0.9 * br.zc[sel])
    assert (np.asarray(res.status) == "ok").all()
    assert np.abs(res.zm - br.zm[sel]).max() <= 8.7e-13 and np.abs(res.zc - br.zc[sel]).max() <= 6.4e-13


# ---------------------------------------------------------------- completeness, against an independent count

# Tolerances of the comparison: the map's own agreement tolerance for zm (config statics.agreement); the
# largest difference observed on these points is 5e-12 in zm and zc.
ROOT_TOL = 1e-10


def _random_points(n, seed):
    rng = np.random.default_rng(seed)
    return np.exp(rng.uniform(np.log(0.1), np.log(1000), n)), np.exp(rng.uniform(0, np.log(10), n))


def _near(folds, offsets):
    """Points at relative distances ``offsets`` in E on both sides of each fold (E, B)."""
    return [(e * (1 + sign * dl), b) for e, b in folds for dl in offsets for sign in (-1, 1)]


@pytest.fixture(scope="module")
def count_points():
    """200 random points of the Fig. 2 domain, and points next to folds where two roots merge: of I and II
    (E within 1e-4 and 1e-8 of the fold, the roots then 1e-2 to 1e-4 apart) and of III (E within 1e-2; the
    III folds lie at B > 600, outside the Fig. 2 domain, and the map (zc, zm) -> (G, B) has none inside
    it). With the independent enumeration at each."""
    E, B = _random_points(200, 12)
    folds = (independent.fold_points_I_II("I", np.linspace(0.05, 0.95, 19))
             + independent.fold_points_I_II("II", np.linspace(0.05, 0.95, 19)))
    near = _near(folds, (1e-4, 1e-8)) + _near(independent.fold_points_III(np.geomspace(1e-3, 0.03, 5)), (1e-2,))
    E = np.concatenate([E, [p[0] for p in near]])
    B = np.concatenate([B, [p[1] for p in near]])
    return E, B, [independent.equilibria(e, b) for e, b in zip(E, B)]


def test_enumeration_has_every_root_of_an_independent_exact_count(count_points):
    """Not started from the exact roots: sympy isolates every real root in (0, 1) of each regime's
    polynomial (of the resultant in III) in exact arithmetic, however close two roots are."""
    E, B, expected = count_points
    assert sum(len(r) for r in expected) > len(E)  # many points have several branches
    assert sum(len(r) >= 3 for r in expected[200:]) > 20  # the near-fold points have their root pairs
    assert independent.mismatches(E, B, exact.enumerate_equilibria(E, B), expected, zm_tol=ROOT_TOL,
                                  zc_tol=ROOT_TOL) == []


def test_the_count_check_detects_a_dropped_root_an_extra_one_and_a_wrong_stability(count_points):
    E, B, expected = count_points
    pick = [i for i in range(200, len(E)) if len(expected[i]) >= 3][:3]
    E, B, expected = E[pick], B[pick], [expected[i] for i in pick]
    br = exact.enumerate_equilibria(E, B)
    assert independent.mismatches(E, B, br, expected, zm_tol=ROOT_TOL, zc_tol=ROOT_TOL) == []
    k = np.flatnonzero(br.point == 1)[1]  # one root of a close pair near a fold
    dropped = br.take(np.delete(np.arange(len(br)), k))
    assert len(independent.mismatches(E, B, dropped, expected)) == 1
    extra = br.concatenate([br, br.take([k])]).sorted()
    assert len(independent.mismatches(E, B, extra, expected)) == 1
    moved = br.take(np.arange(len(br)))
    moved.zm = moved.zm + np.where(np.arange(len(br)) == k, 1e-9, 0.0)
    assert len(independent.mismatches(E, B, moved, expected, zm_tol=ROOT_TOL)) == 1
    flipped = br.take(np.arange(len(br)))
    flipped.stable = flipped.stable ^ (np.arange(len(br)) == k)
    assert len(independent.mismatches(E, B, flipped, expected)) == 1


@pytest.mark.xfail(strict=True, reason="known: two regime III roots closer than the triangle mesh near a fold "
                   "(within 1e-4 in E of the folds at B > 600) are merged or missed (exact.py docstring)")
def test_enumeration_resolves_regime_III_root_pairs_next_to_a_fold():
    folds = independent.fold_points_III(np.geomspace(1e-3, 0.03, 3))
    E = np.array([e * (1 + 1e-4) for e, _ in folds])
    B = np.array([b for _, b in folds])
    expected = [independent.equilibria(e, b) for e, b in zip(E, B)]
    assert all(sum(r["regime"] == "III" for r in ref) == 2 for ref in expected)
    assert independent.mismatches(E, B, exact.enumerate_equilibria(E, B), expected) == []


def test_multi_branch_points_are_all_kept():
    # across the I+I+II band at B = 10 (E = 11.3 to 13.5): every branch of the independent count is a
    # verified map row
    E, B = np.geomspace(10, 16, 40), np.full(40, 10.0)
    equilibria, regime_map = grid.solve_points(np.arange(40), E, B)
    expected = [independent.equilibria(e, b) for e, b in zip(E, B)]
    assert sum(len(r) == 3 for r in expected) >= 10
    np.testing.assert_array_equal(regime_map["n_branches"], [len(r) for r in expected])
    assert list(regime_map["combination"]) == ["+".join(b["regime"] for b in r) for r in expected]
    assert (equilibria["status"] == "ok").all() and (regime_map["status"] == "ok").all()


# ---------------------------------------------------------------- conventions

@pytest.mark.parametrize("allow_tensile", [False, True])
def test_map_at_small_E_is_the_closed_form(allow_tensile):
    """Rigid limit, E = 1e-8 (G = B E <= 1e-7). At G = 0 the I shape is H = 1, so zm = 1/B; the II shape is
    the pinned-clamped cubic H = (3Z - Z^3)/2 whatever zm, with H'''(0) = -3 (tensile), so Laplace
    B zm H(zm) = 1 gives zm^2 = (3 - sqrt(9 - 8/B))/2, in (0, 1) for B > 1; both have dR/dzm < 0. For
    B <= 1 neither root is below 1 and the sheets fill (I; with tensile tips also II: H'(0) = 3/2 > 0).
    Tolerances: the O(G) corrections, |dzm/dG| < 0.006 in I and < 0.15 in II, |dH'''(0)/dG| < 1.1."""
    B = np.array([0.5, 0.95, 1.0, 1.2, 2.0, 5.0, 10.0])
    E = np.full(B.size, 1e-8)
    equilibria, regime_map = grid.solve_points(np.arange(B.size), E, B, allow_tensile=allow_tensile)
    above = B > 1
    if allow_tensile:
        combos = np.where(above, "I+II", "filled+filled")
    else:
        combos = np.where(above, "I", "filled")
    assert list(regime_map["combination"]) == list(combos)
    assert (regime_map["n_stable"] == regime_map["n_branches"]).all() and (regime_map["status"] == "ok").all()
    I, II = equilibria[equilibria["regime"] == "I"], equilibria[equilibria["regime"] == "II"]
    np.testing.assert_allclose(I["zm"], 1 / B[above], rtol=0, atol=1e-9)
    if allow_tensile:
        np.testing.assert_allclose(II["zm"], np.sqrt((3 - np.sqrt(9 - 8 / B[above])) / 2), rtol=0, atol=2e-8)
        np.testing.assert_allclose(II["tip_force"], -3.0, rtol=0, atol=2e-7)
    filled = equilibria[equilibria["regime"] == "filled"]
    assert (filled["zm"] == 1.0).all() and len(filled) == (2 if allow_tensile else 1) * (~above).sum()


def test_failed_verification_is_recorded_not_dropped():
    br = exact.enumerate_equilibria(np.array([7.2, 192.0]), np.array([1.7, 3.9]))
    br.zm = br.zm + 1e-3
    frame = grid.verify(br)
    assert len(frame) == len(br)
    assert (frame["status"] != "ok").all()


# README: the upper edge of regime I at these B (at B = 20 and 50 the README quotes 21.4 and 47.4, which the
# bisection to 1e-6 and the independent bracket put at 21.67 and 47.98: docs/results.md section 1), and the
# exponents fitted on the workflow's edge axis (statics.edge.B: 80 log points over [1.05, 1000]).
README_EDGE_I = {1.2: "25.3", 2.0: "17.8", 5.0: "12.8", 10.0: "13.6", 20.0: "21.7", 50.0: "48.0", 100.0: "92"}
README_EDGE_EXPONENTS = {(1.1, 3.0): "-0.59", (100.0, 1000.0): "0.99"}


@pytest.fixture(scope="module")
def regime_I_edge():
    from elastocap.grids import grid_axis

    axis = grid_axis({"min": 1.05, "max": 1000.0, "n": 80, "spacing": "log"})
    fit_B = axis[((axis >= 1.1) & (axis <= 3.0)) | ((axis >= 100.0) & (axis <= 1000.0))]
    B = np.concatenate([list(README_EDGE_I), fit_B])
    table = edge.regime_I_upper_edge(B)
    assert (table["status"] == "ok").all()
    return table


def test_regime_I_edge_at_the_readme_values_bracketed_by_the_independent_count(regime_I_edge):
    """The bisected edge at the README's figures, and the independent exact enumeration (not the predicate
    the bisection iterates) finds regime I at E_edge (1 - 1e-4) and none at E_edge (1 + 1e-4)."""
    for B, E_edge in zip(regime_I_edge["B"], regime_I_edge["E_edge"]):
        below = [r["regime"] for r in independent.equilibria(E_edge * (1 - 1e-4), B)]
        above = [r["regime"] for r in independent.equilibria(E_edge * (1 + 1e-4), B)]
        assert "I" in below and "I" not in above, (B, E_edge, below, above)
    edges = dict(zip(regime_I_edge["B"], regime_I_edge["E_edge"]))
    for B, quoted in README_EDGE_I.items():
        assert rounds_to(edges[B], quoted), (B, edges[B], quoted)


def test_regime_I_edge_exponents_at_the_readme_values(regime_I_edge):
    """The exponents -0.59 (1.1 <= B <= 3) and +0.99 (100 <= B <= 1000), fitted on edges each bracketed to
    1e-4 by the independent count (previous test), so the exponents are known to about 1e-4 too."""
    for window, quoted in README_EDGE_EXPONENTS.items():
        fit = edge.fit_exponent(regime_I_edge.iloc[len(README_EDGE_I):], window)
        assert fit["status"] == "ok" and rounds_to(fit["exponent"], quoted), (window, fit, quoted)


# README: the II -> III edge (the smallest E with a regime III branch at fixed B; below it only II). At B = 5
# the README quotes 64.5, which the bisection and the independent bracket put at 64.65 (docs/results.md section 1).
README_EDGE_III = {1.2: "151.5", 2.0: "103", 5.0: "64.6", 10.0: "51.1"}


def _lower_edge_of_III(B, E_range=(20.0, 500.0), rtol=1e-7):
    """Bisection in log E, at each B, for the smallest E at which exact.enumerate_equilibria has a III branch
    (computed here: the library has no II -> III edge)."""
    def has_III(E):
        br = exact.enumerate_equilibria(E, B)
        return np.bincount(br.point[br.regime == "III"], minlength=B.size) > 0

    lo, hi = np.full(B.shape, np.log(E_range[0])), np.full(B.shape, np.log(E_range[1]))
    assert not has_III(np.exp(lo)).any() and has_III(np.exp(hi)).all()
    while (hi - lo).max() > rtol:
        mid = 0.5 * (lo + hi)
        inside = has_III(np.exp(mid))
        lo, hi = np.where(inside, lo, mid), np.where(inside, mid, hi)
    return np.exp(0.5 * (lo + hi))


def test_II_to_III_edge_at_the_readme_values_bracketed_by_the_independent_count():
    """At E_edge (1 - 1e-4) the independent exact enumeration has II and no III, at E_edge (1 + 1e-4) a III
    branch; the edges at the README's figures to the digits quoted."""
    B = np.array(list(README_EDGE_III))
    for b, E_edge, quoted in zip(B, _lower_edge_of_III(B), README_EDGE_III.values()):
        below = [r["regime"] for r in independent.equilibria(E_edge * (1 - 1e-4), b)]
        above = [r["regime"] for r in independent.equilibria(E_edge * (1 + 1e-4), b)]
        assert "II" in below and "III" not in below and "III" in above, (b, E_edge, below, above)
        assert rounds_to(E_edge, quoted), (b, E_edge, quoted)


def cli(*args):
    return subprocess.run([sys.executable, "-m", "elastocap", "equilibria", *args], capture_output=True,
                          text=True, env=subprocess_env(), timeout=300)


# The JSON contract of `elastocap equilibria --json` (README): these keys, in this order.
JSON_KEYS = ["regime", "zm", "zc", "h_tip", "tip_force", "slope_tip", "stable", "residual", "method", "status"]


@pytest.fixture(scope="module")
def json_III():
    """The paper's regime III example (192, 3.9), by the default (exact + collocation) path."""
    proc = cli("--E", "192", "--B", "3.9", "--json")
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_cli_json_contract(json_III):
    assert [list(row) for row in json_III] == [JSON_KEYS]
    row = json_III[0]
    assert row["regime"] == "III" and row["method"] == "exact+collocation" and row["status"] == "ok"
    assert 0 < row["zc"] < row["zm"] < 1 and row["tip_force"] > 0 and row["stable"] is True
    assert row["h_tip"] == 0 and row["slope_tip"] == 0


def test_cli_collocation_only_on_a_regime_III_point(json_III):
    # collocation alone, from a sweep of guesses, finds the same branch as the exact path
    proc = cli("--E", "192", "--B", "3.9", "--json", "--collocation-only")
    assert proc.returncode == 0, proc.stderr
    rows = json.loads(proc.stdout)
    assert [list(row) for row in rows] == [JSON_KEYS]
    row, ref = rows[0], json_III[0]
    assert row["regime"] == "III" and row["method"] == "collocation" and row["status"] == "ok"
    assert row["stable"] is ref["stable"] is True  # collocation judges it too, from two more solves
    # the map's agreement tolerances (config statics.agreement)
    assert abs(row["zm"] - ref["zm"]) < 1e-10 and abs(row["zc"] - ref["zc"]) < 1e-9
    assert row["tip_force"] == pytest.approx(ref["tip_force"], rel=1e-8)


def test_cli_table_and_empty_list():
    proc = cli("--E", "7.2", "--B", "1.7")  # the paper's regime I example
    assert proc.returncode == 0, proc.stderr
    header, *rows = proc.stdout.splitlines()
    assert header.split() == ["regime", "zm", "zc", "h_tip", "tip_force", "stable", "method"]
    assert [r.split()[0] for r in rows] == ["I"]
    # B < 1: the sheets fill, and that state is no free-meniscus solution, so collocation alone finds none
    proc = cli("--E", "1", "--B", "0.5", "--collocation-only")
    assert proc.returncode == 0 and proc.stdout.strip() == "no admissible equilibrium at E = 1, B = 0.5"
    proc = cli("--E", "1", "--B", "0.5", "--json")
    assert [row["regime"] for row in json.loads(proc.stdout)] == ["filled"]


@pytest.mark.parametrize("args, name", [(["--E", "-1", "--B", "2"], "--E"), (["--E", "nan", "--B", "2"], "--E"),
                                        (["--E", "1", "--B", "inf"], "--B"), (["--E", "1"], "--B"),
                                        (["--E", "1", "--B", "2", "--n-nodes", "2"], "--n-nodes")])
def test_cli_bad_input(args, name):
    assert_usage_error(cli(*args), name)
