"""The exact early collapse of paper Fig. 5 and where a run leaves it.

With Tanner's law (paper eq. 3.3) and neither gravity nor bending, the rise between rigid sheets is
Zm / sqrt(2 E T) = alpha(t') with t' = T / (k^2 E) (``rigid.early_prefactor_ode``, ``rigid`` module
docstring): the paper's "alpha = 0.65" (Figs. 5, 6) is one value of this function, not a constant. A run
leaves the curve because of gravity (the rigid rise with gravity, paper eq. 4.2, leaves it; measure B Zm)
or bending (the run leaves the rigid rise; measure E Zm, the scale of the tip deflection 1 - H(0) ~ E Zm / 6
of paper eq. 4.1). With k = 0 the collapse is alpha = 1 (Zm = sqrt(2 E T)) and t' is infinite. The t' at
which alpha takes a given value (0.65: t' = 0.3731) is ``rigid.early_prefactor_time``.

The collapse of the three oils (paper Fig. 5: "the fluid viscosity enters the dynamics only through tau_ve"):
``oil_groups`` finds the configured cases that differ only in the oil, ``collapse_difference`` measures the
largest difference of Zm / sqrt(2E) = (zm/l)(2E)^(-1/2) between them at equal T, and ``at_density`` gives a
case with another oil's density, so that the oils can be rerun at a common B (the density enters B only).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from elastocap import paper
from elastocap.rigid import early_prefactor, early_prefactor_ode, early_prefactor_time, rigid_rise
import json

from elastocap.analysis.options import DEFAULT_ANALYSIS
from elastocap.analysis.primitives import Measure, fail, first_crossing, interpolate_zm, trajectory_arrays
from elastocap.params import resolve_fluid

COLLAPSE_TIME_COLUMN = "t_prime"
"""The column of early_collapse.csv and alpha_curve.csv holding the collapse time t' = T / (k^2 E) (a table
contract); in code the collapse time is ``collapse_time``, distinct from the cross-over time T'
(``crossover.t_prime``)."""


def collapse_time(T, E, k):
    """t' = T / (k^2 E), the time of the gravity-free Tanner rise (paper Fig. 5 collapse); inf when k = 0."""
    T = np.asarray(T, dtype=float)
    if k == 0:
        return np.full(T.shape, math.inf)
    return T / (k * k * E)


def collapse_alpha(T, E, k):
    """alpha(t') of the collapse Zm = alpha sqrt(2 E T) at times T of a case (E, k) (paper Fig. 5);
    1 when k = 0 (paper §4, Zm = sqrt(2 E T) for theta_d = 0)."""
    T = np.asarray(T, dtype=float)
    if k == 0:
        return np.ones(T.shape)
    return early_prefactor_ode(collapse_time(T, E, k))


def departure_from_collapse(trajectory, E, B, k, tol=DEFAULT_ANALYSIS.t_prime_departure):
    """The first T at which a run's Zm / sqrt(2 E T) leaves alpha(t') by a relative ``tol`` (paper Fig. 5).

    The ratio r = Zm / (alpha(t') sqrt(2 E T)) is formed at every row with T > 0 and Zm > 0 (rows with
    source = "analytic" included); the value is the first T where |r - 1| >= tol, linear in T between
    rows. At that T, ``details`` gives the collapse time t' (key collapse_time), Zm, the gravity measure B Zm
    and the bending measure E Zm, and the exact split r = (1 + gravity) (1 + bending) with gravity = Zm_r / (alpha sqrt(2 E T)) - 1 (the
    rigid-sheet rise with gravity, ``rigid.rigid_rise`` from Zm = 0 at T = 0, against the collapse) and
    bending = Zm / Zm_r - 1 (the run against the rigid rise); ``cause`` is the part of larger magnitude.
    ``direction`` says whether the run leaves above or below the curve.
    """
    _, T, zm, _ = trajectory_arrays(trajectory)
    use = (T > 0) & (zm > 0)
    T, zm = T[use], zm[use]
    if T.size < 2:
        return fail("fewer than two samples with T > 0 and Zm > 0")
    alpha = collapse_alpha(T, E, k)
    ratio = zm / (alpha * np.sqrt(2.0 * E * T))
    dev = np.abs(ratio - 1.0)
    value = first_crossing(T, dev, tol)
    if value is None:
        return fail(f"never leaves the collapse by {100 * tol:g} % (max {100 * dev.max():.3g} % up to "
                     f"T = {T[-1]:.6g})", max_deviation=float(dev.max()))
    z = float(np.interp(value, T, zm))
    a = float(collapse_alpha(value, E, k))
    if B * z >= 1.0:
        gravity = math.nan
    else:
        gravity = float(rigid_rise(E, B, k, np.array([value]))[0]) / (a * math.sqrt(2.0 * E * value)) - 1.0
    r = z / (a * math.sqrt(2.0 * E * value))
    bending = r / (1.0 + gravity) - 1.0 if math.isfinite(gravity) else math.nan
    cause = ("" if not math.isfinite(gravity) else "gravity" if abs(gravity) >= abs(bending) else "bending")
    i = int(np.flatnonzero(dev >= tol)[0])
    note = "departed at the first sample" if value == T[0] else ""
    return Measure(value, note=note, details=dict(
        collapse_time=float(collapse_time(value, E, k)), zm=z, alpha=a, ratio=r, direction=(
            "above" if ratio[i] > 1 else "below"), B_zm=B * z, E_zm=E * z, gravity=gravity,
        bending=bending, cause=cause))


def alpha_curve(collapse_times=None):
    """The exact alpha(t') (``rigid.early_prefactor``) at the collapse times t' ``collapse_times`` (default 161
    points over 1e-4 to 1e4; column ``COLLAPSE_TIME_COLUMN``),
    with the t' of the paper's alpha = 0.65 (``rigid.early_prefactor_time``) inserted and marked in
    ``at_paper_alpha``, so that the figure reads both from the table."""
    t = np.geomspace(1e-4, 1e4, 161) if collapse_times is None else np.asarray(collapse_times, dtype=float)
    t_paper = early_prefactor_time(paper.ALPHA)
    t = np.unique(np.append(t, t_paper))
    return pd.DataFrame({COLLAPSE_TIME_COLUMN: t, "alpha": early_prefactor(t), "at_paper_alpha": t == t_paper})


def oil_groups(cases: dict) -> dict:
    """label -> [case names]: the dimensional cases of ``cases`` (``dynamics.cases``) that name a ``fluid`` and
    are otherwise identical (same length, h0, stiffness, contact model, film thickness, ...), at least two oils
    to a group; the label is the sheet length in mm (with h0 when two groups share a length)."""
    found = {}
    for name in sorted(cases):
        case = cases[name]
        block = case.get("dimensional")
        if not isinstance(block, dict) or "fluid" not in block:
            continue
        rest = {**case, "dimensional": {k: v for k, v in block.items() if k != "fluid"}}
        found.setdefault(json.dumps(rest, sort_keys=True), []).append(name)
    groups = []
    for key, names in found.items():
        if len({cases[n]["dimensional"]["fluid"] for n in names}) < 2:
            continue
        block = json.loads(key)["dimensional"]
        groups.append((block["length"], block["h0"], names))
    labels = {}
    for length, h0, names in sorted(groups, key=lambda g: (g[0], g[1])):
        label = f"l{1e3 * length:g}mm"
        labels[label if label not in labels else f"{label}_h0{1e6 * h0:g}um"] = names
    return labels


def at_density(case: dict, fluid: str) -> dict:
    """A copy of a dimensional case whose oil keeps its viscosity and surface tension but takes the density of
    ``fluid``: the same E and k, and the B of ``fluid`` (B depends on the density, E and k do not)."""
    block = dict(case["dimensional"])
    own, other = resolve_fluid(block.pop("fluid"), None, None, None), resolve_fluid(fluid, None, None, None)
    block.update(viscosity=own.viscosity, density=other.density, surface_tension=own.surface_tension)
    return {**case, "dimensional": block}


def collapse_difference(runs: dict) -> Measure:
    """The largest difference of Zm / sqrt(2E) between the runs of ``runs`` (name -> (trajectory, E)) at equal
    T: max over T of (max - min over the runs), at every sample time of any run inside the common range of
    T > 0, each run evaluated there by ``primitives.interpolate_zm``. details: the T of the maximum, the pair of
    runs, the same difference relative to the mean of Zm / sqrt(2E) at that T ("relative") and the largest
    relative difference over T ("max_relative")."""
    if len(runs) < 2:
        return fail(f"{len(runs)} run(s): nothing to compare")
    times = {}
    for name, (trajectory, _) in runs.items():
        _, T, _, _ = trajectory_arrays(trajectory)
        times[name] = T[T > 0]
        if times[name].size < 2:
            return fail(f"run {name} has fewer than two samples with T > 0")
    lo, hi = max(t[0] for t in times.values()), min(t[-1] for t in times.values())
    T = np.unique(np.concatenate(list(times.values())))
    T = T[(T >= lo) & (T <= hi)]
    if T.size == 0:
        return fail("the runs share no time range")
    names = list(runs)
    y = np.array([interpolate_zm(runs[n][0], T) / math.sqrt(2.0 * float(runs[n][1])) for n in names])
    spread = y.max(axis=0) - y.min(axis=0)
    rel = spread / y.mean(axis=0)
    i = int(np.argmax(spread))
    return Measure(float(spread[i]), details=dict(
        T=float(T[i]), pair=(names[int(np.argmax(y[:, i]))], names[int(np.argmin(y[:, i]))]),
        relative=float(rel[i]), max_relative=float(rel.max()), T_max_relative=float(T[int(np.argmax(rel))]),
        T_from=float(lo), T_to=float(hi)))


COLLAPSE_COLUMNS = ["group", "length_mm", "cases", "fluids", "B", "E", "B_rel_spread", "max_difference", "T_at_max", "pair",
                    "relative_at_max", "max_relative", "common_B_fluid", "common_B", "common_max_difference", "common_T_at_max",
                    "common_max_relative", "part_due_to_B", "reason"]


def collapse_rows(groups: dict, own: dict, common: dict, reference_fluid: str) -> list[dict]:
    """One row (``COLLAPSE_COLUMNS``) per group of ``oil_groups``: ``collapse_difference`` of the oils at their
    own B (``own``: case -> (trajectory, run parameters)) and at the B of ``reference_fluid`` (the reference
    oil's run with the others' reruns ``common``, from ``at_density``); part_due_to_B is the fraction of the
    difference that the common B removes, 1 - common / own; B_rel_spread is (max B - min B) / max B."""
    rows = []
    for label, names in groups.items():
        runs = {n: own[n] for n in names}
        fluids = {n: str(runs[n][1].get("fluid")) for n in names}
        d = collapse_difference({fluids[n]: (runs[n][0], runs[n][1]["E"]) for n in names})
        row = dict(group=label, length_mm=1e3 * float(runs[names[0]][1]["length"]), cases=" ".join(names),
                   fluids=" ".join(fluids[n] for n in names),
                   B=" ".join(f"{fluids[n]}: {float(runs[n][1]['B']):.6g}" for n in names),
                   E=" ".join(f"{fluids[n]}: {float(runs[n][1]['E']):.6g}" for n in names),
                   B_rel_spread=float(np.ptp([runs[n][1]["B"] for n in names]) / max(runs[n][1]["B"] for n in names)),
                   max_difference=d.value, T_at_max=d.details.get("T", math.nan),
                   pair=" - ".join(d.details.get("pair", ())), relative_at_max=d.details.get("relative", math.nan),
                   max_relative=d.details.get("max_relative", math.nan), common_B_fluid=reference_fluid,
                   common_B=math.nan,
                   common_max_difference=math.nan, common_T_at_max=math.nan, common_max_relative=math.nan,
                   part_due_to_B=math.nan, reason=d.reason)
        refs = [n for n in names if fluids[n] == reference_fluid]
        others = [n for n in names if fluids[n] != reference_fluid]
        if not refs:
            row["reason"] = "; ".join(r for r in (row["reason"], f"no {reference_fluid} case: no common-B rerun") if r)
        elif all(n in common for n in others):
            at_common = {fluids[refs[0]]: (runs[refs[0]][0], runs[refs[0]][1]["E"])}
            at_common.update({fluids[n]: (common[n][0], common[n][1]["E"]) for n in others})
            c = collapse_difference(at_common)
            row.update(common_B=float(runs[refs[0]][1]["B"]), common_max_difference=c.value,
                       common_T_at_max=c.details.get("T", math.nan),
                       common_max_relative=c.details.get("max_relative", math.nan))
            if d.ok and c.ok and d.value > 0:
                row["part_due_to_B"] = 1.0 - c.value / d.value
            row["reason"] = "; ".join(r for r in (row["reason"], c.reason and f"common B: {c.reason}") if r)
        else:
            row["reason"] = "; ".join(r for r in (row["reason"], "common-B reruns missing") if r)
        rows.append(row)
    return rows


__all__ = ["COLLAPSE_COLUMNS", "COLLAPSE_TIME_COLUMN", "collapse_rows", "collapse_time", "collapse_alpha", "departure_from_collapse", "alpha_curve", "oil_groups", "at_density",
           "collapse_difference"]
