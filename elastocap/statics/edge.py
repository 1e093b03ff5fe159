"""The upper edge of regime I, E_I(B): the largest E at which an admissible regime-I equilibrium exists.

Located by bisection in log E at each B, on the assumption (checked against the grid map in the tests)
that at fixed B regime I exists on an interval E < E_I(B). Kim & Mahadevan's torque balance predicts
E_I ~ B for B >> 1; the paper argues E_I ~ 1/B as B -> 1 (section 2.2).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from elastocap.numerics.bisection import arithmetic, bisect, steps_to

from . import exact


def has_regime_I(E, B, allow_tensile=False):
    branches = exact.enumerate_equilibria(np.asarray(E, float), np.asarray(B, float), allow_tensile=allow_tensile)
    return np.bincount(branches.point[branches.regime == "I"], minlength=len(E)) > 0


def regime_I_upper_edge(B, E_range=(1e-3, 1e5), *, allow_tensile=False, rtol=1e-6):
    """E_I(B) for each B, with status "ok", or "no_regime_I" / "beyond_range" where it is not bracketed."""
    B = np.asarray(B, dtype=float)
    lo = np.full(B.shape, np.log(E_range[0]))
    hi = np.full(B.shape, np.log(E_range[1]))
    ok_lo = has_regime_I(np.exp(lo), B, allow_tensile)
    ok_hi = has_regime_I(np.exp(hi), B, allow_tensile)
    bracketed = ok_lo & ~ok_hi
    end = bisect(lambda mid: ~has_regime_I(np.exp(mid), B, allow_tensile), lo, hi,
                 steps=steps_to(hi[0] - lo[0], rtol), midpoint=arithmetic)
    lo, hi = end.lo, end.hi
    status = np.where(bracketed, "ok", np.where(~ok_lo, "no_regime_I", "beyond_range"))
    return pd.DataFrame({"B": B, "E_edge": np.exp(0.5 * (lo + hi)), "status": status})


def fit_exponent(edge: pd.DataFrame, window) -> dict:
    """Least-squares slope and prefactor of ln E_I against ln B for B in `window` (bracketed points only)."""
    sel = edge[(edge["status"] == "ok") & edge["B"].between(*window)]
    if len(sel) < 3:
        return {"exponent": np.nan, "prefactor": np.nan, "n_points": len(sel),
                "status": "fewer than 3 bracketed points in the window"}
    slope, intercept = np.polyfit(np.log(sel["B"]), np.log(sel["E_edge"]), 1)
    return {"exponent": slope, "prefactor": np.exp(intercept), "n_points": len(sel), "status": "ok"}
