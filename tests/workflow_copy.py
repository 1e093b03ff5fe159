"""A runnable copy of the Snakemake workflow, for the tests and benchmarks/bench_reproduction.py (test support,
kept out of the library)."""

from __future__ import annotations

import shutil
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WORKFLOW_PARTS = ("Snakefile", "config", "workflow")


def copy_workflow(dest, root=ROOT, parts=WORKFLOW_PARTS) -> Path:
    """Copy the workflow under ``root`` (Snakefile, config/, workflow/; no results, no .snakemake) to ``dest``."""
    root, dest = Path(root), Path(dest)
    for name in parts:
        src = root / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, dest / name)
    return dest
