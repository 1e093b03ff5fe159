from _common import figure_stem, setup_log
from elastocap.io import read_json, read_table
from elastocap.plotting.power_laws import fig5_collapse

log = setup_log(snakemake)
fig = snakemake.params.figures
inp = snakemake.input
trajectories = {c: (read_table(t), read_json(r)["run"])
                for c, t, r in zip(snakemake.params.cases, inp.trajectories, inp.results)}
log.info(fig5_collapse(trajectories, read_table(inp.alpha_curve), read_table(inp.collapse), read_table(inp.t_prime),
                       read_table(inp.t_prime_fits), figure_stem(snakemake), formats=fig["formats"], dpi=fig["dpi"]))
