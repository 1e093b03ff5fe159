"""Grids of (E, B) points as the configuration describes them: one axis ``{min, max, n, spacing}``, the
flattened points of two axes, and the contiguous chunks a grid is split into for parallel jobs. Used by the
statics map, the conventions table, the regime-I edge and the dynamic map alike."""

from __future__ import annotations

import numpy as np


def grid_axis(axis: dict) -> np.ndarray:
    """The values of one grid axis {min, max, n, spacing}."""
    if axis.get("spacing", "log") == "log":
        return np.geomspace(axis["min"], axis["max"], axis["n"])
    return np.linspace(axis["min"], axis["max"], axis["n"])


def grid_points(grid: dict) -> tuple[np.ndarray, np.ndarray]:
    """Flattened (E, B) of a grid {E: axis, B: axis}, E varying fastest."""
    E, B = np.meshgrid(grid_axis(grid["E"]), grid_axis(grid["B"]), indexing="xy")
    return E.ravel(), B.ravel()


def chunk_bounds(n_points: int, chunks: int, index: int) -> tuple[int, int]:
    """[start, stop) of chunk `index` of `chunks` near-equal contiguous pieces of the flattened grid."""
    edges = np.linspace(0, n_points, chunks + 1).round().astype(int)
    return int(edges[index]), int(edges[index + 1])


def nearest_in_log(values, target) -> int:
    """The index of the value of ``values`` nearest ``target`` in log (ratio, not difference)."""
    return int(np.argmin(np.abs(np.log(np.asarray(values, dtype=float) / target))))


def rows_at_nearest_B(table, B):
    """The rows of a table with a B column at its B nearest ``B`` in log B, and that B."""
    Bs = np.unique(table["B"].to_numpy(float))
    b = float(Bs[nearest_in_log(Bs, B)])
    return table[table["B"] == b], b
