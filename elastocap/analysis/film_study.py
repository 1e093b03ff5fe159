"""How the film model's results depend on the film thickness delta (model.md section 3).

One row per film run, beside the sharp-model run with the same (E, B, k): the first contact (film: H(0) at
most ``film_contact_factor`` delta; sharp: the I -> II event), the plateau duration tau_wait, t*, and the
final state. Built from the measures table; nothing is recomputed.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

COLUMNS = ["case", "E", "B", "k", "delta", "run_status", "t_contact", "tau_wait", "tau_wait_reason", "t_star",
           "zm_end", "h_tip_end", "zm_film_static", "h_tip_film_static", "final_regime", "sharp_case", "sharp_run_status", "sharp_t_contact", "sharp_t_star", "sharp_zm_end",
           "sharp_final_regime"]


def film_study(measures: pd.DataFrame) -> pd.DataFrame:
    """The film runs of ``measures`` (column ``contact`` == 'film'), sorted by (E, B, delta descending)."""
    if "contact" not in measures:
        return pd.DataFrame(columns=COLUMNS)
    film = measures[measures["contact"] == "film"]
    sharp = measures[measures["contact"] != "film"]
    rows = []
    for _, r in film.iterrows():
        same = [np.isclose(sharp[c], r[c], rtol=1e-12, atol=0) for c in ("E", "B", "k")]
        twin = sharp[same[0] & same[1] & same[2]]
        t = twin.iloc[0] if len(twin) else None
        rows.append({
            **{c: r.get(c, math.nan) for c in ("case", "E", "B", "k", "delta", "run_status", "t_contact",
                                               "tau_wait", "tau_wait_reason", "t_star", "zm_end", "h_tip_end",
                                               "zm_film_static", "h_tip_film_static", "final_regime")},
            "sharp_case": t["case"] if t is not None else "",
            "sharp_run_status": t["run_status"] if t is not None else "no sharp run with these (E, B, k)",
            **{f"sharp_{c}": (t[c] if t is not None else math.nan)
               for c in ("t_contact", "t_star", "zm_end", "final_regime")},
        })
    out = pd.DataFrame(rows, columns=COLUMNS)
    return out.sort_values(["E", "B", "delta"], ascending=[True, True, False], kind="stable").reset_index(drop=True)
