import pandas as pd

from _common import setup_log
from elastocap.analysis.options import AnalysisOptions
from elastocap.studies.case import case_measures, rigid_comparison
from elastocap.io import read_json, read_table, write_json, write_table

log = setup_log(snakemake)
inp, out = snakemake.input, snakemake.output
analysis = AnalysisOptions.from_section(snakemake.params.analysis)
rows = []
for i, case in enumerate(snakemake.params.cases):
    trajectory = read_table(inp.trajectories[i])
    result = read_json(inp.results[i])
    row = case_measures(trajectory, result, read_table(inp.events[i]), analysis, case=case,
                        allow_tensile=snakemake.params.allow_tensile)
    write_json(row, out.measures[i])
    write_table(rigid_comparison(trajectory, result["run"]), out.rigid[i])
    rows.append(row)
table = pd.DataFrame(rows)
write_table(table, out.csv)
write_table(table, out.parquet)
