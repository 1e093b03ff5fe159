"""Generated C for the dynamic problem's CasADi functions (elastocap.dynamics.codegen): the same outputs as the
interpreter, the cache reused, and the interpreter as the fallback with one notice."""

import numpy as np
import pytest

from elastocap.dynamics import codegen
from elastocap.dynamics.native import NativeNewton
from elastocap.dynamics.problem import _Compiled
from elastocap.dynamics.simulate import simulate
from helpers import FIG4C

N_NODES = 11
KEYS = [("I", True), ("III", False)]
needs_compiler = pytest.mark.skipif(codegen.compiler() is None, reason="no C compiler")
FUNCTIONS = ("residual", "linearise", "g", "bdf_residual", "diagnostics")


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("casadi_cache")


@pytest.fixture
def fresh_notice(monkeypatch):
    monkeypatch.setattr(codegen, "_noticed", False)


def _outputs(fns, name, args):
    return getattr(fns, name)(*args)


def _random_inputs(fns, name, rng):
    return [rng.uniform(0.05, 1.5, a.size) for a in getattr(fns, name).inputs]


@needs_compiler
@pytest.mark.parametrize("regime, film", KEYS)
def test_generated_outputs_equal_the_interpreter(regime, film, cache, monkeypatch):
    monkeypatch.setenv(codegen.ENV_CACHE, str(cache))
    interpreted = _Compiled(regime, N_NODES, film)
    generated = _Compiled(regime, N_NODES, film, generated=codegen.ALL)
    assert set(generated.generated) == set(FUNCTIONS) and not interpreted.generated
    rng = np.random.default_rng(17)
    for name in FUNCTIONS:
        for _ in range(5):
            args = _random_inputs(interpreted, name, rng)
            for a, b in zip(_outputs(interpreted, name, args), _outputs(generated, name, args), strict=True):
                scale = np.max(np.abs(a), initial=0.0)
                np.testing.assert_allclose(b, a, rtol=1e-15, atol=1e-15 * scale, err_msg=name)


@needs_compiler
def test_cache_is_reused(cache, monkeypatch):
    monkeypatch.setenv(codegen.ENV_CACHE, str(cache))
    _Compiled("I", N_NODES, True, generated=codegen.ALL)
    compiles = []
    real_run = codegen.subprocess.run

    def counting_run(cmd, *args, **kwargs):
        if "--version" not in cmd:
            compiles.append(cmd)
        return real_run(cmd, *args, **kwargs)

    monkeypatch.setattr(codegen.subprocess, "run", counting_run)
    again = _Compiled("I", N_NODES, True, generated=codegen.ALL)
    assert again.generated and compiles == []
    _Compiled("I", N_NODES, True, generated=codegen.HOT)
    assert len(compiles) == 1, "another set of functions is another library"
    assert not list(cache.glob(".build-*"))


@needs_compiler
@pytest.mark.parametrize("case, contact", [(dict(E=23.0, B=2.0, k=0.009), "film"), (FIG4C, "sharp")])
def test_same_run_compiled_or_interpreted(case, contact, cache, monkeypatch):
    """The same run with every function and the Newton iterations compiled (``newton.c``) or interpreted: the
    same steps, iterations, regimes and status, and the same final Zm to rounding. The sharp run passes through
    II (III keeps the Python iterations: its solves are refined)."""
    monkeypatch.setenv(codegen.ENV_CACHE, str(cache))
    native_calls = []
    real_call = NativeNewton.__call__

    def counted(self, *args):
        out = real_call(self, *args)
        native_calls.append(out is not None)
        return out

    monkeypatch.setattr(NativeNewton, "__call__", counted)
    final = {}
    for switch in ("0", "all"):
        monkeypatch.setenv(codegen.ENV_SWITCH, switch)
        run = simulate(**case, contact=contact, n_nodes=N_NODES, rtol=1e-5, profile_times=[])
        final[switch] = (run.trajectory["zm"].iloc[-1], run.status, run.n_steps, run.n_newton,
                         tuple(run.trajectory["regime"].unique()))
        if switch == "0":
            assert not native_calls
    assert sum(native_calls) > 100
    assert final["0"][1:] == final["all"][1:]
    assert final["all"][0] == pytest.approx(final["0"][0], rel=1e-12)
    if contact == "sharp":
        assert "II" in final["all"][4]


@pytest.mark.parametrize("cc", ["no-such-compiler-elastocap", "false"])
def test_fallback_without_compiler_prints_one_notice(cc, tmp_path, monkeypatch, capsys, fresh_notice):
    monkeypatch.setenv(codegen.ENV_CACHE, str(tmp_path))
    monkeypatch.setenv("CC", cc)
    interpreted = _Compiled("I", N_NODES, False)
    fallback = _Compiled("I", N_NODES, False, generated=codegen.ALL)
    assert not fallback.generated
    _Compiled("II", N_NODES, False, generated=codegen.HOT)
    notice = capsys.readouterr().err.strip().splitlines()
    assert len(notice) == 1 and "interpreter" in notice[0]
    args = _random_inputs(interpreted, "residual", np.random.default_rng(0))
    np.testing.assert_array_equal(_outputs(fallback, "residual", args)[0], _outputs(interpreted, "residual", args)[0])
    assert not list(tmp_path.glob("*.so"))


def test_switch(monkeypatch):
    monkeypatch.setattr(codegen, "_chosen", ())
    monkeypatch.delenv(codegen.ENV_SWITCH, raising=False)
    assert codegen.generated() == ()
    codegen.enable()
    assert codegen.generated() == codegen.HOT
    for env, chosen in (("0", ()), ("1", codegen.HOT), ("all", codegen.ALL)):
        monkeypatch.setenv(codegen.ENV_SWITCH, env)
        assert codegen.generated() == chosen
    monkeypatch.setenv(codegen.ENV_SWITCH, "maybe")
    with pytest.warns(UserWarning, match=codegen.ENV_SWITCH):
        assert codegen.generated() == codegen.HOT


def test_the_set_grows_with_the_runs_that_share_it():
    assert codegen.for_runs(2) == ()
    assert codegen.for_runs(codegen.HOT_FROM_RUNS) == codegen.HOT
    assert codegen.for_runs(1536) == codegen.ALL
