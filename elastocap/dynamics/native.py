"""The compiled Newton iterations of ``newton.c`` bound to one dynamic problem (``ElastocapillaryProblem``), and
the one declaration of their C interface.

``NEWTON_DATA`` (the fields of the struct ``elastocap_newton_data``) and ``PROTOTYPES`` (the exported functions)
are declared here once: ``NewtonData`` and every function's ``argtypes`` are made from them, and ``c_header``
writes them as C, with the state layout of ``elastocap.dynamics.layout`` as macros, ahead of ``newton.c`` in the
generated source (``codegen.source``). ``newton.c`` has no declaration of its own: it defines the functions
declared here (the compiler refuses a definition that does not match) and reads the layout through the macros.

``codegen.compile_functions`` builds the library beside the generated residual; ``NativeNewton`` passes the
problem's sizes, layout and parameters, the stepper's kept factorisation (a ``NativeLU``, made by ``newton.c``
too), the magnitudes of the last linearisation (for the row scale) and one step's BDF terms through one
``ctypes`` call per Newton solve. Both implementations follow docs/newton.md: ``newton.c`` against
``numerics.bdf.newton_iterations`` and ``numerics.linalg.BorderedBandedLU``, results equal to rounding.
"""

from __future__ import annotations

import ctypes

import numpy as np

from elastocap.dynamics.layout import FIELDS, KINDS, N_FIELDS
from elastocap.numerics.bdf import ROW_SCALE_FLOOR, Iterations
from elastocap.numerics.linalg import BorderedBandedLayout, BorderedBandedLU, SingularMatrix, band_storage

STRUCT = "elastocap_newton_data"
NEWTON_DATA = (
    ("n", "long long", "unknowns, rows of the Newton matrix"),
    ("nb", "long long", "rows of the banded block A11"),
    ("k", "long long", "rows of the border"),
    ("kl", "long long", "lower bandwidth of A11"),
    ("ku", "long long", "upper bandwidth of A11"),
    ("ldab", "long long", "rows of the band storage, 2 kl + ku + 1"),
    ("m", "long long", "conserved quantities g"),
    ("izm", "long long", "position of zm in the state (StateLayout.izm)"),
    ("izc", "long long", "position of zc (StateLayout.izc), -1 without"),
    ("n_nodes", "long long", "nodes (StateLayout.n_nodes)"),
    ("with_film", "long long", "1: the film model (every gap positive), 0: sharp (every mean gap)"),
    ("max_newton", "long long", "iterations after the first residual"),
    ("n_rg", "long long", "entries of dR/dgdot"),
    ("a0", "double", "BDF coefficient of g at the new time"),
    ("damping", "double", "factor of every correction"),
    ("tol", "double", "converged below this relative residual"),
    ("slow_factor", "double", "stalled above this factor times the previous relative residual"),
    ("zc_slack", "double", "least admissible zc is -zc_slack (ElastocapillaryProblem.admissible)"),
    ("lu", "const double *", "dgbtrf factors of A11, column-major ldab x nb"),
    ("piv", "const int *", "dgbtrf pivots, 0-based"),
    ("X", "const double *", "A11^-1 A12, row-major nb x k"),
    ("A21", "const double *", "row-major k x nb"),
    ("schur_inverse", "const double *", "(A22 - A21 X)^-1, row-major k x k"),
    ("ghist", "const double *", "BDF history terms of g, m entries"),
    ("p", "const double *", "parameters of the residual (ElastocapillaryProblem.p)"),
    ("abs_A_by_group", "const double *", "row-major n x ELASTOCAP_N_KINDS: sum of |dR_i/dy_j| over the unknowns j "
                                         "of a kind"),
    ("rg_rows", "const long long *", "rows of the entries of dR/dgdot"),
    ("rg_cols", "const long long *", "columns of the entries of dR/dgdot"),
    ("abs_Rg", "const double *", "|dR/dgdot| on (rg_rows, rg_cols), n_rg entries"),
)
"""The fields of ``elastocap_newton_data``, in order: (name, C type, meaning)."""

_LL, _LLP, _DP, _CDP = "long long", "const long long *", "double *", "const double *"
_DATA = f"const {STRUCT} *"
PROTOTYPES = (
    ("newton", "int", (("d", _DATA), ("y", _DP), ("R", _DP), ("g", _DP), ("out", _DP))),
    ("factorise", "int", (("nb", _LL), ("k", _LL), ("kl", _LL), ("ku", _LL), ("ldab", _LL),
                          ("n_inner", _LL), ("inner", _LLP), ("inner_index", _LLP),
                          ("n_right", _LL), ("right", _LLP), ("right_index", _LLP),
                          ("n_bottom", _LL), ("bottom", _LLP), ("bottom_index", _LLP), ("values", _CDP),
                          ("lu", _DP), ("piv", "int *"), ("X", _DP), ("A21", _DP), ("schur_inverse", _DP),
                          ("work", _DP))),
    ("solve", "void", (("d", _DATA), ("rhs", _CDP), ("x", _DP), ("work", _DP))),
    ("gbsv", "int", (("n", _LL), ("kl", _LL), ("ku", _LL), ("ldab", _LL), ("lu", _DP), ("piv", "int *"),
                     ("b", _DP))),
)
"""The functions ``newton.c`` exports, as ``ELASTOCAP_<NAME>`` (the symbol ``prefix + name``): (name, C return
type, ((parameter, C type), ...)). What each computes: ``newton.c`` and docs/newton.md."""
RESIDUAL = (("RESIDUAL", "bdf_residual"), ("RESIDUAL_WORK", "bdf_residual_work"))
"""The generated CasADi functions ``newton.c`` calls: (macro, function name after the prefix)."""

_C_TYPES = {"long long": ctypes.c_longlong, "double": ctypes.c_double, "int": ctypes.c_int, "void": None}


def _ctype(c_type: str):
    """The ``ctypes`` type of a C type of ``NEWTON_DATA`` or ``PROTOTYPES``: every pointer an address, but the
    struct's, which is ``POINTER(NewtonData)``."""
    if c_type == _DATA:
        return ctypes.POINTER(NewtonData)
    return ctypes.c_void_p if c_type.endswith("*") else _C_TYPES[c_type]


def _declarator(c_type: str, name: str) -> str:
    return f"{c_type}{name}" if c_type.endswith("*") else f"{c_type} {name}"


class NewtonData(ctypes.Structure):
    """``elastocap_newton_data``: the fields of ``NEWTON_DATA``."""

    _fields_ = [(name, _ctype(c_type)) for name, c_type, _ in NEWTON_DATA]


def c_macros(prefix: str) -> list[tuple[str, str]]:
    """(name, value) of the macros ``newton.c`` is compiled with: the exported and called symbols, the state layout
    (``layout.FIELDS``, ``layout.KINDS``: the kinds begin with the fields) and the row scale's floor."""
    out = [(f"ELASTOCAP_{name.upper()}", prefix + name) for name, _, _ in PROTOTYPES]
    out += [(f"ELASTOCAP_{macro}", prefix + name) for macro, name in RESIDUAL]
    out.append(("ELASTOCAP_N_FIELDS", str(N_FIELDS)))
    out += [(f"ELASTOCAP_FIELD_{name.upper()}", str(i)) for i, name in enumerate(FIELDS)]
    out.append(("ELASTOCAP_N_KINDS", str(len(KINDS))))
    out += [(f"ELASTOCAP_KIND_{name.upper()}", str(i)) for i, name in enumerate(KINDS)]
    out.append(("ELASTOCAP_ROW_SCALE_FLOOR", repr(ROW_SCALE_FLOOR)))
    return out


def c_header(prefix: str) -> str:
    """The C declarations of ``newton.c``'s interface for the symbols of ``prefix``: ``c_macros``, the struct of
    ``NEWTON_DATA`` and the prototypes of ``PROTOTYPES``."""
    lines = ["/* The interface of newton.c, written by elastocap/dynamics/native.py (c_header). */"]
    lines += [f"#define {name} {value}" for name, value in c_macros(prefix)]
    lines.append("typedef struct {")
    lines += [f"    {_declarator(c_type, name)}; /* {doc} */" for name, c_type, doc in NEWTON_DATA]
    lines.append(f"}} {STRUCT};")
    for name, restype, params in PROTOTYPES:
        args = ", ".join(_declarator(c_type, p) for p, c_type in params)
        lines.append(f"{restype} ELASTOCAP_{name.upper()}({args});")
    return "\n".join(lines) + "\n"


class Library:
    """The functions of ``PROTOTYPES`` in a loaded library (``ctypes.CDLL``) under ``prefix``, by name, with
    their argument and return types."""

    def __init__(self, cdll, prefix: str):
        for name, restype, params in PROTOTYPES:
            function = getattr(cdll, prefix + name)
            function.argtypes = [_ctype(c_type) for _, c_type in params]
            function.restype = _C_TYPES[restype]
            setattr(self, name, function)


def entry_arguments(layout: BorderedBandedLayout):
    """(arrays, arguments): the entry maps of ``layout`` as ``factorise`` takes them (count, entries, positions
    for the banded block, the right border and the bottom rows; band positions in the column-major storage), and
    the arrays they point into (kept alive with them)."""
    maps = list(layout.entry_maps())
    row, col = np.divmod(maps[1], layout.nb)
    maps[1] = row + col * layout.ldab
    arrays = [np.ascontiguousarray(a, dtype=np.int64) for a in maps]
    arguments = []
    for entries, positions in zip(arrays[::2], arrays[1::2]):
        arguments += [entries.size, entries.ctypes.data, positions.ctypes.data]
    return arrays, arguments


class NativeLU(BorderedBandedLU):
    """``linalg.BorderedBandedLU`` computed by ``newton.c`` (``factorise``, without refinement): the same factors
    to rounding; ``solve`` by LAPACK on them, ``native_solve`` by ``newton.c`` (the compiled iterations solve in C)."""

    def __init__(self, layout: BorderedBandedLayout, values, library: Library, arguments):
        self.layout = layout
        self._matrix = None
        self._library = library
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
        self._work = memory[ends[3]:]
        values = np.ascontiguousarray(values, dtype=float)
        self.addresses = (address, self._piv.ctypes.data, *(address + 8 * e for e in ends[:3]))
        info = library.factorise(nb, k, layout.kl, layout.ku, ldab, *arguments, values.ctypes.data,
                                 *self.addresses, address + 8 * ends[3])
        if info > 0:
            raise SingularMatrix(f"banded block singular (zero pivot in column {info})")
        if info < 0:
            raise SingularMatrix("Schur complement singular")
        self.data = NewtonData(n=n, nb=nb, k=k, kl=layout.kl, ku=layout.ku, ldab=ldab)
        self.data.lu, self.data.piv, self.data.X, self.data.A21, self.data.schur_inverse = self.addresses

    def native_solve(self, rhs):
        """x with A x = rhs by ``newton.c``'s solve, the one of its iterations (``solve`` is LAPACK's on the same
        factors, as ``BorderedBandedLU.solve``)."""
        rhs = np.ascontiguousarray(rhs, dtype=float)
        x = np.empty(self.layout.n)
        self._library.solve(ctypes.byref(self.data), rhs.ctypes.data, x.ctypes.data, self._work.ctypes.data)
        return x


class NativeNewton:
    """``problem.iterations`` (the stepper's contract) and ``problem.factorise`` through a compiled ``Library``."""

    def __init__(self, library: Library, problem):
        if problem.n_groups != len(KINDS):
            raise ValueError("the row scale's groups are not the kinds of unknown of layout.KINDS")
        self._library, self._newton = library, library.newton
        lay = problem.layout
        banded = problem.banded
        self._banded = banded
        self._index_arrays, self._arguments = entry_arguments(banded)
        self._problem = problem
        self._p = np.ascontiguousarray(problem.p, dtype=float)
        self._rg = [np.ascontiguousarray(a, dtype=np.int64) for a in problem.gdot_pattern_entries()]
        self._data = NewtonData(n=lay.size, nb=banded.nb, k=banded.k, kl=banded.kl, ku=banded.ku, ldab=banded.ldab,
                                m=problem.m, izm=lay.izm, izc=-1 if lay.izc is None else lay.izc,
                                n_nodes=lay.n_nodes, with_film=problem.film is not None, zc_slack=problem.zc_slack,
                                n_rg=self._rg[0].size, p=self._p.ctypes.data,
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
        info = self._library.gbsv(n, kl, ku, ab.shape[0], ab.ctypes.data, piv.ctypes.data, x.ctypes.data)
        if info != 0:
            raise SingularMatrix(f"plate block singular (zero pivot in column {info})")
        return x

    def factorise(self, values):
        return NativeLU(self._banded, values, self._library, self._arguments)

    def __call__(self, factorisation, y, a0, ghist, damping, tol, max_newton, slow_factor):
        """``numerics.bdf.newton_iterations`` from y with the kept factorisation: its ``Iterations``, or None
        where the factorisation is not a ``NativeLU`` (regime III's refined one)."""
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
        status = self._newton(self._pointer, *self._pointers)
        if status < 0:
            return None
        g = self._g.copy() if out[0] < np.inf else None
        return Iterations(status == 1, self._y.copy(), g, float(out[0]), int(out[1]), int(out[2]), float(out[3]))
