import pandas as pd

from _common import setup_log
from elastocap.dynamics.survey import contact_threshold
from elastocap.io import write_table

log = setup_log(snakemake)
cfg = snakemake.params.threshold
if cfg["enabled"]:
    summary, runs = contact_threshold(cfg["B"], cfg["aspect"], tanner_gamma=cfg["tanner_gamma"],
                                      E_lo=cfg["E_range"][0], E_hi=cfg["E_range"][1], rel_tol=cfg["rel_tol"],
                                      t_end=cfg["t_end"], n_nodes=cfg["n_nodes"], rtol=snakemake.params.rtol)
else:
    summary = dict(B=cfg["B"], aspect=cfg["aspect"], status="disabled",
                   reason="dynamics.contact_threshold.enabled is false")
    runs = pd.DataFrame(columns=["E", "B", "k", "touched", "h_tip_min", "T_mark", "run_status"])
write_table(pd.DataFrame([summary]), snakemake.output.summary)
write_table(runs, snakemake.output.runs)
log.info("contact threshold: %s", summary)
