import os
import sys
from pathlib import Path

for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")   # as the Snakefile sets for its jobs (set before numpy loads)

import pytest

from workflow_copy import copy_workflow  # noqa: F401  (re-exported for the tests)

ROOT = Path(__file__).resolve().parents[1]
WORKFLOW_LIB = ROOT / "workflow" / "lib"
"""The workflow's own Python helpers (``rerun_params``), importable by the tests as the rules import them."""
if str(WORKFLOW_LIB) not in sys.path:
    sys.path.insert(0, str(WORKFLOW_LIB))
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
