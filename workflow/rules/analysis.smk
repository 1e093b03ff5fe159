rule cases_table:
    input:
        expand("results/dynamics/{case}/parameters.json", case=CASES),
    output:
        "results/tables/cases.csv",
    log:
        "logs/analysis/cases_table.log",
    script:
        "../scripts/cases_table.py"
