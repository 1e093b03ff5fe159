from _common import figure_stem, setup_log
from elastocap.io import read_table
from elastocap.plotting.threshold import threshold_scaling

log = setup_log(snakemake)
fig = snakemake.params.figures
log.info(threshold_scaling(read_table(snakemake.input.table), read_table(snakemake.input.laws),
                           figure_stem(snakemake), formats=fig["formats"], dpi=fig["dpi"]))
