import numpy as np
import pandas as pd

from _common import setup_log
from elastocap import paper
from elastocap.analysis.collapse import COLLAPSE_TIME_COLUMN, alpha_curve, departure_from_collapse
from elastocap.analysis.crossover import (DEPARTURES, representative_cases, t_prime_exponent, t_prime_prefactor,
                                         t_prime_thresholds)
from elastocap.analysis.options import AnalysisOptions
from elastocap.analysis.power_laws import power_law_table
from elastocap.io import read_json, read_table, write_table

log = setup_log(snakemake)
analysis = AnalysisOptions.from_section(snakemake.params.analysis)
departures = sorted(set(DEPARTURES) | {analysis.t_prime_departure})
laws, thresholds, collapse, runs = [], [], [], []
for case, traj_path, result_path in zip(snakemake.params.cases, snakemake.input.trajectories,
                                         snakemake.input.results):
    trajectory = read_table(traj_path)
    run = read_json(result_path)["run"]
    E, B, k = run["E"], run["B"], run["k"]
    laws.append(power_law_table(trajectory, E, case=case, windows=dict(analysis.power_law_windows)))
    thresholds.append(t_prime_thresholds(trajectory, {**run, "case": case}, departures, t_min=analysis.t_prime_t_min))
    runs.append({"case": case, "E": E, "B": B, "k": k, "delta": run["delta"] if run["contact"] == "film" else np.nan})
    d = departure_from_collapse(trajectory, E, B, k, tol=analysis.t_prime_departure)
    collapse.append({"case": case, "E": E, "B": B, "k": k, "T_leave": d.value, "reason": d.reason,
                     COLLAPSE_TIME_COLUMN: d.details.get("collapse_time"),
                     **{key: d.details.get(key) for key in ("zm", "B_zm", "E_zm", "gravity", "bending", "cause",
                                                       "direction")}})
laws = pd.concat(laws, ignore_index=True)
thresholds = pd.concat(thresholds, ignore_index=True)
write_table(laws, snakemake.output.power_laws)
write_table(thresholds, snakemake.output.t_prime)
distinct = representative_cases(pd.DataFrame(runs), snakemake.params.default_delta)
write_table(t_prime_prefactor(thresholds[thresholds["case"].isin(distinct)]), snakemake.output.t_prime_fits)
distinct_thresholds = thresholds[thresholds["case"].isin(distinct)]
write_table(pd.concat([t_prime_exponent(distinct_thresholds),
                       t_prime_exponent(distinct_thresholds, E_max=paper.REPORTED["fig5_max_E"][2])], ignore_index=True),
            snakemake.output.t_prime_exponent)
write_table(pd.DataFrame(collapse), snakemake.output.collapse)
write_table(alpha_curve(), snakemake.output.alpha_curve)
