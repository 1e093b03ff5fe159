"""The Fig. 2 convention table (elastocap.statics.conventions): its shape on a small grid, the model.md
convention against the workflow's own map, and each convention against facts it did not produce: the
exact-arithmetic enumeration of independent_statics (tip force, tip slope and stability read off the
sympy shapes and exact signs), and the bisected regime-I edge of elastocap.statics.edge."""

import numpy as np
import pandas as pd
import pytest

import independent_statics as independent
from elastocap.grids import grid_points
from elastocap.statics import conventions as cv
from elastocap.statics import exact, grid
from elastocap.statics.branch import combination
from elastocap.statics.edge import regime_I_upper_edge

SMALL = {"E": {"min": 0.1, "max": 1000.0, "n": 60, "spacing": "log"},
         "B": {"min": 1.0, "max": 10.0, "n": 10, "spacing": "linear"}}
ROW_E = np.geomspace(0.1, 1000.0, 25)  # B = 2: below, through and above the I, II and III ranges
COEXIST = [(E, 8.0) for E in np.linspace(11.0, 14.0, 7)]  # around the I+I+II points of the default map


def by_settings(**settings):
    return cv.Convention(**settings)


@pytest.fixture(scope="module")
def small():
    E, B = grid_points(SMALL)
    return E, B, cv.convention_table(E, B)


def test_convention_table_on_a_small_grid(small):
    E, B, table = small
    assert len(table) == len(cv.CONVENTIONS) == 16 and table["convention"].is_unique
    assert list(table.columns[-4:]) == cv.STATEMENTS + ["all_three"]
    for name, values in cv.SETTINGS.items():
        assert set(table[name]) == set(values)
    assert table["default_map"].sum() == 2  # the two readings of "regime I" on the model.md map
    assert (table["all_three"] == table[cv.STATEMENTS].all(axis=1)).all()
    assert (table["B_row"] == 2.0).all() and (table["row_E_min"] == E.min()).all()
    # the verdicts follow from the numbers by the stated tolerance
    within = lambda v, t: (v >= t / cv.TOLERANCE) & (v <= t * cv.TOLERANCE)  # noqa: E731
    np.testing.assert_array_equal(table["I_for_E_below_10"], within(table["E_I_upper"], 10.0))
    np.testing.assert_array_equal(table["I_II_coexist_10_to_30"],
                                  within(table["coexist_E_min"], 10.0) & within(table["coexist_E_max"], 30.0))
    # compressive contact: I ends before II starts at B = 2, so there is no coexistence there
    comp = table[table["tip_force"] == "compressive"]
    assert (comp["n_coexist"] == 0).all() and (comp["E_I_upper"] < comp["E_II_lower"]).all()
    assert not table["all_three"].any()  # the finding on this grid: no convention gives all three


def test_E_I_upper_brackets_the_bisected_regime_I_edge(small):
    """The table's E_I_upper is the last grid E of regime I at B = 2: the edge found by bisection in E
    (elastocap.statics.edge) lies between it and the next grid E, in every convention that reads regime I
    as "present" (the I branch does not depend on the settings)."""
    E, _, table = small
    Es = np.unique(E)
    upper = table.loc[table["regime_I"] == "present", "E_I_upper"].unique()
    assert len(upper) == 1
    edge = regime_I_upper_edge(np.array([2.0]), rtol=1e-4)["E_edge"].iloc[0]
    assert upper[0] <= edge <= Es[np.searchsorted(Es, upper[0]) + 1]


def test_default_convention_is_the_workflows_map(small):
    """Wiring only: both sides call exact.enumerate_equilibria with the same defaults, so this checks that
    the convention table reads the map the workflow writes (grid.solve_points, the route of
    results/statics/regime_map.parquet), bit for bit on every point of the small grid; that the map itself is
    right is the next test's, against the independent enumeration."""
    E, B, _ = small
    _, today = grid.solve_points(np.arange(E.size), E, B)
    assert (today["status"] == "ok").all()
    mine = cv.regime_map(E, B, cv.Convention())
    pd.testing.assert_frame_equal(mine, today[cv.MAP_COLUMNS])
    assert {"I", "II", "III", "filled", "I+I+II"} <= set(mine["combination"])


def test_default_convention_map_is_the_independent_enumeration(small):
    """The default convention's combination on the small grid above B = 1 (where the liquid fills, a state
    the independent enumeration does not list) at every twelfth point and every point with two or more
    branches, against the exact-arithmetic enumeration of independent_statics."""
    E, B, _ = small
    mine = cv.regime_map(E, B, cv.Convention())
    pick = np.union1d(np.arange(0, E.size, 12), np.flatnonzero(mine["n_branches"].to_numpy() >= 2))
    pick = pick[B[pick] > 1.0]
    assert pick.size >= 40 and mine["combination"].iloc[pick].str.contains("I+I", regex=False).any()
    expected = [_independent_combination(E[i], B[i], cv.Convention()) for i in pick]
    assert mine["combination"].iloc[pick].tolist() == expected


def _independent_combination(E, B, convention):
    opts = convention.options
    branches = independent.equilibria(E, B, allow_tensile=opts["allow_tensile"],
                                      require_tip_slope=opts["require_tip_slope"])
    return combination(b["regime"] for b in branches)


@pytest.mark.parametrize("tip_force", cv.SETTINGS["tip_force"])
@pytest.mark.parametrize("tip_slope", cv.SETTINGS["tip_slope"])
def test_map_on_the_B_2_row_is_the_independent_enumeration(tip_force, tip_slope):
    convention = by_settings(tip_force=tip_force, tip_slope=tip_slope)
    mine = cv.regime_map(ROW_E, np.full(ROW_E.size, 2.0), convention)["combination"].tolist()
    assert mine == [_independent_combination(e, 2.0, convention) for e in ROW_E]


def test_any_sign_admits_the_tensile_II_branch_at_12_1p9(small):
    """(12, 1.9), the paper's II example: in exact arithmetic the II root there has H'''(0) = -1.05 (the
    README's value), so it is admissible only with tensile tips; the table reports it so."""
    _, _, table = small
    compressive = independent.equilibria(12.0, 1.9)
    tensile = independent.equilibria(12.0, 1.9, allow_tensile=True)
    assert [b["regime"] for b in compressive] == ["I"]
    assert [b["regime"] for b in tensile] == ["I", "II"]
    force = tensile[1]["tip_force"]
    assert round(force, 2) == -1.05 and tensile[1]["slope"] > 0
    for row in table.itertuples():
        assert row.II_at_12_1p9 == (row.tip_force == "any")
        assert row.example_regimes == ("I+II" if row.tip_force == "any" else "I")
        if row.tip_force == "any":
            assert float(row.example_II_tip_force) == pytest.approx(force, rel=1e-9)


def test_tip_slope_condition_changes_exactly_the_points_with_a_negative_slope_II_root():
    """Dropping H'(0) >= 0 adds a II branch exactly where the independent enumeration (which then skips
    the wet-region positivity of II) has a II root with H'(0) < 0; at B = 2 that is above the II -> III
    edge (E ~ 103), where II then coexists with III."""
    B = np.full(ROW_E.size, 2.0)
    with_slope = cv.regime_map(ROW_E, B, cv.Convention())
    without = cv.regime_map(ROW_E, B, by_settings(tip_slope="any"))
    changed = with_slope["combination"].to_numpy() != without["combination"].to_numpy()
    negative = np.array([any(b["regime"] == "II" and b["slope"] < 0
                             for b in independent.equilibria(e, 2.0, require_tip_slope=False)) for e in ROW_E])
    assert negative.sum() >= 3
    np.testing.assert_array_equal(changed, negative)
    assert set(without["combination"][changed]) == {"II+III"}
    assert ROW_E[negative].min() > 100


def test_stable_only_keeps_exactly_the_stable_branches():
    """Every kept branch is stable, none of the stable ones is lost, and the stability of each I and II
    root agrees with the exact sign change of R read by the independent enumeration; around E = 12,
    B = 8 (I+I+II in the default map) one I root is unstable, so the convention changes the map there."""
    E, B = (np.array(v) for v in zip(*COEXIST))
    every = exact.enumerate_equilibria(E, B)
    kept = exact.enumerate_equilibria(E, B, stable_only=True)
    assert kept.stable.all() and len(kept) == int(every.stable.sum()) < len(every)
    np.testing.assert_array_equal(kept.zm, every.zm[every.stable])
    for i, (e, b) in enumerate(COEXIST):
        ref = [r for r in independent.equilibria(e, b) if r["stable"]]
        mine = kept.take(np.flatnonzero(kept.point == i))
        assert [r["regime"] for r in ref] == list(mine.regime)
        np.testing.assert_allclose([r["zm"] for r in ref], mine.zm, atol=1e-10)
    maps = {s: cv.regime_map(E, B, by_settings(branches=s)) for s in ("all", "stable")}
    assert (maps["all"]["combination"] != maps["stable"]["combination"]).any()
    np.testing.assert_array_equal(maps["stable"]["n_branches"], maps["all"]["n_stable"])


def test_a_grid_without_B_2_is_refused():
    E, B = grid_points({**SMALL, "B": {"min": 3.0, "max": 10.0, "n": 4}})
    with pytest.raises(ValueError, match="no B within"):
        cv.convention_table(E, B, cv.CONVENTIONS[:1])


def test_unknown_setting_is_refused():
    with pytest.raises(ValueError, match="tip_force"):
        cv.Convention(tip_force="glue")
