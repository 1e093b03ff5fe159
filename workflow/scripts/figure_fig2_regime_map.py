from _common import figure_stem, setup_log
from elastocap.io import read_table
from elastocap.paper import example_regimes
from elastocap.plotting.figures import fig2_regime_map

log = setup_log(snakemake)
fig = snakemake.params.figures
caption = fig2_regime_map(read_table(snakemake.input.regime_map), figure_stem(snakemake),
                          equilibria=read_table(snakemake.input.equilibria), examples=example_regimes(snakemake.params.examples), formats=fig["formats"],
                          dpi=fig["dpi"])
log.info(caption)
