from _common import setup_log
from elastocap.dynamics import codegen
from elastocap.io import write_table
from elastocap.studies.options import ThresholdScalingOptions
from elastocap.studies.threshold_scaling import threshold_scaling

log = setup_log(snakemake)
codegen.enable(codegen.HOT)  # the residual and Newton in C: one cached library per set, shared by every job
job = dict(snakemake.params.scaling)  # the section with one model at one resolution (workflow/rules/dynamics.smk)
model, n_nodes = job.pop("model"), job.pop("n_nodes")
scaling = ThresholdScalingOptions.from_section({**job, "models": [model], "n_nodes": [n_nodes]})
(model,), (n_nodes,) = scaling.models, scaling.n_nodes
if scaling.enabled:
    rows, _ = threshold_scaling(scaling, scaling.solver_options(snakemake.params.solver))
else:
    from elastocap.studies.threshold_scaling import disabled_rows

    rows = disabled_rows(model, "dynamics.threshold_scaling.enabled is false")
write_table(rows, snakemake.output[0])
log.info("threshold scaling, model %s at %d nodes: %d rows, statuses %s", model.name, n_nodes, len(rows),
         rows["run_status"].value_counts().to_dict())
