import pandas as pd

from _common import setup_log
from elastocap.io import read_table, write_table
from elastocap.studies.robustness import RobustnessOptions, summary

log = setup_log(snakemake)
options = RobustnessOptions.from_section(snakemake.params.robustness)
table = pd.concat([read_table(p) for p in snakemake.input], ignore_index=True).sort_values("point")
write_table(table.reset_index(drop=True), snakemake.output.table)
write_table(summary(table, options.max_cpu_s), snakemake.output.summary)
