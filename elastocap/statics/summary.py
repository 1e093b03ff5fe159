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
