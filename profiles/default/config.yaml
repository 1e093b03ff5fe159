# Local runs: `snakemake --profile profiles/default` is `snakemake -j2` with the project's habits.
cores: 2
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
# The greedy job selector: during a reproduction the Snakemake process itself used 416 s of CPU in 36 min, and
# sampling it found its main thread in the ILP job selector in about a fifth of the samples; every job takes one core.
scheduler: greedy
