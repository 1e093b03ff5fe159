# SLURM through snakemake-executor-plugin-slurm: `snakemake --profile profiles/slurm`.
# Site settings (account, partition) go on the command line or in your own profile, e.g.
#   snakemake --profile profiles/slurm --default-resources slurm_account=ACC slurm_partition=PART
# Rules listed in the Snakefile's `localrules` (merges, tables, figures) run on the submit host.
executor: slurm
jobs: 200
latency-wait: 60
rerun-incomplete: true
retries: 1
show-failed-logs: true
slurm-array-jobs: statics_chunk,dynamics_map_chunk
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
  dynamics_map_chunk:     # tens of runs to rest per chunk, ~1-3 s each (README: map cost)
    runtime: 60
    mem_mb: 1500
    cpus_per_task: 1
