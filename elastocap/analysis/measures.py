"""Measures of one dynamic trajectory: t*, T', local exponents, power-law fits, tau_wait (paper §§2.3, 4, 5).

Every function works on the trajectory table (columns T, zm, regime, dzm_dT, ... with T = t/tau_ve and
zm = Zm = zm/l) and never calls a solver other than the rigid-sheet rise of ``rigid.py``. A measure that
cannot be computed is returned as ``Measure(nan, reason)``; ``reason`` is empty exactly when the value is
a normal result. Keyword arguments with defaults are the ``analysis:`` configuration keys (see
``ANALYSIS_DEFAULTS`` for their names in the configuration).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.optimize import brentq, minimize_scalar
from scipy.special import stdtrit

from elastocap.rigid import rigid_rise

CONTACT_REGIMES = ("II", "III")

ANALYSIS_DEFAULTS = {
    "t_star_fraction": 0.99,
    "t_prime_departure": 0.05,
    "plateau_exponent": 0.05,
    "fits": {"early": [1.0e-5, 1.0e-3], "wedge": [1.0e-2, 1.0e-1], "late": [0.3, 3.0]},
    "power_law_windows": {},
    "settled_exponent": 1e-3,
    "exponent_smoothing": 0.0,
    "final_value": "last_row",
    "contact_gap": None,
    "t_prime_t_min": 0.0,
}


class _Outcome:
    """``reason`` is empty when the value could be computed."""

    @property
    def ok(self) -> bool:
        return self.reason == ""


@dataclass(frozen=True)
class Measure(_Outcome):
    """A scalar measure: ``value`` (NaN when it cannot be computed), the ``reason`` why (empty when it
    could), a ``note`` qualifying a valid value, and measure-specific ``details``."""

    value: float
    reason: str = ""
    note: str = ""
    details: dict = field(default_factory=dict)


def _fail(reason, **details):
    return Measure(math.nan, reason, details=details)


def _samples(T, zm):
    """Finite samples sorted by T with repeated times removed (the first row at a time is kept)."""
    T = np.asarray(T, dtype=float)
    zm = np.asarray(zm, dtype=float)
    keep = np.isfinite(T) & np.isfinite(zm)
    idx = np.flatnonzero(keep)
    idx = idx[np.argsort(T[idx], kind="stable")]
    Ts = T[idx]
    first = np.concatenate(([True], np.diff(Ts) > 0)) if Ts.size else np.zeros(0, bool)
    return idx[first]


def _trajectory_arrays(trajectory):
    idx = _samples(trajectory["T"].to_numpy(), trajectory["zm"].to_numpy())
    T = trajectory["T"].to_numpy(dtype=float)[idx]
    zm = trajectory["zm"].to_numpy(dtype=float)[idx]
    speed = (trajectory["dzm_dT"].to_numpy(dtype=float)[idx] if "dzm_dT" in trajectory.columns else None)
    return idx, T, zm, speed


def _first_crossing(x, y, level, dydx=None):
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
    """Zm of a trajectory at times ``T`` inside its sampled range: the monotone piecewise-cubic (PCHIP)
    interpolant of its samples (``_samples``: sorted, repeated times once); NaN outside the range."""
    from scipy.interpolate import PchipInterpolator

    _, Ts, zm, _ = _trajectory_arrays(trajectory)
    T = np.asarray(T, dtype=float)
    out = np.full(T.shape, math.nan)
    if Ts.size < 2:
        return out
    inside = (T >= Ts[0]) & (T <= Ts[-1])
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
    idx = _samples(T, zm)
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


def t_star(trajectory, *, fraction=0.99, zm_final=None, settled_exponent=1e-3, smoothing=0.0):
    """t* / tau_ve: the first T at which zm reaches ``fraction`` of its final value (paper §2.3).

    The final value is ``zm_final`` when given (e.g. the static equilibrium the run settles on);
    otherwise the run's own last row, which is accepted only if the run has settled, i.e. its final
    local exponent |d ln Zm/d ln T| is at most ``settled_exponent``. Between samples: the cubic Hermite
    interpolant on the solver's speed dzm_dT where the trajectory has it (``_first_crossing``), else linear.
    """
    _, T, zm, speed = _trajectory_arrays(trajectory)
    if T.size == 0:
        return _fail("empty trajectory")
    source = "supplied"
    if zm_final is None:
        n_end = final_exponent(trajectory, smoothing=smoothing)
        if not (abs(n_end) <= settled_exponent):
            return _fail(f"run not settled: final local exponent {n_end:.3g} > {settled_exponent:g}",
                         zm_final=float(zm[-1]), zm_final_source="last_row")
        zm_final, source = float(zm[-1]), "last_row"
    if not zm_final > 0:
        return _fail(f"final zm = {zm_final!r} is not positive")
    value = _first_crossing(T, zm, fraction * zm_final, speed)
    details = dict(zm_final=float(zm_final), zm_final_source=source)
    if value is None:
        return _fail(f"never reaches {100 * fraction:g} % of zm_final = {zm_final:.6g} "
                     f"(max {zm.max():.6g})", **details)
    note = "reached at the first sample" if value == T[0] else ""
    return Measure(value, note=note, details=details)


def t_prime(trajectory, params, *, departure=0.05, rigid_zm=None, t_min=0.0):
    """T': the first T at which Zm departs from the rigid-sheet rise by a relative amount ``departure``.

    The comparison is |Zm(T) - Zm_r(T)| / Zm_r(T) >= departure with Zm_r the rigid-sheet rise with the
    same Tanner contact-angle law (``rigid.rigid_rise`` with the case's E, B, k), started from the
    trajectory's first state (T_0, Zm_0); ``rigid_zm`` may supply Zm_r at the trajectory's rows instead.
    Samples with T <= ``t_min`` are ignored. Linear interpolation of the relative deviation in T.
    ``details['direction']`` says whether the meniscus departs above or below the rigid rise.
    """
    idx, T, zm, _ = _trajectory_arrays(trajectory)
    if T.size < 2:
        return _fail("fewer than two samples")
    if rigid_zm is None:
        E, B, k = float(params["E"]), float(params["B"]), float(params.get("k", 0.0))
        if B > 0 and zm[0] >= 1.0 / B:
            return _fail(f"initial zm {zm[0]:.6g} is at or above the rigid equilibrium 1/B")
        zr = rigid_rise(E, B, k, T - T[0], zm0=max(float(zm[0]), 0.0))
    else:
        zr = np.asarray(rigid_zm, dtype=float)[idx]
    use = (T > t_min) & (zr > 0) & np.isfinite(zr)
    if use.sum() < 1:
        return _fail("no sample with T > t_min and a positive rigid prediction")
    Tu, rel = T[use], (zm[use] - zr[use]) / zr[use]
    value = _first_crossing(Tu, np.abs(rel), departure)
    if value is None:
        return _fail(f"never departs from the rigid rise by {100 * departure:g} % "
                     f"(max {100 * np.abs(rel).max():.3g} % up to T = {Tu[-1]:.6g})")
    i = int(np.flatnonzero(np.abs(rel) >= departure)[0])
    direction = "above" if rel[i] > 0 else "below"
    zm_at = float(np.interp(value, T, zm))
    note = "departed at the first compared sample" if value == Tu[0] else ""
    return Measure(value, note=note, details=dict(direction=direction, zm=zm_at))


@dataclass(frozen=True)
class PowerLawFit(_Outcome):
    """Zm = prefactor sqrt(2E) T^exponent fitted over ``window`` (paper Figs. 5-6)."""

    exponent: float
    prefactor: float
    window: tuple
    n_points: int
    rms_residual: float
    reason: str = ""

    def __call__(self, T):
        return self.prefactor * np.asarray(T, dtype=float) ** self.exponent


def _log_weights(x):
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
    idx = _samples(T, zm)
    idx = idx[(T[idx] >= T0) & (T[idx] <= T1) & (T[idx] > 0) & (zm[idx] > 0)]
    need = 1 if exponent is not None else 3
    if not (0 < T0 < T1):
        return PowerLawFit(math.nan, math.nan, (T0, T1), 0, math.nan, f"invalid window {window!r}")
    if idx.size < need:
        return PowerLawFit(math.nan, math.nan, (T0, T1), int(idx.size), math.nan,
                           f"{idx.size} samples in window [{T0:g}, {T1:g}], need {need}")
    x = np.log(T[idx])
    y = np.log(zm[idx] / math.sqrt(2.0 * E))
    w = _log_weights(x) if x.size > 1 else np.ones(1)
    if exponent is None:
        A = np.column_stack([np.ones_like(x), x]) * np.sqrt(w)[:, None]
        (lnc, n), *_ = np.linalg.lstsq(A, y * np.sqrt(w), rcond=None)
    else:
        n = float(exponent)
        lnc = np.sum(w * (y - n * x)) / np.sum(w)
    rms = math.sqrt(np.sum(w * (y - lnc - n * x) ** 2) / np.sum(w))
    return PowerLawFit(float(n), math.exp(lnc), (T0, T1), int(idx.size), rms)


@dataclass(frozen=True)
class BrokenPowerLawFit(_Outcome):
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
    idx = _samples(T, zm)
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
        return _fail("a fit failed: " + "; ".join(r for r in (first.reason, second.reason) if r))
    if first.exponent == second.exponent:
        return _fail("equal exponents never cross")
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
        return _fail("no finite positive (x, y) pair", ci=(math.nan, math.nan), n_points=0)
    r = np.log(y[ok]) - exponent * np.log(x[ok])
    ci = (math.nan, math.nan)
    if r.size > 1:
        half = stdtrit(r.size - 1, 0.5 + 0.5 * confidence) * r.std(ddof=1) / math.sqrt(r.size)
        ci = (math.exp(r.mean() - half), math.exp(r.mean() + half))
    return Measure(math.exp(r.mean()), details=dict(n_points=int(ok.sum()), log_std=float(r.std()), ci=ci,
                                                    confidence=confidence))


def t_contact(trajectory, *, contact_gap=None):
    """The first T at which the sheets touch: the first row whose regime is II or III, or, with
    ``contact_gap`` given (film model), whose h_tip <= contact_gap."""
    idx, T, _, _ = _trajectory_arrays(trajectory)
    touching = np.zeros(idx.size, dtype=bool)
    have = False
    if "regime" in trajectory.columns:
        touching |= np.isin(trajectory["regime"].astype(str).to_numpy()[idx], CONTACT_REGIMES)
        have = True
    if contact_gap is not None and "h_tip" in trajectory.columns:
        touching |= trajectory["h_tip"].to_numpy(dtype=float)[idx] <= contact_gap
        have = True
    if not have:
        return _fail("no regime column (and no contact_gap with an h_tip column)")
    if not touching.any():
        return _fail("the sheets never touch")
    return Measure(float(T[np.argmax(touching)]))


def closest_approach(trajectory):
    """The smallest tip gap min H(0) over the run and the first T at which it occurs (0 once the tips touch)."""
    if "h_tip" not in trajectory.columns or not len(trajectory):
        return _fail("no h_tip column")
    h = trajectory["h_tip"].to_numpy(dtype=float)
    i = int(np.nanargmin(h))
    return Measure(float(h[i]), details={"T": float(trajectory["T"].iloc[i])})


def _below_intervals(T, n, level):
    """Maximal intervals of T > 0 on which n < level; their ends are interpolated linearly in ln T between
    samples. Returns (start, end, closed) with closed False for an interval that reaches the last sample."""
    x = np.log(T)
    below = n < level
    out = []
    i = 0
    while i < T.size:
        if not below[i]:
            i += 1
            continue
        j = i
        while j + 1 < T.size and below[j + 1]:
            j += 1
        start = x[i] if i == 0 else x[i - 1] + (level - n[i - 1]) * (x[i] - x[i - 1]) / (n[i] - n[i - 1])
        closed = j + 1 < T.size
        end = x[j] + (level - n[j]) * (x[j + 1] - x[j]) / (n[j + 1] - n[j]) if closed else x[j]
        out.append((math.exp(start), math.exp(end), closed))
        i = j + 1
    return out


def tau_wait(trajectory, *, plateau_exponent=0.05, settled_exponent=1e-3, contact_gap=None,
             smoothing=0.0, use_speed=True, run_status=""):
    """tau_wait / tau_ve: the time the meniscus spends on plateaux after the sheets first touch (paper §5).

    Definition: with n(T) = d ln Zm / d ln T, a plateau is a maximal interval after the first contact
    (``t_contact``; intervals are clipped to start there) on which n < ``plateau_exponent`` and which is
    ended by a re-acceleration (n rises back to ``plateau_exponent`` before the run ends). tau_wait is the
    total length of the plateaux. The last slow interval, which reaches the end of the run, is the final
    approach to equilibrium and is not counted -- provided the run has settled (final n at most
    ``settled_exponent``) and, when ``run_status`` is given, the solver says it reached an equilibrium;
    if not, the run may have stopped inside a plateau and tau_wait is NaN, with the lower bound (the closed
    plateaux and the open one) in details. Without contact tau_wait = 0 (noted).
    """
    contact = t_contact(trajectory, contact_gap=contact_gap)
    if not contact.ok:
        if contact.reason == "the sheets never touch":
            return Measure(0.0, note="the sheets never touch: no plateau", details=dict(n_plateaux=0))
        return _fail(contact.reason)
    T, n = trajectory_exponent(trajectory, smoothing=smoothing, use_speed=use_speed)
    after = T >= contact.value
    T, n = T[after], n[after]
    if T.size < 2:
        return _fail("fewer than two samples after the first contact")
    intervals = _below_intervals(T, n, plateau_exponent)
    plateaux = [(a, b) for a, b, closed in intervals if closed]
    total = float(sum(b - a for a, b in plateaux))
    details = dict(n_plateaux=len(plateaux), plateaux=plateaux, t_contact=contact.value)
    open_end = [b - a for a, b, closed in intervals if not closed]
    bound = total + (open_end[-1] if open_end else 0.0)
    if run_status not in ("", "equilibrium"):
        return Measure(math.nan, f"the run ended with status {run_status!r}, not at an equilibrium: it may "
                       f"have stopped inside a plateau; lower bound {bound:.6g}",
                       details=dict(details, lower_bound=bound))
    if not abs(n[-1]) <= settled_exponent:
        return Measure(math.nan, f"run not settled (final local exponent {n[-1]:.3g} > "
                       f"{settled_exponent:g}): it may have stopped inside a plateau; lower bound "
                       f"{bound:.6g}", details=dict(details, lower_bound=bound))
    return Measure(total, details=details)


def _check_config(config):
    config = dict(config or {})
    unknown = sorted(set(config) - set(ANALYSIS_DEFAULTS))
    if unknown:
        raise ValueError(f"unknown analysis keys {unknown}; known: {sorted(ANALYSIS_DEFAULTS)}")
    merged = dict(ANALYSIS_DEFAULTS)
    merged.update({k: v for k, v in config.items() if v is not None or k == "contact_gap"})
    if merged["final_value"] not in ("last_row", "equilibrium"):
        raise ValueError("final_value must be 'last_row' or 'equilibrium'")
    return merged


def _put(row, name, measure, scale=None, scale_name=None):
    row[name] = measure.value
    row[f"{name}_reason"] = measure.reason
    row[f"{name}_note"] = measure.note
    if scale is not None:
        row[f"{name}_{scale_name}"] = measure.value * scale


def summarise(trajectory, params, config=None):
    """All measures of one case as a flat dict (one row of the measures table).

    ``params`` holds E, B, k and, when dimensional, length (m), h0 (m), tau_r (s), tau_ve (s), fluid;
    optionally case, run_status (the solver's verdict on the run, copied through so that a run stopped by
    a failure is not read as settled) and zm_equilibrium (the static equilibrium Zm used when config
    final_value is 'equilibrium'; see ``matching_equilibrium``). ``config`` holds the ``analysis:`` keys (``ANALYSIS_DEFAULTS``). Times are in units of
    tau_ve; *_s columns are in seconds and *_over_tau_r in units of tau_r (tau_ve = B^2 E tau_r).
    """
    cfg = _check_config(config)
    E, B, k = float(params["E"]), float(params["B"]), float(params.get("k", 0.0))
    tau_ve = params.get("tau_ve")
    row = {"case": params.get("case", ""), "E": E, "B": B, "k": k, "B2E": B * B * E}
    for key in ("length", "h0", "fluid", "tau_r", "tau_ve"):
        row[key] = params.get(key, math.nan if key != "fluid" else "")
    for key in ("t_star_fraction", "t_prime_departure", "plateau_exponent", "settled_exponent",
                "exponent_smoothing", "final_value"):
        row[key] = cfg[key]

    _, T, zm, _ = _trajectory_arrays(trajectory)
    row["n_rows"] = int(len(trajectory))
    row["T_end"] = float(T[-1]) if T.size else math.nan
    row["zm_end"] = float(zm[-1]) if T.size else math.nan
    last = trajectory.iloc[-1] if len(trajectory) else {}
    row["final_regime"] = str(last["regime"]) if "regime" in trajectory.columns and len(trajectory) else ""
    row["final_status"] = str(last["status"]) if "status" in trajectory.columns and len(trajectory) else ""
    row["run_status"] = str(params.get("run_status", params.get("status", "")))
    speed_ok = False
    if "dzm_dT" in trajectory.columns:
        rows = _samples(trajectory["T"].to_numpy(float), trajectory["zm"].to_numpy(float))
        rows = rows[(trajectory["T"].to_numpy(float)[rows] > 0) & (trajectory["zm"].to_numpy(float)[rows] > 0)]
        speed_ok = bool(np.all(np.isfinite(trajectory["dzm_dT"].to_numpy(float)[rows])))
    row["exponent_source"] = "speed" if speed_ok else "finite_difference"
    row["final_exponent"] = final_exponent(trajectory, smoothing=cfg["exponent_smoothing"])

    zm_final = params.get("zm_equilibrium") if cfg["final_value"] == "equilibrium" else None
    if row["run_status"] not in ("", "equilibrium"):
        ts = _fail(f"the run ended with status {row['run_status']!r}, not at an equilibrium")
    elif cfg["final_value"] == "equilibrium" and zm_final is None:
        ts = _fail("final_value is 'equilibrium' but params has no zm_equilibrium")
    else:
        ts = t_star(trajectory, fraction=cfg["t_star_fraction"], zm_final=zm_final,
                    settled_exponent=cfg["settled_exponent"], smoothing=cfg["exponent_smoothing"])
    _put(row, "t_star", ts)
    row["zm_final"] = ts.details.get("zm_final", math.nan)
    row["zm_final_source"] = ts.details.get("zm_final_source", "")
    row["t_star_over_tau_r"] = ts.value * B * B * E

    try:
        tp = t_prime(trajectory, params, departure=cfg["t_prime_departure"], t_min=cfg["t_prime_t_min"])
    except (ValueError, RuntimeError) as exc:
        tp = _fail(f"rigid-sheet prediction failed: {exc}")
    _put(row, "t_prime", tp)
    row["t_prime_direction"] = tp.details.get("direction", "")
    row["zm_prime"] = tp.details.get("zm", math.nan)
    row["zm_prime_over_lec"] = row["zm_prime"] * E**0.25

    tc = t_contact(trajectory, contact_gap=cfg["contact_gap"])
    _put(row, "t_contact", tc)
    approach = closest_approach(trajectory)
    row["h_tip_min"], row["T_h_tip_min"] = approach.value, approach.details.get("T", math.nan)
    tw = tau_wait(trajectory, run_status=row["run_status"], plateau_exponent=cfg["plateau_exponent"],
                  settled_exponent=cfg["settled_exponent"], contact_gap=cfg["contact_gap"],
                  smoothing=cfg["exponent_smoothing"])
    _put(row, "tau_wait", tw)
    row["n_plateaux"] = tw.details.get("n_plateaux", 0)

    if tau_ve is not None and math.isfinite(float(tau_ve)):
        for name in ("t_star", "t_prime", "t_contact", "tau_wait"):
            row[f"{name}_s"] = row[name] * float(tau_ve)

    for name, window in sorted(cfg["fits"].items()):
        fit = fit_power_law(T, zm, window, E)
        row[f"fit_{name}_T0"], row[f"fit_{name}_T1"] = float(window[0]), float(window[1])
        row[f"fit_{name}_exponent"] = fit.exponent
        row[f"fit_{name}_prefactor"] = fit.prefactor
        row[f"fit_{name}_n_points"] = fit.n_points
        row[f"fit_{name}_rms"] = fit.rms_residual
        row[f"fit_{name}_reason"] = fit.reason
    if "early" in cfg["fits"]:
        alpha = fit_power_law(T, zm, cfg["fits"]["early"], E, exponent=0.5)
        row["alpha"], row["alpha_reason"] = alpha.prefactor, alpha.reason
    return row


def matching_equilibrium(equilibria, E, B, zm_end, *, stable_only=False, rtol=1e-9):
    """The static equilibrium (one row of the equilibria table) at (E, B) whose zm is nearest ``zm_end``,
    the last height of a run: its zm as a Measure, with regime and stable in details."""
    eq = equilibria[np.isclose(equilibria["E"], E, rtol=rtol) & np.isclose(equilibria["B"], B, rtol=rtol)]
    if stable_only:
        eq = eq[eq["stable"].astype(bool)]
    if eq.empty:
        return _fail(f"no{' stable' if stable_only else ''} equilibrium at E = {E:g}, B = {B:g}")
    best = eq.iloc[int(np.argmin(np.abs(eq["zm"].to_numpy(float) - zm_end)))]
    return Measure(float(best["zm"]), details=dict(regime=str(best["regime"]), stable=bool(best["stable"]),
                                                   n_candidates=len(eq)))


def rigid_curve(params, T, zm0=0.0):
    """The rigid-sheet rise of a case as a table (T, zm) for plotting (``rigid.rigid_rise``)."""
    T = np.asarray(T, dtype=float)
    return pd.DataFrame({"T": T, "zm": rigid_rise(float(params["E"]), float(params["B"]),
                                                  float(params.get("k", 0.0)), T, zm0=zm0)})


__all__ = ["ANALYSIS_DEFAULTS", "Measure", "PowerLawFit", "BrokenPowerLawFit", "local_exponent",
           "trajectory_exponent", "final_exponent", "t_star", "t_prime", "fit_power_law",
           "fit_broken_power_law", "crossover_time", "fit_scaling", "interpolate_zm", "t_contact", "closest_approach", "tau_wait", "summarise",
           "matching_equilibrium", "rigid_curve"]
