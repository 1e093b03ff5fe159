"""The smoke configuration end to end through Snakemake, and reruns scoped to what a change touches."""

import re
import subprocess
from collections import Counter

import pytest
import yaml

from conftest import copy_workflow, snakemake_cmd, subprocess_env

pytestmark = pytest.mark.workflow


def run(workdir, *args, timeout=600):
    proc = subprocess.run(snakemake_cmd(*args), cwd=workdir, capture_output=True, text=True,
                          env=subprocess_env(), timeout=timeout)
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


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    workdir = copy_workflow(tmp_path_factory.mktemp("smoke"))
    (workdir / "smoke_run.log").write_text(run(workdir, "-j2", "--configfile", "config/smoke.yaml"))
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
