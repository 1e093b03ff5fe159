"""Sweeps of dynamic runs: the smallest E at which the rising liquid brings the tips into contact.

At fixed Bond number B and aspect ratio h0/l (the paper's sheets and gap), varying E means varying the
stiffness; the Tanner constant follows as k = Gamma (h0/l) / (3 E) (paper eq. 3.4). A run "touches" when
the sharp model records I -> II (or an interior contact) before it settles or reaches ``t_end``.
"""

from __future__ import annotations

import math

import pandas as pd

from elastocap.dynamics.simulate import simulate
from elastocap.dynamics.status import SUCCESS
from elastocap.params import tanner_constant

TOUCH_EVENTS = ("I->II", "interior_contact")


def touches(E, B, k, *, t_end, n_nodes, rtol):
    """(touched, min H(0) before contact or to the end, T of the first contact or of the minimum, status)."""
    run = simulate(E, B, k=k, contact="sharp", t_end=t_end, n_nodes=n_nodes, rtol=rtol, profile_times=[])
    tr = run.trajectory
    ev = run.events
    hit = ev[ev["kind"].isin(TOUCH_EVENTS)] if len(ev) else ev
    touched = bool(len(hit)) or run.status == "interior_contact"
    if not len(tr):
        return False, math.nan, math.nan, run.status
    if touched and len(hit):
        T_mark = float(hit["T"].iloc[0])
    else:
        i = int(tr["h_tip"].to_numpy().argmin())
        T_mark = float(tr["T"].iloc[i])
    return touched, float(tr["h_tip"].min()), T_mark, run.status


def contact_threshold(B, aspect, *, tanner_gamma, E_lo, E_hi, rel_tol=0.01, t_end=2.0, n_nodes=41,
                      rtol=1e-6):
    """Bisection in log E for the smallest E whose run touches, bracketed by [E_lo, E_hi].

    Returns (summary dict, table of every run). The summary gives the bracket [E_below, E_above]; it is
    written with a status, never as a number, when the bracket does not hold (no contact at E_hi, or
    contact already at E_lo).
    """
    rows = []

    failed = []

    def run(E):
        k = tanner_constant(E, aspect, tanner_gamma)
        touched, h_min, T_mark, status = touches(E, B, k, t_end=t_end, n_nodes=n_nodes, rtol=rtol)
        rows.append(dict(E=E, B=B, k=k, touched=touched, h_tip_min=h_min, T_mark=T_mark, run_status=status))
        if not touched and status not in SUCCESS:
            failed.append(f"E = {E:.6g}: {status}")
        return touched

    summary = dict(B=B, aspect=aspect, tanner_gamma=tanner_gamma, E_below=math.nan, E_above=math.nan,
                   E_threshold=math.nan, status="ok", reason="")
    lo, hi = float(E_lo), float(E_hi)
    if run(lo):
        summary.update(status="bracket_failed", reason=f"the run at E_lo = {lo:g} already touches")
    elif not run(hi):
        summary.update(status="bracket_failed", reason=f"the run at E_hi = {hi:g} does not touch")
    else:
        while hi / lo > 1 + rel_tol:
            mid = math.sqrt(lo * hi)
            if run(mid):
                hi = mid
            else:
                lo = mid
        summary.update(E_below=lo, E_above=hi, E_threshold=math.sqrt(lo * hi))
    if failed:
        summary.update(status="run_failed", reason="runs that stopped before touching or settling: "
                       + "; ".join(failed))
    table = pd.DataFrame(rows, columns=["E", "B", "k", "touched", "h_tip_min", "T_mark", "run_status"])
    return summary, table.sort_values("E", kind="stable").reset_index(drop=True)
