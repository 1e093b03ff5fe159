"""One row of the measures table: every measure of one trajectory as a flat dict with fixed columns.

The row is built from the single measures (``measures``: t*, t_contact, closest approach, tau_wait), T' from
``crossover.t_prime`` and the fixed-window fits from ``power_laws.window_fits``; nothing is computed here.
The columns are ``MEASURE_COLUMNS`` followed by ``power_laws.window_fit_columns`` of the configured windows, in
that order whatever the trajectory holds. Keyword arguments with defaults are the ``analysis:`` configuration
keys (``analysis.options.AnalysisOptions``).
"""

from __future__ import annotations

import math

import numpy as np

from elastocap.analysis.crossover import t_prime
from elastocap.analysis.options import AnalysisOptions
from elastocap.analysis.measures import closest_approach, t_contact, t_star, tau_wait
from elastocap.analysis.power_laws import window_fit_columns, window_fits
from elastocap.analysis.primitives import fail, final_exponent, samples, trajectory_arrays

ROW_CONFIG_KEYS = ("t_star_fraction", "t_prime_departure", "plateau_exponent", "settled_exponent",
                   "exponent_smoothing", "final_value")
"""The ``analysis:`` keys copied into every row."""


def _measure_columns(name):
    return [name, f"{name}_reason", f"{name}_note"]


TIMES = ("t_star", "t_prime", "t_contact", "tau_wait")
"""The measured times, each also in seconds (``<name>_s``)."""

MEASURE_COLUMNS = ["case", "E", "B", "k", "B2E", "length", "h0", "fluid", "tau_r", "tau_ve", *ROW_CONFIG_KEYS,
                   "n_rows", "T_end", "zm_end", "final_regime", "final_status", "run_status", "exponent_source",
                   "final_exponent", *_measure_columns("t_star"), "zm_final", "zm_final_source", "t_star_over_tau_r",
                   *_measure_columns("t_prime"), "t_prime_direction", "zm_prime", "zm_prime_over_lec",
                   *_measure_columns("t_contact"), "h_tip_min", "T_h_tip_min", *_measure_columns("tau_wait"),
                   "n_plateaux", *(f"{name}_s" for name in TIMES)]
"""The columns of a measures row before the fixed-window fits (``power_laws.window_fit_columns``)."""


def row_columns(options=None):
    """The columns of a measures row under ``options`` (``AnalysisOptions``, or an ``analysis:`` section), in
    order."""
    return MEASURE_COLUMNS + window_fit_columns(dict(AnalysisOptions.from_section(options).fits))


def _put(row, name, measure):
    row[name] = measure.value
    row[f"{name}_reason"] = measure.reason
    row[f"{name}_note"] = measure.note


def _speed_is_finite(trajectory):
    """Whether the solver's speed dzm_dT is finite on every sample with T > 0 and Zm > 0 (the local exponent
    is then exact, ``primitives.local_exponent``)."""
    if "dzm_dT" not in trajectory.columns:
        return False
    T, zm = trajectory["T"].to_numpy(float), trajectory["zm"].to_numpy(float)
    rows = samples(T, zm)
    rows = rows[(T[rows] > 0) & (zm[rows] > 0)]
    return bool(np.all(np.isfinite(trajectory["dzm_dT"].to_numpy(float)[rows])))


def _run_state(trajectory, params):
    """The row's description of the run: its size, end and statuses."""
    _, T, zm, _ = trajectory_arrays(trajectory)
    last = trajectory.iloc[-1] if len(trajectory) else {}
    return dict(n_rows=int(len(trajectory)), T_end=float(T[-1]) if T.size else math.nan,
                zm_end=float(zm[-1]) if T.size else math.nan,
                final_regime=str(last["regime"]) if "regime" in trajectory.columns and len(trajectory) else "",
                final_status=str(last["status"]) if "status" in trajectory.columns and len(trajectory) else "",
                run_status=str(params.get("run_status", params.get("status", ""))))


def _t_star(trajectory, params, options: AnalysisOptions, run_status):
    zm_final = params.get("zm_equilibrium") if options.final_value == "equilibrium" else None
    if run_status not in ("", "equilibrium"):
        return fail(f"the run ended with status {run_status!r}, not at an equilibrium")
    if options.final_value == "equilibrium" and zm_final is None:
        return fail("final_value is 'equilibrium' but params has no zm_equilibrium")
    return t_star(trajectory, fraction=options.t_star_fraction, zm_final=zm_final,
                  settled_exponent=options.settled_exponent, smoothing=options.exponent_smoothing)


def measures_row(trajectory, params, options=None):
    """All measures of one case as a flat dict with the columns ``row_columns(options)``.

    ``params`` holds E, B, k and, when dimensional, length (m), h0 (m), tau_r (s), tau_ve (s), fluid;
    optionally case, run_status (the solver's verdict on the run, copied through so that a run stopped by
    a failure is not read as settled) and zm_equilibrium (the static equilibrium Zm used when config
    final_value is 'equilibrium'; see ``measures.matching_equilibrium``). ``options``: an ``AnalysisOptions``
    (or an ``analysis:`` section, built into one; None: the defaults). Times are in units of tau_ve; *_s
    columns are in seconds (NaN without tau_ve) and *_over_tau_r in units of tau_r (tau_ve = B^2 E tau_r).
    """
    options = AnalysisOptions.from_section(options)
    E, B, k = float(params["E"]), float(params["B"]), float(params.get("k", 0.0))
    row = {"case": params.get("case", ""), "E": E, "B": B, "k": k, "B2E": B * B * E}
    for key in ("length", "h0", "fluid", "tau_r", "tau_ve"):
        row[key] = params.get(key, math.nan if key != "fluid" else "")
    row.update({key: getattr(options, key) for key in ROW_CONFIG_KEYS})
    row.update(_run_state(trajectory, params))
    row["exponent_source"] = "speed" if _speed_is_finite(trajectory) else "finite_difference"
    row["final_exponent"] = final_exponent(trajectory, smoothing=options.exponent_smoothing)

    ts = _t_star(trajectory, params, options, row["run_status"])
    _put(row, "t_star", ts)
    row["zm_final"] = ts.details.get("zm_final", math.nan)
    row["zm_final_source"] = ts.details.get("zm_final_source", "")
    row["t_star_over_tau_r"] = ts.value * B * B * E

    tp = t_prime(trajectory, params, departure=options.t_prime_departure, t_min=options.t_prime_t_min)
    _put(row, "t_prime", tp)
    row["t_prime_direction"] = tp.details.get("direction", "")
    row["zm_prime"] = tp.details.get("zm", math.nan)
    row["zm_prime_over_lec"] = row["zm_prime"] * E**0.25

    _put(row, "t_contact", t_contact(trajectory, contact_gap=options.contact_gap))
    approach = closest_approach(trajectory)
    row["h_tip_min"], row["T_h_tip_min"] = approach.value, approach.details.get("T", math.nan)
    tw = tau_wait(trajectory, run_status=row["run_status"], plateau_exponent=options.plateau_exponent,
                  settled_exponent=options.settled_exponent, contact_gap=options.contact_gap,
                  smoothing=options.exponent_smoothing)
    _put(row, "tau_wait", tw)
    row["n_plateaux"] = tw.details.get("n_plateaux", 0)

    tau_ve = params.get("tau_ve")
    tau_ve = float(tau_ve) if tau_ve is not None else math.nan
    for name in TIMES:
        row[f"{name}_s"] = row[name] * tau_ve if math.isfinite(tau_ve) else math.nan
    row.update(window_fits(trajectory, E, dict(options.fits)))
    return row


__all__ = ["MEASURE_COLUMNS", "TIMES", "row_columns", "measures_row"]
