from _common import setup_log
from elastocap import simulate
from elastocap.dynamics import codegen
from elastocap.dynamics.options import SolverOptions
from elastocap.io import write_json, write_table

log = setup_log(snakemake)
codegen.enable(codegen.HOT)  # the residual and Newton in C: one cached library per set, shared by every job
case = snakemake.params.run["case"]
options = SolverOptions(**snakemake.params.run["solver"])
result = simulate(case["E"], case["B"], k=case["k"], contact=case["contact"], delta=case["delta"],
                  film_amplitude=case["film_amplitude"], options=options)
run = {**case, "t_end": options.t_end, "n_nodes": options.n_nodes}
write_json({"case": snakemake.wildcards.case, **run}, snakemake.output.parameters)
meta = {"case": snakemake.wildcards.case, "status": str(result.status), "message": result.message}
write_table(result.trajectory, snakemake.output.trajectory, metadata=meta)
write_table(result.profiles, snakemake.output.profiles, metadata=meta)
write_table(result.events, snakemake.output.events)
counters = {key: getattr(result, key) for key in ("n_steps", "n_rejected", "n_newton", "n_jacobians",
                                                   "n_factorisations")}
write_json({**meta, "success": bool(result.success), **result.rest.as_dict(), "run": run,
            "solver": options.as_dict(), **counters}, snakemake.output.result)
log.info("%s: %s (%s)", snakemake.wildcards.case, result.status, result.message)
