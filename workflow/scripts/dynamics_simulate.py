from _common import setup_log
from elastocap.dynamics.simulate import simulate
from elastocap.io import write_json, write_table

log = setup_log(snakemake)
run, solver = snakemake.params.run, snakemake.params.solver
result = simulate(run["E"], run["B"], k=run["k"], contact=run["contact"], delta=run["delta"],
                  film_amplitude=run["film_amplitude"], t_end=run["t_end"], n_nodes=run["n_nodes"],
                  rtol=solver["rtol"], zm0=solver["zm0"], steady_tol=solver["steady_tol"],
                  max_steps=solver["max_steps"])
meta = {"case": snakemake.wildcards.case, "status": result.status, "message": result.message}
write_table(result.trajectory, snakemake.output.trajectory, metadata=meta)
write_table(result.profiles, snakemake.output.profiles, metadata=meta)
write_table(result.events, snakemake.output.events)
write_json({**meta, "success": bool(result.success), "run": run}, snakemake.output.result)
log.info("%s: %s (%s)", snakemake.wildcards.case, result.status, result.message)
