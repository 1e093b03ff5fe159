"""Roots (no physics here): the zero of one continuous function on a bracket, and the real roots in an interval
of many polynomials at once.

``bracketed_root`` (Illinois regula falsi) serves every dynamic run (the rigid-rise speed, the early state, event
times); it is written here so that a run does not import ``scipy.optimize``.

A batch of polynomials is a 2-D array ``coefs`` with one polynomial per row, coefficients in ascending
powers. The finders return ``(row, root)``: the row of each root found and the root, sorted by row then
root, with roots closer than ``DEDUP_TOL`` within one row merged.

  bracketed_roots_in  sign changes on a grid, every cell where p' changes sign split at its interior
                      extremum (and a cell with two extrema at both), then bisection and Newton kept
                      inside each bracket;
  companion_roots_in  batched companion-matrix eigenvalues polished by Newton (slower; a cross-check).

A root is kept when |p(x)| <= RESIDUAL_TOL times the sum of the magnitudes of the coefficients (the
scale of the rounding error of p near |x| <= 1).
"""

from __future__ import annotations

import math

import numpy as np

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

IMAG_TOL = 1e-5
RESIDUAL_TOL = 1e-9
DEDUP_TOL = 1e-8


def horner(coefs, x):
    """p(x) and p'(x) by Horner's rule; ``coefs`` holds the coefficients in ascending powers along its
    first axis (further axes broadcast against x)."""
    shape = np.broadcast_shapes(np.shape(coefs)[1:], np.shape(x))
    val = np.zeros(shape)
    der = np.zeros(shape)
    for k in range(len(coefs) - 1, -1, -1):
        der = der * x + val
        val = val * x + coefs[k]
    return val, der


def _newton_step(val, der):
    return np.where(der != 0, val / np.where(der != 0, der, 1.0), 0.0)


def _small_residual(ct, x):
    val, _ = horner(ct, x)
    return np.abs(val) <= RESIDUAL_TOL * np.abs(ct).sum(axis=0)


def _dedup(row, x):
    order = np.lexsort((x, row))
    row, x = row[order], x[order]
    dup = np.zeros(len(x), dtype=bool)
    dup[1:] = (row[1:] == row[:-1]) & (np.abs(np.diff(x)) < DEDUP_TOL)
    return row[~dup], x[~dup]


def companion_roots_in(coefs, lo, hi):
    """Real roots in (lo, hi) of each row's polynomial (nonzero leading coefficient), from batched
    companion-matrix eigenvalues polished by 12 Newton steps. Returns (row, root)."""
    n, m = coefs.shape
    deg = m - 1
    comp = np.zeros((n, deg, deg))
    comp[:, np.arange(1, deg), np.arange(deg - 1)] = 1.0
    comp[:, :, -1] = -coefs[:, :-1] / coefs[:, -1:]
    eig = np.linalg.eigvals(comp)
    keep = ((np.abs(eig.imag) < IMAG_TOL * (1.0 + np.abs(eig))) & (eig.real > lo - 1e-3)
            & (eig.real < hi + 1e-3))
    row, k = np.nonzero(keep)
    x = eig.real[row, k]
    ct = coefs[row].T
    for _ in range(12):
        x = x - _newton_step(*horner(ct, x))
    ok = _small_residual(ct, x) & (x > lo) & (x < hi)
    return _dedup(row[ok], x[ok])


def _bisect_monotone(ct, a, b, sign_a, steps=40):
    """The root in [a, b] of the polynomials ``ct`` (one column each), monotone there with sign sign_a at a."""
    for _ in range(steps):
        mid = 0.5 * (a + b)
        same = (horner(ct, mid)[0] >= 0) == sign_a
        a, b = np.where(same, mid, a), np.where(same, b, mid)
    return 0.5 * (a + b)


def _split_two_extrema(coefs, dcoefs, grid, V, pos, dpos, start, rows, left, right):
    """Brackets in the grid cells where p' has the same sign at both ends but two roots inside (p has two
    extrema there, as next to a triple root, where three roots of p can share a cell): p'' changes sign in
    the cell at an inflection x_i where p' has the other sign; the extrema are bisected on p' in (a, x_i)
    and (x_i, b), where p' is monotone, and every sign change of p between the cell ends and the extrema
    is a bracket. Appends to rows, left, right."""
    m = coefs.shape[1]
    if m < 4:
        return
    d2coefs = dcoefs[:, 1:] * np.arange(1, m - 1)
    d2pos = (d2coefs @ V[:, : m - 2].T) >= 0
    dflip = dpos[:, 1:] != dpos[:, :-1]
    r, k = np.nonzero((d2pos[:, 1:] != d2pos[:, :-1]) & ~dflip)
    if len(r) == 0:
        return
    a, b = grid[k], grid[k + 1]
    xi = _bisect_monotone(np.ascontiguousarray(d2coefs[r].T), a, b, d2pos[r, k])
    dct = np.ascontiguousarray(dcoefs[r].T)
    two = (horner(dct, xi)[0] >= 0) != dpos[r, k]
    r, k, a, b, xi, dct = r[two], k[two], a[two], b[two], xi[two], dct[:, two]
    e1 = _bisect_monotone(dct, a, xi, dpos[r, k])
    e2 = _bisect_monotone(dct, xi, b, ~dpos[r, k])
    ct = np.ascontiguousarray(coefs[r].T)
    p1, p2 = horner(ct, e1)[0] >= 0, horner(ct, e2)[0] >= 0
    for lo_, hi_, s_lo, s_hi in ((a, e1, pos[r, k], p1), (e1, e2, p1, p2), (e2, b, p2, pos[r, k + 1])):
        sel = s_lo != s_hi
        rows.append(r[sel] + start)
        left.append(lo_[sel])
        right.append(hi_[sel])


def bracketed_roots_in(coefs, lo, hi, n_grid=100, chunk=16384):
    """Real roots in (lo, hi) of each row's polynomial by sign changes on a grid of n_grid points, then
    bisection and Newton kept inside the bracket.

    Two roots inside one grid cell are caught by splitting every cell where p' changes sign at its
    interior extremum (Newton on p'); a cell holding two extrema of p (three roots next to a triple root)
    is split at both (_split_two_extrema); only a cell holding three or more can hide a pair of roots.
    Returns (row, root).
    """
    n, m = coefs.shape
    grid = np.linspace(lo, hi, n_grid)
    V = grid[:, None] ** np.arange(m)
    dcoefs = coefs[:, 1:] * np.arange(1, m)
    Vd = V[:, : m - 1]
    rows, left, right = [], [], []
    for start in range(0, n, chunk):
        sl = slice(start, min(n, start + chunk))
        pos = (coefs[sl] @ V.T) >= 0
        dpos = (dcoefs[sl] @ Vd.T) >= 0
        flip = pos[:, 1:] != pos[:, :-1]
        dflip = dpos[:, 1:] != dpos[:, :-1]
        r, k = np.nonzero(flip & ~dflip)
        rows.append(r + start), left.append(grid[k]), right.append(grid[k + 1])
        r, k = np.nonzero(dflip)
        a, b = grid[k], grid[k + 1]
        x = 0.5 * (a + b)
        dct = np.ascontiguousarray(dcoefs[sl][r].T)
        for _ in range(6):
            d1, d2 = horner(dct, x)
            x = np.clip(x - _newton_step(d1, d2), a, b)
        fx, _ = horner(np.ascontiguousarray(coefs[sl][r].T), x)
        px = fx >= 0
        first = pos[r, k] != px
        second = px != pos[r, k + 1]
        rows += [r[first] + start, r[second] + start]
        left += [a[first], x[second]]
        right += [x[first], b[second]]
        _split_two_extrema(coefs[sl], dcoefs[sl], grid, V, pos, dpos, start, rows, left, right)
    row, a, b = np.concatenate(rows), np.concatenate(left), np.concatenate(right)
    ct = np.ascontiguousarray(coefs[row].T)
    fa, _ = horner(ct, a)
    pa = fa >= 0
    for _ in range(12):
        mid = 0.5 * (a + b)
        fm, _ = horner(ct, mid)
        same = (fm >= 0) == pa
        a = np.where(same, mid, a)
        b = np.where(same, b, mid)
    x = 0.5 * (a + b)
    for _ in range(5):
        x = np.clip(x - _newton_step(*horner(ct, x)), a, b)
    ok = _small_residual(ct, x) & (x > lo) & (x < hi)
    return _dedup(row[ok], x[ok])
