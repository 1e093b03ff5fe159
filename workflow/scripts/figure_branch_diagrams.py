from _common import figure_stem, setup_log
from elastocap.io import read_table
from elastocap.plotting.branch_diagrams import branch_diagrams

log = setup_log(snakemake)
fig = snakemake.params.figures
inp = snakemake.input
dynamic_map = read_table(inp.map) if "map" in inp.keys() else None
log.info(branch_diagrams(read_table(inp.diagrams), read_table(inp.folds), figure_stem(snakemake),
                         dynamic_map=dynamic_map, formats=fig["formats"], dpi=fig["dpi"]))
