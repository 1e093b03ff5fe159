"""Every static branch of regimes I, II and III at a fixed Bond number, admissible or not, against E: the
data of the branch diagrams.

I and II: the equilibrium polynomial p = B r(s) + B^2 E q(s) - 1 (:mod:`elastocap.statics.folds`) is
linear in E, so each branch family at fixed B is the graph E(s) = (1 - B r(s)) / (B^2 q(s)) over the
meniscus height s = zm in (0, 1); folds are where dE/ds = 0. Stable where dR/ds = -p'(s) < 0 (model.md).
III: at fixed B the equilibria are the roots c = zc in (0, s) of (1-c)^2 p(c, s) - B u(c, s) (exact.py's
P2 with G = 360/p from P1) at each s, with E = 360 / (B p); stability from exact's dR/dzm along P1.
Admissibility is the model.md table on each shape (exact.shape_admissibility).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.polynomial import polynomial as npoly

from elastocap.numerics import roots

from . import exact, folds

COLUMNS = ["B", "regime", "branch", "zm", "zc", "E", "h_tip", "tip_force", "slope_tip", "stable", "admissible"]


def _I_II(regime, B, s, E_range):
    r, q = folds.branch_polynomials(regime)
    with np.errstate(divide="ignore", invalid="ignore"):
        E = (1.0 - B * npoly.polyval(s, r)) / (B**2 * npoly.polyval(s, q))
    keep = np.isfinite(E) & (E >= E_range[0]) & (E <= E_range[1])
    s, E = s[keep], E[keep]
    dp = B * npoly.polyval(s, npoly.polyder(r)) + B**2 * E * npoly.polyval(s, npoly.polyder(q))
    ok, tip, _ = exact.shape_admissibility(regime, B * E, s)
    seg, _ = folds._segments(keep)
    return pd.DataFrame({"B": B, "regime": regime, "branch": seg[keep], "zm": s, "zc": 0.0, "E": E, **tip,
                         "stable": dp > 0, "admissible": ok})


def _III(B, s, E_range):
    P = np.stack([npoly.polyval(s, row) for row in exact._P], axis=1)   # (n_s, deg_c + 1), ascending in c
    U = np.stack([npoly.polyval(s, row) for row in exact._U], axis=1)
    width = max(P.shape[1] + 2, U.shape[1])
    coefs = np.zeros((len(s), width))
    for k in range(P.shape[1]):  # (1 - c)^2 p(c, s)
        coefs[:, k] += P[:, k]
        coefs[:, k + 1] -= 2.0 * P[:, k]
        coefs[:, k + 2] += P[:, k]
    coefs[:, :U.shape[1]] -= B * U
    coefs = coefs[:, : np.flatnonzero(np.any(coefs != 0, axis=0))[-1] + 1]
    row, c = roots.bracketed_roots_in(coefs, 0.0, 1.0)
    keep = c < s[row]
    row, c = row[keep], c[keep]
    p = np.einsum("ij,ij->i", P[row], c[:, None] ** np.arange(P.shape[1]))
    row, c, p = row[p > 0], c[p > 0], p[p > 0]
    branch = np.zeros(len(row), dtype=int)
    for k in range(1, len(row)):
        branch[k] = branch[k - 1] + 1 if row[k] == row[k - 1] else 0
    rows = list(zip(s[row], c, 360.0 / (B * p), branch))
    t = pd.DataFrame(rows, columns=["zm", "zc", "E", "branch"])
    t = t[(t["E"] >= E_range[0]) & (t["E"] <= E_range[1])].reset_index(drop=True)
    G = B * t["E"].to_numpy()
    ok, tip, _ = exact.shape_admissibility("III", G, t["zm"].to_numpy(), t["zc"].to_numpy())
    _, dR = exact._phi_and_slope(G, B, t["zc"].to_numpy(), t["zm"].to_numpy())
    return pd.DataFrame({"B": B, "regime": "III", "branch": t["branch"], "zm": t["zm"], "zc": t["zc"],
                         "E": t["E"], **tip, "stable": dR < 0, "admissible": ok})


def branch_diagram(B_values, E_range=(1.0, 300.0), n_zm=2001) -> pd.DataFrame:
    """Every branch of I, II, III at each B of B_values with E in E_range, sampled on n_zm meniscus
    heights in (0, 1) (COLUMNS; branch numbers the pieces of one regime at one B: contiguous in zm for I
    and II, the order of the contact-edge roots at each zm for III)."""
    s = np.linspace(0.0, 1.0, n_zm + 2)[1:-1]
    parts = []
    for B in np.asarray(B_values, float):
        parts += [_I_II("I", B, s, E_range), _I_II("II", B, s, E_range), _III(B, s, E_range)]
    return pd.concat(parts, ignore_index=True)[COLUMNS]
