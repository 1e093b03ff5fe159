# The robustness sweep (studies/robustness.py): Sobol points over the documented input space, each run at the
# default numerics and its end state checked against the statics; `snakemake robustness` runs it.
ROBUSTNESS_CHUNKS = range(config["robustness"]["chunks"])


rule robustness:
    input:
        "results/tables/robustness.csv",
        "results/tables/robustness_summary.csv",
        figure_files("robustness"),


rule robustness_chunk:
    output:
        "results/robustness/chunk_{chunk}.parquet",
    params:
        robustness=canonical(config["robustness"]),
        code=script_code("robustness_chunk.py"),
    log:
        "logs/robustness/chunk_{chunk}.log",
    script:
        "../scripts/robustness_chunk.py"


rule robustness_merge:
    input:
        expand("results/robustness/chunk_{chunk}.parquet", chunk=ROBUSTNESS_CHUNKS),
    output:
        table="results/tables/robustness.csv",
        summary=report("results/tables/robustness_summary.csv", caption="../report/robustness.rst",
                       category="Robustness"),
    params:
        robustness=canonical(config["robustness"]),
        code=script_code("robustness_merge.py"),
    log:
        "logs/robustness/merge.log",
    script:
        "../scripts/robustness_merge.py"


rule figure_robustness:
    input:
        "results/tables/robustness.csv",
    output:
        figure_files("robustness"),
    params:
        figures=FIGURES,
        code=script_code("figure_robustness.py"),
    log:
        "logs/figures/robustness.log",
    script:
        "../scripts/figure_robustness.py"
