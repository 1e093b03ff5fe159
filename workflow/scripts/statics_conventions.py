from _common import setup_log
from elastocap.grids import grid_points
from elastocap.io import write_table
from elastocap.statics.conventions import convention_table

log = setup_log(snakemake)
E, B = grid_points(snakemake.params.conventions["grid"])
table = convention_table(E, B)
write_table(table, snakemake.output[0])
log.info("%d conventions on %d points; all three statements reproduced by: %s", len(table), E.size,
         ", ".join(table.loc[table["all_three"], "convention"]) or "none")
