"""Primitives of the trajectory measures: the ``Measure`` record, the trajectory's samples, first crossings,
the local exponent n(T) = d ln Zm / d ln T and the least-squares power-law fits (paper §§2.3, 4, 5).

Shared by ``measures``, ``crossover``, ``power_laws``, ``collapse`` and ``tanner_sensitivity``; nothing here calls
a solver.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq, minimize_scalar
from scipy.special import stdtrit

class Outcome:
    """``reason`` is empty when the value could be computed."""

    @property
    def ok(self) -> bool:
        return self.reason == ""


@dataclass(frozen=True)
class Measure(Outcome):
    """A scalar measure: ``value`` (NaN when it cannot be computed), the ``reason`` why (empty when it
    could), a ``note`` qualifying a valid value, and measure-specific ``details``."""

    value: float
    reason: str = ""
    note: str = ""
    details: dict = field(default_factory=dict)


def fail(reason, **details):
    return Measure(math.nan, reason, details=details)


def samples(T, zm):
    """Finite samples sorted by T with repeated times removed (the first row at a time is kept)."""
    T = np.asarray(T, dtype=float)
    zm = np.asarray(zm, dtype=float)
    keep = np.isfinite(T) & np.isfinite(zm)
    idx = np.flatnonzero(keep)
    idx = idx[np.argsort(T[idx], kind="stable")]
    Ts = T[idx]
    first = np.concatenate(([True], np.diff(Ts) > 0)) if Ts.size else np.zeros(0, bool)
    return idx[first]


def trajectory_arrays(trajectory):
    idx = samples(trajectory["T"].to_numpy(), trajectory["zm"].to_numpy())
    T = trajectory["T"].to_numpy(dtype=float)[idx]
    zm = trajectory["zm"].to_numpy(dtype=float)[idx]
    speed = (trajectory["dzm_dT"].to_numpy(dtype=float)[idx] if "dzm_dT" in trajectory.columns else None)
    return idx, T, zm, speed


def first_crossing(x, y, level, dydx=None):
    """First x at which y (sampled at increasing x) reaches ``level`` from below; None when it never does.

    Between the two samples that bracket it: the cubic Hermite interpolant when the derivative ``dydx`` is
    given (the solver's dense solution: error O(dx^4)), else the linear one."""
    above = np.flatnonzero(y >= level)
    if above.size == 0:
        return None
    i = above[0]
    if i == 0:
        return float(x[0])
    x0, x1, y0, y1 = x[i - 1], x[i], y[i - 1], y[i]
    linear = float(x0 + (level - y0) * (x1 - x0) / (y1 - y0))
    if dydx is None or not (np.isfinite(dydx[i - 1]) and np.isfinite(dydx[i])):
        return linear
    d = x1 - x0
    m0, m1 = dydx[i - 1] * d, dydx[i] * d

    def hermite(s):
        return ((2 * s**3 - 3 * s**2 + 1) * y0 + (s**3 - 2 * s**2 + s) * m0 + (-2 * s**3 + 3 * s**2) * y1
                + (s**3 - s**2) * m1 - level)

    if hermite(0.0) * hermite(1.0) > 0:
        return linear
    return float(x0 + d * brentq(hermite, 0.0, 1.0, xtol=1e-15))


def interpolate_zm(trajectory, T):
    """Zm of a trajectory at times ``T`` inside its sampled range (``samples``: sorted, repeated times once);
    NaN outside the range. With the solver's speed ``dzm_dT`` finite at every sample, the cubic Hermite
    interpolant of (Zm, dZm/dT) (error O(dT^4)); otherwise the monotone piecewise cubic (PCHIP) of Zm."""
    from scipy.interpolate import CubicHermiteSpline, PchipInterpolator

    _, Ts, zm, speed = trajectory_arrays(trajectory)
    T = np.asarray(T, dtype=float)
    out = np.full(T.shape, math.nan)
    if Ts.size < 2:
        return out
    inside = (T >= Ts[0]) & (T <= Ts[-1])
    if speed is not None and np.all(np.isfinite(speed)):
        out[inside] = CubicHermiteSpline(Ts, zm, speed)(T[inside])
    else:
        out[inside] = PchipInterpolator(Ts, zm)(T[inside])
    return out


def local_exponent(T, zm, *, dzm_dT=None, smoothing=0.0):
    """n(T) = d ln Zm / d ln T on the samples with T > 0 and Zm > 0; returns (T, n) for those samples.

    With ``dzm_dT`` (the solver's meniscus speed) finite on all of them, n = T dZm/dT / Zm exactly.
    Otherwise, with ``smoothing`` = 0, the second-order finite difference of ln Zm on the nonuniform
    grid ln T (``numpy.gradient`` with coordinates; exact where Zm is a power law); with
    ``smoothing`` = w > 0, the least-squares slope of ln Zm against ln T over the samples within
    |ln T - ln T_i| <= w/2 (at least the two neighbours).
    """
    T = np.asarray(T, dtype=float)
    zm = np.asarray(zm, dtype=float)
    idx = samples(T, zm)
    idx = idx[(T[idx] > 0) & (zm[idx] > 0)]
    Tv, zv = T[idx], zm[idx]
    if Tv.size < 2:
        return Tv, np.full(Tv.size, math.nan)
    if dzm_dT is not None:
        speed = np.asarray(dzm_dT, dtype=float)[idx]
        if np.all(np.isfinite(speed)):
            return Tv, Tv * speed / zv
    x, y = np.log(Tv), np.log(zv)
    if smoothing <= 0:
        return Tv, np.gradient(y, x, edge_order=2 if x.size > 2 else 1)
    n = np.empty_like(x)
    for i in range(x.size):
        sel = np.abs(x - x[i]) <= 0.5 * smoothing
        sel[max(i - 1, 0):i + 2] = True
        xs, ys = x[sel], y[sel]
        xc = xs - xs.mean()
        n[i] = np.dot(xc, ys - ys.mean()) / np.dot(xc, xc)
    return Tv, n


def trajectory_exponent(trajectory, *, smoothing=0.0, use_speed=True):
    """``local_exponent`` of a trajectory table; the speed column is used when ``use_speed`` and finite."""
    speed = trajectory["dzm_dT"] if (use_speed and "dzm_dT" in trajectory.columns) else None
    return local_exponent(trajectory["T"], trajectory["zm"], dzm_dT=speed, smoothing=smoothing)


def final_exponent(trajectory, *, smoothing=0.0, use_speed=True):
    """The local exponent at the last sample: how far the run is from having settled."""
    T, n = trajectory_exponent(trajectory, smoothing=smoothing, use_speed=use_speed)
    return float(n[-1]) if n.size else math.nan

@dataclass(frozen=True)
class PowerLawFit(Outcome):
    """Zm = prefactor sqrt(2E) T^exponent fitted over ``window`` (paper Figs. 5-6)."""

    exponent: float
    prefactor: float
    window: tuple
    n_points: int
    rms_residual: float
    reason: str = ""

    def __call__(self, T):
        return self.prefactor * np.asarray(T, dtype=float) ** self.exponent


def log_weights(x):
    """Trapezoid weights in x, so that the fit weighs each decade of T alike however it is sampled."""
    if x.size == 1:
        return np.ones(1)
    dx = np.diff(x)
    return 0.5 * (np.concatenate(([0.0], dx)) + np.concatenate((dx, [0.0])))


def fit_power_law(T, zm, window, E, *, exponent=None):
    """Fit Zm = c sqrt(2E) T^n (the paper's form) over window = (T0, T1) by weighted least squares of
    ln(Zm / sqrt(2E)) against ln T (trapezoid weights in ln T). With ``exponent`` given, only c is fitted.
    """
    T0, T1 = float(window[0]), float(window[1])
    T = np.asarray(T, dtype=float)
    zm = np.asarray(zm, dtype=float)
    idx = samples(T, zm)
    idx = idx[(T[idx] >= T0) & (T[idx] <= T1) & (T[idx] > 0) & (zm[idx] > 0)]
    need = 1 if exponent is not None else 3
    if not (0 < T0 < T1):
        return PowerLawFit(math.nan, math.nan, (T0, T1), 0, math.nan, f"invalid window {window!r}")
    if idx.size < need:
        return PowerLawFit(math.nan, math.nan, (T0, T1), int(idx.size), math.nan,
                           f"{idx.size} samples in window [{T0:g}, {T1:g}], need {need}")
    x = np.log(T[idx])
    y = np.log(zm[idx] / math.sqrt(2.0 * E))
    w = log_weights(x) if x.size > 1 else np.ones(1)
    if exponent is None:
        A = np.column_stack([np.ones_like(x), x]) * np.sqrt(w)[:, None]
        (lnc, n), *_ = np.linalg.lstsq(A, y * np.sqrt(w), rcond=None)
    else:
        n = float(exponent)
        lnc = np.sum(w * (y - n * x)) / np.sum(w)
    rms = math.sqrt(np.sum(w * (y - lnc - n * x) ** 2) / np.sum(w))
    return PowerLawFit(float(n), math.exp(lnc), (T0, T1), int(idx.size), rms)


@dataclass(frozen=True)
class BrokenPowerLawFit(Outcome):
    """Two power laws Zm = c_i sqrt(2E) T^n_i joined continuously at ``crossover``."""

    exponents: tuple
    prefactors: tuple
    crossover: float
    n_points: int
    rms_residual: float
    reason: str = ""


def fit_broken_power_law(T, zm, E, *, window=None, min_points=3):
    """Least-squares fit of a continuous two-segment line to ln(Zm/sqrt(2E)) against ln T.

    For a trial break x_b the model a + n1 min(x - x_b, 0) + n2 max(x - x_b, 0) is linear in (a, n1, n2);
    the break is the minimiser of the residual over the samples (each segment keeps ``min_points``),
    refined by bounded Brent minimisation between the neighbouring samples. Uniform weights.
    """
    T = np.asarray(T, dtype=float)
    zm = np.asarray(zm, dtype=float)
    idx = samples(T, zm)
    idx = idx[(T[idx] > 0) & (zm[idx] > 0)]
    if window is not None:
        idx = idx[(T[idx] >= window[0]) & (T[idx] <= window[1])]
    nan2 = (math.nan, math.nan)
    if idx.size < 2 * min_points:
        return BrokenPowerLawFit(nan2, nan2, math.nan, int(idx.size), math.nan,
                                 f"{idx.size} samples, need {2 * min_points}")
    x = np.log(T[idx])
    y = np.log(zm[idx] / math.sqrt(2.0 * E))

    def solve(xb):
        A = np.column_stack([np.ones_like(x), np.minimum(x - xb, 0.0), np.maximum(x - xb, 0.0)])
        coef, *_ = np.linalg.lstsq(A, y, rcond=None)
        r = y - A @ coef
        return float(np.dot(r, r)), coef

    candidates = np.arange(min_points - 1, x.size - min_points + 1)
    sse = np.array([solve(x[j])[0] for j in candidates])
    j = int(candidates[np.argmin(sse)])
    lo, hi = x[max(j - 1, min_points - 1)], x[min(j + 1, x.size - min_points)]
    best = minimize_scalar(lambda xb: solve(xb)[0], bounds=(lo, hi), method="bounded",
                           options={"xatol": 1e-12})
    xb = best.x if best.fun <= solve(x[j])[0] else x[j]
    err, (a, n1, n2) = solve(xb)
    c1, c2 = math.exp(a - n1 * xb), math.exp(a - n2 * xb)
    return BrokenPowerLawFit((float(n1), float(n2)), (c1, c2), math.exp(xb), int(x.size),
                             math.sqrt(err / x.size))


def crossover_time(first, second):
    """T at which two fitted laws c1 T^n1 and c2 T^n2 meet: ln T = ln(c2/c1) / (n1 - n2)."""
    if not (first.ok and second.ok):
        return fail("a fit failed: " + "; ".join(r for r in (first.reason, second.reason) if r))
    if first.exponent == second.exponent:
        return fail("equal exponents never cross")
    return Measure(math.exp(math.log(second.prefactor / first.prefactor)
                            / (first.exponent - second.exponent)))


def fit_scaling(x, y, exponent, *, confidence=0.95):
    """Prefactor c of y = c x^exponent (e.g. T' = c E^(-3/2), paper Fig. 5 inset): the geometric mean of
    y x^(-exponent) over the finite positive pairs, with their log standard deviation in details.

    details['ci'] is the ``confidence`` interval of c from Student's t on the logs, r = ln(y x^-exponent):
    exp(mean(r) -+ t_{n-1} s / sqrt(n)) with s the sample standard deviation (ddof = 1); (nan, nan) for a
    single pair. It treats the pairs as independent scatter about one law.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if not ok.any():
        return fail("no finite positive (x, y) pair", ci=(math.nan, math.nan), n_points=0)
    r = np.log(y[ok]) - exponent * np.log(x[ok])
    ci = (math.nan, math.nan)
    if r.size > 1:
        half = stdtrit(r.size - 1, 0.5 + 0.5 * confidence) * r.std(ddof=1) / math.sqrt(r.size)
        ci = (math.exp(r.mean() - half), math.exp(r.mean() + half))
    return Measure(math.exp(r.mean()), details=dict(n_points=int(ok.sum()), log_std=float(r.std()), ci=ci,
                                                    confidence=confidence))


__all__ = ["Outcome", "Measure", "fail", "samples", "trajectory_arrays", "first_crossing", "interpolate_zm",
           "local_exponent", "trajectory_exponent", "final_exponent", "PowerLawFit", "log_weights", "fit_power_law",
           "BrokenPowerLawFit", "fit_broken_power_law", "crossover_time", "fit_scaling"]
