"""Adaptive variable-step, variable-order BDF (orders 1 to 5, ``VariableOrderBDF``) for implicit DAEs in conservation
form (no physics here).

The system is ``R(t, y, d/dt g(y)) = 0``: ``g`` maps the ``n`` unknowns to the ``m`` conserved quantities whose
time derivatives enter the residual; rows without ``gdot`` are algebraic constraints. ``d/dt g`` at ``t_{n+1}`` is
the derivative of the polynomial interpolating ``g`` at the last two (BDF1) or three (BDF2) points, so every
linear functional of ``g`` that the residual conserves is conserved exactly. Variable-step BDF2 is A-stable and
stiffly accurate; the step ratio stays below ``1 + sqrt(2)`` for zero stability.

Local error: ``y_{n+1}`` against the polynomial extrapolation of the past points (Milne's device), ``err = C/(K+C)
(y_c - y_p)`` with ``C`` the error constant of the variable-step formula and ``K`` that of the extrapolation.

Newton: the matrix is ``dR/dy + a0 dR/dgdot dg/dy`` (``a0`` the BDF coefficient of ``g_{n+1}``). Its two parts are
kept across iterations and steps (simplified Newton, as scipy's BDF and SUNDIALS do) and refreshed only when an
iteration stalls; the matrix is refactored when ``a0`` changes. An iterate has converged when every row's
residual is below ``newton_tol`` relative to the sum of the magnitudes of that row's terms.

Contract of a problem (``DAEProblem`` gives defaults for small dense problems):
``g(t, y)``, ``residual(t, y, gdot)``, ``linearise(t, y, gdot) -> (R_y, R_gdot g_y)`` values on ``problem.pattern``,
``factorise(values) -> object with solve(rhs)``, ``row_scale(y, gterms)`` (per row, the sum of the magnitudes
of its terms at the last linearisation, ``gterms`` the sizes of the BDF terms of each g), ``admissible(t, y)``;
optionally ``iterations`` (None, or a callable ``(factorisation, y, a0, ghist, damping, tol, max_newton,
slow_factor)`` that does ``newton_iterations`` and returns its ``Iterations``, or None where it cannot; compiled
code). docs/newton.md states the iterations and the stepper's rules around them.

``VariableOrderBDF`` is an ``ivp.DAESolver``; its dense output is ``LagrangeDenseOutput``. ``integrate`` drives it
with ``ivp.event_loop``, the loop every dynamic run drives it with.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from elastocap.numerics.ivp import DAESolver, DenseOutput, event_loop
from elastocap.numerics.linalg import Pattern, SingularMatrix, SparseLU

MAX_ORDER = 5
STEP_RATIO = {1: (1 + math.sqrt(2)) * 0.98, 2: (1 + math.sqrt(2)) * 0.98, 3: 1.5, 4: 1.3, 5: 1.2}
"""Largest ratio of a step to the one before, by order: below 1 + sqrt(2) variable-step BDF2 is zero-stable; the
higher orders are held to smaller ratios (their zero-stable ranges are narrower)."""
REUSE = 1.67
"""A factorisation is reused while a0 stays within this factor of the a0 it was made with (SUNDIALS IDA)."""
REFRESH_RATE = 0.1
"""A kept Newton matrix is relinearised at the next step when it contracted the residual by less than this
factor per iteration."""

__all__ = ["DAEProblem", "VariableOrderBDF", "LagrangeDenseOutput", "IntegrationResult", "integrate",
           "bdf_coefficients", "lagrange_weights_many"]


class DAEProblem:
    """Defaults of the problem contract for small problems given by dense/sparse Jacobians.

    Subclasses implement ``g``, ``g_jacobian`` (dg/dy), ``residual`` and ``jacobians`` -> (dR/dy, dR/dgdot).
    """

    _pattern = None
    iterations = None

    @property
    def pattern(self):
        return self._pattern

    def linearise(self, t, y, gdot):
        Ry, Rg = self.jacobians(t, y, gdot)
        Ry = np.asarray(Ry.todense() if hasattr(Ry, "todense") else Ry, dtype=float)
        Rg = np.asarray(Rg.todense() if hasattr(Rg, "todense") else Rg, dtype=float)
        gy = self.g_jacobian(t, y)
        gy = np.asarray(gy.todense() if hasattr(gy, "todense") else gy, dtype=float)
        n = Ry.shape[0]
        if self._pattern is None:
            rows, cols = np.divmod(np.arange(n * n), n)
            self._pattern = Pattern(rows, cols, (n, n))
        self._Rg = Rg
        self._A = Ry.ravel()
        return self._A, (Rg @ gy).ravel()

    def factorise(self, values):
        return SparseLU(self.pattern, values)

    def row_scale(self, y, gterms):
        """Per row, sum_j |dR/dy_j| |y_j| + sum_g |dR/dgdot_g| gterms_g at the last linearisation."""
        return self.pattern.matvec_abs(self._A, np.abs(y)) + np.abs(self._Rg) @ gterms

    def bdf_residual(self, t, y, a0, ghist):
        g = self.g(t, y)
        return self.residual(t, y, a0 * g + ghist), g

    def admissible(self, t, y):
        return True


def bdf_coefficients(h, hp=None):
    """(a0, a1, a2) of gdot_{n+1} = a0 g_{n+1} + a1 g_n + a2 g_{n-1} (BDF2), or BDF1 if hp is None."""
    if hp is None:
        return 1.0 / h, -1.0 / h, 0.0
    w = h / hp
    return (1.0 + 2.0 * w) / (h * (1.0 + w)), -(1.0 + w) / h, w * w / (h * (1.0 + w))


def bdf_weights(tn, past):
    """BDF coefficients at ``tn`` on the past times ``past`` (most recent first): (a0, [c_1, ..., c_k]) of
    gdot(tn) = a0 g(tn) + sum_j c_j g(past_j), the derivative at tn of the polynomial through the k + 1 points."""
    x = [tn] + list(past)
    a0 = sum(1.0 / (tn - xj) for xj in past)
    weights = []
    for j in range(1, len(x)):
        num = 1.0
        den = x[j] - x[0]
        for i in range(1, len(x)):
            if i != j:
                num *= tn - x[i]
                den *= x[j] - x[i]
        weights.append(num / den)
    return a0, weights


def high_order_error(ts, ys, a0):
    """Local error of BDF of order q = len(ts) - 2 at ts[0] (a0 its leading coefficient):
    -(1/a0) prod_{j=1..q} (t_0 - t_j) y[t_0, ..., t_{q+1}] with the divided difference of the q + 2 points
    (the exact solution's y^(q+1) / (q+1)!), the error constant of variable-step BDF-q."""
    q = len(ts) - 2
    dd = None
    for i, (ti, yi) in enumerate(zip(ts, ys)):
        w = 1.0
        for j, tj in enumerate(ts):
            if j != i:
                w *= ti - tj
        dd = yi / w if dd is None else dd + yi / w
    prod = 1.0
    for tj in ts[1:q + 1]:
        prod *= ts[0] - tj
    return -(prod / a0) * dd


def lagrange_weights(ts, t):
    """Weights w_j of the polynomial through the points at times ``ts``, evaluated at t: p(t) = sum_j w_j y_j."""
    out = []
    for j, tj in enumerate(ts):
        wj = 1.0
        for i, ti in enumerate(ts):
            if i != j:
                wj *= (t - ti) / (tj - ti)
        out.append(wj)
    return out


def lagrange_derivative_weights(ts, t, w=None):
    """Weights of the derivative at t of the polynomial through the points at times ``ts``:
    w_j'(t) = w_j(t) sum_{i != j} 1 / (t - t_i) away from the nodes (``w``: the ``lagrange_weights`` at t, if
    already computed); at a node t = t_m the limits
    w_m' = sum_{i != m} 1 / (t_m - t_i) and w_j' = (1 / (t_j - t_m)) prod_{i != j, m} (t_m - t_i) / (t_j - t_i)."""
    d = [t - ti for ti in ts]
    at = [m for m, dm in enumerate(d) if dm == 0.0]
    if not at:
        w = lagrange_weights(ts, t) if w is None else w
        inverse = sum(1.0 / dm for dm in d)
        return [wj * (inverse - 1.0 / dj) for wj, dj in zip(w, d)]
    m = at[0]
    out = []
    for j, tj in enumerate(ts):
        if j == m:
            out.append(sum(1.0 / (tj - ti) for i, ti in enumerate(ts) if i != m))
            continue
        wj = 1.0 / (tj - ts[m])
        for i, ti in enumerate(ts):
            if i != j and i != m:
                wj *= (ts[m] - ti) / (tj - ti)
        out.append(wj)
    return out


def lagrange_weights_many(nodes, t):
    """``lagrange_weights`` and ``lagrange_derivative_weights`` of many polynomials at once: row r of ``nodes``
    (R x (q + 1)) holds the times of polynomial r, ``t[r]`` where it is evaluated (never on one of its nodes).
    (W, D), each R x (q + 1). The products and sums are taken in the scalar functions' order, so the doubles
    are theirs."""
    nodes = np.asarray(nodes, dtype=float)
    t = np.asarray(t, dtype=float)
    d = t[:, None] - nodes
    gaps = nodes[:, :, None] - nodes[:, None, :]
    diagonal = np.arange(nodes.shape[1])
    gaps[:, diagonal, diagonal] = 1.0
    factors = d[:, None, :] / gaps
    factors[:, diagonal, diagonal] = 1.0
    W = np.multiply.reduce(factors, axis=2)
    return W, W * (np.add.reduce(1.0 / d, axis=1)[:, None] - 1.0 / d)


def lagrange(ts, ys, t):
    """The polynomial through the points (ts, ys) evaluated at t."""
    return np.dot(lagrange_weights(ts, t), np.asarray(ys))


def _as_slice(indices):
    """(the indices as a slice where they are evenly spaced and increasing, else as an index array; their count):
    a slice reads a view, an index array a copy, with the same values."""
    indices = np.asarray(indices, dtype=np.int64)
    steps = np.diff(indices)
    if indices.size and (indices.size == 1 or (steps[0] > 0 and np.all(steps == steps[0]))):
        step = int(steps[0]) if indices.size > 1 else 1
        return slice(int(indices[0]), int(indices[-1]) + 1, step), indices.size
    return indices, indices.size


def _error_factor(h, hp, hpp):
    """C/(K+C) of the Milne estimate for BDF1 (hpp None) or variable-step BDF2."""
    if hpp is None:
        C = -0.5 * h * h
        K = 0.5 * h * (h + hp)
    else:
        C = -h * h * (h + hp) ** 2 / (6.0 * (2.0 * h + hp))
        K = h * (h + hp) * (h + hp + hpp) / 6.0
    return C / (K + C)


class NewtonResult(NamedTuple):
    """A Newton solve (``VariableOrderBDF._newton``, ``_iterate``): ``converged``; the iterate ``y`` and its
    ``gdot`` (the converged one, else the best so far; ``gdot`` None if none); its ``residual`` relative to the
    row scale (inf if none)."""

    converged: bool
    y: np.ndarray
    gdot: np.ndarray | None
    residual: float


class LagrangeDenseOutput(DenseOutput):
    """The dense output of a BDF step: the polynomial through the ``nodes`` (the last order + 1 accepted times,
    oldest first; ``t_old`` and ``t`` the last two) and their ``states`` (rows). ``dense(s)`` is the state at s
    (``lagrange_weights``); ``with_rate(s, component)`` that state and the derivative of one of its components at
    s, from one set of weights (``lagrange_derivative_weights``)."""

    def __init__(self, nodes, states):
        super().__init__(nodes[-2], nodes[-1])
        self.nodes, self.states = nodes, states

    def __call__(self, t):
        return np.dot(lagrange_weights(self.nodes, t), self.states)

    def with_rate(self, t, component):
        w = lagrange_weights(self.nodes, t)
        return np.dot(w, self.states), np.dot(lagrange_derivative_weights(self.nodes, t, w), self.states[:, component])


ROW_SCALE_FLOOR = 1e-300
"""The least row scale: a residual is judged against at least this (docs/newton.md, N2)."""
SLOW_FACTOR = {False: 0.3, True: 10.0}
"""The stall factor of the iterations with a kept (False) or a fresh (True) Newton matrix (docs/newton.md)."""


class Iterations(NamedTuple):
    """The outcome of the Newton iterations of one solve (``newton_iterations``, docs/newton.md): ``converged``;
    ``y`` and ``g`` of the converged iterate, else of the best (the smallest relative residual; the start and
    ``g`` None if none had a finite residual); its relative ``residual`` (inf if none); ``iterations``, the index
    of the last iterate whose residual was evaluated; ``solves`` with the factorisation; ``first``, the relative
    residual of the first iterate (inf if it converged)."""

    converged: bool
    y: np.ndarray
    g: np.ndarray | None
    residual: float
    iterations: int
    solves: int
    first: float


def newton_iterations(problem, t, factorisation, y, a0, ghist, damping, tol, max_newton, slow_factor) -> Iterations:
    """The simplified Newton iterations for R(t, y, a0 g(y) + ghist) = 0 from y with ``factorisation`` (of the
    kept Newton matrix), steps N1-N7 of docs/newton.md; a problem's compiled ``iterations`` do the same."""
    scale = None
    previous = first = math.inf
    best = (y, None, math.inf)
    solves = 0
    for it in range(max_newton + 1):
        R, g = problem.bdf_residual(t, y, a0, ghist)
        if scale is None:
            scale = np.maximum(problem.row_scale(y, np.abs(a0 * g) + np.abs(ghist)), ROW_SCALE_FLOOR)
        rel = float(np.max(np.abs(R) / scale))
        if not rel < math.inf:
            break
        if rel < tol:
            return Iterations(True, y, g, rel, it, solves, first)
        if it == 0:
            first = rel
        if rel < best[2]:
            best = (y, g, rel)
        if it == max_newton or (it >= 1 and rel > slow_factor * previous):
            break
        previous = rel
        dy = damping * factorisation.solve(R)
        solves += 1
        y = y - dy
        if not (np.isfinite(dy.sum()) and problem.admissible(t, y)):
            break
    return Iterations(False, *best, it, solves, first)


class VariableOrderBDF(DAESolver):
    """One integration of a DAE problem, advanced by ``step()`` (the ``ivp.DAESolver`` contract).

    ``step(t_bound)`` tries steps (shrinking on rejection; a step that fails the error test is retried at its
    own order, as scipy's BDF does, one whose Newton iteration fails at the order below) until one is accepted or
    the step falls below ``h_min``; it returns ``(True, "")`` or ``(False, message)`` and then ``status`` is
    ``"newton_failed"`` or ``"step_too_small"``. After an accepted step: ``t``, ``y``, ``t_old``, ``gdot``,
    ``newton_residual``, ``h_last``, ``order``; ``dense_output()`` interpolates the last step
    (``LagrangeDenseOutput``); ``redo_last_step(t)`` replaces it by a step to an earlier ``t`` (used to stop
    exactly at an event). Counters: ``n_steps``, ``n_rejected``, ``n_newton`` (iterations), ``n_jacobians``
    (linearisations), ``n_factorisations``.
    """

    def __init__(self, problem, t0, y0, *, rtol=1e-6, atol=1e-9, error_mask=None, error_groups=None, h0=None,
                 h_min=1e-14, h_max=math.inf, h_max_rel=math.inf, newton_tol=1e-10, max_newton=12, max_ratio=2.0,
                 history=None, max_order=2):
        self.problem = problem
        y0 = np.asarray(y0, dtype=float)
        n = y0.size
        self.mask = np.ones(n, bool) if error_mask is None else np.asarray(error_mask, bool)
        self._masked = np.flatnonzero(self.mask)
        self._groups = [_as_slice(g) for g in (error_groups if error_groups is not None else [self._masked])]
        self.atol = np.array(np.broadcast_to(np.asarray(atol, dtype=float), (n,)))
        self.rtol, self.h_min, self.h_max, self.h_max_rel = rtol, h_min, h_max, h_max_rel
        self.newton_tol, self.max_newton, self.max_ratio = newton_tol, max_newton, max_ratio
        if not 2 <= max_order <= MAX_ORDER:
            raise ValueError(f"max_order must lie in 2..{MAX_ORDER}, got {max_order!r}")
        self.max_order = int(max_order)
        self._keep = max(3, self.max_order + 2)
        pts = list(history) if history else []
        if not pts or pts[-1][0] != t0:
            pts.append((t0, y0.copy()))
        self._pts = pts[-self._keep:]
        self._g = [problem.g(tp, yp) for tp, yp in self._pts]
        self.h = h0 if h0 is not None else 1e-6
        self.status = "running"
        self.n_steps = self.n_rejected = self.n_newton = self.n_jacobians = self.n_factorisations = 0
        self.gdot = None
        self.newton_residual = math.nan
        self.h_last = math.nan
        self.order = 1
        self._order = 2
        self._at_order = 0
        self._lin = None
        self._fac = None
        self._fac_a0 = None
        self._refresh = False
        self._previous = None

    @property
    def t(self):
        return self._pts[-1][0]

    @property
    def y(self):
        return self._pts[-1][1]

    @property
    def t_old(self):
        return self._previous[0][-1][0] if self._previous is not None else None

    @property
    def history(self):
        return list(self._pts)

    # ---- Newton ----------------------------------------------------------------------------------------
    def _factor(self, a0):
        R_y, R_gdot_g_y = self._lin
        self._fac = self.problem.factorise(R_y + a0 * R_gdot_g_y)
        self._fac_a0 = a0
        self.n_factorisations += 1

    def _linearise(self, t, y, gdot):
        self._lin = self.problem.linearise(t, y, gdot)
        self.n_jacobians += 1

    def _newton(self, t, y0, a0, ghist) -> "NewtonResult":
        """Solve R(t, y, a0 g(y) + ghist) = 0 from y0: a ``NewtonResult`` (docs/newton.md, the stepper's rules).

        First with the kept factorisation while a0 is within a factor ``REUSE`` of the a0 it was made with (the
        corrections are then scaled by 2 / (1 + a0 / a0_factor), as in SUNDIALS IDA); if that stalls, once more
        with a matrix linearised at the best iterate so far (the smallest relative residual; y0 if none).
        """
        p = self.problem
        result = NewtonResult(False, y0, None, math.inf)
        reusable = (self._fac is not None and not self._refresh and 1.0 / REUSE < a0 / self._fac_a0 < REUSE)
        self._refresh = False
        for fresh in ((False, True) if reusable else (True,)):
            y = result.y.copy() if result.residual < math.inf else y0.copy()
            if fresh:
                self._linearise(t, y, a0 * p.g(t, y) + ghist)
                try:
                    self._factor(a0)
                except SingularMatrix:
                    self._fac = None
                    return NewtonResult(False, y0, None, math.inf)
            result = self._iterate(t, y, a0, ghist, fresh, 2.0 / (1.0 + a0 / self._fac_a0))
            if result.converged:
                return result
        return result

    def _iterate(self, t, y, a0, ghist, fresh, damping) -> "NewtonResult":
        """The iterations from y with the kept factorisation (the problem's compiled ``iterations`` where it has
        them, else ``newton_iterations``), counted, and the refresh rule applied: the converged iterate, else the
        best."""
        p = self.problem
        slow_factor = SLOW_FACTOR[fresh]
        out = None
        if getattr(p, "iterations", None) is not None:
            out = p.iterations(self._fac, y, a0, ghist, damping, self.newton_tol, self.max_newton, slow_factor)
        if out is None:
            out = newton_iterations(p, t, self._fac, y, a0, ghist, damping, self.newton_tol, self.max_newton,
                                    slow_factor)
        self.n_newton += out.solves
        if not out.converged:
            return NewtonResult(False, out.y, None if out.g is None else a0 * out.g + ghist, out.residual)
        if not fresh and out.iterations >= 2 and (out.residual / out.first) ** (1.0 / out.iterations) > REFRESH_RATE:
            self._refresh = True
        self._g_new = out.g
        return NewtonResult(True, out.y, a0 * out.g + ghist, out.residual)

    # ---- one step --------------------------------------------------------------------------------------
    def _err_norm(self, e, y):
        """The largest over the error groups of the RMS of e / (atol + rtol |y|) within the group."""
        out = 0.0
        for i, size in self._groups:
            if size == 1:
                r = float(e[i.start]) / (float(self.atol[i.start]) + self.rtol * abs(float(y[i.start])))
                out = max(out, math.sqrt(r * r))
                continue
            r = e[i] / (self.atol[i] + self.rtol * np.abs(y[i]))
            out = max(out, math.sqrt(float(np.dot(r, r)) / size))
        return out

    def _step_order(self):
        """Order of the next step: 1 from a single point, then 2; above 2 (``max_order`` > 2) the order chosen by
        ``_select_order``, never more than the past points allow (k + 1 for the predictor of order k)."""
        n = len(self._pts)
        if n == 1:
            return 1
        return min(self._order, n - 1) if self._order > 2 else 2

    def _attempt(self, h):
        """A step of size h from the last point: (ok, y, gdot, err, relative residual, order)."""
        order = self._step_order()
        if order > 2:
            return self._attempt_high(h, order)
        pts, gs = self._pts[-3:], self._g[-3:]
        t = pts[-1][0]
        tn = t + h
        if len(pts) >= 2:
            a0, a1, a2 = bdf_coefficients(h, t - pts[-2][0])
            ghist = a1 * gs[-1] + a2 * gs[-2]
        else:
            a0, a1, _ = bdf_coefficients(h)
            ghist = a1 * gs[-1]
        ts = [q[0] for q in pts]
        ys = [q[1] for q in pts]
        ypred = lagrange(ts, ys, tn) if len(pts) >= 2 else ys[-1].copy()
        ok, ynew, gdot, rel = self._newton(tn, ypred, a0, ghist)
        if not ok and len(pts) >= 2:
            ok, ynew, gdot, rel = self._newton(tn, ys[-1].copy(), a0, ghist)
        if not ok:
            return False, None, None, math.inf, rel, order
        if len(pts) == 1:
            err = 0.0
        elif len(pts) == 2:
            err = self._err_norm(_error_factor(h, ts[-1] - ts[-2], None) * (ynew - ypred), ynew)
        else:
            err = self._err_norm(_error_factor(h, ts[-1] - ts[-2], ts[-2] - ts[-3]) * (ynew - ypred), ynew)
        return True, ynew, gdot, err, rel, order

    def _attempt_high(self, h, k):
        """A step of order k >= 3: variable-coefficient BDF-k on the last k points, predicted by the polynomial
        through the last k + 1, local error ``(y - y_p) / (1 - a0 H_{k+1})`` (``high_order_error``)."""
        past = self._pts[-(k + 1):]
        gs = self._g[-k:]
        tn = past[-1][0] + h
        a0, weights = bdf_weights(tn, [q[0] for q in reversed(past[1:])])
        ghist = weights[0] * gs[-1]
        for w, g in zip(weights[1:], reversed(gs[:-1])):
            ghist = ghist + w * g
        ypred = lagrange([q[0] for q in past], [q[1] for q in past], tn)
        ok, ynew, gdot, rel = self._newton(tn, ypred, a0, ghist)
        if not ok:
            ok, ynew, gdot, rel = self._newton(tn, past[-1][1].copy(), a0, ghist)
        if not ok:
            return False, None, None, math.inf, rel, k
        err = self._err_norm((ynew - ypred) / (1.0 - a0 * (tn - past[0][0])), ynew)
        return True, ynew, gdot, err, rel, k

    def _order_errors(self, k):
        """Error norms of orders k - 1 and k + 1 for the step just accepted (order k), from divided differences
        of the accepted points (``high_order_error``); None where the order is out of range or the points are
        too few."""
        ts = [q[0] for q in reversed(self._pts)]
        ys = [q[1] for q in reversed(self._pts)]
        out = []
        for q in (k - 1, k + 1):
            if q < 2 or q > self.max_order or len(ts) < q + 2:
                out.append(None)
                continue
            a0 = sum(1.0 / (ts[0] - tj) for tj in ts[1:q + 1])
            out.append(self._err_norm(high_order_error(ts[:q + 2], ys[:q + 2], a0), ys[0]))
        return out

    def _accept(self, tn, ynew, gdot, rel, order):
        self._previous = (list(self._pts), list(self._g), self.h, self._order, self._at_order)
        self._pts = (self._pts + [(tn, ynew)])[-self._keep:]
        self._g = (self._g + [self._g_new])[-self._keep:]
        self._at_order += 1
        self.gdot, self.newton_residual, self.order = gdot, rel, order
        self.h_last = tn - self._previous[0][-1][0]
        self.n_steps += 1

    def step(self, t_bound=math.inf):
        """Advance by one accepted step, not beyond ``t_bound``; (ok, message)."""
        while True:
            t = self.t
            h = min(self.h, t_bound - t, self.h_max, max(self.h_max_rel * abs(t), self.h_min))
            if len(self._pts) >= 2:
                h = min(h, STEP_RATIO[self._step_order()] * (t - self._pts[-2][0]))
            ok, ynew, gdot, err, rel, order = self._attempt(h)
            if ok and err <= 1.0:
                self._accept(t + h, ynew, gdot, rel, order)
                fac = 2.0 if err == 0.0 else min(self.max_ratio, max(0.2, 0.9 * err ** (-1.0 / (order + 1))))
                if self.max_order > 2 and order >= 2 and self._at_order >= order + 1:
                    fac = self._select_order(order, err, fac)
                self.h = h * fac
                return True, ""
            self.n_rejected += 1
            if not ok and order > 2:
                self._order, self._at_order = order - 1, 0
            self.h = h * (0.25 if not ok else max(0.2, 0.9 * err ** (-1.0 / (order + 1))))
            if self.h < self.h_min * max(1.0, abs(t)):
                self.status = "newton_failed" if not ok else "step_too_small"
                return False, (f"step {self.h:.3e} below h_min at t={t:.6g} "
                               f"({'Newton did not converge' if not ok else 'error test failed'}; "
                               f"last relative residual {rel:.2e})")

    def _select_order(self, k, err, fac):
        """After k + 1 steps at order k: the order among k - 1, k, k + 1 (within 2..max_order) whose error
        estimate allows the largest next step, and that step's factor (as scipy's BDF chooses; as there, the
        next choice comes q + 1 steps later)."""
        lower, higher = self._order_errors(k)
        best, best_fac = k, fac
        for q, e in ((k - 1, lower), (k + 1, higher)):
            if e is None:
                continue
            f = self.max_ratio if e == 0.0 else min(self.max_ratio, max(0.2, 0.9 * e ** (-1.0 / (q + 1))))
            if f > best_fac:
                best, best_fac = q, f
        self._order, self._at_order = best, 0
        return best_fac

    def dense_output(self) -> "LagrangeDenseOutput":
        """The polynomial through the last step's order + 1 points (``LagrangeDenseOutput``)."""
        if self.t_old is None:
            raise RuntimeError("no step to interpolate")
        pts = self._pts[-(self.order + 1):]
        return LagrangeDenseOutput([q[0] for q in pts], np.array([q[1] for q in pts]))

    def redo_last_step(self, t_target):
        """Replace the last accepted step by one from its start to ``t_target`` (not later); (ok, y)."""
        if self._previous is None:
            raise RuntimeError("no step to redo")
        pts, gs, h, order, at_order = self._previous
        self._pts, self._g, self.h, self._order, self._at_order = list(pts), list(gs), h, order, at_order
        self.n_steps -= 1
        ok, ynew, gdot, err, rel, order = self._attempt(t_target - self.t)
        if not ok:
            return False, None
        self._accept(t_target, ynew, gdot, rel, order)
        return True, ynew


@dataclass
class IntegrationResult:
    """The end of ``integrate``: ``event_loop``'s status and message, the last point, the counters, the terminal
    event it ended on (``event``, its name, or None) and the record events met on the way (``crossings``: (name,
    time) pairs in time order)."""

    status: str
    message: str
    t: float
    y: np.ndarray
    n_steps: int
    n_rejected: int
    event: str | None = None
    crossings: list = field(default_factory=list)


def integrate(problem, t0, y0, t_end, *, events=(), callback=None, **options):
    """``ivp.event_loop`` on a ``VariableOrderBDF`` of ``problem`` from (t0, y0) (consistent) to t_end: an
    ``IntegrationResult``. ``options`` go to ``VariableOrderBDF``; ``events`` are ``ivp.Event``;
    ``callback(solver)``, called on every accepted point, stops the integration by returning a string (the
    status then)."""
    solver = VariableOrderBDF(problem, t0, y0, **options)
    events = list(events)
    crossings = []

    def after_step(solver, step):
        crossings.extend((c.event.name, c.t) for c in step.crossings)
        out = callback(solver) if callback is not None else None
        if isinstance(out, str):
            return out, f"stopped by callback at t={solver.t:.6g}: {out}"
        return None

    end = event_loop(solver, events, t_end, after_step=after_step)
    name = events[end.event].name if end.event is not None else None
    return IntegrationResult(end.status, end.message, solver.t, solver.y, solver.n_steps, solver.n_rejected, name,
                             crossings)
