import pandas as pd

from _common import setup_log
from elastocap.io import read_table, write_table
from elastocap.studies.options import LawOptions
from elastocap.studies.threshold_scaling import SCALING_COLUMNS, fit_laws

log = setup_log(snakemake)
rows = pd.concat([read_table(p) for p in snakemake.input], ignore_index=True)[SCALING_COLUMNS]
laws = fit_laws(rows, LawOptions.from_section(snakemake.params.laws))
write_table(rows, snakemake.output.table)
write_table(laws, snakemake.output.laws)
log.info("threshold scaling laws:\n%s", laws[["model", "n_nodes", "side", "quantity", "verdict", "law"]].to_string())
