"""The robustness sweep: runs at points of a scrambled Sobol sequence over the documented input space
(``elastocap.inputs.DYNAMICS``; model.md section 3.8), each ending in a verified equilibrium, filled, or a named
status with its reason.

The points are log-uniform in (E, B, k, delta) over ``SWEEP_RANGES`` (scipy.stats.qmc.Sobol, scrambled with a
stated seed, so the same configuration gives the same points on any machine), and each point is run with both
contact models. (Alternating the model between consecutive points would not do: consecutive Sobol points lie in
opposite halves of every axis at once, so the model would follow the axes' halves; it did, with B < 1 for every
sharp run.) Every run
uses the default numerics (``SolverOptions()``) with the sweep's CPU budget; the end state is checked against the
statics of its model (``dynamics.rest``) and that check is recorded whatever the status.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from elastocap.dynamics.options import SolverOptions
from elastocap.dynamics.simulate import simulate
from elastocap.dynamics.status import RunStatus
from elastocap.sections import SectionOptions

_log = logging.getLogger(__name__)

SWEEP_RANGES = {"E": (1e-6, 1e4), "B": (1e-3, 50.0), "k": (1e-6, 10.0), "delta": (1e-5, 0.3)}
"""The sampled box, each axis log-uniform (inside ``inputs.DYNAMICS``)."""

EXCEPTION = "exception"
"""The status of a run that raised: never expected, counted by ``summary``."""

COLUMNS = ["point", "E", "B", "k", "delta", "contact", "status", "reason", "final_regime", "zm_end", "static_zm",
           "static_residual", "static_distance", "verified", "n_steps", "cpu_s"]


@dataclass(frozen=True)
class RobustnessOptions(SectionOptions):
    """The ``robustness`` configuration section: ``n_points`` Sobol points (a power of two keeps the sequence
    balanced), each run with both contact models, ``seed`` of the scrambling, ``chunks`` (jobs), ``max_cpu_s`` (each run's CPU budget, status
    ``max_cpu`` beyond it) and ``in_default_target``."""

    SECTION = "robustness"

    n_points: int = 512
    seed: int = 2011
    chunks: int = 8
    max_cpu_s: float = 30.0
    in_default_target: bool = False


def sweep_points(options: RobustnessOptions) -> pd.DataFrame:
    """The sweep's runs: ``point`` (the Sobol index), E, B, k, delta (NaN for the sharp model) and ``contact``,
    each point twice, film then sharp."""
    from scipy.stats import qmc

    options = RobustnessOptions.from_section(options)
    names = list(SWEEP_RANGES)
    unit = qmc.Sobol(d=len(names), scramble=True, seed=options.seed).random(options.n_points)
    lo = np.log([SWEEP_RANGES[n][0] for n in names])
    hi = np.log([SWEEP_RANGES[n][1] for n in names])
    values = np.exp(qmc.scale(unit, lo, hi))
    table = pd.DataFrame(values, columns=names)
    table.insert(0, "point", np.arange(options.n_points))
    film, sharp = table.assign(contact="film"), table.assign(contact="sharp", delta=math.nan)
    return pd.concat([film, sharp]).sort_values(["point", "contact"], kind="stable").reset_index(drop=True)


def run_point(point: dict, options: SolverOptions) -> dict:
    """One sweep point's run: its status, reason, end state and the end state's check against the statics."""
    row = {c: point[c] for c in ("point", "E", "B", "k", "delta", "contact")}
    start = time.process_time()
    try:
        result = simulate(point["E"], point["B"], k=point["k"], contact=point["contact"],
                          delta=None if point["contact"] != "film" else point["delta"], options=options,
                          profile_times=[], analytic_rows=False)
    except Exception as exc:  # a defect, recorded as one so that the sweep counts it
        row.update(status=EXCEPTION, reason=f"{type(exc).__name__}: {exc}", verified=False,
                   cpu_s=time.process_time() - start)
        return row
    last = result.records.rows[-1]
    row.update(status=str(result.status), reason="" if result.success else result.message,
               final_regime=str(last["regime"]), zm_end=float(last["zm"]), static_zm=result.rest.static_zm,
               static_residual=result.rest.residual, static_distance=result.rest.distance,
               verified=result.rest.verified,
               n_steps=result.n_steps, cpu_s=time.process_time() - start)
    return row


def run_chunk(points: pd.DataFrame, options: RobustnessOptions) -> pd.DataFrame:
    """Every point of ``points`` at the default numerics with the sweep's CPU budget; one log line a point."""
    options = RobustnessOptions.from_section(options)
    solver = SolverOptions(max_cpu_s=options.max_cpu_s)
    rows = []
    for k, point in enumerate(points.to_dict("records"), start=1):
        rows.append(run_point(point, solver))
        _log.info("point %d/%d E=%.4g B=%.4g k=%.3g delta=%.3g %s: %s, %.2f s CPU", k, len(points), point["E"],
                  point["B"], point["k"], point["delta"], point["contact"], rows[-1]["status"], rows[-1]["cpu_s"])
    return pd.DataFrame(rows, columns=COLUMNS)


def summary(table: pd.DataFrame, max_cpu_s: float) -> pd.DataFrame:
    """Counts by contact model and status with the reasons' first words, and the three claims of the sweep:
    successes not verified, runs beyond the CPU budget (the budget's own stop, ``max_cpu``, is counted apart)."""
    success = table["status"].isin([s.value for s in RunStatus if s.is_success])
    rows = [("n_points", len(table)),
            ("success_not_verified", int((success & ~table["verified"].astype(bool)
                                          & (table["status"] != RunStatus.FILLED.value)).sum())),
            ("cpu_beyond_budget", int((table["cpu_s"] > max_cpu_s * 1.05).sum())),
            ("cpu_s_total", float(table["cpu_s"].sum())), ("cpu_s_max", float(table["cpu_s"].max()))]
    for (contact, status), count in table.groupby(["contact", "status"]).size().items():
        rows.append((f"{contact}:{status}", int(count)))
    return pd.DataFrame(rows, columns=["quantity", "value"])
