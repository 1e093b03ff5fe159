"""Shared by the workflow's thin scripts: send warnings and errors to the rule's log file."""

import logging
import sys
from pathlib import Path


def setup_log(snakemake):
    path = snakemake.log[0] if snakemake.log else None
    handlers = [logging.FileHandler(path, mode="w")] if path else [logging.StreamHandler(sys.stderr)]
    logging.basicConfig(level=logging.INFO, handlers=handlers, force=True,
                        format="%(asctime)s %(levelname)s %(message)s")
    return logging.getLogger(snakemake.rule)


def figure_stem(snakemake) -> str:
    """The common stem of a figure rule's outputs (one file per format)."""
    stems = {str(Path(p).with_suffix("")) for p in snakemake.output}
    assert len(stems) == 1, stems
    return stems.pop()
