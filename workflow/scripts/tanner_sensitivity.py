import math

import pandas as pd

from _common import setup_log
from elastocap.analysis.options import AnalysisOptions
from elastocap.studies.case import case_measures
from elastocap.analysis.comparison import threshold_row_at_B
from elastocap.analysis.tanner_sensitivity import CHECK_COLUMNS, COLUMNS, compare_runs, compare_thresholds, verdict, \
    with_check
from elastocap.io import read_json, read_table, write_table

log = setup_log(snakemake)
inp, par = snakemake.input, snakemake.params
analysis = AnalysisOptions.from_section(par.analysis)
reference = read_table(inp.measures).set_index("case")


def load(trajectories, results, events, defaults=None):
    runs = {}
    for (case, gamma), traj, result, ev in zip(par.runs, trajectories, results, events):
        trajectory, result, ev = read_table(traj), read_json(result), read_table(ev)
        own = float(gamma) == float(par.own_gamma[case])
        m = (defaults.loc[case].to_dict() if own and defaults is not None else
             case_measures(trajectory, result, ev, analysis, case=case, allow_tensile=par.allow_tensile))
        runs[(case, float(gamma))] = (trajectory, m)
    return runs


def compare(runs):
    rows = {}
    for (case, gamma), (trajectory, m) in runs.items():
        ref_traj, ref = runs[(case, float(par.own_gamma[case]))]
        rows[(case, gamma)] = compare_runs(case, gamma, par.own_gamma[case], m, ref, trajectory, ref_traj)
    return rows


rows = compare(load(inp.trajectories, inp.results, inp.events, reference))
if inp.check_trajectories:
    checks = compare(load(inp.check_trajectories, inp.check_results, inp.check_events))
    rows = {key: with_check(row, checks[key]) for key, row in rows.items()}
rows = list(rows.values())
summaries = {float(g): threshold_row_at_B(read_table(path), par.threshold_B).to_dict()
             for g, path in zip(par.threshold_gammas, inp.thresholds)}
ref = summaries.get(par.threshold_reference)
for gamma, summary in summaries.items():
    if ref is not None:
        rows.append(compare_thresholds(gamma, par.threshold_reference, summary, ref))
for case in par.missing:
    rows.append({**{c: math.nan for c in COLUMNS}, "case": case, "similar": False,
                 "reason": "not run: not in dynamics.cases, or given by k without tanner_gamma"})
table = pd.DataFrame(rows, columns=COLUMNS + (CHECK_COLUMNS if inp.check_trajectories else []))
write_table(table, snakemake.output[0])
log.info("Gamma verdict: %s", verdict(table))
