import math

import pandas as pd

from elastocap.analysis.comparison import PAPER, comparison_table, computed_values, to_markdown


def tables():
    regime_map = pd.DataFrame({"E": [5.0, 12.0, 50.0, 200.0] * 2, "B": [2.0] * 4 + [5.0] * 4,
                               "has_I": [True, True, False, False] * 2, "has_II": [False, True, True, False] * 2,
                               "has_III": [False, False, False, True] * 2})
    profiles = pd.DataFrame({"E": [7.2, 12.0, 12.0, 192.0], "B": [1.7, 1.9, 1.9, 3.9], "branch": [0, 0, 1, 0],
                             "regime": ["I", "I", "II", "III"]})
    edge = pd.DataFrame({"window": ["small_B", "large_B"], "B_min": [1.1, 100], "B_max": [3, 1000],
                         "exponent": [-0.6, 0.99]})
    measures = pd.DataFrame({"case": ["a", "b"], "E": [1.0, 40.0], "B2E": [4.0, 300.0], "run_status": ["equilibrium", "t_end"],
                             "t_star": [0.9, math.nan], "t_star_over_tau_r": [3.6, math.nan],
                             "t_prime": [0.25, 0.25 * 40**-1.5], "zm_prime_over_lec": [0.4, 0.6],
                             "fit_early_prefactor": [0.6, 0.7], "fit_early_reason": ["", ""]})
    return dict(regime_map=regime_map, example_profiles=profiles, edge_exponents=edge, measures=measures,
                fig6_case="a", examples=[(7.2, 1.7), (12.0, 1.9), (192.0, 3.9)])


def test_every_paper_number_gets_a_row():
    table = comparison_table(computed_values(**tables()))
    assert list(table["id"]) == list(PAPER)
    rows = table.set_index("id")
    assert rows.loc["fig2_example_II", "computed"] == "I+II" and rows.loc["fig2_example_II", "relative_difference"] == "differ"
    assert rows.loc["fig2_example_I", "relative_difference"] == "match"
    assert rows.loc["fig2_I_upper_B2", "computed"] == 12.0
    assert rows.loc["fig2_coexist_lo_B2", "computed"] == 12.0
    assert rows.loc["fig3_rigid", "computed"] == 3.6 and rows.loc["fig5_max_E", "computed"] == 1.0
    assert abs(rows.loc["fig5_Tprime", "computed"] - 0.25) < 1e-12
    assert rows.loc["fig2_edge_small_B", "relative_difference"] == (-0.6 + 1) / 1
    missing = rows.loc["fig6_contact"]
    assert math.isnan(missing["computed"]) and "not in the measures table" in missing["note"]
    assert "| Fig. 2 |" in to_markdown(table)


def test_touch_final_regimes_and_threshold_rows():
    t = tables()
    t["measures"] = t["measures"].assign(h_tip_min=[0.165, 0.0], T_h_tip_min=[0.1, 0.004], t_contact=[math.nan, 0.004],
                                         final_regime=["I", "II"], static_regimes=["I", "II"])
    threshold = pd.DataFrame([dict(status="ok", E_threshold=20.0, E_below=19.9, E_above=20.1, aspect=0.0072)])
    rows = comparison_table(computed_values(**t, fig4_cases=["a", "b"], contact_threshold=threshold)).set_index("id")
    assert rows.loc["fig6_touch", "computed"] == "no" and "0.165" in rows.loc["fig6_touch", "note"]
    assert rows.loc["fig4a_final", "relative_difference"] == "match"
    assert rows.loc["fig4b_final", "relative_difference"] == "match"
    assert math.isnan(rows.loc["fig4c_final", "computed"])
    assert abs(rows.loc["contact_threshold_B2", "relative_difference"] - (20.0 - 11.4) / 11.4) < 1e-12
    failed = pd.DataFrame([dict(status="bracket_failed", reason="the run at E_hi = 80 does not touch")])
    rows = comparison_table(computed_values(**t, contact_threshold=failed)).set_index("id")
    assert math.isnan(rows.loc["contact_threshold_B2", "computed"])
    assert "does not touch" in rows.loc["contact_threshold_B2", "note"]
