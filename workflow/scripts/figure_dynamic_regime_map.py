from _common import figure_stem, setup_log
from elastocap.io import read_table
from elastocap.plotting.dynamic_map import dynamic_regime_map

log = setup_log(snakemake)
fig = snakemake.params.figures
inp = snakemake.input
boundaries = read_table(inp.boundaries) if "boundaries" in inp.keys() else None
edges = read_table(inp.edges) if "edges" in inp.keys() else None
log.info(dynamic_regime_map(read_table(inp.map), read_table(inp.regime_map), read_table(inp.equilibria),
                            figure_stem(snakemake), boundaries=boundaries, edges=edges, formats=fig["formats"],
                            dpi=fig["dpi"]))
