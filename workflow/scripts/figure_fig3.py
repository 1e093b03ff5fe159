from _common import figure_stem, setup_log
from elastocap.io import read_table
from elastocap.plotting.figures import fig3

log = setup_log(snakemake)
fig = snakemake.params.figures
solver = snakemake.params.solver
log.info(fig3(read_table(snakemake.input[0]), figure_stem(snakemake), h0=fig["family_h0"],
              default_contact=solver["contact"], default_delta=solver["delta"] if solver["contact"] == "film" else None,
              formats=fig["formats"], dpi=fig["dpi"]))
