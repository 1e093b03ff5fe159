# Local runs: `snakemake --profile profiles/default` is `snakemake -j2` with the project's habits.
cores: 2
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
# The greedy job selector: the ILP one cost the Snakemake process itself about 20 % of a core (400 s of CPU
# over a 36-minute reproduction) choosing among jobs that all take one core.
scheduler: greedy
