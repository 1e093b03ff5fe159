# Shared helpers: output lists and the config subsections that each rule receives as params, so that
# Snakemake's params rerun trigger sees exactly what a rule depends on.
from elastocap.config import canonical, code_hash, resolve_case

CASES = sorted(config["dynamics"]["cases"])
FORMATS = config["figures"]["formats"]


def case_run(wildcards):
    return canonical(resolve_case(config["dynamics"]["cases"][wildcards.case], config["dynamics"]["solver"]))


def figure_files(stem):
    return expand("results/figures/{stem}.{ext}", stem=stem, ext=FORMATS)


def all_outputs():
    outputs = ["results/statics/grid.parquet", "results/tables/cases.csv"]
    outputs += expand("results/dynamics/{case}/parameters.json", case=CASES)
    outputs += figure_files("cases_EB")
    return outputs
