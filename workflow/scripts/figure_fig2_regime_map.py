from _common import figure_stem, setup_log
from elastocap.io import read_table
from elastocap.paper import example_regimes
from elastocap.plotting.figures import fig2_regime_map

log = setup_log(snakemake)
fig = snakemake.params.figures
inp = snakemake.input
caption = fig2_regime_map(read_table(inp.regime_map), figure_stem(snakemake),
                          equilibria=read_table(inp.equilibria), examples=example_regimes(snakemake.params.examples),
                          fold_curves=read_table(inp.fold_curves), fold_points=read_table(inp.fold_points),
                          formats=fig["formats"], dpi=fig["dpi"])
log.info(caption)
