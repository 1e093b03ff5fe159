"""The exact early collapse of paper Fig. 5 and where a run leaves it.

With Tanner's law (paper eq. 3.3) and neither gravity nor bending, the rise between rigid sheets is
Zm / sqrt(2 E T) = alpha(t') with t' = T / (k^2 E) (``rigid.early_prefactor_ode``, ``rigid`` module
docstring): the paper's "alpha = 0.65" (Figs. 5, 6) is one value of this function, not a constant. A run
leaves the curve because of gravity (the rigid rise with gravity, paper eq. 4.2, leaves it; measure B Zm)
or bending (the run leaves the rigid rise; measure E Zm, the scale of the tip deflection 1 - H(0) ~ E Zm / 6
of paper eq. 4.1). With k = 0 the collapse is alpha = 1 (Zm = sqrt(2 E T)) and t' is infinite. The t' at
which alpha takes a given value (0.65: t' = 0.3731) is ``rigid.early_prefactor_time``.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from elastocap import paper
from elastocap.rigid import early_prefactor, early_prefactor_ode, early_prefactor_time, rigid_rise
from elastocap.analysis.measures import Measure, _fail, _first_crossing, _trajectory_arrays


def collapse_time(T, E, k):
    """t' = T / (k^2 E), the time of the gravity-free Tanner rise (paper Fig. 5 collapse); inf when k = 0."""
    T = np.asarray(T, dtype=float)
    if k == 0:
        return np.full(T.shape, math.inf)
    return T / (k * k * E)


def collapse_alpha(T, E, k):
    """alpha(t') of the collapse Zm = alpha sqrt(2 E T) at times T of a case (E, k) (paper Fig. 5);
    1 when k = 0 (paper §4, Zm = sqrt(2 E T) for theta_d = 0)."""
    T = np.asarray(T, dtype=float)
    if k == 0:
        return np.ones(T.shape)
    return early_prefactor_ode(collapse_time(T, E, k))


def departure_from_collapse(trajectory, E, B, k, tol=0.05):
    """The first T at which a run's Zm / sqrt(2 E T) leaves alpha(t') by a relative ``tol`` (paper Fig. 5).

    The ratio r = Zm / (alpha(t') sqrt(2 E T)) is formed at every row with T > 0 and Zm > 0 (rows with
    source = "analytic" included); the value is the first T where |r - 1| >= tol, linear in T between
    rows. At that T, ``details`` gives t', Zm, the gravity measure B Zm and the bending measure E Zm, and
    the exact split r = (1 + gravity) (1 + bending) with gravity = Zm_r / (alpha sqrt(2 E T)) - 1 (the
    rigid-sheet rise with gravity, ``rigid.rigid_rise`` from Zm = 0 at T = 0, against the collapse) and
    bending = Zm / Zm_r - 1 (the run against the rigid rise); ``cause`` is the part of larger magnitude.
    ``direction`` says whether the run leaves above or below the curve.
    """
    _, T, zm, _ = _trajectory_arrays(trajectory)
    use = (T > 0) & (zm > 0)
    T, zm = T[use], zm[use]
    if T.size < 2:
        return _fail("fewer than two samples with T > 0 and Zm > 0")
    alpha = collapse_alpha(T, E, k)
    ratio = zm / (alpha * np.sqrt(2.0 * E * T))
    dev = np.abs(ratio - 1.0)
    value = _first_crossing(T, dev, tol)
    if value is None:
        return _fail(f"never leaves the collapse by {100 * tol:g} % (max {100 * dev.max():.3g} % up to "
                     f"T = {T[-1]:.6g})", max_deviation=float(dev.max()))
    z = float(np.interp(value, T, zm))
    a = float(collapse_alpha(value, E, k))
    if B * z >= 1.0:
        gravity = math.nan
    else:
        gravity = float(rigid_rise(E, B, k, np.array([value]))[0]) / (a * math.sqrt(2.0 * E * value)) - 1.0
    r = z / (a * math.sqrt(2.0 * E * value))
    bending = r / (1.0 + gravity) - 1.0 if math.isfinite(gravity) else math.nan
    cause = ("" if not math.isfinite(gravity) else "gravity" if abs(gravity) >= abs(bending) else "bending")
    i = int(np.flatnonzero(dev >= tol)[0])
    note = "departed at the first sample" if value == T[0] else ""
    return Measure(value, note=note, details=dict(
        t_prime=float(collapse_time(value, E, k)), zm=z, alpha=a, ratio=r, direction=(
            "above" if ratio[i] > 1 else "below"), B_zm=B * z, E_zm=E * z, gravity=gravity,
        bending=bending, cause=cause))


def alpha_curve(t_prime=None):
    """The exact alpha(t') (``rigid.early_prefactor``) on ``t_prime`` (default 161 points over 1e-4 to 1e4),
    with the t' of the paper's alpha = 0.65 (``rigid.early_prefactor_time``) inserted and marked in
    ``at_paper_alpha``, so that the figure reads both from the table."""
    t = np.geomspace(1e-4, 1e4, 161) if t_prime is None else np.asarray(t_prime, dtype=float)
    t_paper = early_prefactor_time(paper.ALPHA)
    t = np.unique(np.append(t, t_paper))
    return pd.DataFrame({"t_prime": t, "alpha": early_prefactor(t), "at_paper_alpha": t == t_paper})


__all__ = ["collapse_time", "collapse_alpha", "departure_from_collapse", "alpha_curve"]
