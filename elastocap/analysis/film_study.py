"""The film model towards its sharp limit: how the results depend on the film thickness delta (model.md 3).

One row per film run, beside the sharp-model run with the same (E, B, k) when there is one: the first contact
(the first row labelled II or III, ``contact.film_regime``), the coalescence (first I or II -> III) and the end
of the coalesced stage (last III -> II) from the run's events, their difference (the lifetime of the coalesced
zone), tau_wait (``measures.tau_wait``), t*, the end state and, against the sharp run, the difference in Zm
at half and at twice the sharp contact time (before and just after contact). ``delta_fits`` fits tau_wait and
the zone lifetime as power laws of delta over the runs of each (E, B, k): the seepage through a film of
thickness delta argues for delta^-3.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from elastocap.analysis.primitives import interpolate_zm

COLUMNS = ["case", "E", "B", "k", "delta", "run_status", "t_contact", "t_coalesce", "t_zone_end", "zone_lifetime",
           "tau_wait", "tau_wait_reason", "t_star", "zm_end", "final_regime", "zm_film_static", "sharp_case",
           "sharp_run_status", "sharp_t_contact", "sharp_zm_end", "sharp_final_regime", "dzm_half_contact",
           "dzm_twice_contact"]
FIT_COLUMNS = ["E", "B", "k", "quantity", "n_runs", "delta_min", "delta_max", "exponent", "prefactor",
               "max_log_residual", "status", "reason"]


def _coalescence_and_zone_end(events):
    """The first transition into III (from I or II) and the last one out of it."""
    kinds = events["kind"].astype(str)
    into, out_of = events[kinds.str.endswith("->III")], events[kinds.str.startswith("III->")]
    return (float(into["T"].iloc[0]) if len(into) else math.nan,
            float(out_of["T"].iloc[-1]) if len(out_of) else math.nan)


def _zm_at(trajectory, T):
    """Zm at T (``primitives.interpolate_zm``: Hermite with the solver's speed); NaN past the run's end."""
    return float(interpolate_zm(trajectory, [T])[0])


def film_study(measures: pd.DataFrame, trajectories: dict, events: dict) -> pd.DataFrame:
    """The film runs of ``measures`` (column ``contact`` == 'film'), sorted by (E, B, delta descending).

    ``trajectories`` and ``events`` map case names to the run's tables (film runs and their sharp twins)."""
    if "contact" not in measures:
        return pd.DataFrame(columns=COLUMNS)
    film_runs = measures[measures["contact"] == "film"]
    sharp_runs = measures[measures["contact"] != "film"]
    rows = []
    for _, r in film_runs.iterrows():
        same = [np.isclose(sharp_runs[c], r[c], rtol=1e-12, atol=0) for c in ("E", "B", "k")]
        twin = sharp_runs[same[0] & same[1] & same[2]]
        t = twin.iloc[0] if len(twin) else None
        ev = events.get(r["case"], pd.DataFrame(columns=["T", "kind"]))
        coalesce, zone_end = _coalescence_and_zone_end(ev)
        row = {c: r.get(c, math.nan) for c in ("case", "E", "B", "k", "delta", "run_status", "t_contact",
                                               "tau_wait", "tau_wait_reason", "t_star", "zm_end", "final_regime",
                                               "zm_film_static")}
        row.update(t_coalesce=coalesce, t_zone_end=zone_end, zone_lifetime=zone_end - coalesce)
        if t is not None:
            tc = float(t["t_contact"])
            row.update(sharp_case=t["case"], sharp_run_status=t["run_status"], sharp_t_contact=tc,
                       sharp_zm_end=t["zm_end"], sharp_final_regime=t["final_regime"])
            if math.isfinite(tc) and r["case"] in trajectories and t["case"] in trajectories:
                film_run, sharp_run = trajectories[r["case"]], trajectories[t["case"]]
                row["dzm_half_contact"] = _zm_at(film_run, 0.5 * tc) - _zm_at(sharp_run, 0.5 * tc)
                row["dzm_twice_contact"] = _zm_at(film_run, 2.0 * tc) - _zm_at(sharp_run, 2.0 * tc)
        else:
            row.update(sharp_case="", sharp_run_status="no sharp run with these (E, B, k)")
        rows.append(row)
    out = pd.DataFrame(rows, columns=COLUMNS)
    return out.sort_values(["E", "B", "delta"], ascending=[True, True, False], kind="stable").reset_index(drop=True)


def delta_fits(study: pd.DataFrame, quantities=("tau_wait", "zone_lifetime"), min_runs=3) -> pd.DataFrame:
    """q = prefactor delta^exponent by least squares in logs, per (E, B, k) and quantity, over the runs where q
    is finite and positive, for the families run at two or more delta that touch; a family with fewer than
    ``min_runs`` such runs gets a row with its reason."""
    rows = []
    for (E, B, k), group in study.groupby(["E", "B", "k"], sort=True):
        if len(group) < 2 or not np.isfinite(group["t_contact"].astype(float)).any():
            continue
        for q in quantities:
            ok = group[np.isfinite(group[q].astype(float)) & (group[q].astype(float) > 0)]
            row = dict(E=E, B=B, k=k, quantity=q, n_runs=len(ok), delta_min=math.nan, delta_max=math.nan,
                       exponent=math.nan, prefactor=math.nan, max_log_residual=math.nan, status="ok", reason="")
            if len(ok) < min_runs:
                row.update(status="too_few_runs", reason=f"{len(ok)} runs with a finite {q}, need {min_runs}")
            else:
                x, y = np.log(ok["delta"].to_numpy(float)), np.log(ok[q].to_numpy(float))
                slope, intercept = np.polyfit(x, y, 1)
                row.update(delta_min=float(ok["delta"].min()), delta_max=float(ok["delta"].max()),
                           exponent=float(slope), prefactor=float(math.exp(intercept)),
                           max_log_residual=float(np.max(np.abs(y - (slope * x + intercept)))))
            rows.append(row)
    return pd.DataFrame(rows, columns=FIT_COLUMNS)
