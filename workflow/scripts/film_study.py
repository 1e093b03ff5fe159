from _common import setup_log
from elastocap.analysis.film_study import delta_fits, film_study
from elastocap.io import read_table, write_table

log = setup_log(snakemake)
cases = snakemake.params.cases
trajectories = {c: read_table(p) for c, p in zip(cases, snakemake.input.trajectories)}
events = {c: read_table(p) for c, p in zip(cases, snakemake.input.events)}
study = film_study(read_table(snakemake.input.measures), trajectories, events)
write_table(study, snakemake.output.study)
write_table(delta_fits(study), snakemake.output.fits)
