import pandas as pd

from _common import setup_log
from elastocap.io import read_json, write_table

log = setup_log(snakemake)
table = pd.DataFrame([read_json(p) for p in snakemake.input])
write_table(table, snakemake.output.csv)
write_table(table, snakemake.output.parquet)
