"""The two implementations of docs/newton.md against each other, and their C interface declared once.

Python (``numerics.bdf.newton_iterations``, ``numerics.linalg.BorderedBandedLU``) and C (``dynamics/newton.c``
through ``dynamics.native``) on the same inputs: random bordered banded matrices (F1-F4, S1-S2), random band
systems (``ELASTOCAP_GBSV``), the matrix of a dynamic problem, and every Newton solve of a film and a sharp run
with variants that stop for every reason of N3-N7. The struct and the prototypes exist once, in ``native.py``;
``newton.c`` reads the state layout from ``layout.py`` through the macros ``native.c_header`` writes."""

import ctypes
import math
import re
import subprocess

import casadi as ca
import numpy as np
import pytest

from elastocap.dynamics import codegen, native
from elastocap.dynamics.contact_model import FilmParameters
from elastocap.dynamics.layout import FIELDS, KINDS, N_FIELDS, StateLayout
from elastocap.dynamics.native import NativeLU, NativeNewton
from elastocap.dynamics.problem import N_GROUPS, ElastocapillaryProblem, solve_banded_dense
from elastocap.dynamics.simulate import simulate
from elastocap.numerics.bdf import newton_iterations
from elastocap.numerics.linalg import BorderedBandedLayout, BorderedBandedLU, Pattern, SingularMatrix
from helpers import FIG4C

N_NODES = 11
needs_compiler = pytest.mark.skipif(codegen.compiler() is None, reason="no C compiler")
NEWTON_C = codegen.NEWTON_SOURCE.read_text()


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("casadi_cache")


@pytest.fixture
def compiled_env(cache, monkeypatch):
    monkeypatch.setenv(codegen.ENV_CACHE, str(cache))
    monkeypatch.setenv(codegen.ENV_SWITCH, "1")


def _problem(regime="I", film=True):
    return ElastocapillaryProblem(20.0, 2.0, k=0.01, n_nodes=N_NODES, regime=regime,
                                  film=FilmParameters(0.01, 1.0) if film else None)


def _code(text):
    """C text without its comments."""
    return re.sub(r"/\*.*?\*/", "", text, flags=re.S)


# ---- the interface, declared once ------------------------------------------------------------------------------
def _struct_fields(header):
    body = re.search(r"typedef struct \{\n(.*?)\n\} elastocap_newton_data;", header, re.S).group(1)
    return [re.match(r"\s+(.*?)\s*(\w+); /\*", line).groups() for line in body.splitlines()]


def test_the_struct_is_declared_once_and_ctypes_agrees():
    header = native.c_header("p_")
    fields = _struct_fields(header)
    assert [(c_type.strip(), name) for name, c_type, _ in native.NEWTON_DATA] == fields
    expected = {"long long": ctypes.c_longlong, "double": ctypes.c_double}
    assert [name for name, _ in native.NewtonData._fields_] == [name for _, name in fields]
    for (name, ctype), (c_type, _) in zip(native.NewtonData._fields_, fields):
        assert ctype is (ctypes.c_void_p if c_type.endswith("*") else expected[c_type]), name
    code = _code(NEWTON_C)
    assert "typedef" not in code and not re.search(r"struct\s*\{", code)
    assert "#define ELASTOCAP_" not in code and "elastocap_newton_data;" not in code


@needs_compiler
def test_the_compiled_struct_has_the_ctypes_offsets(tmp_path):
    """sizeof and every field's offset of the generated declaration, compiled, against ``NewtonData``'s."""
    names = [name for name, _, _ in native.NEWTON_DATA]
    body = "".join(f"    out[{i + 1}] = offsetof(elastocap_newton_data, {name});\n" for i, name in enumerate(names))
    source = tmp_path / "offsets.c"
    source.write_text("#include <stddef.h>\n" + native.c_header("p_")
                      + f"void offsets(long long *out) {{\n    out[0] = sizeof(elastocap_newton_data);\n{body}}}\n")
    library = tmp_path / "offsets.so"
    subprocess.run([*codegen.compiler(), "-shared", "-fPIC", "-o", str(library), str(source)], check=True)
    out = (ctypes.c_longlong * (len(names) + 1))()
    ctypes.CDLL(str(library)).offsets(out)
    assert out[0] == ctypes.sizeof(native.NewtonData)
    assert list(out[1:]) == [getattr(native.NewtonData, name).offset for name in names]


_RESIDUAL_STUBS = """int p_bdf_residual(const double **arg, double **res, long long *iw, double *w, int mem);
int p_bdf_residual_work(long long *sz_arg, long long *sz_res, long long *sz_iw, long long *sz_w);
"""


def _syntax_errors(tmp_path, newton_c):
    source = tmp_path / "newton_check.c"
    source.write_text(_RESIDUAL_STUBS + native.c_header("p_") + newton_c)
    run = subprocess.run([*codegen.compiler(), "-fsyntax-only", "-Werror", str(source)], capture_output=True,
                         text=True)
    return run.returncode != 0


@needs_compiler
def test_newton_c_defines_what_is_declared_and_the_compiler_holds_it_to_that(tmp_path):
    """Every function of ``PROTOTYPES`` is defined once in newton.c, and a definition that differs from its
    generated prototype does not compile."""
    for name, _, params in native.PROTOTYPES:
        assert len(re.findall(rf"^\w+ ELASTOCAP_{name.upper()}\(", NEWTON_C, re.M)) == 1, name
    assert not _syntax_errors(tmp_path, NEWTON_C)
    changed = NEWTON_C.replace("int ELASTOCAP_GBSV(long long n, long long kl, long long ku, long long ldab,",
                               "int ELASTOCAP_GBSV(long long n, long long kl, long long ku, int ldab,")
    assert changed != NEWTON_C and _syntax_errors(tmp_path, changed)


def test_newton_c_reads_the_layout_from_layout_py():
    """The macros are layout.py's; newton.c uses them, indexes the state and the kinds with no number of its own
    and has no constant of the Python's (the row scale's floor, the slack of Zc) as a literal."""
    macros = dict(native.c_macros("p_"))
    assert macros["ELASTOCAP_N_FIELDS"] == str(N_FIELDS) and macros["ELASTOCAP_N_KINDS"] == str(len(KINDS))
    for i, name in enumerate(FIELDS):
        assert macros[f"ELASTOCAP_FIELD_{name.upper()}"] == macros[f"ELASTOCAP_KIND_{name.upper()}"] == str(i)
    for name in KINDS:
        assert macros[f"ELASTOCAP_KIND_{name.upper()}"] == str(KINDS.index(name))
    code = _code(NEWTON_C)
    for macro in ("ELASTOCAP_N_FIELDS", "ELASTOCAP_FIELD_H", "ELASTOCAP_N_KINDS", "ELASTOCAP_KIND_ZM",
                  "ELASTOCAP_KIND_THETA_SQ", "ELASTOCAP_KIND_ZC", "ELASTOCAP_ROW_SCALE_FLOOR"):
        assert macro in code, macro
    assert "n_fields" not in code and "n_groups" not in code
    state_indices = re.findall(r"\b(?:y|H|sizes)\[([^\]]*)\]", code)
    assert state_indices and not [i for i in state_indices if re.search(r"\b(?:[2-9]|\d{2,})\b", i)]
    assert set(re.findall(r"\b\d+\.\d*(?:e[-+]?\d+)?|\b\d+e[-+]?\d+", code)) <= {"0.0", "1.0"}
    for regime in ("I", "III"):
        lay = StateLayout(N_NODES, regime)
        kinds = lay.kinds()
        assert list(kinds[: N_FIELDS]) == list(range(N_FIELDS)) and kinds.max() < N_GROUPS == len(KINDS)
        assert [KINDS[kinds[i]] for i in lay.globals] == list(lay.global_names)


def test_the_header_is_part_of_the_compiled_source():
    """The declarations are in the source whose hash keys the compile cache (``codegen.library``)."""
    x = ca.SX.sym("x")
    text = codegen.source([ca.Function("p_bdf_residual", [x], [x])], "p_")
    assert native.c_header("p_") + NEWTON_C in text


# ---- the factorisation and the solves -------------------------------------------------------------------------
def _bordered(rng, nb, k, kl, ku):
    """A random pattern banded (kl, ku) in its first nb rows and columns with a border of k, some entries
    repeated, and values on it."""
    i, j = np.meshgrid(np.arange(nb), np.arange(nb), indexing="ij")
    band = (i - j <= kl) & (j - i <= ku)
    keep = band & ((rng.random((nb, nb)) < 0.7) | (i == j) | ((i - j == kl) & (j == 0)) | ((j - i == ku) & (i == 0)))
    rows, cols = [i[keep]], [j[keep]]
    right = rng.random((nb, k)) < 0.4
    r, c = np.nonzero(right)
    rows.append(r)
    cols.append(nb + c)
    r, c = np.nonzero((rng.random((k, nb + k)) < 0.5) | (np.arange(nb + k) == nb + np.arange(k)[:, None]))
    rows.append(nb + r)
    cols.append(c)
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    again = rng.random(rows.size) < 0.1
    rows, cols = np.concatenate([rows, rows[again]]), np.concatenate([cols, cols[again]])
    pattern = Pattern(rows, cols, (nb + k, nb + k))
    return pattern, rng.normal(size=rows.size)


def _native_lu(library, layout, values):
    arrays, arguments = native.entry_arguments(layout)
    lu = NativeLU(layout, values, library, arguments)
    return lu, arrays


@needs_compiler
@pytest.mark.parametrize("seed", range(12))
def test_random_bordered_banded_factors_and_solves_agree(seed, compiled_env):
    """F1-F4 and S2 on random matrices: the same pivots and factors to rounding, X, S^-1 and the solves to
    rounding times the condition numbers of A, A11 and S."""
    rng = np.random.default_rng(seed)
    nb, k, kl, ku = int(rng.integers(6, 40)), int(rng.integers(1, 4)), int(rng.integers(1, 6)), int(rng.integers(1, 8))
    pattern, values = _bordered(rng, nb, k, kl, ku)
    layout = BorderedBandedLayout(pattern, k)
    assert (layout.kl, layout.ku) == (kl, ku)
    library = _problem().iterations._library
    (c, _), python = _native_lu(library, layout, values), BorderedBandedLU(layout, values)
    np.testing.assert_array_equal(c._piv, python._piv)
    np.testing.assert_array_equal(c._A21, python._A21)
    np.testing.assert_allclose(c._lu, python._lu, rtol=1e-12, atol=1e-13 * np.abs(python._lu).max())
    A = pattern.dense(values)
    conditions = [np.linalg.cond(a) for a in (A, A[:nb, :nb], python._schur_inverse)]
    rounding = 100 * np.finfo(float).eps * sum(conditions)  # the bordered solve's error grows with each
    for name in ("_X", "_schur_inverse"):
        a, b = getattr(c, name), getattr(python, name)
        assert np.abs(a - b).max() <= rounding * np.abs(b).max(), name
    rhs = rng.normal(size=nb + k)
    x = python.solve(rhs)
    for other in (c.native_solve(rhs), c.solve(rhs)):
        assert np.abs(other - x).max() <= rounding * np.abs(x).max()
    assert np.abs(A @ x - rhs).max() <= rounding * np.abs(A).sum(axis=1).max() * np.abs(x).max()


@needs_compiler
def test_singular_matrices_are_refused_by_both(compiled_env):
    rng = np.random.default_rng(5)
    pattern, values = _bordered(rng, 20, 2, 3, 4)
    layout = BorderedBandedLayout(pattern, 2)
    library = _problem().iterations._library
    zero_column = np.where((pattern.cols == 7) & (pattern.rows < 20), 0.0, values)
    zero_schur = np.where(pattern.rows >= 20, 0.0, values)
    for singular in (zero_column, zero_schur):
        with pytest.raises(SingularMatrix):
            BorderedBandedLU(layout, singular)
        with pytest.raises(SingularMatrix):
            _native_lu(library, layout, singular)


@needs_compiler
@pytest.mark.parametrize("seed", range(6))
def test_random_band_systems_agree(seed, compiled_env):
    """``ELASTOCAP_GBSV`` (F1, S1) against LAPACK's dgbsv (``solve_banded_dense``)."""
    rng = np.random.default_rng(seed)
    n, kl, ku = int(rng.integers(5, 50)), int(rng.integers(1, 6)), int(rng.integers(1, 6))
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    J = np.where((i - j <= kl) & (j - i <= ku), rng.normal(size=(n, n)), 0.0)
    rhs = rng.normal(size=n)
    x = _problem().iterations.solve_banded(J, rhs)
    np.testing.assert_allclose(x, solve_banded_dense(J, rhs), rtol=1e-9, atol=1e-11 * np.abs(x).max())
    J[:, n // 2] = 0.0
    with pytest.raises(SingularMatrix):
        _problem().iterations.solve_banded(J, rhs)


@needs_compiler
@pytest.mark.parametrize("regime, film", [("I", True), ("II", False)])
def test_a_dynamic_problems_matrix_factors_alike(regime, film, compiled_env):
    """The Newton matrix of a dynamic problem: the same pivots, factors and solves to rounding; a zero matrix is
    refused as singular."""
    problem = _problem(regime, film)
    assert problem.iterations is not None
    y = problem.plate_state(0.3, np.linspace(-1.0, -3.0, problem.layout.n_nodes))
    A, Bm = problem.linearise(0.0, y, np.zeros(problem.m))
    values = A + 7.0 * Bm
    c, python = problem.factorise(values), BorderedBandedLU(problem.banded, values)
    assert isinstance(c, NativeLU)
    np.testing.assert_array_equal(c._piv, python._piv)
    np.testing.assert_allclose(c._lu, python._lu, rtol=1e-12, atol=1e-12 * np.abs(python._lu).max())
    rhs = np.random.default_rng(3).normal(size=problem.n_rows)
    for x in (c.solve(rhs), c.native_solve(rhs)):
        np.testing.assert_allclose(x, python.solve(rhs), rtol=1e-10, atol=1e-12 * np.abs(x).max())
        np.testing.assert_allclose(problem.pattern.matvec(values, x), rhs, atol=1e-9 * np.abs(rhs).max())
    with pytest.raises(SingularMatrix):
        problem.factorise(np.zeros_like(values))


# ---- the iterations ----------------------------------------------------------------------------------------------
class _CSolve:
    """A ``NativeLU`` whose ``solve`` is newton.c's (the one its iterations use), so that the Python iterations
    differ from the C ones only by the steps N0-N7 themselves."""

    def __init__(self, lu):
        self.solve = lu.native_solve


def _variants(args):
    """The call as the stepper made it, then with inputs that stop it for each other reason."""
    factorisation, y, a0, ghist, damping, tol, max_newton, slow_factor = args
    yield args
    yield factorisation, y, a0, ghist, damping, 0.0, max_newton, slow_factor
    yield factorisation, y, a0, ghist, damping, 0.0, 1, slow_factor
    yield factorisation, y, a0, ghist, damping, 0.0, max_newton, 0.0
    yield factorisation, y, a0, ghist, 1e6, tol, max_newton, slow_factor
    yield factorisation, np.full_like(y, np.nan), a0, ghist, damping, tol, max_newton, slow_factor


def _reason(out, max_newton):
    if out.converged:
        return "converged"
    if not out.residual < math.inf:
        return "not finite"
    if out.solves == out.iterations + 1:
        return "not admissible"
    return "out of iterations" if out.iterations == max_newton else "stalled"


def _assert_same(c, python):
    assert (c.converged, c.iterations, c.solves) == (python.converged, python.iterations, python.solves)
    np.testing.assert_array_equal(c.y, python.y)
    assert (c.g is None) == (python.g is None)
    if c.g is not None:
        np.testing.assert_array_equal(c.g, python.g)
    for a, b in ((c.residual, python.residual), (c.first, python.first)):
        assert a == b if math.isinf(b) else a == pytest.approx(b, rel=1e-12)


@needs_compiler
@pytest.mark.parametrize("case, contact", [(dict(E=23.0, B=2.0, k=0.009), "film"), (FIG4C, "sharp")])
def test_every_newton_solve_of_a_run_agrees(case, contact, compiled_env, monkeypatch):
    """At every Newton solve of a compiled run (the sharp one through regime II), the C iterations and
    ``newton_iterations`` on the same inputs and the same solves: the same outcome, iterate and counts, the
    residuals to rounding; and so for variants that stop for every reason."""
    real_call = NativeNewton.__call__
    reasons = {}

    def both(self, *args):
        out = real_call(self, *args)
        for variant in _variants(args):
            c = out if variant is args else real_call(self, *variant)
            fac, y, a0, ghist, damping, tol, max_newton, slow_factor = variant
            python = newton_iterations(self._problem, 0.0, _CSolve(fac), y, a0, ghist, damping, tol, max_newton,
                                       slow_factor)
            _assert_same(c, python)
            reason = _reason(c, max_newton)
            reasons[reason] = reasons.get(reason, 0) + 1
        return out

    monkeypatch.setattr(NativeNewton, "__call__", both)
    run = simulate(**case, contact=contact, n_nodes=N_NODES, rtol=1e-5, profile_times=[])
    assert run.n_steps > 50
    assert set(reasons) == {"converged", "not finite", "not admissible", "out of iterations", "stalled"}, reasons
    if contact == "sharp":
        assert "II" in set(run.trajectory["regime"])
