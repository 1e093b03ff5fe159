"""Counts that say what a regime map holds and how well its two solvers agree."""

from __future__ import annotations

import pandas as pd


def summarise(equilibria: pd.DataFrame, regime_map: pd.DataFrame) -> pd.DataFrame:
    """A (quantity, value) table: sizes, failures, exact/collocation disagreements, coexistence counts."""
    status = equilibria["status"]
    rows = [
        ("n_points", len(regime_map)),
        ("n_branches", len(equilibria)),
        ("n_disagreements", int((status == "disagree").sum())),
        ("n_collocation_failed", int(status.str.startswith("collocation_failed").sum())),
        ("n_points_unverified", int((regime_map["status"] == "unverified").sum())),
        ("n_points_without_equilibrium", int((regime_map["status"] == "no_equilibrium").sum())),
        ("max_abs_dzm", float(equilibria["dzm"].max()) if len(equilibria) else 0.0),
        ("max_abs_dzc", float(equilibria["dzc"].max()) if len(equilibria) else 0.0),
        ("n_stable_branches", int(equilibria["stable"].sum())),
    ]
    for regime, count in equilibria["regime"].value_counts().sort_index().items():
        rows.append((f"n_branches_{regime}", int(count)))
    for combo, count in regime_map["combination"].value_counts().sort_index().items():
        rows.append((f"n_points_{combo}", int(count)))
    return pd.DataFrame(rows, columns=["quantity", "value"])


EQUILIBRIA_COLUMNS = ("regime", "zm", "zc", "h_tip", "tip_force", "stable", "method")
"""The columns of the text table of :func:`equilibria_table` (``elastocap equilibria`` without --json)."""
TABLE_WIDTH = 100


def equilibria_table(rows: list[dict], columns=EQUILIBRIA_COLUMNS, width: int = TABLE_WIDTH) -> str:
    """Branch rows (``elastocap.equilibria(...).to_dict("records")``) as a text table at most ``width`` columns
    wide: each column as wide as its header or widest entry, right-aligned, two spaces apart; numbers to 10
    significant digits, fewer (down to 4) if the table would be wider (``--json`` gives every digit). A
    stability that could not be told (None: a collocation branch at a fold) is printed "unknown", with a line
    saying why."""
    def cell(value, digits):
        if isinstance(value, float):
            return f"{value:.{digits}g}"
        return "unknown" if value is None else str(value)

    for digits in range(10, 3, -1):
        cells = [list(columns)] + [[cell(row[c], digits) for c in columns] for row in rows]
        widths = [max(len(line[k]) for line in cells) for k in range(len(columns))]
        if sum(widths) + 2 * (len(widths) - 1) <= width:
            break
    lines = ["  ".join(text.rjust(w) for text, w in zip(line, widths)) for line in cells]
    if "stable" in columns and any(row.get("stable", False) is None for row in rows):
        from .search import STABILITY_STEP

        lines.append(f"stable unknown: the solves at B (1 +- {STABILITY_STEP:g}), fixed G, are not either side of "
                     "the branch (a fold)")
    return "\n".join(lines)
