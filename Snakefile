# elastocap: the single entry point. `snakemake -j2` runs the full reproduction on config/config.yaml;
# `--configfile FILE` replaces that default (config/smoke.yaml is the CI smoke run).
import sys

from snakemake.utils import min_version, validate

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


rule all:
    input:
        all_outputs(),
    default_target: True
