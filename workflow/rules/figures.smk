FIGURES = canonical(config["figures"])


rule figure_cases:
    input:
        "results/tables/cases.csv",
    output:
        figure_files("cases_EB"),
    params:
        figures=FIGURES,
    log:
        "logs/figures/cases_EB.log",
    script:
        "../scripts/figure_cases.py"


rule figure_fig2_regime_map:
    input:
        regime_map="results/statics/regime_map.parquet",
        equilibria="results/statics/equilibria.parquet",
    output:
        report(figure_files("fig2_regime_map"), caption="../report/fig2_regime_map.rst", category="Statics"),
    params:
        figures=FIGURES,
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
    log:
        "logs/figures/fig2_profiles.log",
    script:
        "../scripts/figure_fig2_profiles.py"
