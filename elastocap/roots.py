"""The zero of a continuous function of one variable on a bracket (no physics here).

Used on every dynamic run (the rigid-rise speed, the early state, event times): written here so that a run does
not import ``scipy.optimize`` (a quarter of a second of a short command's start-up).
"""

from __future__ import annotations

import math

EPS = 2.220446049250313e-16


def bracketed_root(f, a, b, xtol=0.0, rtol=4.0 * EPS, maxiter=400):
    """x in [a, b] with f(x) = 0 to ``xtol + rtol |x|``, for f(a) and f(b) of opposite signs.

    Regula falsi with the Illinois modification (the end kept twice in a row has its value halved), which
    converges superlinearly, and a bisection whenever a step after the first has not halved the bracket, which
    bounds the iterations by twice those of bisection. Raises ``ValueError`` if f(a) and f(b) have the same sign.
    """
    fa, fb = f(a), f(b)
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if (fa > 0) == (fb > 0):
        raise ValueError(f"f(a) and f(b) must have different signs (f({a!r}) = {fa!r}, f({b!r}) = {fb!r})")
    width, count = abs(b - a), 0
    for _ in range(maxiter):
        count += 1
        if count > 1 and abs(b - a) > 0.5 * width:
            c = 0.5 * (a + b)
            width, count = abs(b - a), 0
        else:
            c = b - fb * (b - a) / (fb - fa)
            if not (min(a, b) < c < max(a, b)):
                c = 0.5 * (a + b)
        fc = f(c)
        if fc == 0.0 or not math.isfinite(fc):
            return c
        if (fc > 0) != (fb > 0):
            a, fa = b, fb
        else:
            fa *= 0.5
        b, fb = c, fc
        if abs(b - a) <= xtol + rtol * abs(b):
            return b
    return b
