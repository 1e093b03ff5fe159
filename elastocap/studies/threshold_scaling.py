"""Near the contact threshold: t*, tau_wait, the closest approach and the contact time against eps = (E - E_c)/E_c.

For each model (sharp, or the film at a thickness delta) the model's own threshold E_c at fixed B is bisected
in ln E (``contact_threshold.bisect_threshold``, every run to rest) to ``threshold_rel_tol``; then one run to rest
at E = E_c (1 + eps) for each eps of the ladder, on the sides asked for (the sharp run above E_c stalls sealed).
Measures from ``analysis.measures``: t* (99 % of the final Zm), tau_wait, min H(0) and its time, the first contact.

Laws: on each side, the local exponent d ln q / d ln |eps| between neighbouring eps (q = t*, ...), and the local
slope d q / d ln |eps|. A *plateau* is a run of at least ``min_points`` consecutive eps over which the local
exponent (power law q ~ |eps|^p) or the local slope (logarithm q ~ -s ln |eps|) stays within ``tolerance`` of its
mean (relative for the slope); the fitted law is the least-squares fit over the plateau. Verdict per quantity:
``power_law``, ``logarithm`` (the wider plateau wins when both exist) or ``neither``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pandas as pd

from elastocap.analysis.measures import closest_approach, t_contact, t_star, tau_wait
from elastocap.dynamics.options import SolverOptions
from elastocap.dynamics.simulate import simulate
from elastocap.params import tanner_constant
from elastocap.studies.contact_threshold import bisect_threshold, contact_outcome, run_outcome
from elastocap.studies.options import LawOptions, ScalingModel, ThresholdScalingOptions

SCALING_COLUMNS = ["model", "contact", "delta", "n_nodes", "B", "E_c", "E_c_below", "E_c_above", "side", "eps", "E",
                   "touched", "t_star", "t_star_reason", "tau_wait", "tau_wait_reason", "h_tip_min", "T_h_tip_min",
                   "t_contact", "zm_end", "run_status", "T_end", "static_residual", "static_distance", "verified",
                   "n_steps"]
LAW_COLUMNS = ["model", "n_nodes", "side", "quantity", "n_values", "eps_min", "eps_max", "exponent_min",
               "exponent_max", "verdict", "law", "exponent", "prefactor", "slope", "offset", "eps_from", "eps_to",
               "plateau_points", "reason"]
QUANTITIES = ("t_star", "t_contact", "h_tip_min", "tau_wait")
E_RANGE = (1.0, 300.0)
"""Where each model's threshold may lie: its bisection never leaves [1, 300]."""


def eps_ladder(eps_min, eps_max, n):
    """n values of |eps| spaced evenly in ln |eps| from eps_min to eps_max."""
    return [float(e) for e in np.geomspace(eps_min, eps_max, n)]


def measure_run(E, B, *, aspect, tanner_gamma, options: SolverOptions, contact, delta) -> dict:
    """One run to rest at (E, B) and its near-threshold measures."""
    run = simulate(E, B, k=tanner_constant(E, aspect, tanner_gamma), contact=contact, delta=delta, options=options,
                   profile_times=[])
    tr = run.trajectory
    out = contact_outcome(run, atol=options.atol)
    ts = t_star(tr)
    tw = tau_wait(tr, run_status=str(run.status))
    first = t_contact(tr)
    return dict(E=float(E), touched=out["touched"], t_star=ts.value, t_star_reason=ts.reason, tau_wait=tw.value,
                tau_wait_reason=tw.reason, h_tip_min=closest_approach(tr).value, T_h_tip_min=out["T_h_tip_min"],
                t_contact=first.value if first.ok else out["t_contact"], zm_end=float(tr["zm"].iloc[-1]),
                run_status=str(run.status), T_end=float(tr["T"].iloc[-1]), static_residual=run.rest.residual,
                static_distance=run.rest.distance, verified=bool(run.rest.verified), n_steps=int(run.n_steps))


def scaling_runs(model: ScalingModel, scaling: ThresholdScalingOptions, options: SolverOptions, eps) -> list[dict]:
    """The rows of one model at one resolution (``options``): its threshold, bisected within ``E_RANGE`` from
    ``scaling.E_guess``, then one run per eps and side. A threshold that cannot be bracketed is one row with the
    reason."""
    contact, delta, B = model.contact, model.delta, scaling.B

    def probe(E):
        return run_outcome(E, B, aspect=scaling.aspect, tanner_gamma=scaling.tanner_gamma, options=options,
                           contact=contact, delta=delta)

    b = bisect_threshold(probe, E_lo=E_RANGE[0], E_hi=E_RANGE[1], rel_tol=scaling.threshold_rel_tol,
                         guess=scaling.E_guess, width=scaling.bracket_width)
    base = dict(model=model.name, contact=contact, delta=delta if contact == "film" else math.nan,
                n_nodes=options.n_nodes, B=float(B), E_c_below=b.E_below, E_c_above=b.E_above)
    if b.status != "ok":
        return [dict(base, E_c=math.nan, side="", run_status=b.status, t_star_reason=b.reason)]
    E_c = math.sqrt(b.E_below * b.E_above)
    rows = []
    for side in model.sides:
        sign = -1.0 if side == "below" else 1.0
        for e in eps:
            E = E_c * (1 + sign * e)
            rows.append(dict(base, E_c=E_c, side=side, eps=sign * e,
                             **measure_run(E, B, aspect=scaling.aspect, tanner_gamma=scaling.tanner_gamma,
                                           options=options, contact=contact, delta=delta)))
    return rows


class Plateau(NamedTuple):
    """Values ``first`` to ``last`` of x (indices) spanned by a run of local values (``_plateaux``)."""

    first: int
    last: int


def _plateaux(x, local, tolerance, relative, min_points) -> Plateau | None:
    """The longest run of consecutive local values (each between x[k] and x[k+1]) within tolerance of their
    mean, as the ``Plateau`` of x it spans; None when no run spans min_points values of x."""
    best = None
    n = len(local)
    for i in range(n):
        for j in range(i + 1, n + 1):
            seg = local[i:j]
            if not np.all(np.isfinite(seg)):
                break
            m = float(np.mean(seg))
            spread = np.max(np.abs(seg - m)) / (abs(m) if relative and m != 0 else 1.0)
            if spread > tolerance:
                break
            if j - i + 1 >= min_points and (best is None or j - i > best.last - best.first):
                best = Plateau(i, j)
    return best


def fit_laws(rows: pd.DataFrame, laws: LawOptions = LawOptions()) -> pd.DataFrame:
    """One row per (model, n_nodes, side, quantity): local exponents' range and the verdict (module docstring),
    plateaux as ``laws`` defines them."""
    tolerance, min_points = laws.tolerance, laws.min_points
    out = []
    ok = rows[rows["side"].isin(["below", "above"])]
    for (model, n_nodes, side), g in ok.groupby(["model", "n_nodes", "side"], sort=True):
        g = g.assign(a=g["eps"].abs()).sort_values("a")
        for q in QUANTITIES:
            v = g[q].to_numpy(dtype=float)
            a = g["a"].to_numpy(dtype=float)
            good = np.isfinite(v) & (v > 0)
            a, v = a[good], v[good]
            row = dict(model=model, n_nodes=n_nodes, side=side, quantity=q, n_values=int(a.size),
                       eps_min=float(a.min()) if a.size else math.nan, eps_max=float(a.max()) if a.size else math.nan,
                       exponent_min=math.nan, exponent_max=math.nan, verdict="neither", law="", exponent=math.nan,
                       prefactor=math.nan, slope=math.nan, offset=math.nan, eps_from=math.nan, eps_to=math.nan,
                       plateau_points=0, reason="")
            if a.size < min_points:
                out.append(row | dict(reason=f"{a.size} positive finite values, fewer than {min_points}"))
                continue
            la, lv = np.log(a), np.log(v)
            exponent = np.diff(lv) / np.diff(la)
            slope = np.diff(v) / np.diff(la)
            row.update(exponent_min=float(exponent.min()), exponent_max=float(exponent.max()))
            power = _plateaux(la, exponent, tolerance, False, min_points)
            log = _plateaux(la, slope, tolerance, True, min_points)
            span = {k: (p.last - p.first) if p else -1 for k, p in (("power_law", power), ("logarithm", log))}
            if power is None and log is None:
                out.append(row | dict(reason=f"no {min_points} consecutive values with the local exponent within "
                                      f"{tolerance:g} or the local slope within {100 * tolerance:g} %"))
                continue
            kind = "power_law" if span["power_law"] >= span["logarithm"] else "logarithm"
            i, j = power if kind == "power_law" else log
            sl = slice(i, j + 1)
            if kind == "power_law":
                p, c = np.polyfit(la[sl], lv[sl], 1)
                row.update(exponent=float(p), prefactor=float(math.exp(c)), law=f"{math.exp(c):.4g} |eps|^{p:.4g}")
            else:
                s, c = np.polyfit(la[sl], v[sl], 1)
                sign = "+" if s >= 0 else "-"
                row.update(slope=float(s), offset=float(c), law=f"{c:.4g} {sign} {abs(s):.4g} ln|eps|")
            both = power is not None and log is not None
            row.update(verdict=kind, eps_from=float(a[i]), eps_to=float(a[j]), plateau_points=j - i + 1,
                       reason="a plateau of both; the wider wins" if both else "")
            out.append(row)
    return pd.DataFrame(out, columns=LAW_COLUMNS)


def threshold_scaling(scaling: ThresholdScalingOptions, options: SolverOptions):
    """(rows, laws) of the near-threshold study: every model of ``scaling`` at every resolution of its
    ``n_nodes``, each run with ``options`` at that node count (``scaling.solver_options``)."""
    eps = eps_ladder(scaling.eps.min, scaling.eps.max, scaling.eps.n)
    rows = []
    for n in scaling.n_nodes:
        for model in scaling.models:
            rows += scaling_runs(model, scaling, options.updated(n_nodes=n), eps)
    table = pd.DataFrame(rows, columns=SCALING_COLUMNS)
    return table, fit_laws(table, scaling.laws)


def disabled_rows(model: ScalingModel, reason) -> pd.DataFrame:
    """The one row of a model whose study is not run, with the reason."""
    return pd.DataFrame([dict(model=model.name, contact=model.contact, run_status="disabled",
                              t_star_reason=reason)], columns=SCALING_COLUMNS)
