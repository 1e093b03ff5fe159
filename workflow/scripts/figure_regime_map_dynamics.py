from _common import figure_stem, setup_log
from elastocap.io import read_table
from elastocap.paper import example_regimes
from elastocap.plotting.figures import fig2_regime_map

log = setup_log(snakemake)
fig = snakemake.params.figures
inp = snakemake.input
finals = read_table(inp.measures)[["case", "E", "B", "final_regime", "run_status"]]
log.info(fig2_regime_map(read_table(inp.regime_map), figure_stem(snakemake), equilibria=read_table(inp.equilibria),
                         dynamic_finals=finals, examples=example_regimes(snakemake.params.examples), formats=fig["formats"], dpi=fig["dpi"]))
