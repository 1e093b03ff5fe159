"""Shared by the workflow's thin scripts: send warnings and errors to the rule's log file."""

import logging
import sys


def setup_log(snakemake):
    path = snakemake.log[0] if snakemake.log else None
    handlers = [logging.FileHandler(path, mode="w")] if path else [logging.StreamHandler(sys.stderr)]
    logging.basicConfig(level=logging.INFO, handlers=handlers, force=True,
                        format="%(asctime)s %(levelname)s %(message)s")
    return logging.getLogger(snakemake.rule)
