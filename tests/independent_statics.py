"""An independent enumeration of the static equilibria at one (E, B), in exact arithmetic, for the tests.

Nothing here uses elastocap.statics.exact or its root finders. The equations are the symbolic ones of
elastocap.statics.derivation (sympy, checked term by term against exact.py's tables by another test);
the roots are counted and isolated exactly, on the rational values of the point's floats:

  I, II  the equilibrium polynomial p(s) = B s H(s) - 1 (H the shape with the meniscus held at s): its real
         roots in (0, 1) isolated by sympy (continued fractions on exact rationals, so two roots however
         close are two intervals), each refined inside its interval in 60-digit arithmetic (Illinois regula
         falsi, keeping the bracket). p = -R, so a root is stable (R from + to -) when p goes from - to +
         across it: read off the exact signs at the ends of its isolating interval.
  III    the resultant of P1 and P2 in c is G^5 times one irreducible polynomial in s (degree 28); its roots
         in (0, 1) are isolated the same way, and at each the contact edge c is the real root of the
         quintic P1(c, s) at which P2 vanishes (the common root); 0 < c < s is kept.

Admissibility is checked on the shapes themselves, sampled, from model.md's table (not from exact.py's
closed-form arguments): I  H > 0 on [0, s]; II  H > 0 on (0, s] and H'(0) >= 0 (neither when not
require_tip_slope) and (unless allow_tensile) H'''(0) >= 0; III  H > 0 on (c, s] and the edge force
A = H'''(c+) > 0; all: the dry cubic > 0 on [s, 1].
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

import mpmath
import numpy as np
import sympy as sp

from elastocap.statics import derivation as d

_DPS = 60
_SAMPLES = 2001


@lru_cache(maxsize=None)
def _setup():
    one, two, three = d.regime_I(), d.regime_II(), d.regime_III()
    factors = [f for f, _ in sp.factor_list(sp.resultant(three["P1"], three["P2"], d.c))[1]
               if sp.Poly(f, d.s).degree() > 0]
    assert len(factors) == 1, factors  # the resultant is a power of G times one polynomial in s
    wet = {  # the wet-region shape H(Z) with the meniscus at s, before Laplace
        "I": d.a0 + d.a1 * d.Z - d.G * d.Z**5 / 120,
        "II": d.a1 * d.Z + d.a3 * d.Z**3 / 6 - d.G * d.Z**5 / 120,
    }
    shapes = {"I": sp.expand(wet["I"].subs({d.a0: one["a0"], d.a1: one["a1"]})),
              "II": sp.expand(wet["II"].subs({d.a1: two["a1"], d.a3: two["a3"]}))}
    X = d.Z - d.c
    A = d.G * three["K"] / (1 - d.c) ** 2
    taylor = d.c**5 + 5 * d.c**4 * X + 10 * d.c**3 * X**2
    shapes["III"] = -d.G * (d.Z**5 - taylor) / 120 + A * X**3 / 6
    derivs = {r: [sp.lambdify((d.Z, d.s, d.c, d.G), sp.diff(h, d.Z, k), "numpy") for k in range(4)]
              for r, h in shapes.items()}
    return {
        "I": sp.Poly(one["equilibrium"], d.s, d.G, d.B),
        "II": sp.Poly(two["equilibrium"], d.s, d.G, d.B),
        "III": sp.Poly(factors[0], d.s, d.G, d.B),
        "P1_in_c": [sp.lambdify((d.s, d.G), co) for co in sp.Poly(three["P1"], d.c).all_coeffs()],
        "P2": sp.lambdify((d.c, d.s, d.G, d.B), three["P2"]),
        "P2_scale": sp.lambdify((d.c, d.s, d.G, d.B), sum(abs(t) for t in sp.Add.make_args(three["P2"]))),
        "edge_force": sp.lambdify((d.c, d.s, d.G), A),
        "shape": derivs,
    }


def _at(poly, g, b):
    """The univariate polynomial in s of a (s, G, B) polynomial at exact rationals G = g, B = b."""
    coeffs = {}
    for (i, j, k), v in poly.terms():
        coeffs[i] = coeffs.get(i, 0) + Fraction(int(v.p), int(v.q)) * g**j * b**k
    top = max(coeffs)
    return sp.Poly([sp.Rational(coeffs[i].numerator, coeffs[i].denominator) if i in coeffs else 0
                    for i in range(top, -1, -1)], d.s, domain="QQ")


def _sign(p, x):
    v = p.eval(sp.Rational(x))
    return int(bool(v > 0)) - int(bool(v < 0))


def _illinois(f, a, b, sign_a, width=1e-16):
    """The root of f in [a, b] (f(a) of sign sign_a, f(b) of the other) by the Illinois variant of regula
    falsi, keeping the bracket, to a bracket narrower than width (relative)."""
    fa, fb, side = f(a), f(b), 0
    if mpmath.sign(fa) != sign_a or mpmath.sign(fb) != -sign_a:
        raise AssertionError("no sign change on the isolating interval: raise _DPS")
    for _ in range(200):
        if b - a <= width * abs(b):
            break
        c = (a * fb - b * fa) / (fb - fa)
        if not a < c < b:
            c = (a + b) / 2
        fc = f(c)
        if fc == 0:
            return c
        if mpmath.sign(fc) == sign_a:
            a, fa = c, fc
            if side == 1:
                fb /= 2
            side = 1
        else:
            b, fb = c, fc
            if side == -1:
                fa /= 2
            side = -1
    else:
        raise AssertionError("the root refinement did not converge")
    return (a + b) / 2


def _isolated_roots(p):
    """[(root, sign of p left of it, sign right of it)] for the real roots in (0, 1), however close."""
    out = []
    for (lo, hi), _ in p.intervals(inf=0, sup=1):
        if lo == hi:
            if 0 < lo < 1:
                out.append((float(lo), _sign(p, lo - sp.Rational(1, 10**12)), _sign(p, lo + sp.Rational(1, 10**12))))
            continue
        left, right = _sign(p, lo), _sign(p, hi)
        with mpmath.workdps(_DPS):
            coefs = [mpmath.mpf(int(c.p)) / int(c.q) for c in p.all_coeffs()]
            root = float(_illinois(lambda x: mpmath.polyval(coefs, x), mpmath.mpf(lo.p) / lo.q,
                                   mpmath.mpf(hi.p) / hi.q, left))
        if 0 < root < 1:
            out.append((root, left, right))
    return out


def _positive(regime, zm, zc, G, lower_open, wet=True):
    """H > 0 on the wet part (open at its lower end if lower_open; skipped unless wet) and on the dry cubic,
    by sampling."""
    fs = _setup()["shape"][regime]
    Zw = np.linspace(zc, zm, _SAMPLES)[1 if lower_open else 0:]
    if wet and not np.all(fs[0](Zw, zm, zc, G) > 0):
        return False
    h, dh, m, q = (float(f(zm, zm, zc, G)) for f in fs)
    Zd = np.linspace(zm, 1.0, _SAMPLES)
    X = Zd - zm
    return bool(np.all(h + dh * X + m * X**2 / 2 + q * X**3 / 6 > 0))


def equilibria(E, B, *, allow_tensile=False, require_tip_slope=True):
    """Every admissible equilibrium of regimes I, II, III at (E, B) (floats, taken as exact rationals):
    a list of dicts regime, zm, zc, stable (None in III), and in II the tip force H'''(0) and slope H'(0),
    sorted by regime then zm."""
    setup = _setup()
    g, b = Fraction(E) * Fraction(B), Fraction(B)
    G, Bf = float(g), float(b)
    out = []
    for regime in ("I", "II"):
        fs = setup["shape"][regime]
        for zm, left, right in _isolated_roots(_at(setup[regime], g, b)):
            tip = {}
            if regime == "I":
                ok = _positive("I", zm, 0.0, G, lower_open=False)
            else:
                tip = dict(tip_force=float(fs[3](0.0, zm, 0.0, G)), slope=float(fs[1](0.0, zm, 0.0, G)))
                ok = ((tip["slope"] >= 0 or not require_tip_slope) and (allow_tensile or tip["tip_force"] >= 0)
                      and _positive("II", zm, 0.0, G, lower_open=True, wet=require_tip_slope))
            if ok:
                out.append(dict(regime=regime, zm=zm, zc=0.0, stable=left < 0 < right, **tip))
    for zm, _, _ in _isolated_roots(_at(setup["III"], g, b)):
        c = np.roots([f(zm, G) for f in setup["P1_in_c"]])
        c = c[np.abs(c.imag) < 1e-6].real
        if c.size == 0:
            continue
        rel = np.array([abs(setup["P2"](ci, zm, G, Bf)) / setup["P2_scale"](ci, zm, G, Bf) for ci in c])
        zc = float(c[np.argmin(rel)])
        if rel.min() > 1e-8:
            raise AssertionError(f"no common root of P1, P2 at s = {zm} (E = {E}, B = {B})")
        if 0 < zc < zm and setup["edge_force"](zc, zm, G) > 0 and _positive("III", zm, zc, G, lower_open=True):
            out.append(dict(regime="III", zm=zm, zc=zc, stable=None))
    return out


def fold_points_I_II(regime, zm_values):
    """(E, B) on the fold of regime I or II where two roots merge at zm: p(zm) = p'(zm) = 0. p is linear
    in (B, B G) = (B, K), so the fold is B s h0 + K s h1 = 1, (s h0)' B + (s h1)' K = 0 with H(s) = h0 + G h1."""
    H = d.regime_I()["H_s"] if regime == "I" else d.regime_II()["H_s"]
    h0, h1 = sp.expand(H.subs(d.G, 0)), sp.expand(H.diff(d.G))
    rows = sp.lambdify(d.s, [d.s * h0, d.s * h1, sp.diff(d.s * h0, d.s), sp.diff(d.s * h1, d.s)])
    out = []
    for s0 in zm_values:
        a, b_, c, e = rows(s0)
        Bv, K = np.linalg.solve([[a, b_], [c, e]], [1.0, 0.0])
        if Bv > 0 and K > 0:
            out.append((K / Bv / Bv, Bv))
    return out


def fold_points_III(zc_values):
    """(E, B) on folds of the regime III map (zc, zm) -> (G, B) = (360/p, (1-zc)^2 p/u): zeros of the
    Jacobian of (log G, log B) along zm at each fixed zc (inside 0 < zc < zm < 1), by bisection."""
    three = d.regime_III()
    p = sp.cancel((three["P1"] + 360) / d.G)
    u = sp.cancel(three["P2"].coeff(d.B) / d.G)
    logG, logB = -sp.log(p), 2 * sp.log(1 - d.c) + sp.log(p) - sp.log(u)
    jac = sp.lambdify((d.c, d.s), sp.diff(logG, d.c) * sp.diff(logB, d.s) - sp.diff(logG, d.s) * sp.diff(logB, d.c))
    image = sp.lambdify((d.c, d.s), (360 / p, (1 - d.c) ** 2 * p / u))
    out = []
    for c0 in zc_values:
        s = np.linspace(c0 + 1e-3, 1 - 1e-3, 400)
        with np.errstate(all="ignore"):
            j = np.array([jac(c0, si) for si in s])
        for k in np.flatnonzero(np.isfinite(j[:-1]) & np.isfinite(j[1:]) & (np.sign(j[:-1]) != np.sign(j[1:]))):
            a, b = s[k], s[k + 1]
            for _ in range(60):
                mid = 0.5 * (a + b)
                a, b = (mid, b) if np.sign(jac(c0, mid)) == np.sign(jac(c0, a)) else (a, mid)
            G, Bv = image(c0, 0.5 * (a + b))
            if G > 0 and Bv > 0:
                out.append((G / Bv, Bv))
    return out


def mismatches(E, B, branches, expected, *, zm_tol=1e-10, zc_tol=1e-10):
    """Where the branches of regimes I-III (a Branches record over the points E, B) differ from ``expected``
    (one list of :func:`equilibria` per point): a missing or extra branch, a root further than the
    tolerances, or (I, II) a different stability. Returns a list of readable strings, empty if none."""
    out = []
    for i, ref in enumerate(expected):
        sel = np.flatnonzero((np.asarray(branches.point) == i) & (np.asarray(branches.regime) != "filled"))
        found = [(str(branches.regime[k]), float(branches.zm[k]), float(branches.zc[k]), bool(branches.stable[k]))
                 for k in sel]
        where = f"point {i} (E = {E[i]!r}, B = {B[i]!r})"
        if [r["regime"] for r in ref] != [f[0] for f in found]:
            out.append(f"{where}: regimes {[r['regime'] for r in ref]} expected, {[f[0] for f in found]} found")
            continue
        for r, (regime, zm, zc, stable) in zip(ref, found):
            if abs(r["zm"] - zm) > zm_tol or abs(r["zc"] - zc) > zc_tol:
                out.append(f"{where}: {regime} at (zm, zc) = ({r['zm']}, {r['zc']}) expected, ({zm}, {zc}) found")
            elif r["stable"] is not None and r["stable"] != stable:
                out.append(f"{where}: {regime} at zm = {zm} stable = {r['stable']} expected, {stable} found")
    return out
