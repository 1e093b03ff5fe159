rule case_parameters:
    output:
        "results/dynamics/{case}/parameters.json",
    params:
        run=case_run,
    log:
        "logs/dynamics/{case}/parameters.log",
    script:
        "../scripts/case_parameters.py"
