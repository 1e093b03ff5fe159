# elastocap: the single entry point. `snakemake -j2` runs the full reproduction on config/config.yaml;
# `--configfile FILE` replaces that default (config/smoke.yaml is the CI smoke run).
import os
import sys

from snakemake.utils import min_version, validate

# One BLAS thread per job: the jobs are the parallelism (-j), and the solvers' small systems gain nothing from
# threads (docs/decisions/measured-choices.md).
for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")

from elastocap.config import check_config, load_schema

min_version("9.0")

if not workflow.overwrite_configfiles:

    configfile: "config/config.yaml"


SCHEMA = "workflow/schemas/config.schema.yaml"
_problems = check_config(config, load_schema(workflow.source_path(SCHEMA)))
if _problems:
    print("elastocap: invalid configuration:\n  " + "\n  ".join(_problems), file=sys.stderr)
    sys.exit(1)
validate(config, SCHEMA)


include: "workflow/rules/common.smk"
include: "workflow/rules/statics.smk"
include: "workflow/rules/dynamics.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/docs.smk"
include: "workflow/rules/robustness.smk"


# Cheap bookkeeping, tables and figures run on the submit host under a cluster executor.
localrules:
    all,
    docs,
    statics_grid,
    statics_merge,
    cases_table,
    film_study,
    film_thickness,
    paper_comparison,
    figure_cases,
    figure_fig2_regime_map,
    figure_fig2_profiles,
    figure_fig2_regime_map_other_convention,
    figure_fig3,
    figure_fig4,
    figure_fig5,
    figure_fig6,
    figure_regime_map_dynamics,
    figure_dynamic_regime_map,
    figure_film_thickness,
    dynamics_map_merge,
    dynamics_threshold_scaling,
    figure_threshold_scaling,
    figure_branch_diagrams,
    dynamics_boundaries_merge,
    robustness_merge,
    figure_robustness,


rule all:
    input:
        all_outputs(),
    default_target: True
