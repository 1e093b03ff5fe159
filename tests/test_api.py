"""The public API at the package top level (elastocap.parameters, equilibria, simulate): what it returns, that
the CLI runs exactly it, and that `import elastocap` stays cheap."""

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import elastocap
from conftest import subprocess_env
from elastocap import cli, params
from elastocap.dynamics.contact_model import DEFAULT_CONTACT, DEFAULT_DELTA
from elastocap.dynamics.options import DEFAULT_SOLVER
from elastocap.statics.branch import JSON_FIELDS
from test_cli import cli as run_cli


def test_import_loads_no_solver():
    code = ("import sys, elastocap; print(sorted(m for m in ('casadi', 'scipy', 'pandas', 'numpy', "
            "'elastocap.params', 'elastocap.dynamics', 'elastocap.statics') if m in sys.modules))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=subprocess_env())
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"


def test_the_cli_calls_the_api_functions():
    assert (cli.parameters, cli.equilibria, cli.simulate) == (elastocap.parameters, elastocap.equilibria,
                                                             elastocap.simulate)


def test_public_names_resolve():
    from elastocap.dynamics.simulate import SimulationResult
    from elastocap.dynamics.status import RunStatus

    assert elastocap.SimulationResult is SimulationResult and elastocap.RunStatus is RunStatus
    assert elastocap.Dimensionless is params.Dimensionless
    for name in elastocap.__all__:
        assert getattr(elastocap, name) is not None and name in dir(elastocap)
    with pytest.raises(AttributeError):
        elastocap.no_such_name  # noqa: B018


# ---- parameters ------------------------------------------------------------------------------------------


def test_parameters_is_the_params_record_for_each_way_of_giving_the_liquid():
    v100 = params.fluid("V100")
    expected = params.dimensionless(0.025, 0.18e-3, params.GLASS.stiffness, v100.viscosity, v100.density,
                                    v100.surface_tension, params.TANNER_GAMMA)
    assert elastocap.parameters(0.025, 0.18e-3, fluid="V100") == expected
    assert elastocap.parameters(0.025, 0.18e-3, fluid=v100) == expected
    assert elastocap.parameters(0.025, 0.18e-3, viscosity=0.096, density=963.0, surface_tension=0.021) == expected
    assert elastocap.parameters(0.025, 0.18e-3, fluid="V100", tanner_gamma=0).k == 0.0
    stiff = elastocap.parameters(0.025, 0.18e-3, fluid="V100", stiffness=0.044)
    assert stiff.E == pytest.approx(expected.E / 2, rel=1e-14)


@pytest.mark.parametrize("liquid, message", [
    ({}, "missing viscosity, density, surface_tension"),
    ({"viscosity": 0.1, "density": 960.0}, "missing surface_tension"),
    ({"fluid": "V10", "viscosity": 0.1}, "not both"),
    ({"fluid": "water"}, "unknown fluid 'water'"),
])
def test_parameters_refuses_an_incomplete_or_doubled_liquid(liquid, message):
    with pytest.raises(ValueError, match=message):
        elastocap.parameters(0.025, 0.18e-3, **liquid)


def test_parameters_as_dict_is_what_the_cli_prints():
    proc = run_cli("params", "--length", "0.03", "--h0", "0.0002", "--fluid", "V50", "--json")
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout) == elastocap.parameters(0.03, 0.0002, fluid="V50").as_dict()


# ---- equilibria ------------------------------------------------------------------------------------------


def test_equilibria_is_the_cli_json_as_a_frame():
    """(E, B) = (12, 8) has three branches (I stable, I unstable, II) in the README's I + I + II band."""
    frame = elastocap.equilibria(12.0, 8.0)
    proc = run_cli("equilibria", "--E", "12", "--B", "8", "--json")
    assert proc.returncode == 0, proc.stderr
    printed = json.loads(proc.stdout)
    assert list(frame.columns) == list(JSON_FIELDS) == list(printed[0])
    assert frame.to_dict("records") == printed
    assert list(frame["regime"]) == ["I", "I", "II"] and list(frame["stable"]) == [True, False, True]
    assert frame["zm"].dtype == np.float64


@pytest.mark.parametrize("E, B, message", [(1e9, 2.0, r"E must be in \(0, 1e\+08\]"), (0.0, 2.0, "E must be"),
                                           (10.0, float("nan"), "B must be")])
def test_equilibria_refuses_numbers_out_of_range(E, B, message):
    with pytest.raises(ValueError, match=message):
        elastocap.equilibria(E, B)


# ---- simulate --------------------------------------------------------------------------------------------


def test_simulate_returns_the_solver_result_with_the_default_settings():
    result = elastocap.simulate(11.4, 2.0, k=0.0126, n_nodes=21, t_end=0.01)
    assert isinstance(result, elastocap.SimulationResult)
    assert result.status is elastocap.RunStatus.T_END and not result.success
    assert result.message
    for table in (result.trajectory, result.profiles, result.events):
        assert isinstance(table, pd.DataFrame)
    assert result.trajectory["T"].iloc[-1] == pytest.approx(0.01, rel=1e-12)
    # Settings not given are the one set of defaults; those given are used.
    given = {"n_nodes": 21, "t_end": 0.01, "zm0": 1e-3}  # zm0 None: the paper's 1e-3 where it fits (E < 300)
    for name, value in DEFAULT_SOLVER.as_dict().items():
        assert result.parameters[name] == given.get(name, value), name
    assert result.parameters["contact"] == DEFAULT_CONTACT and result.parameters["delta"] == DEFAULT_DELTA


def test_simulate_refuses_an_unknown_setting():
    with pytest.raises(TypeError, match="frobnicate"):
        elastocap.simulate(11.4, 2.0, frobnicate=3)


def test_no_module_imports_the_public_names_from_the_package_top():
    """The package top only re-exports: no module of elastocap takes parameters, equilibria, simulate (or the
    other public names) from ``elastocap`` itself, so there is no import loop through ``__init__``."""
    import ast
    from pathlib import Path

    package = Path(elastocap.__file__).parent
    public = set(elastocap.__all__)
    offenders = []
    for path in sorted(package.rglob("*.py")):
        tree = ast.parse(path.read_text())
        depth = len(path.relative_to(package).parts) - 1
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                top = (node.module == "elastocap" and node.level == 0) or (node.level == depth + 1 and not node.module)
                if top and public & {alias.name for alias in node.names}:
                    offenders.append(f"{path.relative_to(package)}:{node.lineno}")
    assert offenders == []
    init = ast.parse((package / "__init__.py").read_text())
    assert not [n for n in ast.walk(init) if isinstance(n, (ast.Import, ast.ImportFrom)) and
                getattr(n, "module", None) != "importlib" and not any(a.name == "importlib" for a in n.names)]
