"""The paper's reported numbers (``elastocap.paper``) set beside the computed ones, with reasons computed too.

Each row: id, figure, quantity, paper value, computed value, relative difference (numbers) or match/differ
(labels), the definition used for the computed value (``note``) and, where the two differ by more than 10 %
or in kind, a ``reason``. A reason is built from the numbers of the result tables that explain the difference
(the admissibility conventions, the rigid rise with the same contact law, the departure thresholds, the
contact threshold, the film thickness, ...), or says "unexplained": never a fixed sentence. Values the
computation cannot provide are missing with the reason in ``note``, never a made-up number.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from elastocap import paper
from elastocap.analysis.power_laws import TOL as PLATEAU_TOL
from elastocap.analysis.film_thickness import spread
from elastocap.analysis.measures import t_star
from elastocap.analysis.options import DEFAULT_ANALYSIS, AnalysisOptions
from elastocap.analysis.tanner_sensitivity import SIMILAR_TOL, verdict as tanner_verdict
from elastocap.grids import nearest_in_log, rows_at_nearest_B
from elastocap.rigid import early_prefactor, early_prefactor_time, rigid_rise

PAPER = paper.REPORTED
COLUMNS = ["id", "figure", "quantity", "paper", "computed", "relative_difference", "note", "reason"]
FAR = 0.10


@dataclass(frozen=True)
class Computed:
    value: object
    note: str = ""
    reason: str = ""


def _row_at_B(regime_map, B):
    rows, b = rows_at_nearest_B(regime_map, B)
    return rows.sort_values("E"), b


def _example_regimes(profiles, E, B):
    sel = profiles[np.isclose(profiles["E"], E) & np.isclose(profiles["B"], B)]
    regimes = sel.drop_duplicates("branch")["regime"].tolist()
    return "+".join(regimes) if regimes else "none"


def _case(measures, case):
    row = measures[measures["case"] == case]
    return row.iloc[0] if len(row) else None


def _conventions_summary(conventions, regime_I="present"):
    """Per tip-force reading (compressive / any), the numbers behind the three statements: the first row with
    that reading of "regime I" (present: any I branch; alone: I only), else the first row."""
    if conventions is None or not len(conventions):
        return {}
    out = {}
    for force, group in conventions.groupby("tip_force", sort=True):
        pick = group[group["regime_I"] == regime_I] if "regime_I" in group else group
        out[force] = (pick if len(pick) else group).iloc[0]
    return out


def _tip_force(text):
    try:
        values = [float(v) for v in str(text).split(";") if v.strip()]
    except ValueError:
        return math.nan
    values = [v for v in values if math.isfinite(v)]
    return values[0] if values else math.nan


STATEMENT_COLUMNS = {"I_upper": "I_for_E_below_10", "coexist": "I_II_coexist_10_to_30", "example": "II_at_12_1p9"}
"""The fig2_conventions.csv column that says whether a convention reproduces the paper's statement."""


def _conventions_reason(conventions, what):
    summary = _conventions_summary(conventions)
    if not summary:
        return "unexplained (no convention table)"
    n, good = len(conventions), int(conventions["all_three"].astype(bool).sum())
    parts = []
    for force, r in summary.items():
        if what == "I_upper":
            parts.append(f"{force} contact force: I (present) up to E = {float(r['E_I_upper']):.3g}")
        elif what == "coexist":
            lo, hi = float(r["coexist_E_min"]), float(r["coexist_E_max"])
            span = "none" if not math.isfinite(lo) else f"E = {lo:.3g} to {hi:.3g}"
            parts.append(f"{force} contact force: I/II coexistence at B = {float(r['B_row']):.3g}: {span}")
        elif what == "example":
            f = _tip_force(r["example_II_tip_force"])
            parts.append(f"{force} contact force: {r['example_regimes']}"
                         + (f" (II tip force {f:.3g})" if math.isfinite(f) else ""))
    holds = conventions[conventions[STATEMENT_COLUMNS[what]].astype(bool)] if what in STATEMENT_COLUMNS else None
    if holds is not None and len(holds):
        this = (f"this statement holds under {len(holds)} of {n} conventions (e.g. {holds['convention'].iloc[0]}), "
                f"but {good} of {n} give all three")
    else:
        this = f"no convention reproduces this statement; {good} of {n} give all three"
    return ("; ".join(parts) + f" (linear statics, fig2_conventions.csv); {this}"
            + ("" if good else "; the nonlinear free-boundary problem the paper says it solved (Kim & Mahadevan "
                               "2006, paper section 2) is not computed here, so the rest is unexplained"))


def _edge_reason(edge, window, exponent_paper):
    if edge is None or not len(edge) or "E_edge" not in edge:
        return "unexplained"
    e = edge[np.isfinite(edge["E_edge"].astype(float))].sort_values("B")
    lo, hi = window
    sel = e[(e["B"] >= lo) & (e["B"] <= hi)]
    if len(sel) < 3:
        return "unexplained"
    B, y = sel["B"].to_numpy(float), np.log(sel["E_edge"].to_numpy(float))
    slopes = np.gradient(y, np.log(B))
    text = (f"the local slope d ln E_I / d ln B runs from {slopes.min():.3g} to {slopes.max():.3g} across "
            f"{lo:g} <= B <= {hi:g} (regime_I_edge.csv)")
    if slopes.min() <= exponent_paper <= slopes.max():
        at = float(np.interp(exponent_paper, *(np.array([slopes, B])[:, np.argsort(slopes)])))
        return text + (f"; it equals {exponent_paper:g} near B = {at:.3g} only, so a fit over the window averages "
                       "a curved edge")
    return text + f"; it never reaches {exponent_paper:g} there: unexplained"


def _threshold_reason(values, paper_value, spread):
    """Whether the paper's value lies within the spread of ``values`` over the departure thresholds."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size and v.min() <= paper_value <= v.max():
        return (f"T' depends on the departure threshold, which the paper does not state, and the paper's "
                f"{paper_value:g} lies within the spread over thresholds: {spread}")
    return f"the paper's {paper_value:g} lies outside the spread over departure thresholds ({spread}): unexplained"


def _rigid_t_star_over_tau_r(E, B, k, T_end):
    T = np.geomspace(1e-8 * T_end, T_end, 2000)
    zm = rigid_rise(E, B, k, T)
    speed = np.gradient(zm, T)
    ts = t_star(pd.DataFrame({"T": T, "zm": zm, "dzm_dT": speed}), settled_exponent=1.0)
    return ts.value * B * B * E


def _stage(power_laws, case, stage, column):
    if power_laws is None or not len(power_laws):
        return Computed(math.nan, "no power-law table")
    row = power_laws[(power_laws["case"] == case) & (power_laws["stage"] == stage)]
    if row.empty:
        return Computed(math.nan, f"no {stage} row for case {case}")
    r = row.iloc[0]
    if r["status"] != "plateau":
        return Computed(math.nan, f"{r['status']} for case {case}", f"{r['status']}: {r['reason']}")
    return Computed(float(r[column]), f"plateau of n(T) = d ln Zm/d ln T for {r['T_from']:.3g} <= T <= {r['T_to']:.3g}")


def _post_contact_plateau(power_laws, row, case):
    """The exponent of the first plateau of n(T) after the first contact of ``case`` (any stage)."""
    if row is None:
        return Computed(math.nan, "no touching case (figures.fig6_touching_case)")
    tc = float(row.get("t_contact", math.nan))
    if not math.isfinite(tc):
        return Computed(math.nan, f"case {case} does not touch")
    if power_laws is None or not len(power_laws):
        return Computed(math.nan, "no power-law table")
    p = power_laws[(power_laws["case"] == case) & power_laws["T_from"].astype(float).ge(tc)
                   & power_laws["status"].isin(["plateau", "secondary"])].sort_values("T_from")
    if p.empty:
        return Computed(math.nan, f"no plateau of n(T) after the contact at T = {tc:.3g}",
                        f"no plateau of n(T) after the contact at T = {tc:.3g} (power_laws.csv)")
    r = p.iloc[0]
    late = paper.STAGES["late"][0]
    near = p[(p["exponent"].astype(float) - late).abs() <= PLATEAU_TOL]
    stage = (f"a plateau at n = {float(near.iloc[0]['exponent']):.3g} over {near.iloc[0]['T_from']:.3g} to "
             f"{near.iloc[0]['T_to']:.3g}" if len(near) else
             f"no plateau of n(T) within {PLATEAU_TOL:g} of 1/13 after contact")
    return Computed(float(r["exponent"]),
                    f"case {case} (E = {float(row['E']):.3g}, B = {float(row['B']):.3g}): plateau of n(T) after the "
                    f"contact at T = {tc:.3g}, for {r['T_from']:.3g} <= T <= {r['T_to']:.3g}",
                    f"after contact n(T) = {float(r['exponent']):.3g} over {r['T_from']:.3g} to {r['T_to']:.3g} "
                    f"(tau_wait = {float(row.get('tau_wait', math.nan)):.3g}; {len(p)} plateau(s) after contact); "
                    f"{stage} (power_laws.csv)")


def threshold_row_at_B(table, B):
    """The row of a per-B table (contact_threshold.csv) whose B is nearest to ``B`` in ln B; its only row when
    it has no B column; None for no table."""
    if table is None or not len(table):
        return None
    if "B" not in table.columns:
        return table.iloc[0]
    return table.iloc[nearest_in_log(table["B"], B)]


def _t_prime_exponent(table, departure):
    """The free fit of ln T' against ln E (crossover.t_prime_exponent) at the threshold nearest ``departure``,
    over all runs; fits over a narrower E window (E_window_max finite) are quoted in the reason."""
    if table is None or not len(table):
        return Computed(math.nan, "no T' exponent table")
    window = table["E_window_max"].astype(float) if "E_window_max" in table else pd.Series(math.inf, index=table.index)

    def listing(t):
        return "; ".join(f"n = {r['exponent']:.3g} [{r['ci_low']:.3g}, {r['ci_high']:.3g}] at {100 * r['departure']:g} %"
                         for _, r in t.sort_values("departure").iterrows())

    full, narrow = table[~np.isfinite(window)], table[np.isfinite(window)]
    f = full.set_index("departure")
    d = min(f.index, key=lambda x: abs(x - departure))
    r = f.loc[d]
    every = listing(full)
    note = (f"least squares of ln T' on ln E over {int(r['n_runs'])} runs (E = {r['E_min']:.3g} to {r['E_max']:.3g}, "
            f"B = {r['B_min']:.3g} to {r['B_max']:.3g}) at a {100 * d:g} % departure, "
            f"{100 * r['confidence']:g} % intervals: {every}")
    paper_n = float(r["paper_exponent"])
    inside = [f"{100 * x['departure']:g} %" + ("" if math.isinf(float(x.get("E_window_max", math.inf))) else
                                                f" (E <= {float(x['E_window_max']):g})")
              for _, x in table.iterrows() if bool(x["paper_in_ci"])]
    alt = "".join(f"; over E <= {w:g} only: {listing(narrow[narrow['E_window_max'] == w])}"
                  for w in sorted(narrow["E_window_max"].unique()))
    if inside:
        reason = (f"the paper's {paper_n:g} lies within the {100 * r['confidence']:g} % interval at " + ", ".join(inside)
                  + f" ({every}{alt})")
    else:
        reason = f"the paper's {paper_n:g} lies outside the interval at every threshold ({every}{alt}): unexplained"
    return Computed(float(r["exponent"]), note, reason)


def _viscosity_collapse(table):
    """The largest difference of Zm / sqrt(2E) between oils at equal T over the groups (collapse.collapse_rows)."""
    if table is None or not len(table):
        return Computed(math.nan, "no group of cases differing only in the oil")
    ok = table[np.isfinite(table["max_difference"].astype(float))]
    if not len(ok):
        return Computed(math.nan, "; ".join(table["reason"].astype(str)))
    top = ok.loc[ok["max_difference"].astype(float).idxmax()]
    groups = "; ".join(
        f"{r['group']}: {float(r['max_difference']):.3g} (max relative {100 * float(r['max_relative']):.3g} %), "
        f"{float(r['common_max_difference']):.3g} at the common B = {float(r['common_B']):.4g}" for _, r in ok.iterrows())
    part = float(top["part_due_to_B"])
    return Computed(float(top["max_difference"]),
                    f"group {top['group']} ({top['pair']}) at T = {float(top['T_at_max']):.3g}; rerun at the "
                    f"{top['common_B_fluid']} B the difference is "
                    f"{float(top['common_max_difference']):.3g}, so {100 * part:.4g} % of it is due to the oils' B "
                    f"(viscosity_collapse.csv); per group: {groups}")


def _tanner_gamma(table):
    """The verdict of the Gamma study against the criterion fixed before it ran (tanner_sensitivity.verdict)."""
    if table is None or not len(table):
        return Computed(math.nan, "no Tanner sensitivity table")
    value, text = tanner_verdict(table)
    gammas = ", ".join(f"{g:g}" for g in sorted(table["tanner_gamma"].dropna().unique()))
    note = (f"Gamma = {gammas} against each case's own Gamma: same final regime, status and contact, and every "
            f"change at most {100 * SIMILAR_TOL:g} % (tanner_sensitivity.csv)")
    return Computed(value, note, text)


def _fig2_values(regime_map, example_profiles, edge_exponents, examples, conventions, edge, fold_points=None):
    """Fig. 2 (statics): the grid, the example points' regimes, the regime bounds at B = 2, the conventions and
    the regime-I edge exponents."""
    out = {}
    nE, nB = regime_map["E"].nunique(), regime_map["B"].nunique()
    out["fig2_points"] = Computed(len(regime_map), "grid points in results/statics/regime_map.parquet",
                                  f"the grid is {nE} x {nB} (statics.grid)")
    keys = ("fig2_example_I", "fig2_example_II", "fig2_example_III")
    for (E, B), key in zip(examples, keys):
        reason = _conventions_reason(conventions, "example") if key == "fig2_example_II" else "unexplained"
        out[key] = Computed(_example_regimes(example_profiles, E, B), "every admissible branch at the exact point",
                            reason)
    out.update(_fig2_bounds_B2(regime_map, conventions))
    out.update(_fig2_folds(fold_points, conventions))
    out["fig2_conventions"] = _fig2_conventions(conventions)
    out.update(_fig2_edge(edge_exponents, edge))
    return out


def _fig2_folds(fold_points, conventions):
    """Fig. 2's coexistence from the exact fold curves (statics.folds.special_points: fold_points.csv)."""
    if fold_points is None or not len(fold_points):
        return {"fig2_coexist_lowest_B": Computed(math.nan, "no fold_points table"),
                "fig2_I_fold_cusp_B": Computed(math.nan, "no fold_points table")}
    points = fold_points.set_index(["kind", "regime"])
    low, cusp = points.loc[("coexistence_lowest_B", "I+I+II")], points.loc[("cusp", "I")]
    return {"fig2_coexist_lowest_B": Computed(
                float(low["B"]), f"I + I + II from B = {float(low['B']):.10g} (E = {float(low['E']):.6g}), where the "
                f"admissible regime-I fold meets the H(0) = 0 edge (fold_points.csv); none at B = 2",
                "the fold curves are exact (p = dp/ds = 0); " + _conventions_reason(conventions, "coexist")),
            "fig2_I_fold_cusp_B": Computed(
                float(cusp["B"]), f"cusp at (E, B) = ({float(cusp['E']):.10g}, {float(cusp['B']):.10g}), zm = "
                f"{float(cusp['zm']):.6g} (fold_points.csv): no regime-I fold, so no two I branches, below it")}


def _fig2_bounds_B2(regime_map, conventions):
    out = {}
    row, b = _row_at_B(regime_map, 2.0)
    E_I = row.loc[row["has_I"], "E"]
    out["fig2_I_upper_B2"] = Computed(float(E_I.max()) if len(E_I) else math.nan,
                                      f"largest grid E with regime I at B = {b:.4g}",
                                      _conventions_reason(conventions, "I_upper"))
    E_III = row.loc[row["has_III"], "E"]
    out["fig2_III_lower_B2"] = Computed(float(E_III.min()) if len(E_III) else math.nan,
                                        f"smallest grid E with regime III at B = {b:.4g}", "unexplained")
    both = row.loc[row["has_I"] & row["has_II"], "E"]
    note = f"grid points with both I and II at B = {b:.4g}" if len(both) else f"no I/II coexistence at B = {b:.4g}"
    coexist_reason = _conventions_reason(conventions, "coexist")
    out["fig2_coexist_lo_B2"] = Computed(float(both.min()) if len(both) else math.nan, note, coexist_reason)
    out["fig2_coexist_hi_B2"] = Computed(float(both.max()) if len(both) else math.nan, note, coexist_reason)
    return out


def _fig2_conventions(conventions):
    if conventions is None or not len(conventions):
        return Computed(math.nan, "no convention table")
    good = conventions[conventions["all_three"].astype(bool)]
    best = int(conventions[list(STATEMENT_COLUMNS.values())].sum(axis=1).max())
    return Computed("some" if len(good) else "none", f"{len(good)} of {len(conventions)} conventions (fig2_conventions.csv)",
                    f"the best reading gets {best} of the three statements; " + _conventions_reason(conventions, "coexist"))


def _fig2_edge(edge_exponents, edge):
    out = {}
    fits = edge_exponents.set_index("window")
    for key, window, exponent in (("fig2_edge_small_B", "small_B", -1.0), ("fig2_edge_large_B", "large_B", 1.0)):
        if window in fits.index:
            r = fits.loc[window]
            out[key] = Computed(float(r["exponent"]), f"fit of ln E_I against ln B for {r['B_min']:g} <= B <= "
                                f"{r['B_max']:g}", _edge_reason(edge, (float(r["B_min"]), float(r["B_max"])), exponent))
        else:
            out[key] = Computed(math.nan, f"no {window} window in the edge fits")
    return out


def _runs_at_rest(measures, default_delta):
    """The runs at rest (sharp, and film at ``default_delta`` when given) and the phrase that says so."""
    m = measures
    rest = m[m["run_status"] == "equilibrium"] if "run_status" in m else m.iloc[:0]
    if default_delta is not None and "delta" in rest:
        rest = rest[np.isclose(rest["delta"].astype(float), default_delta) | ~np.isfinite(rest["delta"].astype(float))]
    which = "" if default_delta is None else f" (film at the default delta = {default_delta:g}, and sharp)"
    return rest, which


def _fig3_values(measures, default_delta, film_thickness):
    """Fig. 3: t* in units of tau_r for B^2 E <= 10 (against the rigid rise) and of tau_ve above."""
    rest, which = _runs_at_rest(measures, default_delta)
    small, large = rest[rest["B2E"] <= 10], rest[rest["B2E"] > 10]
    if len(small):
        rigid = [_rigid_t_star_over_tau_r(r["E"], r["B"], r["k"], 50.0 / (r["B"] ** 2 * r["E"]))
                 for _, r in small.iterrows()]
        rigid0 = [_rigid_t_star_over_tau_r(r["E"], r["B"], 0.0, 50.0 / (r["B"] ** 2 * r["E"])) for _, r in small.iterrows()]
        computed, with_tanner, without = float(small["t_star_over_tau_r"].median()), np.median(rigid), np.median(rigid0)
        reason = (f"the rigid-sheet rise with each run's own Tanner law has t*/tau_r = {with_tanner:.3g} "
                  f"(median; {without:.3g} with theta_d = 0)")
        if abs(computed / with_tanner - 1) <= FAR and abs(without / paper.T_STAR_RIGID - 1) <= FAR:
            reason += (f": the runs are within {100 * abs(computed / with_tanner - 1):.2g} % of the rigid rise with "
                       "their Tanner law, and without it the rigid rise gives the paper's value: the difference is "
                       "that of the dynamic contact angle")
        else:
            reason += ": unexplained"
    else:
        reason = "no run at rest with B^2 E <= 10"
    out = {"fig3_rigid": Computed(float(small["t_star_over_tau_r"].median()) if len(small) else math.nan,
                                  f"median over {len(small)} runs at rest with B^2 E <= 10{which}", reason)}
    ratio = large["t_star"].astype(float)
    reason = (f"t*/tau_ve spans {ratio.min():.3g} to {ratio.max():.3g} over {len(ratio)} runs at rest with "
              f"B^2 E > 10 ({', '.join(sorted(set(str(c) for c in large.get('contact', []))))})"
              if len(ratio) else "no run at rest with B^2 E > 10")
    if film_thickness is not None and len(film_thickness):
        s = spread(film_thickness)
        if s["n"]:
            reason += (f"; touching cases reach t* = tau_ve at a film delta_eff = {s['geometric_mean']:.3g} h0 "
                       f"(geometric mean of {s['n']}, {s['min']:.3g} to {s['max']:.3g}; film_thickness.csv)")
    out["fig3_viscoelastic"] = Computed(float(ratio.median()) if len(ratio) else math.nan,
                                        f"median t*/tau_ve over {len(ratio)} runs at rest with B^2 E > 10{which}",
                                        reason)
    return out


def _fig5_alpha(measures, early_window):
    """The t' at which the exact early prefactor alpha(t') equals the paper's 0.65 (Fig. 5 a)."""
    t065 = early_prefactor_time(paper.ALPHA)
    m = measures
    tk = m[(m["k"] > 0)] if "k" in m else m.iloc[:0]
    if len(tk) and early_window is not None:
        lo = (early_window[0] / (tk["k"] ** 2 * tk["E"])).min()
        hi = (early_window[1] / (tk["k"] ** 2 * tk["E"])).max()
        a_lo, a_hi = early_prefactor(np.array([lo, hi]))
        note = (f"exact alpha(t') of the gravity-free rigid rise (rigid.early_prefactor_time); the early window "
                f"{early_window[0]:g} <= T <= {early_window[1]:g} spans t' = {lo:.3g} to {hi:.3g} over {len(tk)} runs, "
                f"where alpha = {a_lo:.3g} to {a_hi:.3g}")
    else:
        note = "exact alpha(t') of the gravity-free rigid rise (rigid.early_prefactor_time)"
    return Computed(float(t065), note)


def _fig5_t_prime(t_prime_fits, t_prime_departure):
    """T' = c E^(-3/2) and zm / l_ec at T' (Fig. 5 inset) at the configured departure, with the spread over the
    departure thresholds (crossover.t_prime_prefactor)."""
    if t_prime_fits is None or not len(t_prime_fits):
        return {"fig5_Tprime": Computed(math.nan, "no T' table"), "fig5_zm_prime": Computed(math.nan, "no T' table")}
    f = t_prime_fits.set_index("departure")
    d5 = min(f.index, key=lambda d: abs(d - t_prime_departure))
    spread_c = "; ".join(f"c = {f.loc[d, 'prefactor']:.3g} [{f.loc[d, 'ci_low']:.3g}, {f.loc[d, 'ci_high']:.3g}] "
                         f"at {100 * d:g} %" for d in f.index)
    spread_z = "; ".join(f"{f.loc[d, 'zm_over_lec']:.3g} at {100 * d:g} %" for d in f.index)
    return {"fig5_Tprime": Computed(float(f.loc[d5, "prefactor"]),
                                    f"geometric mean of T' E^(3/2) over {int(f.loc[d5, 'n_runs'])} runs at a "
                                    f"{100 * d5:g} % departure from the rigid rise with the same Tanner law",
                                    _threshold_reason(f["prefactor"], paper.REPORTED["fig5_Tprime"][2], spread_c)),
            "fig5_zm_prime": Computed(float(f.loc[d5, "zm_over_lec"]), f"at {100 * d5:g} % departure",
                                      _threshold_reason(f["zm_over_lec"], paper.REPORTED["fig5_zm_prime"][2],
                                                        f"zm/l_ec = {spread_z}"))}


def _fig5_max_E(measures, default_delta):
    """The largest E among the runs at rest (the paper's Fig. 5 reaches E = 40), with the statuses by model."""
    m = measures
    rest, which = _runs_at_rest(m, default_delta)
    if not len(rest):
        return Computed(math.nan, f"none of {len(m)} runs came to rest")
    top = rest.loc[rest["E"].idxmax()]
    statuses = m.groupby(m.get("contact", pd.Series("sharp", index=m.index)))["run_status"].agg(
        lambda s: ", ".join(f"{v} {c}" for v, c in s.value_counts().sort_index().items()))
    at_rest = int((m["run_status"] == "equilibrium").sum())
    return Computed(float(top["E"]), f"largest E among the {len(rest)} runs at rest{which} "
                    f"({at_rest} of {len(m)} runs at rest in all) "
                    f"(case {top['case']}, {top.get('contact', '')})",
                    "statuses by model: " + "; ".join(f"{k}: {v}" for k, v in statuses.items()))


def _fig5_values(measures, early_window, t_prime_fits, t_prime_departure, t_prime_exponent, viscosity_collapse,
                 default_delta):
    """Fig. 5: alpha(t'), T' with its prefactor and free exponent, the collapse of the oils and the E range."""
    return {"fig5_alpha_t": _fig5_alpha(measures, early_window), **_fig5_t_prime(t_prime_fits, t_prime_departure),
            "fig5_Tprime_exponent": _t_prime_exponent(t_prime_exponent, t_prime_departure),
            "fig5_viscosity_collapse": _viscosity_collapse(viscosity_collapse),
            "fig5_max_E": _fig5_max_E(measures, default_delta)}


def _fig6_contact(row, case, contact_threshold):
    """Whether the Fig. 6 case touches and when, with its closest approach and the contact threshold at B = 2."""
    if row is None:
        missing = Computed(math.nan, f"case {case!r} not in the measures table")
        return {"fig6_contact": missing, "fig6_touch": missing}
    thr = threshold_row_at_B(contact_threshold, 2.0)
    thr_text = (f"the contact threshold at B = 2 is E = {float(thr['E_threshold']):.4g}" if thr is not None
                and thr.get("status", "") == "ok" else "no contact threshold computed")
    touched = math.isfinite(float(row.get("t_contact", math.nan)))
    approach = f"closest approach min H(0) = {float(row['h_tip_min']):.4g} at T = {float(row['T_h_tip_min']):.4g}"
    why = f"{approach}; case E = {float(row['E']):.4g}, {thr_text}"
    return {"fig6_contact": Computed(float(row["t_contact"]) if touched else math.nan,
                                     "first row labelled II or III" if touched else "the sheets never touch", why),
            "fig6_touch": Computed("yes" if touched else "no", approach, why)}


def _fig6_values(measures, power_laws, fig6_case, touching_case, contact_threshold):
    """Fig. 6: the plateau exponents and prefactors of the Fig. 6 case (power_laws.csv), the plateau after contact
    of the touching case, and whether the Fig. 6 case touches."""
    out = {}
    for stage in ("early", "wedge", "late"):
        out[f"fig6_{stage}_exponent"] = _stage(power_laws, fig6_case, stage, "exponent")
        out[f"fig6_{stage}_prefactor"] = _stage(power_laws, fig6_case, stage, "prefactor")
    out["fig6_touching_late"] = _post_contact_plateau(
        power_laws, _case(measures, touching_case) if touching_case else None, touching_case)
    out.update(_fig6_contact(_case(measures, fig6_case), fig6_case, contact_threshold))
    return out


def _contact_threshold_values(contact_threshold):
    """The contact threshold E_c at B = 2 (the row of contact_threshold.csv nearest B = 2)."""
    thr = threshold_row_at_B(contact_threshold, 2.0)
    if thr is None:
        return {}
    if thr.get("status", "") != "ok":
        return {"contact_threshold_B2": Computed(math.nan, f"{thr.get('status', '')}: {thr.get('reason', '')}")}
    return {"contact_threshold_B2": Computed(
        float(thr["E_threshold"]), f"bisection: no contact at E = {float(thr['E_below']):.4g}, contact at "
        f"E = {float(thr['E_above']):.4g} (h0/l = {float(thr['aspect']):g}, sharp model)", "unexplained")}


def _fig4_values(measures, fig4_cases):
    """Fig. 4: the final regime of each of the three Fig. 4 cases, with its events and static branches."""
    out = {}
    for key, case in zip(("fig4a_final", "fig4b_final", "fig4c_final"), fig4_cases):
        r = _case(measures, case)
        if r is None:
            out[key] = Computed(math.nan, f"case {case!r} not in the measures table")
            continue
        events = str(r.get("events", "")) or "none"
        out[key] = Computed(str(r.get("final_regime", "")),
                            f"case {case} ({r.get('contact', '')}): {r.get('run_status', '')}",
                            f"events {events}; static branches at its (E, B): {r.get('static_regimes', '')}")
    return out


def computed_values(*, regime_map, example_profiles, edge_exponents, measures, fig6_case, examples,
                    fig4_cases=(), contact_threshold=None, conventions=None, power_laws=None, t_prime_fits=None,
                    film_thickness=None, edge=None, analysis: AnalysisOptions = DEFAULT_ANALYSIS,
                    default_delta=None, touching_case=None, t_prime_exponent=None,
                    tanner_sensitivity=None, viscosity_collapse=None, fold_points=None):
    """id -> Computed(value, note, reason) for every row of PAPER (module docstring): the values of each figure
    and claim group, one function each. ``analysis``: the options the measures were read with (the early fit
    window and the T' departure)."""
    return {**_fig2_values(regime_map, example_profiles, edge_exponents, examples, conventions, edge, fold_points),
            **_fig3_values(measures, default_delta, film_thickness),
            **_fig5_values(measures, dict(analysis.fits).get("early"), t_prime_fits, analysis.t_prime_departure,
                           t_prime_exponent, viscosity_collapse, default_delta),
            "tanner_gamma_similar": _tanner_gamma(tanner_sensitivity),
            **_fig6_values(measures, power_laws, fig6_case, touching_case, contact_threshold),
            **_contact_threshold_values(contact_threshold),
            **_fig4_values(measures, fig4_cases)}


def comparison_table(computed: dict) -> pd.DataFrame:
    rows = []
    for key, (figure, quantity, paper_value) in PAPER.items():
        c = computed.get(key, Computed(math.nan, "not computed"))
        value = c.value
        if paper_value is None:
            rel = math.nan
            far = False
        elif isinstance(paper_value, str):
            rel = "match" if value == paper_value else "differ"
            far = rel == "differ"
        else:
            rel = ((value - paper_value) / abs(paper_value)
                   if isinstance(value, (int, float)) and math.isfinite(value) else math.nan)
            far = math.isnan(rel) or abs(rel) > FAR
        rows.append({"id": key, "figure": figure, "quantity": quantity,
                     "paper": "—" if paper_value is None else paper_value, "computed": value,
                     "relative_difference": rel, "note": c.note, "reason": c.reason if far else ""})
    return pd.DataFrame(rows, columns=COLUMNS)


def markdown_table(frame: pd.DataFrame) -> str:
    """A plain Markdown table of ``frame`` (floats to 4 significant digits, missing values as an em dash)."""
    def fmt(v):
        if isinstance(v, (float, np.floating)):
            return "—" if math.isnan(v) else f"{v:.4g}"
        return str(v)

    cols = list(frame.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + " --- |" * len(cols)]
    lines += ["| " + " | ".join(fmt(v) for v in rec) + " |" for rec in frame.itertuples(index=False)]
    return "\n".join(lines) + "\n"


def to_markdown(table: pd.DataFrame) -> str:
    """The comparison table as Markdown, relative differences as signed percentages."""
    def rel(v):
        return f"{v:+.1%}" if isinstance(v, float) and math.isfinite(v) else ("—" if isinstance(v, float) else str(v))

    shown = table[COLUMNS[1:]].copy()
    shown["relative_difference"] = [rel(v) for v in table["relative_difference"]]
    return markdown_table(shown)
