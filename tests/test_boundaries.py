"""Boundary tracing of the dynamic map: the bisection (on outcomes whose edges are known), failures kept as rows,
the static edges, the same crossings at 41 and 81 nodes, a killed map chunk rerun to the same table, and the
10,000-point plan submitted by the SLURM profile."""

import math
import os
import signal
import subprocess
import time

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import ROOT, copy_workflow, snakemake_cmd, subprocess_env
from elastocap.grids import grid_axis
from elastocap.dynamics.status import RunStatus
from elastocap.statics import exact
from elastocap.studies import boundaries as bd
from elastocap.studies.dynamic_map import map_points, run_chunk
from elastocap.studies.options import BoundaryOptions, MapOptions
from elastocap.io import read_table, write_table

MAP = yaml.safe_load((ROOT / "config/config.yaml").read_text())["dynamics"]["map"]


class Synthetic(bd.RowTracer):
    """Runs replaced by outcomes with known edges: touches above 10, III above 60, final I / II / III with edges
    at 20 and 50, not on a static branch in [20, 22) (inside a map cell); a run in ``fails`` ends max_steps."""

    fails = (0.0, 0.0)

    def run(self, E):
        if E not in self.rows:
            final = "I" if E < 20 else "II" if E < 50 else "III"
            failed = self.fails[0] <= E < self.fails[1]
            self.add({"E": E, "B": self.B, "run_status": RunStatus.MAX_STEPS if failed else RunStatus.EQUILIBRIUM,
                      "reason": "max_steps = 5 reached" if failed else "", "final_regime": final,
                      "touched": E > 10, "coalesced": E > 60,
                      "relation": "not_static" if 20 <= E < 22 else "same"})
        return self.rows[E]


def synthetic_row(E_axis, rel_tol=0.005, fails=(0.0, 0.0)):
    tracer = Synthetic(2.0, MapOptions(boundaries=BoundaryOptions(rel_tol=rel_tol)), None)
    tracer.fails = fails
    for E in E_axis:
        tracer.run(E)
    return pd.DataFrame(tracer.trace(sorted(tracer.rows)), columns=bd.COLUMNS)


def test_bisection_brackets_each_known_edge_to_the_tolerance():
    crossings = synthetic_row([5.0, 15.0, 100.0])
    assert list(crossings["kind"]) == ["contact", "final_I_II", "relation", "relation", "final_II_III",
                                       "coalescence"]
    crossings = crossings[crossings["kind"] != "relation"].set_index("kind")
    for kind, edge in (("contact", 10.0), ("final_I_II", 20.0), ("final_II_III", 50.0), ("coalescence", 60.0)):
        row = crossings.loc[kind]
        assert row["E_below"] <= edge < row["E_above"], kind
        assert bd.bracket_width(row["E_below"], row["E_above"]) < 0.005 and row["status"] == "ok"
        assert row["E_boundary"] == pytest.approx(math.sqrt(row["E_below"] * row["E_above"]))
    assert tuple(crossings.loc["final_I_II", ["outcome_below", "outcome_above"]]) == ("I", "II")
    # ln(15/5) / 0.005 -> 8 halvings for the contact edge
    assert crossings.loc["contact", "n_runs"] == math.ceil(math.log2(math.log(3.0) / math.log(1.005)))


def test_a_third_outcome_splits_the_bracket_and_a_failed_run_is_a_row():
    """Map neighbours 15 (I) and 100 (III): the midpoint 38.7 is II, so two crossings. A run failing at the
    II/III bisection's fourth midpoint (55.3) stops that crossing, and the coalescence one that shares the run,
    with the run's status and reason; the I/II crossing is located."""
    crossings = synthetic_row([15.0, 100.0], fails=(55.0, 56.0)).set_index("kind")
    assert crossings.loc["final_I_II", "status"] == "ok"
    assert crossings.loc["final_I_II", "E_below"] < 20.0 <= crossings.loc["final_I_II", "E_above"]
    for kind, edge in (("final_II_III", 50.0), ("coalescence", 60.0)):
        failed = crossings.loc[kind]
        assert failed["status"] == "max_steps" and "E = 55.2" in failed["reason"], failed
        assert "max_steps = 5 reached" in failed["reason"]
        assert failed["E_below"] < edge < failed["E_above"] and failed["n_runs"] >= 3
    clean = synthetic_row([15.0, 100.0]).set_index("kind")
    assert (clean["status"] == "ok").all() and clean.loc["final_I_II", "n_runs"] > clean.loc["final_II_III", "n_runs"]


def test_an_outcome_changing_inside_a_map_cell_beside_a_crossing_is_traced():
    """Map neighbours 15 and 30 agree on the relation; the final I/II crossing at 20 brings runs into the cell,
    and the relation window [20, 22) is traced from them: its lower end inside the located I/II bracket (no new
    run), its upper end bisected."""
    crossings = synthetic_row([15.0, 30.0])
    relation = crossings[crossings["kind"] == "relation"].reset_index(drop=True)
    assert list(crossings["kind"]) == ["final_I_II", "relation", "relation"], crossings
    assert tuple(relation.loc[0, ["outcome_below", "outcome_above", "n_runs"]]) == ("same", "not_static", 0)
    assert relation.loc[0, "E_below"] < 20.0 <= relation.loc[0, "E_above"]
    assert relation.loc[1, "E_below"] < 22.0 <= relation.loc[1, "E_above"] and relation.loc[1, "n_runs"] > 0
    assert (bd.bracket_width(relation["E_below"], relation["E_above"]) < 0.005).all()
    assert set(crossings["kind"]) == set(synthetic_row([15.0, 20.5, 30.0])["kind"])


def test_kinds_name_the_pair_in_regime_order():
    assert bd.kind("final", "III", "II") == bd.kind("final", "II", "III") == "final_II_III"
    assert bd.kind("final", "filled", "I") == "final_I_filled"
    assert bd.kind("contact", "touches", "no_contact") == "contact"


def test_boundary_rows_add_the_extra_rows_once():
    rows = bd.boundary_rows(MAP)
    axis = grid_axis(MAP["grid"]["B"])
    assert len(rows) == len(axis) + 2 and {2.0, 4.0} <= set(rows) and rows[0] == 1.2 and rows[-1] == 8.0
    assert len(bd.boundary_rows({**MAP, "boundaries": {"extra_B": [1.2, 8.0]}})) == len(axis)


def test_static_edges_bracket_the_regime_changes_of_the_enumeration():
    """Checked on the exact enumeration itself, just below and above each edge (a relative 1e-4)."""
    edges = bd.static_edges([1.2, 2.0, 8.0])
    for _, edge in edges.iterrows():
        assert edge["static_I_upper_status"] == edge["static_II_III_status"] == "ok"
        for column, regime, below, above in (("static_I_upper", "I", True, False),
                                             ("static_II_III", "III", False, True)):
            E = edge[column] * np.array([1 - 1e-4, 1 + 1e-4])
            found = exact.enumerate_equilibria(E, np.full(2, edge["B"]))
            has = [bool(np.any((found.point == i) & (found.regime == regime))) for i in range(2)]
            assert has == [below, above], (edge["B"], column)


# The map's E axis around the film contact threshold and the regime-I/II end state at B = 2 (an extra row).
E_AXIS = grid_axis(MAP["grid"]["E"])


@pytest.mark.parametrize("lo", [int(np.searchsorted(E_AXIS, 11.88)) - 1])
def test_the_contact_crossing_is_the_same_at_41_and_81_nodes(lo):
    cfg = {**MAP, "grid": {"E": {"min": float(E_AXIS[lo]), "max": float(E_AXIS[lo + 1]), "n": 2, "spacing": "log"},
                           "B": {"min": 2.0, "max": 2.0, "n": 1}}}
    located = {}
    for n in (41, 81):
        options = MapOptions.from_section({**cfg, "n_nodes": n})
        crossings, runs = bd.trace_rows([2.0], options, options.solver_options({}))
        assert list(crossings["kind"]) == ["contact"] and (crossings["status"] == "ok").all(), crossings
        assert runs["run_status"].isin(["equilibrium", "filled"]).all()
        located[n] = crossings.iloc[0]
    assert abs(located[81]["E_boundary"] / located[41]["E_boundary"] - 1) < 0.005


# ----------------------------------------------------------------------------------------------------
# The workflow: a killed map chunk, the 10,000-point plan

TINY = yaml.safe_load((ROOT / "tests/data/reliability.yaml").read_text())
KILL_MAP = {"grid": {"E": {"min": 3.0, "max": 30.0, "n": 24, "spacing": "log"},
                     "B": {"min": 2.0, "max": 2.0, "n": 1, "spacing": "log"}},
            "n_nodes": 21, "chunks": 1, "boundaries": {"extra_B": [], "chunks": 1}}
CHUNK = "results/dynamics/map/chunk_0.parquet"


def _snakemake(workdir, *args, **kw):
    env = subprocess_env() | {"PYTHONPATH": str(ROOT)}
    return subprocess.Popen(snakemake_cmd(*args), cwd=workdir, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True, **kw)


@pytest.mark.workflow
def test_a_map_chunk_killed_mid_run_reruns_to_the_same_table(tmp_path):
    """SIGKILL to the whole Snakemake process group while the chunk's runs are under way (its log shows the
    first of its 24 points done, no output yet), then unlock and rerun: the table equals an uninterrupted
    computation of the same points, cpu_s aside."""
    workdir = copy_workflow(tmp_path)
    config = TINY | {"dynamics": TINY["dynamics"] | {"map": KILL_MAP}}
    (workdir / "tiny.yaml").write_text(yaml.safe_dump(config))
    proc = _snakemake(workdir, "-j1", CHUNK, "--configfile", "tiny.yaml")
    log = workdir / "logs/dynamics/map/chunk_0.log"
    start = time.monotonic()
    while (proc.poll() is None and not (log.exists() and "point 1/24 " in log.read_text())
           and time.monotonic() - start < 300):
        time.sleep(0.01)
    assert proc.poll() is None, proc.communicate()[0][-3000:]
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL and not (workdir / CHUNK).exists()
    for args in (("--unlock",), ("-j1", CHUNK, "--rerun-incomplete")):
        again = _snakemake(workdir, *args, "--configfile", "tiny.yaml")
        out, _ = again.communicate(timeout=600)
        assert again.returncode == 0, out[-3000:]
    rerun = read_table(workdir / CHUNK)
    cfg = {**yaml.safe_load((ROOT / "config/config.yaml").read_text())["dynamics"]["map"], **KILL_MAP}
    options = MapOptions.from_section(cfg)
    write_table(run_chunk(map_points(options), options.solver_options(config["dynamics"]["solver"])),
                tmp_path / "results" / "clean.parquet")
    clean = read_table(tmp_path / "results" / "clean.parquet")
    assert len(rerun) == 24 and rerun["run_status"].isin(["equilibrium", "filled"]).all()
    pd.testing.assert_frame_equal(rerun.drop(columns="cpu_s"), clean.drop(columns="cpu_s"))


WORST_POINT_CPU_S = 2.0
"""A CPU bound per map point at 41 nodes, above the costliest point of the default map (the README's
measurements)."""
BISECTION_RUNS_PER_ROW = 40
"""Above the bisection runs of one B row (about five crossings of five or six runs each)."""


@pytest.mark.workflow
def test_the_10k_map_plan_under_the_slurm_profile(tmp_path):
    """Dry run of config/map_10k.yaml over the default configuration with profiles/slurm: one array task per
    map chunk and per boundary chunk, each with the profile's resources, and a chunk's runs well inside its
    runtime at the costliest point measured."""
    import shutil

    from test_reliability import job_blocks
    from test_workflow import planned

    workdir = copy_workflow(tmp_path)
    shutil.copytree(ROOT / "profiles", workdir / "profiles")
    proc = _snakemake(workdir, "-n", "--profile", "profiles/slurm", "--configfile", "config/config.yaml",
                      "config/map_10k.yaml")
    out, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, out[-4000:]
    big = yaml.safe_load((ROOT / "config/map_10k.yaml").read_text())["dynamics"]["map"]
    profile = yaml.safe_load((ROOT / "profiles/slurm/config.yaml").read_text())
    n_points = big["grid"]["E"]["n"] * big["grid"]["B"]["n"]
    n_rows = big["grid"]["B"]["n"] + len(big["boundaries"]["extra_B"])
    assert n_points >= 10_000
    jobs = planned(out)
    arrays = set(profile["slurm-array-jobs"].split(","))
    for rule, tasks, work in (("dynamics_map_chunk", big["chunks"], n_points),
                              ("dynamics_boundaries_chunk", big["boundaries"]["chunks"], n_rows)):
        assert rule in arrays and jobs[rule] == tasks, (rule, jobs)
        resources = profile["set-resources"][rule]
        blocks = job_blocks(out, rule)
        assert len(blocks) == tasks
        for block in blocks:
            text = "\n".join(block)
            assert f"mem_mb={resources['mem_mb']}," in text and f"runtime={resources['runtime']}," in text, text
            assert f"cpus_per_task={resources['cpus_per_task']}" in text, text
        per_task = math.ceil(work / tasks)
        row_runs = big["grid"]["E"]["n"] + BISECTION_RUNS_PER_ROW
        runs_per_task = per_task if rule == "dynamics_map_chunk" else per_task * row_runs
        assert runs_per_task * WORST_POINT_CPU_S < 60 * resources["runtime"], (rule, runs_per_task)
    assert not (workdir / "results").exists()


def _merged(base, overlay):
    out = dict(base)
    for key, value in overlay.items():
        out[key] = _merged(base[key], value) if isinstance(value, dict) and isinstance(base.get(key), dict) else value
    return out


def test_map_10k_overlay_is_a_valid_configuration():
    from elastocap.config import check_config, load_schema

    config = _merged(yaml.safe_load((ROOT / "config/config.yaml").read_text()),
                     yaml.safe_load((ROOT / "config/map_10k.yaml").read_text()))
    assert check_config(config, load_schema(ROOT / "workflow/schemas/config.schema.yaml")) == []
    assert config["dynamics"]["map"]["n_nodes"] == MAP["n_nodes"] and config["dynamics"]["cases"]
