"""Boundaries of the dynamic regime map traced as curves: on each B row, every pair of neighbouring map points
whose outcome differs is bisected in ln E until the bracket is below ``rel_tol`` of E.

Outcomes (``outcome``), each giving its own boundary kind:

* ``contact``: the sheets touch on the way (the film label reaches II or III) or not;
* ``coalescence``: the label reaches III on the way or not;
* ``final``: the label of the end state (I, II, III, or filled); the kind names the pair in regime order,
  ``final_I_II``, ``final_II_III``, ``final_I_III``, ...;
* ``relation``: how the end state relates to the statics (same / selected / not_static, ``dynamic_map``).

Every run is a map run (``dynamic_map.run_point`` with the map's options): a bisection run at a map point's E
reproduces that point. The bisection keeps the bracket whose ends have the two outcomes; a midpoint with a third
outcome splits it into two crossings, each bisected on (the runs before the split are counted in the first).
Runs are cached per row, so kinds whose brackets coincide share their runs; ``n_runs`` counts the runs each
crossing's bisection asked for. The ends of the located crossings join the row's points and the neighbours are
compared again (``RowTracer.trace``), so that an outcome changing inside a map cell beside a located crossing
(the relation where the film label turns II on a static I branch, between the dynamic and static I/II edges)
is traced as well; a change found inside an already located bracket is a crossing with ``n_runs`` 0. A run that does not end at rest stops its bisection: the crossing is a row with
that run's ``RunStatus`` and reason, its bracket as far as it got. A neighbour pair with a map point not at rest
is one row per outcome family with that point's status. ``status`` is ``ok`` for a located crossing.

Static edges on the same rows (``static_edges``): the upper edge of regime I (``statics.edge``) and the II/III
edge, the smallest E with a regime-III equilibrium, each by bisection in ln E on the exact enumeration.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pandas as pd

from elastocap.numerics.bisection import arithmetic, bisect, steps_to
from elastocap.statics import exact
from elastocap.statics.branch import REGIME_ORDER
from elastocap.statics.edge import regime_I_upper_edge
from elastocap.dynamics.options import SolverOptions
from elastocap.studies.dynamic_map import (AT_REST, COLUMNS as MAP_COLUMNS, as_table, end_label, points_at, relate,
                                           run_point, statics_at)
from elastocap.studies.options import MapOptions

FAMILIES = ("contact", "coalescence", "final", "relation")
COLUMNS = ["B", "kind", "E_below", "E_above", "E_boundary", "outcome_below", "outcome_above", "n_runs", "status",
           "reason"]
RUN_COLUMNS = MAP_COLUMNS + ["role"]
EDGE_COLUMNS = ["B", "static_I_upper", "static_I_upper_status", "static_II_III", "static_II_III_status"]

_log = logging.getLogger(__name__)


def outcome(row: dict, family: str) -> str:
    """The outcome of one run (a map row) for one family (module docstring)."""
    if family == "contact":
        return "touches" if row["touched"] else "no_contact"
    if family == "coalescence":
        return "coalesces" if row["coalesced"] else "no_coalescence"
    if family == "final":
        return end_label(row)
    if family == "relation":
        return str(row["relation"])
    raise ValueError(f"unknown outcome family {family!r}; known: {FAMILIES}")


def kind(family: str, below: str, above: str) -> str:
    """The boundary kind of a crossing between two outcomes of ``family``."""
    if family != "final":
        return family
    pair = sorted((below, above), key=lambda r: (REGIME_ORDER.index(r) if r in REGIME_ORDER else len(REGIME_ORDER), r))
    return "final_" + "_".join(pair)


def bracket_width(E_lo: float, E_hi: float) -> float:
    """(E_hi - E_lo) / sqrt(E_lo E_hi): the bracket as a fraction of E."""
    return (E_hi - E_lo) / np.sqrt(E_lo * E_hi)


class RowTracer:
    """The runs of one B row (cached by E) and the bisection of its crossings."""

    def __init__(self, B: float, options: MapOptions, solver: SolverOptions | None, allow_tensile=False):
        self.B, self.options, self.solver = float(B), options, solver
        self.allow_tensile, self.rel_tol = allow_tensile, options.boundaries.rel_tol
        self.rows: dict[float, dict] = {}
        self.runs: list[dict] = []

    def add(self, row: dict) -> None:
        self.rows[float(row["E"])] = row

    def run(self, E: float) -> dict:
        if E not in self.rows:
            point = points_at([E], [self.B], self.options).iloc[0].to_dict()
            row = run_point(point, self.solver) | {"role": "bisection"}
            self.runs.append(row)
            self.add(row)
        return self.rows[E]

    def outcome(self, E: float, family: str) -> str | None:
        """The run's outcome, None if it did not end at rest."""
        row = self.rows[E]
        if row["run_status"] not in AT_REST:
            return None
        if family == "relation" and not isinstance(row.get("relation"), str):
            row.update(relate(row, statics_at([E], [self.B], self.allow_tensile)[0]))
        return outcome(row, family)

    def _crossing(self, family, E_lo, a, E_hi, b, n_runs, status="ok", reason=""):
        return {"B": self.B, "kind": kind(family, a, b), "E_below": E_lo, "E_above": E_hi,
                "E_boundary": math.sqrt(E_lo * E_hi), "outcome_below": a, "outcome_above": b, "n_runs": n_runs,
                "status": status, "reason": reason}

    def _failed(self, family, E_lo, a, E_hi, b, n_runs, E_failed):
        row = self.rows[E_failed]
        reason = f"the run at E = {E_failed:.8g} ended {row['run_status']}: {row['reason']}"
        return self._crossing(family, E_lo, a, E_hi, b, n_runs, str(row["run_status"]), reason)

    def _log_run(self, family: str, E: float, outcome: str | None, new: bool, E_lo: float, E_hi: float) -> None:
        """One INFO line a bisection run: B, the family, E, its outcome, the run's status and CPU (a run shared
        with another crossing's bisection, made earlier, is said to be so)."""
        row = self.rows[E]
        _log.info("B=%.6g %s bisection in [%.8g, %.8g] E=%.8g: %s (%s), %.3f s CPU%s", self.B, family, E_lo, E_hi, E,
                  outcome if outcome is not None else "not at rest", row["run_status"],
                  float(row.get("cpu_s", math.nan)), "" if new else " (run shared, made before)")

    def bisect(self, family: str, E_lo: float, a: str, E_hi: float, b: str, n_runs: int = 0) -> list[dict]:
        """The crossings between outcome ``a`` at E_lo and ``b`` at E_hi, bisected in ln E (``bisection.bisect``)
        until ``bracket_width`` is below ``rel_tol``: one, or more where a midpoint has a third outcome. Each run
        is logged with the bracket it halves."""
        bracket = [E_lo, E_hi]

        def side(E):
            new = E not in self.rows
            self.run(E)
            mid = self.outcome(E, family)
            self._log_run(family, E, mid, new, *bracket)
            if mid == a:
                bracket[0] = E
            elif mid == b:
                bracket[1] = E
            return False if mid == a else True if mid == b else mid

        end = bisect(side, E_lo, E_hi, narrow=lambda lo, hi: not bracket_width(lo, hi) >= self.rel_tol)
        E_lo, E_hi, n_runs = end.lo, end.hi, n_runs + end.n_evaluated
        if not end.stopped:
            return [self._crossing(family, E_lo, a, E_hi, b, n_runs)]
        E_mid, mid = end.stopped_at, end.stopped_by
        if mid is None:
            return [self._failed(family, E_lo, a, E_hi, b, n_runs, E_mid)]
        return self.bisect(family, E_lo, a, E_mid, mid, n_runs) + self.bisect(family, E_mid, mid, E_hi, b)

    def _pass(self, points, compared, located) -> list[dict]:
        """Crossings between neighbours of ``points`` for every family, except pairs already ``compared`` or
        inside the bracket of a crossing of the same family already ``located`` (both sets of
        (family, E_lo, E_hi))."""
        crossings = []
        for E_lo, E_hi in zip(points[:-1], points[1:]):
            for family in FAMILIES:
                if (family, E_lo, E_hi) in compared or any(
                        f == family and lo <= E_lo and E_hi <= hi for f, lo, hi in located):
                    continue
                compared.add((family, E_lo, E_hi))
                a, b = self.outcome(E_lo, family), self.outcome(E_hi, family)
                if a is None or b is None:
                    E_bad = E_lo if a is None else E_hi
                    crossings.append(self._failed(family, E_lo, a or str(self.rows[E_lo]["run_status"]), E_hi,
                                                  b or str(self.rows[E_hi]["run_status"]), 0, E_bad))
                elif a != b:
                    crossings += self.bisect(family, E_lo, a, E_hi, b)
        for c in crossings:
            located.add((_family(c["kind"]), c["E_below"], c["E_above"]))
        return crossings

    def trace(self, E_axis) -> list[dict]:
        """Every crossing between neighbouring points of ``E_axis`` (all of them already in ``rows``), then
        between neighbours among those points and the ends of the crossings located, until none is new: an
        outcome that changes inside another kind's bracket (as the relation does where the final regime
        changes) or inside a map cell beside a located crossing is traced too."""
        compared: set = set()
        located: set = set()
        points = sorted(float(E) for E in E_axis)
        crossings = self._pass(points, compared, located)
        while True:
            ends = {E for c in crossings for E in (c["E_below"], c["E_above"])}
            finer = sorted(set(points) | ends)
            if finer == points:
                return sorted(crossings, key=lambda c: (c["E_boundary"], FAMILIES.index(_family(c["kind"]))))
            points = finer
            crossings += self._pass(points, compared, located)


def _family(kind_name: str) -> str:
    return "final" if kind_name.startswith("final_") else kind_name


def boundary_rows(options: MapOptions) -> np.ndarray:
    """The B rows traced: the map's B axis and ``boundaries.extra_B`` (sorted, without repeats)."""
    options = MapOptions.from_section(options)
    rows = list(options.grid.B.values())
    for B in options.boundaries.extra_B:
        if not np.any(np.isclose(rows, B, rtol=1e-9, atol=0.0)):
            rows.append(float(B))
    return np.array(sorted(rows))


def trace_rows(B_rows, options: MapOptions, solver: SolverOptions, map_table: pd.DataFrame | None = None, *,
               allow_tensile=False, rel_tol=None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The crossings (``COLUMNS``) of each B row and every run made for them (``RUN_COLUMNS``; role ``row`` for
    a row's own points where the map has no such row, ``bisection`` for the rest), each run with ``solver``
    (``MapOptions.solver_options``) and bisected to ``rel_tol`` (None: ``options.boundaries.rel_tol``;
    ``options`` may be a ``dynamics.map`` section). The row's points are the map's E axis; their runs are
    taken from ``map_table`` where it has the row."""
    options = MapOptions.from_section(options)
    if rel_tol is not None:
        options = options.updated(boundaries=options.boundaries.updated(rel_tol=rel_tol))
    E_axis = options.grid.E.values()
    crossings, runs = [], []
    for B in B_rows:
        tracer = RowTracer(B, options, solver, allow_tensile)
        known = map_table[np.isclose(map_table["B"], B, rtol=1e-12, atol=0.0)] if map_table is not None else None
        if known is not None and len(known) == len(E_axis):
            for row in known.sort_values("E").to_dict("records"):
                tracer.add(row)
        else:
            points = points_at(E_axis, np.full(E_axis.size, float(B)), options)
            statics = statics_at(points["E"], points["B"], allow_tensile)
            for n, (point, static) in enumerate(zip(points.to_dict("records"), statics), start=1):
                row = relate(run_point(point, solver), static) | {"role": "row"}
                tracer.runs.append(row)
                tracer.add(row)
                _log.info("B=%.6g row point %d/%d E=%.8g: %s, %.3f s CPU", float(B), n, len(points), point["E"],
                          row["run_status"], row["cpu_s"])
        E_row = sorted(tracer.rows)
        found = tracer.trace(E_row)
        crossings += found
        runs += tracer.runs
        _log.info("B=%.6g: %d crossings (%d located), %d runs, %.1f s CPU", float(B), len(found),
                  sum(c["status"] == "ok" for c in found), len(tracer.runs),
                  sum(float(r["cpu_s"]) for r in tracer.runs))
    runs_table = as_table(runs)
    runs_table["role"] = [r["role"] for r in runs]
    return pd.DataFrame(crossings, columns=COLUMNS), runs_table[RUN_COLUMNS]


def _lowest_E_with(regime: str, B, E_range, allow_tensile=False, rtol=1e-6):
    """The smallest E in ``E_range`` with an equilibrium in ``regime`` at each B, bisected in ln E to ``rtol``,
    and its status (``ok`` where bracketed)."""
    B = np.asarray(B, dtype=float)
    lo, hi = np.full(B.shape, math.log(E_range[0])), np.full(B.shape, math.log(E_range[1]))

    def has(logE):
        br = exact.enumerate_equilibria(np.exp(logE), B, allow_tensile=allow_tensile)
        return np.bincount(br.point[br.regime == regime], minlength=B.size) > 0

    bracketed = ~has(lo) & has(hi)
    end = bisect(has, lo, hi, steps=steps_to(hi[0] - lo[0], rtol), midpoint=arithmetic)
    status = np.where(bracketed, "ok", "not_bracketed")
    return np.exp(0.5 * (end.lo + end.hi)), status


def static_edges(B, *, allow_tensile=False, E_range=(0.1, 1.0e4)) -> pd.DataFrame:
    """The static regime-I upper edge and II/III edge at each B (``EDGE_COLUMNS``; status ``ok`` where bracketed
    in ``E_range``)."""
    B = np.asarray(B, dtype=float)
    upper = regime_I_upper_edge(B, E_range=E_range, allow_tensile=allow_tensile)
    E_III, status_III = _lowest_E_with("III", B, E_range, allow_tensile)
    return pd.DataFrame({"B": B, "static_I_upper": upper["E_edge"].to_numpy(),
                         "static_I_upper_status": upper["status"].to_numpy(), "static_II_III": E_III,
                         "static_II_III_status": status_III})[EDGE_COLUMNS]


def against_statics(crossings: pd.DataFrame, edges: pd.DataFrame) -> pd.DataFrame:
    """One row per B: the static edges and, for each boundary kind found, its located E_boundary values
    ('; '-joined where a row crosses a kind more than once; failed crossings left out)."""
    ok = crossings[crossings["status"] == "ok"]
    kinds = sorted(ok["kind"].unique(), key=lambda k: (FAMILIES.index(k.split("_")[0]) if k.split("_")[0] in
                                                      FAMILIES else len(FAMILIES), k))
    rows = []
    for edge in edges.to_dict("records"):
        at = ok[np.isclose(ok["B"], edge["B"], rtol=1e-9, atol=0.0)].sort_values("E_boundary")
        row = dict(edge)
        for k in kinds:
            values = at.loc[at["kind"] == k, "E_boundary"]
            row[f"dynamic_{k}"] = "; ".join(f"{v:.5g}" for v in values)
        rows.append(row)
    return pd.DataFrame(rows, columns=EDGE_COLUMNS + [f"dynamic_{k}" for k in kinds])


def summary(crossings: pd.DataFrame, runs: pd.DataFrame) -> pd.DataFrame:
    """Counts of crossings by kind and status, bisection runs and their CPU."""
    rows = [("n_rows", int(crossings["B"].nunique()) if len(crossings) else 0), ("n_crossings", len(crossings))]
    for column in ("kind", "status"):
        for value, count in crossings[column].value_counts().sort_index().items():
            rows.append((f"{column}={value}", int(count)))
    rows.append(("n_runs", len(runs)))
    for role, part in runs.groupby("role"):
        rows.append((f"n_runs_{role}", len(part)))
        rows.append((f"cpu_s_{role}", float(part["cpu_s"].sum())))
    for value, count in runs["run_status"].value_counts().sort_index().items():
        rows.append((f"run_status={value}", int(count)))
    rows.append(("cpu_s_total", float(runs["cpu_s"].sum()) if len(runs) else 0.0))
    rows.append(("max_bracket_width", float(bracket_width_of(crossings).max()) if len(crossings) else math.nan))
    return pd.DataFrame(rows, columns=["quantity", "value"])


def bracket_width_of(crossings: pd.DataFrame) -> pd.Series:
    return (crossings["E_above"] - crossings["E_below"]) / crossings["E_boundary"]
