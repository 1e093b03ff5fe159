ANALYSIS_CODE = code_hash(PACKAGE / "analysis", PACKAGE / "model.py", PACKAGE / "rigid.py", PACKAGE / "paper.py",
                          PACKAGE / "statics", PACKAGE / "dynamics")


rule cases_table:
    input:
        expand("results/dynamics/{case}/parameters.json", case=CASES),
    output:
        "results/tables/cases.csv",
    log:
        "logs/analysis/cases_table.log",
    script:
        "../scripts/cases_table.py"


rule dynamics_measures:
    input:
        trajectories=case_files(CASES, "trajectory.parquet"),
        results=case_files(CASES, "result.json"),
        events=case_files(CASES, "events.csv"),
    output:
        measures=case_files(CASES, "measures.json"),
        rigid=case_files(CASES, "rigid.parquet"),
        csv="results/tables/dynamics_measures.csv",
        parquet="results/tables/dynamics_measures.parquet",
    params:
        cases=CASES,
        analysis=canonical(config["analysis"]),
        allow_tensile=config["statics"]["allow_tensile"],
        code=ANALYSIS_CODE,
    log:
        "logs/analysis/dynamics_measures.log",
    script:
        "../scripts/dynamics_measures.py"


rule analysis_tables:
    input:
        trajectories=case_files(CASES, "trajectory.parquet"),
        results=case_files(CASES, "result.json"),
    output:
        power_laws=report("results/tables/power_laws.csv", caption="../report/power_laws.rst", category="Analysis"),
        t_prime="results/tables/t_prime.csv",
        t_prime_fits="results/tables/t_prime_fits.csv",
        collapse="results/tables/early_collapse.csv",
        alpha_curve="results/tables/alpha_curve.csv",
    params:
        cases=CASES,
        analysis=canonical(config["analysis"]),
        default_delta=config["dynamics"]["solver"]["delta"],
        code=ANALYSIS_CODE,
    log:
        "logs/analysis/analysis_tables.log",
    script:
        "../scripts/analysis_tables.py"


rule film_thickness:
    input:
        "results/tables/film_study.csv",
    output:
        report("results/tables/film_thickness.csv", caption="../report/film_thickness.rst", category="Analysis"),
    params:
        target=paper.T_STAR_VISCOELASTIC,
        h0=config["figures"]["family_h0"],
        code=ANALYSIS_CODE,
    log:
        "logs/analysis/film_thickness.log",
    script:
        "../scripts/film_thickness.py"


rule paper_comparison:
    input:
        regime_map="results/statics/regime_map.parquet",
        example_profiles="results/statics/example_profiles.parquet",
        edge="results/tables/regime_I_edge.csv",
        edge_exponents="results/tables/regime_I_edge_exponents.csv",
        measures="results/tables/dynamics_measures.parquet",
        contact_threshold="results/tables/contact_threshold.csv",
        conventions="results/tables/fig2_conventions.csv",
        power_laws="results/tables/power_laws.csv",
        t_prime_fits="results/tables/t_prime_fits.csv",
        film_thickness="results/tables/film_thickness.csv",
    output:
        csv=report("results/tables/paper_comparison.csv", caption="../report/paper_comparison.rst",
                   category="Comparison"),
        md="results/tables/paper_comparison.md",
    params:
        figures=canonical({k: config["figures"][k] for k in ("fig4_cases", "fig6_case", "fig6_touching_case")}),
        default_delta=config["dynamics"]["solver"]["delta"],
        t_prime_departure=config["analysis"]["t_prime_departure"],
        examples=config["statics"]["examples"],
        early_window=config["analysis"]["fits"].get("early"),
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
