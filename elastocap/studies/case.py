"""All measures of one dynamic case: the row of the measures table (``analysis.measures_row.measures_row``)
completed with the run's status and events, the static branches at its (E, B) and, for film runs at rest, the
film statics.

A study, not an analysis: it calls the statics solvers (``statics.api.equilibria``,
``statics.collocation.solve_film_continued``) beside the trajectory; the workflow reruns it when the statics,
dynamics or analysis code changes.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from elastocap.analysis.measures import matching_equilibrium, rigid_curve
from elastocap.analysis.measures_row import measures_row
from elastocap.analysis.options import AnalysisOptions
from elastocap.dynamics.contact import INTERIOR_CONTACT_GAP
from elastocap.statics.api import equilibria
from elastocap.statics.collocation import solve_film_continued

CASE_COLUMNS = ["zm_film_static", "h_tip_film_static", "film_static_reason", "tip_force_end", "contact", "delta",
                "h_tip_end", "run_message", "events", "static_regimes", "zm_equilibrium", "equilibrium_regime",
                "dzm_to_equilibrium"]
"""The columns ``case_measures`` adds after those of ``measures_row.row_columns`` (run_status is among those)."""


def event_sequence(events: pd.DataFrame) -> str:
    """The run's events as 'kind@T' joined by spaces ('' without events)."""
    return " ".join(f"{k}@{T:.4g}" for k, T in zip(events["kind"], events["T"])) if len(events) else ""


def _film_static(run: dict, status: str, is_film: bool) -> dict:
    """The film statics at the case's (E, B, delta) for a film run at rest (NaN with the reason otherwise)."""
    out = {"zm_film_static": np.nan, "h_tip_film_static": np.nan,
           "film_static_reason": "" if is_film else "sharp run"}
    if is_film and status == "equilibrium":
        static = solve_film_continued(run["E"], run["B"], run["delta"],
                                      run["film_amplitude"] if run.get("film_amplitude") else run["E"])
        if static.status[0] == "ok":
            out.update(zm_film_static=float(static.zm[0]), h_tip_film_static=float(static.h_tip[0]))
        else:
            out["film_static_reason"] = f"film statics: {static.status[0]}"
    elif is_film:
        out["film_static_reason"] = f"run status {status}: not at an equilibrium"
    return out


def case_measures(trajectory: pd.DataFrame, result: dict, events: pd.DataFrame, analysis: AnalysisOptions,
                  *, case: str, allow_tensile: bool = False) -> dict:
    """The measures row of one case (``result`` is the run's result.json: status, message, run), with the columns
    ``measures_row.row_columns(analysis)`` then ``CASE_COLUMNS``."""
    run = result["run"]
    params = {**run, "case": case, "run_status": result["status"]}
    statics = equilibria(run["E"], run["B"], allow_tensile=allow_tensile)
    statics["E"], statics["B"] = run["E"], run["B"]
    zm_end = float(trajectory["zm"].iloc[-1]) if len(trajectory) else np.nan
    is_film = run.get("contact") == "film"
    match = matching_equilibrium(statics, run["E"], run["B"], zm_end) if len(statics) and not is_film else None
    if match is not None and not match.reason:
        params["zm_equilibrium"] = match.value
    row = measures_row(trajectory, params, analysis)
    if result["status"] == "interior_contact" and len(trajectory) and not np.isfinite(row["t_contact"]):
        row.update(t_contact=float(trajectory["T"].iloc[-1]), t_contact_reason="",
                   t_contact_note=f"interior contact (gap {INTERIOR_CONTACT_GAP:g} above open tips)")
        if np.isfinite(float(run.get("tau_ve", np.nan))):
            row["t_contact_s"] = row["t_contact"] * float(run["tau_ve"])
    row.update(_film_static(run, result["status"], is_film))
    row["tip_force_end"] = float(trajectory["tip_force"].iloc[-1]) if len(trajectory) else np.nan
    row.update(contact=run.get("contact", "sharp"), delta=run.get("delta") if is_film else np.nan,
               h_tip_end=float(trajectory["h_tip"].iloc[-1]) if len(trajectory) else np.nan,
               run_status=result["status"], run_message=result["message"], events=event_sequence(events),
               static_regimes="+".join(statics["regime"]) if len(statics) else "none",
               zm_equilibrium=params.get("zm_equilibrium", np.nan),
               equilibrium_regime=(match.details.get("regime", "") if match is not None
                                   else "film: see zm_film_static" if is_film else ""),
               dzm_to_equilibrium=abs(zm_end - params["zm_equilibrium"]) if "zm_equilibrium" in params else np.nan)
    return row


def rigid_comparison(trajectory: pd.DataFrame, run: dict) -> pd.DataFrame:
    """The rigid-sheet rise of the case at the trajectory's times (for plotting beside it)."""
    T = trajectory["T"].to_numpy(float)
    T = np.unique(T[np.isfinite(T) & (T > 0)])
    return rigid_curve(run, T, zm0=0.0) if T.size else pd.DataFrame({"T": [], "zm": []})


__all__ = ["CASE_COLUMNS", "event_sequence", "case_measures", "rigid_comparison"]
