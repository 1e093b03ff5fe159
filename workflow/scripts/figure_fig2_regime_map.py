from _common import figure_stem, setup_log
from elastocap.io import read_table
from elastocap.plotting.figures import fig2_regime_map

log = setup_log(snakemake)
fig = snakemake.params.figures
caption = fig2_regime_map(read_table(snakemake.input.regime_map), figure_stem(snakemake),
                          equilibria=read_table(snakemake.input.equilibria), formats=fig["formats"],
                          dpi=fig["dpi"])
log.info(caption)
