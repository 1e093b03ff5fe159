"""CasADi functions as generated C, compiled once and cached on disk (``elastocap.dynamics.problem``).

``compile_functions`` writes the C source of a set of CasADi functions (``casadi.CodeGenerator``), compiles it
with the system C compiler into a shared library and loads each function back with ``casadi.external``. The
generated code evaluates the same expression graph as CasADi's SX virtual machine, operation for operation,
with the same libm; with floating-point contraction off (no fused multiply-add) and no fast-math its outputs
are the interpreter's doubles (tests/test_codegen.py: within 1e-15, and a run's final Zm within 1e-12).

The library is cached in ``cache_dir()`` (``$ELASTOCAP_CACHE``, else ``$XDG_CACHE_HOME/elastocap/casadi`` or
``~/.cache/elastocap/casadi``) under a hash of the source, the compiler, its version, the flags and the
machine type, so a changed equation or compiler compiles anew. A library is compiled in a temporary
directory and moved into place with ``os.replace`` while holding a lock on the cache: parallel jobs wait for
one compilation and never read a partial file.

Where no compiler is found or compilation fails, ``compile_functions`` returns None and prints a one-line
notice (once per process); the caller keeps the interpreted functions.

Which functions are generated (``generated()``): ``$ELASTOCAP_CODEGEN`` if set (``0``: none, ``1``: ``HOT``,
``all``: every function), else the process-wide setting of ``enable`` (none by default; the map and boundary
jobs choose by the map's size, ``for_runs``, docs/decisions/codegen.md).
"""

from __future__ import annotations

import contextlib
import ctypes
import hashlib
import os
import platform
import shlex
import shutil
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import casadi as ca

from elastocap.dynamics import native

CFLAGS = ("-O1", "-shared", "-fPIC", "-ffp-contract=off")
"""-O1: the calls as fast as at -O2 for less than half the compile (-O0 compiles faster but slows the
Jacobian; docs/decisions/codegen.md); -ffp-contract=off: no fused multiply-add, so the doubles are the
interpreter's."""
ENV_SWITCH = "ELASTOCAP_CODEGEN"
ENV_CACHE = "ELASTOCAP_CACHE"
HOT = ("bdf_residual", "diagnostics")
"""The functions called several times per step: the residual of every Newton iteration and the diagnostics of
every row. The Jacobian ``linearise``, called about once per two steps, is most of a full compile, so it is
left out (docs/decisions/codegen.md has the measurements; benchmarks/bench_codegen.py repeats them)."""
HOT_FROM_RUNS = 100
"""Runs of one set from which ``HOT`` pays for its cold compile (docs/decisions/codegen.md)."""
ALL_FROM_RUNS = 1000
"""Runs of one set from which compiling every function pays for the Jacobian's extra compile
(docs/decisions/codegen.md)."""
ALL = "all"

_chosen: tuple[str, ...] | str = ()
_noticed = False
_compiler_ids: dict[str, str] = {}


def enable(functions: tuple[str, ...] | str = HOT) -> None:
    """Generate C for ``functions`` (names, ``ALL``, or ``()`` for none) of the dynamic problems built from now
    on in this process, unless ``$ELASTOCAP_CODEGEN`` says otherwise."""
    global _chosen
    _chosen = functions if functions == ALL else tuple(functions)


def for_runs(n_runs: int) -> tuple[str, ...] | str:
    """The functions worth compiling for ``n_runs`` runs of one (regime, nodes, contact model) set sharing the
    cache: none, ``HOT`` from ``HOT_FROM_RUNS``, every function from ``ALL_FROM_RUNS``."""
    if n_runs >= ALL_FROM_RUNS:
        return ALL
    return HOT if n_runs >= HOT_FROM_RUNS else ()


def generated() -> tuple[str, ...] | str:
    """The functions to generate: a tuple of names, or ``ALL`` (module docstring)."""
    env = os.environ.get(ENV_SWITCH, "").strip().lower()
    if env in ("1", "true", "yes", "on", "hot"):
        return HOT
    if env == ALL:
        return ALL
    if env in ("0", "false", "no", "off", "none"):
        return ()
    if env:
        warnings.warn(f"${ENV_SWITCH}={env!r} is not 0, 1 or all: ignored", stacklevel=2)
    return _chosen


def cache_dir() -> Path:
    env = os.environ.get(ENV_CACHE)
    if env:
        return Path(env).expanduser()
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "elastocap" / "casadi"


def compiler() -> list[str] | None:
    """The C compiler's command: ``$CC`` (split as a shell would) or ``cc`` or ``gcc`` on PATH; None if none
    is found."""
    words = shlex.split(os.environ.get("CC", ""))
    if words:
        path = shutil.which(words[0])
        return [path, *words[1:]] if path else None
    for name in ("cc", "gcc"):
        path = shutil.which(name)
        if path:
            return [path]
    return None


def _notice(message: str) -> None:
    global _noticed
    if not _noticed:
        _noticed = True
        print(f"elastocap: {message}; CasADi's interpreter evaluates the dynamic problem", file=sys.stderr)


def _compiler_id(cc: list[str]) -> str:
    key = " ".join(cc)
    if key not in _compiler_ids:
        out = subprocess.run([*cc, "--version"], capture_output=True, text=True, timeout=60)
        _compiler_ids[key] = key + "\n" + out.stdout
    return _compiler_ids[key]


@contextlib.contextmanager
def _locked(path: Path):
    try:
        import fcntl
    except ImportError:  # no POSIX locks: the atomic replace alone keeps the cache whole
        yield
        return
    with open(path, "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def _renamed(fn: ca.Function, prefix: str) -> ca.Function:
    """``fn`` (an SX function) as ``prefix + name``: every library exports its own symbols."""
    inputs = fn.sx_in()
    return ca.Function(prefix + fn.name(), inputs, fn.call(inputs), fn.name_in(), fn.name_out())


DATA_FILES = ("newton.c",)
"""The files beside this module that it reads (the workflow's code hashes follow them: workflow/lib/code_closure.py)."""

NEWTON_SOURCE = Path(__file__).with_name(DATA_FILES[0])
"""The Newton iterations of one step and the factorisation of its matrix in C (``native.NativeNewton``), compiled with
a set that has ``bdf_residual``."""


def source(functions: list[ca.Function], prefix: str = "") -> str:
    """The C source of ``functions``; with their ``bdf_residual`` (named ``prefix + "bdf_residual"``), the Newton
    iterations of ``NEWTON_SOURCE`` on it, after the declarations of their interface (``native.c_header``)."""
    gen = ca.CodeGenerator("elastocap_generated.c")
    for fn in functions:
        gen.add(fn)
    text = gen.dump()
    if any(fn.name() == prefix + "bdf_residual" for fn in functions):
        text += "\n" + native.c_header(prefix) + NEWTON_SOURCE.read_text()
    return text


def library(functions: list[ca.Function], prefix: str) -> Path | None:
    """The cached shared library of ``functions`` (compiled if absent), named after ``prefix``; None, with the
    notice, if it cannot be built."""
    cc = compiler()
    if cc is None:
        _notice("no C compiler found ($CC, cc, gcc)")
        return None
    try:
        text = source(functions, prefix)
        digest = hashlib.sha256("\n".join([text, _compiler_id(cc), " ".join(CFLAGS), ca.__version__,
                                            platform.machine(), platform.system()]).encode())
        directory = cache_dir()
        directory.mkdir(parents=True, exist_ok=True)
        target = directory / f"{prefix}_{digest.hexdigest()[:24]}.so"
        if target.exists():
            return target
        with _locked(directory / ".lock"):
            if target.exists():
                return target
            with tempfile.TemporaryDirectory(dir=directory, prefix=".build-") as tmp:
                c_file, so_file = Path(tmp) / f"{prefix}.c", Path(tmp) / f"{prefix}.so"
                c_file.write_text(text)
                run = subprocess.run([*cc, *CFLAGS, "-o", str(so_file), str(c_file)], capture_output=True,
                                     text=True)
                if run.returncode != 0:
                    first = (run.stderr.strip().splitlines() or ["no message"])[0]
                    _notice(f"compiling generated C failed ({' '.join(cc)}: {first})")
                    return None
                os.replace(so_file, target)
        return target
    except (OSError, subprocess.SubprocessError, RuntimeError) as exc:
        _notice(f"generated C unavailable ({type(exc).__name__}: {exc})")
        return None


def compile_functions(functions: dict[str, ca.Function], prefix: str) -> dict[str, ca.Function] | None:
    """``functions`` (by name) as loaded generated code, the same names, inputs and outputs, and, when they include
    ``bdf_residual``, the compiled Newton iterations, factorisation and solves under the name ``"newton"`` (the
    ``native.Library`` of ``NEWTON_SOURCE``); None if they cannot be built (the notice says why)."""
    renamed = {name: _renamed(fn, prefix) for name, fn in functions.items()}
    path = library(list(renamed.values()), prefix)
    if path is None:
        return None
    try:
        out = {name: ca.external(fn.name(), str(path)) for name, fn in renamed.items()}
        if "bdf_residual" in functions:
            out["newton"] = native.Library(ctypes.CDLL(str(path)), prefix)
        return out
    except (RuntimeError, OSError, AttributeError) as exc:
        _notice(f"loading generated C failed ({exc})")
        return None
