from _common import setup_log
from elastocap.grids import chunk_bounds
from elastocap.io import write_table
from elastocap.studies.dynamic_map import map_options, map_points, run_chunk

log = setup_log(snakemake)
cfg = snakemake.params.map
points = map_points(cfg)
lo, hi = chunk_bounds(len(points), cfg["chunks"], int(snakemake.wildcards.chunk))
table = run_chunk(points.iloc[lo:hi], map_options(cfg, snakemake.params.solver),
                  allow_tensile=snakemake.params.allow_tensile)
write_table(table, snakemake.output[0])
log.info("map points %d-%d: %s", lo, hi, table["run_status"].value_counts().to_dict())
