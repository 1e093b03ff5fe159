"""Adaptive variable-step BDF2 integrator for implicit DAEs in conservation form (no physics here).

The system is written as

    R(t, y, d/dt g(y)) = 0,

where ``g`` maps the unknowns ``y`` (n values) to the conserved quantities (m values) whose time derivative
enters the residual; rows of ``R`` that do not involve ``gdot`` are algebraic constraints. The time
derivative of ``g`` at ``t_{n+1}`` is the derivative of the polynomial interpolating ``g`` at the last two
(BDF1, backward Euler) or three (BDF2) points, so the scheme is conservative for any linear functional of
``g`` that the residual conserves. BDF2 with variable steps is L-stable-like (A-stable, stiffly accurate) and
second order; the step ratio is kept below 1 + sqrt(2) for zero stability.

Local error: ``y_{n+1}`` is compared with the polynomial extrapolation of the past points (Milne's device),
``err = C / (K + C) (y_c - y_p)``, with ``C`` the error constant of the variable-step formula and ``K`` that
of the extrapolation (both derived from the third, resp. second, divided difference). Newton's method uses
the exact sparse Jacobian ``R_y + a0 R_gdot g_y`` and is declared converged when every row's residual is
below ``newton_tol`` relative to the sum of the magnitudes of that row's terms (for the time derivative, the
magnitudes of the BDF terms a0 g_{n+1} and the history, which bound its rounding error).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.optimize import brentq

__all__ = ["DAEProblem", "StepperResult", "Event", "integrate", "bdf_coefficients"]


class DAEProblem:
    """Interface the stepper needs. Subclasses implement the four methods."""

    def g(self, t, y):  # pragma: no cover - interface
        raise NotImplementedError

    def g_jacobian(self, t, y):  # pragma: no cover - interface
        """Sparse (m, n) matrix dg/dy."""
        raise NotImplementedError

    def residual(self, t, y, gdot):  # pragma: no cover - interface
        raise NotImplementedError

    def jacobians(self, t, y, gdot):  # pragma: no cover - interface
        """(R_y sparse (n, n), R_gdot sparse (n, m))."""
        raise NotImplementedError

    def unknown_scale(self, y):
        """Typical magnitude of each unknown, used to judge a residual row against round-off (default |y|)."""
        return np.abs(y)

    def admissible(self, t, y):
        """False rejects a Newton iterate (e.g. a negative gap); the step is then retried smaller."""
        return True


@dataclass
class Event:
    """A scalar function of (t, y) whose zero stops the integration (located to ``tol`` in t)."""

    function: object
    direction: float = 0.0
    name: str = "event"
    tol: float = 1e-12


@dataclass
class StepperResult:
    status: str
    message: str
    t: float
    y: np.ndarray
    n_steps: int
    n_rejected: int
    event: str | None = None
    history: list = field(default_factory=list)


def bdf_coefficients(h, hp=None):
    """Coefficients (a0, a1, a2) of gdot_{n+1} = a0 g_{n+1} + a1 g_n + a2 g_{n-1} (BDF2), or BDF1 if hp is None."""
    if hp is None:
        return 1.0 / h, -1.0 / h, 0.0
    w = h / hp
    return (1.0 + 2.0 * w) / (h * (1.0 + w)), -(1.0 + w) / h, w * w / (h * (1.0 + w))


def _extrapolate(ts, ys, t):
    """Lagrange polynomial through the points (ts, ys) evaluated at t."""
    out = np.zeros_like(ys[0])
    for j, (tj, yj) in enumerate(zip(ts, ys)):
        wj = 1.0
        for i, ti in enumerate(ts):
            if i != j:
                wj *= (t - ti) / (tj - ti)
        out = out + wj * yj
    return out


def _error_factor(h, hp, hpp):
    """C/(K+C) of the Milne estimate for BDF1 (hpp None) or variable-step BDF2."""
    if hpp is None:
        C = -0.5 * h * h
        K = 0.5 * h * (h + hp)
    else:
        C = -h * h * (h + hp) ** 2 / (6.0 * (2.0 * h + hp))
        K = h * (h + hp) * (h + hp + hpp) / 6.0
    return C / (K + C)


class _Newton:
    def __init__(self, problem, newton_tol, max_iter):
        self.problem = problem
        self.tol = newton_tol
        self.max_iter = max_iter
        self.last_condition = None

    def relative_residual(self, R, Ry, Rg, y, gterms):
        scale = abs(Ry) @ self.problem.unknown_scale(y) + abs(Rg) @ gterms
        scale = np.maximum(scale, 1e-300)
        return float(np.max(np.abs(R) / scale))

    def solve(self, t, y0, a0, ghist):
        """Solve R(t, y, a0 g(y) + ghist) = 0 from y0. Returns (ok, y, relative residual, iterations)."""
        p = self.problem
        y = y0.copy()
        rel = math.inf
        for it in range(self.max_iter + 1):
            gy = p.g(t, y)
            gdot = a0 * gy + ghist
            R = p.residual(t, y, gdot)
            if not np.all(np.isfinite(R)):
                return False, y, math.inf, it
            Ry, Rg = p.jacobians(t, y, gdot)
            rel = self.relative_residual(R, Ry, Rg, y, np.abs(a0 * gy) + np.abs(ghist))
            if rel < self.tol:
                self.gdot = gdot
                return True, y, rel, it
            if it == self.max_iter:
                break
            J = (Ry + a0 * (Rg @ p.g_jacobian(t, y))).tocsc()
            try:
                dy = spla.splu(J).solve(R)
            except RuntimeError:
                return False, y, rel, it
            if not np.all(np.isfinite(dy)):
                return False, y, rel, it
            y = y - dy
            if not p.admissible(t, y):
                return False, y, rel, it
        return False, y, rel, self.max_iter


def integrate(problem, t0, y0, t_end, *, rtol=1e-6, atol=1e-9, error_mask=None, h0=None, h_min=1e-14,
              h_max=math.inf, max_steps=100000, events=(), callback=None, newton_tol=1e-10,
              max_newton=12, history=None, max_ratio=2.0, h_max_rel=math.inf):
    """Integrate the DAE from (t0, y0) (consistent) to t_end with BDF2 and local error control.

    ``error_mask`` selects the components entering the error norm (weights atol + rtol |y|, RMS norm).
    ``h_max_rel`` caps the step at that fraction of |t| (dense log-spaced output).
    ``history`` may pass [(t, y), ...] of earlier accepted points to continue BDF2 without a restart.
    ``callback(t, y, info)`` is called on every accepted point; a returned string stops the run with that
    status. Events stop the run at the located zero with status "event".
    """
    y0 = np.asarray(y0, dtype=float)
    n = y0.size
    mask = np.ones(n, bool) if error_mask is None else np.asarray(error_mask, bool)
    atol = np.broadcast_to(np.asarray(atol, dtype=float), (n,))
    newton = _Newton(problem, newton_tol, max_newton)
    pts = list(history) if history else [(t0, y0.copy())]
    if pts[-1][0] != t0:
        pts.append((t0, y0.copy()))
    pts = pts[-3:]
    h = h0 if h0 is not None else 1e-6 * max(abs(t_end - t0), 1e-300)
    h = min(h, h_max, t_end - t0)
    n_steps = n_rejected = 0
    ev_values = [float(e.function(t0, y0)) for e in events]
    ev_armed = [abs(v) > e.tol for v, e in zip(ev_values, events)]
    record = []

    def err_norm(e, y):
        w = atol[mask] + rtol * np.abs(y[mask])
        return float(np.sqrt(np.mean((e[mask] / w) ** 2)))

    def take_step(hstep):
        t, y = pts[-1]
        tn = t + hstep
        gs = [problem.g(tp, yp) for tp, yp in pts]
        if len(pts) >= 2:
            hp = t - pts[-2][0]
            a0, a1, a2 = bdf_coefficients(hstep, hp)
            ghist = a1 * gs[-1] + a2 * gs[-2]
            order = 2
        else:
            a0, a1, _ = bdf_coefficients(hstep)
            ghist = a1 * gs[-1]
            order = 1
        ts = [p[0] for p in pts]
        ys = [p[1] for p in pts]
        ypred = _extrapolate(ts, ys, tn) if len(pts) >= 2 else y.copy()
        ok, ynew, rel, its = newton.solve(tn, ypred, a0, ghist)
        if not ok and len(pts) >= 2:
            ok, ynew, rel, its = newton.solve(tn, y.copy(), a0, ghist)
        if not ok:
            return False, None, None, rel, order
        if len(pts) == 1:
            err = 0.0
        elif len(pts) == 2:
            err = err_norm(_error_factor(hstep, ts[-1] - ts[-2], None) * (ynew - ypred), ynew)
        else:
            factor = _error_factor(hstep, ts[-1] - ts[-2], ts[-2] - ts[-3])
            err = err_norm(factor * (ynew - ypred), ynew)
        return True, ynew, err, (rel, newton.gdot), order

    status, message, event_name = "t_end", "reached t_end", None
    while pts[-1][0] < t_end * (1 - 1e-15) - 1e-300:
        if n_steps >= max_steps:
            status, message = "max_steps", f"max_steps={max_steps} reached"
            break
        t, y = pts[-1]
        h = min(h, t_end - t, h_max, max(h_max_rel * abs(t), h_min))
        if len(pts) >= 2:
            h = min(h, (1 + math.sqrt(2)) * 0.98 * (t - pts[-2][0]))
        ok, ynew, err, relg, order = take_step(h)
        rel, gdot = relg if ok else (relg, None)
        if not ok or err > 1.0:
            n_rejected += 1
            h = h * (0.25 if not ok else max(0.2, 0.9 * err ** (-1.0 / (order + 1))))
            if h < h_min * max(1.0, abs(t)):
                status = "newton_failed" if not ok else "step_too_small"
                message = (f"step {h:.3e} below h_min at t={t:.6g} "
                           f"({'Newton did not converge' if not ok else 'error test failed'}; "
                           f"last relative residual {rel:.2e})")
                break
            continue
        tn = t + h
        # event location on the accepted step
        fired = None
        new_vals = []
        for j, e in enumerate(events):
            v = float(e.function(tn, ynew))
            new_vals.append(v)
            v0 = ev_values[j]
            if ev_armed[j]:
                crossed = ((v0 > 0 >= v) if e.direction < 0 else (v0 < 0 <= v) if e.direction > 0
                           else (v0 * v <= 0 and v0 != 0))
            else:
                # started on its zero (just after a switch): fires only if it moves clearly to the far side
                crossed = (v < -e.tol) if e.direction < 0 else (v > e.tol) if e.direction > 0 else False
                ev_armed[j] = abs(v) > e.tol and not crossed
            if crossed and fired is None:
                fired = j
        if fired is not None:
            e = events[fired]
            loc = _locate(problem, e, pts, (tn, ynew), take_step)
            if loc is None:
                status, message = "event_location_failed", f"could not locate event {e.name}"
                break
            te, ye, (rel, gdot) = loc
            pts.append((te, ye))
            pts = pts[-3:]
            n_steps += 1
            record.append((te, rel))
            if callback is not None:
                callback(te, ye, {"newton_residual": rel, "h": te - t, "order": order, "gdot": gdot})
            status, message, event_name = "event", f"event {e.name} at t={te:.10g}", e.name
            break
        ev_values = new_vals
        pts.append((tn, ynew))
        pts = pts[-3:]
        n_steps += 1
        record.append((tn, rel))
        if callback is not None:
            out = callback(tn, ynew, {"newton_residual": rel, "h": h, "order": order, "gdot": gdot})
            if isinstance(out, str):
                status, message = out, f"stopped by callback at t={tn:.6g}: {out}"
                break
        fac = 2.0 if err == 0.0 else min(max_ratio, max(0.2, 0.9 * err ** (-1.0 / (order + 1))))
        h = h * fac
    tl, yl = pts[-1]
    res = StepperResult(status=status, message=message, t=tl, y=yl, n_steps=n_steps,
                        n_rejected=n_rejected, event=event_name, history=pts)
    return res


def _locate(problem, event, pts, new_pt, take_step):
    """Zero of the event function: root of the interpolant, then steps to it refined by secant updates."""
    t, y = pts[-1]
    tn, yn = new_pt
    ts = [p[0] for p in pts[-2:]] + [tn]
    ys = [p[1] for p in pts[-2:]] + [yn]
    f = lambda s: float(event.function(s, _extrapolate(ts, ys, s)))
    fa, fb = float(event.function(t, y)), float(event.function(tn, yn))
    try:
        te = brentq(f, t, tn, xtol=1e-14 * max(1.0, abs(tn))) if fa * fb < 0 else tn
    except ValueError:
        te = tn
    best = None
    ta, va = t, fa
    for _ in range(8):
        if te <= t:
            te = t + 1e-3 * (tn - t)
        ok, ye, err, rel, order = take_step(te - t)
        if not ok:
            return best
        v = float(event.function(te, ye))
        best = (te, ye, rel)
        if abs(v) <= event.tol or abs(te - ta) < 1e-15 * max(1.0, abs(te)):
            return best
        if v == va:
            return best
        t_next = te - v * (te - ta) / (v - va)
        ta, va = te, v
        te = min(max(t_next, t + 1e-9 * (tn - t)), tn)
    return best
