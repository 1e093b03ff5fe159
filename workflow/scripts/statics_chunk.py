from _common import setup_log
from elastocap.grids import chunk_bounds
from elastocap.io import read_table, write_table
from elastocap.statics.grid import solve_points

log = setup_log(snakemake)
grid = read_table(snakemake.input[0])
lo, hi = chunk_bounds(len(grid), snakemake.params.chunks, int(snakemake.wildcards.get("chunk", 0)))
part = grid.iloc[lo:hi]
solver = snakemake.params.solver
colloc = dict(solver["collocation"], threads=snakemake.threads)
equilibria, regime_map = solve_points(part["point"].to_numpy(), part["E"].to_numpy(), part["B"].to_numpy(),
                                      allow_tensile=solver["allow_tensile"], collocation_options=colloc,
                                      agreement=solver["agreement"])
write_table(equilibria, snakemake.output.equilibria, metadata={"solver": solver})
write_table(regime_map, snakemake.output.regime_map, metadata={"solver": solver})
log.info("points %d-%d: %d branches, %d unverified", lo, hi, len(equilibria),
         int((equilibria["status"] != "ok").sum()))
