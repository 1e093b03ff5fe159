"""Scale-out and reliability: the SLURM and stand-in cluster profiles, resuming after a kill, run-to-run
determinism, code-hash reruns, refusal of bad inputs, and failures kept as rows instead of lost.

The expensive Snakemake runs of tests/data/reliability.yaml (a 12 x 10 grid in 2 chunks and one short rigid
case) are started together, in the background, by the module fixture `launched`, and each test waits for
the runs it reads. Every Snakemake run here imports a snapshot of the `elastocap` package (a copy put first
on PYTHONPATH) so that all runs of one test session see the same code, even while the package is edited.
"""

import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import ROOT, copy_workflow, snakemake_cmd, subprocess_env
from helpers import assert_refused_by_snakemake, assert_stopped_by_max_steps, assert_usage_error, with_setting
from elastocap.config import check_config, load_schema
from elastocap.grids import grid_points
from rerun_params import canonical, code_hash
from test_config import BAD, WORKFLOW_BAD
from test_workflow import planned

workflow = pytest.mark.workflow

SCHEMA = load_schema(ROOT / "workflow/schemas/config.schema.yaml")
TINY_PATH = ROOT / "tests/data/reliability.yaml"
TINY = yaml.safe_load(TINY_PATH.read_text())

# Targets of the shared runs (the whole `all` target costs minutes; these are the scale-out paths: the
# chunked statics chain, one dynamic case, and two figures drawn from the statics).
TABLE_TARGETS = ["results/statics/equilibria.parquet", "results/statics/regime_map.parquet",
                 "results/tables/statics_summary.csv", "results/dynamics/rigid/trajectory.parquet"]
FIGURE_TARGETS = ["results/figures/fig2_regime_map.png", "results/figures/fig2_profiles.png"]
TARGETS = TABLE_TARGETS + FIGURE_TARGETS

# A statics run whose collocation cannot meet its tolerance: every collocation-verified branch fails.
FAILING = {"statics": {"grid": {"E": {"min": 0.1, "max": 1000.0, "n": 6, "spacing": "log"},
                                "B": {"min": 1.0, "max": 10.0, "n": 4, "spacing": "log"}},
                       "chunks": 1, "collocation": {"tol": 1.0e-300}}}

RUN_TIMEOUT = 600


# ----------------------------------------------------------------------------------------------------
# Helpers and shared runs


def snakemake_env(pythonpath: Path) -> dict:
    env = subprocess_env()
    env["PYTHONPATH"] = str(pythonpath)
    return env


def workflow_copy(dest: Path, profiles=False) -> Path:
    copy_workflow(dest)
    if profiles:
        shutil.copytree(ROOT / "profiles", dest / "profiles")
    shutil.copy2(TINY_PATH, dest / "tiny.yaml")
    return dest


class Runs:
    """Snakemake processes started by this module: each in its own session, so that a kill reaches the
    whole process group (snakemake and its jobs), and all killed at teardown if still running."""

    def __init__(self, env):
        self.env = env
        self.procs = []
        self.lock = threading.Lock()

    def start(self, workdir, *args, log="run.log"):
        with open(workdir / log, "a") as fh:
            proc = subprocess.Popen(snakemake_cmd(*args), cwd=workdir, env=self.env, stdout=fh,
                                    stderr=subprocess.STDOUT, start_new_session=True)
        with self.lock:
            self.procs.append(proc)
        return proc

    def run(self, workdir, *args, log="run.log"):
        proc = self.start(workdir, *args, log=log)
        proc.wait(timeout=RUN_TIMEOUT)
        return proc.returncode, (workdir / log).read_text()

    def stop_all(self):
        for proc in self.procs:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()


def complete_run(runs, workdir, *args):
    code, out = runs.run(workdir, *args)
    assert code == 0, out[-4000:]
    return {"workdir": workdir, "log": out}


def interrupted_run(runs, workdir):
    """Start `snakemake -j2`, SIGKILL its process group once a statics chunk is on disk, then resume."""
    chunks = workdir / "results/statics/chunks"
    start = time.monotonic()
    proc = runs.start(workdir, "-j2", *TARGETS, "--configfile", "tiny.yaml", log="first.log")
    while proc.poll() is None and time.monotonic() - start < RUN_TIMEOUT:
        if chunks.is_dir() and any(p.name.endswith(".map.parquet") for p in chunks.iterdir()):
            break
        time.sleep(0.05)
    killed_running = proc.poll() is None
    if killed_running:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    state = {
        "killed_running": killed_running,
        "first_returncode": proc.returncode,
        "present_at_kill": sorted(str(p.relative_to(workdir)) for p in (workdir / "results").rglob("*")
                                  if p.is_file()),
        "incomplete_markers": len(list((workdir / ".snakemake/incomplete").glob("*")))
        if (workdir / ".snakemake/incomplete").is_dir() else 0,
    }
    # A SIGKILLed Snakemake cannot remove its lock: the directory must be unlocked before resuming.
    code, out = runs.run(workdir, "--unlock", "--configfile", "tiny.yaml", log="unlock.log")
    assert code == 0, out[-3000:]
    code, out = runs.run(workdir, "-j2", *TARGETS, "--rerun-incomplete", "--configfile", "tiny.yaml",
                         log="resume.log")
    assert code == 0, out[-4000:]
    return {"workdir": workdir, "log": out, **state}


@pytest.fixture(scope="module")
def package_snapshot(tmp_path_factory):
    """A copy of the elastocap package, importable by putting its parent first on PYTHONPATH."""
    parent = tmp_path_factory.mktemp("package")
    shutil.copytree(ROOT / "elastocap", parent / "elastocap", ignore=shutil.ignore_patterns("__pycache__"))
    return parent


@pytest.fixture(scope="module")
def launched(tmp_path_factory, package_snapshot):
    """The expensive runs, all started at once in the background (futures of dicts with the workdir):
    j2 -- `snakemake -j2` of TARGETS; cluster -- the table targets through profiles/local-cluster;
    resumed -- a -j2 run killed part-way and resumed; failing -- the FAILING statics configuration."""
    runs = Runs(snakemake_env(package_snapshot))
    dirs = {name: workflow_copy(tmp_path_factory.mktemp(name), profiles=(name == "cluster"))
            for name in ("j2", "cluster", "resumed", "failing")}
    (dirs["failing"] / "failing.yaml").write_text(yaml.safe_dump(FAILING))
    pool = ThreadPoolExecutor(max_workers=4)
    futures = {
        "j2": pool.submit(complete_run, runs, dirs["j2"], "-j2", *TARGETS, "--configfile", "tiny.yaml"),
        # The profile's own settings; status checks every second instead of every ten, for speed only.
        "cluster": pool.submit(complete_run, runs, dirs["cluster"], "--profile", "profiles/local-cluster",
                               "--seconds-between-status-checks", "1", *TABLE_TARGETS,
                               "--configfile", "tiny.yaml"),
        "resumed": pool.submit(interrupted_run, runs, dirs["resumed"]),
        "failing": pool.submit(complete_run, runs, dirs["failing"], "-j2", "results/statics/regime_map.parquet",
                               "results/tables/statics_summary.csv", "--configfile", "failing.yaml"),
    }
    yield {name: (lambda f=f: f.result(timeout=RUN_TIMEOUT)) for name, f in futures.items()}
    runs.stop_all()
    pool.shutdown(wait=True, cancel_futures=True)


def result_files(workdir: Path, suffixes, under=("results",)):
    files = set()
    for sub in under:
        files |= {p.relative_to(workdir) for p in (workdir / sub).rglob("*")
                  if p.is_file() and p.suffix in suffixes and not p.name.startswith(".")}
    return sorted(files)


def assert_same_tables(a: Path, b: Path, under=("results",), subset=False):
    """Every parquet and CSV file under `under` is in both runs (with `subset`: every one of run `a` is
    in run `b`), with exactly equal contents and parquet metadata."""
    from elastocap.io import read_metadata

    files_a, files_b = result_files(a, {".parquet", ".csv"}, under), result_files(b, {".parquet", ".csv"}, under)
    if subset:
        assert set(files_a) <= set(files_b), sorted(set(files_a) - set(files_b))
    else:
        assert files_a == files_b
    assert files_a
    for rel in files_a:
        if rel.suffix == ".parquet":
            pd.testing.assert_frame_equal(pd.read_parquet(a / rel), pd.read_parquet(b / rel), check_exact=True,
                                          obj=str(rel))
            assert read_metadata(a / rel) == read_metadata(b / rel), rel
        else:
            pd.testing.assert_frame_equal(pd.read_csv(a / rel), pd.read_csv(b / rel), check_exact=True,
                                          obj=str(rel))
    return files_a


# ----------------------------------------------------------------------------------------------------
# 1. The SLURM profile, dry run


@pytest.fixture(scope="module")
def slurm_dry_run(tmp_path_factory, package_snapshot, launched):
    workdir = workflow_copy(tmp_path_factory.mktemp("slurm"), profiles=True)
    proc = subprocess.run(snakemake_cmd("-n", "--profile", "profiles/slurm", "--configfile", "tiny.yaml"),
                          cwd=workdir, capture_output=True, text=True, env=snakemake_env(package_snapshot),
                          timeout=300)
    return workdir, proc


def job_blocks(output: str, rule: str):
    """The job blocks ('rule X:' or 'localrule X:' up to the next blank line) of `rule` in a dry run."""
    blocks, current = [], None
    for line in output.splitlines():
        if line.strip() in (f"rule {rule}:", f"localrule {rule}:"):
            current = [line.strip()]
            blocks.append(current)
        elif current is not None:
            if not line.strip():
                current = None
            else:
                current.append(line.strip())
    return blocks


def test_slurm_executor_plugin_is_installed():
    import snakemake_executor_plugin_slurm  # noqa: F401


@workflow
def test_slurm_profile_dry_run_plans_the_chunks(slurm_dry_run):
    workdir, proc = slurm_dry_run
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-4000:]
    jobs = planned(out)
    assert jobs["statics_chunk"] == TINY["statics"]["chunks"] == 2, jobs
    assert jobs["statics_merge"] == 1 and jobs["dynamics_simulate"] == len(TINY["dynamics"]["cases"]), jobs
    assert jobs["dynamics_map_chunk"] == TINY["dynamics"]["map"]["chunks"] == 2, jobs
    assert not (workdir / "results").exists()


@workflow
def test_slurm_profile_gives_the_chunks_their_resources(slurm_dry_run):
    _, proc = slurm_dry_run
    blocks = job_blocks(proc.stdout + proc.stderr, "statics_chunk")
    assert len(blocks) == 2
    for block in blocks:
        text = "\n".join(block)
        assert "threads: 2" in text and "cpus_per_task=2" in text and "mem_mb=3000" in text, text
    blocks = job_blocks(proc.stdout + proc.stderr, "dynamics_map_chunk")
    assert len(blocks) == 2
    for block in blocks:
        text = "\n".join(block)
        assert "mem_mb=1500" in text and "runtime=60" in text, text


# ----------------------------------------------------------------------------------------------------
# 6. Bad inputs: configurations (through Snakemake) and command lines


def tiny_with(path, value):
    return with_setting(TINY, path, value)


RIGID = ("dynamics", "cases", "rigid")

# name -> (config as a Python object, or raw YAML text; a text the message must contain)
NEW_BAD = {
    "absurd count n = 10**9": (tiny_with(("statics", "grid", "E", "n"), 10**9), "statics.grid.E.n"),
    "negative chunks": (tiny_with(("statics", "chunks"), -1), "statics.chunks"),
    "string bound": (tiny_with(("statics", "grid", "E", "min"), "0.1"), "statics.grid.E.min"),
    "boolean count": (tiny_with(("statics", "grid", "B", "n"), True), "statics.grid.B.n"),
    "B min > max": (tiny_with(("statics", "grid", "B"), {"min": 5.0, "max": 2.0, "n": 3}), "statics.grid.B"),
    "zero collocation tolerance": (tiny_with(("statics", "collocation", "tol"), 0.0), "statics.collocation.tol"),
    "NaN in a case": (tiny_with((*RIGID, "dimensionless", "E"), float("nan")), "dynamics.cases.rigid.dimensionless.E"),
    "infinite t_end in a case": (tiny_with((*RIGID, "t_end"), float("inf")), "dynamics.cases.rigid.t_end"),
    "negative k": (tiny_with((*RIGID, "dimensionless", "k"), -1.0), "dynamics.cases.rigid.dimensionless.k"),
    "unknown case key": (tiny_with((*RIGID, "tend"), 5.0), "dynamics.cases.rigid.tend"),
    "zero solver rtol": (tiny_with(("dynamics", "solver", "rtol"), 0.0), "dynamics.solver.rtol"),
    "empty formats": (tiny_with(("figures", "formats"), []), "figures.formats"),
    "config is a list": ("- statics\n- dynamics\n", "Config file must be given as JSON or YAML"),
    "broken YAML": ("statics: {grid: [\n", "Config file is not valid JSON or YAML"),
}
# From test_config.BAD, the cases that its own Snakemake test (WORKFLOW_BAD) does not run.
FROM_BAD = ["zero bound", "zero count (empty grid)", "unknown statics key", "fluid and viscosity"]
assert not set(FROM_BAD) & set(WORKFLOW_BAD)
# Each Snakemake start costs seconds: these new cases are checked by check_config only.
CHECK_CONFIG_ONLY = ["boolean count", "negative k", "zero solver rtol", "empty formats"]
SNAKEMAKE_BAD = {**{name: BAD[name] for name in FROM_BAD},
                 **{name: case for name, case in NEW_BAD.items() if name not in CHECK_CONFIG_ONLY}}


def refused_by_snakemake(args):
    name, workdir, env = args
    config, _ = SNAKEMAKE_BAD[name]
    text = config if isinstance(config, str) else yaml.safe_dump(config)
    (workdir / "bad.yaml").write_text(text)
    # Not a dry run, and a cheap target: had the configuration been accepted, results/ would appear.
    proc = subprocess.run(snakemake_cmd("-j1", "results/statics/grid.parquet", "--configfile", "bad.yaml"),
                          cwd=workdir, capture_output=True, text=True, env=env, timeout=300)
    return proc, (workdir / "results").exists()


@pytest.fixture(scope="module")
def snakemake_refusals(tmp_path_factory, package_snapshot):
    env = snakemake_env(package_snapshot)
    jobs = [(name, copy_workflow(tmp_path_factory.mktemp("bad")), env) for name in SNAKEMAKE_BAD]
    with ThreadPoolExecutor(max_workers=4) as pool:
        return dict(zip(SNAKEMAKE_BAD, pool.map(refused_by_snakemake, jobs)))


@pytest.mark.parametrize("name", [n for n, (c, _) in NEW_BAD.items() if not isinstance(c, str)])
def test_check_config_names_the_key_of_new_cases(name):
    config, key = NEW_BAD[name]
    errors = check_config(config, SCHEMA)
    assert any(e.startswith(key + ":") or e.startswith(key + " ") for e in errors), errors


def test_tiny_config_is_valid():
    assert check_config(TINY, SCHEMA) == []


@workflow
@pytest.mark.parametrize("name", list(SNAKEMAKE_BAD))
def test_snakemake_refuses_bad_config_before_any_job(snakemake_refusals, name):
    proc, wrote_results = snakemake_refusals[name]
    assert_refused_by_snakemake(proc, SNAKEMAKE_BAD[name][1], wrote_results)


def simulate_args(*extra, out="run.csv", **replace):
    """`simulate` arguments of a valid, 5-step run, with options replaced (None drops one) or added."""
    options = {"--E": "1.0", "--B": "2.0", "--k": "0", "--max-steps": "5", "--out": out}
    if out is None:
        del options["--out"]
    for key, value in replace.items():
        key = "--" + key.replace("_", "-")
        if value is None:
            options.pop(key, None)
        else:
            options[key] = value
    args = ["simulate"]
    for key, value in options.items():
        args += [key, value]
    return args + list(extra)


BAD_CLI = {
    "negative --E": (simulate_args(E="-1"), "--E"),
    "zero --E": (simulate_args(E="0"), "--E"),
    "infinite --E": (simulate_args(E="inf"), "--E"),
    "NaN --B": (simulate_args(B="nan"), "--B"),
    "non-numeric --B": (simulate_args(B="two"), "--B"),
    "negative --k": (simulate_args(k="-0.5"), "--k"),
    "--k with --no-tanner": (simulate_args("--no-tanner"), "--no-tanner"),
    "--gamma without --aspect": (simulate_args("--gamma", "60", k=None), "--aspect"),
    "sharp with --delta": (simulate_args("--contact", "sharp", "--delta", "0.01"), "--delta"),
    "negative --delta": (simulate_args("--contact", "film", "--delta", "-1"), "--delta"),
    "unknown contact": (simulate_args("--contact", "glue"), "--contact"),
    "bad --out suffix": (simulate_args(out="run.txt"), "--out"),
    "double --out suffix": (simulate_args(out="run.parquet.bak"), "--out"),
    "missing --out": (simulate_args(out=None), "--out"),
    "absurd --n-nodes": (simulate_args("--n-nodes", str(10**9)), "--n-nodes"),
    "fractional --n-nodes": (simulate_args("--n-nodes", "40.5"), "--n-nodes"),
    "zero --max-steps": (simulate_args(max_steps="0"), "--max-steps"),
    "absurd --max-steps": (simulate_args(max_steps=str(10**12)), "--max-steps"),
    "zero --t-end": (simulate_args("--t-end", "0"), "--t-end"),
    "infinite --rtol": (simulate_args("--rtol", "inf"), "--rtol"),
    "unknown option": (simulate_args("--frobnicate", "3"), "--frobnicate"),
    "equilibria zero --E": (["equilibria", "--E", "0", "--B", "2"], "--E"),
    "equilibria NaN --B": (["equilibria", "--E", "1", "--B", "nan"], "--B"),
    "equilibria too few --n-nodes": (["equilibria", "--E", "1", "--B", "2", "--n-nodes", "2"], "--n-nodes"),
}


def cli_in(workdir, args):
    workdir.mkdir()
    proc = subprocess.run([sys.executable, "-m", "elastocap", *args], cwd=workdir, capture_output=True,
                          text=True, env=subprocess_env(), timeout=120)
    return proc, sorted(p.name for p in workdir.iterdir())


@pytest.fixture(scope="module")
def cli_refusals(tmp_path_factory):
    base = tmp_path_factory.mktemp("cli")
    with ThreadPoolExecutor(max_workers=4) as pool:
        futures = {name: pool.submit(cli_in, base / f"case{i}", args)
                   for i, (name, (args, _)) in enumerate(BAD_CLI.items())}
        return {name: f.result() for name, f in futures.items()}


@pytest.mark.parametrize("name", list(BAD_CLI))
def test_cli_refuses_bad_arguments(cli_refusals, name):
    proc, files = cli_refusals[name]
    assert_usage_error(proc, BAD_CLI[name][1])
    assert files == [], files


def test_there_are_at_least_twenty_bad_input_cases():
    assert len(SNAKEMAKE_BAD) + len(BAD_CLI) >= 20


# ----------------------------------------------------------------------------------------------------
# 5. Code hashes


def test_code_hash_follows_file_contents_not_location(tmp_path):
    package = ROOT / "elastocap"
    first, second = tmp_path / "a", tmp_path / "b"
    for dest in (first, second):
        shutil.copytree(package, dest, ignore=shutil.ignore_patterns("__pycache__"))
    parts = ("statics", "numerics", "model.py")
    original = code_hash(*(package / p for p in parts))
    assert code_hash(*(first / p for p in parts)) == original == code_hash(*(second / p for p in parts))
    target = sorted((second / "statics").rglob("*.py"))[-1]
    target.write_text(target.read_text() + "\n# a comment\n")
    changed = code_hash(*(second / p for p in parts))
    assert changed != original
    # The dynamics hash does not cover statics/.
    dynamics = ("dynamics", "model.py", "rigid.py")
    assert code_hash(*(first / p for p in dynamics)) == code_hash(*(second / p for p in dynamics))
    # A new file counts too.
    (first / "statics" / "extra.py").write_text("X = 1\n")
    assert code_hash(*(first / p for p in parts)) not in (original, changed)


def test_canonical_params_do_not_depend_on_key_order():
    one = {"b": 1, "a": {"y": [{"q": 1, "p": 2}], "x": 0.5}}
    other = {"a": {"x": 0.5, "y": [{"p": 2, "q": 1}]}, "b": 1}
    assert str(one) != str(other)
    assert str(canonical(one)) == str(canonical(other)) == "{'a': {'x': 0.5, 'y': [{'p': 2, 'q': 1}]}, 'b': 1}"
    assert canonical(one) == one  # the same content


@workflow
def test_statics_code_change_plans_the_statics_chain_only(launched, package_snapshot, tmp_path):
    """A completed run, then dry runs importing another copy of the package: identical -> nothing to do;
    a comment appended under statics/ -> the statics jobs, planned because their `code` param changed.

    This edits a copy put first on PYTHONPATH, never the installed package itself."""
    workdir = launched["j2"]()["workdir"]
    shutil.copytree(package_snapshot / "elastocap", tmp_path / "elastocap")
    env = snakemake_env(tmp_path)

    def dry(*extra):
        proc = subprocess.run(snakemake_cmd("-n", *TARGETS, *extra, "--configfile", "tiny.yaml"), cwd=workdir,
                              capture_output=True, text=True, env=env, timeout=300)
        assert proc.returncode == 0, proc.stderr[-3000:]
        return proc.stdout + proc.stderr

    assert planned(dry()) == {}
    exact = tmp_path / "elastocap/statics/exact.py"
    exact.write_text(exact.read_text() + "\n# reliability test: a change of statics code\n")
    out = dry()
    jobs = planned(out)
    assert jobs["statics_chunk"] == 2 and jobs["statics_merge"] == 1, jobs
    assert "statics_grid" not in jobs, jobs
    assert not any(rule.startswith(("case_", "dynamics_")) for rule in jobs), jobs
    reasons = out.split("params have changed since last execution:")[1].splitlines()[1]
    assert "statics_chunk" in reasons and "dynamics" not in reasons, reasons
    changed = dry("--list-params-changes").splitlines()
    assert "results/statics/chunks/0.map.parquet" in changed
    assert "results/dynamics/rigid/trajectory.parquet" not in changed


# ----------------------------------------------------------------------------------------------------
# 2-4. The stand-in cluster, resume after a kill, determinism


@workflow
def test_local_cluster_run_equals_local_run(launched):
    cluster = launched["cluster"]()
    local = launched["j2"]()
    # Every job went through profiles/local-cluster/submit.sh, which logs each job script it runs.
    submitted = sorted(p.name for p in (cluster["workdir"] / "logs/cluster").iterdir())
    assert any("statics_chunk" in name for name in submitted), submitted
    # localrules (the merge, bookkeeping) stay on the submit host; a dry run cannot show this, since
    # Snakemake does not say in a dry run whether a job would run locally.
    for local_rule in ("statics_merge", "statics_grid", "cases_table"):
        assert not any(f".{local_rule}." in name for name in submitted), (local_rule, submitted)
    # The cluster run made the table targets only; the local run also made the figures' inputs.
    files = assert_same_tables(cluster["workdir"], local["workdir"], subset=True)
    assert {Path(t) for t in TABLE_TARGETS} <= set(files)


@workflow
def test_killed_run_resumes_to_the_same_tables(launched):
    resumed = launched["resumed"]()
    assert resumed["killed_running"] and resumed["first_returncode"] == -signal.SIGKILL, resumed
    assert "results/statics/regime_map.parquet" not in resumed["present_at_kill"], resumed
    assert "statics_merge" in resumed["log"]
    local = launched["j2"]()
    assert_same_tables(resumed["workdir"], local["workdir"])


@workflow
def test_two_clean_runs_are_identical(launched):
    from matplotlib.image import imread

    a, b = launched["j2"]()["workdir"], launched["resumed"]()["workdir"]
    assert_same_tables(a, b, under=("results/tables", "results/statics"))
    pngs = result_files(a, {".png"})
    assert sorted(Path(t) for t in FIGURE_TARGETS) == pngs
    assert pngs == result_files(b, {".png"})
    for rel in pngs:
        pixels_a, pixels_b = imread(a / rel), imread(b / rel)
        assert pixels_a.shape == pixels_b.shape and np.array_equal(pixels_a, pixels_b), rel


# ----------------------------------------------------------------------------------------------------
# 7. Failures are recorded, not dropped


@workflow
def test_failed_collocation_keeps_one_row_per_point_and_is_counted(launched):
    workdir = launched["failing"]()["workdir"]
    E, B = grid_points(FAILING["statics"]["grid"])
    regime_map = pd.read_parquet(workdir / "results/statics/regime_map.parquet")
    equilibria = pd.read_parquet(workdir / "results/statics/equilibria.parquet")
    assert len(regime_map) == len(E) and regime_map["point"].is_unique
    np.testing.assert_array_equal(regime_map.sort_values("point")[["E", "B"]].to_numpy(), np.c_[E, B])
    failed = equilibria["status"].str.startswith("collocation_failed")
    assert failed.sum() > 0
    assert (regime_map["status"] == "unverified").sum() == equilibria.loc[failed, "point"].nunique() > 0
    summary = pd.read_csv(workdir / "results/tables/statics_summary.csv").set_index("quantity")["value"]
    assert summary["n_points"] == len(E)
    assert summary["n_collocation_failed"] == failed.sum()
    assert summary["n_points_unverified"] == (regime_map["status"] == "unverified").sum()
    assert summary["n_branches"] == len(equilibria)


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_simulation_stopped_by_max_steps_keeps_its_rows(tmp_path, suffix):
    from elastocap.io import read_table

    out = tmp_path / f"run{suffix}"
    proc = subprocess.run([sys.executable, "-m", "elastocap", *simulate_args(out=str(out))], cwd=tmp_path,
                          capture_output=True, text=True, env=subprocess_env(), timeout=120)
    trajectory = read_table(out)
    assert_stopped_by_max_steps(proc, trajectory)
    assert np.isfinite(trajectory["zm"]).all() and trajectory["T"].is_monotonic_increasing
    assert (tmp_path / f"run.profiles{suffix}").exists()


# ----------------------------------------------------------------------------------------------------
# Regressions for bugs these tests found


def test_tables_get_the_same_permissions_as_other_files(tmp_path):
    from elastocap.io import write_json, write_table

    old = os.umask(0o022)
    try:
        reference = tmp_path / "plain.txt"
        reference.write_text("x\n")
        write_table(pd.DataFrame({"a": [1, 2]}), tmp_path / "t.parquet")
        write_table(pd.DataFrame({"a": [1, 2]}), tmp_path / "t.csv")
        write_json({"a": 1}, tmp_path / "t.json")
    finally:
        os.umask(old)
    expected = reference.stat().st_mode & 0o777
    for name in ("t.parquet", "t.csv", "t.json"):
        assert (tmp_path / name).stat().st_mode & 0o777 == expected, name
