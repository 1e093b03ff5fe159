"""Folds of the static branch families, their cusps, and the exact boundary of the I + I + II coexistence.

A fold is where two equilibria of one regime merge (model.md section 2). In I and II the equilibrium
polynomial (exact.py's I_eq, II_eq tables) is linear in B and K = B G = B^2 E,

    p(s) = B r(s) + K q(s) - 1,          (s = zm; I: r = s; II: r = (3 s^2 - s^4)/2)

so the fold conditions p = 0, dp/ds = 0 are two linear equations in (B, K):

    B r + K q = 1,   B r' + K q' = 0   =>   B = q'/(r q' - r' q),  K = -r'/(r q' - r' q).

Each regime's fold curve in (E, B) is therefore given in closed form by its meniscus height s; at a given
B its folds are the roots in (0, 1) of B (r q' - r' q) - q' (a polynomial in s). A cusp, where a fold
curve begins or ends, is a triple root, p = p' = p'' = 0: r' q'' - r'' q' = 0. At a fold dR/ds = -p'(s)
vanishes, so the two merging branches exchange stability (stable: p' > 0); near the fold
p ~ B^2 q (E - E_f) + p''/2 (s - s_f)^2, so the pair exists on the side sign(E - E_f) = -sign(q p'').

Regime III (two unknowns, zc = c and zm = s): with G = 360/p(c, s), B = (1-c)^2 p/u the Jacobian of
(P1, P2) in (c, s) vanishes where D = (1-c)(p_c u_s - p_s u_c) - 2 p_s u = 0, and
D = -5 (s-c)^5 F1(c, s) F2(c, s) with F1 > 0 on 0 < c < s < 1 (test_folds re-derives this), so the
regime III folds are the curve F2 = 0, which starts at c = 0 (the II/III edge) at B = 617.4 and rises:
none in the Fig. 2 domain.

The admissibility edges of the lower end (model.md table) are the curves on which a condition holds with
equality on an equilibrium: H(0) = a0(s, G) = 0 in I (the same shapes as a zero tip force a3 = 0 in II,
so the two edges coincide), H'(0) = a1(s, G) = 0 in II. Each constant is alpha(s) + G beta(s), so an edge
is G = -alpha/beta with B = beta/(r beta - alpha q) from p = 0: closed form in s as well.

The I + I + II coexistence region (at least two admissible I branches and one admissible II) at a given
B is a union of E intervals between consecutive events (folds and edges of I and II at that B), each
labelled by the exact enumeration at its midpoint; its lowest B is where two of its bounding curves meet.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.polynomial import polynomial as npoly
from scipy.optimize import brentq

from elastocap.grids import nearest_in_log

from . import exact

# F2(c, s) of the regime III fold (integer coefficients, indexed [power of c, power of s]).
III_FOLD = {(0, 1): -18, (0, 2): 200, (0, 3): -300, (0, 4): 120, (1, 0): 18, (1, 1): 14, (1, 2): -95,
            (1, 3): 60, (2, 0): -34, (2, 1): 16, (2, 2): 15, (3, 0): 19, (3, 1): -12, (4, 0): -3}
III_FOLD_COFACTOR = {(0, 1): 6, (0, 2): -8, (0, 3): 3, (1, 0): 6, (1, 1): -8, (1, 2): 3, (2, 0): -8,
                     (2, 1): 3, (3, 0): 3}
"""F1(c, s), the factor of D that is positive on the domain."""

EDGES = {"h_tip": ("I", "I_a0"), "tip_force": ("II", "II_a3"), "slope_tip": ("II", "II_a1")}
"""Each lower-end edge: the regime whose branches it bounds and the constant (exact.py table) that
vanishes on it: H(0) in I, the tip force H'''(0) and the tip slope H'(0) in II."""

FOLD_COLUMNS = ["B", "E", "zm", "zc", "regime", "admissible", "stability_change", "stable_branch",
                "pair_side", "h_tip", "tip_force", "slope_tip", "dry_positive", "residual_p", "residual_dp"]

_ROOT_TOL = 1e-9


def _dense(table):
    out = np.zeros((max(k[0] for k in table) + 1, max(k[1] for k in table) + 1))
    for k, v in table.items():
        out[k] = v
    return out


_F2 = _dense(III_FOLD)
_F2_C, _F2_S = npoly.polyder(_F2, axis=0), npoly.polyder(_F2, axis=1)


def branch_polynomials(regime):
    """(r, q): p(s) = B r(s) + K q(s) - 1 in regime I or II, ascending coefficients in s (from the
    exact.py equilibrium tables, whose only other term is the constant -1)."""
    num, den = exact.dense_table(f"{regime}_eq")
    coefs = num / den
    r, q = coefs[:, 0, 1].copy(), coefs[:, 1, 1].copy()
    rest = coefs.copy()
    rest[:, 0, 1] = rest[:, 1, 1] = 0.0
    rest[0, 0, 0] += 1.0
    if np.any(rest != 0):
        raise ValueError(f"the {regime} equilibrium polynomial is not B r(s) + B G q(s) - 1")
    return r, q


def _val(c, s, order=0):
    for _ in range(order):
        c = npoly.polyder(c)
    return npoly.polyval(s, c)


def _real_roots_in(coefs, lo=0.0, hi=1.0):
    coefs = np.trim_zeros(np.asarray(coefs, float), "b")
    if len(coefs) < 2:
        return np.array([])
    roots = npoly.polyroots(coefs)
    x = roots.real[(np.abs(roots.imag) <= 1e-7 * (1 + np.abs(roots))) & (roots.real > lo) & (roots.real < hi)]
    for _ in range(4):  # Newton polish on the polynomial itself
        d = npoly.polyval(x, npoly.polyder(coefs))
        x = x - np.where(d != 0, npoly.polyval(x, coefs) / np.where(d != 0, d, 1.0), 0.0)
    return np.unique(np.sort(x[(x > lo) & (x < hi)]))


# ----------------------------------------------------------------------------- I and II: curves

def fold_curve(regime, zm):
    """(E, B) of the regime I or II fold at meniscus height(s) zm, closed form (module docstring); NaN
    where B <= 0 or K <= 0 (no fold at that zm)."""
    r, q = branch_polynomials(regime)
    s = np.asarray(zm, float)
    r0, r1, q0, q1 = _val(r, s), _val(r, s, 1), _val(q, s), _val(q, s, 1)
    det = r0 * q1 - r1 * q0
    with np.errstate(divide="ignore", invalid="ignore"):
        B, K = q1 / det, -r1 / det
        ok = (B > 0) & (K > 0) & np.isfinite(B) & np.isfinite(K)
        return np.where(ok, K / B**2, np.nan), np.where(ok, B, np.nan)


def cusps(regime):
    """DataFrame (regime, zm, E, B) of every cusp of the regime I or II fold curve: r' q'' - r'' q' = 0
    with B, K > 0."""
    r, q = branch_polynomials(regime)
    d1r, d2r = npoly.polyder(r), npoly.polyder(r, 2)
    d1q, d2q = npoly.polyder(q), npoly.polyder(q, 2)
    cond = npoly.polysub(npoly.polymul(d1r, d2q), npoly.polymul(d2r, d1q))
    s = _real_roots_in(cond)
    E, B = fold_curve(regime, s)
    keep = np.isfinite(B)
    return pd.DataFrame({"regime": regime, "zm": s[keep], "E": E[keep], "B": B[keep]})


def edge_curve(kind, zm):
    """(E, B) of the equilibria of the edge ``kind`` (EDGES) with meniscus height(s) zm, closed form;
    NaN where G <= 0 or B <= 0."""
    regime, table = EDGES[kind]
    r, q = branch_polynomials(regime)
    num, den = exact.dense_table(table)
    alpha, beta = num[:, 0] / den, num[:, 1] / den
    s = np.asarray(zm, float)
    a, b = _val(alpha, s), _val(beta, s)
    with np.errstate(divide="ignore", invalid="ignore"):
        G = -a / b
        B = b / (_val(r, s) * b - a * _val(q, s))
        ok = (G > 0) & (B > 0) & np.isfinite(G) & np.isfinite(B)
        return np.where(ok, G / B, np.nan), np.where(ok, B, np.nan)


def edges_at(kind, B):
    """(zm, E) of every equilibrium on the edge ``kind`` at Bond number B: the roots in (0, 1) of
    B (r beta - alpha q) - beta with G = -alpha/beta > 0."""
    regime, table = EDGES[kind]
    r, q = branch_polynomials(regime)
    num, den = exact.dense_table(table)
    alpha, beta = num[:, 0] / den, num[:, 1] / den
    poly = npoly.polysub(B * npoly.polysub(npoly.polymul(r, beta), npoly.polymul(alpha, q)), beta)
    s = _real_roots_in(poly)
    E, Bs = edge_curve(kind, s)
    keep = np.isfinite(E) & np.isclose(Bs, B, rtol=1e-9)
    return s[keep], E[keep]


# ----------------------------------------------------------------------------- I and II: folds at B

def _newton_fold(r, q, B, s, K, iterations=8):
    """Newton on (p, p_s) = 0 in (s, K) at fixed B; returns s, K and the two residuals."""
    for _ in range(iterations):
        f1 = B * _val(r, s) + K * _val(q, s) - 1.0
        f2 = B * _val(r, s, 1) + K * _val(q, s, 1)
        j11, j12 = B * _val(r, s, 1) + K * _val(q, s, 1), _val(q, s)
        j21, j22 = B * _val(r, s, 2) + K * _val(q, s, 2), _val(q, s, 1)
        det = j11 * j22 - j12 * j21
        ds = (f1 * j22 - f2 * j12) / det
        dK = (j11 * f2 - j21 * f1) / det
        s, K = s - ds, K - dK
    f1 = B * _val(r, s) + K * _val(q, s) - 1.0
    f2 = B * _val(r, s, 1) + K * _val(q, s, 1)
    return s, K, np.abs(f1), np.abs(f2)


def folds_at(regime, B):
    """Every fold of regime I or II at Bond number B: DataFrame with zm, E, the residuals of p and p_s,
    p'' (its sign: which merging branch is stable) and q (with p'', the side where the pair exists)."""
    r, q = branch_polynomials(regime)
    det = npoly.polysub(npoly.polymul(r, npoly.polyder(q)), npoly.polymul(npoly.polyder(r), q))
    s = _real_roots_in(npoly.polysub(B * det, npoly.polyder(q)))
    K = -B * _val(r, s, 1) / _val(q, s, 1)
    keep = K > 0
    s, K = s[keep], K[keep]
    s, K, res_p, res_dp = _newton_fold(r, q, B, s, K)
    d2 = B * _val(r, s, 2) + K * _val(q, s, 2)
    return pd.DataFrame({"zm": s, "E": K / B**2, "residual_p": res_p, "residual_dp": res_dp,
                         "d2p": d2, "q": _val(q, s)})


def fold_rows(regime, B, *, allow_tensile=False):
    """The folds of regime I or II at B as rows of FOLD_COLUMNS: admissibility of the fold shape (the
    model.md table, exact.shape_admissibility), stability_change (p'' != 0: the merging pair is one
    stable, one unstable branch), stable_branch ("upper": the branch of larger zm is the stable one) and
    pair_side ("E<E_fold" or "E>E_fold", where the pair exists)."""
    f = folds_at(regime, B)
    G = B * f["E"].to_numpy()
    s = f["zm"].to_numpy()
    ok, tip, dry = exact.shape_admissibility(regime, G, s, allow_tensile=allow_tensile)
    d2, q = f["d2p"].to_numpy(), f["q"].to_numpy()
    return pd.DataFrame({
        "B": float(B), "E": f["E"], "zm": s, "zc": 0.0, "regime": regime, "admissible": ok,
        "stability_change": d2 != 0, "stable_branch": np.where(d2 > 0, "upper", "lower"),
        "pair_side": np.where(q * d2 > 0, "E<E_fold", "E>E_fold"), **tip, "dry_positive": dry,
        "residual_p": f["residual_p"], "residual_dp": f["residual_dp"]})[FOLD_COLUMNS]


# ----------------------------------------------------------------------------- III

def _III_image(c, s):
    """(E, B) of the regime III equilibrium at (zc, zm) = (c, s): G = 360/p, B = (1-c)^2 p/u."""
    p, u = npoly.polyval2d(c, s, exact._P), npoly.polyval2d(c, s, exact._U)
    with np.errstate(divide="ignore", invalid="ignore"):
        B = (1.0 - c) ** 2 * p / u
        return 360.0 / p / B, B


def fold_curve_III(zc):
    """The regime III fold curve F2(zc, zm) = 0 at each zc: every root zm of the quartic in (zc, 1) with
    p, u > 0, as a DataFrame (zc, zm, E, B, branch), branch 0 for the largest zm. The curve has two
    branches over 0 < zc < 0.03 that join at a turning point in zc: one from zc = 0 (the II/III edge, B =
    617) and one hugging zm = zc (wet length ~ zc^2, B -> infinity)."""
    rows = []
    for c in np.atleast_1d(np.asarray(zc, float)):
        roots = _real_roots_in(npoly.polyval(c, _F2), c, 1.0)
        E, B = _III_image(np.full(len(roots), c), roots)
        good = np.isfinite(B) & (B > 0) & (E > 0)
        for k, (s, e, b) in enumerate(zip(roots[good][::-1], E[good][::-1], B[good][::-1])):
            rows.append((c, s, e, b, k))
    return pd.DataFrame(rows, columns=["zc", "zm", "E", "B", "branch"])


def III_fold_start():
    """The end of the regime III fold curve at zc = 0 (the II/III edge), where its B is lowest:
    F2(0, s) = s (120 s^3 - 300 s^2 + 200 s - 18) = 0. Returns dict zm, E, B."""
    s = _real_roots_in(npoly.polyval(0.0, _F2), 0.0, 1.0)
    E, B = _III_image(np.zeros(len(s)), s)
    keep = np.isfinite(B) & (B > 0)
    if keep.sum() != 1:
        raise ValueError("expected one regime III fold root at zc = 0")
    return {"zm": float(s[keep][0]), "E": float(E[keep][0]), "B": float(B[keep][0])}


def folds_III_at(B, n_zc=4001):
    """Folds of regime III at Bond number B: on each branch of fold_curve_III sampled on n_zc points of
    zc in [0, 0.1), the zc where its B crosses B, solved by brentq on B(zc) (zm from F2 = 0, exact to the
    quartic's root). A crossing within one sample of the branches' turning point in zc can be missed.
    Returns DataFrame zc, zm, E."""
    curve = fold_curve_III(np.linspace(0.0, 0.1, n_zc, endpoint=False))
    rows = []
    for k, branch in curve.groupby("branch"):
        c, b = branch["zc"].to_numpy(), branch["B"].to_numpy()
        def f(x, k=k):
            on = fold_curve_III([x])
            return on.loc[on["branch"] == k, "B"].iloc[0] - B
        for i in np.flatnonzero(np.sign(b[:-1] - B) != np.sign(b[1:] - B)):
            x = brentq(f, c[i], c[i + 1], xtol=1e-15, rtol=1e-15)
            on = fold_curve_III([x])
            on = on[on["branch"] == k].iloc[0]
            rows.append({"zc": x, "zm": on.zm, "E": on.E})
    return pd.DataFrame(rows, columns=["zc", "zm", "E"])


# ----------------------------------------------------------------------------- the fold table

def fold_table(B_values, *, allow_tensile=False):
    """Every fold of regimes I, II and III at each Bond number of B_values (FOLD_COLUMNS, sorted by B,
    regime, E). III rows only where B is above the start of its fold curve."""
    parts = []
    b3 = III_fold_start()["B"]
    for B in np.asarray(B_values, float):
        for regime in ("I", "II"):
            parts.append(fold_rows(regime, B, allow_tensile=allow_tensile))
        if B >= b3:
            f = folds_III_at(B)
            if len(f):
                G = B * f["E"].to_numpy()
                ok, tip, dry = exact.shape_admissibility("III", G, f["zm"].to_numpy(), f["zc"].to_numpy())
                parts.append(pd.DataFrame({"B": B, "E": f["E"], "zm": f["zm"], "zc": f["zc"], "regime": "III",
                                           "admissible": ok, "stability_change": True, "stable_branch": "",
                                           "pair_side": "", **tip, "dry_positive": dry,
                                           "residual_p": np.nan, "residual_dp": np.nan})[FOLD_COLUMNS])
    out = pd.concat([p for p in parts if len(p)], ignore_index=True)
    return out.sort_values(["B", "regime", "E"], kind="stable").reset_index(drop=True)


# ----------------------------------------------------------------------------- I + I + II coexistence

COEXISTENCE = {"I": 2, "II": 1}
"""The I + I + II coexistence of the README: at least two admissible I branches and one admissible II."""


def events_at(B, E_range):
    """The E (inside E_range) at which the admissible branch set of I or II can change at Bond number B:
    every fold of I and II and every lower-end edge (EDGES), as a sorted DataFrame (E, kind)."""
    rows = []
    for regime in ("I", "II"):
        for E in folds_at(regime, B)["E"]:
            rows.append((E, f"fold_{regime}"))
    for kind in EDGES:
        for E in edges_at(kind, B)[1]:
            rows.append((E, f"edge_{kind}"))
    rows.sort()
    merged = []
    for E, kind in rows:  # the H(0) = 0 edge of I is the tip-force edge of II: one event, both names
        if merged and abs(E - merged[-1][0]) <= 1e-12 * E:
            merged[-1][1] = "+".join(sorted(merged[-1][1].split("+") + [kind]))
        else:
            merged.append([E, kind])
    ev = pd.DataFrame(merged, columns=["E", "kind"])
    return ev[(ev["E"] > E_range[0]) & (ev["E"] < E_range[1])].reset_index(drop=True)


def _counts(E, B, allow_tensile):
    br = exact.branches_I_II(np.asarray(E, float), np.asarray(B, float), allow_tensile=allow_tensile)
    return {r: np.bincount(br.point[br.regime == r], minlength=len(E)) for r in ("I", "II")}


def coexistence_at(B, E_range=(0.1, 1000.0), *, allow_tensile=False, need=COEXISTENCE):
    """The E intervals of I + I + II coexistence at Bond number B: between consecutive events (events_at)
    the branch set is constant (p(0) = -1 and p(1) = B - 1 > 0 for B > 1 in I and II, so roots enter or
    leave (0, 1) only at folds); it is read by the exact enumeration at each midpoint. Returns DataFrame
    (B, E_lo, E_hi, lo_edge, hi_edge), an edge naming the event kind that bounds the interval."""
    ev = events_at(B, E_range)
    E = np.concatenate([[E_range[0]], ev["E"].to_numpy(), [E_range[1]]])
    kinds = ["E_range"] + ev["kind"].tolist() + ["E_range"]
    mid = np.sqrt(E[:-1] * E[1:])
    counts = _counts(mid, np.full(len(mid), float(B)), allow_tensile)
    inside = np.ones(len(mid), dtype=bool)
    for regime, n in need.items():
        inside &= counts[regime] >= n
    rows = []
    k = 0
    while k < len(mid):
        if inside[k]:
            j = k
            while j + 1 < len(mid) and inside[j + 1]:
                j += 1
            rows.append((float(B), E[k], E[j + 1], kinds[k], kinds[j + 1]))
            k = j + 1
        else:
            k += 1
    return pd.DataFrame(rows, columns=["B", "E_lo", "E_hi", "lo_edge", "hi_edge"])


def _edge_E(kind, B, near):
    """The E of the event ``kind`` at B nearest ``near``."""
    kind = kind.split("+")[0]
    if kind.startswith("fold_"):
        E = folds_at(kind[5:], B)["E"].to_numpy()
    else:
        E = edges_at(kind[5:], B)[1]
    return E[nearest_in_log(E, near)]


def lowest_coexistence_B(B_bracket, E_range=(0.1, 1000.0), *, allow_tensile=False, xtol=1e-12):
    """The lowest B of I + I + II coexistence, in B_bracket = (B_lo, B_hi) with none at B_lo and some at
    B_hi: bisected on whether coexistence_at is empty (to xtol), then solved as the B where its two
    bounding curves meet (brentq on the difference of their E). Returns dict B_bisected, B, E, lo_edge,
    hi_edge."""
    lo, hi = map(float, B_bracket)
    if len(coexistence_at(lo, E_range, allow_tensile=allow_tensile)) or not len(
            coexistence_at(hi, E_range, allow_tensile=allow_tensile)):
        raise ValueError(f"B_bracket {B_bracket} does not bracket the lowest B of I + I + II coexistence")
    while hi - lo > xtol * hi:
        mid = 0.5 * (lo + hi)
        if len(coexistence_at(mid, E_range, allow_tensile=allow_tensile)):
            hi = mid
        else:
            lo = mid
    row = coexistence_at(hi, E_range, allow_tensile=allow_tensile).iloc[0]
    near = 0.5 * (row.E_lo + row.E_hi)
    gap = lambda b: _edge_E(row.hi_edge, b, near) - _edge_E(row.lo_edge, b, near)  # noqa: E731
    span = 1e-6 * hi
    B = brentq(gap, lo - span, hi + span, xtol=1e-15, rtol=1e-15) if gap(lo - span) * gap(hi + span) < 0 else hi
    return {"B_bisected": hi, "B": B, "E": _edge_E(row.lo_edge, B, near), "lo_edge": row.lo_edge,
            "hi_edge": row.hi_edge}


def coexistence_boundary(B_values, E_range=(0.1, 1000.0), *, allow_tensile=False):
    """coexistence_at at each B of B_values, concatenated (B, E_lo, E_hi, lo_edge, hi_edge)."""
    parts = [coexistence_at(B, E_range, allow_tensile=allow_tensile) for B in np.asarray(B_values, float)]
    return pd.concat(parts, ignore_index=True)


# ----------------------------------------------------------------------------- curves and special points

CURVE_COLUMNS = ["curve", "regime", "segment", "zm", "zc", "E", "B", "admissible"]


def _segments(ok):
    """Index of the contiguous run of True each True entry belongs to."""
    starts = np.flatnonzero(ok & ~np.concatenate([[False], ok[:-1]]))
    seg = np.cumsum(ok & ~np.concatenate([[False], ok[:-1]])) - 1
    return np.where(ok, seg, -1), len(starts)


def curves(B_range=(1.0, 10.0), n=4001, *, allow_tensile=False):
    """The fold curves of I and II and the lower-end edges, sampled in zm on n points of (0, 1), inside
    B_range (CURVE_COLUMNS; segment numbers the contiguous pieces of one curve; admissible is the model.md
    table at the fold shape, True on an edge)."""
    s = np.linspace(0.0, 1.0, n + 2)[1:-1]
    parts = []
    for regime in ("I", "II"):
        E, B = fold_curve(regime, s)
        inside = np.isfinite(B) & (B >= B_range[0]) & (B <= B_range[1])
        seg, _ = _segments(inside)
        ok, _, _ = exact.shape_admissibility(regime, B[inside] * E[inside], s[inside], allow_tensile=allow_tensile)
        parts.append(pd.DataFrame({"curve": f"fold_{regime}", "regime": regime, "segment": seg[inside],
                                   "zm": s[inside], "zc": 0.0, "E": E[inside], "B": B[inside], "admissible": ok}))
    for kind, (regime, _) in EDGES.items():
        E, B = edge_curve(kind, s)
        inside = np.isfinite(B) & (B >= B_range[0]) & (B <= B_range[1])
        seg, _ = _segments(inside)
        parts.append(pd.DataFrame({"curve": f"edge_{kind}", "regime": regime, "segment": seg[inside],
                                   "zm": s[inside], "zc": 0.0, "E": E[inside], "B": B[inside], "admissible": True}))
    return pd.concat(parts, ignore_index=True)[CURVE_COLUMNS]


POINT_COLUMNS = ["kind", "regime", "zm", "zc", "E", "B", "admissible", "description"]


def special_points(coexistence_bracket=(6.72, 6.8), E_range=(0.1, 1000.0), *, allow_tensile=False):
    """The cusps of the I and II fold curves (with the admissibility of the cusp shape), the start of the
    regime III fold curve at zc = 0, and the lowest B of I + I + II coexistence (POINT_COLUMNS)."""
    rows = []
    for regime in ("I", "II"):
        for _, c in cusps(regime).iterrows():
            ok, _, _ = exact.shape_admissibility(regime, c.B * c.E, c.zm, allow_tensile=allow_tensile)
            rows.append(("cusp", regime, c.zm, 0.0, c.E, c.B, bool(ok[0]),
                         f"cusp of the regime {regime} fold curve: its two fold branches begin here"))
    start = III_fold_start()
    ok, _, _ = exact.shape_admissibility("III", start["B"] * start["E"], start["zm"], 0.0)
    rows.append(("fold_start", "III", start["zm"], 0.0, start["E"], start["B"], bool(ok[0]),
                 "end of the regime III fold curve at zc = 0, its lowest B"))
    low = lowest_coexistence_B(coexistence_bracket, E_range, allow_tensile=allow_tensile)
    rows.append(("coexistence_lowest_B", "I+I+II", np.nan, np.nan, low["E"], low["B"], True,
                 f"lowest B of I + I + II coexistence: {low['lo_edge']} meets {low['hi_edge']} "
                 f"(bisected: {low['B_bisected']:.12g})"))
    return pd.DataFrame(rows, columns=POINT_COLUMNS)
