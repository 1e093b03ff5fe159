# SLURM through snakemake-executor-plugin-slurm: `snakemake --profile profiles/slurm`.
# Site settings (account, partition) go on the command line or in your own profile, e.g.
#   snakemake --profile profiles/slurm --default-resources slurm_account=ACC slurm_partition=PART
# Rules listed in the Snakefile's `localrules` (merges, tables, figures) run on the submit host.
# The 10,000-point map: add `--configfile config/config.yaml config/map_10k.yaml`.
executor: slurm
jobs: 200
latency-wait: 60
rerun-incomplete: true
retries: 1
show-failed-logs: true
slurm-array-jobs: statics_chunk,dynamics_map_chunk,dynamics_boundaries_chunk
default-resources:
  runtime: 30          # minutes
  mem_mb: 2000
  cpus_per_task: 1
set-threads:
  statics_chunk: 2
set-resources:
  statics_chunk:
    runtime: 30
    mem_mb: 3000
    cpus_per_task: 2
  dynamics_simulate:
    runtime: 240
    mem_mb: 2000
    cpus_per_task: 1
  dynamics_map_chunk:     # up to a few hundred runs to rest per chunk, ~0.3 s CPU each (README: map cost)
    runtime: 60
    mem_mb: 1500
    cpus_per_task: 1
  dynamics_boundaries_chunk:  # a few B rows per chunk, ~25 bisection runs per row (config/map_10k.yaml)
    runtime: 60
    mem_mb: 1500
    cpus_per_task: 1
