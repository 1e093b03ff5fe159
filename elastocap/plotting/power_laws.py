"""Figs. 5 and 6 from the analysis tables: the exact early collapse, T' at three thresholds, and the power laws
read off plateaus of the local exponent n(T) = d ln Zm / d ln T (``analysis.power_laws``, ``analysis.collapse``,
``analysis.crossover``). Nothing here fits or solves: fits, plateaus, departures and contact times come from the
tables; n(T) is the trajectory's own T dZm/dT / Zm (``power_laws.exponent_samples``)."""

from __future__ import annotations

import math

import numpy as np
from matplotlib import colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.colors import LogNorm

from elastocap import paper
from elastocap.analysis.collapse import COLLAPSE_TIME_COLUMN
from elastocap.analysis.power_laws import TOL, exponent_samples
from elastocap.plotting import style
from elastocap.plotting.style import math as sym

STAGE_COLOURS = {"early": "#1f5fa8", "wedge": "#c8424a", "late": "#2a8a4a", "capped": "0.6", "rest": "0.3"}
STAGE_WORDS = {"early": "early rise", "wedge": "wedge", "late": "late rise", "capped": "start at the capped speed",
               "rest": "at rest"}
"""How the figures name each stage of analysis.power_laws (the paper's three and the two it does not name:
``capped``, the start at the Tanner speed capped at theta_d = pi/2, Zm ~ T; ``rest``, Zm constant)."""
PAPER_EXPONENTS = {"early": "1/2", "wedge": "1/3", "late": "1/13"}
CAPTION = "_caption:"
"""Label prefix of an artist the caption explains (see elastocap.plotting.figures)."""


RUN_COLOURS = "in (a) and (b) each run's line is coloured by its E (colour bar)"
LEAVES = "circles: where each run leaves the collapse"


def _fig5_runs(ax_a, ax_n, trajectories, keys, Es, leave, colour, run_label):
    """Each run's Zm / sqrt(2 E T) against t' on ``ax_a``, where it leaves the collapse circled, and its n(T)
    on ``ax_n``, coloured by ``colour(E)``."""
    for i, (case, E) in enumerate(zip(keys, Es)):
        traj, params = trajectories[case]
        k = float(params["k"])
        t = traj[(traj["T"] > 0) & (traj["zm"] > 0)]
        tp = t["T"] / (k * k * E)
        ax_a.plot(tp, t["zm"] / np.sqrt(2 * E * t["T"]), color=colour(E), lw=1.0, label=run_label(E, i == 0))
        if case in getattr(leave, "index", []) and math.isfinite(float(leave.loc[case, "T_leave"])):
            T_l = float(leave.loc[case, "T_leave"])
            ax_a.plot(float(leave.loc[case, COLLAPSE_TIME_COLUMN]),
                      float(leave.loc[case, "zm"]) / math.sqrt(2 * E * T_l),
                      "o", mfc="none", color=colour(E), ms=4, label=CAPTION + LEAVES)
        Tn, n = exponent_samples(traj)
        ax_n.plot(Tn, n, color=colour(E), lw=0.9, label=run_label(E, i == 0))


def _fig5_references(ax_a, ax_n, alpha_curve):
    """The exact alpha(t') and the paper's alpha on ``ax_a``, the paper's stage exponents on ``ax_n``, with
    the two panels' axes and legends."""
    ax_a.plot(alpha_curve[COLLAPSE_TIME_COLUMN], alpha_curve["alpha"], "-", color="k", lw=1.8,
              label=r"exact $\alpha(t')$, gravity-free rigid rise")
    ax_a.axhline(paper.ALPHA, color="k", ls=":", lw=1.0, label=rf"paper $\alpha$ = {paper.ALPHA:g}")
    ax_a.set(xscale="log", yscale="log", xlabel=r"$t' = T/(k^2\mathcal{E})$",
             ylabel=r"$Z_m/\sqrt{2\mathcal{E}T}$", title="(a) early collapse (circles: where a run leaves it)")
    ax_a.legend(loc="lower right", fontsize=7.5)
    for stage, (n, _) in paper.STAGES.items():
        ax_n.axhline(n, color=STAGE_COLOURS[stage], ls="--", lw=0.8,
                     label=f"paper, {STAGE_WORDS[stage]}: n = {PAPER_EXPONENTS.get(stage, f'{n:.3g}')}")
    ax_n.set(xscale="log", xlabel=r"$T = t/\tau_{ve}$", ylabel=r"$n = d\ln Z_m/d\ln T$",
             title="(b) local exponent of every run", ylim=(-0.1, 1.1))
    ax_n.legend(loc="upper right", fontsize=7)


def _fig5_crossover(ax_t, thresholds, t_prime_fits):
    """T' against E at each departure threshold with its fitted c E^(-3/2) and the paper's 0.25 E^(-3/2)."""
    markers = {0.01: "+", 0.05: "x", 0.1: "1"}
    for departure, group in thresholds.groupby("departure", sort=True):
        g = group[np.isfinite(group["T_prime"].astype(float))]
        m = markers.get(round(float(departure), 4), ".")
        ax_t.plot(g["E"], g["T_prime"], m, ls="", ms=6, label=f"{100 * departure:g} % departure")
        fit = t_prime_fits[np.isclose(t_prime_fits["departure"], departure)]
        if len(fit) and len(g):
            c = float(fit["prefactor"].iloc[0])
            xe = np.geomspace(g["E"].min() / 1.3, g["E"].max() * 1.3, 20)
            ax_t.plot(xe, c * xe**-1.5, "-", lw=0.8, color=ax_t.lines[-1].get_color(),
                      label=rf"fit ${c:.2g}\,\mathcal{{E}}^{{-3/2}}$ at {100 * departure:g} %")
    if len(thresholds):
        xe = np.geomspace(thresholds["E"].min() / 1.3, thresholds["E"].max() * 1.3, 20)
        ax_t.plot(xe, paper.T_PRIME_PREFACTOR * xe**-1.5, "k:", lw=1.2, label=r"paper $0.25\,\mathcal{E}^{-3/2}$")
    ax_t.set(xscale="log", yscale="log", xlabel=sym("E"), ylabel=r"$T'$", title="(c) crossover time T'")
    ax_t.legend(loc="lower left", fontsize=7)
    style.plain_log_ticks(ax_t)


def _fig5_caption(keys, Es, ranged, alpha_curve, collapse, t_prime_fits):
    parts = []
    for _, f in t_prime_fits.iterrows():
        parts.append(f"c = {f['prefactor']:.3g} [{f['ci_low']:.3g}, {f['ci_high']:.3g}] at {100 * f['departure']:g} %")
    marked = alpha_curve[alpha_curve["at_paper_alpha"]] if "at_paper_alpha" in alpha_curve else alpha_curve.iloc[:0]
    at_paper = (f"alpha = {paper.ALPHA:g} at t' = {float(marked[COLLAPSE_TIME_COLUMN].iloc[0]):.4g}" if len(marked)
                else "alpha_curve.csv does not mark the paper's alpha")
    left = collapse[np.isfinite(collapse["T_leave"].astype(float))] if len(collapse) else collapse
    causes = left["cause"].astype("str").fillna("").value_counts().to_dict() if len(left) else {}  # all-NaN: float
    return (f"(a) Zm / sqrt(2ET) of {len(keys)} runs with Tanner's law against t' = T/(k^2 E), on the exact "
            f"alpha(t') of the gravity-free rigid rise ({at_paper}); {LEAVES}, by "
            f"{', '.join(f'{v} {k}' for k, v in causes.items() if k) or 'none'}. (b) n(T)"
            + (f"; {RUN_COLOURS}. " if ranged else f" (one run, E = {Es[0]:.3g}). " if Es.size else ". ")
            + f"(c) T' at each departure threshold with c E^(-3/2) fitted: " + "; ".join(parts) + " (paper 0.25).")


def fig5_collapse(trajectories, alpha_curve, collapse, thresholds, t_prime_fits, out_stem, *,
                  formats=("png", "pdf"), dpi=150):
    """Three panels. (a) every run's Zm / sqrt(2 E T) against t' = T / (k^2 E) on the exact early prefactor
    alpha(t') of the gravity-free rigid rise (paper Fig. 5's alpha, a function, not a constant), each run's
    departure from it marked; (b) n(T) of every run; (c) T' against E at each departure threshold with the
    fitted c E^(-3/2) and the paper's 0.25 E^(-3/2).

    ``trajectories``: case -> (trajectory, params with E, B, k); ``alpha_curve``: columns t_prime (the collapse
    time t', ``collapse.COLLAPSE_TIME_COLUMN``), alpha; ``collapse``: case, T_leave, t_prime (t' there), cause; ``thresholds``: case, E, departure, T_prime;
    ``t_prime_fits``: departure, prefactor, ci_low, ci_high.
    """
    keys = [c for c in trajectories if float(trajectories[c][1].get("k", 0.0)) > 0]
    Es = np.array([float(trajectories[c][1]["E"]) for c in keys])
    ranged = np.unique(Es).size > 1          # a colour bar only where the runs span a range of E
    norm = LogNorm(vmin=Es.min(), vmax=Es.max()) if ranged else None
    cmap = colormaps["viridis"]

    def colour(E):
        return cmap(norm(E)) if ranged else "C0"

    def run_label(E, first):
        return (f"run, {sym('E')} = {E:.3g}" if first else "_run") if not ranged else CAPTION + RUN_COLOURS
    leave = collapse.set_index("case") if len(collapse) else collapse
    with style.context():
        fig = style.figure((13.0, 4.2))
        ax_a, ax_n, ax_t = fig.subplots(1, 3)
        _fig5_runs(ax_a, ax_n, trajectories, keys, Es, leave, colour, run_label)
        _fig5_references(ax_a, ax_n, alpha_curve)
        _fig5_crossover(ax_t, thresholds, t_prime_fits)
        if ranged:
            bar = fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=[ax_a, ax_n],
                               label=f"elastocapillary number {sym('E')} of the run (lines of (a), (b))")
            style.plain_log_ticks(bar.ax, "y")
        else:
            for ax in (ax_a, ax_n):
                ax.legend(loc=ax.get_legend()._loc if ax.get_legend() else "best", fontsize=7)
        style.save(fig, out_stem, formats, dpi)
    return _fig5_caption(keys, Es, ranged, alpha_curve, collapse, t_prime_fits)


def case_in_paper(name):
    """The panel letter of Fig. 4 a case named fig4a, fig4b or fig4c reproduces ('b'), else None."""
    import re

    match = re.fullmatch(r"fig4([abc])", str(name))
    return match.group(1) if match else None


def fig6_power_laws(cases, power_laws, out_stem, *, formats=("png", "pdf"), dpi=150):
    """Paper Fig. 6 for each case: (zm/l)(2E)^(-1/2) against T with the plateau power laws over their T ranges
    (and the paper's three laws dotted), the first contact marked; under it n(T) with the plateaus.

    ``cases``: name -> (trajectory, params, t_contact); ``power_laws``: rows of results/tables/power_laws.csv.
    """
    names = list(cases)
    notes = []
    with style.context():
        fig = style.figure((5.4 * max(len(names), 1), 6.6))
        axes = fig.subplots(2, max(len(names), 1), sharex="col", squeeze=False, height_ratios=(2, 1))
        for j, name in enumerate(names):
            traj, params, t_contact = cases[name]
            E = float(params["E"])
            top, bottom = axes[0, j], axes[1, j]
            t = traj[(traj["T"] > 0) & (traj["zm"] > 0)]
            top.plot(t["T"], t["zm"] / math.sqrt(2 * E), color="0.45", lw=2.0, label="computed run")
            T = np.geomspace(t["T"].min(), t["T"].max(), 200) if len(t) else np.geomspace(1e-6, 1, 10)
            for stage, (n, c) in paper.STAGES.items():
                top.plot(T, c * T**n, ":", color=STAGE_COLOURS[stage], lw=0.9,
                         label=rf"paper, {STAGE_WORDS[stage]}: ${c:g}\,T^{{{PAPER_EXPONENTS.get(stage, f'{n:.3g}')}}}$")
            Tn, n = exponent_samples(traj)
            bottom.plot(Tn, n, color="0.3", lw=1.0, label=r"$n(T)$ of the run")
            rows = power_laws[(power_laws["case"] == name) & (power_laws["status"] == "plateau")]
            for _, r in rows.iterrows():
                colour = STAGE_COLOURS.get(r["stage"], "k")
                xw = np.geomspace(r["T_from"], r["T_to"], 30)
                stage = STAGE_WORDS.get(r["stage"], str(r["stage"]).replace("_", " "))
                top.plot(xw, r["prefactor"] * xw ** r["exponent"], "-", color=colour, lw=1.6,
                         label=rf"plateau, {stage}: ${r['prefactor']:.3g}\,T^{{{r['exponent']:.3f}}}$")
                bottom.fill_between([r["T_from"], r["T_to"]], r["exponent"] - TOL, r["exponent"] + TOL,
                                    color=colour, alpha=0.3, lw=0)
                notes.append(f"{name} {r['stage']}: n = {r['exponent']:.3f} on [{r['T_from']:.3g}, {r['T_to']:.3g}]")
            for stage, (n, _) in paper.STAGES.items():
                bottom.axhline(n, color=STAGE_COLOURS[stage], ls="--", lw=0.7,
                               label=f"paper n = {PAPER_EXPONENTS.get(stage, f'{n:.3g}')}")
            touches = math.isfinite(t_contact)
            if touches:
                for ax in (top, bottom):
                    ax.axvline(t_contact, color="k", ls="--", lw=0.8, label=f"first contact, T = {t_contact:.3g}")
                notes.append(f"{name}: first contact at T = {t_contact:.4g}")
            figure = case_in_paper(name)
            top.set(xscale="log", yscale="log", ylabel=r"$(z_m/\ell)\,(2\mathcal{E})^{-1/2}$",
                    title=f"({chr(97 + j)}) " + (f"Fig. 4({figure}): " if figure else "")
                    + f"{sym('E')} = {E:.3g}, {sym('B')} = {float(params['B']):.3g}"
                    + (", the sheets touch" if touches else ""))
            top.legend(loc="lower right", fontsize=7)
            bottom.set(xscale="log", xlabel=r"$T = t/\tau_{ve}$", ylabel=r"$n(T)$", ylim=(-0.1, 1.1))
            bottom.legend(loc="upper right", fontsize=6.5, ncols=2)
            notes.append(f"({chr(97 + j)}) is case {name}")
        style.save(fig, out_stem, formats, dpi)
    return ("Meniscus position on log-log axes with the power laws of the plateaus of n(T) = d ln Zm / d ln T "
            "(solid, over their T ranges; dotted: the paper's 0.65 T^(1/2), 0.28 T^(1/3), 0.11 T^(1/13)); below, "
            "n(T) with the plateaus shaded and the paper's exponents dashed; dashed vertical: first contact. "
            "Stages besides the paper's three: the start at the capped speed (Tanner's angle at its cap pi/2, "
            "Zm ~ T) and at rest (Zm constant). " + "; ".join(notes) + ".")
