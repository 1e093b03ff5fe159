from _common import setup_log
from elastocap.dynamics import codegen
from elastocap.grids import chunk_bounds
from elastocap.io import write_table
from elastocap.studies.robustness import RobustnessOptions, run_chunk, sweep_points

log = setup_log(snakemake)
options = RobustnessOptions.from_section(snakemake.params.robustness)
points = sweep_points(options)
codegen.enable(codegen.HOT)
lo, hi = chunk_bounds(len(points), options.chunks, int(snakemake.wildcards.chunk))
table = run_chunk(points.iloc[lo:hi], options)
write_table(table, snakemake.output[0])
log.info("robustness points %d-%d: %s", lo, hi, table["status"].value_counts().to_dict())
