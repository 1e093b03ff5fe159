"""Shared by the benchmarks: one measurement on the working tree and on a baseline commit, side by side.

Every bench takes ``--baseline REV`` (default ``HEAD~1``, HEAD's parent; ``none``: the working tree alone) and
``--rounds N``. The baseline's ``elastocap/`` is unpacked from ``git archive REV`` into a temporary directory.
Each tree's measurement runs in a process of its own (the bench re-run with ``--worker``) with that tree first
on ``PYTHONPATH`` and one BLAS thread; the bench's own code is the working tree's for both. The trees alternate
over the rounds so that both see the same load, and each quantity is the least over the rounds.

Printed: each quantity of both trees and the ratio baseline / working tree (above 1: the working tree is
cheaper), first as kernel costs (the bench's timed calls), then as a user waits for them (whole commands,
``python -m elastocap ...``: wall time and the child's CPU). No targets: a ratio is read against the
question asked of it.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WORKER = "--worker"
DEFAULT_BASELINE = "HEAD~1"
ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def add_arguments(parser, default=DEFAULT_BASELINE):
    """``--baseline``, ``--rounds`` and the hidden ``--worker`` on a bench's parser."""
    parser.add_argument("--baseline", default=default,
                        help=f"commit to compare with (default {default}; none: the working tree alone)")
    parser.add_argument("--rounds", type=int, default=1,
                        help="rounds of both trees, alternating; each quantity the least over the rounds")
    parser.add_argument(WORKER, action="store_true", help=argparse.SUPPRESS)


def forwarded(argv):
    """``argv`` without ``--baseline``, ``--rounds`` and ``--worker``: what a worker process is given."""
    out, skip = [], False
    for arg in argv:
        if skip:
            skip = False
        elif arg in ("--baseline", "--rounds"):
            skip = True
        elif not arg.startswith(("--baseline=", "--rounds=")) and arg != WORKER:
            out.append(arg)
    return out


def env(tree: Path, extra=None) -> dict:
    """The environment of a process measuring ``tree``: it first on ``PYTHONPATH``, one BLAS thread."""
    return {**os.environ, **ONE_THREAD, "PYTHONPATH": str(tree), **(extra or {})}


@contextlib.contextmanager
def trees(rev):
    """[(label, path)]: the baseline ``rev`` unpacked (none if ``rev`` is ``none`` or empty), then the working tree."""
    with tempfile.TemporaryDirectory(prefix="elastocap_baseline_") as tmp:
        found = []
        if rev and rev.lower() != "none":
            sha = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", rev], check=True,
                                 capture_output=True, text=True).stdout.strip()
            archive = Path(tmp) / "baseline.tar"
            subprocess.run(["git", "-C", str(ROOT), "archive", "-o", str(archive), sha, "elastocap"], check=True)
            base = Path(tmp) / "baseline"
            with tarfile.open(archive) as tar:
                tar.extractall(base, filter="data")
            found.append((f"baseline {sha}", base))
        found.append(("working tree", ROOT))
        yield found


def emit(quantities: dict) -> None:
    """In a worker: the measured quantities (name -> a cost, lower is cheaper) as the last line of stdout,
    after checking that the package measured is the tree on ``PYTHONPATH``."""
    import elastocap

    tree = Path(os.environ["PYTHONPATH"].split(os.pathsep)[0]).resolve()
    assert Path(elastocap.__file__).resolve().is_relative_to(tree), (elastocap.__file__, tree)
    print(json.dumps({name: float(value) for name, value in quantities.items()}), flush=True)


def run_worker(script, tree: Path, argv, extra=None):
    """(quantities, the worker's report, None) of ``script --worker argv`` on ``tree``, or (None, "", error)."""
    proc = subprocess.run([sys.executable, str(script), WORKER, *argv], env=env(tree, extra), cwd=ROOT,
                          capture_output=True, text=True)
    lines = proc.stdout.strip().splitlines()
    if proc.returncode != 0 or not lines:
        return None, "", (proc.stderr.strip().splitlines() or [f"exit {proc.returncode}"])[-1]
    return json.loads(lines[-1]), "\n".join(lines[:-1]), None


def command(tree: Path, argv, extra=None, cwd=None):
    """(wall s, child CPU s) of one ``python -m elastocap argv`` run on ``tree``."""
    before = os.times()
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "elastocap", *argv], env=env(tree, extra), cwd=cwd or tree,
                   check=True, capture_output=True)
    wall = time.perf_counter() - t0
    after = os.times()
    return wall, (after.children_user - before.children_user) + (after.children_system - before.children_system)


def _least(store, key, value):
    store[key] = min(store.get(key, math.inf), value)


def _placed(values, scratch):
    return [str(v).replace("{tmp}", scratch) for v in values]


def compare(script, argv, args, commands=(), warm_up=(), title=None):
    """The bench ``script`` on each tree (``args.baseline``, the working tree), ``args.rounds`` rounds
    alternating, and each whole command of ``commands`` ((label, argv, extra environment); ``{tmp}`` in an
    argument or a value stands for a scratch directory shared by the run); the commands of ``warm_up`` (same
    form) run once on each tree before any timing. Prints the working tree's report and the side-by-side
    tables. Returns 0, or 1 if the working tree failed."""
    argv = forwarded(argv)
    with tempfile.TemporaryDirectory(prefix="elastocap_bench_") as scratch, trees(args.baseline) as found:
        for _, cmd, extra in warm_up:
            for _, tree in found:
                command(tree, _placed(cmd, scratch), dict(zip(extra or {}, _placed((extra or {}).values(), scratch))),
                        cwd=scratch)
        labels = [label for label, _ in found]
        kernel = {label: {} for label in labels}
        wall = {label: {} for label in labels}
        cpu = {label: {} for label in labels}
        reports, failed = {}, {}
        for _ in range(max(1, args.rounds)):
            for label, tree in found:
                if label in failed:
                    continue
                quantities, report, error = run_worker(script, tree, argv)
                if quantities is None:
                    failed[label] = error
                    continue
                reports[label] = report
                for name, value in quantities.items():
                    _least(kernel[label], name, value)
                for name, cmd, extra in commands:
                    w, c = command(tree, _placed(cmd, scratch),
                                   dict(zip(extra or {}, _placed((extra or {}).values(), scratch))), cwd=scratch)
                    _least(wall[label], name, w)
                    _least(cpu[label], name, c)
    print(title or Path(script).name, "|", " vs ".join(labels), f"| least over {max(1, args.rounds)} round(s)")
    for label, error in failed.items():
        print(f"{label}: the measurement failed: {error}")
    if labels[-1] in reports:
        print(f"--- report of the {labels[-1]} ---")
        print(reports[labels[-1]])
    table("kernel costs", labels, kernel)
    table("whole commands, wall s (as a user waits)", labels, wall)
    table("whole commands, child CPU s", labels, cpu)
    return 1 if labels[-1] in failed else 0


def table(title, labels, values):
    """One row per quantity: each tree's value and, with a baseline, the ratio baseline / working tree."""
    names = list(dict.fromkeys(name for label in labels for name in values[label]))
    if not names:
        return
    print(f"--- {title} ---")
    header = ["quantity", *labels] + (["ratio"] if len(labels) > 1 else [])
    print(" | ".join(header))
    for name in names:
        row = [values[label].get(name, math.nan) for label in labels]
        cells = [name, *(f"{v:.4g}" for v in row)]
        if len(labels) > 1:
            cells.append(f"{row[0] / row[-1]:.2f}" if row[-1] > 0 and math.isfinite(row[0]) else "-")
        print(" | ".join(cells))
