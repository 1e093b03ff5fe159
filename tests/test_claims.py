"""The paper's remaining claims: Gamma sensitivity, the oils' collapse, the free T' exponent, on
manufactured trajectories whose answers are known in closed form."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from elastocap.analysis import collapse, crossover, tanner_sensitivity as ts
from elastocap.analysis.comparison import comparison_table, computed_values
from elastocap.config import resolve_case

SOLVER = {"contact": "film", "delta": 1e-2, "t_end": 1e9, "n_nodes": 81}
G = 9.81


def power_run(c, n=0.5, T=None, regime="I"):
    T = np.geomspace(1e-6, 10.0, 400) if T is None else T
    return pd.DataFrame({"T": T, "zm": c * T**n, "regime": regime, "dzm_dT": c * n * T ** (n - 1)})


def test_a_case_at_another_gamma_scales_k_and_nothing_else():
    """k = Gamma h0 / (3 E l) (paper eq. 3.4): k at Gamma = 50 is 50/60 of k at 60, by hand."""
    dimensional = {"dimensional": {"length": 0.025, "h0": 0.00018, "fluid": "V100"}}
    dimensionless = {"dimensionless": {"E": 12.0, "B": 2.0, "tanner_gamma": 60.0, "aspect": 0.0072}}
    for case in (dimensional, dimensionless):
        assert ts.case_tanner_gamma(case) == 60.0
        base, other = resolve_case(case, SOLVER)[0], resolve_case(ts.with_tanner_gamma(case, 50.0), SOLVER)[0]
        assert other["k"] == pytest.approx(50.0 * 0.0072 / (3.0 * base["E"]) if "dimensionless" in case
                                           else 50.0 * 0.00018 / (3.0 * base["E"] * 0.025), rel=1e-14)
        assert {k: v for k, v in other.items() if k != "k"} == {k: v for k, v in base.items() if k != "k"}
    with pytest.raises(ValueError, match="gives k directly"):
        ts.with_tanner_gamma({"dimensionless": {"E": 1.0, "B": 2.0, "k": 0.1}}, 50.0)


def test_largest_relative_difference_of_two_power_laws_sampled_apart():
    """Exact up to the PCHIP interpolation between samples (about 3e-7 at 57 samples a decade)."""
    a = power_run(1.0)
    b = power_run(1.04, T=np.geomspace(3e-6, 5.0, 333))
    d = ts.max_relative_difference(b, a)
    assert d.value == pytest.approx(0.04, rel=1e-5)
    assert d.details["T_from"] == pytest.approx(3e-6) and d.details["T_to"] == pytest.approx(5.0)
    growing = power_run(1.0, n=0.6)
    d = ts.max_relative_difference(growing, a)
    assert d.value == pytest.approx(1.0 - 1e-6**0.1, rel=1e-12) and d.details["T"] == pytest.approx(1e-6)


def measures_row(t_star=1.0, t_prime=0.1, t_contact=math.nan, regime="I", status="equilibrium"):
    return dict(E=10.0, B=2.0, k=0.01, run_status=status, final_regime=regime, t_star=t_star, t_prime=t_prime,
                t_contact=t_contact)


@pytest.mark.parametrize("change, similar", [(0.09, True), (0.11, False)])
def test_similar_is_ten_percent_on_each_time(change, similar):
    ref = measures_row()
    for name in ("t_star", "t_prime"):
        row = ts.compare_runs("c", 50, 60, {**ref, name: ref[name] * (1 + change)}, ref, power_run(1.0),
                              power_run(1.0))
        assert row["similar"] is similar and row["same_outcome"]
        assert row[f"{name}_rel_change"] == pytest.approx(change)
    zm = ts.compare_runs("c", 50, 60, ref, ref, power_run(1.0 + change), power_run(1.0))
    assert zm["similar"] is similar


def test_another_outcome_is_not_similar_however_close_the_numbers():
    ref = measures_row()
    for changed in ({"final_regime": "II"}, {"run_status": "t_end"}, {"t_contact": 0.5}):
        row = ts.compare_runs("c", 70, 60, {**ref, **changed}, ref, power_run(1.0), power_run(1.0))
        assert not row["similar"] and not row["same_outcome"]
    table = pd.DataFrame([ts.compare_runs("c", 60, 60, ref, ref, power_run(1.0), power_run(1.0)),
                          ts.compare_runs("c", 70, 60, {**ref, "final_regime": "II"}, ref, power_run(1.0),
                                          power_run(1.0)),
                          ts.compare_thresholds(70, 60, {"B": 2.0, "status": "ok", "E_threshold": 12.5},
                                                {"B": 2.0, "status": "ok", "E_threshold": 11.88})])
    value, text = ts.verdict(table)
    assert value == "differ" and "final_regime II" in text and "+5.22 %" in text


def test_threshold_rows():
    ref = {"B": 2.0, "status": "ok", "E_threshold": 10.0}
    assert ts.compare_thresholds(50, 60, {"B": 2.0, "status": "ok", "E_threshold": 10.9}, ref)["similar"]
    far = ts.compare_thresholds(50, 60, {"B": 2.0, "status": "ok", "E_threshold": 11.1}, ref)
    assert not far["similar"] and far["E_c_rel_change"] == pytest.approx(0.11)
    failed = ts.compare_thresholds(50, 60, {"B": 2.0, "status": "bracket_failed", "E_threshold": math.nan}, ref)
    assert not failed["similar"] and "bracket_failed" in failed["reason"]


CASES = {
    "fig4b": {"dimensional": {"length": 0.025, "h0": 0.00018, "fluid": "V100"}},
    "V10_l25": {"dimensional": {"length": 0.025, "h0": 0.00018, "fluid": "V10"}},
    "V50_l25": {"dimensional": {"length": 0.025, "h0": 0.00018, "fluid": "V50"}},
    "V100_l30": {"dimensional": {"length": 0.030, "h0": 0.00018, "fluid": "V100"}},
    "V100_l30_film_1e-1": {"dimensional": {"length": 0.030, "h0": 0.00018, "fluid": "V100"}, "delta": 0.1},
    "V10_l30_film_1e-1": {"dimensional": {"length": 0.030, "h0": 0.00018, "fluid": "V10"}, "delta": 0.1},
    "V10_l40": {"dimensional": {"length": 0.040, "h0": 0.00018, "fluid": "V10"}},
    "dimensionless": {"dimensionless": {"E": 12.0, "B": 2.0, "k": 0.0}},
}


def test_oil_groups_are_the_cases_that_differ_only_in_the_oil():
    groups = collapse.oil_groups(CASES)
    assert list(groups) == ["l25mm", "l30mm"]
    assert groups["l25mm"] == ["V10_l25", "V50_l25", "fig4b"]
    assert groups["l30mm"] == ["V100_l30_film_1e-1", "V10_l30_film_1e-1"]


def test_a_common_density_gives_the_reference_B_and_keeps_E_and_k():
    """B = l / l_cg with l_cg = gamma / (rho g h0) (paper section 2): B scales with the density."""
    own = resolve_case(CASES["V10_l25"], SOLVER)[0]
    common = resolve_case(collapse.at_density(CASES["V10_l25"], "V100"), SOLVER)[0]
    reference = resolve_case(CASES["fig4b"], SOLVER)[0]
    assert own["B"] / reference["B"] == pytest.approx(930.0 / 963.0, rel=1e-12)
    assert common["B"] == reference["B"] and common["E"] == reference["E"] and common["k"] == reference["k"]
    assert common["viscosity"] == own["viscosity"] == 0.0093


def test_collapse_difference_of_manufactured_oils():
    """Zm = c sqrt(2E) T^(1/2): Zm / sqrt(2E) differs by the difference of the c at every T."""
    E = 4.0
    runs = {name: (power_run(c * math.sqrt(2 * E), n=0.0), E) for name, c in (("V10", 0.60), ("V50", 0.62), ("V100", 0.65))}
    d = collapse.collapse_difference(runs)
    assert d.value == pytest.approx(0.05, rel=1e-9) and d.details["pair"] == ("V100", "V10")
    assert d.details["relative"] == pytest.approx(0.05 / np.mean([0.60, 0.62, 0.65]), rel=1e-9)
    params = {n: {"E": E, "B": B, "length": 0.025, "fluid": n} for n, B in (("V10", 1.9), ("V50", 1.95), ("V100", 2.0))}
    own = {n: (runs[n][0], params[n]) for n in runs}
    common = {n: (runs["V100"][0], params["V100"]) for n in ("V10", "V50")}
    row = collapse.collapse_rows({"l25mm": ["V10", "V50", "V100"]}, own, common, "V100")[0]
    assert row["max_difference"] == pytest.approx(0.05) and row["common_max_difference"] == 0.0
    assert row["part_due_to_B"] == 1.0 and row["common_B"] == 2.0


def thresholds(E, T_prime, departure=0.05):
    return pd.DataFrame({"case": [f"c{i}" for i in range(len(E))], "E": E, "B": 2.0, "departure": departure,
                         "T_prime": T_prime})


def test_t_prime_exponent_of_an_exact_power_law():
    E = np.array([4.0, 11.4, 20.0, 43.9])
    fit = crossover.t_prime_exponent(thresholds(E, 0.25 * E**-1.5))
    assert list(fit.columns) == crossover.EXPONENT_COLUMNS
    r = fit.iloc[0]
    assert r["exponent"] == pytest.approx(-1.5, abs=1e-12) and r["prefactor"] == pytest.approx(0.25, rel=1e-12)
    assert r["ci_high"] - r["ci_low"] < 1e-10 and r["n_runs"] == 4
    bent = np.where(E > 35, 3.0, 1.0) * 0.25 * E**-1.5
    window = crossover.t_prime_exponent(thresholds(E, bent), E_max=35.0).iloc[0]
    assert window["exponent"] == pytest.approx(-1.5, abs=1e-12) and window["n_runs"] == 3
    assert window["E_window_max"] == 35.0 and window["E_max"] == 20.0
    assert crossover.t_prime_exponent(thresholds(E, bent)).iloc[0]["exponent"] > -1.5


def test_t_prime_exponent_interval_is_the_regression_interval():
    """Scattered runs: slope and 95 % interval as scipy.stats.linregress gives them (t with n - 2 dof)."""
    E = np.array([3.0, 5.0, 8.0, 12.0, 20.0, 35.0])
    scatter = np.array([1.05, 0.97, 1.02, 0.93, 1.06, 0.99])
    T_prime = 0.3 * E**-1.4 * scatter
    fit = crossover.t_prime_exponent(pd.concat([thresholds(E, T_prime, 0.01),
                                                thresholds(E[:2], T_prime[:2], 0.10)]))
    ref = stats.linregress(np.log(E), np.log(T_prime))
    half = stats.t.ppf(0.975, len(E) - 2) * ref.stderr
    r = fit.set_index("departure").loc[0.01]
    assert r["exponent"] == pytest.approx(ref.slope, rel=1e-12)
    assert (r["ci_low"], r["ci_high"]) == pytest.approx((ref.slope - half, ref.slope + half), rel=1e-12)
    assert r["paper_in_ci"] == (ref.slope - half <= -1.5 <= ref.slope + half)
    few = fit.set_index("departure").loc[0.10]
    assert math.isnan(few["exponent"]) and "need 3" in few["reason"]


def test_comparison_rows_for_the_claims():
    from test_comparison import tables

    ref = measures_row()
    sens = pd.DataFrame([ts.compare_runs("c", g, 60, ref, ref, power_run(1.0 + 0.001 * (g - 60)), power_run(1.0))
                         for g in (50, 60, 70)])
    exponent = crossover.t_prime_exponent(thresholds(np.array([4.0, 11.4, 43.9]), 0.25 * np.array([4.0, 11.4, 43.9])
                                                     ** -1.2))
    E = 4.0
    runs = {n: (power_run(c * math.sqrt(2 * E), n=0.0), {"E": E, "B": 2.0, "length": 0.025, "fluid": n})
            for n, c in (("V10", 0.60), ("V100", 0.65))}
    coll = pd.DataFrame(collapse.collapse_rows({"l25mm": ["V10", "V100"]}, runs, {"V10": runs["V100"]}, "V100"))
    values = computed_values(**tables(t_prime_exponent=exponent, tanner_sensitivity=sens, viscosity_collapse=coll))
    rows = comparison_table(values).set_index("id")
    assert rows.loc["tanner_gamma_similar", "computed"] == "similar"
    assert rows.loc["tanner_gamma_similar", "relative_difference"] == "match"
    assert "1.1 %" in values["tanner_gamma_similar"].reason or "1 %" in values["tanner_gamma_similar"].reason
    assert rows.loc["fig5_Tprime_exponent", "computed"] == pytest.approx(-1.2)
    assert rows.loc["fig5_Tprime_exponent", "reason"].endswith("unexplained")
    assert rows.loc["fig5_viscosity_collapse", "computed"] == pytest.approx(0.05)
    assert "100 % of it is due to the oils' B" in rows.loc["fig5_viscosity_collapse", "note"]


def test_fig3_lines_join_only_the_default_film_thickness(tmp_path, monkeypatch):
    """Paper Fig. 3 draws one series per oil: the delta ladders (and sharp runs) are markers on no line."""
    from elastocap.plotting import figures

    rows = []
    for fluid in ("V10", "V100"):
        for length in (0.02, 0.03, 0.04):
            rows.append(dict(fluid=fluid, length=length, h0=1.8e-4, E=10 * length / 0.02, B=2.0, contact="film",
                             delta=1e-2, t_star_s=100 * length, t_star_over_tau_r=50 * length, t_star_reason=""))
    for delta, length in ((1e-3, 0.03), (1e-1, 0.03), (3e-1, 0.04)):
        rows.append(dict(rows[-1], length=length, delta=delta, t_star_s=7.0 * delta, t_star_over_tau_r=3 * delta))
    rows.append(dict(rows[-1], contact="sharp", delta=math.nan, t_star_s=0.5, t_star_over_tau_r=0.2))
    captured = {}
    monkeypatch.setattr(figures.style, "save", lambda fig, *a, **k: captured.setdefault("fig", fig))
    caption = figures.fig3(pd.DataFrame(rows), tmp_path / "f3", default_delta=1e-2, default_contact="film")
    ax_a = captured["fig"].axes[0]
    lines = [ln for ln in ax_a.get_lines() if len(ln.get_xdata()) > 1]
    assert len(lines) == 2
    for line in lines:
        assert sorted(line.get_xdata()) == [20.0, 30.0, 40.0]
        assert set(line.get_ydata()) <= {2.0, 3.0, 4.0}
    ladder = [c for c in ax_a.collections if len(c.get_offsets())]
    assert sum(len(c.get_offsets()) for c in ladder) == 4
    assert "4 runs at other film thicknesses or with sharp contact" in caption
