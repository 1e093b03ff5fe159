import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


@pytest.fixture(scope="session")
def root():
    return ROOT


def snakemake_cmd(*args):
    return [str(BIN / "snakemake"), *args]


def copy_workflow(dest: Path) -> Path:
    """A runnable copy of the workflow (Snakefile, config, workflow/) in `dest`."""
    import shutil

    for name in ("Snakefile", "config", "workflow"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, dest / name)
    return dest


def subprocess_env():
    env = dict(os.environ)
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    env.setdefault("MPLBACKEND", "Agg")
    return env
