FIGURES = canonical(config["figures"])


rule figure_cases:
    input:
        "results/tables/cases.csv",
    output:
        figure_files("cases_EB"),
    params:
        figures=FIGURES,
        code=script_code("figure_cases.py"),
    log:
        "logs/figures/cases_EB.log",
    script:
        "../scripts/figure_cases.py"


rule figure_fig2_regime_map:
    input:
        regime_map="results/statics/regime_map.parquet",
        equilibria="results/statics/equilibria.parquet",
        fold_curves="results/tables/fold_curves.csv",
        fold_points="results/tables/fold_points.csv",
    output:
        report(figure_files("fig2_regime_map"), caption="../report/fig2_regime_map.rst", category="Statics"),
    params:
        figures=FIGURES,
        examples=config["statics"]["examples"],
        code=script_code("figure_fig2_regime_map.py"),
    log:
        "logs/figures/fig2_regime_map.log",
    script:
        "../scripts/figure_fig2_regime_map.py"


rule figure_fig2_profiles:
    input:
        "results/statics/example_profiles.parquet",
    output:
        report(figure_files("fig2_profiles"), caption="../report/fig2_profiles.rst", category="Statics"),
    params:
        figures=FIGURES,
        code=script_code("figure_fig2_profiles.py"),
    log:
        "logs/figures/fig2_profiles.log",
    script:
        "../scripts/figure_fig2_profiles.py"


rule figure_fig2_regime_map_other_convention:
    input:
        regime_map="results/statics/other_convention/regime_map.parquet",
        equilibria="results/statics/other_convention/equilibria.parquet",
        fold_curves="results/tables/fold_curves.csv",
        fold_points="results/tables/fold_points.csv",
    output:
        report(figure_files("fig2_regime_map_other_convention"), caption="../report/fig2_regime_map_other_convention.rst",
               category="Statics"),
    params:
        figures=FIGURES,
        examples=config["statics"]["examples"],
        code=script_code("figure_fig2_regime_map.py"),
    log:
        "logs/figures/fig2_regime_map_other_convention.log",
    script:
        "../scripts/figure_fig2_regime_map.py"


FIG4_CASES = config["figures"]["fig4_cases"]
FIG6_CASE = config["figures"]["fig6_case"]


rule figure_fig3:
    input:
        "results/tables/dynamics_measures.parquet",
    output:
        report(figure_files("fig3_equilibrium_time"), caption="../report/fig3.rst", category="Dynamics"),
    params:
        figures=FIGURES,
        solver=canonical({k: config["dynamics"]["solver"][k] for k in ("contact", "delta")}),
        code=script_code("figure_fig3.py"),
    log:
        "logs/figures/fig3.log",
    script:
        "../scripts/figure_fig3.py"


rule figure_fig4:
    input:
        trajectories=case_files(FIG4_CASES, "trajectory.parquet"),
        results=case_files(FIG4_CASES, "result.json"),
        rigid=case_files(FIG4_CASES, "rigid.parquet"),
        profiles=case_files(FIG4_CASES, "profiles.parquet"),
    output:
        report(figure_files("fig4_regimes"), caption="../report/fig4.rst", category="Dynamics"),
    params:
        figures=FIGURES,
        cases=FIG4_CASES,
        code=script_code("figure_fig4.py"),
    log:
        "logs/figures/fig4.log",
    script:
        "../scripts/figure_fig4.py"


rule figure_fig5:
    input:
        trajectories=case_files(CASES, "trajectory.parquet"),
        results=case_files(CASES, "result.json"),
        alpha_curve="results/tables/alpha_curve.csv",
        collapse="results/tables/early_collapse.csv",
        t_prime="results/tables/t_prime.csv",
        t_prime_fits="results/tables/t_prime_fits.csv",
    output:
        report(figure_files("fig5_collapse"), caption="../report/fig5.rst", category="Dynamics"),
    params:
        figures=FIGURES,
        cases=CASES,
        code=script_code("figure_fig5.py"),
    log:
        "logs/figures/fig5.log",
    script:
        "../scripts/figure_fig5.py"


FIG6_CASES = [FIG6_CASE] + ([config["figures"]["fig6_touching_case"]]
                            if config["figures"].get("fig6_touching_case") else [])


rule figure_fig6:
    input:
        trajectories=case_files(FIG6_CASES, "trajectory.parquet"),
        results=case_files(FIG6_CASES, "result.json"),
        measures=case_files(FIG6_CASES, "measures.json"),
        power_laws="results/tables/power_laws.csv",
    output:
        report(figure_files("fig6_power_laws"), caption="../report/fig6.rst", category="Dynamics"),
    params:
        figures=FIGURES,
        cases=FIG6_CASES,
        code=script_code("figure_fig6.py"),
    log:
        "logs/figures/fig6.log",
    script:
        "../scripts/figure_fig6.py"


rule figure_regime_map_dynamics:
    input:
        regime_map="results/statics/regime_map.parquet",
        equilibria="results/statics/equilibria.parquet",
        measures="results/tables/dynamics_measures.parquet",
    output:
        report(figure_files("regime_map_dynamics"), caption="../report/regime_map_dynamics.rst",
               category="Dynamics"),
    params:
        figures=FIGURES,
        examples=config["statics"]["examples"],
        code=script_code("figure_regime_map_dynamics.py"),
    log:
        "logs/figures/regime_map_dynamics.log",
    script:
        "../scripts/figure_regime_map_dynamics.py"


def dynamic_boundary_inputs(wildcards):
    if not config["dynamics"]["map"]["boundaries"]["enabled"]:
        return {}
    return {"boundaries": "results/dynamics/boundaries.csv", "edges": "results/tables/dynamic_boundaries.csv"}


rule figure_dynamic_regime_map:
    input:
        unpack(dynamic_boundary_inputs),
        map="results/dynamics/map.parquet",
        regime_map="results/statics/regime_map.parquet",
        equilibria="results/statics/equilibria.parquet",
    output:
        report(figure_files("dynamic_regime_map"), caption="../report/dynamic_regime_map.rst", category="Dynamics"),
    params:
        figures=FIGURES,
        code=script_code("figure_dynamic_regime_map.py"),
    log:
        "logs/figures/dynamic_regime_map.log",
    script:
        "../scripts/figure_dynamic_regime_map.py"


rule figure_film_thickness:
    input:
        study="results/tables/film_study.csv",
        thickness="results/tables/film_thickness.csv",
    output:
        report(figure_files("film_thickness"), caption="../report/figure_film_thickness.rst", category="Analysis"),
    params:
        figures=FIGURES,
        code=script_code("figure_film_thickness.py"),
    log:
        "logs/figures/film_thickness.log",
    script:
        "../scripts/figure_film_thickness.py"


def branch_diagram_inputs(wildcards):
    inputs = {"diagrams": "results/statics/branch_diagrams.parquet", "folds": "results/tables/folds.csv"}
    if config["dynamics"]["map"]["enabled"]:
        inputs["map"] = "results/dynamics/map.parquet"
    return inputs


rule figure_branch_diagrams:
    input:
        unpack(branch_diagram_inputs),
    output:
        report(figure_files("branch_diagrams"), caption="../report/branch_diagrams.rst", category="Statics"),
    params:
        figures=FIGURES,
        code=script_code("figure_branch_diagrams.py"),
    log:
        "logs/figures/branch_diagrams.log",
    script:
        "../scripts/figure_branch_diagrams.py"


rule figure_threshold_scaling:
    input:
        table="results/tables/threshold_scaling.csv",
        laws="results/tables/threshold_scaling_laws.csv",
    output:
        report(figure_files("threshold_scaling"), caption="../report/threshold_scaling.rst", category="Dynamics"),
    params:
        figures=FIGURES,
        code=script_code("figure_threshold_scaling.py"),
    log:
        "logs/figures/threshold_scaling.log",
    script:
        "../scripts/figure_threshold_scaling.py"
