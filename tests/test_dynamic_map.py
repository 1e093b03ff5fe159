"""The dynamic regime map: one row per point, failures recorded with their reason, labels against the statics."""

import numpy as np
import pandas as pd
import pytest

from elastocap.studies.dynamic_map import COLUMNS, map_points, run_chunk, summary
from elastocap.dynamics.options import SolverOptions
from elastocap.params import tanner_constant
from elastocap.statics.collocation import solve_film_continued
from elastocap.statics.search import equilibria_at

CFG = {"grid": {"E": {"min": 2.0, "max": 60.0, "n": 3, "spacing": "log"},
                "B": {"min": 1.5, "max": 4.0, "n": 2, "spacing": "log"}},
       "aspect": 0.0072, "tanner_gamma": 60.0, "contact": "film", "delta": 0.01}


def test_map_points_follow_the_grid_and_the_tanner_law():
    pts = map_points(CFG)
    assert len(pts) == 6 and list(pts["point"]) == list(range(6))
    assert np.allclose(pts["E"][:3], np.geomspace(2.0, 60.0, 3)) and (pts["B"][:3] == 1.5).all()
    assert np.allclose(pts["k"], [tanner_constant(E, 0.0072, 60.0) for E in pts["E"]])
    fixed = map_points({**CFG, "k": 0.01})
    assert (fixed["k"] == 0.01).all()


def test_a_point_that_fails_is_a_row_with_its_reason():
    pts = map_points(CFG).iloc[:2]
    table = run_chunk(pts, SolverOptions(n_nodes=21, max_steps=5))
    assert list(table.columns) == COLUMNS and len(table) == 2
    assert (table["run_status"] == "max_steps").all()
    assert table["reason"].str.contains("max_steps").all()
    assert (table["relation"] == "not_at_rest").all()
    counts = summary(table).set_index("quantity")["value"]
    assert counts["n_points"] == 2 and counts["run_status=max_steps"] == 2


SINGLE_BRANCH = pd.DataFrame({"point": [0, 1, 2], "E": [2.7, 86.8, 182.7], "B": [2.0, 2.0, 2.9]})
"""Map points (of the default 24 x 16 map, but for E, B rounded) with a single static branch: I, II, III."""
RESOLUTIONS = {"map": dict(n_nodes=41, rtol=1e-5), "nodes": dict(n_nodes=81, rtol=1e-5),
               "rtol": dict(n_nodes=41, rtol=1e-6)}
"""The map's defaults (dynamics.map: 41 nodes, rtol 1e-5), twice the nodes, a tenth of the tolerance."""


@pytest.fixture(scope="module")
def single_branch_runs():
    points = SINGLE_BRANCH.copy()
    points["k"] = [tanner_constant(E, 0.0072, 60.0) for E in points["E"]]
    points["contact"], points["delta"] = "film", 0.01
    return {name: run_chunk(points, SolverOptions(**kw)) for name, kw in RESOLUTIONS.items()}


def test_labels_match_the_statics_where_one_branch_exists(single_branch_runs):
    """At the map's settings each run comes to rest on the only static branch, with its regime, and at the
    Zm of the film statics (collocation of model.md 3, not the run) within the README's 1.7e-4 (the map's
    Zm error, 41 against 81 nodes; ``relation == "same"`` itself only asks for |dZm| <= 0.02)."""
    table = single_branch_runs["map"]
    film = solve_film_continued(table["E"].to_numpy(), table["B"].to_numpy(), 0.01, table["E"].to_numpy())
    assert (np.asarray(film.status) == "ok").all()
    for (_, row), zm_film in zip(table.iterrows(), film.zm):
        static = equilibria_at(row["E"], row["B"])
        assert len(static) == 1
        assert row["run_status"] == "equilibrium" and row["relation"] == "same"
        assert row["final_regime"] == static[0]["regime"] == row["static_regime"]
        assert abs(row["zm_end"] - zm_film) < 1.7e-4, (row["E"], row["B"], row["zm_end"], zm_film)
    assert list(table["final_regime"]) == ["I", "II", "III"]


def _relative(a, b):
    return float(np.nanmax(np.abs(a - b) / np.abs(b))) if np.isfinite(b).any() else 0.0


def test_map_at_41_nodes_and_rtol_1e_5_against_81_nodes_and_rtol_1e_6(single_branch_runs):
    """README (dynamic regime map): 41 against 81 nodes, the same statuses, final regimes and relations, Zm
    within 1.7e-4, t* within 1.5 %, t_contact within 0.7 %; rtol 1e-5 against 1e-6, the same regimes and
    relations, t* within 0.4 %. (tau_wait, quoted within 5.4 % over the README's 24 points, differs by 10 %
    at E = 182.7, B = 2.9: docs/results.md section 2.)"""
    base, fine, tight = (single_branch_runs[k] for k in ("map", "nodes", "rtol"))
    for column in ("run_status", "final_regime", "relation"):
        assert list(base[column]) == list(fine[column]) == list(tight[column]), column
    assert np.abs(base["zm_end"] - fine["zm_end"]).max() < 1.7e-4
    assert _relative(base["t_star"].to_numpy(), fine["t_star"].to_numpy()) < 0.015
    assert _relative(base["t_contact"].to_numpy(), fine["t_contact"].to_numpy()) < 0.007
    assert _relative(base["t_star"].to_numpy(), tight["t_star"].to_numpy()) < 0.004


def test_a_film_touching_down_flat_keeps_its_step_size():
    """E = 86.8, B = 1.36 (a map point): the tips reach the film where the sheets already lie flat on it, so
    the label jumps I -> III at once. Located by redoing the step, that jump left a step of 1e-12 and the run
    crawled to 200,000 steps; located on the dense output it reaches rest in a normal number of steps."""
    E = float(np.geomspace(1.0, 300.0, 24)[18])
    B = float(np.geomspace(1.2, 8.0, 16)[1])
    from elastocap.dynamics.simulate import simulate

    run = simulate(E, B, k=tanner_constant(E, 0.0072, 60.0), contact="film", delta=0.01, n_nodes=41,
                   max_steps=5000)
    assert run.status == "equilibrium" and run.n_steps < 3000
    assert "I->III" in list(run.events["kind"])
    flat = run.events[run.events["kind"] == "I->III"]["T"].iloc[0]
    row = run.trajectory[run.trajectory["T"] == flat]
    assert list(row["source"]) == ["interpolated"] and list(row["regime"]) == ["III"]


@pytest.mark.parametrize("n_nodes", [41, 81])
def test_selection_among_coexisting_branches_and_a_film_label_the_statics_lack(n_nodes):
    """Two map points (README, dynamic regime map): at E = 11.9, B = 8 the statics have I (stable), I
    (unstable) and II, and the run settles on the stable I ('selected'); at E = 25.1, B = 1.2 the statics
    have only I, whose tips are open by less than the film's contact gap 1.5 delta, so the film run at rest
    on it is labelled II ('not_static') at the same Zm. Same relations at 41 and 81 nodes."""
    E_grid, B_grid = np.geomspace(1.0, 300.0, 24), np.geomspace(1.2, 8.0, 16)
    points = pd.DataFrame({"point": [0, 1], "E": [E_grid[10], E_grid[13]], "B": [B_grid[15], B_grid[0]]})
    points["k"] = [tanner_constant(E, 0.0072, 60.0) for E in points["E"]]
    points["contact"], points["delta"] = "film", 0.01
    selected, edge = (row for _, row in run_chunk(points, SolverOptions(n_nodes=n_nodes, rtol=1e-5)).iterrows())
    branches = equilibria_at(selected["E"], selected["B"])
    assert sorted(b["regime"] for b in branches) == ["I", "I", "II"]
    stable_I = [b for b in branches if b["regime"] == "I" and b["stable"]]
    assert selected["relation"] == "selected" and selected["final_regime"] == "I"
    assert len(stable_I) == 1 and abs(selected["zm_end"] - stable_I[0]["zm"]) < 1e-3
    (only,) = equilibria_at(edge["E"], edge["B"])
    assert only["regime"] == "I" and only["h_tip"] < 1.5 * 0.01
    assert edge["relation"] == "not_static" and edge["final_regime"] == "II"
    assert abs(edge["zm_end"] - only["zm"]) < 1e-3


def test_the_figure_draws_the_traced_boundaries_beside_the_static_edges(tmp_path):
    """A synthetic 4 x 3 map with two crossings a row and one failed crossing: the figure is written and its
    caption counts the located crossings."""
    from elastocap.plotting.dynamic_map import dynamic_regime_map
    from elastocap.studies.boundaries import COLUMNS as BOUNDARY_COLUMNS, EDGE_COLUMNS

    E, B = np.meshgrid([2.0, 8.0, 30.0, 120.0], [1.5, 3.0, 6.0])
    final = np.where(E < 10, "I", np.where(E < 50, "II", "III")).ravel()
    table = pd.DataFrame({"E": E.ravel(), "B": B.ravel(), "run_status": "equilibrium", "final_regime": final,
                          "relation": "same", "t_star_over_tau_ve": 1.0, "tau_wait": 0.0})
    statics = pd.DataFrame({"E": E.ravel(), "B": B.ravel(), "has_I": final == "I", "has_II": final == "II",
                            "has_III": final == "III", "filled": False, "combination": final, "point": range(12)})
    equilibria = pd.DataFrame({"point": range(12), "E": E.ravel(), "B": B.ravel(), "regime": final,
                               "stable": True, "zm": 0.5, "zc": 0.0})
    rows = []
    for b in (1.5, 3.0, 6.0):
        rows.append([b, "final_I_II", 9.0, 9.04, 9.02, "I", "II", 5, "ok", ""])
        rows.append([b, "final_II_III", 49.0, 49.2, 49.1, "II", "III", 5, "ok", ""])
    rows.append([3.0, "contact", 5.0, 8.0, 6.3, "no_contact", "max_steps", 2, "max_steps", "the run at E = 6.3"])
    boundaries = pd.DataFrame(rows, columns=BOUNDARY_COLUMNS)
    edges = pd.DataFrame({"B": [1.5, 3.0, 6.0], "static_I_upper": [10.0, 9.0, 8.0], "static_I_upper_status": "ok",
                          "static_II_III": [60.0, 50.0, 40.0], "static_II_III_status": "ok"})[EDGE_COLUMNS]
    caption = dynamic_regime_map(table, statics, equilibria, tmp_path / "map", boundaries=boundaries, edges=edges,
                                 formats=("png",), dpi=40)
    assert (tmp_path / "map.png").stat().st_size > 0
    assert "6 traced crossings" in caption and "II/III edge" in caption
