from _common import figure_stem, setup_log
from elastocap.io import read_json, read_table
from elastocap.plotting.figures import fig6

log = setup_log(snakemake)
fig = snakemake.params.figures
inp = snakemake.input
measures = read_json(inp.measures)
fits = {name: {"exponent": measures[f"fit_{name}_exponent"], "prefactor": measures[f"fit_{name}_prefactor"],
               "T0": measures[f"fit_{name}_T0"], "T1": measures[f"fit_{name}_T1"]}
        for name in sorted({k[4:].rsplit("_", 1)[0] for k in measures if k.startswith("fit_") and k.endswith("_T0")})}
log.info(fig6((read_table(inp.trajectory), read_json(inp.result)["run"]), fits, figure_stem(snakemake),
              formats=fig["formats"], dpi=fig["dpi"]))
