from _common import figure_stem, setup_log
from elastocap.io import read_table
from elastocap.plotting.robustness import robustness_map

log = setup_log(snakemake)
fig = snakemake.params.figures
log.info(robustness_map(read_table(snakemake.input[0]), figure_stem(snakemake), formats=fig["formats"],
                        dpi=fig["dpi"]))
