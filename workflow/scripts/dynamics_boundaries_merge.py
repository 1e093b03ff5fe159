import pandas as pd

from _common import setup_log
from elastocap.io import read_table, write_table
from elastocap.studies.options import MapOptions
from elastocap.studies.boundaries import (COLUMNS, RUN_COLUMNS, against_statics, boundary_rows, static_edges,
                                          summary)

log = setup_log(snakemake)
inp, out = snakemake.input, snakemake.output
crossings = pd.concat([read_table(p) for p in inp.crossings], ignore_index=True).reindex(columns=COLUMNS)
crossings["reason"] = crossings["reason"].astype("str").fillna("")  # all-empty reasons read back as float NaN
runs = pd.concat([read_table(p) for p in inp.runs], ignore_index=True).reindex(columns=RUN_COLUMNS)
options = MapOptions.from_section({**snakemake.params.map, "boundaries": snakemake.params.boundaries})
edges = static_edges(boundary_rows(options), allow_tensile=snakemake.params.allow_tensile)
write_table(crossings, out.crossings)
write_table(runs, out.runs)
write_table(against_statics(crossings, edges), out.against_statics)
write_table(summary(crossings, runs), out.summary)
log.info("%d crossings from %d runs", len(crossings), len(runs))
