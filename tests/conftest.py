import os
import sys
from pathlib import Path

import pytest

from workflow_copy import copy_workflow  # noqa: F401  (re-exported for the tests)

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


@pytest.fixture(scope="session")
def root():
    return ROOT


def snakemake_cmd(*args):
    return [str(BIN / "snakemake"), *args]


def subprocess_env():
    env = dict(os.environ)
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    env.setdefault("MPLBACKEND", "Agg")
    return env
