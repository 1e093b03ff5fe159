"""Studies: sweeps of many dynamic runs, each returning a table -- the dynamic regime map (``dynamic_map``) and
its traced boundaries (``boundaries``), the contact threshold over B (``contact_threshold``) and near it
(``threshold_scaling``).

A floor above ``statics``, ``dynamics`` and ``analysis``; below ``plotting`` and ``cli``; no Snakemake here.
Import the modules themselves (``from elastocap.studies import boundaries``); nothing is re-exported here, so
importing one study does not load the others.
"""
