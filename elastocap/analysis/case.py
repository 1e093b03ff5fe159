"""All measures of one dynamic case: the row of the measures table (``measures_row.measures_row``) completed with the
run's status and events, the static branches at its (E, B) and, for film runs at rest, the film statics.

Uses the statics (``statics.api.equilibria``, ``statics.collocation.solve_film_continued``) beside the trajectory;
the workflow reruns it when the statics, dynamics or analysis code changes.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from elastocap.analysis.measures import matching_equilibrium, rigid_curve
from elastocap.analysis.measures_row import measures_row
from elastocap.dynamics.contact import INTERIOR_CONTACT_GAP


def event_sequence(events: pd.DataFrame) -> str:
    """The run's events as 'kind@T' joined by spaces ('' without events)."""
    return " ".join(f"{k}@{T:.4g}" for k, T in zip(events["kind"], events["T"])) if len(events) else ""


def case_measures(trajectory: pd.DataFrame, result: dict, events: pd.DataFrame, analysis: dict,
                  *, case: str, allow_tensile: bool = False) -> dict:
    """The measures row of one case (``result`` is the run's result.json: status, message, run)."""
    from elastocap.statics.api import equilibria
    from elastocap.statics.collocation import solve_film_continued

    run = result["run"]
    params = {**run, "case": case, "run_status": result["status"]}
    statics = equilibria(run["E"], run["B"], allow_tensile=allow_tensile)
    statics["E"], statics["B"] = run["E"], run["B"]
    zm_end = float(trajectory["zm"].iloc[-1]) if len(trajectory) else np.nan
    film = run.get("contact") == "film"
    match = matching_equilibrium(statics, run["E"], run["B"], zm_end) if len(statics) and not film else None
    if match is not None and not match.reason:
        params["zm_equilibrium"] = match.value
    row = measures_row(trajectory, params, dict(analysis))
    if result["status"] == "interior_contact" and len(trajectory) and not np.isfinite(row["t_contact"]):
        row.update(t_contact=float(trajectory["T"].iloc[-1]), t_contact_reason="",
                   t_contact_note=f"interior contact (gap {INTERIOR_CONTACT_GAP:g} above open tips)")
        if np.isfinite(float(run.get("tau_ve", np.nan))):
            row["t_contact_s"] = row["t_contact"] * float(run["tau_ve"])
    film_static = {"zm_film_static": np.nan, "h_tip_film_static": np.nan,
                   "film_static_reason": "" if film else "sharp run"}
    if film and result["status"] == "equilibrium":
        static = solve_film_continued(run["E"], run["B"], run["delta"],
                                      run["film_amplitude"] if run.get("film_amplitude") else run["E"])
        if static.status[0] == "ok":
            film_static.update(zm_film_static=float(static.zm[0]), h_tip_film_static=float(static.h_tip[0]))
        else:
            film_static["film_static_reason"] = f"film statics: {static.status[0]}"
    elif film:
        film_static["film_static_reason"] = f"run status {result['status']}: not at an equilibrium"
    row.update(film_static)
    row["tip_force_end"] = float(trajectory["tip_force"].iloc[-1]) if len(trajectory) else np.nan
    row.update(contact=run.get("contact", "sharp"), delta=run.get("delta") if film else np.nan,
               h_tip_end=float(trajectory["h_tip"].iloc[-1]) if len(trajectory) else np.nan,
               run_status=result["status"], run_message=result["message"], events=event_sequence(events),
               static_regimes="+".join(statics["regime"]) if len(statics) else "none",
               zm_equilibrium=params.get("zm_equilibrium", np.nan),
               equilibrium_regime=(match.details.get("regime", "") if match is not None
                                   else "film: see zm_film_static" if film else ""),
               dzm_to_equilibrium=abs(zm_end - params["zm_equilibrium"]) if "zm_equilibrium" in params else np.nan)
    return row


def rigid_comparison(trajectory: pd.DataFrame, run: dict) -> pd.DataFrame:
    """The rigid-sheet rise of the case at the trajectory's times (for plotting beside it)."""
    T = trajectory["T"].to_numpy(float)
    T = np.unique(T[np.isfinite(T) & (T > 0)])
    return rigid_curve(run, T, zm0=0.0) if T.size else pd.DataFrame({"T": [], "zm": []})
