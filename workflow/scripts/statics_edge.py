import pandas as pd

from _common import setup_log
from elastocap.grids import grid_axis
from elastocap.io import write_table
from elastocap.statics.edge import fit_exponent, regime_I_upper_edge

log = setup_log(snakemake)
cfg = snakemake.params.edge
edge = regime_I_upper_edge(grid_axis(cfg["B"]), cfg["E_range"], allow_tensile=snakemake.params.allow_tensile)
write_table(edge, snakemake.output.edge)
fits = [{"window": name, "B_min": w[0], "B_max": w[1], **fit_exponent(edge, w)} for name, w in cfg["fits"].items()]
write_table(pd.DataFrame(fits), snakemake.output.exponents)
