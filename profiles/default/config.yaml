# Local runs: `snakemake --profile profiles/default` is `snakemake -j2` with the project's habits.
cores: 2
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
