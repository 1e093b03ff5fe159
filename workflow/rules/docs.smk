# Documentation assets: small copies of the key figures and the result tables under docs/, spliced into
# docs/results.md between its markers (workflow/scripts/splice_readme.py). Not part of `all`: `make docs` runs
# it after a full reproduction.
DOC_FIGURES = ["fig2_regime_map", "fig2_profiles", "fig3_equilibrium_time", "fig4_regimes", "fig5_collapse",
               "fig6_power_laws", "regime_map_dynamics", "dynamic_regime_map", "film_thickness", "branch_diagrams",
               "threshold_scaling"]


rule docs:
    input:
        figures=expand("results/figures/{stem}.png", stem=DOC_FIGURES),
        comparison="results/tables/paper_comparison.md",
        film="results/tables/film_study.csv",
        film_fits="results/tables/film_delta_fits.csv",
        map_summary="results/tables/dynamic_map_summary.csv",
        threshold="results/tables/contact_threshold.csv",
        measures="results/tables/dynamics_measures.csv",
        power_laws="results/tables/power_laws.csv",
        film_thickness="results/tables/film_thickness.csv",
        conventions="results/tables/fig2_conventions.csv",
    output:
        figures=expand("docs/figures/{stem}.png", stem=DOC_FIGURES),
        comparison="docs/paper_comparison.md",
        dynamics="docs/dynamics_summary.md",
        analysis="docs/analysis_summary.md",
    params:
        power_law_cases=list(dict.fromkeys(FIG4_CASES + FIG6_CASES)),
        code=script_code("docs.py"),
    log:
        "logs/docs.log",
    script:
        "../scripts/docs.py"
