"""What the workflow's rules receive as ``params``, so that Snakemake's params rerun trigger sees exactly what
a rule depends on: config subsections in a canonical form (the hash of the code a rule runs is
``code_closure.script_closure``, found from its script's imports).

Snakemake glue, kept beside the workflow (``workflow/rules/common.smk`` puts this directory on ``sys.path``);
the ``elastocap`` package itself knows nothing of Snakemake.
"""

from __future__ import annotations

import hashlib
from pathlib import Path


def code_hash(*paths) -> str:
    """SHA-256 of the Python sources at `paths` (files or directories). The rules no longer use it (a kept list of
    paths missed files: their `code` params are their scripts' closures, ``code_closure``); kept for callers."""
    digest = hashlib.sha256()
    for root in map(Path, paths):
        files = sorted(root.rglob("*.py")) if root.is_dir() else [root]
        for path in files:
            digest.update(path.name.encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def canonical(node):
    """`node` with every mapping's keys sorted: Snakemake compares params by their text, so key order
    in a config file must not look like a change."""
    if isinstance(node, dict):
        return {k: canonical(node[k]) for k in sorted(node)}
    if isinstance(node, list):
        return [canonical(v) for v in node]
    return node
