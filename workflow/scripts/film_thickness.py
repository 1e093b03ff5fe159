from _common import setup_log
from elastocap.analysis.film_thickness import effective_thickness
from elastocap.io import read_table, write_table

log = setup_log(snakemake)
table = effective_thickness(read_table(snakemake.input[0]), target=snakemake.params.target,
                            h0=snakemake.params.h0)
write_table(table, snakemake.output[0])
