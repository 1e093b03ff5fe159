"""All equilibria at one (E, B): the exact enumeration verified by collocation, or collocation alone.

The collocation-only search is the independent check on the enumeration's completeness: Newton from a
sweep of initial meniscus heights (and contact lengths in regime III), admissibility tested on the
collocated shapes, duplicates merged.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..model import REGIMES
from . import collocation
from .branch import JSON_FIELDS, Branches
from .grid import solve_points


def _admissible(res: collocation.CollocationResult, allow_tensile: bool) -> np.ndarray:
    Z = np.linspace(0.0, 1.0, 801)
    H = collocation.profile(res, Z)
    ok = np.asarray(res.converged, dtype=bool).copy()
    for i in range(len(res)):
        lower = res.zc[i] if res.regime == "III" else 0.0
        open_part = Z > lower if res.regime in ("II", "III") else Z >= 0
        ok[i] &= bool(np.all(H[i][open_part] > 0))
    if res.regime == "II":
        ok &= res.slope_tip >= 0
    if res.regime in ("II", "III") and not allow_tensile:
        ok &= res.tip_force >= 0
    return ok


def _distinct(res: collocation.CollocationResult, candidates, dedupe) -> list[int]:
    """The candidates (in order) not within ``dedupe`` in both zm and zc of an earlier kept one."""
    kept = []
    for i in candidates:
        if not any(abs(res.zm[j] - res.zm[i]) < dedupe and abs(res.zc[j] - res.zc[i]) < dedupe for j in kept):
            kept.append(i)
    return kept


def _branches(res: collocation.CollocationResult, idx) -> Branches:
    """The collocation solutions ``idx`` as branch records (the tip fields of the regime only; stability
    is not computed: dR_ds NaN, stable None)."""
    n = len(idx)
    regime = res.regime
    return Branches.of(res.E, res.B, np.asarray(idx, dtype=np.int64), regime, zm=res.zm[idx], zc=res.zc[idx],
                       h_tip=res.h_tip[idx] if regime == "I" else None,
                       tip_force=res.tip_force[idx] if regime != "I" else None,
                       slope_tip=res.slope_tip[idx] if regime == "II" else None,
                       dR_ds=np.full(n, np.nan), stable=np.full(n, None, dtype=object),
                       residual=res.residual[idx])


def collocation_branches(E, B, *, allow_tensile=False, n_nodes=None, n_guess=40, dedupe=1e-7) -> Branches:
    """Distinct admissible collocation solutions at (E, B), sorted by regime then zm (point index 0)."""
    n_nodes = n_nodes or collocation.DEFAULT_NODES
    found = []
    s = np.linspace(0.02, 0.98, n_guess)
    for regime in REGIMES:
        if regime == "III":
            zm, frac = np.meshgrid(s, np.linspace(0.05, 0.95, n_guess // 2))
            zm, zc = zm.ravel(), (zm * frac).ravel()
        else:
            zm, zc = s, np.zeros_like(s)
        res = collocation.polish(regime, np.full(zm.size, E), np.full(zm.size, B), zm, zc, n_nodes=n_nodes,
                                 threads=1)
        found.append(_branches(res, _distinct(res, np.flatnonzero(_admissible(res, allow_tensile)), dedupe)))
    out = Branches.concatenate(found)
    out.point = np.zeros(len(out), dtype=np.int64)
    return out.sorted()


def json_rows(equilibria: pd.DataFrame) -> list[dict]:
    """Branch rows (columns of results/statics/equilibria.parquet) as JSON-ready dicts of JSON_FIELDS."""
    rows = []
    for rec in equilibria.to_dict("records"):
        row = {k: rec[k] for k in JSON_FIELDS}
        if row["stable"] is not None:
            row["stable"] = bool(row["stable"])
        rows.append({k: (float(v) if isinstance(v, (np.floating, float)) else v) for k, v in row.items()})
    return rows


def collocation_search(E, B, *, allow_tensile=False, n_nodes=None, n_guess=40, dedupe=1e-7) -> list[dict]:
    """:func:`collocation_branches` as JSON-ready dicts (method "collocation", status "ok")."""
    branches = collocation_branches(E, B, allow_tensile=allow_tensile, n_nodes=n_nodes, n_guess=n_guess,
                                    dedupe=dedupe)
    frame = pd.DataFrame(branches.as_dict()).assign(method="collocation", status="ok")
    return json_rows(frame)


def equilibria_at(E, B, *, allow_tensile=False, collocation_only=False, n_nodes=None):
    """Every admissible equilibrium at one (E, B) as a list of plain dicts (JSON-ready, keys JSON_FIELDS)."""
    if collocation_only:
        return collocation_search(E, B, allow_tensile=allow_tensile, n_nodes=n_nodes)
    options = {"n_nodes": n_nodes} if n_nodes else {}
    equilibria, _ = solve_points(np.array([0]), np.array([float(E)]), np.array([float(B)]),
                                 allow_tensile=allow_tensile, collocation_options=options)
    return json_rows(equilibria)
