"""Exact static equilibria of elastocapillary rise by polynomial reduction (model.md section 2).

Wet region 0 < Z < zm: H'''' = -G Z with G = B E; dry region zm < Z <= 1: H'''' = 0, H(1) = 1, H'(1) = 0;
continuity of H..H''' at zm (the two matching conditions of the paper's Table 1); Laplace with theta = 0:
H''''(zm) = -E / H(zm), i.e. B zm H(zm) = 1. The polynomials below are re-derived symbolically by
:mod:`elastocap.statics.derivation` (there s = zm and c = zc; tests compare them term by term).

Regimes and their reduction:
  I    H = a0 + a1 Z - G Z^5/120; a0, a1 polynomials in (zm, G); equilibrium: a degree-6 polynomial in zm.
  II   H = a1 Z + a3 Z^3/6 - G Z^5/120; equilibrium: a degree-9 polynomial in zm. Tip contact force
       H'''(0) = a3 (a point load on the sheet, positive = pushing the sheets apart, i.e. compressive).
  III  contact 0 <= Z <= zc, H = H' = H'' = 0 at zc; in the wet region, with X = Z - zc,
       H = f X^3/6 - G zc X^4/24 - G X^5/120 where f = H'''(zc+) - H'''(zc-) = H'''(zc+) is the edge force:
       the jump in shear at the edge of the flat, moment-free contact zone, a point load on the sheet,
       positive when the other sheet pushes it outward (compressive). The distributed contact pressure in
       the zone is minus the liquid pressure there, G Z >= 0, also compressive. With
       f = G [K/(1-zc)^2 - zc^2/2] from the slope matching, the two equations in (zc, zm) are
           P1 = G p(zc, zm) - 360 = 0,
           P2 = 360 [B zm G W(zc, zm) - (1-zc)^2] = B G u(zc, zm) - 360 (1-zc)^2 = 0,
       with (1-zc)^2 H(zm) = G W (derivation.regime_III).
       Because H / X^3 = f/6 - G zc X/24 - G X^2/120 decreases in X, H > 0 on (zc, zm] iff f > 0: a
       tensile edge force is never admissible, so allow_tensile does not change regime III.

Admissibility (model.md table): 0 < zm < 1; I: H(0) > 0 (H'' = -G Z^3/6 < 0, so H is concave and its
minimum on [0, zm] is at an end); II: H'(0) >= 0 and H'''(0) >= 0 (H/Z is concave in Z^2, so H > 0 on
(0, zm] iff H'(0) >= 0); III: 0 < zc < zm, f > 0; all: the dry cubic on (zm, 1] stays positive.
Other readings of the paper (elastocap.statics.conventions) are options of enumerate_equilibria: any sign
of the II tip force (allow_tensile), II without H'(0) >= 0 (require_tip_slope=False), stable branches only.

Filled: the meniscus at the clamp, zm = 1, the dry region vanishes and H(1) = 1, so the quasi-static
suction-minus-head there is R(1) = 1 - B, independent of E. The liquid fills the gap when B <= 1 and the
sheets have an admissible shape with the wet region 0 < Z < 1 (checked in I, II, III at zm = 1); every such
shape is reported as a branch with regime "filled" (its shape regime in ``shape_regime``), zm = 1.

Stability (model.md): with the meniscus held at zm and the sheets in the same regime under the hydrostatic
load alone, R(zm) = 1 - B zm H(zm); an equilibrium is stable when dR/dzm < 0. In III the contact edge
follows P1 at fixed G, dzc/dzm = -p_zm / p_zc. A filled branch is stable when R(1) > 0, or R(1) = 0 and
dR/dzm(1-) < 0.

Root finding, vectorised over the points (no Python loop over points):
  I, II  :func:`elastocap.numerics.roots.bracketed_roots_in`: sign changes of the polynomial on a grid of
         zm, every cell where its derivative changes sign split at the interior extremum, then bisection
         and Newton inside each bracket.
  III    P1 and P2 give the explicit map (zc, zm) -> (G, B) = (360/p, (1-zc)^2 p/u), u = 360 zm W. It is
         tabulated once on a triangle mesh of the (zc, zm) domain (with a margin), every point
         (log G, log B) is located in every image triangle containing it (folds give several;
         :func:`elastocap.numerics.triangles.points_in_triangles`), and each hit is polished by Newton on
         (P1, P2). Two roots closer than the mesh spacing near a fold can be merged or missed.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as npoly

from .branch import Branches
from elastocap.numerics.roots import DEDUP_TOL, RESIDUAL_TOL, bracketed_roots_in, companion_roots_in, horner
from elastocap.numerics.triangles import points_in_triangles

# (denominator, {powers: integer numerator}); variables in the order given in the comment.
TABLES = {
    # (zm, G)
    "I_a0": (30, {(0, 0): 30, (2, 1): -5, (3, 1): 5, (5, 1): -1}),
    "I_a1": (24, {(2, 1): 6, (3, 1): -8, (4, 1): 3}),
    "II_a1": (120, {(0, 0): 180, (3, 1): -10, (4, 1): 15, (5, 1): -6}),
    "II_a3": (10, {(0, 0): -30, (2, 1): 5, (3, 1): -5, (5, 1): 1}),
    # (zm, G, B): B zm H(zm) - 1
    "I_eq": (12, {(0, 0, 0): -12, (1, 0, 1): 12, (3, 1, 1): -2, (4, 1, 1): 5, (5, 1, 1): -4,
                  (6, 1, 1): 1}),
    "II_eq": (60, {(0, 0, 0): -60, (2, 0, 1): 90, (4, 0, 1): -30, (5, 1, 1): -5, (6, 1, 1): 12,
                   (7, 1, 1): -8, (9, 1, 1): 1}),
    # (zc, zm): A (1-zc)^2 = G K
    "III_K": (12, {(0, 2): 6, (0, 3): -8, (0, 4): 3, (3, 0): -4, (4, 0): 3}),
    # (zc, zm, G)
    "III_P1": (1, {(0, 0, 0): -360, (0, 3, 1): 20, (0, 4, 1): -30, (0, 5, 1): 12, (1, 2, 1): -30,
                   (1, 3, 1): 40, (1, 4, 1): -15, (3, 0, 1): 10, (4, 0, 1): -10, (5, 0, 1): 3}),
    # (zc, zm, G, B)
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
_EQ = {"I": _I_EQ, "II": _II_EQ}
_P = _float("III_P1")[:, :, 1]            # p(zc, zm): P1 = G p - 360
_U = _float("III_P2")[:, :, 1, 1]         # u(zc, zm) = 360 zm W: P2 = B G u - 360 (1-zc)^2
_P_C, _P_S = npoly.polyder(_P, axis=0), npoly.polyder(_P, axis=1)
_U_C, _U_S = npoly.polyder(_U, axis=0), npoly.polyder(_U, axis=1)

from elastocap.inputs import MAX_STATICS_E  # noqa: E402  (the statics' domain, ``inputs.STATICS``)

_ZM_MAX = 1.0 - 1e-9   # an equilibrium needs zm < 1; a root closer to the clamp is the filled state


def _equilibrium_coefficients(regime, G, B):
    """Coefficients (ascending in zm) of the I or II equilibrium polynomial B zm H(zm) - 1 at each point:
    shape (n, deg + 1)."""
    table = _EQ[regime]
    ng, nb = table.shape[1], table.shape[2]
    Gp = G[:, None] ** np.arange(ng)
    Bp = B[:, None] ** np.arange(nb)
    return np.einsum("ijk,nj,nk->ni", table, Gp, Bp)


def _edge_coefficients(G, zm):
    """Coefficients (ascending in zc) of P1(zc, zm) = G p(zc, zm) - 360 at one zm, one row per G: the
    contact edges of the regime III shapes with the meniscus held at zm."""
    coefs = np.asarray(G, dtype=float).reshape(-1, 1) * npoly.polyval(zm, _P.T)[None, :]
    coefs[:, 0] -= 360.0
    return coefs


# ----------------------------------------------------------------------------- shapes in closed form

def _wet_local(regime, G, zm, zc=None):
    """Wet-region coefficients in X = Z - z0 (ascending, degree 5) and z0, for the shape at meniscus zm.

    I, II: z0 = 0 and the constants solve the matching conditions at zm; III: z0 = zc and f from K.
    """
    G, zm = np.broadcast_arrays(np.asarray(G, dtype=float), np.asarray(zm, dtype=float))
    out = np.zeros(G.shape + (6,))
    out[..., 5] = -G / 120.0
    if regime == "I":
        out[..., 0] = npoly.polyval2d(zm, G, _I_A0)
        out[..., 1] = npoly.polyval2d(zm, G, _I_A1)
        z0 = np.zeros_like(out[..., 0])
    elif regime == "II":
        out[..., 1] = npoly.polyval2d(zm, G, _II_A1)
        out[..., 3] = npoly.polyval2d(zm, G, _II_A3) / 6.0
        z0 = np.zeros_like(out[..., 0])
    elif regime == "III":
        zc = np.broadcast_to(np.asarray(zc, dtype=float), G.shape)
        out[..., 3] = edge_force(G, zc, zm) / 6.0
        out[..., 4] = -G * zc / 24.0
        z0 = zc + np.zeros_like(out[..., 0])
    else:
        raise ValueError(f"unknown regime {regime!r}")
    return out, z0


def edge_force(G, zc, zm):
    """Regime III edge force f = H'''(zc+) = G [K(zc, zm)/(1-zc)^2 - zc^2/2] (compressive when positive)."""
    return G * (npoly.polyval2d(zc, zm, _III_K) / (1.0 - zc) ** 2 - zc**2 / 2.0)


def _eval_local(coefs, X, order=0):
    for _ in range(order):
        coefs = coefs[..., 1:] * np.arange(1, coefs.shape[-1])
    return horner(np.moveaxis(coefs, -1, 0), X)[0]


def _dry_positive(h, moment, shear, zm):
    """The dry cubic H = 1 + c2 (Z-1)^2/2 + c3 (Z-1)^3/6 (c3 = H'''(zm), c2 = H''(zm) - c3 (zm-1)) is > 0
    on [zm, 1] given H(zm) = h > 0; its interior critical point is Z* = 1 - 2 c2/c3,
    H(Z*) = 1 + 2 c2^3/(3 c3^2).
    """
    c3 = shear
    c2 = moment - shear * (zm - 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        zstar = 1.0 - 2.0 * c2 / c3
        hstar = 1.0 + 2.0 * c2**3 / (3.0 * c3**2)
    interior = (c3 != 0) & (zstar > zm) & (zstar < 1.0)
    return (h > 0) & ~(interior & (hstar <= 0))


def _at_meniscus(regime, G, zm, zc=None):
    """The wet coefficients and [H, H', H'', H'''] (value, slope, moment, shear) at the meniscus."""
    coefs, z0 = _wet_local(regime, G, zm, zc)
    X = zm - z0
    return coefs, [_eval_local(coefs, X, k) for k in range(4)]


# ----------------------------------------------------------------------------- regimes I and II

def _lower_end_I_II(regime, wet, allow_tensile, require_tip_slope):
    """The lower-end conditions of the model.md table on I or II shapes (wet coefficients, one row each):
    I: H(0) > 0; II: H'(0) >= 0 unless not require_tip_slope, and H'''(0) >= 0 unless allow_tensile.
    Returns (admissible, the tip fields h_tip, tip_force, slope_tip of the branch record)."""
    zero = np.zeros(wet.shape[0])
    if regime == "I":
        return wet[:, 0] > 0, dict(h_tip=wet[:, 0], tip_force=zero, slope_tip=zero)
    tip_force, slope = 6.0 * wet[:, 3], wet[:, 1]
    ok = slope >= 0 if require_tip_slope else np.ones(len(slope), dtype=bool)
    if not allow_tensile:
        ok &= tip_force >= 0
    return ok, dict(h_tip=zero, tip_force=tip_force, slope_tip=slope)


def _take(fields, ok):
    return {k: v[ok] for k, v in fields.items()}


def _regime_I_II(regime, E, B, allow_tensile, require_tip_slope):
    G = B * E
    coefs = _equilibrium_coefficients(regime, G, B)
    point, zm = bracketed_roots_in(coefs, 0.0, _ZM_MAX)
    Gp, Bp = G[point], B[point]
    wet, (h, _, moment, shear) = _at_meniscus(regime, Gp, zm)
    ok, tip = _lower_end_I_II(regime, wet, allow_tensile, require_tip_slope)
    ok &= _dry_positive(h, moment, shear, zm)
    _, der = horner(coefs[point].T, zm)
    dR = -der
    return Branches.of(E, B, point[ok], regime, zm=zm[ok], dR_ds=dR[ok], stable=dR[ok] < 0,
                       residual=np.abs(1.0 - Bp * zm * h)[ok], **_take(tip, ok))


# ----------------------------------------------------------------------------- regime III

def _phi_and_slope(G, B, zc, zm):
    """Phi = B zm H(zm) on the III shape at (zc, zm), and dR/dzm = -dPhi/dzm along P1 at fixed G."""
    u = npoly.polyval2d(zc, zm, _U)
    uc, us = npoly.polyval2d(zc, zm, _U_C), npoly.polyval2d(zc, zm, _U_S)
    pc, ps = npoly.polyval2d(zc, zm, _P_C), npoly.polyval2d(zc, zm, _P_S)
    one_c = 1.0 - zc
    phi = B * G * u / (360.0 * one_c**2)
    phi_s = B * G * us / (360.0 * one_c**2)
    phi_c = B * G * (uc / one_c**2 + 2.0 * u / one_c**3) / 360.0
    with np.errstate(divide="ignore", invalid="ignore"):
        dzc_dzm = -ps / pc
        dR = -(phi_s + phi_c * dzc_dzm)
    return phi, dR


def _mesh(d_min, nd, nc, margin=0.03):
    """Nodes (zc, zm) and triangles of a mesh covering 0 < zc < zm < 1 with a margin on every side.

    The wet length d = zm - zc is graded geometrically from d_min (G ~ 1/d^2 there), zc is uniform; the
    margin (zc < 0, zm > 1) lets roots on or near the edges of the domain fall inside a triangle, the exact
    admissibility test being applied after the polish.
    """
    d = np.geomspace(d_min, 1.0 + margin, nd)
    zc = np.linspace(-margin, 1.0, nc)
    dd, cc = np.meshgrid(d, zc, indexing="ij")
    zm = cc + dd
    idx = np.arange(nd * nc).reshape(nd, nc)
    a, b_, c_, d_ = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel()
    tris = np.concatenate([np.stack([a, b_, d_], 1), np.stack([a, d_, c_], 1)])
    keep = np.all(zm.ravel()[tris] <= 1.0 + 2 * margin, axis=1)
    return cc.ravel(), zm.ravel(), tris[keep]


def _image(zc, zm):
    """(log G, log B) of the regime III equilibrium at (zc, zm): G = 360/p, B = (1-zc)^2 p / u."""
    p = npoly.polyval2d(zc, zm, _P)
    u = npoly.polyval2d(zc, zm, _U)
    valid = (p > 0) & (u > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.where(valid, np.log(360.0 / p), np.nan)
        y = np.where(valid, np.log((1.0 - zc) ** 2 * p / u), np.nan)
    return x, y


def _newton_III(G, B, zc, zm, iterations=30):
    """Newton on (P1, P2)/360 in (zc, zm); returns polished (zc, zm) and the residual of each equation
    relative to the sum of the magnitudes of its terms (the scale of its rounding error)."""
    c, s = zc.copy(), zm.copy()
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


@functools.lru_cache(maxsize=4)
def _mapped_mesh(d_min, nd, nc):
    """The ``_mesh`` nodes (zc, zm) and its triangles whose ``_image`` is finite, with their images (triangle x
    vertex x (log G, log B)); read-only, kept for the next call: every set of points with G <= 8100 has the same
    d_min, so a single point (a bisection run's statics) pays for the mesh once per process."""
    zc, zm, tris = _mesh(d_min, nd, nc)
    x, y = _image(zc, zm)
    tri_xy = np.stack([x[tris], y[tris]], axis=-1)
    good = np.all(np.isfinite(tri_xy), axis=(1, 2))
    out = (zc, zm, tris[good], tri_xy[good])
    for a in out:
        a.setflags(write=False)
    return out


def _regime_III_candidates(E, B, mesh_size=(200, 200)):
    """(point, zc, zm) of every solution of P1 = P2 = 0 with 0 < zc < zm < 1 (before the sign tests)."""
    G = B * E
    d_min = min(0.05, 0.5 * np.sqrt(81.0 / max(G.max(), 1.0)))
    nc, ns, tris, tri_xy = _mapped_mesh(float(d_min), *mesh_size)
    t, point = points_in_triangles(tri_xy, np.log(G), np.log(B))
    zc0 = nc[tris[t]].mean(1)
    zm0 = ns[tris[t]].mean(1)
    zc, zm, res = _newton_III(G[point], B[point], zc0, zm0)
    ok = (res < RESIDUAL_TOL) & (zc > 0) & (zc < zm) & (zm < _ZM_MAX)
    point, zc, zm = point[ok], zc[ok], zm[ok]
    order = np.lexsort((zm, zc, point))
    point, zc, zm = point[order], zc[order], zm[order]
    dup = np.zeros(len(point), dtype=bool)
    dup[1:] = (point[1:] == point[:-1]) & (np.abs(np.diff(zc)) + np.abs(np.diff(zm)) < DEDUP_TOL)
    return point[~dup], zc[~dup], zm[~dup]


def _regime_III(E, B, mesh_size=(200, 200)):
    point, zc, zm = _regime_III_candidates(E, B, mesh_size)
    Gp, Bp = (B * E)[point], B[point]
    _, (h, _, moment, shear) = _at_meniscus("III", Gp, zm, zc)
    f = edge_force(Gp, zc, zm)
    ok = (f > 0) & _dry_positive(h, moment, shear, zm)
    _, dR = _phi_and_slope(Gp, Bp, zc, zm)
    return Branches.of(E, B, point[ok], "III", zm=zm[ok], zc=zc[ok], tip_force=f[ok], dR_ds=dR[ok],
                       stable=(dR < 0)[ok], residual=np.abs(1.0 - Bp * zm * h)[ok])


# ----------------------------------------------------------------------------- filled

def _filled_stable(B, dR):
    """R(1) = 1 - B > 0, or R(1) = 0 and R decreasing into the clamp."""
    r = 1.0 - B
    return (r > 0) | ((r == 0) & (dR < 0))


def _filled(E, B, allow_tensile, require_tip_slope):
    sel = np.nonzero(B <= 1.0)[0]
    parts = []
    if len(sel) == 0:
        return parts
    G = (B * E)[sel]
    one = np.ones(len(sel))
    for regime in ("I", "II"):
        wet, _ = _wet_local(regime, G, one)
        h1 = _eval_local(wet, one)
        ok, tip = _lower_end_I_II(regime, wet, allow_tensile, require_tip_slope)
        _, der = horner(_equilibrium_coefficients(regime, G, B[sel]).T, one)
        dR = -der
        parts.append(Branches.of(E, B, sel[ok], "filled", zm=one[ok], dR_ds=dR[ok],
                                 stable=_filled_stable(B[sel], dR)[ok], residual=np.abs(h1 - 1.0)[ok],
                                 shape_regime=regime, **_take(tip, ok)))
    # III at zm = 1: P1(zc, 1) = G p(zc, 1) - 360 is a quintic in zc.
    row, zc = companion_roots_in(_edge_coefficients(G, 1.0), 0.0, 1.0)
    Gr, Br = G[row], B[sel][row]
    one = np.ones_like(zc)
    f = edge_force(Gr, zc, one)
    _, dR = _phi_and_slope(Gr, Br, zc, one)
    wet, _ = _wet_local("III", Gr, one, zc)
    h1 = _eval_local(wet, 1.0 - zc)
    ok = f > 0
    parts.append(Branches.of(E, B, sel[row][ok], "filled", zm=one[ok], zc=zc[ok], tip_force=f[ok],
                             dR_ds=dR[ok], stable=_filled_stable(Br, dR)[ok], residual=np.abs(h1 - 1.0)[ok],
                             shape_regime="III"))
    return parts


# ----------------------------------------------------------------------------- public API

def enumerate_equilibria(E, B, *, allow_tensile=False, require_tip_slope=True, stable_only=False,
                         mesh_size=(200, 200)) -> Branches:
    """Every admissible static equilibrium (regimes I, II, III and filled) at each (E, B) point.

    E, B: 1-D arrays of equal length (E > 0, B > 0). The defaults are the model.md table; the other
    settings are the alternative readings compared by :mod:`elastocap.statics.conventions`:
    allow_tensile=True drops the sign condition on the tip contact force of regime II (regime III is
    unaffected, see the module docstring); require_tip_slope=False drops H'(0) >= 0 in regime II (with
    H'(0) < 0 the sheets cross just above the touching tips); stable_only=True keeps only the
    quasi-statically stable branches. The first two apply to the shapes of the filled branches as well.
    mesh_size is the (wet length, contact fraction) resolution of the simplicial sweep that brackets the
    regime III roots before Newton polish. Points with no admissible equilibrium contribute no branch.
    Output sorted by point, then regime, then zm.
    """
    E = np.atleast_1d(np.asarray(E, dtype=float))
    B = np.atleast_1d(np.asarray(B, dtype=float))
    if E.shape != B.shape or E.ndim != 1:
        raise ValueError("E and B must be 1-D arrays of equal length")
    if np.any(~np.isfinite(E) | ~np.isfinite(B) | (E <= 0) | (B <= 0)):
        raise ValueError("E and B must be positive and finite")
    parts = [_regime_I_II(r, E, B, allow_tensile, require_tip_slope) for r in ("I", "II")]
    parts += [_regime_III(E, B, mesh_size)] + _filled(E, B, allow_tensile, require_tip_slope)
    branches = Branches.concatenate(parts).sorted()
    return branches.take(np.flatnonzero(branches.stable)) if stable_only else branches


def profile(regime, E, B, zm, zc, Z, order=0):
    """H (or its derivative of the given order, 0..4) at Z for the exact shape with meniscus zm.

    Wet part: the quintic of the regime (zero on the contact zone Z < zc in III, the wet-side limit at
    Z = zc); dry part: the cubic
    1 + c2 (Z-1)^2/2 + c3 (Z-1)^3/6 fixed by continuity at zm and the clamp. Valid for any zm in (0, 1]
    (the equilibrium or the quasi-static shape used by the stability test).
    """
    G = B * E
    Z = np.asarray(Z, dtype=float)
    coefs, (h, slope, moment, shear) = _at_meniscus(regime, G, zm, zc)
    wet = _eval_local(coefs, Z - (zc if regime == "III" else 0.0), order)
    c3 = shear
    c2 = moment - shear * (zm - 1.0)
    dry_coefs = np.array([1.0, 0.0, c2 / 2.0, c3 / 6.0])
    dry = _eval_local(dry_coefs, Z - 1.0, order)
    out = np.where(Z <= zm, wet, dry)
    if regime == "III":
        out = np.where(Z < zc, 0.0, out)
    return out


@dataclass
class QuasiStaticShape:
    """Shape(s) of one regime with the meniscus held at zm under the hydrostatic load (no Laplace).

    zc holds every contact edge in (0, zm) for III (a single 0 for I, II); h_zm = H(zm),
    R = 1 - B zm H(zm) and its slope dR_ds = dR/dzm (along the branch of contact edges at fixed G in III)
    for each; admissible marks the table's positivity and sign conditions.
    """

    regime: str
    zm: float
    zc: np.ndarray
    h_zm: np.ndarray
    R: np.ndarray
    dR_ds: np.ndarray
    admissible: np.ndarray


def shape_at(regime, E, B, zm, *, allow_tensile=False) -> QuasiStaticShape:
    """The quasi-static shape(s) of ``regime`` with the meniscus held at zm (model.md, stability)."""
    G = float(B * E)
    zm_arr = np.array([float(zm)])
    if regime in ("I", "II"):
        zc = np.zeros(1)
        wet, (h, _, moment, shear) = _at_meniscus(regime, G, zm_arr)
        _, der = horner(_equilibrium_coefficients(regime, np.array([G]), np.array([float(B)])).T, zm_arr)
        dR = -der
        ok, _ = _lower_end_I_II(regime, wet, allow_tensile, True)
        ok &= _dry_positive(h, moment, shear, zm_arr)
    elif regime == "III":
        _, zc = companion_roots_in(_edge_coefficients(G, zm_arr[0]), 0.0, zm_arr[0])
        zms = np.full(len(zc), zm_arr[0])
        _, (h, _, moment, shear) = _at_meniscus("III", G, zms, zc)
        _, dR = _phi_and_slope(G, float(B), zc, zms)
        ok = (edge_force(G, zc, zms) > 0) & _dry_positive(h, moment, shear, zms)
    else:
        raise ValueError(f"unknown regime {regime!r}")
    return QuasiStaticShape(regime=regime, zm=float(zm), zc=zc, h_zm=h, R=1.0 - B * zm * h, dR_ds=dR,
                            admissible=ok)


def shape_admissibility(regime, G, zm, zc=None, *, allow_tensile=False, require_tip_slope=True):
    """The model.md table's conditions on the ``regime`` shape with the meniscus at zm (no Laplace
    condition; used at folds and on the admissibility edges), one entry per (G, zm[, zc]).

    Returns (admissible, the tip fields h_tip, tip_force, slope_tip as in the branch record, dry_positive).
    """
    G, zm = np.broadcast_arrays(np.atleast_1d(np.asarray(G, float)), np.atleast_1d(np.asarray(zm, float)))
    if zc is not None:
        zc = np.broadcast_to(np.asarray(zc, float), G.shape)
    wet, (h, _, moment, shear) = _at_meniscus(regime, G, zm, zc)
    dry = _dry_positive(h, moment, shear, zm)
    if regime == "III":
        f = edge_force(G, zc, zm)
        zero = np.zeros(len(G))
        return (f > 0) & dry, dict(h_tip=zero, tip_force=f, slope_tip=zero), dry
    ok, tip = _lower_end_I_II(regime, wet, allow_tensile, require_tip_slope)
    return ok & dry & (zm > 0) & (zm < 1), tip, dry


def branches_I_II(E, B, *, allow_tensile=False, require_tip_slope=True) -> Branches:
    """The admissible regime I and II branches of :func:`enumerate_equilibria` alone (no III sweep, no
    filled state): the same records, for callers that need only these two regimes."""
    E = np.atleast_1d(np.asarray(E, dtype=float))
    B = np.atleast_1d(np.asarray(B, dtype=float))
    parts = [_regime_I_II(r, E, B, allow_tensile, require_tip_slope) for r in ("I", "II")]
    return Branches.concatenate(parts).sorted()
