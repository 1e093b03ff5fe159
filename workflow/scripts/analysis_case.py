import numpy as np
import pandas as pd

from _common import setup_log
from elastocap.analysis.measures import matching_equilibrium, rigid_curve, summarise
from elastocap.io import read_json, read_table, write_json, write_table
from elastocap.statics.search import equilibria_at

log = setup_log(snakemake)
trajectory = read_table(snakemake.input.trajectory)
result = read_json(snakemake.input.result)
run = result["run"]
params = {**run, "case": snakemake.wildcards.case, "run_status": result["status"]}
statics = pd.DataFrame(equilibria_at(run["E"], run["B"], allow_tensile=snakemake.params.allow_tensile))
statics["E"], statics["B"] = run["E"], run["B"]
zm_end = float(trajectory["zm"].iloc[-1]) if len(trajectory) else np.nan
match = matching_equilibrium(statics, run["E"], run["B"], zm_end) if len(statics) else None
if match is not None and not match.reason:
    params["zm_equilibrium"] = match.value
analysis = dict(snakemake.params.analysis)
if run.get("contact") == "film" and analysis.get("contact_gap") is None:
    analysis["contact_gap"] = analysis["film_contact_factor"] * run["delta"]
analysis.pop("film_contact_factor", None)
row = summarise(trajectory, params, analysis)
row.update(contact=run.get("contact", "sharp"), delta=run.get("delta") if run.get("contact") == "film" else np.nan,
           h_tip_end=float(trajectory["h_tip"].iloc[-1]) if len(trajectory) else np.nan,
           run_status=result["status"], run_message=result["message"],
           static_regimes="+".join(statics["regime"]) if len(statics) else "none",
           zm_equilibrium=params.get("zm_equilibrium", np.nan),
           equilibrium_regime=match.details.get("regime", "") if match is not None else "",
           dzm_to_equilibrium=abs(zm_end - params["zm_equilibrium"]) if "zm_equilibrium" in params else np.nan)
write_json(row, snakemake.output.measures)
T = trajectory["T"].to_numpy(float)
T = np.unique(T[np.isfinite(T) & (T > 0)])
write_table(rigid_curve(run, T, zm0=0.0) if T.size else pd.DataFrame({"T": [], "zm": []}),
            snakemake.output.rigid)
