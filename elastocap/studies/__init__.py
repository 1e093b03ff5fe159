"""Studies: sweeps of many runs (maps, boundary tracing, the contact threshold), each returning a table.

A floor above ``statics``, ``dynamics`` and ``analysis``; below ``plotting`` and ``cli``; no Snakemake here.
"""
