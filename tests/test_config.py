"""Bad configurations are refused before any job, naming the offending key, without a traceback."""

import subprocess

import pytest

from elastocap.model import CONTACT_MODELS
import yaml

from conftest import ROOT, copy_workflow, snakemake_cmd, subprocess_env
from helpers import DELETE, assert_refused_by_snakemake, with_setting
from elastocap.config import check_config, load_schema, resolve_case
from elastocap.dynamics.options import SolverOptions
from elastocap.grids import chunk_bounds, grid_axis

SCHEMA = load_schema(ROOT / "workflow/schemas/config.schema.yaml")
SMOKE = yaml.safe_load((ROOT / "config/smoke.yaml").read_text())


def mutate(path, value):
    return with_setting(SMOKE, path, value)


E_AXIS = ("statics", "grid", "E")
CONVENTIONS_GRID = ("statics", "conventions", "grid")
FIG4A = {"dimensional": {"length": 0.022, "h0": 0.00018, "fluid": "V100"}}

BAD = {
    "E beyond the supported range": (mutate((*E_AXIS, "max"), 1.0e9), "statics.grid.E.max"),
    "negative bound": (mutate((*E_AXIS, "min"), -0.1), "statics.grid.E.min"),
    "zero bound": (mutate(("statics", "grid", "B", "max"), 0), "statics.grid.B.max"),
    "non-numeric count": (mutate((*E_AXIS, "n"), "many"), "statics.grid.E.n"),
    "fractional count": (mutate((*E_AXIS, "n"), 2.5), "statics.grid.E.n"),
    "zero count (empty grid)": (mutate(("statics", "grid", "B", "n"), 0), "statics.grid.B.n"),
    "NaN bound": (mutate((*E_AXIS, "max"), float("nan")), "statics.grid.E.max"),
    "infinite bound": (mutate((*E_AXIS, "max"), float("inf")), "statics.grid.E.max"),
    "min > max": (mutate(E_AXIS, {"min": 10.0, "max": 1.0, "n": 3}), "statics.grid.E"),
    "conventions grid without B = 2": (mutate(CONVENTIONS_GRID + ("B",), {"min": 3.0, "max": 10.0, "n": 4}),
                                       "statics.conventions.grid.B"),
    "conventions grid min > max": (mutate(CONVENTIONS_GRID + ("E",), {"min": 10.0, "max": 1.0, "n": 3}),
                                   "statics.conventions.grid.E"),
    "unknown spacing": (mutate((*E_AXIS, "spacing"), "cubic"), "statics.grid.E.spacing"),
    "unknown top-level key": (mutate(("plots",), {}), "plots"),
    "unknown statics key": (mutate(("statics", "gird"), {}), "statics.gird"),
    "missing grid": (mutate(("statics", "grid"), DELETE), "statics"),
    "absurd grid": (mutate(("statics", "grid"), {"E": {"min": 1, "max": 2, "n": 100000},
                                                  "B": {"min": 1, "max": 2, "n": 100000}}), "statics.grid"),
    "zero chunks": (mutate(("statics", "chunks"), 0), "statics.chunks"),
    "unknown fluid": (mutate(("dynamics", "cases", "x"), {"dimensional": {"length": 0.02, "h0": 2e-4,
                                                                          "fluid": "water"}}),
                      "dynamics.cases.x.dimensional.fluid"),
    "both forms": (mutate(("dynamics", "cases", "x"), {**FIG4A, "dimensionless": {"E": 1, "B": 2, "k": 0}}),
                   "dynamics.cases.x"),
    "neither form": (mutate(("dynamics", "cases", "x"), {"t_end": 1.0}), "dynamics.cases.x"),
    "fluid and viscosity": (mutate(("dynamics", "cases", "x"), {"dimensional": {
        "length": 0.02, "h0": 2e-4, "fluid": "V10", "viscosity": 1.0}}), "dynamics.cases.x.dimensional"),
    "incomplete fluid": (mutate(("dynamics", "cases", "x"), {"dimensional": {
        "length": 0.02, "h0": 2e-4, "viscosity": 1.0}}), "dynamics.cases.x.dimensional"),
    "negative length": (mutate(("dynamics", "cases", "x"), {"dimensional": {
        "length": -0.02, "h0": 2e-4, "fluid": "V10"}}), "dynamics.cases.x.dimensional.length"),
    "k and tanner_gamma": (mutate(("dynamics", "cases", "x"), {"dimensionless": {
        "E": 1, "B": 2, "k": 0.1, "tanner_gamma": 60, "aspect": 0.01}}), "dynamics.cases.x.dimensionless"),
    "no Tanner information": (mutate(("dynamics", "cases", "x"), {"dimensionless": {"E": 1, "B": 2}}),
                              "dynamics.cases.x.dimensionless"),
    "unknown contact": (mutate(("dynamics", "cases", "x"), {**FIG4A, "contact": "glue"}),
                        "dynamics.cases.x.contact"),
    "string dpi": (mutate(("figures", "dpi"), "high"), "figures.dpi"),
    "unknown format": (mutate(("figures", "formats"), ["bmp"]), "figures.formats.0"),
    "figure case not a case": (mutate(("figures", "fig6_case"), "fig9"), "figures.fig6_case"),
    "fraction above one": (mutate(("analysis", "t_star_fraction"), 1.5), "analysis.t_star_fraction"),
    "window for an unknown stage": (mutate(("analysis", "power_law_windows"), {"middle": [1e-3, 1e-2]}),
                                    "analysis.power_law_windows"),
    "one-ended window": (mutate(("analysis", "power_law_windows"), {"early": [1e-3]}),
                         "analysis.power_law_windows.early"),
    "misspelt figures": (with_setting(mutate(("figures",), DELETE), ("figure",), SMOKE["figures"]), "figure"),
    "misspelt grid": (with_setting(mutate(("statics", "grid"), DELETE), ("statics", "gird"),
                                   SMOKE["statics"]["grid"]), "statics.gird"),
    "misspelt fig6_case": (with_setting(mutate(("figures", "fig6_case"), DELETE), ("figures", "fig6_cas"),
                                        "fig4a"), "figures.fig6_cas"),
}
# Typos: the one message, with the key the user meant, and nothing about what the misspelt key left at its default.
TYPOS = {"misspelt figures": "figures", "misspelt grid": "grid", "misspelt fig6_case": "fig6_case",
         "unknown statics key": "grid"}


@pytest.mark.parametrize("name", sorted(BAD))
def test_check_config_names_the_key(name):
    config, key = BAD[name]
    errors = check_config(config, SCHEMA)
    assert errors, name
    assert any(e.startswith(key + ":") or e.startswith(key + " ") for e in errors), errors


@pytest.mark.parametrize("name", sorted(TYPOS))
def test_a_typo_is_one_message_with_the_key_meant(name):
    config, key = BAD[name]
    assert check_config(config, SCHEMA) == [f"{key}: unknown key (did you mean {TYPOS[name]!r}?)"]


def test_an_unknown_key_like_no_known_one_has_no_suggestion():
    assert check_config(mutate(("plots",), {}), SCHEMA) == ["plots: unknown key"]


def test_an_unset_figure_case_whose_default_is_not_a_case_is_one_message():
    """Without a figures section the defaults (fig4a, fig4b, fig4c; fig4b) apply: one message per key, saying
    it is the default, not one per default name."""
    errors = check_config(mutate(("figures",), DELETE), SCHEMA)
    assert len(errors) == 2, errors
    assert errors[0].startswith("figures.fig4_cases: not set, and its default (fig4a, fig4b, fig4c) names fig4b, fig4c")
    assert errors[1].startswith("figures.fig6_case: not set, and its default (fig4b) names fig4b")


RTOL = ("dynamics", "solver", "rtol")


@pytest.mark.parametrize("path, text, value", [(RTOL, "1e-5", 1e-5), (RTOL, "1E-5", 1e-5), (RTOL, "5e-2", 0.05),
                                               ((*E_AXIS, "max"), "1.0e3", 1000.0),
                                               ((*E_AXIS, "max"), "2e+2", 200.0)])
def test_a_number_yaml_1_1_reads_as_a_string_is_taken_as_the_number(path, text, value):
    """PyYAML (and so Snakemake) reads `rtol: 1e-5` and `max: 1.0e3` as strings; where the schema wants a number
    the string is converted in place, as YAML 1.2 reads it, and checked as that number."""
    assert yaml.safe_load(f"x: {text}")["x"] == text
    config = with_setting(SMOKE, path, text)
    assert check_config(config, SCHEMA) == []
    node = config
    for key in path:
        node = node[key]
    assert type(node) is float and node == value


def test_a_converted_number_is_checked_as_a_number():
    config = with_setting(SMOKE, ("dynamics", "solver", "rtol"), "-1e-5")
    (error,) = check_config(config, SCHEMA)
    assert error.startswith("dynamics.solver.rtol: -1e-05 is less than"), error


def test_numeric_strings_are_converted_only_where_a_number_is_wanted():
    assert yaml.safe_load("rtol: 1e-5")["rtol"] == "1e-5"   # the YAML 1.1 reading this works around
    config = with_setting(SMOKE, ("statics", "grid", "E", "n"), "2e1")
    assert check_config(config, SCHEMA) == [] and config["statics"]["grid"]["E"]["n"] == 20
    fractional = with_setting(SMOKE, ("statics", "grid", "E", "n"), "2.5e0")
    assert check_config(fractional, SCHEMA) == ["statics.grid.E.n: '2.5e0' is not of type 'integer'"]
    named = with_setting(SMOKE, ("figures", "fig6_case"), "1e-2")   # a string field keeps its string
    assert check_config(named, SCHEMA) == ["figures.fig6_case: '1e-2' is not one of dynamics.cases (fig4a, rigid)"]
    assert named["figures"]["fig6_case"] == "1e-2"
    word = with_setting(SMOKE, ("dynamics", "solver", "rtol"), "small")
    assert check_config(word, SCHEMA) == ["dynamics.solver.rtol: 'small' is not of type 'number'"]
    quoted = with_setting(SMOKE, ("dynamics", "solver", "rtol"), "0.01")   # YAML 1.1 reads 0.01: it was quoted
    assert check_config(quoted, SCHEMA) == ["dynamics.solver.rtol: '0.01' is not of type 'number'"]


def test_shipped_configs_are_valid():
    for path in ("config/config.yaml", "config/smoke.yaml"):
        assert check_config(yaml.safe_load((ROOT / path).read_text()), SCHEMA) == [], path


def test_default_grid_is_the_papers_120000_points():
    grid = yaml.safe_load((ROOT / "config/config.yaml").read_text())["statics"]["grid"]
    E, B = grid_axis(grid["E"]), grid_axis(grid["B"])
    assert E.size * B.size == 120_000
    assert E[0] <= 0.1 and E[-1] >= 1000 and B[0] <= 1 and B[-1] >= 10


def test_chunks_cover_the_grid_exactly_once():
    n, chunks = 1003, 7
    bounds = [chunk_bounds(n, chunks, i) for i in range(chunks)]
    assert bounds[0][0] == 0 and bounds[-1][1] == n
    assert all(a[1] == b[0] for a, b in zip(bounds, bounds[1:]))


def test_dimensionless_case_with_gamma_and_aspect():
    run, options = resolve_case({"dimensionless": {"E": 11.4, "B": 2.0, "tanner_gamma": 60, "aspect": 0.18 / 25}}, {})
    assert run["k"] == pytest.approx(60 * 0.18 / 25 / (3 * 11.4))
    assert options == SolverOptions()


def test_a_case_resolves_to_its_physics_and_one_complete_solver_options():
    """The case's own t_end and n_nodes win over dynamics.solver, which wins over the defaults; the physical
    case carries no solver setting, the options no case physics."""
    solver = {"n_nodes": 41, "rtol": 1e-5, "contact": "sharp", "delta": 0.02}
    case = {"dimensionless": {"E": 11.4, "B": 2.0, "k": 0.01}, "n_nodes": 21, "t_end": 5.0, "contact": "film"}
    run, options = resolve_case(case, solver)
    assert options == SolverOptions(n_nodes=21, rtol=1e-5, t_end=5.0)
    assert run["contact"] == "film" and run["delta"] == 0.02 and run["film_amplitude"] is None
    assert not set(run) & {"n_nodes", "t_end", "rtol"}
    sharp, _ = resolve_case({"dimensionless": {"E": 11.4, "B": 2.0, "k": 0.01}}, solver)
    assert sharp["contact"] == "sharp" and sharp["delta"] is None


# Through Snakemake itself: a subset, since each start costs about a second.
WORKFLOW_BAD = ["negative bound", "NaN bound", "non-numeric count", "min > max", "unknown top-level key",
                "unknown fluid", "both forms", "infinite bound"]


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return copy_workflow(tmp_path_factory.mktemp("badconfig"))


@pytest.mark.workflow
@pytest.mark.parametrize("name", WORKFLOW_BAD)
def test_snakemake_refuses_bad_config(workdir, name):
    config, key = BAD[name]
    path = workdir / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    proc = subprocess.run(snakemake_cmd("-j1", "--configfile", "bad.yaml"), cwd=workdir,
                          capture_output=True, text=True, env=subprocess_env(), timeout=120)
    assert_refused_by_snakemake(proc, key, (workdir / "results").exists())


def test_solver_defaults_have_one_source():
    """dynamics.solver in the schema describes exactly SolverOptions and the physics defaults (contact model,
    film thickness), with the same defaults."""
    from elastocap.dynamics import contact_model
    from elastocap.dynamics.options import DEFAULT_SOLVER, SolverOptions

    solver = SCHEMA["properties"]["dynamics"]["properties"]["solver"]["properties"]
    assert set(solver) == set(SolverOptions.names()) | set(contact_model.PHYSICS_KEYS)
    assert not set(SolverOptions.names()) & set(contact_model.PHYSICS_KEYS)
    physics = {"contact": contact_model.DEFAULT_CONTACT, "delta": contact_model.DEFAULT_DELTA}
    for name, spec in solver.items():
        assert spec["default"] == (physics[name] if name in physics else getattr(DEFAULT_SOLVER, name)), name
    assert solver["contact"]["enum"] == list(CONTACT_MODELS)


@pytest.mark.workflow
@pytest.mark.parametrize("name", sorted(TYPOS))
def test_snakemake_reports_a_typo_once_with_the_key_meant(workdir, name):
    config, key = BAD[name]
    (workdir / "typo.yaml").write_text(yaml.safe_dump(config))
    proc = subprocess.run(snakemake_cmd("-n", "--configfile", "typo.yaml"), cwd=workdir, capture_output=True,
                          text=True, env=subprocess_env(), timeout=120)
    assert_refused_by_snakemake(proc, f"{key}: unknown key (did you mean {TYPOS[name]!r}?)",
                                (workdir / "results").exists())
    problems = proc.stderr.split("invalid configuration:\n")[1].splitlines()
    assert [p for p in problems if p.startswith("  ")] == [f"  {key}: unknown key (did you mean {TYPOS[name]!r}?)"]


@pytest.mark.workflow
def test_snakemake_takes_rtol_1e_5_as_a_number(workdir):
    """`rtol: 1e-5` as a person writes it (a string to YAML 1.1) is accepted: the dry run plans the workflow."""
    text = (ROOT / "config/smoke.yaml").read_text()
    assert "    rtol: 1.0e-5\n" in text
    (workdir / "rtol.yaml").write_text(text.replace("    rtol: 1.0e-5\n", "    rtol: 1e-5\n"))
    assert yaml.safe_load((workdir / "rtol.yaml").read_text())["dynamics"]["solver"]["rtol"] == "1e-5"
    proc = subprocess.run(snakemake_cmd("-n", "--configfile", "rtol.yaml"), cwd=workdir, capture_output=True,
                          text=True, env=subprocess_env(), timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "invalid configuration" not in proc.stderr and "Job stats" in proc.stdout + proc.stderr
