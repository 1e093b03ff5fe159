import pandas as pd

from _common import setup_log
from elastocap.grids import grid_points
from elastocap.io import write_table

log = setup_log(snakemake)
E, B = grid_points(snakemake.params.grid)
write_table(pd.DataFrame({"point": range(E.size), "E": E, "B": B}), snakemake.output[0],
            metadata={"grid": snakemake.params.grid})
log.info("grid of %d points", E.size)
