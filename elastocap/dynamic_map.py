"""The dynamic regime map: where the dynamics end over the (E, B) plane, beside the statics.

Each point of a grid (the statics grid's form, ``config.grid_axis``) is one run of ``dynamics.simulate`` to rest
(or to the clamp), with k = Gamma h0 / (3 E l) at each point from ``tanner_gamma`` and ``aspect`` = h0/l (or a
fixed ``k``). From the trajectory alone (``analysis.measures``): the final regime (film states carry the sharp
labels of ``contact.film_regime``), the first contact, tau_wait and t*. The end state is matched against every
admissible static branch at the same (E, B) (``statics.search.equilibria_at``): the branch nearest in Zm, its
regime, and how the dynamics relate to the statics:

* ``same``: the run ends on the only static branch (same regime, |dZm| <= ``MATCH_TOL``);
* ``selected``: several static branches coexist and the run ends on one of them;
* ``not_static``: the run ends at rest in a regime or at a height no admissible static branch has;
* ``not_at_rest``: the run did not end at rest (its status says why).

A point whose run fails is a row with its status and reason, never a gap.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

from elastocap.analysis.measures import t_contact, t_star, tau_wait
from elastocap.grids import grid_axis
from elastocap.dynamics.options import SolverOptions
from elastocap.dynamics.simulate import simulate
from elastocap.dynamics.status import RunStatus
from elastocap.params import tanner_constant
from elastocap.statics.search import equilibria_at

MATCH_TOL = 0.02
"""Largest |Zm_end - Zm_static| for a run to count as ending on a static branch (film states sit O(delta) from
the sharp statics)."""

COLUMNS = ["point", "E", "B", "k", "contact", "delta", "run_status", "reason", "final_regime", "zm_end", "zc_end",
           "h_tip_end", "static_regime", "static_zm", "static_regimes", "n_static", "dzm_static", "relation",
           "t_contact", "tau_wait", "t_star", "t_star_over_tau_ve", "t_star_over_tau_r", "n_steps", "n_rejected",
           "cpu_s"]


def map_points(cfg: dict) -> pd.DataFrame:
    """The grid of ``dynamics.map`` (E varying fastest), with k at each point."""
    E, B = np.meshgrid(grid_axis(cfg["grid"]["E"]), grid_axis(cfg["grid"]["B"]), indexing="xy")
    E, B = E.ravel(), B.ravel()
    if cfg.get("k") is not None:
        k = np.full(E.size, float(cfg["k"]))
    else:
        k = np.array([tanner_constant(e, cfg["aspect"], cfg["tanner_gamma"]) for e in E])
    film = cfg["contact"] == "film"
    return pd.DataFrame({"point": np.arange(E.size), "E": E, "B": B, "k": k, "contact": cfg["contact"],
                         "delta": cfg["delta"] if film else math.nan})


def _relation(status, final, zm_end, statics):
    if status != RunStatus.EQUILIBRIUM and status != RunStatus.FILLED:
        return "not_at_rest", None
    if status == RunStatus.FILLED:
        branch = statics[statics["regime"] == "filled"] if len(statics) else statics
        return ("same" if len(branch) else "not_static"), None
    same_regime = statics[statics["regime"] == final] if len(statics) else statics
    if not len(same_regime):
        return "not_static", None
    i = int(np.argmin(np.abs(same_regime["zm"].to_numpy(float) - zm_end)))
    branch = same_regime.iloc[i]
    if abs(float(branch["zm"]) - zm_end) > MATCH_TOL:
        return "not_static", branch
    return ("same" if len(statics) == 1 else "selected"), branch


def run_point(point: dict, options: SolverOptions, allow_tensile=False) -> dict:
    """One map point: the run, its measures and its relation to the statics (module docstring)."""
    row = {c: point.get(c, math.nan) for c in ("point", "E", "B", "k", "contact", "delta")}
    start = time.process_time()
    try:
        result = simulate(point["E"], point["B"], k=point["k"], contact=point["contact"],
                          delta=None if point["contact"] != "film" else point["delta"], options=options,
                          profile_times=[])
    except (ValueError, ArithmeticError, RuntimeError) as exc:
        row.update(run_status="error", reason=f"{type(exc).__name__}: {exc}", cpu_s=time.process_time() - start)
        return row
    cpu = time.process_time() - start
    tr = result.trajectory
    last = tr.iloc[-1]
    status = result.status
    row.update(run_status=str(status), reason="" if status.is_success else result.message,
               final_regime=str(last["regime"]), zm_end=float(last["zm"]), zc_end=float(last["zc"]),
               h_tip_end=float(last["h_tip"]), n_steps=result.n_steps, n_rejected=result.n_rejected, cpu_s=cpu)
    statics = pd.DataFrame(equilibria_at(point["E"], point["B"], allow_tensile=allow_tensile))
    row["n_static"] = len(statics)
    row["static_regimes"] = "+".join(statics["regime"]) if len(statics) else "none"
    relation, branch = _relation(status, row["final_regime"], row["zm_end"], statics)
    row["relation"] = relation
    if branch is not None:
        row.update(static_regime=str(branch["regime"]), static_zm=float(branch["zm"]),
                   dzm_static=row["zm_end"] - float(branch["zm"]))
    contact = t_contact(tr)
    row["t_contact"] = contact.value
    wait = tau_wait(tr, run_status=str(status))
    row["tau_wait"] = wait.value
    ts = t_star(tr) if status == RunStatus.EQUILIBRIUM else None
    row["t_star"] = ts.value if ts is not None else math.nan
    row["t_star_over_tau_ve"] = row["t_star"]
    row["t_star_over_tau_r"] = row["t_star"] * point["B"] ** 2 * point["E"]
    return row


def run_chunk(points: pd.DataFrame, options: SolverOptions, allow_tensile=False) -> pd.DataFrame:
    """Every point of ``points`` (one row each, in order)."""
    rows = [run_point(p, options, allow_tensile) for p in points.to_dict("records")]
    return pd.DataFrame(rows, columns=COLUMNS)


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """Counts of statuses, final regimes and relations, and the ranges of t*/tau_ve and tau_wait."""
    rows = [("n_points", len(table))]
    for column in ("run_status", "final_regime", "relation"):
        for value, count in table[column].fillna("").value_counts().sort_index().items():
            rows.append((f"{column}={value}", int(count)))
    for column in ("t_star_over_tau_ve", "tau_wait", "cpu_s"):
        v = table[column].astype(float)
        v = v[np.isfinite(v)]
        rows.append((f"{column}_min", float(v.min()) if len(v) else math.nan))
        rows.append((f"{column}_max", float(v.max()) if len(v) else math.nan))
    rows.append(("cpu_s_total", float(table["cpu_s"].astype(float).sum())))
    return pd.DataFrame(rows, columns=["quantity", "value"])
