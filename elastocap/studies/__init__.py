"""Studies of many dynamic runs, each returning a table: the dynamic regime map (``dynamic_map``) and its
traced boundaries (``boundaries``). Above statics, dynamics and analysis; no Snakemake here."""

from elastocap.studies.boundaries import trace_rows
from elastocap.studies.dynamic_map import map_points, run_chunk

__all__ = ["map_points", "run_chunk", "trace_rows"]
