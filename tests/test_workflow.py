"""The smoke configuration end to end through Snakemake, and reruns scoped to what a change touches."""

import json
import os
import re
import shutil
import subprocess
from collections import Counter, defaultdict
from pathlib import Path

import pytest
import yaml

from code_closure import script_closure
from conftest import copy_workflow, snakemake_cmd, subprocess_env
from test_code_closure import rule_scripts

pytestmark = pytest.mark.workflow


def run(workdir, *args, timeout=600, env=None):
    proc = subprocess.run(snakemake_cmd(*args), cwd=workdir, capture_output=True, text=True,
                          env=env or subprocess_env(), timeout=timeout)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc.stdout + proc.stderr


def planned(output: str) -> Counter:
    """Rule -> job count from a dry run's 'Job stats' table (empty when nothing is to be done)."""
    jobs = Counter()
    if "Job stats" not in output:
        return jobs
    table = output.split("Job stats:")[1]
    for line in table.splitlines()[3:]:
        match = re.match(r"^(\w+)\s+(\d+)$", line.strip())
        if not match:
            break
        if match.group(1) != "total":
            jobs[match.group(1)] = int(match.group(2))
    return jobs


IMPORT_TRACER = """\
import atexit, json, os, sys
from pathlib import Path


def _record_imports():
    # a Snakemake job runs its script as .snakemake/scripts/tmpXXXXXXXX.<script>.py
    script = Path(sys.argv[0]) if sys.argv and sys.argv[0] else None
    if script is None or script.parent.name != "scripts" or script.parent.parent.name != ".snakemake":
        return
    modules = sorted(name for name, module in list(sys.modules.items())
                     if name.split(".")[0] == "elastocap"
                     or Path(os.path.realpath(getattr(module, "__file__", None) or "/")).parent.parts[-2:]
                     == ("workflow", "scripts"))
    with open(os.environ["ELASTOCAP_IMPORT_TRACE"], "a") as handle:
        handle.write(json.dumps({"script": script.name.split(".", 1)[1], "modules": modules}) + "\\n")


atexit.register(_record_imports)
"""
"""A sitecustomize for the smoke run: each job's script, as it exits, appends the package and workflow modules it
loaded to $ELASTOCAP_IMPORT_TRACE (the loaded modules, not the import statements: what the code hashes must
cover)."""


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    workdir = copy_workflow(tmp_path_factory.mktemp("smoke"))
    tracer = tmp_path_factory.mktemp("tracer")
    (tracer / "sitecustomize.py").write_text(IMPORT_TRACER)
    env = subprocess_env()
    env["PYTHONPATH"] = os.pathsep.join([str(tracer), *filter(None, [env.get("PYTHONPATH")])])
    env["ELASTOCAP_IMPORT_TRACE"] = str(workdir / "imports.jsonl")
    (workdir / "smoke_run.log").write_text(run(workdir, "-j2", "--configfile", "config/smoke.yaml", env=env))
    return workdir


def dry_run_with(workdir, change):
    config = yaml.safe_load((workdir / "config/smoke.yaml").read_text())
    change(config)
    (workdir / "changed.yaml").write_text(yaml.safe_dump(config))
    return planned(run(workdir, "-n", "--configfile", "changed.yaml"))


def test_smoke_outputs_exist(smoke):
    smoke_config = yaml.safe_load((smoke / "config/smoke.yaml").read_text())
    expected = ["results/statics/grid.parquet", "results/statics/equilibria.parquet",
                "results/statics/regime_map.parquet", "results/statics/example_profiles.parquet",
                "results/tables/statics_summary.csv", "results/tables/regime_I_edge_exponents.csv",
                "results/tables/cases.csv", "results/figures/cases_EB.png",
                "results/figures/fig2_regime_map.png", "results/figures/fig2_profiles.png"]
    expected += [f"results/dynamics/{case}/parameters.json" for case in smoke_config["dynamics"]["cases"]]
    for path in expected:
        assert (smoke / path).stat().st_size > 0, path


def test_smoke_regime_map_has_one_row_per_point_and_no_disagreement(smoke):
    import pandas as pd

    grid = yaml.safe_load((smoke / "config/smoke.yaml").read_text())["statics"]["grid"]
    regime_map = pd.read_parquet(smoke / "results/statics/regime_map.parquet")
    assert len(regime_map) == grid["E"]["n"] * grid["B"]["n"]
    assert regime_map["point"].is_unique and regime_map["status"].notna().all()
    summary = pd.read_csv(smoke / "results/tables/statics_summary.csv").set_index("quantity")["value"]
    assert summary["n_disagreements"] == 0 and summary["n_points"] == len(regime_map)


def test_smoke_run_and_its_logs_have_no_warning(smoke):
    """No job warns: the Snakemake output (where a script's stderr goes) and every job log are free of Python
    warnings (a Pandas4Warning from the boundaries merge was one) and of docutils messages."""
    logs = [smoke / "smoke_run.log", *sorted((smoke / "logs").rglob("*.log"))]
    assert len(logs) > 10
    pattern = re.compile(r"\b\w*(Warning|Error)\b: |\((WARNING|ERROR|SEVERE)/\d\)")
    found = [f"{p.relative_to(smoke)}: {line}" for p in logs for line in p.read_text(errors="replace").splitlines()
             if pattern.search(line)]
    assert found == [], "\n".join(found[:20])


def test_second_dry_run_has_nothing_to_do(smoke):
    assert planned(run(smoke, "-n", "--configfile", "config/smoke.yaml")) == Counter()


def test_figures_change_plans_only_figures(smoke):
    jobs = dry_run_with(smoke, lambda c: c["figures"].update(dpi=61))
    assert jobs and set(jobs) - {"all"} <= {r for r in jobs if r.startswith("fig")}, jobs


def test_one_case_change_plans_only_that_case(smoke):
    jobs = dry_run_with(smoke, lambda c: c["dynamics"]["cases"]["rigid"].update(t_end=100.0))
    assert jobs, jobs
    assert not any(r.startswith("statics") for r in jobs), jobs
    for rule, count in jobs.items():
        if rule.startswith("case_") or rule.startswith("dynamics_"):
            assert count == 1, jobs
    assert "statics_chunk" not in jobs and "dynamics_map_chunk" not in jobs, jobs


def test_statics_change_plans_only_the_statics_chain(smoke):
    jobs = dry_run_with(smoke, lambda c: c["statics"]["grid"]["E"].update(n=21))
    assert "statics_grid" in jobs, jobs
    assert not any(r.startswith(("case_", "dynamics_", "cases_")) for r in jobs), jobs


def test_smoke_dynamics_tables_and_figures(smoke):
    import pandas as pd

    cases = yaml.safe_load((smoke / "config/smoke.yaml").read_text())["dynamics"]["cases"]
    for case in cases:
        for name in ("trajectory.parquet", "profiles.parquet", "events.csv", "result.json", "measures.json"):
            assert (smoke / "results/dynamics" / case / name).stat().st_size > 0, (case, name)
        trajectory = pd.read_parquet(smoke / "results/dynamics" / case / "trajectory.parquet")
        assert len(trajectory) >= 200 and trajectory["status"].notna().all()
    for table in ("dynamics_measures.csv", "paper_comparison.csv", "paper_comparison.md", "film_study.csv",
                  "contact_threshold.csv"):
        assert (smoke / "results/tables" / table).stat().st_size > 0, table
    comparison = pd.read_csv(smoke / "results/tables/paper_comparison.csv")
    assert {"paper", "computed", "relative_difference", "reason"} <= set(comparison.columns)
    for stem in ("fig3_equilibrium_time", "fig4_regimes", "fig5_collapse", "fig6_power_laws",
                 "regime_map_dynamics", "dynamic_regime_map"):
        assert (smoke / "results/figures" / f"{stem}.png").stat().st_size > 0, stem


def test_smoke_dynamic_map_has_one_row_per_point(smoke):
    """One row per point, and every run comes to rest on the static branch of its (E, B): the two smoke points
    (E = 8, 16 at B = 2, either side of the film's contact threshold 11.82, below the regime-I edge 17.8) have
    one branch each, I; the run at E = 16 touches on the way and reopens, the one at E = 8 does not touch."""
    import pandas as pd

    grid = yaml.safe_load((smoke / "config/smoke.yaml").read_text())["dynamics"]["map"]["grid"]
    table = pd.read_parquet(smoke / "results/dynamics/map.parquet")
    assert len(table) == grid["E"]["n"] * grid["B"]["n"]
    assert list(table["point"]) == list(range(len(table)))
    assert (table["run_status"] == "equilibrium").all(), table[["E", "B", "run_status", "reason"]]
    assert (table["relation"] == "same").all(), table[["E", "B", "relation"]]
    assert (table["final_regime"] == table["static_regime"]).all()
    ordered = table.sort_values(["B", "E"])
    assert list(ordered["final_regime"]) == ["I", "I"] and list(ordered["touched"]) == [False, True]
    assert (smoke / "results/tables/dynamic_map_summary.csv").stat().st_size > 0


def test_smoke_fig4a_rests_on_its_static_branch(smoke):
    """fig4a (l = 22 mm, V100) at the smoke settings (41 nodes, rtol 1e-5, film) ends at rest in I within the
    README's 2e-7 of the static regime-I Zm, recomputed here from the statics (not read from the tables)."""
    import pandas as pd

    from elastocap.statics.search import equilibria_at

    measures = pd.read_csv(smoke / "results/tables/dynamics_measures.csv").set_index("case")
    row = measures.loc["fig4a"]
    assert row["run_status"] == "equilibrium" and row["final_regime"] == "I"
    (static,) = [b for b in equilibria_at(row["E"], row["B"]) if b["regime"] == "I"]
    trajectory = pd.read_parquet(smoke / "results/dynamics/fig4a/trajectory.parquet")
    assert trajectory["zm"].iloc[-1] == pytest.approx(row["zm_end"], rel=1e-10, abs=0)
    assert abs(row["zm_end"] - static["zm"]) < 2e-7, (row["zm_end"], static["zm"])


def test_smoke_contact_threshold_brackets_the_converged_threshold(smoke):
    """The workflow's bisection (smoke: 21 nodes, to 10 %) is "ok" on every row, its runs touch above each row's
    bracket and not below it, and the B = 2 row's bracket holds the threshold E = 11.857 at B = 2 (bisected to
    0.1 % at 41 and 81 nodes in test_threshold.py)."""
    import pandas as pd

    table = pd.read_csv(smoke / "results/tables/contact_threshold.csv")
    assert (table["status"] == "ok").all(), table[["B", "status", "reason"]]
    row = table.set_index("B").loc[2.0]
    assert row.E_below < 11.857 < row.E_above and row.E_above / row.E_below <= 1.1 + 1e-9
    runs = pd.read_csv(smoke / "results/tables/contact_threshold_runs.csv")
    for B, r in table.set_index("B").iterrows():
        at_B = runs[(runs["B"] == B) & (runs["role"] == "bisection")].set_index("E")
        assert not at_B.loc[r.E_below, "touched"] and at_B.loc[r.E_above, "touched"], B
        assert (at_B.loc[at_B.index < r.E_below, "touched"] == False).all(), B  # noqa: E712
        assert at_B.loc[at_B.index > r.E_above, "touched"].all(), B


def test_report_builds(smoke):
    """The report builds with no docutils message, on the console or as error markup in the HTML: the smoke run
    produces an output of every rule with a caption (each .rst under workflow/report, test_docs.py), so every
    caption is rendered here (each one's opening words are looked for)."""
    output = run(smoke, "--report", "results/report.html", "--configfile", "config/smoke.yaml")
    html = (smoke / "results/report.html").read_text(errors="replace")
    for name in ("fig2_regime_map", "fig4_regimes", "paper_comparison", "threshold_scaling"):
        assert name in html, name
    for caption in sorted((smoke / "workflow/report").glob("*.rst")):
        assert caption.read_text().splitlines()[0][:30] in html, f"{caption.name} is not in the smoke report"
    for marker in ("(ERROR/", "(WARNING/", "(SEVERE/", "System Message"):
        assert marker not in output, output[-3000:]
        assert marker not in html, marker


def test_smoke_traces_one_boundary(smoke):
    """config/smoke.yaml: one B row of two map points across the film contact threshold, so one crossing."""
    import pandas as pd

    from elastocap.studies.boundaries import COLUMNS, bracket_width

    cfg = yaml.safe_load((smoke / "config/smoke.yaml").read_text())["dynamics"]["map"]
    crossings = pd.read_csv(smoke / "results/dynamics/boundaries.csv")
    assert list(crossings.columns) == COLUMNS and len(crossings) == 1, crossings
    (row,) = crossings.itertuples()
    assert row.kind == "contact" and row.status == "ok" and row.n_runs >= 1
    assert cfg["grid"]["E"]["min"] < row.E_below < row.E_above < cfg["grid"]["E"]["max"]
    assert bracket_width(row.E_below, row.E_above) < cfg["boundaries"]["rel_tol"]
    runs = pd.read_parquet(smoke / "results/dynamics/boundary_runs.parquet")
    assert len(runs) == row.n_runs and runs["run_status"].isin(["equilibrium", "filled"]).all()
    against = pd.read_csv(smoke / "results/tables/dynamic_boundaries.csv")
    assert {"static_I_upper", "static_II_III", "dynamic_contact"} <= set(against.columns)


def test_boundary_change_plans_only_the_boundaries_and_their_figure(smoke):
    jobs = dry_run_with(smoke, lambda c: c["dynamics"]["map"]["boundaries"].update(rel_tol=0.03))
    assert set(jobs) == {"dynamics_boundaries_chunk", "dynamics_boundaries_merge", "figure_dynamic_regime_map",
                         "all"}, jobs


# ---------------------------------------------------------------------------------------------- code hashes


def test_every_module_a_job_loaded_is_in_its_rules_code_hash(smoke):
    """Each job of the smoke run recorded the modules it had loaded at exit (IMPORT_TRACER): all of them are in
    the closure its rule's `code` param hashes (found from import statements, workflow/lib/code_closure.py)."""
    import elastocap

    loaded = defaultdict(set)
    for line in (smoke / "imports.jsonl").read_text().splitlines():
        record = json.loads(line)
        loaded[record["script"]] |= set(record["modules"])
    assert set(loaded) >= set(rule_scripts().values()) - {"docs.py"}, sorted(loaded)
    package = Path(elastocap.__file__).parent
    for script, modules in loaded.items():
        assert "elastocap" in modules and "_common" in modules, script
        closure = script_closure(smoke / "workflow/scripts" / script, package)
        assert modules <= set(closure.modules), (script, sorted(modules - set(closure.modules)))


@pytest.fixture(scope="module")
def package_copy(tmp_path_factory):
    """A copy of the package to edit, put first on PYTHONPATH of the dry runs (the installed one is not touched)."""
    import elastocap

    dest = tmp_path_factory.mktemp("package")
    shutil.copytree(Path(elastocap.__file__).parent, dest / "elastocap", ignore=shutil.ignore_patterns("__pycache__"))
    return dest


def dry_run_on(workdir, package, *args):
    env = subprocess_env()
    env["PYTHONPATH"] = str(package)
    return planned(run(workdir, "-n", "--configfile", "config/smoke.yaml", *args, env=env))


def in_closure(workdir, package, path) -> list:
    """The rules whose script's closure has `path`."""
    return sorted(rule for rule, script in rule_scripts().items()
                  if path in script_closure(workdir / "workflow/scripts" / script, package / "elastocap").files)


@pytest.fixture(scope="module")
def smoke_rules(smoke, package_copy):
    """The rules with jobs in the smoke run (`--forcerun` of a rule outside it would add it as a target)."""
    return set(dry_run_on(smoke, package_copy, "--forceall"))


def test_an_identical_copy_of_the_package_plans_nothing(smoke, package_copy):
    assert dry_run_on(smoke, package_copy) == Counter()


def test_files_outside_every_closure_plan_nothing(smoke, package_copy):
    """The command line (no workflow script imports it) and a new module nothing imports."""
    cli = package_copy / "elastocap/cli.py"
    assert in_closure(smoke, package_copy, cli) == []
    text = cli.read_text()
    cli.write_text(text + "\n# a change no job runs\n")
    (package_copy / "elastocap/unused_module.py").write_text("X = 1\n")
    try:
        assert dry_run_on(smoke, package_copy) == Counter()
    finally:
        cli.write_text(text)
        (package_copy / "elastocap/unused_module.py").unlink()


@pytest.mark.parametrize("touched", ["dynamics/newton.c", "params.py", "studies/options.py", "plotting/film.py"])
def test_a_changed_file_plans_the_rules_whose_closure_has_it_and_what_depends_on_them(smoke, package_copy, smoke_rules,
                                                                                      touched):
    """A comment appended to one file of the package plans what forcing the rules whose closure has the file
    plans (`--forcerun`: those rules and every job downstream), nothing else. newton.c (read by the generated C
    of the Newton iterations) plans the dynamics and no statics; a plotting module plans figures only."""
    path = package_copy / "elastocap" / touched
    rules = sorted(set(in_closure(smoke, package_copy, path)) & smoke_rules)
    assert rules, touched
    forced = dry_run_on(smoke, package_copy, "--forcerun", *rules)
    assert set(rules) <= set(forced), (rules, forced)
    text = path.read_text()
    path.write_text(text + ("\n/* touched */\n" if path.suffix == ".c" else "\n# touched\n"))
    try:
        jobs = dry_run_on(smoke, package_copy)
    finally:
        path.write_text(text)
    assert jobs == forced, (touched, jobs, forced)
    if touched == "dynamics/newton.c":
        assert {"dynamics_simulate", "dynamics_map_chunk", "dynamics_boundaries_chunk", "dynamics_contact_threshold",
                "dynamics_threshold_scaling_model"} <= set(jobs), jobs
        assert not any(rule.startswith("statics_") for rule in jobs), jobs
    if touched.startswith("plotting/"):
        assert set(jobs) - {"all"} and all(rule.startswith("figure_") for rule in set(jobs) - {"all"}), jobs
    if touched == "plotting/film.py":
        assert set(jobs) == {"figure_film_thickness", "all"}, jobs
