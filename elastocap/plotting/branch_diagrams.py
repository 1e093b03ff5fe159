"""Branch diagrams: Zm and H(0) of every static branch against E at fixed B, with the folds and the
dynamic end states. Tables in, figure out (results/statics/branch_diagrams.parquet,
results/tables/folds.csv, results/dynamics/map.parquet)."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.lines import Line2D

from elastocap.grids import rows_at_nearest_B
from elastocap.model import REGIMES
from elastocap.plotting import style
from elastocap.plotting.style import math as sym


def _runs(mask):
    """(start, stop) of the runs of equal values of a boolean pair array (n, 2)."""
    change = np.flatnonzero(np.any(mask[1:] != mask[:-1], axis=1)) + 1
    edges = np.concatenate([[0], change, [len(mask)]])
    return list(zip(edges[:-1], edges[1:]))


def _draw(ax, branch, y):
    colour = style.regime_colour(branch["regime"].iloc[0])
    flags = np.stack([branch["stable"].to_numpy(bool), branch["admissible"].to_numpy(bool)], axis=1)
    E, Y = branch["E"].to_numpy(), branch[y].to_numpy()
    for a, b in _runs(flags):
        stable, admissible = flags[a]
        sl = slice(max(a - 1, 0), b)  # overlap one sample so that the pieces join
        ax.plot(E[sl], Y[sl], ls="-" if stable else "--", color=colour if admissible else "0.65",
                lw=1.8 if admissible else 0.9, zorder=3 if admissible else 2)


def nearest_map_row(dynamic_map, B):
    """The rows of the dynamic map at its B nearest (in log B) to B, and that B."""
    return rows_at_nearest_B(dynamic_map, B)


def _branch_column(ax_zm, ax_tip, at, folds):
    """The static branches of one B (``at``) and their folds (``folds``): Zm on ``ax_zm``, H(0) of regime I
    on ``ax_tip``."""
    for (regime, _), branch in at.groupby(["regime", "branch"], sort=True):
        branch = branch.sort_values("zm")
        _draw(ax_zm, branch, "zm")
        if regime == "I":
            _draw(ax_tip, branch, "h_tip")
    for row in folds.itertuples():
        look = dict(mfc="k" if row.admissible else "w", mec="k")
        ax_zm.plot(row.E, row.zm, "X", ms=7, zorder=5, **look)
        if row.regime == "I":
            ax_tip.plot(row.E, row.h_tip, "X", ms=7, zorder=5, **look)


def _dynamic_ends(ax_zm, ax_tip, rows):
    """The end states of the dynamic map's ``rows``: one marker per final regime, white at rest, magenta not."""
    for regime, group in rows.groupby("final_regime", sort=True):
        settled = group["run_status"] == "equilibrium"
        for mask, look in ((settled, dict(mfc="w")), (~settled, dict(mfc="m"))):
            g = group[mask]
            m = style.REGIME_MARKERS.get(str(regime), "v")
            ax_zm.plot(g["E"], g["zm_end"], m, ms=5, mec="k", mew=0.8, zorder=6, ls="", **look)
            ax_tip.plot(g["E"], g["h_tip_end"], m, ms=5, mec="k", mew=0.8, zorder=6, ls="", **look)


def _legend_handles(with_dynamics):
    handles = [Line2D([], [], color=style.regime_colour(r), lw=1.8, label=f"regime {r}") for r in REGIMES]
    handles += [Line2D([], [], color="k", ls="-", label="stable"), Line2D([], [], color="k", ls="--",
                                                                           label="unstable"),
                Line2D([], [], color="0.65", lw=0.9, label="inadmissible"),
                Line2D([], [], ls="", marker="X", mfc="k", mec="k", label="fold (admissible)"),
                Line2D([], [], ls="", marker="X", mfc="w", mec="k", label="fold (inadmissible)")]
    if with_dynamics:
        handles += [Line2D([], [], ls="", marker=style.REGIME_MARKERS[r], mfc="w", mec="k",
                           label=f"dynamics ends in {r}, at rest") for r in REGIMES]
        handles.append(Line2D([], [], ls="", marker="o", mfc="m", mec="k", label="dynamics not at rest"))
    return handles


def branch_diagrams(diagrams, fold_table, out_stem, *, dynamic_map=None, formats=("png", "pdf"), dpi=150):
    """Zm (top) and H(0) (bottom) against E at each B of ``diagrams``; returns the caption."""
    Bs = sorted(diagrams["B"].unique())
    used = []
    with style.context():
        fig = style.figure((3.4 * len(Bs) + 1.6, 5.6))
        axes = fig.subplots(2, len(Bs), sharex=True, squeeze=False)
        for j, B in enumerate(Bs):
            at = diagrams[diagrams["B"] == B]
            _branch_column(axes[0, j], axes[1, j], at, fold_table[np.isclose(fold_table["B"], B, rtol=1e-12)])
            title = f"{sym('B')} = {B:g}"
            if dynamic_map is not None and len(dynamic_map):
                rows, B_map = nearest_map_row(dynamic_map, B)
                used.append((B, B_map, len(rows)))
                E_lo, E_hi = at["E"].min(), at["E"].max()
                _dynamic_ends(axes[0, j], axes[1, j], rows[(rows["E"] >= E_lo) & (rows["E"] <= E_hi)])
                title += f"   (dynamics at {sym('B')} = {B_map:.3g})"
            axes[0, j].set_title(title, fontsize=9)
            axes[0, j].set(xscale="log", ylim=(0, 1))
            axes[1, j].set(xlabel=f"{sym('E')}", ylim=(-1.0, 1.0))
            axes[1, j].axhline(0.0, color="k", lw=0.6)
        axes[0, 0].set_ylabel(sym("Zm"))
        axes[1, 0].set_ylabel(r"$H(0)$ (regime I; II, III touch: 0)")
        fig.legend(handles=_legend_handles(bool(used)), loc="outside right upper", fontsize=7.5)
        style.save(fig, out_stem, formats, dpi)
    n_folds = int(np.isin(fold_table["B"], Bs).sum())
    caption = (f"Branch diagrams at B = {', '.join(f'{b:g}' for b in Bs)}: the meniscus height Zm (top) and the "
               "tip opening H(0) (bottom, regime I) of every static branch of regimes I (blue), II (orange) "
               "and III (red) against E; solid stable, dashed unstable (dR/dZm < 0), grey where the shape "
               "violates the admissibility table (H(0) < 0 in I, a tensile tip force or a negative tip slope "
               f"in II); X marks the {n_folds} folds at these B (filled: admissible).")
    if used:
        caption += " Markers: end states of the dynamic map at its nearest B row (" + "; ".join(
            f"B = {b:g}: row B = {m:.4g}, {n} runs" for b, m, n in used) + "), white when at rest."
    return caption
