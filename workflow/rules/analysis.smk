from elastocap.analysis.collapse import at_density, oil_groups
from elastocap.analysis.tanner_sensitivity import case_tanner_gamma, with_tanner_gamma

TANNER = config["dynamics"]["tanner_sensitivity"]
THRESHOLD = config["dynamics"]["contact_threshold"]
COLLAPSE = config["dynamics"]["viscosity_collapse"]
STUDY_CASES = [c for c in TANNER["cases"] if c in CASES and case_tanner_gamma(config["dynamics"]["cases"][c]) is not None]


def gamma_label(gamma):
    return f"{float(gamma):g}"


def tanner_run_files(name):
    """(case, Gamma) -> the run's file: the case's own run at its own Gamma, a study run at any other."""
    files = {}
    for case in (STUDY_CASES if TANNER["enabled"] else []):
        own = case_tanner_gamma(config["dynamics"]["cases"][case])
        for gamma in sorted({float(g) for g in TANNER["gammas"]} | {own}):
            files[(case, gamma)] = (f"results/dynamics/{case}/{name}" if float(gamma) == own else
                                           f"results/studies/tanner_gamma/{case}/gamma_{gamma_label(gamma)}/{name}")
    return files


def tanner_check_files(name):
    """(case, Gamma) -> the run's file at the check resolution (dynamics.tanner_sensitivity.check)."""
    if not (TANNER["enabled"] and TANNER["check"]):
        return {}
    return {key: f"results/studies/tanner_gamma_check/{key[0]}/gamma_{gamma_label(key[1])}/{name}"
            for key in tanner_run_files(name)}


TANNER_THRESHOLD_B = 2.0
"""The contact threshold's row compared across Gamma: the row nearest B = 2, the paper's Fig. 4(b) and 6 row
(dynamics.contact_threshold.extra_B has it by default)."""


def tanner_threshold_files():
    """Gamma -> the contact-threshold summary at that Gamma (the default one at its own Gamma)."""
    if not (TANNER["enabled"] and TANNER["threshold"] and THRESHOLD["enabled"]):
        return {}
    return {float(g): ("results/tables/contact_threshold.csv" if float(g) == float(THRESHOLD["tanner_gamma"])
                       else f"results/studies/tanner_gamma/contact_threshold_gamma_{gamma_label(g)}.csv")
            for g in sorted({float(g) for g in TANNER["gammas"]} | {float(THRESHOLD["tanner_gamma"])})}


OIL_GROUPS = oil_groups(config["dynamics"]["cases"]) if COLLAPSE["enabled"] else {}
COMMON_B_CASES = sorted(c for names in OIL_GROUPS.values() for c in names
                        if config["dynamics"]["cases"][c]["dimensional"]["fluid"] != COLLAPSE["reference_fluid"])


rule tanner_simulate:
    output:
        parameters="results/studies/tanner_gamma/{case}/gamma_{gamma}/parameters.json",
        trajectory="results/studies/tanner_gamma/{case}/gamma_{gamma}/trajectory.parquet",
        profiles="results/studies/tanner_gamma/{case}/gamma_{gamma}/profiles.parquet",
        events="results/studies/tanner_gamma/{case}/gamma_{gamma}/events.csv",
        result="results/studies/tanner_gamma/{case}/gamma_{gamma}/result.json",
    wildcard_constraints:
        case="[^/]+",
        gamma="[0-9.e+]+",
    params:
        run=lambda wc: run_params(with_tanner_gamma(config["dynamics"]["cases"][wc.case], float(wc.gamma)),
                                  config["dynamics"]["solver"]),
        code=script_code("dynamics_simulate.py"),
    log:
        "logs/studies/tanner_gamma/{case}/gamma_{gamma}.log",
    benchmark:
        "logs/benchmarks/tanner_simulate/{case}_gamma_{gamma}.tsv"
    script:
        "../scripts/dynamics_simulate.py"


rule tanner_simulate_check:
    output:
        parameters="results/studies/tanner_gamma_check/{case}/gamma_{gamma}/parameters.json",
        trajectory="results/studies/tanner_gamma_check/{case}/gamma_{gamma}/trajectory.parquet",
        profiles="results/studies/tanner_gamma_check/{case}/gamma_{gamma}/profiles.parquet",
        events="results/studies/tanner_gamma_check/{case}/gamma_{gamma}/events.csv",
        result="results/studies/tanner_gamma_check/{case}/gamma_{gamma}/result.json",
    wildcard_constraints:
        case="[^/]+",
        gamma="[0-9.e+]+",
    params:
        run=lambda wc: run_params({**with_tanner_gamma(config["dynamics"]["cases"][wc.case], float(wc.gamma)),
                                   "n_nodes": TANNER["check"]["n_nodes"]},
                                  {**config["dynamics"]["solver"], "rtol": TANNER["check"]["rtol"]}),
        code=script_code("dynamics_simulate.py"),
    log:
        "logs/studies/tanner_gamma_check/{case}/gamma_{gamma}.log",
    benchmark:
        "logs/benchmarks/tanner_simulate_check/{case}_gamma_{gamma}.tsv"
    script:
        "../scripts/dynamics_simulate.py"


rule tanner_contact_threshold:
    output:
        summary="results/studies/tanner_gamma/contact_threshold_gamma_{gamma}.csv",
        runs="results/studies/tanner_gamma/contact_threshold_gamma_{gamma}_runs.csv",
    wildcard_constraints:
        gamma="[0-9.e+]+",
    params:
        threshold=lambda wc: canonical({**THRESHOLD, "tanner_gamma": float(wc.gamma),
                                        "check": {**THRESHOLD["check"], "B": []}}),
        rows=[TANNER_THRESHOLD_B],
        solver=canonical(config["dynamics"]["solver"]),
        code=script_code("dynamics_contact_threshold.py"),
    log:
        "logs/studies/tanner_gamma/contact_threshold_gamma_{gamma}.log",
    benchmark:
        "logs/benchmarks/tanner_contact_threshold/gamma_{gamma}.tsv"
    script:
        "../scripts/dynamics_contact_threshold.py"


rule tanner_sensitivity:
    input:
        trajectories=list(tanner_run_files("trajectory.parquet").values()),
        results=list(tanner_run_files("result.json").values()),
        events=list(tanner_run_files("events.csv").values()),
        check_trajectories=list(tanner_check_files("trajectory.parquet").values()),
        check_results=list(tanner_check_files("result.json").values()),
        check_events=list(tanner_check_files("events.csv").values()),
        thresholds=list(tanner_threshold_files().values()),
        measures="results/tables/dynamics_measures.parquet",
    output:
        report("results/tables/tanner_sensitivity.csv", caption="../report/tanner_sensitivity.rst", category="Analysis"),
    params:
        runs=[list(key) for key in tanner_run_files("trajectory.parquet")],
        own_gamma={c: case_tanner_gamma(config["dynamics"]["cases"][c]) for c in STUDY_CASES},
        missing=[c for c in TANNER["cases"] if c not in STUDY_CASES] if TANNER["enabled"] else [],
        threshold_gammas=list(tanner_threshold_files()),
        threshold_reference=float(THRESHOLD["tanner_gamma"]),
        threshold_B=TANNER_THRESHOLD_B,
        analysis=canonical(config["analysis"]),
        allow_tensile=config["statics"]["allow_tensile"],
        code=script_code("tanner_sensitivity.py"),
    log:
        "logs/analysis/tanner_sensitivity.log",
    benchmark:
        "logs/benchmarks/tanner_sensitivity.tsv"
    script:
        "../scripts/tanner_sensitivity.py"


rule common_B_simulate:
    output:
        parameters="results/studies/common_B/{case}/parameters.json",
        trajectory="results/studies/common_B/{case}/trajectory.parquet",
        profiles="results/studies/common_B/{case}/profiles.parquet",
        events="results/studies/common_B/{case}/events.csv",
        result="results/studies/common_B/{case}/result.json",
    wildcard_constraints:
        case="[^/]+",
    params:
        run=lambda wc: run_params(at_density(config["dynamics"]["cases"][wc.case], COLLAPSE["reference_fluid"]),
                                  config["dynamics"]["solver"]),
        code=script_code("dynamics_simulate.py"),
    log:
        "logs/studies/common_B/{case}.log",
    benchmark:
        "logs/benchmarks/common_B_simulate/{case}.tsv"
    script:
        "../scripts/dynamics_simulate.py"


rule viscosity_collapse:
    input:
        own=expand("results/dynamics/{case}/result.json", case=[c for n in OIL_GROUPS.values() for c in n]),
        own_trajectories=case_files([c for n in OIL_GROUPS.values() for c in n], "trajectory.parquet"),
        common=expand("results/studies/common_B/{case}/result.json", case=COMMON_B_CASES),
        common_trajectories=expand("results/studies/common_B/{case}/trajectory.parquet", case=COMMON_B_CASES),
    output:
        report("results/tables/viscosity_collapse.csv", caption="../report/viscosity_collapse.rst", category="Analysis"),
    params:
        groups=OIL_GROUPS,
        common=COMMON_B_CASES,
        reference_fluid=COLLAPSE["reference_fluid"],
        code=script_code("viscosity_collapse.py"),
    log:
        "logs/analysis/viscosity_collapse.log",
    benchmark:
        "logs/benchmarks/viscosity_collapse.tsv"
    script:
        "../scripts/viscosity_collapse.py"



rule cases_table:
    input:
        expand("results/dynamics/{case}/parameters.json", case=CASES),
    output:
        "results/tables/cases.csv",
    params:
        code=script_code("cases_table.py"),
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
        code=script_code("dynamics_measures.py"),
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
        t_prime_exponent="results/tables/t_prime_exponent.csv",
        collapse="results/tables/early_collapse.csv",
        alpha_curve="results/tables/alpha_curve.csv",
    params:
        cases=CASES,
        analysis=canonical(config["analysis"]),
        default_delta=config["dynamics"]["solver"]["delta"],
        code=script_code("analysis_tables.py"),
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
        code=script_code("film_thickness.py"),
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
        t_prime_exponent="results/tables/t_prime_exponent.csv",
        tanner_sensitivity="results/tables/tanner_sensitivity.csv",
        viscosity_collapse="results/tables/viscosity_collapse.csv",
        fold_points="results/tables/fold_points.csv",
    output:
        csv=report("results/tables/paper_comparison.csv", caption="../report/paper_comparison.rst",
                   category="Comparison"),
        md="results/tables/paper_comparison.md",
    params:
        figures=canonical({k: config["figures"][k] for k in ("fig4_cases", "fig6_case", "fig6_touching_case")}),
        default_delta=config["dynamics"]["solver"]["delta"],
        examples=config["statics"]["examples"],
        analysis=canonical(config["analysis"]),
        code=script_code("paper_comparison.py"),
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
        code=script_code("film_study.py"),
    log:
        "logs/analysis/film_study.log",
    script:
        "../scripts/film_study.py"
