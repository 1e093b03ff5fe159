from _common import figure_stem, setup_log
from elastocap.io import read_table
from elastocap.plotting.figures import fig2_profiles

log = setup_log(snakemake)
fig = snakemake.params.figures
profiles = read_table(snakemake.input[0])
by_point = {(E, B): part for (E, B), part in profiles.groupby(["E", "B"], sort=True)}
log.info(fig2_profiles(by_point, figure_stem(snakemake), formats=fig["formats"], dpi=fig["dpi"]))
