from _common import figure_stem, setup_log
from elastocap.io import read_json, read_table
from elastocap.plotting.figures import fig4

log = setup_log(snakemake)
fig = snakemake.params.figures
inp = snakemake.input
cases = snakemake.params.cases
trajectories = {c: (read_table(t), read_json(r)["run"]) for c, t, r in zip(cases, inp.trajectories, inp.results)}
rigid = {c: read_table(p) for c, p in zip(cases, inp.rigid)}
profiles = {c: read_table(p) for c, p in zip(cases, inp.profiles)}
log.info(fig4(trajectories, rigid, profiles, figure_stem(snakemake), formats=fig["formats"], dpi=fig["dpi"]))
