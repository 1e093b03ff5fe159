import math

import pandas as pd

from _common import setup_log
from elastocap.analysis.case import case_measures
from elastocap.analysis.tanner_sensitivity import COLUMNS, compare_runs, compare_thresholds, verdict
from elastocap.io import read_json, read_table, write_table

log = setup_log(snakemake)
inp, par = snakemake.input, snakemake.params
reference = read_table(inp.measures).set_index("case")
runs = {}
for (case, gamma), traj, result, events in zip(par.runs, inp.trajectories, inp.results, inp.events):
    runs[(case, float(gamma))] = (read_table(traj), read_json(result), read_table(events))
rows = []
for (case, gamma), (trajectory, result, events) in runs.items():
    own = float(par.own_gamma[case])
    ref_traj = runs[(case, own)][0]
    m = (reference.loc[case].to_dict() if gamma == own else
         case_measures(trajectory, result, events, par.analysis, case=case, allow_tensile=par.allow_tensile))
    rows.append(compare_runs(case, gamma, own, m, reference.loc[case].to_dict(), trajectory, ref_traj))
summaries = {float(g): read_table(path).iloc[0].to_dict() for g, path in zip(par.threshold_gammas, inp.thresholds)}
ref = summaries.get(par.threshold_reference)
for gamma, summary in summaries.items():
    if ref is not None:
        rows.append(compare_thresholds(gamma, par.threshold_reference, summary, ref))
for case in par.missing:
    rows.append({**{c: math.nan for c in COLUMNS}, "case": case, "similar": False,
                 "reason": "not run: not in dynamics.cases, or given by k without tanner_gamma"})
table = pd.DataFrame(rows, columns=COLUMNS)
write_table(table, snakemake.output[0])
log.info("Gamma verdict: %s", verdict(table))
