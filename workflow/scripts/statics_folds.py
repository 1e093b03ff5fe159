import numpy as np

from _common import setup_log
from elastocap.grids import grid_axis
from elastocap.io import write_table
from elastocap.statics import folds

log = setup_log(snakemake)
cfg = snakemake.params.folds
tensile = snakemake.params.allow_tensile
B = np.unique(np.concatenate([grid_axis(cfg["B"]), cfg["B_extra"]]))
write_table(folds.fold_table(B, allow_tensile=tensile), snakemake.output.folds)
write_table(folds.curves((cfg["B"]["min"], cfg["B"]["max"]), cfg["curve_points"], allow_tensile=tensile),
            snakemake.output.curves)
try:
    points = folds.special_points(cfg["coexistence_bracket"], cfg["E_range"], allow_tensile=tensile)
except ValueError as err:
    log.error("statics.folds.coexistence_bracket: %s", err)
    raise SystemExit(f"statics.folds.coexistence_bracket: {err}")
write_table(points, snakemake.output.points)
low = points.loc[points["kind"] == "coexistence_lowest_B", "B"].iloc[0]
rows = np.concatenate([[low * (1 + 1e-9)], B[B > low]])
write_table(folds.coexistence_boundary(rows, cfg["E_range"], allow_tensile=tensile), snakemake.output.coexistence)
log.info("lowest B of I + I + II coexistence: %.12g", low)
