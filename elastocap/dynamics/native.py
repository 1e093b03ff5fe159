"""The compiled Newton iterations of ``newton.c`` bound to one dynamic problem (``ElastocapillaryProblem``).

``codegen.compile_functions`` builds them beside the generated residual; ``NativeNewton`` passes the problem's
sizes, layout and parameters, the stepper's kept factorisation (a ``NativeLU``, made by ``newton.c`` too), the
magnitudes of the last linearisation (for the row scale) and one step's BDF
terms through one ``ctypes`` call per Newton solve. It is ``numerics.bdf.VariableOrderBDF._iterate`` with the same
iteration and tests, and results equal to rounding.
"""

from __future__ import annotations

import ctypes

import numpy as np

from elastocap.dynamics.layout import N_FIELDS
from elastocap.numerics.linalg import BorderedBandedLayout, BorderedBandedLU, SingularMatrix, band_storage

_SIZES = ("n", "nb", "k", "kl", "ku", "ldab", "m", "izm", "izc", "n_nodes", "n_fields", "with_film", "max_newton",
          "n_groups", "n_rg")
_REALS = ("a0", "damping", "tol", "slow_factor")
_ARRAYS = ("lu", "piv", "X", "A21", "schur_inverse", "ghist", "p", "abs_A_by_group", "rg_rows", "rg_cols", "abs_Rg")


class NewtonData(ctypes.Structure):
    """``elastocap_newton_data`` of ``newton.c``, field for field."""

    _fields_ = ([(name, ctypes.c_longlong) for name in _SIZES] + [(name, ctypes.c_double) for name in _REALS]
                + [(name, ctypes.c_void_p) for name in _ARRAYS])


class NativeLU(BorderedBandedLU):
    """``linalg.BorderedBandedLU`` computed by ``newton.c`` (its factorise): the same factors and solves to
    rounding; ``solve`` by LAPACK on them (the compiled iterations solve in C)."""

    def __init__(self, layout: BorderedBandedLayout, values, factorise, indices):
        self.layout = layout
        self._matrix = None
        n, nb, k, ldab = layout.n, layout.nb, layout.k, layout.ldab
        ends = [ldab * nb]
        for size in (nb * k, k * nb, k * k, nb * k + k * n + k * k + nb):
            ends.append(ends[-1] + size)
        memory = np.zeros(ends[-1])
        address = memory.ctypes.data
        self._lu = memory[:ends[0]].reshape(nb, ldab).T
        self._X = memory[ends[0]:ends[1]].reshape(nb, k)
        self._A21 = memory[ends[1]:ends[2]].reshape(k, nb)
        self._schur_inverse = memory[ends[2]:ends[3]].reshape(k, k)
        self._piv = np.zeros(nb, dtype=np.int32)
        values = np.ascontiguousarray(values, dtype=float)
        self.addresses = (address, self._piv.ctypes.data, *(address + 8 * e for e in ends[:3]))
        info = factorise(nb, k, layout.kl, layout.ku, ldab, *indices, values.ctypes.data, *self.addresses,
                         address + 8 * ends[3])
        if info > 0:
            raise SingularMatrix(f"banded block singular (zero pivot in column {info})")
        if info < 0:
            raise SingularMatrix("Schur complement singular")


class NativeNewton:
    """``problem.iterations`` (the stepper's contract) and ``problem.factorise`` through the compiled functions
    ``newton.c`` exports."""

    def __init__(self, functions, problem):
        function, factorise, gbsv = functions
        function.argtypes = [ctypes.POINTER(NewtonData)] + [ctypes.c_void_p] * 4
        function.restype = ctypes.c_int
        factorise.argtypes = ([ctypes.c_longlong] * 5 + [ctypes.c_longlong, ctypes.c_void_p, ctypes.c_void_p] * 3
                              + [ctypes.c_void_p] * 7)
        factorise.restype = ctypes.c_int
        gbsv.argtypes = [ctypes.c_longlong] * 4 + [ctypes.c_void_p] * 3
        gbsv.restype = ctypes.c_int
        self._function, self._factorise, self._gbsv = function, factorise, gbsv
        lay, banded = problem.layout, problem.banded
        self._banded = banded
        maps = list(banded.entry_maps())
        row, col = np.divmod(maps[1], banded.nb)
        maps[1] = row + col * banded.ldab
        self._index_arrays = [np.ascontiguousarray(a, dtype=np.int64) for a in maps]
        self._indices = []
        for entries, positions in zip(self._index_arrays[::2], self._index_arrays[1::2]):
            self._indices += [entries.size, entries.ctypes.data, positions.ctypes.data]
        self._problem = problem
        self._p = np.ascontiguousarray(problem.p, dtype=float)
        self._rg = [np.ascontiguousarray(a, dtype=np.int64) for a in problem.gdot_pattern_entries()]
        self._data = NewtonData(n=lay.size, nb=banded.nb, k=banded.k, kl=banded.kl, ku=banded.ku, ldab=banded.ldab,
                                m=problem.m, izm=lay.izm, izc=-1 if lay.izc is None else lay.izc,
                                n_nodes=lay.n_nodes, n_fields=N_FIELDS, with_film=problem.film is not None,
                                n_groups=problem.n_groups, n_rg=self._rg[0].size, p=self._p.ctypes.data,
                                rg_rows=self._rg[0].ctypes.data, rg_cols=self._rg[1].ctypes.data)
        self._pointer = ctypes.byref(self._data)
        self._factors = None
        self._magnitudes = None
        self._y, self._R, self._g = np.empty(lay.size), np.empty(lay.size), np.empty(problem.m)
        self._ghist, self._out = np.empty(problem.m), np.zeros(4)
        self._pointers = [a.ctypes.data for a in (self._y, self._R, self._g, self._out)]
        self._data.ghist = self._ghist.ctypes.data

    def solve_banded(self, J, rhs, entries=None):
        """x with J x = rhs for a square J whose nonzeros lie in a band (``problem.solve_banded_dense`` in C:
        LAPACK dgbsv's algorithm; ``entries`` as ``linalg.band_storage``'s)."""
        ab, kl, ku = band_storage(J, fill=True, entries=entries)
        n = J.shape[0]
        piv = np.zeros(n, dtype=np.int32)
        x = np.array(rhs, dtype=float)
        info = self._gbsv(n, kl, ku, ab.shape[0], ab.ctypes.data, piv.ctypes.data, x.ctypes.data)
        if info != 0:
            raise SingularMatrix(f"plate block singular (zero pivot in column {info})")
        return x

    def factorise(self, values):
        return NativeLU(self._banded, values, self._factorise, self._indices)

    def __call__(self, factorisation, y, a0, ghist, damping, tol, max_newton, slow_factor):
        """``VariableOrderBDF._iterate`` from y: (converged, y, g, relative residual, iterations, solves, first relative
        residual), or None where the factorisation is not a ``NativeLU`` (regime III's refined one)."""
        if not isinstance(factorisation, NativeLU):
            return None
        d = self._data
        if self._factors is not factorisation:
            self._factors = factorisation
            d.lu, d.piv, d.X, d.A21, d.schur_inverse = factorisation.addresses
        magnitudes = self._problem.linearisation_magnitudes()
        if self._magnitudes is not magnitudes:
            self._magnitudes = magnitudes
            d.abs_A_by_group, d.abs_Rg = magnitudes[0].ctypes.data, magnitudes[1].ctypes.data
        self._ghist[:] = ghist
        d.a0, d.damping, d.tol, d.slow_factor, d.max_newton = a0, damping, tol, slow_factor, max_newton
        self._y[:] = y
        out = self._out
        status = self._function(self._pointer, *self._pointers)
        if status < 0:
            return None
        return status == 1, self._y.copy(), self._g.copy(), float(out[0]), int(out[1]), int(out[2]), float(out[3])
