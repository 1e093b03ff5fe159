"""How much the results depend on Tanner's Gamma (paper section 3: "simulations with 50 < Gamma < 70 give
similar results").

Gamma enters the model only through the Tanner constant k = Gamma h0 / (3 E l) of the dynamic contact angle
(docs/model.md, paper eqs. 3.4 and 3.6): a case at another Gamma is the same (E, B, h0/l) with k scaled by
Gamma / Gamma_ref. Each run at another Gamma is compared with the case's run at the reference Gamma: the
largest relative difference of Zm(T) over the common time range, and the relative changes in t*, T' and the
first-contact time, the final regime and run status, and the contact threshold E_c at fixed B.

"Similar" is decided by ``SIMILAR_TOL`` (the comparison's threshold for "far", ``comparison.FAR``), the
criterion written down before the runs were made (docs/results.md section 6.4): the same outcome (final
regime, run status, touching or not) and every change at most 10 %.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from elastocap.analysis.primitives import Measure, fail, interpolate_zm, trajectory_arrays
from elastocap.params import TANNER_GAMMA

SIMILAR_TOL = 0.10
TIMES = ("t_star", "t_prime", "t_contact")
COLUMNS = ["case", "tanner_gamma", "reference_gamma", "E", "B", "k", "run_status", "final_regime", "touched",
           "t_star", "t_prime", "t_contact", "E_c", "zm_max_rel_diff", "T_at_max_diff", "T_tanner",
           "zm_max_rel_diff_after_tanner", "t_star_rel_change", "t_prime_rel_change", "t_contact_rel_change",
           "E_c_rel_change", "same_outcome", "similar", "reason"]
CHECK_COLUMNS = ["check_final_regime", "check_run_status", "check_zm_max_rel_diff", "check_t_star_rel_change",
                 "check_t_prime_rel_change", "check_t_contact_rel_change", "check_similar", "resolutions_agree",
                 "check_reason"]


def case_tanner_gamma(case: dict):
    """Gamma of a configured case (``dynamics.cases`` entry): the dimensional block's tanner_gamma (default
    ``params.TANNER_GAMMA``) or the dimensionless one's; None for a case given by k alone."""
    if "dimensional" in case:
        return float(case["dimensional"].get("tanner_gamma", TANNER_GAMMA))
    block = case.get("dimensionless", {})
    return float(block["tanner_gamma"]) if "tanner_gamma" in block else None


def with_tanner_gamma(case: dict, gamma: float) -> dict:
    """A copy of the configured case at Tanner's Gamma = ``gamma``, everything else unchanged."""
    if case_tanner_gamma(case) is None:
        raise ValueError("the case gives k directly: it has no Gamma to change (give tanner_gamma and aspect)")
    form = "dimensional" if "dimensional" in case else "dimensionless"
    return {**case, form: {**case[form], "tanner_gamma": float(gamma)}}


def max_relative_difference(trajectory: pd.DataFrame, reference: pd.DataFrame, *, T_min=0.0) -> Measure:
    """max |Zm(T) - Zm_ref(T)| / Zm_ref(T) over the samples of both runs in their common range of T > T_min,
    each run evaluated there by ``primitives.interpolate_zm``; details give the T of the maximum and the range."""
    _, T1, _, _ = trajectory_arrays(trajectory)
    _, T0, _, _ = trajectory_arrays(reference)
    T1, T0 = T1[T1 > max(T_min, 0.0)], T0[T0 > max(T_min, 0.0)]
    if T1.size < 2 or T0.size < 2:
        return fail(f"fewer than two samples with T > {max(T_min, 0.0):g} in a run")
    lo, hi = max(T0[0], T1[0]), min(T0[-1], T1[-1])
    T = np.unique(np.concatenate([T0, T1]))
    T = T[(T >= lo) & (T <= hi)]
    if T.size == 0:
        return fail("the runs share no time range")
    z, z0 = interpolate_zm(trajectory, T), interpolate_zm(reference, T)
    rel = np.abs(z - z0) / z0
    i = int(np.nanargmax(rel))
    return Measure(float(rel[i]), details=dict(T=float(T[i]), T_from=float(lo), T_to=float(hi)))


def _rel_change(value, reference):
    value, reference = float(value), float(reference)
    if math.isfinite(value) and math.isfinite(reference) and reference != 0:
        return (value - reference) / abs(reference)
    return math.nan


def _touched(row):
    return bool(math.isfinite(float(row.get("t_contact", math.nan))))


def compare_runs(case, gamma, reference_gamma, measures: dict, reference_measures: dict,
                 trajectory: pd.DataFrame, reference_trajectory: pd.DataFrame) -> dict:
    """One row of the sensitivity table (``COLUMNS``): the run of ``case`` at ``gamma`` against the run at
    ``reference_gamma``; ``measures`` are the rows of ``studies.case.case_measures`` of the two runs."""
    m, r = measures, reference_measures
    diff = max_relative_difference(trajectory, reference_trajectory)
    T_tanner = float(r["k"]) ** 2 * float(r["E"])
    after = max_relative_difference(trajectory, reference_trajectory, T_min=T_tanner)
    row = dict(case=case, tanner_gamma=float(gamma), reference_gamma=float(reference_gamma), E=float(m["E"]),
               B=float(m["B"]), k=float(m["k"]), run_status=str(m["run_status"]),
               final_regime=str(m["final_regime"]), touched=_touched(m),
               **{name: float(m[name]) for name in TIMES}, E_c=math.nan,
               zm_max_rel_diff=diff.value, T_at_max_diff=diff.details.get("T", math.nan), T_tanner=T_tanner,
               zm_max_rel_diff_after_tanner=after.value,
               **{f"{name}_rel_change": _rel_change(m[name], r[name]) for name in TIMES}, E_c_rel_change=math.nan)
    problems = []
    for key in ("run_status", "final_regime"):
        if str(m[key]) != str(r[key]):
            problems.append(f"{key} {m[key]} (Gamma = {gamma:g}) vs {r[key]} (Gamma = {reference_gamma:g})")
    if _touched(m) != _touched(r):
        problems.append(f"touches: {_touched(m)} vs {_touched(r)}")
    row["same_outcome"] = not problems
    if not diff.ok:
        problems.append(f"Zm(T) not compared: {diff.reason}")
    elif diff.value > SIMILAR_TOL:
        problems.append(f"Zm(T) differs by {100 * diff.value:.3g} % at T = {row['T_at_max_diff']:.3g}")
    for name in TIMES:
        change, here, there = row[f"{name}_rel_change"], float(m[name]), float(r[name])
        if math.isfinite(here) != math.isfinite(there):
            problems.append(f"{name} exists at one Gamma only")
        elif math.isfinite(change) and abs(change) > SIMILAR_TOL:
            problems.append(f"{name} changes by {100 * change:+.3g} %")
    row["similar"] = not problems
    row["reason"] = "; ".join(problems)
    return row


def with_check(row: dict, check: dict) -> dict:
    """``row`` completed with ``CHECK_COLUMNS`` from ``check``, the same comparison at the second resolution:
    resolutions_agree when the two give the same outcome (final regime, status, contact) at this Gamma and the
    same answer to "similar"."""
    out = dict(row, check_final_regime=check["final_regime"], check_run_status=check["run_status"],
               check_zm_max_rel_diff=check["zm_max_rel_diff"],
               **{f"check_{name}_rel_change": check[f"{name}_rel_change"] for name in TIMES},
               check_similar=check["similar"], check_reason=check["reason"])
    out["resolutions_agree"] = bool(check["final_regime"] == row["final_regime"]
                                    and check["run_status"] == row["run_status"]
                                    and check["touched"] == row["touched"] and check["similar"] == row["similar"])
    return out


def compare_thresholds(gamma, reference_gamma, summary: dict, reference: dict) -> dict:
    """The sensitivity-table row of the contact threshold (``dynamics.survey.contact_threshold`` summaries)."""
    row = {c: math.nan for c in COLUMNS}
    E_c, E_ref = float(summary.get("E_threshold", math.nan)), float(reference.get("E_threshold", math.nan))
    row.update(case=f"contact_threshold_B{float(summary['B']):g}", tanner_gamma=float(gamma),
               reference_gamma=float(reference_gamma), B=float(summary["B"]), run_status=str(summary["status"]),
               final_regime="", touched=True, E_c=E_c, E_c_rel_change=_rel_change(E_c, E_ref))
    problems = []
    if str(summary["status"]) != "ok" or str(reference["status"]) != "ok":
        problems.append(f"threshold status {summary['status']} (Gamma = {gamma:g}) vs {reference['status']}: "
                        f"{summary.get('reason', '')} {reference.get('reason', '')}".strip())
    elif abs(row["E_c_rel_change"]) > SIMILAR_TOL:
        problems.append(f"E_c changes by {100 * row['E_c_rel_change']:+.3g} %")
    row["same_outcome"] = str(summary["status"]) == str(reference["status"])
    row["similar"] = not problems
    row["reason"] = "; ".join(problems)
    return row


def verdict(table: pd.DataFrame) -> tuple[str, str]:
    """("similar" | "differ" | "not computed", the numbers behind it) over the rows at Gamma != reference."""
    other = table[table["tanner_gamma"] != table["reference_gamma"]] if len(table) else table
    if not len(other):
        return "not computed", "no run at another Gamma"
    runs = other[~other["case"].astype(str).str.startswith("contact_threshold")]
    parts = []
    if len(runs):
        parts.append(f"largest relative difference in Zm(T) {100 * runs['zm_max_rel_diff'].max():.3g} %")
        for name in TIMES:
            c = runs[f"{name}_rel_change"].abs()
            if c.notna().any():
                parts.append(f"largest change in {name} {100 * c.max():.3g} %")
        parts.append(f"same outcome in {int(runs['same_outcome'].sum())} of {len(runs)} runs")
        if "resolutions_agree" in runs and runs["resolutions_agree"].notna().any():
            agree = runs["resolutions_agree"].astype("boolean")
            parts.append(f"outcome and verdict the same at the second resolution in {int(agree.sum())} of "
                         f"{int(agree.notna().sum())} runs")
    thr = other[other["case"].astype(str).str.startswith("contact_threshold")]
    for _, r in thr.iterrows():
        parts.append(f"E_c at Gamma = {r['tanner_gamma']:g}: {r['E_c']:.4g} ({100 * r['E_c_rel_change']:+.3g} %)")
    failing = other[~other["similar"].astype(bool)]
    text = "; ".join(parts)
    if len(failing):
        text += "; not similar: " + "; ".join(f"{r['case']} at Gamma = {r['tanner_gamma']:g}: {r['reason']}"
                                              for _, r in failing.iterrows())
        return "differ", text
    return "similar", text


__all__ = ["SIMILAR_TOL", "COLUMNS", "CHECK_COLUMNS", "with_check", "case_tanner_gamma", "with_tanner_gamma", "max_relative_difference",
           "compare_runs", "compare_thresholds", "verdict"]
