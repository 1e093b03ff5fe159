"""All equilibria at one (E, B): the exact enumeration verified by collocation, or collocation alone.

The collocation-only search is the independent check on the enumeration's completeness: Newton from a
sweep of initial meniscus heights (and contact lengths in regime III), admissibility tested on the
collocated shapes, duplicates merged, and each branch's stability from two more collocation solves.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..model import REGIMES
from . import collocation
from .branch import JSON_FIELDS, Branches
from .grid import solve_points


def _passes_tip_conditions(res: collocation.CollocationResult, allow_tensile: bool) -> np.ndarray:
    """Converged, and the lower-end sign conditions of the model.md table that need no profile."""
    ok = np.asarray(res.converged, dtype=bool).copy()
    with np.errstate(invalid="ignore"):   # NaN tip fields of the unconverged guesses compare False
        if res.regime == "II":
            ok &= res.slope_tip >= 0
        if res.regime in ("II", "III") and not allow_tensile:
            ok &= res.tip_force >= 0
    return ok


def _gap_positive(res: collocation.CollocationResult, i: int) -> bool:
    """The collocated shape of candidate ``i`` keeps the gap open: H > 0 above the contact (all of [0, 1] in I)."""
    Z = np.linspace(0.0, 1.0, 801)
    H = collocation.profile(res, Z, branch=i)
    lower = res.zc[i] if res.regime == "III" else 0.0
    open_part = Z > lower if res.regime in ("II", "III") else Z >= 0
    return bool(np.all(H[open_part] > 0))


def _admissible_distinct(res: collocation.CollocationResult, allow_tensile: bool, dedupe: float) -> list[int]:
    """The admissible candidates, in order, each not within ``dedupe`` in both zm and zc of an earlier kept one.

    The profile (the costly test) is evaluated only on converged candidates that pass the
    tip conditions and do not repeat a kept branch: the same branches as testing every candidate first (a repeat
    of a kept branch is dropped either way), without profiling the hundreds of unconverged guesses of the
    regime-III sweep, whose NaN shapes also raised RuntimeWarnings."""
    kept = []
    for i in np.flatnonzero(_passes_tip_conditions(res, allow_tensile)):
        if any(abs(res.zm[j] - res.zm[i]) < dedupe and abs(res.zc[j] - res.zc[i]) < dedupe for j in kept):
            continue
        if _gap_positive(res, i):
            kept.append(int(i))
    return kept


STABILITY_STEP = 1e-4
"""Relative step in B (at fixed G = B E) of the collocation stability slope, :func:`collocation_stability`."""


def collocation_stability(res: collocation.CollocationResult, idx, *, n_nodes=None) -> np.ndarray:
    """dR/ds of the collocated branches ``idx``, from collocation alone; NaN where it cannot be told.

    The stability rule of model.md (section 2) holds the meniscus at s under the load of fixed G: R(s) = 1 - B
    Phi(s) with Phi(s) = s H(s) (in III the contact edge following the edge condition at fixed G), stable when
    dR/ds < 0 at the equilibrium. The equilibria of fixed G are Phi(zm) = 1/B, so along them dB/dzm =
    -B^2 Phi'(zm) and dR/ds = -B Phi'(zm) = (dB/dzm) / B. Each branch is therefore solved again by collocation
    at B (1 -+ STABILITY_STEP), E = G/B, from its own zm and zc, and dR/ds = 2 STABILITY_STEP / (zm+ - zm-), a
    central difference (relative error O(STABILITY_STEP^2) away from folds). NaN where a neighbour does not
    converge or the two do not lie either side of the branch (at a fold, where dR/ds = 0 and the branch ends).
    """
    idx = np.asarray(idx, dtype=np.int64)
    if idx.size == 0:
        return np.zeros(0)
    n_nodes = n_nodes or res.n_nodes
    G, zm, zc = res.E[idx] * res.B[idx], res.zm[idx], res.zc[idx]
    moved = []
    for sign in (1.0, -1.0):
        B = res.B[idx] * (1.0 + sign * STABILITY_STEP)
        moved.append(collocation.polish(res.regime, G / B, B, zm, zc, n_nodes=n_nodes, threads=1))
    up, down = moved
    ok = np.asarray(up.converged, bool) & np.asarray(down.converged, bool)
    with np.errstate(invalid="ignore"):
        ok &= (up.zm - zm) * (zm - down.zm) > 0
    dR = np.full(idx.size, np.nan)
    dR[ok] = 2.0 * STABILITY_STEP / (up.zm[ok] - down.zm[ok])
    return dR


def _branches(res: collocation.CollocationResult, idx, dR_ds) -> Branches:
    """The collocation solutions ``idx`` as branch records (the tip fields of the regime only), with their
    stability slope ``dR_ds`` (stable None where it is NaN)."""
    regime = res.regime
    stable = np.array([None if not np.isfinite(d) else bool(d < 0) for d in dR_ds], dtype=object)
    return Branches.of(res.E, res.B, np.asarray(idx, dtype=np.int64), regime, zm=res.zm[idx], zc=res.zc[idx],
                       h_tip=res.h_tip[idx] if regime == "I" else None,
                       tip_force=res.tip_force[idx] if regime != "I" else None,
                       slope_tip=res.slope_tip[idx] if regime == "II" else None,
                       dR_ds=np.asarray(dR_ds, dtype=float), stable=stable, residual=res.residual[idx])


def collocation_branches(E, B, *, allow_tensile=False, n_nodes=None, n_guess=40, dedupe=1e-7) -> Branches:
    """Distinct admissible collocation solutions at (E, B), sorted by regime then zm (point index 0), each with
    its stability from collocation too (:func:`collocation_stability`; None where it cannot be told)."""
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
        idx = _admissible_distinct(res, allow_tensile, dedupe)
        found.append(_branches(res, idx, collocation_stability(res, idx, n_nodes=n_nodes)))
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
