"""An effective film thickness from the paper's t* ~ tau_ve (Fig. 3(b), B^2 E >~ 10, touching sheets included).

For each family of film runs with the same (E, B, k) and several film thicknesses delta, t*/tau_ve (the run's
own t*, ``measures.t_star``) as a function of delta. Matching rule: delta_eff is the delta at which t*/tau_ve
equals the paper's ``target`` (1: t* = tau_ve), by linear interpolation of ln(t*/tau_ve) in ln delta between the
two runs that bracket it; a family whose runs do not bracket it gets a status and reason instead. delta is in
units of h0; ``h0`` converts it to micrometres.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

COLUMNS = ["E", "B", "k", "cases", "n_runs", "deltas", "t_star_over_tau_ve", "target", "delta_eff",
           "delta_eff_um", "status", "reason"]


def effective_thickness(study: pd.DataFrame, *, target=1.0, h0=0.18e-3, min_runs=2) -> pd.DataFrame:
    """One row per (E, B, k) family of ``study`` (the film study: case, E, B, k, delta, t_star, t_contact),
    for the families that touch (finite t_contact at some delta)."""
    rows = []
    for (E, B, k), group in study.groupby(["E", "B", "k"], sort=True):
        if not np.isfinite(group["t_contact"].astype(float)).any():
            continue
        g = group.sort_values("delta")
        ts = g["t_star"].astype(float).to_numpy()
        d = g["delta"].astype(float).to_numpy()
        ok = np.isfinite(ts) & (ts > 0)
        row = dict(E=E, B=B, k=k, cases=" ".join(g["case"]), n_runs=int(ok.sum()),
                   deltas=" ".join(f"{v:g}" for v in d[ok]), t_star_over_tau_ve=" ".join(f"{v:.4g}" for v in ts[ok]),
                   target=target, delta_eff=math.nan, delta_eff_um=math.nan, status="ok", reason="")
        if ok.sum() < min_runs:
            row.update(status="too_few_runs", reason=f"{int(ok.sum())} runs with a t*, need {min_runs}")
            rows.append(row)
            continue
        x, y = np.log(d[ok]), np.log(ts[ok]) - math.log(target)
        cross = np.flatnonzero(np.sign(y[:-1]) * np.sign(y[1:]) <= 0)
        if cross.size == 0:
            side = "above" if y[0] > 0 else "below"
            row.update(status="not_bracketed",
                       reason=f"t*/tau_ve is {side} {target:g} for every delta in [{d[ok].min():g}, {d[ok].max():g}]"
                              f" ({ts[ok].min():.3g} to {ts[ok].max():.3g})")
        else:
            i = int(cross[0])
            xe = x[i] if y[i] == y[i + 1] else x[i] + (0 - y[i]) * (x[i + 1] - x[i]) / (y[i + 1] - y[i])
            row.update(delta_eff=math.exp(xe), delta_eff_um=math.exp(xe) * h0 * 1e6)
            if cross.size > 1:
                row["reason"] = f"t*/tau_ve crosses {target:g} {cross.size} times; the smallest delta is taken"
        rows.append(row)
    return pd.DataFrame(rows, columns=COLUMNS)


def spread(table: pd.DataFrame) -> dict:
    """delta_eff over the families that bracket the target: geometric mean, min, max (units of h0 and um)."""
    v = table["delta_eff"].astype(float)
    v = v[np.isfinite(v) & (v > 0)]
    if not len(v):
        return dict(n=0, geometric_mean=math.nan, min=math.nan, max=math.nan)
    return dict(n=int(len(v)), geometric_mean=float(np.exp(np.log(v).mean())), min=float(v.min()),
                max=float(v.max()))
