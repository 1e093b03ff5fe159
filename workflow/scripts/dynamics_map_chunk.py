from _common import setup_log
from elastocap.grids import chunk_bounds
from elastocap.dynamic_map import map_points, run_chunk
from elastocap.dynamics.options import SolverOptions
from elastocap.io import write_table

log = setup_log(snakemake)
cfg = snakemake.params.map
points = map_points(cfg)
lo, hi = chunk_bounds(len(points), cfg["chunks"], int(snakemake.wildcards.chunk))
options = SolverOptions(**snakemake.params.solver).updated(n_nodes=cfg["n_nodes"], rtol=cfg["rtol"])
table = run_chunk(points.iloc[lo:hi], options, allow_tensile=snakemake.params.allow_tensile)
write_table(table, snakemake.output[0])
log.info("map points %d-%d: %s", lo, hi, table["run_status"].value_counts().to_dict())
