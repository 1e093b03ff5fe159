"""The paper's reported numbers (model.md section 5) set beside the computed ones.

Each row: id, figure, quantity, paper value, computed value, relative difference (numbers) or
match/differ (labels), and the definition used for the computed value. Values the computation cannot
provide (e.g. no run reached equilibrium) are written as missing with the reason in `note`, never as a
made-up number.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .measures import fit_scaling

PAPER = {
    "fig2_points": ("Fig. 2", "number of (E, B) pairs in the map", 120000),
    "fig2_example_I": ("Fig. 2", "regime at (E, B) = (7.2, 1.7)", "I"),
    "fig2_example_II": ("Fig. 2", "regime at (E, B) = (12, 1.9)", "II"),
    "fig2_example_III": ("Fig. 2", "regime at (E, B) = (192, 3.9)", "III"),
    "fig2_I_upper_B2": ("Fig. 2", "upper E of regime I at B = 2 (paper: I for E <~ 10)", 10.0),
    "fig2_III_lower_B2": ("Fig. 2", "lowest E of regime III at B = 2 (paper: III for E >~ 100)", 100.0),
    "fig2_coexist_lo_B2": ("Fig. 2", "I/II coexistence, lower E at B = 2", 10.0),
    "fig2_coexist_hi_B2": ("Fig. 2", "I/II coexistence, upper E at B = 2", 30.0),
    "fig2_edge_small_B": ("Fig. 2", "exponent of the regime-I upper edge E(B), small B", -1.0),
    "fig2_edge_large_B": ("Fig. 2", "exponent of the regime-I upper edge E(B), B >> 1", 1.0),
    "fig3_rigid": ("Fig. 3(b)", "t*/tau_r for B^2 E <~ 10", 3.6),
    "fig3_viscoelastic": ("Fig. 3(b)", "t*/tau_ve for B^2 E >~ 10", 1.0),
    "fig5_alpha": ("Fig. 5", "early prefactor alpha in Zm = alpha sqrt(2 E T)", 0.65),
    "fig5_Tprime": ("Fig. 5", "prefactor c of T' = c E^(-3/2)", 0.25),
    "fig5_zm_prime": ("Fig. 5", "zm / l_ec at T'", 0.5),
    "fig5_max_E": ("Fig. 5", "largest E whose run reaches equilibrium", 35.0),
    "fig6_early_exponent": ("Fig. 6", "early exponent", 0.5),
    "fig6_early_prefactor": ("Fig. 6", "early prefactor c in Zm = c sqrt(2E) T^n", 0.65),
    "fig6_wedge_exponent": ("Fig. 6", "wedge exponent", 1.0 / 3.0),
    "fig6_wedge_prefactor": ("Fig. 6", "wedge prefactor", 0.28),
    "fig6_late_exponent": ("Fig. 6", "late exponent", 1.0 / 13.0),
    "fig6_late_prefactor": ("Fig. 6", "late prefactor (numerics)", 0.11),
    "fig6_contact": ("Fig. 6", "time T at which the sheets touch", 0.118),
    "fig6_touch": ("Fig. 6", "do the tips touch in the E = 11.4, B = 2 run", "yes"),
    "contact_threshold_B2": ("Fig. 4", "smallest E at B = 2 whose run touches (paper: E = 11.4 touches)", 11.4),
    "fig4a_final": ("Fig. 4(a)", "final regime of the E = 6.8, B = 1.8 run", "I"),
    "fig4b_final": ("Fig. 4(b)", "final regime of the E = 11.4, B = 2 run", "II"),
    "fig4c_final": ("Fig. 4(c)", "final regime of the E = 43.9, B = 2.8 run", "III"),
}

COLUMNS = ["id", "figure", "quantity", "paper", "computed", "relative_difference", "note", "reason"]

# Why a computed value differs from the paper's (shown where they differ by more than 10 % or not at all
# comparably); mechanisms found while building the pipeline, not fitted corrections.
REASONS = {
    "fig2_example_II": "at (12, 1.9) a II branch needs a tensile tip force; only I is admissible with compressive contact",
    "fig2_I_upper_B2": "the linear-plate statics (Table 1) keep I to larger E than the paper's map, which used nonlinear statics",
    "fig2_III_lower_B2": "the linear-plate statics (Table 1); the paper's map used nonlinear statics",
    "fig2_coexist_lo_B2": "no I/II coexistence below B = 6.9 with compressive contact; with tensile tips II coexists with all of I",
    "fig2_coexist_hi_B2": "no I/II coexistence below B = 6.9 with compressive contact; with tensile tips II coexists with all of I",
    "fig2_edge_small_B": "the edge E_I(B) is curved on 1 < B < 3; a local slope over a stated window, not an asymptote",
    "fig3_rigid": "the runs keep Tanner's dynamic angle, which slows the rise; 3.6 tau_r is the theta_d = 0 rigid value",
    "fig3_viscoelastic": "the paper's t* ~ tau_ve is an order-of-magnitude scaling; this is the median ratio",
    "fig5_alpha": "with Tanner's law alpha is a function of T/(k^2 E), not a constant; a windowed fit averages it",
    "fig5_Tprime": "T' depends on the departure threshold (here analysis.t_prime_departure), which the paper does not state",
    "fig5_zm_prime": "follows T' and its threshold",
    "fig5_max_E": "sharp runs stall once the tips seal or touch inside; film runs reach equilibrium where liquid can seep in",
    "fig6_early_exponent": "the early window starts at the constant-speed stage (theta_d near pi/2), where Zm grows faster than T^(1/2)",
    "fig6_early_prefactor": "prefactor of a free-exponent fit; not comparable when the exponent differs",
    "fig6_wedge_exponent": "the local exponent drifts continuously; a fixed window gives a window-dependent slope",
    "fig6_wedge_prefactor": "follows the wedge window",
    "fig6_late_exponent": "the run settles (equilibrium) instead of following a T^(1/13) law: no contact, so no wedge creep",
    "fig6_late_prefactor": "follows the late window",
    "fig6_contact": "E for l = 25 mm, h0 = 0.18 mm is just below the computed contact threshold at B = 2",
    "fig6_touch": "E for l = 25 mm, h0 = 0.18 mm is just below the computed contact threshold at B = 2",
    "fig4b_final": "no contact below the threshold, so the run settles in I, the only static branch there",
    "fig4c_final": "the sharp run seals in II (the static map has only II here) and cannot coalesce from the tip",
}


def _row_at_B(regime_map, B):
    Bs = np.unique(regime_map["B"].to_numpy(float))
    b = Bs[np.argmin(np.abs(np.log(Bs / B)))]
    return regime_map[regime_map["B"] == b].sort_values("E"), b


def _example_regimes(profiles, E, B):
    sel = profiles[np.isclose(profiles["E"], E) & np.isclose(profiles["B"], B)]
    regimes = sel.drop_duplicates("branch")["regime"].tolist()
    return "+".join(regimes) if regimes else "none"


def _measure(measures, case, column):
    row = measures[measures["case"] == case]
    if row.empty or column not in row:
        return math.nan, f"case {case!r} or column {column!r} not in the measures table"
    value = float(row[column].iloc[0])
    reason_col = column.rsplit("_", 1)[0] + "_reason" if column.startswith("fit_") else f"{column}_reason"
    reason = str(row[reason_col].iloc[0]) if reason_col in row and isinstance(row[reason_col].iloc[0], str) else ""
    return value, reason


def _final_regime(measures, case):
    row = measures[measures["case"] == case]
    if row.empty:
        return math.nan, f"case {case!r} not in the measures table"
    r = row.iloc[0]
    note = f"case {case}: run status {r.get('run_status', '')}; static branches at its (E, B): {r.get('static_regimes', '')}"
    force = r.get("tip_force_end", math.nan)
    if isinstance(force, (int, float)) and force < 0:
        note += f"; final tip force {force:.3g} (tensile: held by the sealed liquid, inadmissible in the statics)"
    return str(r.get("final_regime", "")), note


def _touch(measures, case):
    row = measures[measures["case"] == case]
    if row.empty or "h_tip_min" not in row:
        return math.nan, f"case {case!r} or column 'h_tip_min' not in the measures table"
    r = row.iloc[0]
    if float(r["h_tip_min"]) <= 0.0:
        return "yes", f"first contact at T = {float(r['t_contact']):.4g}"
    return "no", f"closest approach min H(0) = {float(r['h_tip_min']):.4g} at T = {float(r['T_h_tip_min']):.4g}"


def computed_values(*, regime_map, example_profiles, edge_exponents, measures, fig6_case, examples,
                    fig4_cases=(), contact_threshold=None):
    """id -> (value, note) for every row of PAPER."""
    out = {"fig2_points": (len(regime_map), "grid points in results/statics/regime_map.parquet")}
    for (E, B), key in zip(examples, ("fig2_example_I", "fig2_example_II", "fig2_example_III")):
        out[key] = (_example_regimes(example_profiles, E, B), "every admissible branch at the exact point")
    row, b = _row_at_B(regime_map, 2.0)
    E_I = row.loc[row["has_I"], "E"]
    out["fig2_I_upper_B2"] = (float(E_I.max()) if len(E_I) else math.nan, f"largest grid E with regime I at B = {b:.4g}")
    E_III = row.loc[row["has_III"], "E"]
    out["fig2_III_lower_B2"] = (float(E_III.min()) if len(E_III) else math.nan, f"smallest grid E with regime III at B = {b:.4g}")
    both = row.loc[row["has_I"] & row["has_II"], "E"]
    note = f"grid points with both I and II at B = {b:.4g}" if len(both) else f"no I/II coexistence at B = {b:.4g}"
    out["fig2_coexist_lo_B2"] = (float(both.min()) if len(both) else math.nan, note)
    out["fig2_coexist_hi_B2"] = (float(both.max()) if len(both) else math.nan, note)
    fits = edge_exponents.set_index("window")
    for key, window in (("fig2_edge_small_B", "small_B"), ("fig2_edge_large_B", "large_B")):
        if window in fits.index:
            r = fits.loc[window]
            out[key] = (float(r["exponent"]), f"fit of ln E_I against ln B for {r['B_min']:g} <= B <= {r['B_max']:g}")
        else:
            out[key] = (math.nan, f"no {window} window in the edge fits")

    m = measures
    settled = m[m["run_status"] == "equilibrium"] if "run_status" in m else m.iloc[:0]
    small, large = settled[settled["B2E"] <= 10], settled[settled["B2E"] > 10]
    out["fig3_rigid"] = (float(small["t_star_over_tau_r"].median()) if len(small) else math.nan,
                         f"median over {len(small)} settled runs with B^2 E <= 10")
    out["fig3_viscoelastic"] = (float(large["t_star"].median()) if len(large) else math.nan,
                                f"median t*/tau_ve over {len(large)} settled runs with B^2 E > 10")
    alphas = m["alpha"].dropna() if "alpha" in m else pd.Series(dtype=float)
    out["fig5_alpha"] = (float(alphas.median()) if len(alphas) else math.nan,
                         f"median over {len(alphas)} runs of the fixed-exponent 1/2 fit over the 'early' window")
    tp = fit_scaling(m["E"], m["t_prime"], -1.5) if "t_prime" in m else None
    out["fig5_Tprime"] = ((tp.value, f"geometric mean of T' E^(3/2) over {tp.details.get('n_points', 0)} runs")
                          if tp is not None and not tp.reason else (math.nan, "no T' measured"))
    zp = m["zm_prime_over_lec"].dropna() if "zm_prime_over_lec" in m else pd.Series(dtype=float)
    out["fig5_zm_prime"] = (float(zp.median()) if len(zp) else math.nan, f"median over {len(zp)} runs")
    if len(settled):
        top = settled.loc[settled["E"].idxmax()]
        how = f"{top.get('contact', 'sharp')} model, case {top.get('case', '')}"
        out["fig5_max_E"] = (float(top["E"]), f"largest E among the {len(settled)} of {len(m)} runs with status "
                                               f"'equilibrium' ({how}; E up to {m['E'].max():.4g} run)")
    else:
        out["fig5_max_E"] = (math.nan, f"none of {len(m)} runs reached an equilibrium")
    for key, col in (("fig6_early_exponent", "fit_early_exponent"), ("fig6_early_prefactor", "fit_early_prefactor"),
                     ("fig6_wedge_exponent", "fit_wedge_exponent"), ("fig6_wedge_prefactor", "fit_wedge_prefactor"),
                     ("fig6_late_exponent", "fit_late_exponent"), ("fig6_late_prefactor", "fit_late_prefactor"),
                     ("fig6_contact", "t_contact")):
        out[key] = _measure(m, fig6_case, col)
    out["fig6_touch"] = _touch(m, fig6_case)
    for key, case in zip(("fig4a_final", "fig4b_final", "fig4c_final"), fig4_cases):
        out[key] = _final_regime(m, case)
    if contact_threshold is not None and len(contact_threshold):
        c = contact_threshold.iloc[0]
        if c.get("status", "") == "ok":
            out["contact_threshold_B2"] = (float(c["E_threshold"]),
                                           f"bisection: no contact at E = {float(c['E_below']):.4g}, contact at "
                                           f"E = {float(c['E_above']):.4g} (h0/l = {float(c['aspect']):g})")
        else:
            out["contact_threshold_B2"] = (math.nan, f"{c.get('status', '')}: {c.get('reason', '')}")
    return out


def comparison_table(computed: dict) -> pd.DataFrame:
    rows = []
    for key, (figure, quantity, paper) in PAPER.items():
        value, note = computed.get(key, (math.nan, "not computed"))
        if isinstance(paper, str):
            rel = "match" if value == paper else "differ"
        else:
            rel = (value - paper) / abs(paper) if isinstance(value, (int, float)) and math.isfinite(value) else math.nan
        far = rel == "differ" or (isinstance(rel, float) and (math.isnan(rel) or abs(rel) > 0.10))
        rows.append({"id": key, "figure": figure, "quantity": quantity, "paper": paper, "computed": value,
                     "relative_difference": rel, "note": note, "reason": REASONS.get(key, "") if far else ""})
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
