from _common import setup_log
from elastocap.grids import chunk_bounds
from elastocap.io import read_table, write_table
from elastocap.studies.boundaries import boundary_rows, trace_rows
from elastocap.studies.dynamic_map import map_options

log = setup_log(snakemake)
cfg, bounds = snakemake.params.map, snakemake.params.boundaries
rows = boundary_rows({**cfg, "boundaries": bounds})
lo, hi = chunk_bounds(len(rows), bounds["chunks"], int(snakemake.wildcards.chunk))
crossings, runs = trace_rows(rows[lo:hi], cfg, map_options(cfg, snakemake.params.solver),
                             read_table(snakemake.input.map), allow_tensile=snakemake.params.allow_tensile,
                             rel_tol=bounds["rel_tol"])
write_table(crossings, snakemake.output.crossings)
write_table(runs, snakemake.output.runs)
log.info("B rows %d-%d: %d crossings, %d runs, %.1f s CPU", lo, hi, len(crossings), len(runs),
         runs["cpu_s"].sum())
