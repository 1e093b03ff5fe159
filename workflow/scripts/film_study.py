from _common import setup_log
from elastocap.analysis.film_study import film_study
from elastocap.io import read_table, write_table

log = setup_log(snakemake)
write_table(film_study(read_table(snakemake.input[0])), snakemake.output[0])
