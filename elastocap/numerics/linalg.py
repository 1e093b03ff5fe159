"""Sparse patterns and the factorisation of Newton matrices (no physics here).

A ``Pattern`` is the fixed sparsity of a Jacobian: entries ``(rows, cols)``, repeats allowed and summed. A
problem builds it once; every Jacobian is then a vector of values on it, so that assembling one costs a
few vector operations. Two factorisations:

* ``SparseLU``: SuperLU (``scipy.sparse.linalg.splu``) on the CSC matrix, for any pattern;
* ``BorderedBandedLU``: for matrices that are banded except for their last ``n_border`` rows and columns
  (the dynamic problem: nodal unknowns in node order, then Zm, theta_d^2, Zc). The banded block is
  factored by LAPACK ``dgbtrf`` and the border by its Schur complement (a k x k dense system), which costs
  a few banded solves instead of a general sparse LU with fill-in.

docs/newton.md states the bordered banded factorisation and its solves step by step (F1-F4, S1-S3), the
description that ``elastocap/dynamics/newton.c`` (``native.NativeLU``) implements too.
"""

from __future__ import annotations

import numpy as np


def _lapack():
    """scipy's LAPACK wrappers (dgbtrf, dgbtrs), imported on first use: scipy.linalg is slow to import, and runs
    whose factorisations are compiled (``native.NativeLU``) never need it (docs/decisions/measured-choices.md)."""
    from scipy.linalg.lapack import dgbtrf, dgbtrs

    return dgbtrf, dgbtrs


def band_storage(J, fill=False, entries=None):
    """(ab, kl, ku): the square matrix J, whose nonzeros lie in a band, in LAPACK's column-major band storage:
    element (i, j) at row ku + i - j of ab, or kl + ku + i - j with ``fill`` (the kl rows above that dgbtrf
    needs for its fill-in). ``entries``: (rows, cols) of every place J can be nonzero (its pattern), so that only
    those are searched; the band is that of J's nonzeros either way."""
    if entries is None:
        r, c = np.nonzero(J)
    else:
        r, c = entries
        nonzero = J[r, c] != 0
        r, c = r[nonzero], c[nonzero]
    kl, ku = int(max(0, (r - c).max())), int(max(0, (c - r).max()))
    top = kl if fill else 0
    ab = np.zeros((top + kl + ku + 1, J.shape[0]), order="F")
    ab[top + ku + r - c, c] = J[r, c]
    return ab, kl, ku


class SingularMatrix(RuntimeError):
    """The Newton matrix could not be factored."""


class Pattern:
    """Fixed sparsity (rows, cols) of an (n_rows, n_cols) matrix; repeated entries are summed."""

    def __init__(self, rows, cols, shape):
        self.rows = np.asarray(rows, dtype=np.int64)
        self.cols = np.asarray(cols, dtype=np.int64)
        self.shape = tuple(shape)
        linear = self.rows * self.shape[1] + self.cols
        unique, self._inverse = np.unique(linear, return_inverse=True)
        self._csr_indices = (unique % self.shape[1]).astype(np.int32)
        self._csr_indptr = np.searchsorted(unique // self.shape[1], np.arange(self.shape[0] + 1)).astype(np.int32)
        self._nnz = unique.size

    @property
    def size(self) -> int:
        return self.rows.size

    def csr(self, values):
        """The matrix as a ``scipy.sparse.csr_matrix`` (scipy.sparse is loaded here, not by the solver's path)."""
        import scipy.sparse as sp

        data = np.bincount(self._inverse, weights=values, minlength=self._nnz)
        return sp.csr_matrix((data, self._csr_indices, self._csr_indptr), shape=self.shape)

    def matvec(self, values, x) -> np.ndarray:
        """A @ x."""
        return np.bincount(self.rows, weights=values * x[self.cols], minlength=self.shape[0])

    def dense(self, values, rows=None, cols=None) -> np.ndarray:
        """The matrix, or its submatrix on the given rows and columns (in their order), as a dense array."""
        rows = np.arange(self.shape[0]) if rows is None else np.asarray(rows)
        cols = np.arange(self.shape[1]) if cols is None else np.asarray(cols)
        row_at = np.full(self.shape[0], -1)
        col_at = np.full(self.shape[1], -1)
        row_at[rows] = np.arange(rows.size)
        col_at[cols] = np.arange(cols.size)
        r, c = row_at[self.rows], col_at[self.cols]
        keep = (r >= 0) & (c >= 0)
        return np.bincount(r[keep] * cols.size + c[keep], weights=np.asarray(values, dtype=float)[keep],
                           minlength=rows.size * cols.size).reshape(rows.size, cols.size)

    def matvec_abs(self, values, x) -> np.ndarray:
        """|A| @ x for x >= 0 (with repeated entries counted separately: an upper bound of |A| @ x)."""
        return self.matvec(np.abs(values), x)


class SparseLU:
    """SuperLU factorisation of the matrix with ``values`` on ``pattern``."""

    def __init__(self, pattern: Pattern, values):
        import scipy.sparse.linalg as spla

        try:
            self._lu = spla.splu(pattern.csr(values).tocsc())
        except RuntimeError as exc:
            raise SingularMatrix(str(exc)) from exc

    def solve(self, rhs):
        return self._lu.solve(rhs)


class BorderedBandedLayout:
    """Storage map of a pattern that is banded in its first ``n - n_border`` rows and columns."""

    def __init__(self, pattern: Pattern, n_border: int):
        n = pattern.shape[0]
        if pattern.shape[1] != n:
            raise ValueError("square matrices only")
        nb = n - n_border
        r, c = pattern.rows, pattern.cols
        inner = (r < nb) & (c < nb)
        self.kl = int(max(0, np.max(r[inner] - c[inner])))
        self.ku = int(max(0, np.max(c[inner] - r[inner])))
        self.ldab = 2 * self.kl + self.ku + 1
        self.n, self.nb, self.k = n, nb, n_border
        self._inner = np.flatnonzero(inner)
        self._inner_index = (self.kl + self.ku + r[inner] - c[inner]) * nb + c[inner]
        self._right = np.flatnonzero((r < nb) & (c >= nb))
        self._right_index = r[self._right] * n_border + (c[self._right] - nb)
        self._bottom = np.flatnonzero(r >= nb)
        self._bottom_index = (r[self._bottom] - nb) * n + c[self._bottom]

    def entry_maps(self):
        """(entries, positions) of the banded block, the right border and the bottom rows, as ``blocks`` sums
        them: value ``entries[i]`` of the pattern goes to flat position ``positions[i]`` of its block."""
        return (self._inner, self._inner_index, self._right, self._right_index, self._bottom, self._bottom_index)

    def blocks(self, values):
        ab = np.bincount(self._inner_index, weights=values[self._inner],
                         minlength=self.ldab * self.nb).reshape(self.ldab, self.nb)
        right = np.bincount(self._right_index, weights=values[self._right],
                            minlength=self.nb * self.k).reshape(self.nb, self.k)
        bottom = np.bincount(self._bottom_index, weights=values[self._bottom],
                             minlength=self.k * self.n).reshape(self.k, self.n)
        return ab, right, bottom


class BorderedBandedLU:
    """LU of [[A11, A12], [A21, A22]] with A11 banded: A11 by dgbtrf, then the Schur complement of A22
    (docs/newton.md, F1-F4; ``solve`` S1-S3)."""

    def __init__(self, layout: BorderedBandedLayout, values, refine_with: Pattern | None = None):
        self.layout = layout
        self._matrix = (refine_with, np.array(values, dtype=float)) if refine_with is not None else None
        ab, right, bottom = layout.blocks(values)
        self._lu, self._piv, info = _lapack()[0](ab, layout.kl, layout.ku, overwrite_ab=1)
        if info != 0:
            raise SingularMatrix(f"banded block singular (dgbtrf info {info})")
        nb = layout.nb
        self._X = self._banded_solve(right)
        self._A21 = bottom[:, :nb]
        schur = bottom[:, nb:] - self._A21 @ self._X
        try:
            self._schur_inverse = np.linalg.inv(schur)
        except np.linalg.LinAlgError as exc:
            raise SingularMatrix(f"Schur complement: {exc}") from exc
        if not np.all(np.isfinite(self._schur_inverse)):
            raise SingularMatrix("Schur complement singular")

    def _banded_solve(self, b):
        x, info = _lapack()[1](self._lu, self.layout.kl, self.layout.ku, b, self._piv)
        if info != 0:
            raise SingularMatrix(f"dgbtrs info {info}")
        return x

    def _solve(self, rhs):
        nb = self.layout.nb
        x1 = self._banded_solve(rhs[:nb].reshape(-1, 1))[:, 0]
        x2 = self._schur_inverse @ (rhs[nb:] - self._A21 @ x1)
        return np.concatenate([x1 - self._X @ x2, x2])

    def solve(self, rhs):
        """x with A x = rhs; with ``refine_with`` (the matrix's pattern) one step of iterative refinement, for
        borders whose Schur complement is ill-conditioned (columns Zm and Zc, which enter mostly as Zm - Zc)."""
        x = self._solve(rhs)
        if self._matrix is not None:
            pattern, values = self._matrix
            x = x + self._solve(rhs - pattern.matvec(values, x))
        return x
