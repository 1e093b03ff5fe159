import pandas as pd

from _common import setup_log
from elastocap.grids import grid_axis
from elastocap.dynamics.options import SolverOptions
from elastocap.io import write_table
from elastocap.studies.contact_threshold import RUN_COLUMNS, THRESHOLD_COLUMNS, contact_threshold_curve

log = setup_log(snakemake)
cfg = snakemake.params.threshold
rows = getattr(snakemake.params, "rows", None)
if rows is not None:
    map_B, extra = [], [float(b) for b in rows]
else:
    map_B = [float(b) for b in grid_axis(snakemake.params.map_B)]
    extra = [float(b) for b in cfg["extra_B"] if all(abs(b / m - 1) > 1e-12 for m in map_B)]
if cfg["enabled"]:
    options = SolverOptions.from_section(snakemake.params.solver, n_nodes=cfg["n_nodes"], rtol=cfg["rtol"])
    thresholds, runs = contact_threshold_curve(
        map_B + extra, sources=["map"] * len(map_B) + ["extra"] * len(extra), aspect=cfg["aspect"],
        tanner_gamma=cfg["tanner_gamma"], E_range=cfg["E_range"], rel_tol=cfg["rel_tol"],
        bracket_width=cfg["bracket_width"], options=options, check_B=cfg["check"]["B"],
        check_n_nodes=cfg["check"]["n_nodes"])
else:
    thresholds = pd.DataFrame([dict(B=b, status="disabled", reason="dynamics.contact_threshold.enabled is false")
                               for b in map_B + extra], columns=THRESHOLD_COLUMNS)
    runs = pd.DataFrame(columns=RUN_COLUMNS)
write_table(thresholds, snakemake.output.summary)
write_table(runs, snakemake.output.runs)
log.info("contact threshold on %d rows, %d runs: %s", len(thresholds), len(runs),
         thresholds["status"].value_counts().to_dict())
