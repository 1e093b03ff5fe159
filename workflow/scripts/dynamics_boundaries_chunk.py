from _common import setup_log
from elastocap.dynamics import codegen
from elastocap.grids import chunk_bounds
from elastocap.io import read_table, write_table
from elastocap.studies.boundaries import boundary_rows, trace_rows
from elastocap.studies.options import MapOptions

log = setup_log(snakemake)
options = MapOptions.from_section({**snakemake.params.map, "boundaries": snakemake.params.boundaries})
rows = boundary_rows(options)
codegen.enable(codegen.for_runs(len(options.grid.points()[0])))  # the map's set: compiled by the map jobs
lo, hi = chunk_bounds(len(rows), options.boundaries.chunks, int(snakemake.wildcards.chunk))
crossings, runs = trace_rows(rows[lo:hi], options, options.solver_options(snakemake.params.solver),
                             read_table(snakemake.input.map), allow_tensile=snakemake.params.allow_tensile)
write_table(crossings, snakemake.output.crossings)
write_table(runs, snakemake.output.runs)
log.info("B rows %d-%d: %d crossings, %d runs, %.1f s CPU", lo, hi, len(crossings), len(runs),
         runs["cpu_s"].sum())
