"""The cross-over time T' with its sensitivity to the departure threshold (paper §2.3 and Fig. 5 inset).

T' is the first T at which Zm leaves the rigid-sheet rise with the same Tanner law (``t_prime``);
the paper does not state by how much. ``t_prime_thresholds`` gives T' of one run at several thresholds
(with zm / l_ec there: l_ec / l = E^(-1/4), so zm / l_ec = Zm E^(1/4); the paper's "zm ~ 0.5 l_ec"), and
``t_prime_prefactor`` fits c in T' = c E^(-3/2) over many runs at each threshold, with a confidence
interval (``primitives.fit_scaling``: geometric mean of T' E^(3/2), Student's t interval on the logs);
``t_prime_exponent`` fits the exponent itself (ln T' against ln E, free slope) against the paper's -3/2.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from scipy.special import stdtrit

from elastocap import paper
from elastocap.rigid import rigid_rise
from elastocap.analysis.options import DEFAULT_ANALYSIS
from elastocap.analysis.primitives import Measure, fail, first_crossing, fit_scaling, trajectory_arrays

DEPARTURES = (0.01, 0.05, 0.10)

THRESHOLD_COLUMNS = ["case", "E", "B", "departure", "T_prime", "direction", "zm", "zm_over_lec", "T_prime_E32",
                     "reason"]
EXPONENT_COLUMNS = ["departure", "E_window_max", "exponent", "ci_low", "ci_high", "confidence", "prefactor", "n_runs", "E_min",
                    "E_max", "B_min", "B_max", "rms_residual", "paper_exponent", "paper_in_ci", "reason"]
PREFACTOR_COLUMNS = ["departure", "prefactor", "ci_low", "ci_high", "confidence", "n_runs", "log_std",
                     "zm_over_lec", "zm_over_lec_ci_low", "zm_over_lec_ci_high", "reason"]


def t_prime(trajectory, params, *, departure=DEFAULT_ANALYSIS.t_prime_departure, rigid_zm=None,
            t_min=DEFAULT_ANALYSIS.t_prime_t_min):
    """T': the first T at which Zm departs from the rigid-sheet rise by a relative amount ``departure``.

    The comparison is |Zm(T) - Zm_r(T)| / Zm_r(T) >= departure with Zm_r the rigid-sheet rise with the
    same Tanner contact-angle law (``rigid.rigid_rise`` with the case's E, B, k), started from the
    trajectory's first state (T_0, Zm_0); ``rigid_zm`` may supply Zm_r at the trajectory's rows instead.
    A failure of the rigid-sheet prediction is a failed measure with its reason. Samples with T <= ``t_min``
    are ignored. Linear interpolation of the relative deviation in T.
    ``details['direction']`` says whether the meniscus departs above or below the rigid rise.
    """
    idx, T, zm, _ = trajectory_arrays(trajectory)
    if T.size < 2:
        return fail("fewer than two samples")
    if rigid_zm is None:
        E, B, k = float(params["E"]), float(params["B"]), float(params.get("k", 0.0))
        if B > 0 and zm[0] >= 1.0 / B:
            return fail(f"initial zm {zm[0]:.6g} is at or above the rigid equilibrium 1/B")
        try:
            zr = rigid_rise(E, B, k, T - T[0], zm0=max(float(zm[0]), 0.0))
        except (ValueError, RuntimeError) as exc:
            return fail(f"rigid-sheet prediction failed: {exc}")
    else:
        zr = np.asarray(rigid_zm, dtype=float)[idx]
    use = (T > t_min) & (zr > 0) & np.isfinite(zr)
    if use.sum() < 1:
        return fail("no sample with T > t_min and a positive rigid prediction")
    Tu, rel = T[use], (zm[use] - zr[use]) / zr[use]
    value = first_crossing(Tu, np.abs(rel), departure)
    if value is None:
        return fail(f"never departs from the rigid rise by {100 * departure:g} % "
                     f"(max {100 * np.abs(rel).max():.3g} % up to T = {Tu[-1]:.6g})")
    i = int(np.flatnonzero(np.abs(rel) >= departure)[0])
    direction = "above" if rel[i] > 0 else "below"
    zm_at = float(np.interp(value, T, zm))
    note = "departed at the first compared sample" if value == Tu[0] else ""
    return Measure(value, note=note, details=dict(direction=direction, zm=zm_at))


def t_prime_thresholds(trajectory, params, departures=DEPARTURES, *, t_min=DEFAULT_ANALYSIS.t_prime_t_min):
    """T' of one run at each relative departure in ``departures`` (paper Fig. 5 inset), as a table with
    ``THRESHOLD_COLUMNS``: T_prime (NaN with the reason when the run never departs by that much), whether
    the run departs above or below the rigid rise, Zm and zm / l_ec = Zm E^(1/4) at T', and T' E^(3/2)
    (the paper's prefactor 0.25 for one run).

    The rigid rise (``rigid.rigid_rise`` with the run's E, B, k, from its first state as in
    ``t_prime``) is computed once and passed to ``t_prime`` for every threshold.
    """
    E, B, k = float(params["E"]), float(params["B"]), float(params.get("k", 0.0))
    idx, T, zm, _ = trajectory_arrays(trajectory)
    rigid_zm, failure = None, ""
    if T.size >= 2 and not (B > 0 and zm[0] >= 1.0 / B):
        rigid_zm = np.full(len(trajectory), math.nan)
        try:
            rigid_zm[idx] = rigid_rise(E, B, k, T - T[0], zm0=max(float(zm[0]), 0.0))
        except (ValueError, RuntimeError) as exc:
            failure = f"rigid-sheet prediction failed: {exc}"
    rows = []
    for departure in departures:
        m = (Measure(math.nan, failure) if failure else
             t_prime(trajectory, params, departure=departure, rigid_zm=rigid_zm, t_min=t_min))
        z = m.details.get("zm", math.nan)
        rows.append(dict(case=params.get("case", ""), E=E, B=B, departure=float(departure), T_prime=m.value,
                         direction=m.details.get("direction", ""), zm=z, zm_over_lec=z * E**0.25,
                         T_prime_E32=m.value * E**1.5, reason=m.reason))
    return pd.DataFrame(rows, columns=THRESHOLD_COLUMNS)


def representative_cases(runs, preferred_delta=None):
    """One case per (E, B, k) of ``runs`` (columns case, E, B, k, delta; delta NaN for sharp runs): the film run
    at ``preferred_delta`` where there is one, else the first listed. Runs that differ only in the film
    thickness (or sharp against film) share their rise before contact, so the T' fit counts them once."""
    keep = []
    for _, group in runs.groupby(["E", "B", "k"], sort=False):
        at = group[np.isclose(group["delta"].astype(float), preferred_delta)] if preferred_delta else group.iloc[:0]
        keep.append((at if len(at) else group).iloc[0]["case"])
    return keep


def t_prime_prefactor(thresholds, *, confidence=0.95):
    """c in T' = c E^(-3/2) (paper Fig. 5 inset, paper value 0.25) at each departure threshold, over the
    runs of ``thresholds`` (concatenated ``t_prime_thresholds`` tables; rows with NaN T' are left out and
    counted in the reason).

    Method: c is the geometric mean of T' E^(3/2); its ``confidence`` interval is Student's t on
    ln(T' E^(3/2)) with n - 1 degrees of freedom (``primitives.fit_scaling``). The same is given for
    zm / l_ec at T' (paper: about 0.5). Returns a table with ``PREFACTOR_COLUMNS``, one row a threshold.
    """
    rows = []
    for departure, group in thresholds.groupby("departure", sort=True):
        c = fit_scaling(group["E"], group["T_prime"], -1.5, confidence=confidence)
        z = fit_scaling(group["E"], group["zm_over_lec"], 0.0, confidence=confidence)
        missing = int((~np.isfinite(group["T_prime"].to_numpy(float))).sum())
        reason = c.reason
        if c.ok and c.details["n_points"] < 2:
            reason = "one run: no interval"
        if missing:
            reason = "; ".join(r for r in (reason, f"{missing} runs without T' left out") if r)
        rows.append(dict(departure=float(departure), prefactor=c.value, ci_low=c.details["ci"][0],
                         ci_high=c.details["ci"][1], confidence=confidence, n_runs=c.details["n_points"],
                         log_std=c.details.get("log_std", math.nan), zm_over_lec=z.value,
                         zm_over_lec_ci_low=z.details["ci"][0], zm_over_lec_ci_high=z.details["ci"][1],
                         reason=reason))
    return pd.DataFrame(rows, columns=PREFACTOR_COLUMNS)


def t_prime_exponent(thresholds, *, confidence=0.95, paper_exponent=paper.T_PRIME_EXPONENT, E_max=math.inf):
    """The exponent n of T' = c E^n (paper Fig. 5 inset: n = -3/2) fitted freely at each departure threshold.

    Method: ordinary least squares of ln T' against ln E over the runs of ``thresholds`` (concatenated
    ``t_prime_thresholds`` tables; rows with NaN T' are left out and counted in the reason); the
    ``confidence`` interval of the slope is Student's t with n - 2 degrees of freedom times its standard
    error s / sqrt(sum (x - mean x)^2), s^2 the residual variance with n - 2 degrees of freedom. It treats the
    runs as independent scatter about one law (their B differ too, which the fit does not separate). Only runs
    with E <= ``E_max`` enter (``E_window_max``; e.g. the paper's range, E up to ``paper.REPORTED['fig5_max_E']``).
    Returns a table with ``EXPONENT_COLUMNS``, one row a threshold; ``paper_in_ci`` says whether
    ``paper_exponent`` lies in the interval.
    """
    rows = []
    for departure, group in thresholds.groupby("departure", sort=True):
        E = group["E"].to_numpy(float)
        Tp = group["T_prime"].to_numpy(float)
        B = group["B"].to_numpy(float)
        ok = np.isfinite(E) & np.isfinite(Tp) & (E > 0) & (Tp > 0) & (E <= E_max)
        row = dict(departure=float(departure), E_window_max=float(E_max), exponent=math.nan, ci_low=math.nan,
                   ci_high=math.nan,
                   confidence=confidence, prefactor=math.nan, n_runs=int(ok.sum()), E_min=math.nan,
                   E_max=math.nan, B_min=math.nan, B_max=math.nan, rms_residual=math.nan,
                   paper_exponent=paper_exponent, paper_in_ci=False, reason="")
        x, y = np.log(E[ok]), np.log(Tp[ok])
        reasons = []
        if x.size < 3 or np.ptp(x) == 0:
            reasons.append(f"{x.size} runs with distinct E: need 3 for a slope with an interval")
        else:
            xc = x - x.mean()
            slope = float(np.dot(xc, y - y.mean()) / np.dot(xc, xc))
            intercept = float(y.mean() - slope * x.mean())
            resid = y - intercept - slope * x
            s2 = float(np.dot(resid, resid) / (x.size - 2))
            half = float(stdtrit(x.size - 2, 0.5 + 0.5 * confidence) * math.sqrt(s2 / np.dot(xc, xc)))
            row.update(exponent=slope, ci_low=slope - half, ci_high=slope + half, prefactor=math.exp(intercept),
                       E_min=float(E[ok].min()), E_max=float(E[ok].max()), B_min=float(B[ok].min()),
                       B_max=float(B[ok].max()), rms_residual=math.sqrt(float(np.mean(resid ** 2))),
                       paper_in_ci=bool(slope - half <= paper_exponent <= slope + half))
        missing = int((~(np.isfinite(Tp) & (Tp > 0)) & (E <= E_max)).sum())
        if missing:
            reasons.append(f"{missing} runs without T' left out")
        row["reason"] = "; ".join(reasons)
        rows.append(row)
    return pd.DataFrame(rows, columns=EXPONENT_COLUMNS)


__all__ = ["DEPARTURES", "t_prime", "THRESHOLD_COLUMNS", "PREFACTOR_COLUMNS", "EXPONENT_COLUMNS", "t_prime_exponent", "t_prime_thresholds", "representative_cases",
           "t_prime_prefactor"]
