"""The dynamic regime map: where the dynamics end over the (E, B) plane, beside the statics.

Each point of a grid (``options.MapOptions.grid``, the statics grid's form) is one run of ``dynamics.simulate`` to
rest (or to the clamp), with k = Gamma h0 / (3 E l) at each point from ``tanner_gamma`` and ``aspect`` = h0/l
(or a fixed ``k``). From the trajectory alone (``analysis.measures``): the final regime (film states carry the
sharp labels of ``contact.film_regime``), whether the sheets touched on the way (``touched``: the label reached
II or III) and coalesced (``coalesced``: the label reached III), the first contact, tau_wait and t*. The end
state is matched against every admissible static branch at the same (E, B) (``statics.grid.solve_points``) by
one rule, ``analysis.measures.matching_equilibrium`` (the branch nearest in Zm), and the dynamics relate to the
statics as:

* ``same``: the nearest branch is the only one, with the run's label and |dZm| <= ``MATCH_TOL``;
* ``selected``: several static branches coexist and the run ends on one of them (label and |dZm| as above);
* ``not_static``: the run ends at rest in a regime or at a height no admissible static branch has;
* ``not_at_rest``: the run did not end at rest (its status says why).

A run that ends filled is labelled ``filled`` (the clamp reached), matched against the filled branch.
A point whose run fails is a row with its ``RunStatus`` and reason, never a gap; a run that raises is
``initialisation_failed`` with the exception as the reason (``simulate`` raises only before its first step).
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np
import pandas as pd

from elastocap.analysis.measures import CONTACT_REGIMES, matching_equilibrium, t_contact, t_star, tau_wait
from elastocap.dynamics.options import SolverOptions
from elastocap.dynamics.simulate import simulate
from elastocap.dynamics.status import RunStatus
from elastocap.params import tanner_constant
from elastocap.statics.grid import solve_points
from elastocap.studies.options import MapOptions

_log = logging.getLogger(__name__)

MATCH_TOL = 0.02
"""Largest |Zm_end - Zm_static| for a run to count as ending on a static branch (film states sit O(delta) from
the sharp statics)."""

AT_REST = (RunStatus.EQUILIBRIUM, RunStatus.FILLED)

COLUMNS = ["point", "E", "B", "k", "contact", "delta", "run_status", "reason", "final_regime", "zm_end", "zc_end",
           "h_tip_end", "static_regime", "static_zm", "static_regimes", "n_static", "dzm_static", "relation",
           "touched", "coalesced", "t_contact", "tau_wait", "t_star", "t_star_over_tau_ve", "t_star_over_tau_r",
           "static_residual", "static_distance", "rest_zm", "verified", "n_steps", "n_rejected", "cpu_s"]

STATIC_COLUMNS = ["static_regime", "static_zm", "static_regimes", "n_static", "dzm_static", "relation"]


def map_points(options: MapOptions) -> pd.DataFrame:
    """The map's grid (E varying fastest), with k at each point (``options`` may be a ``dynamics.map``
    section)."""
    options = MapOptions.from_section(options)
    E, B = options.grid.points()
    return points_at(E, B, options)


def points_at(E, B, options: MapOptions) -> pd.DataFrame:
    """Map points at the given (E, B) pairs with the map's k, contact model and delta (``point`` numbered 0..)."""
    options = MapOptions.from_section(options)
    E, B = np.asarray(E, dtype=float), np.asarray(B, dtype=float)
    if options.k is not None:
        k = np.full(E.size, float(options.k))
    else:
        k = np.array([tanner_constant(e, options.aspect, options.tanner_gamma) for e in E])
    is_film = options.contact == "film"
    return pd.DataFrame({"point": np.arange(E.size), "E": E, "B": B, "k": k, "contact": options.contact,
                         "delta": options.delta if is_film else math.nan})


def map_options(section: dict, solver: dict) -> SolverOptions:
    """The solver options of the map's runs from a ``dynamics.map`` section (``MapOptions.solver_options``)."""
    return MapOptions.from_section(section).solver_options(solver)


def statics_at(E, B, allow_tensile=False) -> list[pd.DataFrame]:
    """Every admissible static branch at each (E, B) (exact, verified by collocation), one table per point."""
    E, B = np.atleast_1d(np.asarray(E, dtype=float)), np.atleast_1d(np.asarray(B, dtype=float))
    equilibria, _ = solve_points(np.arange(E.size), E, B, allow_tensile=allow_tensile)
    return [equilibria[equilibria["point"] == i].reset_index(drop=True) for i in range(E.size)]


def end_label(row: dict) -> str:
    """The label a run's end state is matched by: ``filled`` at the clamp, else its final regime."""
    return "filled" if row["run_status"] == RunStatus.FILLED else str(row["final_regime"])


def relate(row: dict, statics: pd.DataFrame) -> dict:
    """``row`` (a run) with its static columns: the nearest static branch in Zm and the relation."""
    row = dict(row)
    row["n_static"] = len(statics)
    row["static_regimes"] = "+".join(statics["regime"]) if len(statics) else "none"
    if row["run_status"] not in AT_REST:
        row["relation"] = "not_at_rest"
        return row
    nearest = matching_equilibrium(statics, row["E"], row["B"], row["zm_end"])
    if not nearest.ok:
        row["relation"] = "not_static"
        return row
    regime = nearest.details["regime"]
    row.update(static_regime=regime, static_zm=nearest.value, dzm_static=row["zm_end"] - nearest.value)
    on_branch = regime == end_label(row) and abs(row["dzm_static"]) <= MATCH_TOL
    row["relation"] = ("same" if len(statics) == 1 else "selected") if on_branch else "not_static"
    return row


def run_point(point: dict, options: SolverOptions) -> dict:
    """One map point's run and its measures (module docstring), without the static columns (``relate``)."""
    row = {c: point.get(c, math.nan) for c in ("point", "E", "B", "k", "contact", "delta")}
    start = time.process_time()
    try:
        result = simulate(point["E"], point["B"], k=point["k"], contact=point["contact"],
                          delta=None if point["contact"] != "film" else point["delta"], options=options,
                          profile_times=[], analytic_rows=False)
    except (ValueError, ArithmeticError, RuntimeError) as exc:
        row.update(run_status=RunStatus.INITIALISATION_FAILED, reason=f"simulate raised {type(exc).__name__}: {exc}",
                   touched=False, coalesced=False, verified=False, cpu_s=time.process_time() - start)
        return row
    cpu = time.process_time() - start
    tr = result.trajectory
    last = tr.iloc[-1]
    status = result.status
    labels = set(tr["regime"].astype(str))
    row.update(run_status=status, reason="" if status.is_success else result.message,
               final_regime=str(last["regime"]), zm_end=float(last["zm"]), zc_end=float(last["zc"]),
               h_tip_end=float(last["h_tip"]), touched=bool(labels & set(CONTACT_REGIMES)),
               coalesced="III" in labels, n_steps=result.n_steps, n_rejected=result.n_rejected, cpu_s=cpu,
               **result.rest.as_dict())
    row["t_contact"] = t_contact(tr).value
    row["tau_wait"] = tau_wait(tr, run_status=str(status)).value
    ts = t_star(tr) if status == RunStatus.EQUILIBRIUM else None
    row["t_star"] = ts.value if ts is not None else math.nan
    row["t_star_over_tau_ve"] = row["t_star"]
    row["t_star_over_tau_r"] = row["t_star"] * point["B"] ** 2 * point["E"]
    return row


def as_table(rows: list[dict]) -> pd.DataFrame:
    """Map rows as a table of ``COLUMNS`` (statuses as their strings)."""
    table = pd.DataFrame(rows, columns=COLUMNS)
    table["run_status"] = table["run_status"].map(str)
    return table


def run_chunk(points: pd.DataFrame, options: SolverOptions, allow_tensile=False) -> pd.DataFrame:
    """Every point of ``points`` (one row each, in order), related to the statics at its (E, B); one INFO log
    line a point (its status and CPU), so a chunk's log shows how far it got."""
    statics = statics_at(points["E"], points["B"], allow_tensile)
    rows = []
    for k, (p, s) in enumerate(zip(points.to_dict("records"), statics), start=1):
        rows.append(relate(run_point(p, options), s))
        _log.info("point %d/%d E=%.6g B=%.6g: %s, %.3f s CPU", k, len(points), p["E"], p["B"],
                  rows[-1]["run_status"], rows[-1]["cpu_s"])
    return as_table(rows)


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """Counts of statuses, final regimes and relations, and the ranges of t*/tau_ve and tau_wait."""
    rows = [("n_points", len(table))]
    for column in ("run_status", "final_regime", "relation", "touched", "coalesced"):
        for value, count in table[column].astype(str).fillna("").value_counts().sort_index().items():
            rows.append((f"{column}={value}", int(count)))
    for column in ("t_star_over_tau_ve", "tau_wait", "cpu_s"):
        v = table[column].astype(float)
        v = v[np.isfinite(v)]
        rows.append((f"{column}_min", float(v.min()) if len(v) else math.nan))
        rows.append((f"{column}_max", float(v.max()) if len(v) else math.nan))
    rows.append(("cpu_s_total", float(table["cpu_s"].astype(float).sum())))
    rows.append(("cpu_s_mean", float(table["cpu_s"].astype(float).mean()) if len(table) else math.nan))
    return pd.DataFrame(rows, columns=["quantity", "value"])
