import os
import sys
from pathlib import Path

import pytest

from elastocap import io

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


@pytest.fixture(scope="session")
def root():
    return ROOT


def snakemake_cmd(*args):
    return [str(BIN / "snakemake"), *args]


def copy_workflow(dest: Path) -> Path:
    """A runnable copy of the workflow (Snakefile, config, workflow/) in `dest`."""
    return io.copy_workflow(ROOT, dest)


def subprocess_env():
    env = dict(os.environ)
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    env.setdefault("MPLBACKEND", "Agg")
    return env
