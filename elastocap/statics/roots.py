"""Real roots in an interval of many polynomials at once, vectorised over the polynomials (no Python loop
over them). Generic: nothing here knows about the elastocapillary problem.

A batch of polynomials is a 2-D array ``coefs`` with one polynomial per row, coefficients in ascending
powers. The finders return ``(row, root)``: the row of each root found and the root, sorted by row then
root, with roots closer than ``DEDUP_TOL`` within one row merged.

  bracketed_roots_in  sign changes on a grid, every cell where p' changes sign split at its interior
                      extremum, then bisection and Newton kept inside each bracket;
  companion_roots_in  batched companion-matrix eigenvalues polished by Newton (slower; a cross-check).

A root is kept when |p(x)| <= RESIDUAL_TOL times the sum of the magnitudes of the coefficients (the
scale of the rounding error of p near |x| <= 1).
"""

from __future__ import annotations

import numpy as np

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


def bracketed_roots_in(coefs, lo, hi, n_grid=100, chunk=16384):
    """Real roots in (lo, hi) of each row's polynomial by sign changes on a grid of n_grid points, then
    bisection and Newton kept inside the bracket.

    Two roots inside one grid cell are caught by splitting every cell where p' changes sign at its
    interior extremum (Newton on p'); only a cell holding two extrema of p can hide a pair of roots.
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
