import pandas as pd

from _common import setup_log
from elastocap.io import read_table, write_table
from elastocap.statics.summary import summarise

log = setup_log(snakemake)
equilibria = pd.concat([read_table(p) for p in snakemake.input.equilibria], ignore_index=True)
regime_map = pd.concat([read_table(p) for p in snakemake.input.regime_map], ignore_index=True)
write_table(equilibria, snakemake.output.equilibria)
write_table(regime_map, snakemake.output.regime_map)
write_table(summarise(equilibria, regime_map), snakemake.output.summary)
