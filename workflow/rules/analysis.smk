ANALYSIS_CODE = code_hash(PACKAGE / "analysis", PACKAGE / "model.py", PACKAGE / "rigid.py")


rule cases_table:
    input:
        expand("results/dynamics/{case}/parameters.json", case=CASES),
    output:
        "results/tables/cases.csv",
    log:
        "logs/analysis/cases_table.log",
    script:
        "../scripts/cases_table.py"


rule analysis_case:
    input:
        trajectory="results/dynamics/{case}/trajectory.parquet",
        result="results/dynamics/{case}/result.json",
    output:
        measures="results/dynamics/{case}/measures.json",
        rigid="results/dynamics/{case}/rigid.parquet",
    params:
        analysis=canonical(config["analysis"]),
        allow_tensile=config["statics"]["allow_tensile"],
        code=ANALYSIS_CODE,
    log:
        "logs/analysis/{case}.log",
    script:
        "../scripts/analysis_case.py"


rule dynamics_measures:
    input:
        expand("results/dynamics/{case}/measures.json", case=CASES),
    output:
        csv="results/tables/dynamics_measures.csv",
        parquet="results/tables/dynamics_measures.parquet",
    log:
        "logs/analysis/dynamics_measures.log",
    script:
        "../scripts/dynamics_measures.py"


rule paper_comparison:
    input:
        regime_map="results/statics/regime_map.parquet",
        example_profiles="results/statics/example_profiles.parquet",
        edge="results/tables/regime_I_edge_exponents.csv",
        measures="results/tables/dynamics_measures.parquet",
        contact_threshold="results/tables/contact_threshold.csv",
    output:
        csv=report("results/tables/paper_comparison.csv", caption="../report/paper_comparison.rst",
                   category="Comparison"),
        md="results/tables/paper_comparison.md",
    params:
        figures=canonical({k: config["figures"][k] for k in ("fig4_cases", "fig6_case")}),
        examples=config["statics"]["examples"],
        code=ANALYSIS_CODE,
    log:
        "logs/analysis/paper_comparison.log",
    script:
        "../scripts/paper_comparison.py"


rule film_study:
    input:
        measures="results/tables/dynamics_measures.parquet",
        trajectories=case_files(CASES, "trajectory.parquet"),
        events=case_files(CASES, "events.csv"),
    output:
        study=report("results/tables/film_study.csv", caption="../report/film_study.rst", category="Dynamics"),
        fits="results/tables/film_delta_fits.csv",
    params:
        cases=CASES,
        code=ANALYSIS_CODE,
    log:
        "logs/analysis/film_study.log",
    script:
        "../scripts/film_study.py"
