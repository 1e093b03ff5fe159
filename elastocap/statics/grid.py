"""The static regime map of a set of (E, B) points: every admissible branch, found exactly and verified
by collocation.

Each branch of `exact.enumerate_equilibria` is re-solved by `collocation.polish` from the same (zm, zc);
a branch is "ok" when the collocation converges (its own residual checked) and lands within the
agreement tolerances of the exact root. Nothing is dropped: a branch that fails verification keeps its
row with a status naming the failure, and every point gets one map row with a status.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..model import FILLED, REGIMES
from . import collocation, exact
from .branch import EQUILIBRIA_COLUMNS, RECORD_COLUMNS, Branches, combinations, per_point

MAP_COLUMNS = ["point", "E", "B", "has_I", "has_II", "has_III", "n_branches", "n_stable", "filled",
               "combination", "n_unverified", "status"]


def verify(branches: Branches, *, n_nodes=collocation.DEFAULT_NODES, tol=1e-11, threads=1,
           zm_tol=1e-10, zc_tol=1e-9) -> pd.DataFrame:
    """One row per branch: the exact values, the collocation residual and |dzm|, |dzc|, and a status."""
    n = len(branches)
    residual_colloc = np.full(n, np.nan)
    dzm = np.full(n, np.nan)
    dzc = np.full(n, np.nan)
    status = np.full(n, "ok", dtype=object)
    method = np.where(branches.regime == FILLED, "exact", "exact+collocation").astype(object)
    for regime in REGIMES:
        idx = np.flatnonzero(branches.regime == regime)
        if idx.size == 0:
            continue
        res = collocation.polish(regime, branches.E[idx], branches.B[idx], branches.zm[idx], branches.zc[idx],
                                 n_nodes=n_nodes, threads=threads, tol=tol)
        residual_colloc[idx] = res.residual
        dzm[idx] = np.abs(res.zm - branches.zm[idx])
        dzc[idx] = np.abs(res.zc - branches.zc[idx])
        failed = ~np.asarray(res.converged, dtype=bool)
        disagree = ~failed & ~((dzm[idx] < zm_tol) & (dzc[idx] < zc_tol))
        status[idx[failed]] = ["collocation_failed:" + s for s in np.asarray(res.status)[failed]]
        status[idx[disagree]] = "disagree"
    frame = pd.DataFrame({name: getattr(branches, name) for name in RECORD_COLUMNS})
    frame["regime"] = frame["regime"].astype(str)
    frame["stable"] = frame["stable"].astype(bool)
    frame["residual_collocation"] = residual_colloc
    frame["dzm"] = dzm
    frame["dzc"] = dzc
    frame["method"] = method
    frame["status"] = status
    return frame[list(EQUILIBRIA_COLUMNS)]


def regime_map(point, E, B, equilibria: pd.DataFrame) -> pd.DataFrame:
    """Exactly one row per point; status "ok", "no_equilibrium", or "unverified" (a branch failed)."""
    n = len(E)
    local = equilibria["point"].to_numpy() - point[0]
    regime = equilibria["regime"].to_numpy()
    counts = per_point(n, local, regime, equilibria["stable"].to_numpy())
    unverified = np.bincount(local[equilibria["status"].to_numpy() != "ok"], minlength=n)
    status = np.where(unverified > 0, "unverified", np.where(counts["n_branches"] == 0, "no_equilibrium", "ok"))
    return pd.DataFrame({
        "point": point, "E": E, "B": B, **counts,
        "combination": combinations(local, regime, n), "n_unverified": unverified, "status": status,
    })[MAP_COLUMNS]


def solve_points(point, E, B, *, allow_tensile=False, collocation_options=None, agreement=None):
    """Equilibria (one row per branch) and the regime map (one row per point) of the given points."""
    point, E, B = (np.asarray(a) for a in (point, E, B))
    branches = exact.enumerate_equilibria(E, B, allow_tensile=allow_tensile)
    branches.point = point[branches.point]
    options = dict(collocation_options or {})
    agreement = dict(agreement or {})
    equilibria = verify(branches, zm_tol=agreement.get("zm", 1e-10), zc_tol=agreement.get("zc", 1e-9),
                        **options)
    return equilibria, regime_map(point, E, B, equilibria)


def branch_profiles(points, *, allow_tensile=False, n_z=201) -> pd.DataFrame:
    """Long table of the sheet shape H(Z) of every branch at each (E, B) in `points`.

    Columns: E, B, branch (index within the point), regime, zm, zc, stable, Z, H, wet (Z in the wet part).
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    branches = exact.enumerate_equilibria(points[:, 0], points[:, 1], allow_tensile=allow_tensile)
    Z = np.linspace(0.0, 1.0, n_z)
    frames = []
    for i in range(len(branches)):
        b = branches.take([i])
        shape = str(b.shape_regime[0])
        H = exact.profile(shape, float(b.E[0]), float(b.B[0]), float(b.zm[0]), float(b.zc[0]), Z)
        frames.append(pd.DataFrame({
            "E": b.E[0], "B": b.B[0], "branch": int(np.sum(branches.point[:i] == b.point[0])),
            "regime": str(b.regime[0]), "zm": b.zm[0], "zc": b.zc[0], "stable": bool(b.stable[0]),
            "Z": Z, "H": H, "wet": (Z <= b.zm[0]) & (Z >= b.zc[0]),
        }))
    columns = ["E", "B", "branch", "regime", "zm", "zc", "stable", "Z", "H", "wet"]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=columns)
