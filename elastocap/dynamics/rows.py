"""Trajectory rows recorded as states during a run and completed in batches (``simulate.Run``: every
``simulate.ROWS_PENDING`` rows and when the run ends).

A row is taken at every accepted step, at the row grid's times and profiles inside a step, and at label
changes. During the run only what the run itself reads is computed (the time, dZm/dT, and the label of a
step row, which decides the film's label events); the other columns (``simulate.TRAJECTORY_COLUMNS``) depend on
the state alone and are computed by ``complete`` for consecutive rows of one problem at once: the state's
entries by index, the diagnostics in one mapped call per ``problem.DIAGNOSTICS_BATCH`` rows. A row on the row
grid inside a step (``InterpolatedRow``) keeps the step's interpolant until then, and its state is evaluated
with the other rows' (``interpolate``). The values are those of computing each row at once, bit for bit.
"""

from __future__ import annotations

import math

import numpy as np

from elastocap.dynamics.contact import reaction
from elastocap.numerics.bdf import lagrange_weights_many


class PendingRow:
    """A row as recorded: the problem and state it belongs to, its time, gdot (None: the rigid start),
    dZm/dT, Newton residual, source, and its (regime, zc) label when known; ``overrides`` set columns
    afterwards (a regime switch relabels the row it happens at, a failed run's status its last row)."""

    __slots__ = ("problem", "y", "T", "gdot", "zmdot", "residual", "label", "source", "overrides")

    def __init__(self, problem, y, T, gdot, zmdot, residual, label, source):
        self.problem, self.y, self.T, self.gdot, self.zmdot = problem, y, T, gdot, zmdot
        self.residual, self.label, self.source, self.overrides = residual, label, source, None

    def set(self, column, value):
        self.overrides = {**(self.overrides or {}), column: value}


class InterpolatedRow(PendingRow):
    """A row on the row grid inside a step: the points of the stepper's dense output (``bdf.LagrangeDenseOutput``'s
    ``nodes`` and ``states``, shared by the step's rows) and its time, strictly between the step's ends
    (``simulate.Run._row_times``), so never on a node. Its state, gdot (dZm/dT at the meniscus entry, zero
    elsewhere) and dZm/dT are evaluated by ``interpolate`` when the rows are completed."""

    __slots__ = ("nodes", "states")

    def __init__(self, problem, nodes, states, T):
        super().__init__(problem, None, T, None, None, math.nan, None, "interpolated")
        self.nodes, self.states = nodes, states


def interpolate(rows):
    """The state, gdot and dZm/dT of every ``InterpolatedRow`` of ``rows`` not yet evaluated: the weights of the
    rows of a problem and order at once (``bdf.lagrange_weights_many``), then each row's state and rate as
    ``bdf.LagrangeDenseOutput.with_rate`` gives them (the same doubles)."""
    groups = {}
    for r in rows:
        if isinstance(r, InterpolatedRow) and r.y is None:
            groups.setdefault((id(r.problem), len(r.nodes)), []).append(r)
    for group in groups.values():
        problem = group[0].problem
        izm, ig_zm = problem.layout.izm, problem.ig_zm
        W, D = lagrange_weights_many([r.nodes for r in group], [r.T for r in group])
        gdots = np.zeros((len(group), problem.m))
        for j, r in enumerate(group):
            r.y, rate = np.dot(W[j], r.states), np.dot(D[j], r.states[:, izm])
            gdots[j, ig_zm] = rate
            r.gdot, r.zmdot = gdots[j], float(rate)
            r.nodes = r.states = None


def complete(rows, label_of, with_film: bool):
    """``rows`` with every ``PendingRow`` replaced by its dict (``InterpolatedRow`` states evaluated first);
    ``label_of(problem, y)`` labels the rows recorded without one."""
    interpolate(rows)
    out, group = [], []
    for row in rows:
        if not (isinstance(row, PendingRow) and (not group or row.problem is group[0].problem)):
            out.extend(_complete_group(group, label_of, with_film))
            group = []
        if isinstance(row, PendingRow):
            group.append(row)
        else:
            out.append(row)
    out.extend(_complete_group(group, label_of, with_film))
    return out


def _complete_group(group, label_of, with_film):
    if not group:
        return []
    problem = group[0].problem
    lay = problem.layout
    Y = np.array([r.y for r in group])
    gdots = np.array([np.zeros(problem.m) if r.gdot is None else r.gdot for r in group])
    diagnostics = problem.diagnostics_many(Y, gdots)
    H = Y[:, lay.field("H")]
    zm, h_tip, h_min = Y[:, lay.izm].tolist(), H[:, 0].tolist(), H.min(axis=1).tolist()
    theta_d = np.sqrt(np.maximum(Y[:, lay.itheta], 0.0)).tolist()
    out = []
    for j, r in enumerate(group):
        regime, zc = r.label or label_of(problem, r.y)
        inflow, content, volume, film_force = diagnostics[j].tolist()
        row = dict(T=r.T, zm=zm[j], zc=zc, h_tip=h_tip[j], h_min=h_min[j], regime=regime,
                   tip_force=film_force if with_film else reaction(problem, r.y), theta_d=theta_d[j], volume=volume,
                   inflow=inflow if r.gdot is not None else r.zmdot, cell_volume=content, dzm_dT=r.zmdot,
                   newton_residual=r.residual, status="ok", source=r.source)
        if r.overrides:
            row.update(r.overrides)
        out.append(row)
    return out
