"""Power laws of the meniscus rise from the local exponent n(T) = d ln Zm / d ln T (paper Figs. 5-6, §5).

The paper reads its power laws off Fig. 6 (E = 11.4, B = 2): Zm = 0.65 sqrt(2E) T^(1/2) early, the wedge
law Zm = 0.28 sqrt(2E) T^(1/3) after T', and Zm ~ T^(1/13) with prefactor 0.11 late. Fitting fixed windows
mixes stages; here a stage's exponent is where n(T) has a plateau.

n(T). From the solver's meniscus speed, n = T (dZm/dT) / Zm at each row (``primitives.local_exponent`` with
the dzm_dT column), never from differences of rows. Rows without a finite speed are left out; rows with
source = "analytic" (the early rigid-sheet law a run starts from) are samples like any other.

Plateau criterion. A plateau is a run of consecutive samples on which n stays within +-``tol`` of one level
(max n - min n <= 2 tol) and which spans at least ``min_decades`` decades of T (between its first and last
sample). Equivalently |dn / d ln T| <= 2 tol / (min_decades ln 10) on average over it, so a slow drift of n
can also pass. Plateaus are found by a greedy partition: the longest such run among all samples (ties:
the earliest), then recursively the longest in the samples before it and in those after it, until none is
long enough. The plateau's exponent is the median of n weighted by trapezoid weights in ln T (robust to the
ends of the run, which may reach into a transition), its T range is [T_from, T_to] (first and last
sample), and its prefactor c is that of Zm = c sqrt(2E) T^n with n fixed at the exponent, fitted over
[T_from, T_to] (``primitives.fit_power_law``: weighted least squares of ln(Zm / sqrt(2E)) in ln T).

Stages. The paper's stages are early (1/2, 0.65), wedge (1/3, 0.28) and late (1/13, 0.11) (``PAPER_STAGES``).
Two more reference exponents occur in the runs and are not paper stages (``OTHER_STAGES``): capped (1; the
start at the capped Tanner speed, theta_d near pi/2, Zm ~ T) and rest (0; a plateau of Zm or the approach
to equilibrium). Rule: each plateau belongs to the stage of the nearest reference exponent (ties: the
earlier stage in ``PAPER_STAGES + OTHER_STAGES``). A stage with several plateaus keeps the longest in ln T
(ties: the earliest); the others are reported with status "secondary". A paper stage whose plateau starts
before that of a preceding paper stage is reported with status "out_of_order". A paper stage without a
plateau is reported with status "no_plateau" and the range n(T) sweeps over its band, the samples whose
n is nearer its exponent than any other reference exponent (T_from, T_to: the first and last of them).

Fixed windows (override). ``windows = {stage: (T0, T1)}`` sets a paper stage by a T window instead: its
plateau is the longest one found (same criterion) among the samples with T0 <= T <= T1; if there is none,
the stage is "no_plateau" with the range n sweeps over the window, the window as T_from, T_to, and the
exponent of a free fit over the window in the reason. Plateaus found outside the windows that are nearest
to a windowed stage are reported as "secondary".

Fixed-window fits (``window_fits``, the fit_* and alpha columns of the measures table, configuration key
``analysis.fits``): a free fit of Zm = c sqrt(2E) T^n over each named window, and the early prefactor alpha with
n fixed at 1/2 over the window named early. The paper comparison uses the plateau exponents, not these.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np
import pandas as pd

from elastocap import paper
from elastocap.analysis.primitives import fit_power_law, local_exponent, log_weights, trajectory_arrays


@dataclass(frozen=True)
class Stage:
    """A stage of the rise: its name, the paper's exponent and prefactor (NaN for a non-paper stage)."""

    name: str
    exponent: float
    prefactor: float = math.nan


PAPER_STAGES = tuple(Stage(name, exponent, prefactor) for name, (exponent, prefactor) in paper.STAGES.items())
"""The paper's Fig. 6 power laws Zm = prefactor sqrt(2E) T^exponent (``paper.STAGES``)."""

OTHER_STAGES = (Stage("capped", 1.0), Stage("rest", 0.0))
"""Reference exponents that are not paper stages: the capped-speed start (Zm ~ T) and rest (Zm constant)."""

POWER_LAW_COLUMNS = ["case", "stage", "exponent", "prefactor", "T_from", "T_to", "paper_exponent",
                     "paper_prefactor", "status", "reason"]

TOL = 0.025
MIN_DECADES = 0.5


@dataclass(frozen=True)
class Plateau:
    """A plateau of n(T) (module docstring): T range, exponent (weighted median of n), the range of n on
    it, its number of samples, and the prefactor c of Zm = c sqrt(2E) T^exponent with the rms residual of
    ln Zm of that fixed-exponent fit."""

    T_from: float
    T_to: float
    exponent: float
    n_min: float
    n_max: float
    n_samples: int
    prefactor: float
    rms: float

    @property
    def decades(self) -> float:
        return math.log10(self.T_to / self.T_from)


def exponent_samples(trajectory):
    """(T, n) with n = T dZm/dT / Zm, the local exponent of the paper's Fig. 6 power laws, from the speed
    column dzm_dT at the rows where it is finite and T, Zm > 0 (sorted by T, repeated times dropped; rows
    with source = "analytic" included). Empty arrays when there is no dzm_dT column."""
    if "dzm_dT" not in trajectory.columns:
        return np.zeros(0), np.zeros(0)
    speed = trajectory["dzm_dT"].to_numpy(dtype=float)
    rows = trajectory[np.isfinite(speed)]
    return local_exponent(rows["T"].to_numpy(float), rows["zm"].to_numpy(float),
                          dzm_dT=rows["dzm_dT"].to_numpy(float))


def _longest_flat_run(x, n, lo, hi, tol):
    """The longest run i..j (lo <= i <= j < hi) with max n - min n <= 2 tol, by span x[j] - x[i]
    (two pointers with monotone deques of the running max and min; ties: the earliest)."""
    best, i = (lo, lo), lo
    qmax, qmin = deque(), deque()
    for j in range(lo, hi):
        while qmax and n[qmax[-1]] <= n[j]:
            qmax.pop()
        qmax.append(j)
        while qmin and n[qmin[-1]] >= n[j]:
            qmin.pop()
        qmin.append(j)
        while n[qmax[0]] - n[qmin[0]] > 2.0 * tol:
            i += 1
            if qmax[0] < i:
                qmax.popleft()
            if qmin[0] < i:
                qmin.popleft()
        if x[j] - x[i] > x[best[1]] - x[best[0]]:
            best = (i, j)
    return best


def flat_runs(T, n, *, tol=TOL, min_decades=MIN_DECADES):
    """Index pairs (i, j) of the plateaus of n(T) (samples sorted by T), the stretches of the paper's Fig. 6
    on which Zm follows one power law: the greedy partition of the module docstring, in T order."""
    T = np.asarray(T, dtype=float)
    n = np.asarray(n, dtype=float)
    x = np.log(T)
    min_span = min_decades * math.log(10.0)
    out, todo = [], [(0, T.size)]
    while todo:
        lo, hi = todo.pop()
        if hi - lo < 2:
            continue
        i, j = _longest_flat_run(x, n, lo, hi, tol)
        if x[j] - x[i] >= min_span:
            out.append((i, j))
            todo += [(lo, i), (j + 1, hi)]
    return sorted(out)


def _weighted_median(values, weights):
    order = np.argsort(values, kind="stable")
    cum = np.cumsum(weights[order])
    return float(values[order][np.searchsorted(cum, 0.5 * cum[-1])])


def find_plateaus(trajectory, E, *, tol=TOL, min_decades=MIN_DECADES, window=None):
    """The plateaus of n(T) of a trajectory (module docstring), each as a ``Plateau``, in T order;
    with ``window`` = (T0, T1) only the samples with T0 <= T <= T1 are searched (paper Fig. 6 stages)."""
    T, n = exponent_samples(trajectory)
    if window is not None:
        keep = (T >= window[0]) & (T <= window[1])
        T, n = T[keep], n[keep]
    out = []
    for i, j in flat_runs(T, n, tol=tol, min_decades=min_decades):
        Ts, ns = T[i:j + 1], n[i:j + 1]
        exponent = _weighted_median(ns, log_weights(np.log(Ts)))
        fit = fit_power_law(trajectory["T"].to_numpy(float), trajectory["zm"].to_numpy(float),
                            (Ts[0], Ts[-1]), E, exponent=exponent)
        out.append(Plateau(float(Ts[0]), float(Ts[-1]), exponent, float(ns.min()), float(ns.max()),
                           int(j - i + 1), fit.prefactor, fit.rms_residual))
    return out


def _nearest(exponent, stages):
    return min(stages, key=lambda s: abs(exponent - s.exponent))  # min keeps the first of equal distances


def _band(stage, stages):
    """The n nearer ``stage``'s exponent than any other reference exponent: (lower, upper)."""
    others = sorted(s.exponent for s in stages if s.name != stage.name)
    below = [e for e in others if e < stage.exponent]
    above = [e for e in others if e > stage.exponent]
    return (0.5 * (stage.exponent + below[-1]) if below else -math.inf,
            0.5 * (stage.exponent + above[0]) if above else math.inf)


def _fmt(v):
    return f"{v:.4g}"


def _sweep(T, n):
    return (f"n(T) sweeps from {_fmt(n[0])} at T = {_fmt(T[0])} to {_fmt(n[-1])} at T = {_fmt(T[-1])} "
            f"(range {_fmt(n.min())} to {_fmt(n.max())})")


def _row(case, stage, status, reason, plateau=None, T_from=math.nan, T_to=math.nan):
    row = dict(case=case, stage=stage.name, exponent=math.nan, prefactor=math.nan, T_from=T_from, T_to=T_to,
               paper_exponent=stage.exponent if math.isfinite(stage.prefactor) else math.nan,
               paper_prefactor=stage.prefactor, status=status, reason=reason)
    if plateau is not None:
        row.update(exponent=plateau.exponent, prefactor=plateau.prefactor, T_from=plateau.T_from,
                   T_to=plateau.T_to)
    return row


def _no_plateau_in_window(case, stage, trajectory, E, T, n, window, criterion):
    """The row of a windowed stage without a plateau: the range n(T) sweeps over the window and the exponent of
    a free fit over it."""
    T0, T1 = window
    sel = (T >= T0) & (T <= T1)
    if sel.sum() < 1:
        return _row(case, stage, "no_plateau", f"no sample in the fixed window [{_fmt(T0)}, {_fmt(T1)}]",
                    T_from=T0, T_to=T1)
    fit = fit_power_law(trajectory["T"].to_numpy(float), trajectory["zm"].to_numpy(float), (T0, T1), E)
    free = f"; a free fit over the window gives exponent {_fmt(fit.exponent)}" if fit.ok else ""
    return _row(case, stage, "no_plateau", f"no plateau ({criterion}) in the fixed window: "
                + _sweep(T[sel], n[sel]) + free, T_from=T0, T_to=T1)


def _no_plateau_in_band(case, stage, refs, T, n, criterion):
    """The row of a stage without a plateau: the range n(T) sweeps over on its first pass through the stage's
    band (``_band``), and how often it comes back."""
    lo, hi = _band(stage, refs)
    band = f"[{_fmt(lo)}, {_fmt(hi)}] (n nearer {_fmt(stage.exponent)} than any other reference exponent)"
    inband = np.flatnonzero((n >= lo) & (n <= hi))
    if inband.size == 0:
        return _row(case, stage, "no_plateau", f"no plateau ({criterion}); n(T) never within {band}; "
                    f"over the run " + _sweep(T, n))
    passes = np.split(inband, np.flatnonzero(np.diff(inband) > 1) + 1)
    i, j = passes[0][0], passes[0][-1]
    again = "" if len(passes) == 1 else (
        f"; n(T) is back within the band {len(passes) - 1} more time(s), the last over "
        f"[{_fmt(T[passes[-1][0]])}, {_fmt(T[passes[-1][-1]])}]")
    return _row(case, stage, "no_plateau", f"no plateau ({criterion}); on its first pass within {band} "
                + _sweep(T[i:j + 1], n[i:j + 1]) + again, T_from=float(T[i]), T_to=float(T[j]))


def power_law_table(trajectory, E, *, case="", tol=TOL, min_decades=MIN_DECADES, windows=None,
                    stages=PAPER_STAGES, other_stages=OTHER_STAGES):
    """The power laws of one run (paper Fig. 6; module docstring for the criterion and the stage rule) as a
    table with ``POWER_LAW_COLUMNS``: one row per paper stage (status "plateau", "no_plateau" or
    "out_of_order"), then one per further plateau (status "secondary", or "plateau" for a non-paper stage
    such as "capped" or "rest", whose paper values are NaN). ``windows`` = {stage name: (T0, T1)} sets
    stages by fixed T windows instead (the override). Deterministic: no fit depends on a random start.
    """
    windows = dict(windows or {})
    unknown = sorted(set(windows) - {s.name for s in stages})
    if unknown:
        raise ValueError(f"windows for unknown stages {unknown}; stages: {[s.name for s in stages]}")
    criterion = f"+-{tol:g} about one level over >= {min_decades:g} decades of T"
    T, n = exponent_samples(trajectory)
    if T.size < 2:
        return pd.DataFrame([_row(case, s, "no_speed", "fewer than two rows with a finite meniscus speed "
                                  "dzm_dT: n(T) is taken from the speed only") for s in stages],
                            columns=POWER_LAW_COLUMNS)
    refs = tuple(stages) + tuple(other_stages)
    found = find_plateaus(trajectory, E, tol=tol, min_decades=min_decades)
    by_stage = {}
    for p in found:
        by_stage.setdefault(_nearest(p.exponent, refs).name, []).append(p)
    rows, extra, last_start, last_name = [], [], -math.inf, ""
    for stage in stages:
        if stage.name in windows:
            T0, T1 = (float(v) for v in windows[stage.name])
            inside = find_plateaus(trajectory, E, tol=tol, min_decades=min_decades, window=(T0, T1))
            extra += [(stage, p, f"stage {stage.name} is set by its fixed window [{_fmt(T0)}, {_fmt(T1)}]")
                      for p in by_stage.get(stage.name, []) if p.T_to < T0 or p.T_from > T1]
            candidates, where = inside, f"in the fixed window [{_fmt(T0)}, {_fmt(T1)}]"
        else:
            candidates, where = by_stage.get(stage.name, []), "nearest paper exponent"
        if candidates:
            primary = max(candidates, key=lambda p: (p.decades, -p.T_from))
            extra += [(stage, p, f"shorter than the {stage.name} plateau over [{_fmt(primary.T_from)}, "
                                 f"{_fmt(primary.T_to)}]") for p in candidates if p is not primary]
            reason = (f"plateau ({criterion}), {where}: n in [{_fmt(primary.n_min)}, {_fmt(primary.n_max)}] "
                      f"over {primary.decades:.2f} decades, {primary.n_samples} samples")
            status = "plateau"
            if primary.T_from < last_start:
                status = "out_of_order"
                reason += f"; it starts before the {last_name} plateau"
            else:
                last_start, last_name = primary.T_from, stage.name
            rows.append(_row(case, stage, status, reason, primary))
            continue
        if stage.name in windows:
            rows.append(_no_plateau_in_window(case, stage, trajectory, E, T, n, (T0, T1), criterion))
        else:
            rows.append(_no_plateau_in_band(case, stage, refs, T, n, criterion))
    for name, plateaus in by_stage.items():
        if name not in {s.name for s in stages}:
            stage = next(s for s in refs if s.name == name)
            extra += [(stage, p, f"not a paper stage: nearest reference exponent {_fmt(stage.exponent)}")
                      for p in plateaus]
    for stage, p, why in sorted(extra, key=lambda e: e[1].T_from):
        status = "plateau" if not math.isfinite(stage.prefactor) else "secondary"
        rows.append(_row(case, stage, status, f"plateau ({criterion}): n in [{_fmt(p.n_min)}, {_fmt(p.n_max)}] "
                         f"over {p.decades:.2f} decades; {why}", p))
    return pd.DataFrame(rows, columns=POWER_LAW_COLUMNS)



WINDOW_FIT_FIELDS = ("T0", "T1", "exponent", "prefactor", "n_points", "rms", "reason")


def window_fit_columns(windows):
    """The columns of ``window_fits`` for the named windows: fit_<name>_<field> per window (sorted by name),
    then alpha and alpha_reason."""
    return [f"fit_{name}_{f}" for name in sorted(windows) for f in WINDOW_FIT_FIELDS] + ["alpha", "alpha_reason"]


def window_fits(trajectory, E, windows):
    """Free fits of Zm = c sqrt(2E) T^n over each window of ``windows`` = {name: (T0, T1)}
    (``primitives.fit_power_law``) and alpha, the prefactor with n = 1/2 over the window named early (NaN with
    the reason without one), as a dict with the columns ``window_fit_columns(windows)``."""
    _, T, zm, _ = trajectory_arrays(trajectory)
    out = {}
    for name, window in sorted(windows.items()):
        fit = fit_power_law(T, zm, window, E)
        out.update({f"fit_{name}_T0": float(window[0]), f"fit_{name}_T1": float(window[1]),
                    f"fit_{name}_exponent": fit.exponent, f"fit_{name}_prefactor": fit.prefactor,
                    f"fit_{name}_n_points": fit.n_points, f"fit_{name}_rms": fit.rms_residual,
                    f"fit_{name}_reason": fit.reason})
    if "early" in windows:
        alpha = fit_power_law(T, zm, windows["early"], E, exponent=0.5)
        out["alpha"], out["alpha_reason"] = alpha.prefactor, alpha.reason
    else:
        out["alpha"], out["alpha_reason"] = math.nan, "no window named early in analysis.fits"
    return out


__all__ = ["Stage", "PAPER_STAGES", "OTHER_STAGES", "POWER_LAW_COLUMNS", "Plateau", "exponent_samples",
           "flat_runs", "find_plateaus", "power_law_table",
           "WINDOW_FIT_FIELDS", "window_fit_columns", "window_fits"]
