import numpy as np
import pandas as pd

from _common import setup_log
from elastocap.analysis.collapse import departure_from_collapse
from elastocap.analysis.crossover import t_prime_prefactor, t_prime_thresholds
from elastocap.analysis.power_laws import power_law_table
from elastocap.io import read_json, read_table, write_table
from elastocap.rigid import early_prefactor

log = setup_log(snakemake)
cfg = snakemake.params.analysis
laws, thresholds, collapse = [], [], []
for case, traj_path, result_path in zip(snakemake.params.cases, snakemake.input.trajectories,
                                         snakemake.input.results):
    trajectory = read_table(traj_path)
    run = read_json(result_path)["run"]
    E, B, k = run["E"], run["B"], run["k"]
    laws.append(power_law_table(trajectory, E, case=case))
    t = t_prime_thresholds(trajectory, {**run, "case": case})
    thresholds.append(t)
    d = departure_from_collapse(trajectory, E, B, k, tol=cfg["t_prime_departure"])
    collapse.append({"case": case, "E": E, "B": B, "k": k, "T_leave": d.value, "reason": d.reason,
                     **{key: d.details.get(key) for key in ("t_prime", "zm", "B_zm", "E_zm", "gravity", "bending", "cause",
                                                       "direction")}})
laws = pd.concat(laws, ignore_index=True)
thresholds = pd.concat(thresholds, ignore_index=True)
write_table(laws, snakemake.output.power_laws)
write_table(thresholds, snakemake.output.t_prime)
write_table(t_prime_prefactor(thresholds), snakemake.output.t_prime_fits)
write_table(pd.DataFrame(collapse), snakemake.output.collapse)
t_prime = np.geomspace(1e-4, 1e4, 161)
write_table(pd.DataFrame({"t_prime": t_prime, "alpha": early_prefactor(t_prime)}), snakemake.output.alpha_curve)
