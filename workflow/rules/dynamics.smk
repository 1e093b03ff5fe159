DYNAMICS_CODE = code_hash(PACKAGE / "dynamics", PACKAGE / "model.py", PACKAGE / "rigid.py")


rule case_parameters:
    output:
        "results/dynamics/{case}/parameters.json",
    params:
        run=case_run,
    log:
        "logs/dynamics/{case}/parameters.log",
    script:
        "../scripts/case_parameters.py"


rule dynamics_simulate:
    input:
        "results/dynamics/{case}/parameters.json",
    output:
        trajectory="results/dynamics/{case}/trajectory.parquet",
        profiles="results/dynamics/{case}/profiles.parquet",
        events="results/dynamics/{case}/events.csv",
        result="results/dynamics/{case}/result.json",
    params:
        run=case_run,
        solver=canonical(config["dynamics"]["solver"]),
        code=DYNAMICS_CODE,
    log:
        "logs/dynamics/{case}/simulate.log",
    script:
        "../scripts/dynamics_simulate.py"


rule dynamics_contact_threshold:
    output:
        summary=report("results/tables/contact_threshold.csv", caption="../report/contact_threshold.rst",
                       category="Dynamics"),
        runs="results/tables/contact_threshold_runs.csv",
    params:
        threshold=canonical(config["dynamics"]["contact_threshold"]),
        rtol=config["dynamics"]["solver"]["rtol"],
        code=DYNAMICS_CODE,
    log:
        "logs/dynamics/contact_threshold.log",
    script:
        "../scripts/dynamics_contact_threshold.py"
