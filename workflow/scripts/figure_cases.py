from _common import setup_log
from elastocap.io import read_table
from elastocap.plotting.cases import cases_plane

log = setup_log(snakemake)
cases_plane(read_table(snakemake.input[0]), list(snakemake.output), dpi=snakemake.params.figures["dpi"])
