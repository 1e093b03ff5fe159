from _common import setup_log
from elastocap.dynamics import codegen
from elastocap.grids import chunk_bounds
from elastocap.io import write_table
from elastocap.studies.dynamic_map import map_points, run_chunk
from elastocap.studies.options import MapOptions

log = setup_log(snakemake)
options = MapOptions.from_section(snakemake.params.map)
points = map_points(options)
codegen.enable(codegen.for_runs(len(points)))  # every chunk shares the cached compile
lo, hi = chunk_bounds(len(points), options.chunks, int(snakemake.wildcards.chunk))
table = run_chunk(points.iloc[lo:hi], options.solver_options(snakemake.params.solver),
                  allow_tensile=snakemake.params.allow_tensile)
write_table(table, snakemake.output[0])
log.info("map points %d-%d: %s", lo, hi, table["run_status"].value_counts().to_dict())
