"""Exact static equilibria of elastocapillary rise by polynomial reduction (model.md section 2).

Wet region 0 < Z < s (s = Zm): H'''' = -G Z with G = B E; dry region s < Z <= 1: H'''' = 0, H(1) = 1,
H'(1) = 0; continuity of H..H''' at s (the two matching conditions of the paper's Table 1); Laplace with
theta = 0: H''''(s) = -E / H(s), i.e. B s H(s) = 1. The polynomials below are re-derived symbolically by
:mod:`elastocap.statics.derivation` (tests compare them term by term).

Regimes and their reduction:
  I    H = a0 + a1 Z - G Z^5/120; a0, a1 polynomials in (s, G); equilibrium: a degree-6 polynomial in s.
  II   H = a1 Z + a3 Z^3/6 - G Z^5/120; equilibrium: a degree-9 polynomial in s. Tip contact force
       H'''(0) = a3 (a point load on the sheet, positive = pushing the sheets apart, i.e. compressive).
  III  contact 0 <= Z <= c (c = Zc), H = H' = H'' = 0 at c; in the wet region, with X = Z - c,
       H = f X^3/6 - G c X^4/24 - G X^5/120 where f = H'''(c+) - H'''(c-) = H'''(c+) is the edge force:
       the jump in shear at the edge of the flat, moment-free contact zone, a point load on the sheet,
       positive when the other sheet pushes it outward (compressive). The distributed contact pressure in
       the zone is minus the liquid pressure there, G Z >= 0, also compressive. With f = G [K/(1-c)^2 - c^2/2]
       from the slope matching, the two equations in (c, s) are
           P1 = G p(c, s) - 360 = 0,   P2 = 360 [B s G W(c, s) - (1-c)^2] = B G u(c, s) - 360 (1-c)^2 = 0,
       with (1-c)^2 H(s) = G W (derivation.regime_III).
       Because H / X^3 = f/6 - G c X/24 - G X^2/120 decreases in X, H > 0 on (c, s] iff f > 0: a tensile
       edge force is never admissible, so allow_tensile does not change regime III.

Admissibility (model.md table): 0 < s < 1; I: H(0) > 0 (H'' = -G Z^3/6 < 0, so H is concave and its
minimum on [0, s] is at an end); II: H'(0) >= 0 and H'''(0) >= 0 (H/Z is concave in Z^2, so H > 0 on (0, s]
iff H'(0) >= 0); III: 0 < c < s, f > 0; all: the dry cubic on (s, 1] stays positive.

Filled: the meniscus at the clamp, s = 1, the dry region vanishes and H(1) = 1, so the quasi-static
suction-minus-head there is R(1) = 1 - B, independent of E. The liquid fills the gap when B <= 1 and the
sheets have an admissible shape with the wet region 0 < Z < 1 (checked in I, II, III at s = 1); every such
shape is reported as a branch with regime "filled" (its shape regime in ``shape_regime``), zm = 1.

Stability (model.md): with the meniscus held at s and the sheets in the same regime under the hydrostatic
load alone, R(s) = 1 - B s H(s); an equilibrium is stable when dR/ds < 0. In III the contact edge follows
P1 at fixed G, dc/ds = -p_s / p_c. A filled branch is stable when R(1) > 0, or R(1) = 0 and dR/ds(1-) < 0.

Root finding, vectorised over the points (no Python loop over points):
  I, II  :func:`elastocap.statics.roots.bracketed_roots_in`: sign changes of the polynomial on a grid of s,
         every cell where its derivative changes sign split at the interior extremum, then bisection and
         Newton inside each bracket.
  III    P1 and P2 give the explicit map (c, s) -> (G, B) = (360/p, (1-c)^2 p/u), u = 360 s W. It is
         tabulated once on a triangle mesh of the (c, s) domain (with a margin), every point (log G, log B)
         is located in every image triangle containing it (folds give several;
         :func:`elastocap.statics.triangles.points_in_triangles`), and each hit is polished by Newton on
         (P1, P2). Two roots closer than the mesh spacing near a fold can be merged or missed.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
from numpy.polynomial import polynomial as npoly

from .roots import DEDUP_TOL, RESIDUAL_TOL, bracketed_roots_in, companion_roots_in, horner
from .triangles import points_in_triangles

# (denominator, {powers: integer numerator}); variables in the order given in the comment.
TABLES = {
    # (s, G)
    "I_a0": (30, {(0, 0): 30, (2, 1): -5, (3, 1): 5, (5, 1): -1}),
    "I_a1": (24, {(2, 1): 6, (3, 1): -8, (4, 1): 3}),
    "II_a1": (120, {(0, 0): 180, (3, 1): -10, (4, 1): 15, (5, 1): -6}),
    "II_a3": (10, {(0, 0): -30, (2, 1): 5, (3, 1): -5, (5, 1): 1}),
    # (s, G, B): B s H(s) - 1
    "I_eq": (12, {(0, 0, 0): -12, (1, 0, 1): 12, (3, 1, 1): -2, (4, 1, 1): 5, (5, 1, 1): -4,
                  (6, 1, 1): 1}),
    "II_eq": (60, {(0, 0, 0): -60, (2, 0, 1): 90, (4, 0, 1): -30, (5, 1, 1): -5, (6, 1, 1): 12,
                   (7, 1, 1): -8, (9, 1, 1): 1}),
    # (c, s): A (1-c)^2 = G K
    "III_K": (12, {(0, 2): 6, (0, 3): -8, (0, 4): 3, (3, 0): -4, (4, 0): 3}),
    # (c, s, G)
    "III_P1": (1, {(0, 0, 0): -360, (0, 3, 1): 20, (0, 4, 1): -30, (0, 5, 1): 12, (1, 2, 1): -30,
                   (1, 3, 1): 40, (1, 4, 1): -15, (3, 0, 1): 10, (4, 0, 1): -10, (5, 0, 1): 3}),
    # (c, s, G, B)
    "III_P2": (1, {(0, 0, 0, 0): -360, (0, 6, 1, 1): 27, (0, 7, 1, 1): -40, (0, 8, 1, 1): 15,
                   (1, 0, 0, 0): 720, (1, 5, 1, 1): -90, (1, 6, 1, 1): 126, (1, 7, 1, 1): -45,
                   (2, 0, 0, 0): -360, (2, 4, 1, 1): 90, (2, 5, 1, 1): -120, (2, 6, 1, 1): 42,
                   (3, 4, 1, 1): 20, (3, 5, 1, 1): -15, (4, 2, 1, 1): -45, (4, 4, 1, 1): 15,
                   (5, 1, 1, 1): 18, (5, 2, 1, 1): 30, (5, 3, 1, 1): -15, (6, 1, 1, 1): -16,
                   (7, 1, 1, 1): 3}),
}


def dense_table(name):
    """The hard-coded polynomial ``name`` as (integer numerator array indexed by powers, denominator)."""
    den, terms = TABLES[name]
    shape = [max(k[i] for k in terms) + 1 for i in range(len(next(iter(terms))))]
    out = np.zeros(shape, dtype=np.int64)
    for k, v in terms.items():
        out[k] = v
    return out, den


def _float(name):
    num, den = dense_table(name)
    return num / den


_I_A0, _I_A1, _II_A1, _II_A3 = (_float(n) for n in ("I_a0", "I_a1", "II_a1", "II_a3"))
_I_EQ, _II_EQ, _III_K = _float("I_eq"), _float("II_eq"), _float("III_K")
_P = _float("III_P1")[:, :, 1]            # p(c, s): P1 = G p - 360
_U = _float("III_P2")[:, :, 1, 1]         # u(c, s) = 360 s W: P2 = B G u - 360 (1-c)^2
_P_C, _P_S = npoly.polyder(_P, axis=0), npoly.polyder(_P, axis=1)
_U_C, _U_S = npoly.polyder(_U, axis=0), npoly.polyder(_U, axis=1)

_S_MAX = 1.0 - 1e-9   # an equilibrium needs s < 1; a root closer to the clamp is the filled state


@dataclass
class Branches:
    """One entry per admissible equilibrium branch (flat arrays of equal length).

    point indexes the inputs; regime is "I", "II", "III" or "filled" (shape_regime then says which
    regime's shape fills the sheet); zc is 0 except in III; h_tip = H(0) in I (0 otherwise); tip_force is
    H'''(0) in II, the edge force H'''(Zc+) in III, 0 in I (positive = compressive); slope_tip = H'(0) in
    II; dR_ds the stability slope; residual = |1 - B zm H(zm)| from the closed-form profile (for filled
    branches the clamp residual |H(1) - 1|).
    """

    point: np.ndarray
    E: np.ndarray
    B: np.ndarray
    regime: np.ndarray
    zm: np.ndarray
    zc: np.ndarray
    h_tip: np.ndarray
    tip_force: np.ndarray
    slope_tip: np.ndarray
    dR_ds: np.ndarray
    stable: np.ndarray
    residual: np.ndarray
    shape_regime: np.ndarray

    def __len__(self):
        return len(self.point)

    def take(self, idx):
        return Branches(**{f.name: getattr(self, f.name)[idx] for f in fields(self)})

    @staticmethod
    def concatenate(parts):
        return Branches(**{f.name: np.concatenate([getattr(p, f.name) for p in parts])
                           for f in fields(Branches)})

    def as_dict(self):
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _poly_s_coefficients(table, G, B):
    """Coefficients (ascending in s) of a (s, G, B) table at each point: shape (n, deg + 1)."""
    ng, nb = table.shape[1], table.shape[2]
    Gp = G[:, None] ** np.arange(ng)
    Bp = B[:, None] ** np.arange(nb)
    return np.einsum("ijk,nj,nk->ni", table, Gp, Bp)


# ----------------------------------------------------------------------------- shapes in closed form

def _wet_local(regime, G, s, c=None):
    """Wet-region coefficients in X = Z - z0 (ascending, degree 5) and z0, for the shape at meniscus s.

    I, II: z0 = 0 and the constants solve the matching conditions at s; III: z0 = c and f from K.
    """
    G, s = np.broadcast_arrays(np.asarray(G, dtype=float), np.asarray(s, dtype=float))
    out = np.zeros(G.shape + (6,))
    out[..., 5] = -G / 120.0
    if regime == "I":
        out[..., 0] = npoly.polyval2d(s, G, _I_A0)
        out[..., 1] = npoly.polyval2d(s, G, _I_A1)
        z0 = np.zeros_like(out[..., 0])
    elif regime == "II":
        out[..., 1] = npoly.polyval2d(s, G, _II_A1)
        out[..., 3] = npoly.polyval2d(s, G, _II_A3) / 6.0
        z0 = np.zeros_like(out[..., 0])
    elif regime == "III":
        c = np.broadcast_to(np.asarray(c, dtype=float), G.shape)
        out[..., 3] = edge_force(G, c, s) / 6.0
        out[..., 4] = -G * c / 24.0
        z0 = c + np.zeros_like(out[..., 0])
    else:
        raise ValueError(f"unknown regime {regime!r}")
    return out, z0


def edge_force(G, c, s):
    """Regime III edge force f = H'''(Zc+) = G [K(c, s)/(1-c)^2 - c^2/2] (compressive when positive)."""
    return G * (npoly.polyval2d(c, s, _III_K) / (1.0 - c) ** 2 - c**2 / 2.0)


def _eval_local(coefs, X, order=0):
    for _ in range(order):
        coefs = coefs[..., 1:] * np.arange(1, coefs.shape[-1])
    return horner(np.moveaxis(coefs, -1, 0), X)[0]


def _dry_positive(h, m, q, s):
    """The dry cubic H = 1 + c2 (Z-1)^2/2 + c3 (Z-1)^3/6 (c3 = H'''(s), c2 = H''(s) - c3 (s-1)) is > 0
    on [s, 1] given H(s) = h > 0; its interior critical point is Z* = 1 - 2 c2/c3, H(Z*) = 1 + 2 c2^3/(3 c3^2).
    """
    c3 = q
    c2 = m - q * (s - 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        zstar = 1.0 - 2.0 * c2 / c3
        hstar = 1.0 + 2.0 * c2**3 / (3.0 * c3**2)
    interior = (c3 != 0) & (zstar > s) & (zstar < 1.0)
    return (h > 0) & ~(interior & (hstar <= 0))


def _at_meniscus(regime, G, s, c=None):
    coefs, z0 = _wet_local(regime, G, s, c)
    X = s - z0
    return coefs, [_eval_local(coefs, X, k) for k in range(4)]


# ----------------------------------------------------------------------------- regimes I and II

def _regime_I_II(regime, E, B, allow_tensile):
    G = B * E
    table = _I_EQ if regime == "I" else _II_EQ
    coefs = _poly_s_coefficients(table, G, B)
    point, s = bracketed_roots_in(coefs, 0.0, _S_MAX)
    Gp, Bp = G[point], B[point]
    _, (h, dh, m, q) = _at_meniscus(regime, Gp, s)
    wet, _ = _wet_local(regime, Gp, s)
    ok = _dry_positive(h, m, q, s)
    if regime == "I":
        h_tip, tip_force, slope = wet[:, 0], np.zeros_like(s), np.zeros_like(s)
        ok &= h_tip > 0
    else:
        h_tip, tip_force, slope = np.zeros_like(s), 6.0 * wet[:, 3], wet[:, 1]
        ok &= slope >= 0
        if not allow_tensile:
            ok &= tip_force >= 0
    _, der = horner(coefs[point].T, s)
    dR = -der
    return _make(point[ok], E, B, regime, s[ok], np.zeros(ok.sum()), h_tip[ok], tip_force[ok],
                 slope[ok], dR[ok], dR[ok] < 0, np.abs(1.0 - Bp * s * h)[ok], regime)


def _make(point, E, B, regime, zm, zc, h_tip, tip_force, slope, dR, stable, residual, shape_regime):
    n = len(point)
    return Branches(point=point.astype(np.int64), E=E[point], B=B[point],
                    regime=np.full(n, regime, dtype="<U6"), zm=zm, zc=zc, h_tip=h_tip,
                    tip_force=tip_force, slope_tip=slope, dR_ds=dR, stable=np.asarray(stable, bool),
                    residual=residual, shape_regime=np.full(n, shape_regime, dtype="<U6"))


# ----------------------------------------------------------------------------- regime III

def _phi_and_slope(G, B, c, s):
    """Phi = B s H(s) on the III shape at (c, s), and dR/ds = -dPhi/ds along P1 at fixed G."""
    u = npoly.polyval2d(c, s, _U)
    uc, us = npoly.polyval2d(c, s, _U_C), npoly.polyval2d(c, s, _U_S)
    pc, ps = npoly.polyval2d(c, s, _P_C), npoly.polyval2d(c, s, _P_S)
    one_c = 1.0 - c
    phi = B * G * u / (360.0 * one_c**2)
    phi_s = B * G * us / (360.0 * one_c**2)
    phi_c = B * G * (uc / one_c**2 + 2.0 * u / one_c**3) / 360.0
    with np.errstate(divide="ignore", invalid="ignore"):
        dc_ds = -ps / pc
        dR = -(phi_s + phi_c * dc_ds)
    return phi, dR


def _mesh(d_min, nd, nc, margin=0.03):
    """Nodes (c, s) and triangles of a mesh covering 0 < c < s < 1 with a margin on every side.

    The wet length d = s - c is graded geometrically from d_min (G ~ 1/d^2 there), c is uniform; the
    margin (c < 0, s > 1) lets roots on or near the edges of the domain fall inside a triangle, the exact
    admissibility test being applied after the polish.
    """
    d = np.geomspace(d_min, 1.0 + margin, nd)
    c = np.linspace(-margin, 1.0, nc)
    dd, cc = np.meshgrid(d, c, indexing="ij")
    s = cc + dd
    idx = np.arange(nd * nc).reshape(nd, nc)
    a, b_, c_, d_ = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel()
    tris = np.concatenate([np.stack([a, b_, d_], 1), np.stack([a, d_, c_], 1)])
    keep = np.all(s.ravel()[tris] <= 1.0 + 2 * margin, axis=1)
    return cc.ravel(), s.ravel(), tris[keep]


def _image(c, s):
    """(log G, log B) of the regime III equilibrium at (c, s): G = 360/p, B = (1-c)^2 p / u."""
    p = npoly.polyval2d(c, s, _P)
    u = npoly.polyval2d(c, s, _U)
    valid = (p > 0) & (u > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.where(valid, np.log(360.0 / p), np.nan)
        y = np.where(valid, np.log((1.0 - c) ** 2 * p / u), np.nan)
    return x, y


def _newton_III(G, B, c, s, iterations=30):
    """Newton on (P1, P2)/360 in (c, s); returns polished (c, s) and the residual of each equation
    relative to the sum of the magnitudes of its terms (the scale of its rounding error)."""
    c, s = c.copy(), s.copy()
    active = np.arange(len(c))
    for _ in range(iterations):
        if len(active) == 0:
            break
        ca, sa, Ga, Ba = c[active], s[active], G[active], B[active]
        p = npoly.polyval2d(ca, sa, _P)
        pc, ps = npoly.polyval2d(ca, sa, _P_C), npoly.polyval2d(ca, sa, _P_S)
        u = npoly.polyval2d(ca, sa, _U)
        uc, us = npoly.polyval2d(ca, sa, _U_C), npoly.polyval2d(ca, sa, _U_S)
        f1 = Ga * p / 360.0 - 1.0
        f2 = Ba * Ga * u / 360.0 - (1.0 - ca) ** 2
        j11, j12 = Ga * pc / 360.0, Ga * ps / 360.0
        j21 = Ba * Ga * uc / 360.0 + 2.0 * (1.0 - ca)
        j22 = Ba * Ga * us / 360.0
        det = j11 * j22 - j12 * j21
        with np.errstate(divide="ignore", invalid="ignore"):
            dc = (f1 * j22 - f2 * j12) / det
            ds = (j11 * f2 - j21 * f1) / det
        good = np.isfinite(dc) & np.isfinite(ds)
        dc = np.where(good, np.clip(dc, -0.05, 0.05), 0.0)
        ds = np.where(good, np.clip(ds, -0.05, 0.05), 0.0)
        c[active] = ca - dc
        s[active] = sa - ds
        active = active[good & (np.abs(dc) + np.abs(ds) > 1e-15)]
    p = npoly.polyval2d(c, s, _P)
    u = npoly.polyval2d(c, s, _U)
    ac, as_ = np.abs(c), np.abs(s)
    scale1 = G * npoly.polyval2d(ac, as_, np.abs(_P)) / 360.0 + 1.0
    scale2 = B * G * npoly.polyval2d(ac, as_, np.abs(_U)) / 360.0 + (1.0 + ac) ** 2
    res = np.maximum(np.abs(G * p / 360.0 - 1.0) / scale1,
                     np.abs(B * G * u / 360.0 - (1.0 - c) ** 2) / scale2)
    return c, s, res


def _regime_III_candidates(E, B, mesh_size=(200, 200)):
    G = B * E
    d_min = min(0.05, 0.5 * np.sqrt(81.0 / max(G.max(), 1.0)))
    nc, ns, tris = _mesh(d_min, *mesh_size)
    x, y = _image(nc, ns)
    tri_xy = np.stack([x[tris], y[tris]], axis=-1)
    good = np.all(np.isfinite(tri_xy), axis=(1, 2))
    tris, tri_xy = tris[good], tri_xy[good]
    t, q = points_in_triangles(tri_xy, np.log(G), np.log(B))
    c0 = nc[tris[t]].mean(1)
    s0 = ns[tris[t]].mean(1)
    c, s, res = _newton_III(G[q], B[q], c0, s0)
    ok = (res < RESIDUAL_TOL) & (c > 0) & (c < s) & (s < _S_MAX)
    q, c, s = q[ok], c[ok], s[ok]
    order = np.lexsort((s, c, q))
    q, c, s = q[order], c[order], s[order]
    dup = np.zeros(len(q), dtype=bool)
    dup[1:] = (q[1:] == q[:-1]) & (np.abs(np.diff(c)) + np.abs(np.diff(s)) < DEDUP_TOL)
    return q[~dup], c[~dup], s[~dup]


def _regime_III(E, B, mesh_size=(200, 200)):
    point, c, s = _regime_III_candidates(E, B, mesh_size)
    Gp, Bp = (B * E)[point], B[point]
    _, (h, dh, m, q) = _at_meniscus("III", Gp, s, c)
    f = edge_force(Gp, c, s)
    ok = (f > 0) & _dry_positive(h, m, q, s)
    _, dR = _phi_and_slope(Gp, Bp, c, s)
    return _make(point[ok], E, B, "III", s[ok], c[ok], np.zeros(ok.sum()), f[ok], np.zeros(ok.sum()),
                 dR[ok], (dR < 0)[ok], np.abs(1.0 - Bp * s * h)[ok], "III")


# ----------------------------------------------------------------------------- filled

def _filled(E, B, allow_tensile):
    sel = np.nonzero(B <= 1.0)[0]
    parts = []
    if len(sel) == 0:
        return parts
    G = (B * E)[sel]
    one = np.ones(len(sel))
    r = 1.0 - B[sel]
    for regime in ("I", "II"):
        wet, _ = _wet_local(regime, G, one)
        h1 = _eval_local(wet, one)
        if regime == "I":
            ok = wet[:, 0] > 0
            h_tip, force, slope = wet[:, 0], 0 * one, 0 * one
        else:
            ok = wet[:, 1] >= 0
            if not allow_tensile:
                ok &= wet[:, 3] >= 0
            h_tip, force, slope = 0 * one, 6.0 * wet[:, 3], wet[:, 1]
        table = _I_EQ if regime == "I" else _II_EQ
        _, der = horner(_poly_s_coefficients(table, G, B[sel]).T, one)
        dR = -der
        stable = (r > 0) | ((r == 0) & (dR < 0))
        parts.append(_make(sel[ok], E, B, "filled", one[ok], 0 * one[ok], h_tip[ok], force[ok], slope[ok],
                           dR[ok], stable[ok], np.abs(h1 - 1.0)[ok], regime))
    # III at s = 1: P1(c, 1) = G p(c, 1) - 360 is a quintic in c.
    pc1 = _P.sum(axis=1)
    coefs = G[:, None] * pc1[None, :]
    coefs[:, 0] -= 360.0
    row, c = companion_roots_in(coefs, 0.0, 1.0)
    Gr, Br = G[row], B[sel][row]
    f = edge_force(Gr, c, np.ones_like(c))
    _, dR = _phi_and_slope(Gr, Br, c, np.ones_like(c))
    wet, z0 = _wet_local("III", Gr, np.ones_like(c), c)
    h1 = _eval_local(wet, 1.0 - c)
    rr = 1.0 - Br
    ok = f > 0
    stable = (rr > 0) | ((rr == 0) & (dR < 0))
    parts.append(_make(sel[row][ok], E, B, "filled", np.ones(ok.sum()), c[ok], 0 * c[ok], f[ok],
                       0 * c[ok], dR[ok], stable[ok], np.abs(h1 - 1.0)[ok], "III"))
    return parts


# ----------------------------------------------------------------------------- public API

def enumerate_equilibria(E, B, *, allow_tensile=False, mesh_size=(200, 200)) -> Branches:
    """Every admissible static equilibrium (regimes I, II, III and filled) at each (E, B) point.

    E, B: 1-D arrays of equal length (E > 0, B > 0). allow_tensile=True drops the sign condition on the
    tip contact force of regime II (regime III is unaffected, see the module docstring). mesh_size is the
    (wet length, contact fraction) resolution of the simplicial sweep that brackets the regime III roots
    before Newton polish. Points with no admissible equilibrium contribute no branch. Output sorted by
    point, then regime, then zm.
    """
    E = np.atleast_1d(np.asarray(E, dtype=float))
    B = np.atleast_1d(np.asarray(B, dtype=float))
    if E.shape != B.shape or E.ndim != 1:
        raise ValueError("E and B must be 1-D arrays of equal length")
    if np.any(~np.isfinite(E) | ~np.isfinite(B) | (E <= 0) | (B <= 0)):
        raise ValueError("E and B must be positive and finite")
    parts = [_regime_I_II("I", E, B, allow_tensile), _regime_I_II("II", E, B, allow_tensile),
             _regime_III(E, B, mesh_size)] + _filled(E, B, allow_tensile)
    out = Branches.concatenate(parts)
    rank = np.searchsorted(np.array(["I", "II", "III", "filled"]), out.regime)
    return out.take(np.lexsort((out.zm, rank, out.point)))


def map_from_branches(n_points, branches: Branches) -> dict:
    """Per-point summary: has_I, has_II, has_III, filled (bool), n_branches, n_stable (int)."""
    out = {}
    for key, regime in (("has_I", "I"), ("has_II", "II"), ("has_III", "III"), ("filled", "filled")):
        out[key] = np.bincount(branches.point[branches.regime == regime], minlength=n_points) > 0
    out["n_branches"] = np.bincount(branches.point, minlength=n_points)
    out["n_stable"] = np.bincount(branches.point[branches.stable], minlength=n_points)
    return out


def profile(regime, E, B, zm, zc, Z, order=0):
    """H (or its derivative of the given order, 0..4) at Z for the exact shape with meniscus zm.

    Wet part: the quintic of the regime (zero on the contact zone Z < zc in III, the wet-side limit at
    Z = zc); dry part: the cubic
    1 + c2 (Z-1)^2/2 + c3 (Z-1)^3/6 fixed by continuity at zm and the clamp. Valid for any zm in (0, 1]
    (the equilibrium or the quasi-static shape used by the stability test).
    """
    G = B * E
    Z = np.asarray(Z, dtype=float)
    coefs, (h, dh, m, q) = _at_meniscus(regime, G, zm, zc)
    wet = _eval_local(coefs, Z - (zc if regime == "III" else 0.0), order)
    c3 = q
    c2 = m - q * (zm - 1.0)
    dry_coefs = np.array([1.0, 0.0, c2 / 2.0, c3 / 6.0])
    dry = _eval_local(dry_coefs, Z - 1.0, order)
    out = np.where(Z <= zm, wet, dry)
    if regime == "III":
        out = np.where(Z < zc, 0.0, out)
    return out


@dataclass
class QuasiStaticShape:
    """Shape(s) of one regime with the meniscus held at s under the hydrostatic load (no Laplace).

    zc holds every contact edge in (0, s) for III (a single 0 for I, II); R = 1 - B s H(s) and dR_ds
    (along the branch of contact edges at fixed G in III) for each; admissible marks the table's
    positivity and sign conditions.
    """

    regime: str
    s: float
    zc: np.ndarray
    h_s: np.ndarray
    R: np.ndarray
    dR_ds: np.ndarray
    admissible: np.ndarray


def shape_at(regime, E, B, s, *, allow_tensile=False) -> QuasiStaticShape:
    """The quasi-static shape(s) of ``regime`` with the meniscus held at s (model.md, stability)."""
    G = float(B * E)
    s_arr = np.array([float(s)])
    if regime in ("I", "II"):
        zc = np.zeros(1)
        wet, _ = _wet_local(regime, G, s_arr)
        _, (h, dh, m, q) = _at_meniscus(regime, G, s_arr)
        table = _I_EQ if regime == "I" else _II_EQ
        val, der = horner(_poly_s_coefficients(table, np.array([G]), np.array([float(B)])).T, s_arr)
        dR = -der
        ok = _dry_positive(h, m, q, s_arr)
        if regime == "I":
            ok &= wet[:, 0] > 0
        else:
            ok &= wet[:, 1] >= 0
            if not allow_tensile:
                ok &= wet[:, 3] >= 0
    elif regime == "III":
        coefs = G * np.array([[npoly.polyval(s_arr[0], _P[i]) for i in range(_P.shape[0])]])
        coefs[:, 0] -= 360.0
        _, zc = companion_roots_in(coefs, 0.0, s_arr[0])
        ss = np.full(len(zc), s_arr[0])
        _, (h, dh, m, q) = _at_meniscus("III", G, ss, zc)
        _, dR = _phi_and_slope(G, float(B), zc, ss)
        ok = (edge_force(G, zc, ss) > 0) & _dry_positive(h, m, q, ss)
    else:
        raise ValueError(f"unknown regime {regime!r}")
    return QuasiStaticShape(regime=regime, s=float(s), zc=zc, h_s=h, R=1.0 - B * s * h, dR_ds=dR,
                            admissible=ok)
