"""Symbolic derivation of the static-equilibrium polynomials used by :mod:`elastocap.statics.exact`.

Model (model.md section 2, paper Table 1 with theta = 0). Wet region: H'''' = -G Z (G = B E), so
H = -G Z^5/120 + cubic. Dry region s < Z <= 1: H'''' = 0 with H(1) = 1, H'(1) = 0; continuity of H..H'''
at the meniscus Z = s gives the two matching conditions of Table 1,

    M1 = H(s) - H''(s)(s-1)^2/2 + H'''(s)(s-1)^3/3 - 1 = 0,
    M2 = H'(s) - H''(s)(s-1) + H'''(s)(s-1)^2/2 = 0,

and the Laplace condition H''''(s) = -E/H(s) is B s H(s) = 1.

Regimes (constants of the wet cubic):
  I   H = a0 + a1 Z - G Z^5/120                       (H''(0) = H'''(0) = 0)
  II  H = a1 Z + a3 Z^3/6 - G Z^5/120                 (H(0) = H''(0) = 0)
  III H = -G [Z^5 - T2(Z)]/120 + A (Z - c)^3/6         (H = H' = H'' = 0 at Z = c = Zc),
      T2 the second-order Taylor polynomial of Z^5 about c.

In I and II the matching conditions are linear in the two constants with constant determinant (1 and 1/3),
so the constants are polynomials in (s, G), and B s H(s) - 1 is one polynomial in s. In III the
coefficient of A in M2 is (1-c)^2/2, so A (1-c)^2 = G K(c, s) is a polynomial; M1 times (1-c)^2 is
G Q(c, s) - (1-c)^2, and (1-c)^2 divides Q, leaving P1 = G p(c, s) - 360 with p = 360 Q/(1-c)^2; the
Laplace condition times 360 (1-c)^2 is P2 = 360 [B s G W(c, s) - (1-c)^2], with (1-c)^2 H(s) = G W(c, s).

Every polynomial is returned as an integer array N (indices are the powers of the variables, in the order
stated) with a positive integer denominator D: value = sum N[i, j, ...] x^i y^j ... / D.
"""

from __future__ import annotations

from functools import reduce
from math import lcm

import numpy as np
import sympy as sp

Z, s, c, G, B, a0, a1, a3, A = sp.symbols("Z s c G B a0 a1 a3 A")


def _matching(H):
    d = [sp.diff(H, Z, k).subs(Z, s) for k in range(4)]
    m1 = d[0] - d[2] * (s - 1) ** 2 / 2 + d[3] * (s - 1) ** 3 / 3 - 1
    m2 = d[1] - d[2] * (s - 1) + d[3] * (s - 1) ** 2 / 2
    return sp.expand(m1), sp.expand(m2)


def _integer_array(expr, gens):
    poly = sp.Poly(sp.expand(expr), *gens)
    denominator = reduce(lcm, (int(sp.fraction(sp.Rational(v))[1]) for v in poly.coeffs()), 1)
    degrees = [poly.degree(g) for g in gens]
    out = np.zeros([d + 1 for d in degrees], dtype=np.int64)
    for monom, coeff in poly.terms():
        out[monom] = int(sp.Rational(coeff) * denominator)
    return out, denominator


def regime_I():
    """Wet constants a0(s, G), a1(s, G) and the equilibrium polynomial B s H(s) - 1 of regime I."""
    H = a0 + a1 * Z - G * Z**5 / 120
    sol = sp.solve(_matching(H), [a0, a1], dict=True)[0]
    Hs = sp.expand(H.subs(sol).subs(Z, s))
    return {"a0": sp.expand(sol[a0]), "a1": sp.expand(sol[a1]), "H_s": Hs,
            "equilibrium": sp.expand(B * s * Hs - 1)}


def regime_II():
    """Wet constants a1(s, G), a3(s, G) and the equilibrium polynomial B s H(s) - 1 of regime II."""
    H = a1 * Z + a3 * Z**3 / 6 - G * Z**5 / 120
    sol = sp.solve(_matching(H), [a1, a3], dict=True)[0]
    Hs = sp.expand(H.subs(sol).subs(Z, s))
    return {"a1": sp.expand(sol[a1]), "a3": sp.expand(sol[a3]), "H_s": Hs,
            "equilibrium": sp.expand(B * s * Hs - 1)}


def regime_III():
    """A (1-c)^2 = G K(c, s) and the two equations of regime III.

    M1 (1-c)^2 = G Q - (1-c)^2 and (1-c)^2 divides Q, so the first equation is P1 = G p(c, s) - 360 with
    p = 360 Q / (1-c)^2; the second is P2 = 360 [B s G W(c, s) - (1-c)^2].
    """
    X = Z - c
    taylor = c**5 + 5 * c**4 * X + 10 * c**3 * X**2
    H = -G * (Z**5 - taylor) / 120 + A * X**3 / 6
    m1, m2 = _matching(H)
    a_sol = sp.solve(m2, A)[0]
    K = sp.factor(a_sol * (1 - c) ** 2 / G)
    assert sp.denom(sp.together(K)) == 1
    K = sp.expand(K)
    A_expr = G * K / (1 - c) ** 2
    Q = sp.expand(sp.cancel((sp.expand(m1.subs(A, A_expr)) + 1) * (1 - c) ** 2 / G))
    W = sp.expand(sp.cancel(H.subs(A, A_expr).subs(Z, s) * (1 - c) ** 2 / G))
    p = sp.cancel(360 * Q / (1 - c) ** 2)
    assert sp.denom(sp.together(p)) == 1
    return {"K": K, "Q": Q, "W": W,
            "P1": sp.expand(G * p - 360),
            "P2": sp.expand(360 * (B * s * G * W - (1 - c) ** 2))}


def coefficient_tables():
    """Integer coefficient arrays (with denominators) of every polynomial hard-coded in exact.py.

    Keys and index order: I_a0, I_a1, II_a1, II_a3 over (s, G); I_eq, II_eq over (s, G, B);
    III_K, III_Q, III_W over (c, s); III_P1 over (c, s, G); III_P2 over (c, s, G, B).
    """
    one, two, three = regime_I(), regime_II(), regime_III()
    return {
        "I_a0": _integer_array(one["a0"], (s, G)),
        "I_a1": _integer_array(one["a1"], (s, G)),
        "I_eq": _integer_array(one["equilibrium"], (s, G, B)),
        "II_a1": _integer_array(two["a1"], (s, G)),
        "II_a3": _integer_array(two["a3"], (s, G)),
        "II_eq": _integer_array(two["equilibrium"], (s, G, B)),
        "III_K": _integer_array(three["K"], (c, s)),
        "III_Q": _integer_array(three["Q"], (c, s)),
        "III_W": _integer_array(three["W"], (c, s)),
        "III_P1": _integer_array(three["P1"], (c, s, G)),
        "III_P2": _integer_array(three["P2"], (c, s, G, B)),
    }


if __name__ == "__main__":
    np.set_printoptions(linewidth=150, threshold=100000)
    for name, (arr, den) in coefficient_tables().items():
        print(f"{name}: shape {arr.shape}, denominator {den}")
        print(repr(arr.tolist()))
