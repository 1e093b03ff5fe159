"""The contact threshold E_c(B): the E above which the rising liquid brings the tips into contact on the way.

At fixed Bond number B and aspect ratio h0/l, varying E means varying the stiffness; the Tanner constant follows
as k = Gamma (h0/l) / (3 E) (paper eq. 3.4, ``params.tanner_constant``). A run *touches* when its trajectory
reaches a contact regime (II or III: the sharp model's I -> II switch, or the film's labels,
``contact.film_regime``) or ends in an interior contact (docs/model.md section 3).

Near the threshold the contact comes late (at B = 2 the sharp run at E = 11.87 touches at T = 0.67), so a run
without contact goes to rest (``SolverOptions.t_end`` is only a safety bound): "no contact" is decided by a run at
rest without contact, never by an end time. A run ends at its first contact (``stop_at_contact``, status
``contact_reached``): what happens after it (a sealed rest, reopening, chattering) decides nothing here, and above
E_c at large B it is where two roundings part. A run that ends otherwise without touching (a solver failure, the step budget, the
safety bound) decides nothing: the bisection of its row stops there, with the run's status as the reason.

Each B row is bisected in ln E until E_above / E_below <= 1 + rel_tol. The first row starts from the configured
bracket; each next row from a narrow bracket around the curve extrapolated from the rows already done (widened
until it holds, within the configured bracket), which is what makes a fine curve affordable. On the check rows
the threshold is bracketed again at a second resolution (``check.n_nodes``), by the final bracket widened by its
own ratio on each side: ``check_status`` is ``same`` where E_c at the second resolution lies within one bracket
width of the first's bracket, the precision E_c is stated to (the ends of the bracket itself would test whether
a threshold that moves by less than the bracket sits on their side of it).

Where E_c(B) lies above the static regime-I edge (large B), the run just below E_c does not come to rest open:
its tip gap closes like H(0) ~ 1/T towards the static regime-II state and the run stops by the rest test with
H(0) ~ 1e-5 (``h_tip_end_below``). There E_c is the threshold of contact in finite time.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

from elastocap.analysis.measures import closest_approach, t_contact
from elastocap.numerics.bisection import bisect
from elastocap.dynamics.options import SolverOptions
from elastocap.dynamics.simulate import simulate
from elastocap.dynamics.status import RunStatus
from elastocap.params import tanner_constant
from elastocap.studies.options import ContactThresholdOptions

_log = logging.getLogger(__name__)

AT_REST = (RunStatus.EQUILIBRIUM, RunStatus.FILLED, RunStatus.STALLED_SEALED)
"""End states of a run at rest (or filled): a run ending so without contact never touches."""

RUN_COLUMNS = ["B", "E", "k", "contact", "delta", "n_nodes", "rtol", "touched", "closure", "h_tip_decade_before", "decided", "t_contact",
               "h_tip_min", "T_h_tip_min", "h_tip_end", "run_status", "T_end", "zm_end", "static_residual",
               "static_distance", "verified", "n_steps", "role"]

THRESHOLD_COLUMNS = ["B", "source", "aspect", "tanner_gamma", "contact", "n_nodes", "rtol", "E_below", "E_above",
                     "E_threshold", "bracket", "n_runs", "t_contact_above", "h_tip_min_below", "h_tip_end_below",
                     "T_end_below", "status_below",
                     "status_above", "check_n_nodes", "check_status", "check_reason", "status", "reason"]


@dataclass(frozen=True)
class Bracket:
    """A bisection's result: [E_below, E_above] with the outcomes at its ends (None where no run holds
    them), ``status`` ``ok`` / ``bracket_failed`` / ``run_failed`` with its ``reason``, every run made."""

    E_below: float
    E_above: float
    below: "ContactOutcome | None"
    above: "ContactOutcome | None"
    status: str
    reason: str
    runs: tuple


@dataclass(frozen=True)
class ContactOutcome:
    """How one run at (E, B) relates to contact: ``touched``; ``decided`` when it touched or came to rest
    without touching; the first contact time (NaN without contact), the closest approach min H(0) and its time,
    the end status and time, and the end state's check against the statics (``dynamics.rest``)."""

    B: float
    E: float
    k: float
    contact: str
    delta: float
    n_nodes: int
    rtol: float
    touched: bool
    closure: str
    h_tip_decade_before: float
    decided: bool
    t_contact: float
    h_tip_min: float
    T_h_tip_min: float
    h_tip_end: float
    run_status: str
    T_end: float
    zm_end: float
    static_residual: float
    static_distance: float
    verified: bool
    n_steps: int


RESOLVED_GAP = 1e3
"""A tip gap counts as resolved above this many times the stepper's absolute tolerance (``closure``)."""


def gap_decade_before(trajectory, T_contact: float) -> float:
    """H(0) at the first row at or after T_contact / 10: the gap a decade of time before the contact."""
    T = trajectory["T"].to_numpy(dtype=float)
    return float(trajectory["h_tip"].to_numpy(dtype=float)[min(np.searchsorted(T, T_contact / 10), len(T) - 1)])


def closure(gap_before: float, atol: float) -> str:
    """How the sheets came to touch, from the tip gap a decade of time before the contact (``gap_decade_before``):
    ``finite`` where it was resolved (above ``RESOLVED_GAP`` atol, atol the stepper's absolute tolerance on H), a
    gap closed in finite time; ``asymptotic`` where it was already below: the tips close as T -> infinity (H(0) ~
    1/T above the static regime-I edge, results.md section 6.2), and the step at which H(0) crosses zero is set by
    rounding."""
    return "finite" if gap_before > RESOLVED_GAP * atol else "asymptotic"


def contact_outcome(run, atol: float) -> dict:
    """(touched, closure, h_tip_decade_before, decided, t_contact, h_tip_min, T_h_tip_min) of one
    ``SimulationResult`` integrated with absolute tolerance ``atol`` (``SolverOptions.atol``); an ``asymptotic``
    closure has t_contact = inf, a contact reached only in the limit."""
    tr = run.trajectory
    status = RunStatus(run.status)
    first = t_contact(tr)
    touched = first.ok or status == RunStatus.INTERIOR_CONTACT
    when, how, before = first.value, "", math.nan
    if first.ok:
        before = gap_decade_before(tr, first.value)
        how = closure(before, atol)
        when = math.inf if how == "asymptotic" else when
    elif touched:
        hit = run.events[run.events["kind"] == "interior_contact"]
        when, how = (float(hit["T"].iloc[0]) if len(hit) else float(tr["T"].iloc[-1])), "finite"
    approach = closest_approach(tr)
    return dict(touched=bool(touched), closure=how, h_tip_decade_before=before,
                decided=bool(touched or status in AT_REST), t_contact=float(when),
                h_tip_min=float(approach.value), T_h_tip_min=float(approach.details.get("T", math.nan)))


def run_outcome(E, B, *, aspect, tanner_gamma, options: SolverOptions, contact="sharp", delta=None) -> ContactOutcome:
    """One run to rest at (E, B) with k = Gamma (h0/l) / (3 E), reduced to its ``ContactOutcome``."""
    k = tanner_constant(E, aspect, tanner_gamma)
    run = simulate(E, B, k=k, contact=contact, delta=delta, options=options, profile_times=[])
    tr = run.trajectory
    return ContactOutcome(B=float(B), E=float(E), k=float(k), contact=contact,
                   delta=float(delta) if contact == "film" and delta is not None else math.nan,
                   n_nodes=options.n_nodes, rtol=options.rtol,
                   **contact_outcome(run, atol=options.atol),
                   h_tip_end=float(tr["h_tip"].iloc[-1]) if len(tr) else math.nan,
                   run_status=str(run.status), T_end=float(tr["T"].iloc[-1]) if len(tr) else math.nan,
                   zm_end=float(tr["zm"].iloc[-1]) if len(tr) else math.nan, static_residual=run.rest.residual,
                   static_distance=run.rest.distance, verified=bool(run.rest.verified), n_steps=int(run.n_steps))


class _Undecided(Exception):
    def __init__(self, outcome: ContactOutcome):
        super().__init__(f"the run at E = {outcome.E:.8g} ended {outcome.run_status} at T = {outcome.T_end:.6g} "
                         "without contact and not at rest")
        self.outcome = outcome


def bisect_threshold(probe, *, E_lo, E_hi, rel_tol, guess=None, width=0.02):
    """Bracket [E_below, E_above] of the contact threshold, E_above / E_below <= 1 + rel_tol, bisected in ln E.

    ``probe(E)`` returns an ``ContactOutcome``. Without ``guess`` the bracket starts as [E_lo, E_hi]; with it as
    guess * (1 + width)^(-1, +1), each end moved out (its log-width doubling) until it holds, never past
    [E_lo, E_hi]. Returns a ``Bracket``: status ``ok``, ``bracket_failed`` (contact at E_lo, or none at
    E_hi; the ends NaN) or ``run_failed`` (a run decided nothing; the ends the last bracket that held).
    One INFO log line a run (``_log_run``), so that a long bisection's log shows how far it got.
    """
    cache = {}

    def probe_once(E):
        if E not in cache:
            start = time.process_time()
            cache[E] = probe(E)
            _log_run("bisection", cache[E], time.process_time() - start, len(cache))
        return cache[E]

    def at(E):
        out = probe_once(E)
        if not out.decided:
            raise _Undecided(out)
        return out

    def result(lo, hi, below, above, status="ok", reason=""):
        return Bracket(lo, hi, below, above, status, reason, tuple(cache.values()))

    E_lo, E_hi = float(E_lo), float(E_hi)
    guess = None if guess is None else min(max(float(guess), E_lo), E_hi)
    lo, hi = (E_lo, E_hi) if guess is None else (max(guess / (1 + width), E_lo), min(guess * (1 + width), E_hi))
    try:
        step = math.log1p(width)
        below = at(lo)
        while below.touched:
            if lo <= E_lo:
                return result(math.nan, math.nan, None, below, "bracket_failed",
                              f"the run at E_lo = {E_lo:g} already touches")
            step *= 2
            hi, lo = lo, max(lo * math.exp(-step), E_lo)
            below = at(lo)
        step = math.log1p(width)
        above = at(hi)
        while not above.touched:
            if hi >= E_hi:
                return result(math.nan, math.nan, below, None, "bracket_failed",
                              f"the run at E_hi = {E_hi:g} does not touch")
            step *= 2
            lo, below = hi, above
            hi = min(hi * math.exp(step), E_hi)
            above = at(hi)
    except _Undecided as exc:
        return result(lo, hi, None, None, "run_failed", str(exc))

    def touches(E):
        out = probe_once(E)
        return out.touched if out.decided else None

    end = bisect(touches, lo, hi, narrow=lambda lo, hi: not hi / lo > 1 + rel_tol)
    if end.stopped:
        return result(end.lo, end.hi, None, None, "run_failed", str(_Undecided(cache[end.stopped_at])))
    return result(end.lo, end.hi, cache[end.lo], cache[end.hi])


def describe(outcome: "ContactOutcome") -> str:
    """How one run relates to contact, in words: ``touches``, ``no contact`` (at rest), ``undecided``."""
    return "touches" if outcome.touched else "no contact" if outcome.decided else "undecided"


def _log_run(role: str, outcome: "ContactOutcome", cpu_s: float, n: int | None = None) -> None:
    """One INFO line for a run of the bisection or the check: B, E, the outcome, the run's status, CPU."""
    count = f" {n}" if n is not None else ""
    _log.info("B=%.6g %s run%s E=%.8g: %s (%s), %.3f s CPU", outcome.B, role, count, outcome.E, describe(outcome),
              outcome.run_status, cpu_s)


def _guess(done, B):
    """E_c at B from the rows done: linear in (ln B, ln E) through the last two, else the last row's."""
    ok = [(b, E) for b, E in done if math.isfinite(E)]
    if not ok:
        return None
    if len(ok) == 1 or ok[-1][0] == ok[-2][0]:
        return ok[-1][1]
    (B0, E0), (B1, E1) = ok[-2], ok[-1]
    return E1 * math.exp(math.log(E1 / E0) * math.log(B / B1) / math.log(B1 / B0))


def _check_rows(B_values, check_B):
    """Indices of the rows nearest (in ln B) to each value of ``check_B``."""
    lnB = np.log(np.asarray(B_values, dtype=float))
    return sorted({int(np.argmin(np.abs(lnB - math.log(b)))) for b in check_B})


def contact_threshold_curve(B_rows, threshold: ContactThresholdOptions, options: SolverOptions, *,
                            contact="sharp", delta=None, sources=None):
    """E_c(B) on every row of ``B_rows`` (module docstring) under ``threshold``, each run with ``options``
    (``threshold.solver_options``; the check runs at ``threshold.check.n_nodes``). Returns (thresholds, runs):
    one row per B (``THRESHOLD_COLUMNS``) and one per run (``RUN_COLUMNS``, ``role`` ``bisection`` or
    ``check``)."""
    aspect, tanner_gamma, E_range = threshold.aspect, threshold.tanner_gamma, threshold.E_range
    check_B = threshold.check.B
    B_rows = [float(b) for b in B_rows]
    sources = list(sources) if sources is not None else ["map"] * len(B_rows)
    order = sorted(range(len(B_rows)), key=lambda i: B_rows[i])
    checked = {order[j] for j in _check_rows([B_rows[i] for i in order], check_B)} if check_B else set()
    options = options.updated(stop_at_contact=True)
    check_options = options.updated(n_nodes=threshold.check.n_nodes)
    rows, runs, done = [], [], []
    for i in order:
        B = B_rows[i]

        def probe(E, B=B, opts=options):
            return run_outcome(E, B, aspect=aspect, tanner_gamma=tanner_gamma, options=opts, contact=contact,
                               delta=delta)

        b = bisect_threshold(probe, E_lo=E_range[0], E_hi=E_range[1], rel_tol=threshold.rel_tol,
                             guess=_guess(done, B), width=threshold.bracket_width)
        lo, hi, below, above, status, reason = b.E_below, b.E_above, b.below, b.above, b.status, b.reason
        runs += [dict(asdict(o), role="bisection") for o in b.runs]
        E_c = math.sqrt(lo * hi) if status == "ok" else math.nan
        _log.info("B=%.6g: E_c %.8g in [%.8g, %.8g], %s%s, %d runs", B, E_c, lo, hi, status,
                  f" ({reason})" if reason else "", len(b.runs))
        done.append((B, E_c))
        row = dict(B=B, source=sources[i], aspect=float(aspect), tanner_gamma=float(tanner_gamma), contact=contact,
                   n_nodes=options.n_nodes, rtol=options.rtol, E_below=lo, E_above=hi, E_threshold=E_c,
                   bracket=hi / lo - 1 if status == "ok" else math.nan, n_runs=len(b.runs),
                   t_contact_above=above.t_contact if above else math.nan,
                   h_tip_min_below=below.h_tip_min if below else math.nan,
                   h_tip_end_below=below.h_tip_end if below else math.nan,
                   T_end_below=below.T_end if below else math.nan,
                   status_below=below.run_status if below else "", status_above=above.run_status if above else "",
                   check_n_nodes=math.nan, check_status="not_checked", check_reason="", status=status, reason=reason)
        if i in checked and status == "ok":
            row.update(_check(probe, lo, hi, check_options, runs))
        rows.append(row)
    return (pd.DataFrame(rows, columns=THRESHOLD_COLUMNS),
            pd.DataFrame(runs, columns=RUN_COLUMNS).sort_values(["B", "n_nodes", "E"], kind="stable")
            .reset_index(drop=True))


def _check(probe, lo, hi, options, runs):
    """The threshold of bracket [lo, hi] at ``options``' resolution, to the bracket's precision: ``same`` when
    E = lo^2/hi does not touch and E = hi^2/lo does (the bracket widened by its ratio hi/lo on each side)."""
    ends = []
    for E in (lo * lo / hi, hi * hi / lo):
        start = time.process_time()
        ends.append(probe(E, opts=options))
        _log_run(f"check ({options.n_nodes} nodes)", ends[-1], time.process_time() - start)
    below, above = ends
    runs += [dict(asdict(o), role="check") for o in (below, above)]
    out = dict(check_n_nodes=options.n_nodes)
    if not (below.decided and above.decided):
        bad = below if not below.decided else above
        return out | dict(check_status="run_failed", check_reason=f"E = {bad.E:.8g}: {bad.run_status}")
    if not below.touched and above.touched:
        return out | dict(check_status="same", check_reason="")
    said = f"at {options.n_nodes} nodes E = {below.E:.8g} {'touches' if below.touched else 'does not touch'}, " \
           f"E = {above.E:.8g} {'touches' if above.touched else 'does not touch'}"
    return out | dict(check_status="differs", check_reason=said)
