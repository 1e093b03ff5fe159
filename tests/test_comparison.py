"""The comparison with the paper: every reported number gets a row, and every reason is built from the numbers
that explain the difference (change a number in an input table and the reason changes with it)."""

import math

import numpy as np
import pandas as pd

from elastocap import paper
from elastocap.analysis.comparison import PAPER, comparison_table, computed_values, to_markdown


def conventions(tip_force_II=-1.05, E_I_upper=17.6):
    rows = []
    for force in ("compressive", "any"):
        rows.append(dict(convention=f"{force}/nonnegative/all/alone", tip_force=force, tip_slope="nonnegative",
                         branches="all", regime_I="present", B_row=2.0, E_I_upper=E_I_upper,
                         E_II_lower=18.0 if force == "compressive" else 0.1,
                         coexist_E_min=math.nan if force == "compressive" else 0.1,
                         coexist_E_max=math.nan if force == "compressive" else E_I_upper,
                         example_regimes="I" if force == "compressive" else "I+II",
                         example_II_tip_force="" if force == "compressive" else f"{tip_force_II}",
                         I_for_E_below_10=force == "compressive", I_II_coexist_10_to_30=False,
                         II_at_12_1p9=force == "any", all_three=False))
    return pd.DataFrame(rows)


def tables(**changes):
    regime_map = pd.DataFrame({"E": [5.0, 12.0, 50.0, 200.0] * 2, "B": [2.0] * 4 + [5.0] * 4,
                               "has_I": [True, True, False, False] * 2, "has_II": [False, True, True, False] * 2,
                               "has_III": [False, False, False, True] * 2})
    profiles = pd.DataFrame({"E": [7.2, 12.0, 12.0, 192.0], "B": [1.7, 1.9, 1.9, 3.9], "branch": [0, 0, 1, 0],
                             "regime": ["I", "I", "II", "III"]})
    edge_exponents = pd.DataFrame({"window": ["small_B", "large_B"], "B_min": [1.1, 100], "B_max": [3, 1000],
                                   "exponent": [-0.6, 0.99]})
    B = np.geomspace(1.05, 4.0, 12)
    edge = pd.DataFrame({"B": B, "E_edge": 20.0 * B ** (-0.3 - 0.2 * np.log(B))})
    measures = pd.DataFrame({"case": ["a", "b"], "E": [1.0, 40.0], "B": [2.0, 2.8], "k": [0.05, 0.002],
                             "B2E": [4.0, 300.0], "run_status": ["equilibrium", "equilibrium"],
                             "contact": ["film", "film"], "t_star": [0.9, 2.0], "t_star_over_tau_r": [3.6, 600.0],
                             "t_prime": [0.25, 0.25 * 40**-1.5], "zm_prime_over_lec": [0.4, 0.6],
                             "t_contact": [math.nan, 0.004], "h_tip_min": [0.165, 0.0], "T_h_tip_min": [0.1, 0.004],
                             "final_regime": ["I", "II"], "static_regimes": ["I", "II"],
                             "events": ["", "I->II@0.004"]})
    t_prime_fits = pd.DataFrame({"departure": [0.01, 0.05, 0.1], "prefactor": [0.05, 0.3, 0.9],
                                 "ci_low": [0.04, 0.2, 0.8], "ci_high": [0.06, 0.4, 1.0], "n_runs": [2, 2, 2],
                                 "zm_over_lec": [0.3, 0.5, 0.7]})
    power_laws = pd.DataFrame({"case": ["a"] * 3, "stage": ["early", "wedge", "late"], "exponent": [0.49, np.nan, 0.08],
                               "prefactor": [0.6, np.nan, 0.1], "T_from": [1e-5, np.nan, 1.0],
                               "T_to": [1e-3, np.nan, 10.0], "status": ["plateau", "no_plateau", "plateau"],
                               "reason": ["", "n sweeps 0.4 to 0.1", ""]})
    threshold = pd.DataFrame([dict(status="ok", E_threshold=11.88, E_below=11.83, E_above=11.92, aspect=0.0072)])
    out = dict(regime_map=regime_map, example_profiles=profiles, edge_exponents=edge_exponents, edge=edge,
               measures=measures, fig6_case="a", examples=[(7.2, 1.7), (12.0, 1.9), (192.0, 3.9)],
               fig4_cases=["a", "b"], contact_threshold=threshold, conventions=conventions(),
               t_prime_fits=t_prime_fits, power_laws=power_laws)
    out.update(changes)
    return out


def test_every_paper_number_gets_a_row():
    values = computed_values(**tables(fig4_cases=["a", "b", "c"]))
    assert set(values) == set(paper.REPORTED)
    table = comparison_table(values)
    assert list(table["id"]) == list(paper.REPORTED) and not table["note"].eq("not computed").any()
    rows = table.set_index("id")
    assert rows.loc["fig2_example_II", "computed"] == "I+II" and rows.loc["fig2_example_II", "relative_difference"] == "differ"
    assert rows.loc["fig2_example_I", "relative_difference"] == "match"
    assert rows.loc["fig2_I_upper_B2", "computed"] == 12.0
    assert rows.loc["fig3_rigid", "computed"] == 3.6 and rows.loc["fig5_max_E", "computed"] == 40.0
    assert rows.loc["fig5_Tprime", "computed"] == 0.3
    assert abs(rows.loc["fig5_alpha_t", "computed"] - 0.3731) < 1e-3
    assert rows.loc["fig6_early_exponent", "computed"] == 0.49
    assert math.isnan(rows.loc["fig6_wedge_exponent", "computed"]) and "no_plateau" in rows.loc["fig6_wedge_exponent", "note"]
    assert rows.loc["fig6_touch", "computed"] == "no" and "0.165" in rows.loc["fig6_touch", "note"]
    assert rows.loc["fig4b_final", "relative_difference"] == "match"
    assert "| Fig. 2 |" in to_markdown(table)


def test_reasons_are_computed_from_the_numbers():
    base = comparison_table(computed_values(**tables())).set_index("id")["reason"]
    changed = comparison_table(computed_values(**tables(conventions=conventions(tip_force_II=-2.5, E_I_upper=19.0))))
    changed = changed.set_index("id")["reason"]
    assert "-1.05" in base["fig2_example_II"] and "-2.5" in changed["fig2_example_II"]
    assert "17.6" in base["fig2_I_upper_B2"] and "19" in changed["fig2_I_upper_B2"]
    assert "0 of 2" in base["fig2_I_upper_B2"]
    assert "c = 0.05 [0.04, 0.06] at 1 %" in base["fig5_Tprime"] and "at 10 %" in base["fig5_Tprime"]
    assert "spans 2 to 2 over 1 runs" in base["fig3_viscoelastic"]
    touch = base["fig6_touch"]
    assert "11.88" in touch and "E = 1" in touch
    assert "local slope" in base["fig2_edge_small_B"] and "never reaches -1 there: unexplained" in base["fig2_edge_small_B"]
    assert "holds under 1 of 2 conventions" in base["fig2_example_II"]
    assert "no convention reproduces this statement" in base["fig2_coexist_lo_B2"]
    assert "lies within the spread" in base["fig5_Tprime"]


def test_a_reason_says_unexplained_when_its_numbers_do_not_explain():
    B = np.geomspace(1.05, 4.0, 12)
    steep = pd.DataFrame({"B": B, "E_edge": 20.0 * B ** (-0.3 - 0.4 * np.log(B))})     # slope -0.3 - 0.8 ln B
    fits = tables()["t_prime_fits"].assign(prefactor=[0.05, 0.1, 0.2])
    slow = tables()["measures"].assign(t_star_over_tau_r=[20.0, 600.0])
    reasons = comparison_table(computed_values(**tables(edge=steep, t_prime_fits=fits, measures=slow)))
    reasons = reasons.set_index("id")["reason"]
    assert "equals -1 near B = 2.4" in reasons["fig2_edge_small_B"]
    assert reasons["fig5_Tprime"].endswith("unexplained") and "outside the spread" in reasons["fig5_Tprime"]
    assert reasons["fig3_rigid"].endswith(": unexplained")


def test_a_missing_threshold_is_a_note_not_a_number():
    failed = pd.DataFrame([dict(status="bracket_failed", reason="the run at E_hi = 80 does not touch")])
    rows = comparison_table(computed_values(**tables(contact_threshold=failed))).set_index("id")
    assert math.isnan(rows.loc["contact_threshold_B2", "computed"])
    assert "does not touch" in rows.loc["contact_threshold_B2", "note"]


def test_the_touching_case_reports_its_first_plateau_after_contact():
    laws = tables()["power_laws"]
    after = pd.DataFrame({"case": ["b", "b"], "stage": ["late", "late"], "exponent": [0.004, 0.3],
                          "prefactor": [0.4, 0.2], "T_from": [0.001, 0.01], "T_to": [0.5, 30.0],
                          "status": ["plateau", "plateau"], "reason": ["", ""]})
    rows = comparison_table(computed_values(**tables(power_laws=pd.concat([laws, after]), touching_case="b")))
    row = rows.set_index("id").loc["fig6_touching_late"]
    assert row["computed"] == 0.3 and "T = 0.004" in row["note"]
    assert "no plateau of n(T) within 0.025 of 1/13" in row["reason"]
    with_late = pd.concat([laws, after.assign(exponent=[0.004, 0.09])])
    reason = comparison_table(computed_values(**tables(power_laws=with_late, touching_case="b"))).set_index("id")
    assert "a plateau at n = 0.09 over 0.01 to 30" in reason.loc["fig6_touching_late", "reason"]
    untouched = comparison_table(computed_values(**tables(touching_case="a"))).set_index("id")
    assert math.isnan(untouched.loc["fig6_touching_late", "computed"])
    assert "does not touch" in untouched.loc["fig6_touching_late", "note"]


def test_fig3_statistics_use_the_default_film_thickness_only():
    m = tables()["measures"]
    thin = m.iloc[[1]].assign(case="b_thin", delta=1e-4, t_star=50.0)
    measures = pd.concat([m.assign(delta=1e-2), thin], ignore_index=True)
    all_runs = computed_values(**tables(measures=measures))["fig3_viscoelastic"]
    default = computed_values(**tables(measures=measures, default_delta=1e-2))["fig3_viscoelastic"]
    assert all_runs.value == 26.0 and default.value == 2.0


def test_configured_examples_take_the_paper_regime_only_where_the_paper_places_them():
    assert paper.example_regimes([[12.0, 1.9], [50.0, 2.0]]) == [(12.0, 1.9, "II"), (50.0, 2.0, None)]
