from _common import figure_stem, setup_log
from elastocap.io import read_json, read_table
from elastocap.plotting.figures import fig5

log = setup_log(snakemake)
fig = snakemake.params.figures
inp = snakemake.input
trajectories = {c: (read_table(t), read_json(r)["run"])
                for c, t, r in zip(snakemake.params.cases, inp.trajectories, inp.results)}
log.info(fig5(trajectories, read_table(inp.measures), figure_stem(snakemake), formats=fig["formats"],
              dpi=fig["dpi"]))
