import pandas as pd

from _common import setup_log
from elastocap.analysis.collapse import COLLAPSE_COLUMNS, collapse_rows
from elastocap.io import read_json, read_table, write_table

log = setup_log(snakemake)
inp, par = snakemake.input, snakemake.params
names = [c for group in par.groups.values() for c in group]
own = {c: (read_table(t), read_json(r)["run"]) for c, t, r in zip(names, inp.own_trajectories, inp.own)}
common = {c: (read_table(t), read_json(r)["run"]) for c, t, r in zip(par.common, inp.common_trajectories, inp.common)}
table = pd.DataFrame(collapse_rows(par.groups, own, common, par.reference_fluid), columns=COLLAPSE_COLUMNS)
write_table(table, snakemake.output[0])
log.info("viscosity collapse:\n%s", table.to_string())
