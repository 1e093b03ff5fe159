import pandas as pd

from _common import setup_log
from elastocap.studies.dynamic_map import summary
from elastocap.io import read_table, write_table

log = setup_log(snakemake)
table = pd.concat([read_table(p) for p in snakemake.input], ignore_index=True).sort_values("point")
write_table(table.reset_index(drop=True), snakemake.output.map)
write_table(summary(table), snakemake.output.summary)
