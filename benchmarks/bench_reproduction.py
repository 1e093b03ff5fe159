"""Time a clean reproduction: ``snakemake -j2`` in a fresh temporary copy of the workflow.

Run: .venv/bin/python benchmarks/bench_reproduction.py [--quick] [--jobs J] [--keep]

The copy holds what tests/workflow_copy.py ``copy_workflow`` copies (Snakefile, config/, workflow/; no results,
no .snakemake, no profiles), so every job runs. Default: the default config (config/config.yaml, the full
reproduction; this takes a long time). --quick: ``--configfile config/smoke.yaml`` (the CI smoke run).
Printed: wall time, the CPU time of all child processes (user + sys), the number of jobs and of result
files, and per rule the number of jobs, their summed and longest duration, from the start and finish
stamps of Snakemake's own log (1 s resolution; jobs overlap with -j2, so the sum exceeds the wall time).
The temporary copy is removed afterwards unless --keep.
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


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="run config/smoke.yaml instead of the default config")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--keep", action="store_true", help="keep the temporary copy")
    a = ap.parse_args(argv)
    work = Path(tempfile.mkdtemp(prefix="elastocap_repro_"))
    copy_workflow(work)
    cmd = [str(BIN / "snakemake"), f"-j{a.jobs}"] + (["--configfile", "config/smoke.yaml"] if a.quick else [])
    env = dict(os.environ)
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    env.setdefault("MPLBACKEND", "Agg")
    print(f"snakemake {' '.join(cmd[1:])} in {work} "
          f"({'config/smoke.yaml' if a.quick else 'default config/config.yaml'})", flush=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    with open(work / "bench_snakemake.out", "w") as fh:
        rc = subprocess.run(cmd, cwd=work, env=env, stdout=fh, stderr=subprocess.STDOUT).returncode
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    logs = sorted((work / ".snakemake" / "log").glob("*.snakemake.log"))
    times = rule_times(logs[-1]) if logs else {}
    n_files = sum(1 for p in (work / "results").rglob("*") if p.is_file()) if (work / "results").exists() else 0
    n_jobs = sum(len(v) for v in times.values())
    print(f"exit status {rc}; wall {wall:.1f} s ({wall / 60:.1f} min); CPU of all children {cpu:.1f} s "
          f"(CPU/wall {cpu / wall:.2f} on -j{a.jobs}); {n_jobs} jobs finished; {n_files} files in results/")
    if times:
        print(f"\n{'rule':42} {'jobs':>5} {'sum s':>8} {'max s':>7}")
        for rule, d in sorted(times.items(), key=lambda kv: -sum(kv[1])):
            print(f"{rule:42} {len(d):5d} {sum(d):8.0f} {max(d):7.0f}")
        print(f"{'all jobs':42} {n_jobs:5d} {sum(sum(d) for d in times.values()):8.0f}")
    if rc != 0:
        print("\nsnakemake failed; last lines of its output:")
        print("\n".join((work / "bench_snakemake.out").read_text().splitlines()[-30:]))
    if a.keep or rc != 0:
        print(f"\nkept {work}")
    else:
        shutil.rmtree(work, ignore_errors=True)
    return rc


if __name__ == "__main__":
    sys.exit(main())
