from _common import setup_log
from elastocap.io import write_table
from elastocap.statics.branch_diagram import branch_diagram

log = setup_log(snakemake)
cfg = snakemake.params.diagrams
write_table(branch_diagram(cfg["B"], cfg["E_range"], cfg["n_zm"]), snakemake.output[0])
