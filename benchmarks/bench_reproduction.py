"""Time a clean reproduction: ``snakemake -j2`` in a fresh temporary copy of the workflow, optionally beside a
baseline commit's.

Run: .venv/bin/python benchmarks/bench_reproduction.py [--quick] [--jobs J] [--keep] [--baseline REV]
(``make bench-reproduction``; not part of ``make bench``: the default runs the full reproduction.)

The copy holds what tests/workflow_copy.py ``copy_workflow`` copies (Snakefile, config/, workflow/; no results,
no .snakemake, no profiles), so every job runs. Default: the default config (config/config.yaml, the full
reproduction; this takes a long time). --quick: ``--configfile config/smoke.yaml`` (the CI smoke run).
Printed: wall time, the CPU time of all child processes (user + sys), the number of jobs and of result
files, and per rule the number of jobs, their summed and longest duration, from the start and finish
stamps of Snakemake's own log (1 s resolution; jobs overlap with -j2, so the sum exceeds the wall time).
The temporary copy is removed afterwards unless --keep.

``--baseline REV`` (default none: a second reproduction doubles the cost) first reproduces REV's workflow
(``git archive REV`` of Snakefile, config/, workflow/ and elastocap/, its package first on ``PYTHONPATH``) in
the same way, then the working tree's, and prints the wall and CPU ratios baseline / working tree and each
rule's jobs and durations side by side.
"""

from __future__ import annotations

import argparse
import datetime as dt
import os
import re
import resource
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
sys.path.insert(0, str(ROOT / "tests"))

from workflow_copy import copy_workflow  # noqa: E402

STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
START = re.compile(r"^(?:local)?rule (\w+):$")
JOBID = re.compile(r"^\s+jobid: (\d+)$")
FINISH = re.compile(r"^Finished jobid: (\d+) \(Rule: (\w+)\)")


def rule_times(log_path: Path):
    """{rule: [durations in s]} from the start/finish stamps of a Snakemake log."""
    stamp = None
    pending_rule = None
    started, out = {}, defaultdict(list)
    for raw in log_path.read_text().splitlines():
        m = STAMP.match(raw.strip())
        if m:
            stamp = dt.datetime.strptime(" ".join(m.group(1).split()), "%a %b %d %H:%M:%S %Y")
            continue
        m = START.match(raw.strip())
        if m:
            pending_rule = (m.group(1), stamp)
            continue
        m = JOBID.match(raw)
        if m and pending_rule is not None:
            started[int(m.group(1))] = pending_rule
            pending_rule = None
            continue
        m = FINISH.match(raw.strip())
        if m and int(m.group(1)) in started:
            rule, t0 = started.pop(int(m.group(1)))
            out[rule].append((stamp - t0).total_seconds())
    return out


def prepare(work: Path, rev=None) -> Path:
    """A runnable workflow in ``work``: the working tree's (``copy_workflow``), or REV's with its package.
    Returns the directory to put first on ``PYTHONPATH``."""
    if rev is None:
        copy_workflow(work)
        return ROOT
    archive = work.parent / f"{work.name}.tar"
    subprocess.run(["git", "-C", str(ROOT), "archive", "-o", str(archive), rev, "Snakefile", "config", "workflow",
                    "elastocap"], check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(work, filter="data")
    archive.unlink()
    return work


def reproduce(work: Path, package: Path, quick: bool, jobs: int) -> dict:
    """Runs snakemake in ``work`` with ``package`` first on the path: exit status, wall, children's CPU, the
    durations of each rule's jobs, the number of result files."""
    cmd = [str(BIN / "snakemake"), f"-j{jobs}"] + (["--configfile", "config/smoke.yaml"] if quick else [])
    env = dict(os.environ, PYTHONPATH=str(package))
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    env.setdefault("MPLBACKEND", "Agg")
    print(f"snakemake {' '.join(cmd[1:])} in {work} ({'config/smoke.yaml' if quick else 'default config/config.yaml'}; "
          f"package {package})", flush=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    with open(work / "bench_snakemake.out", "w") as fh:
        rc = subprocess.run(cmd, cwd=work, env=env, stdout=fh, stderr=subprocess.STDOUT).returncode
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    logs = sorted((work / ".snakemake" / "log").glob("*.snakemake.log"))
    times = rule_times(logs[-1]) if logs else {}
    return dict(rc=rc, wall=wall, cpu=(after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
                times=times, n_jobs=sum(len(v) for v in times.values()),
                n_files=sum(1 for p in (work / "results").rglob("*") if p.is_file()) if (work / "results").exists() else 0)


def report(label, r, jobs, work):
    wall, cpu = r["wall"], r["cpu"]
    print(f"{label}: exit status {r['rc']}; wall {wall:.1f} s ({wall / 60:.1f} min); CPU of all children {cpu:.1f} s "
          f"(CPU/wall {cpu / wall:.2f} on -j{jobs}); {r['n_jobs']} jobs finished; {r['n_files']} files in results/")
    if r["rc"] != 0:
        print(f"\nsnakemake failed in {work}; last lines of its output:")
        print("\n".join((work / "bench_snakemake.out").read_text().splitlines()[-30:]))


def rule_table(runs):
    """Each rule's jobs and summed and longest duration, one column group per run."""
    rules = sorted({rule for r in runs.values() for rule in r["times"]},
                   key=lambda rule: -sum(list(runs.values())[-1]["times"].get(rule, [0])))
    print(f"\n{'rule':42} " + " ".join(f"{label[:24]:>24}" for label in runs) + "   (jobs / sum s / max s)")
    for rule in rules:
        cells = []
        for r in runs.values():
            d = r["times"].get(rule, [])
            cells.append(f"{len(d):5d} {sum(d):8.0f} {max(d, default=0):7.0f}".rjust(24))
        print(f"{rule:42} " + " ".join(cells))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="run config/smoke.yaml instead of the default config")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--keep", action="store_true", help="keep the temporary copies")
    ap.add_argument("--baseline", default="none", help="commit to reproduce first, for ratios (default none)")
    a = ap.parse_args(argv)
    top = Path(tempfile.mkdtemp(prefix="elastocap_repro_"))
    revs = {}
    if a.baseline.lower() != "none":
        sha = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", a.baseline], check=True,
                             capture_output=True, text=True).stdout.strip()
        revs[f"baseline {sha}"] = sha
    revs["working tree"] = None
    runs, works = {}, {}
    for label, rev in revs.items():
        works[label] = top / label.replace(" ", "_")
        works[label].mkdir()
        runs[label] = reproduce(works[label], prepare(works[label], rev), a.quick, a.jobs)
    for label, r in runs.items():
        report(label, r, a.jobs, works[label])
    if len(runs) > 1:
        (b, o) = runs.values()
        print(f"ratios baseline / working tree: wall {b['wall'] / o['wall']:.2f}, CPU {b['cpu'] / o['cpu']:.2f}")
    if any(r["times"] for r in runs.values()):
        rule_table(runs)
    failed = any(r["rc"] != 0 for r in runs.values())
    if a.keep or failed:
        print(f"\nkept {top}")
    else:
        shutil.rmtree(top, ignore_errors=True)
    return 1 if failed else 0

if __name__ == "__main__":
    sys.exit(main())
