from _common import setup_log
from elastocap.dynamics import codegen
from elastocap.dynamics.options import SolverOptions
from elastocap.io import write_table
from elastocap.studies.threshold_scaling import threshold_scaling

log = setup_log(snakemake)
codegen.enable(codegen.HOT)  # the residual and Newton in C: one cached library per set, shared by every job
cfg = snakemake.params.scaling
options = SolverOptions.from_section(snakemake.params.solver, rtol=cfg["rtol"])
if cfg["enabled"]:
    rows, _ = threshold_scaling([cfg["model"]], cfg["B"], aspect=cfg["aspect"], tanner_gamma=cfg["tanner_gamma"],
                                options=options, n_nodes=[cfg["n_nodes"]], eps_min=cfg["eps"]["min"],
                                eps_max=cfg["eps"]["max"], n_eps=cfg["eps"]["n"], E_guess=cfg["E_guess"],
                                bracket_width=cfg["bracket_width"], threshold_rel_tol=cfg["threshold_rel_tol"])
else:
    from elastocap.studies.threshold_scaling import disabled_rows

    rows = disabled_rows(cfg["model"], "dynamics.threshold_scaling.enabled is false")
write_table(rows, snakemake.output[0])
log.info("threshold scaling, model %s at %d nodes: %d rows, statuses %s", cfg["model"]["name"], cfg["n_nodes"],
         len(rows), rows["run_status"].value_counts().to_dict())
