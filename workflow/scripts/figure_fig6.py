from _common import figure_stem, setup_log
from elastocap.io import read_json, read_table
from elastocap.plotting.power_laws import fig6_power_laws

log = setup_log(snakemake)
fig = snakemake.params.figures
inp = snakemake.input
cases = {c: (read_table(t), read_json(r)["run"], float(read_json(m)["t_contact"]))
         for c, t, r, m in zip(snakemake.params.cases, inp.trajectories, inp.results, inp.measures)}
log.info(fig6_power_laws(cases, read_table(inp.power_laws), figure_stem(snakemake), formats=fig["formats"],
                         dpi=fig["dpi"]))
