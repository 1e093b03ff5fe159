# Shared helpers: output lists and the config subsections that each rule receives as params, so that
# Snakemake's params rerun trigger sees exactly what a rule depends on.
import os
import sys
from pathlib import Path

import elastocap
from elastocap.config import resolve_case
from elastocap import paper

WORKFLOW_LIB = os.path.join(os.path.abspath(workflow.basedir), "workflow", "lib")
if WORKFLOW_LIB not in sys.path:
    sys.path.insert(0, WORKFLOW_LIB)
from code_closure import script_closure
from rerun_params import canonical

PACKAGE = Path(elastocap.__file__).parent
SCRIPTS = Path(workflow.basedir) / "workflow" / "scripts"


def script_code(script):
    """The `code` param of a rule that runs workflow/scripts/`script`: the hash of every file the script can run or
    read (itself, the modules it imports from this directory and from the package, transitively, and the data files
    they declare; workflow/lib/code_closure.py), so that a change of any of them reruns the rule."""
    return script_closure(SCRIPTS / script, PACKAGE).digest


CASES = sorted(config["dynamics"]["cases"])
FORMATS = config["figures"]["formats"]


def run_params(case, solver):
    """A dynamic run's one params entry: its physical case and its complete solver options (``resolve_case``)."""
    physical, options = resolve_case(case, solver)
    return canonical({"case": physical, "solver": options.as_dict()})


def case_run(wildcards):
    return run_params(config["dynamics"]["cases"][wildcards.case], config["dynamics"]["solver"])


def statics_solver():
    keys = ("allow_tensile", "collocation", "agreement")
    return canonical({k: config["statics"][k] for k in keys})


def case_files(cases, name):
    return [f"results/dynamics/{case}/{name}" for case in cases]


def figure_files(stem):
    return expand("results/figures/{stem}.{ext}", stem=stem, ext=FORMATS)


def all_outputs():
    outputs = ["results/statics/equilibria.parquet", "results/statics/regime_map.parquet",
               "results/tables/statics_summary.csv", "results/statics/example_profiles.parquet",
               "results/tables/regime_I_edge_exponents.csv", "results/tables/fig2_conventions.csv",
               "results/tables/cases.csv"]
    outputs += expand("results/dynamics/{case}/parameters.json", case=CASES)
    outputs += figure_files("cases_EB") + figure_files("fig2_regime_map") + figure_files("fig2_profiles")
    outputs += figure_files("fig2_regime_map_other_convention")
    outputs += ["results/tables/folds.csv", "results/tables/fold_curves.csv", "results/tables/fold_points.csv",
                "results/tables/coexistence_I_I_II.csv", "results/statics/branch_diagrams.parquet"]
    outputs += figure_files("branch_diagrams")
    outputs += expand("results/dynamics/{case}/{name}", case=CASES,
                      name=["trajectory.parquet", "profiles.parquet", "events.csv", "result.json",
                            "measures.json"])
    outputs += ["results/tables/dynamics_measures.csv", "results/tables/paper_comparison.csv",
                "results/tables/paper_comparison.md", "results/tables/film_study.csv",
                "results/tables/film_delta_fits.csv", "results/tables/power_laws.csv",
                "results/tables/t_prime.csv", "results/tables/t_prime_fits.csv",
                "results/tables/early_collapse.csv", "results/tables/film_thickness.csv",
                "results/tables/contact_threshold.csv", "results/tables/threshold_scaling.csv",
                "results/tables/threshold_scaling_laws.csv"]
    for stem in ("fig3_equilibrium_time", "fig4_regimes", "fig5_collapse", "fig6_power_laws",
                 "regime_map_dynamics", "film_thickness", "threshold_scaling"):
        outputs += figure_files(stem)
    if config["robustness"]["in_default_target"]:
        outputs += ["results/tables/robustness.csv", "results/tables/robustness_summary.csv"]
        outputs += figure_files("robustness")
    if config["dynamics"]["map"]["enabled"]:
        outputs += ["results/dynamics/map.parquet", "results/tables/dynamic_map_summary.csv"]
        outputs += figure_files("dynamic_regime_map")
        if config["dynamics"]["map"]["boundaries"]["enabled"]:
            outputs += ["results/dynamics/boundaries.csv", "results/tables/dynamic_boundaries.csv",
                        "results/tables/dynamic_boundaries_summary.csv"]
    return outputs
