from _common import figure_stem, setup_log
from elastocap.io import read_table
from elastocap.plotting.film import film_thickness

log = setup_log(snakemake)
fig = snakemake.params.figures
log.info(film_thickness(read_table(snakemake.input.study), read_table(snakemake.input.thickness),
                        figure_stem(snakemake), formats=fig["formats"], dpi=fig["dpi"]))
