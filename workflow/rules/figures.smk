rule figure_cases:
    input:
        "results/tables/cases.csv",
    output:
        figure_files("cases_EB"),
    params:
        figures=canonical(config["figures"]),
    log:
        "logs/figures/cases_EB.log",
    script:
        "../scripts/figure_cases.py"
