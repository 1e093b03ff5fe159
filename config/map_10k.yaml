# The dynamic map at 10,000 points (125 x 80) with its boundaries traced, for a cluster. An overlay of the
# default configuration (later files override earlier ones key by key):
#   snakemake --profile profiles/slurm --configfile config/config.yaml config/map_10k.yaml
# profiles/slurm submits the map chunks and the boundary chunks as two SLURM job arrays (50 and 21 tasks).
dynamics:
  map:
    grid:
      E: {min: 1.0, max: 300.0, n: 125, spacing: log}
      B: {min: 1.2, max: 8.0, n: 80, spacing: log}
    chunks: 50              # 200 runs to rest per array task
    boundaries:
      rel_tol: 0.005
      extra_B: [2.0, 4.0]
      chunks: 21            # 82 B rows, 3-4 per array task
