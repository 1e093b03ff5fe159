"""All equilibria at one (E, B): the exact enumeration verified by collocation, or collocation alone.

The collocation-only search is the independent check on the enumeration's completeness: Newton from a
sweep of initial meniscus heights (and contact lengths in regime III), admissibility tested on the
collocated shapes, duplicates merged.
"""

from __future__ import annotations

import numpy as np

from ..model import REGIMES
from . import collocation
from .grid import solve_points

FIELDS = ("regime", "zm", "zc", "h_tip", "tip_force", "slope_tip", "stable", "residual", "method", "status")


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


def collocation_search(E, B, *, allow_tensile=False, n_nodes=None, n_guess=40, dedupe=1e-7):
    """Distinct admissible collocation solutions at (E, B), sorted by regime then zm (list of dicts)."""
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
        for i in np.flatnonzero(_admissible(res, allow_tensile)):
            if any(f["regime"] == regime and abs(f["zm"] - res.zm[i]) < dedupe and abs(f["zc"] - res.zc[i]) < dedupe
                   for f in found):
                continue
            found.append({"regime": regime, "zm": float(res.zm[i]), "zc": float(res.zc[i]),
                          "h_tip": float(res.h_tip[i]) if regime == "I" else 0.0,
                          "tip_force": float(res.tip_force[i]) if regime != "I" else 0.0,
                          "slope_tip": float(res.slope_tip[i]) if regime == "II" else 0.0,
                          "stable": None, "residual": float(res.residual[i]), "method": "collocation",
                          "status": "ok"})
    return sorted(found, key=lambda f: (REGIMES.index(f["regime"]), f["zm"]))


def equilibria_at(E, B, *, allow_tensile=False, collocation_only=False, n_nodes=None):
    """Every admissible equilibrium at one (E, B) as a list of plain dicts (JSON-ready)."""
    if collocation_only:
        return collocation_search(E, B, allow_tensile=allow_tensile, n_nodes=n_nodes)
    options = {"n_nodes": n_nodes} if n_nodes else {}
    equilibria, _ = solve_points(np.array([0]), np.array([float(E)]), np.array([float(B)]),
                                 allow_tensile=allow_tensile, collocation_options=options)
    rows = []
    for rec in equilibria.to_dict("records"):
        row = {k: rec[k] for k in FIELDS}
        row["stable"] = bool(row["stable"])
        rows.append({k: (float(v) if isinstance(v, (np.floating, float)) else v) for k, v in row.items()})
    return rows
