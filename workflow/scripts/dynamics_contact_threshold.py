import pandas as pd

from _common import setup_log
from elastocap.dynamics import codegen
from elastocap.grids import grid_axis
from elastocap.io import write_table
from elastocap.studies.contact_threshold import RUN_COLUMNS, THRESHOLD_COLUMNS, contact_threshold_curve
from elastocap.studies.options import ContactThresholdOptions

log = setup_log(snakemake)
codegen.enable(codegen.HOT)  # the residual and Newton in C: one cached library per set, shared by every job
threshold = ContactThresholdOptions.from_section(snakemake.params.threshold)
rows = getattr(snakemake.params, "rows", None)
if rows is not None:
    map_B, extra = [], [float(b) for b in rows]
else:
    map_B = [float(b) for b in grid_axis(snakemake.params.map_B)]
    extra = [float(b) for b in threshold.extra_B if all(abs(b / m - 1) > 1e-12 for m in map_B)]
if threshold.enabled:
    thresholds, runs = contact_threshold_curve(map_B + extra, threshold,
                                               threshold.solver_options(snakemake.params.solver),
                                               sources=["map"] * len(map_B) + ["extra"] * len(extra))
else:
    thresholds = pd.DataFrame([dict(B=b, status="disabled", reason="dynamics.contact_threshold.enabled is false")
                               for b in map_B + extra], columns=THRESHOLD_COLUMNS)
    runs = pd.DataFrame(columns=RUN_COLUMNS)
write_table(thresholds, snakemake.output.summary)
write_table(runs, snakemake.output.runs)
log.info("contact threshold on %d rows, %d runs: %s", len(thresholds), len(runs),
         thresholds["status"].value_counts().to_dict())
