"""Single measures of one dynamic trajectory: t*, the first contact, the closest approach, tau_wait (paper
§§2.3, 5), and the static equilibrium a run settles on.

Every function works on the trajectory table (columns T, zm, regime, dzm_dT, ... with T = t/tau_ve and
zm = Zm = zm/l) and never calls a solver other than the rigid-sheet rise of ``rigid.py``. A measure that
cannot be computed is returned as ``Measure(nan, reason)`` (``primitives``); ``reason`` is empty exactly when the
value is a normal result. T' is in ``crossover``, the power laws in ``power_laws``, the row of the measures table
in ``measures_row``.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from elastocap.analysis.primitives import Measure, fail, final_exponent, first_crossing, trajectory_arrays, \
    trajectory_exponent
from elastocap.analysis.options import DEFAULT_ANALYSIS
from elastocap.model import CONTACT_REGIMES
from elastocap.rigid import rigid_rise



def t_star(trajectory, *, fraction=DEFAULT_ANALYSIS.t_star_fraction, zm_final=None,
           settled_exponent=DEFAULT_ANALYSIS.settled_exponent, smoothing=DEFAULT_ANALYSIS.exponent_smoothing):
    """t* / tau_ve: the first T at which zm reaches ``fraction`` of its final value (paper §2.3).

    The final value is ``zm_final`` when given (e.g. the static equilibrium the run settles on);
    otherwise the run's own last row, which is accepted only if the run has settled, i.e. its final
    local exponent |d ln Zm/d ln T| is at most ``settled_exponent``. Between samples: the cubic Hermite
    interpolant on the solver's speed dzm_dT where the trajectory has it (``first_crossing``), else linear.
    """
    _, T, zm, speed = trajectory_arrays(trajectory)
    if T.size == 0:
        return fail("empty trajectory")
    source = "supplied"
    if zm_final is None:
        n_end = final_exponent(trajectory, smoothing=smoothing)
        if not (abs(n_end) <= settled_exponent):
            return fail(f"run not settled: final local exponent {n_end:.3g} > {settled_exponent:g}",
                         zm_final=float(zm[-1]), zm_final_source="last_row")
        zm_final, source = float(zm[-1]), "last_row"
    if not zm_final > 0:
        return fail(f"final zm = {zm_final!r} is not positive")
    value = first_crossing(T, zm, fraction * zm_final, speed)
    details = dict(zm_final=float(zm_final), zm_final_source=source)
    if value is None:
        return fail(f"never reaches {100 * fraction:g} % of zm_final = {zm_final:.6g} "
                     f"(max {zm.max():.6g})", **details)
    note = "reached at the first sample" if value == T[0] else ""
    return Measure(value, note=note, details=details)

def t_contact(trajectory, *, contact_gap=None):
    """The first T at which the sheets touch: the first row whose regime is II or III, or, with
    ``contact_gap`` given (film model), whose h_tip <= contact_gap."""
    idx, T, _, _ = trajectory_arrays(trajectory)
    touching = np.zeros(idx.size, dtype=bool)
    have = False
    if "regime" in trajectory.columns:
        touching |= np.isin(trajectory["regime"].astype(str).to_numpy()[idx], CONTACT_REGIMES)
        have = True
    if contact_gap is not None and "h_tip" in trajectory.columns:
        touching |= trajectory["h_tip"].to_numpy(dtype=float)[idx] <= contact_gap
        have = True
    if not have:
        return fail("no regime column (and no contact_gap with an h_tip column)")
    if not touching.any():
        return fail("the sheets never touch")
    return Measure(float(T[np.argmax(touching)]))


def closest_approach(trajectory):
    """The smallest tip gap min H(0) over the run and the first T at which it occurs (0 once the tips touch)."""
    if "h_tip" not in trajectory.columns or not len(trajectory):
        return fail("no h_tip column")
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


def tau_wait(trajectory, *, plateau_exponent=DEFAULT_ANALYSIS.plateau_exponent,
             settled_exponent=DEFAULT_ANALYSIS.settled_exponent, contact_gap=DEFAULT_ANALYSIS.contact_gap,
             smoothing=DEFAULT_ANALYSIS.exponent_smoothing, use_speed=True, run_status=""):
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
        return fail(contact.reason)
    T, n = trajectory_exponent(trajectory, smoothing=smoothing, use_speed=use_speed)
    after = T >= contact.value
    T, n = T[after], n[after]
    if T.size < 2:
        return fail("fewer than two samples after the first contact")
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


def matching_equilibrium(equilibria, E, B, zm_end, *, stable_only=False, rtol=1e-9):
    """The static equilibrium (one row of the equilibria table) at (E, B) whose zm is nearest ``zm_end``,
    the last height of a run: its zm as a Measure, with regime and stable in details."""
    eq = equilibria[np.isclose(equilibria["E"], E, rtol=rtol) & np.isclose(equilibria["B"], B, rtol=rtol)]
    if stable_only:
        eq = eq[eq["stable"].astype(bool)]
    if eq.empty:
        return fail(f"no{' stable' if stable_only else ''} equilibrium at E = {E:g}, B = {B:g}")
    best = eq.iloc[int(np.argmin(np.abs(eq["zm"].to_numpy(float) - zm_end)))]
    return Measure(float(best["zm"]), details=dict(regime=str(best["regime"]), stable=bool(best["stable"]),
                                                   n_candidates=len(eq)))


def rigid_curve(params, T, zm0=0.0):
    """The rigid-sheet rise of a case as a table (T, zm) for plotting (``rigid.rigid_rise``)."""
    T = np.asarray(T, dtype=float)
    return pd.DataFrame({"T": T, "zm": rigid_rise(float(params["E"]), float(params["B"]),
                                                  float(params.get("k", 0.0)), T, zm0=zm0)})


__all__ = ["CONTACT_REGIMES", "t_star", "t_contact", "closest_approach", "tau_wait", "matching_equilibrium",
           "rigid_curve"]
