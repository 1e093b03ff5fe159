"""The dynamic regime map figure: where the runs end over (E, B), beside the static map, with t*/tau_ve and
tau_wait as colour maps. Drawn from the map table (``elastocap.studies.dynamic_map``), its traced boundaries
(``elastocap.studies.boundaries``) and the statics regime map."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap, LogNorm
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from elastocap.plotting import style
from elastocap.plotting.figures import _log_edges, _order_key, regime_labels
from elastocap.plotting.style import math as sym

BOUNDARY_STYLES = {"contact": ("tab:blue", "-"), "coalescence": ("tab:purple", "-"), "final_I_II": ("tab:orange", "--"),
                   "final_II_III": ("tab:red", "--"), "relation": ("tab:green", "")}
"""Colour and line style of each boundary kind (no line: markers only, as for the relation, which mostly sits on
a static edge or on another kind's curve)."""
STATIC_EDGES = {"static_I_upper": ("regime-I upper edge (statics)", "-"),
                "static_II_III": ("II/III edge (statics)", "--")}
RELATION_MARKERS = {"selected": ("o", "k"), "not_static": ("x", "k"), "not_at_rest": ("s", "m")}
FINAL_ORDER = ("I", "II", "III", "filled", "failed")


def _grid(table, column):
    E = np.unique(table["E"].to_numpy(float))
    B = np.unique(table["B"].to_numpy(float))
    grid = np.full((B.size, E.size), np.nan)
    grid[np.searchsorted(B, table["B"].to_numpy(float)), np.searchsorted(E, table["E"].to_numpy(float))] = column
    return E, B, grid


def _axes(ax, E, B):
    ax.set(xscale="log", yscale="log", xlabel=f"{sym('E')}", ylabel=f"{sym('B')}")
    ax.set_xlim(_log_edges(E)[[0, -1]])
    ax.set_ylim(_log_edges(B)[[0, -1]])


def _boundary_curves(ax, boundaries, edges):
    """The traced crossings of each kind as curves over B (the i-th crossing of a kind on each row joined),
    beside the static edges. Returns the legend handles."""
    handles = []
    for column, (label, ls) in STATIC_EDGES.items():
        ok = edges[edges[f"{column}_status"] == "ok"].sort_values("B")
        if len(ok):
            ax.plot(ok[column], ok["B"], color="k", ls=ls, lw=1.4)
            handles.append(Line2D([], [], color="k", ls=ls, lw=1.4, label=label))
    located = boundaries[boundaries["status"] == "ok"].sort_values(["kind", "B", "E_boundary"])
    for kind, part in located.groupby("kind", sort=True):
        colour, ls = BOUNDARY_STYLES.get(kind, ("0.3", "-."))
        rank = part.groupby("B").cumcount()
        marker = "." if ls else "x"
        for _, curve in part.groupby(rank):
            ax.plot(curve["E_boundary"], curve["B"], color=colour, ls=ls, lw=1.1, marker=marker, ms=3)
        handles.append(Line2D([], [], color=colour, ls=ls, marker=marker, ms=3,
                              label=f"{kind.replace('_', ' ')} ({len(part)})"))
    failed = boundaries[boundaries["status"] != "ok"]
    if len(failed):
        ax.plot(failed["E_boundary"], failed["B"], "^", color="m", ms=4)
        handles.append(Line2D([], [], ls="", marker="^", color="m", label=f"not located ({len(failed)})"))
    return handles


def _static_panel(ax, statics, equilibria, edges, E, B):
    """The static regimes of ``statics`` (the Fig. 2 map) with the static edges of ``edges``, if given."""
    static_labels = regime_labels(statics, equilibria)
    static_cats = sorted(static_labels.unique(), key=_order_key)
    code = {c: i for i, c in enumerate(static_cats)}
    sE, sB, sgrid = _grid(statics, [code[c] for c in static_labels])
    cmap = ListedColormap([style.regime_colour(c) for c in static_cats])
    ax.pcolormesh(_log_edges(sE), _log_edges(sB), np.ma.masked_invalid(sgrid), cmap=cmap,
                  norm=BoundaryNorm(np.arange(len(static_cats) + 1) - 0.5, len(static_cats)), shading="flat",
                  rasterized=True)
    ax.legend(handles=[Patch(facecolor=style.regime_colour(c), edgecolor="0.4", lw=0.4, label=c)
                       for c in static_cats], fontsize=7, loc="lower left", ncols=2)
    if edges is not None:
        for column, (label, ls) in STATIC_EDGES.items():
            ok = edges[edges[f"{column}_status"] == "ok"].sort_values("B")
            ax.plot(ok[column], ok["B"], color="k", ls=ls, lw=1.2)
    ax.set_title("static equilibria (compressive contact)")
    _axes(ax, E, B)


def _final_panel(ax, table, finals, E, B, boundaries, edges):
    """The final regime of each run, the points where dynamics and statics differ marked, and the traced
    boundaries beside the static edges where both are given."""
    cats = [c for c in FINAL_ORDER if c in set(finals)]
    code = {c: i for i, c in enumerate(cats)}
    _, _, fgrid = _grid(table, [code[c] for c in finals])
    cmap = ListedColormap([style.regime_colour(c) for c in cats])
    ax.pcolormesh(_log_edges(E), _log_edges(B), fgrid, cmap=cmap,
                  norm=BoundaryNorm(np.arange(len(cats) + 1) - 0.5, len(cats)), shading="flat")
    handles = [Patch(facecolor=style.regime_colour(c), edgecolor="0.4", lw=0.4, label=f"ends in {c}")
               for c in cats]
    for relation, (marker, colour) in RELATION_MARKERS.items():
        sel = table["relation"] == relation
        if sel.any():
            ax.plot(table.loc[sel, "E"], table.loc[sel, "B"], marker, ls="", color=colour, mfc="none",
                    ms=5, mew=0.9)
            handles.append(Line2D([], [], ls="", marker=marker, color=colour, mfc="none",
                                  label=f"{relation.replace('_', ' ')} ({int(sel.sum())})"))
    first = ax.legend(handles=handles, fontsize=7, loc="lower left", ncols=2)
    if boundaries is not None and edges is not None:
        ax.add_artist(first)
        ax.legend(handles=_boundary_curves(ax, boundaries, edges), fontsize=6, loc="upper right",
                  title="boundaries", title_fontsize=6)
    ax.set_title("final regime of the dynamics")
    _axes(ax, E, B)


def _time_panel(fig, ax, table, column, title, E, B):
    """A positive time of each run (``column``) as a log colour map, its zeros as grey dots."""
    values = table[column].astype(float).to_numpy()
    positive = values[np.isfinite(values) & (values > 0)]
    _, _, grid = _grid(table, np.where(values > 0, values, np.nan))
    if positive.size:
        mesh = ax.pcolormesh(_log_edges(E), _log_edges(B), np.ma.masked_invalid(grid), cmap="viridis",
                             norm=LogNorm(positive.min(), positive.max()), shading="flat")
        fig.colorbar(mesh, ax=ax, label=title)
    zero = np.isfinite(values) & (values == 0)
    if zero.any():
        ax.plot(table.loc[zero, "E"], table.loc[zero, "B"], ".", color="0.6", ms=2, label=f"{title} = 0")
        ax.legend(loc="lower left", fontsize=7)
    ax.set_title(title + " (blank: not at rest)")
    _axes(ax, E, B)


def _caption(table, E, B, boundaries):
    n = len(table)
    counts = table["relation"].value_counts()
    ts = table["t_star_over_tau_ve"].astype(float)
    tw = table["tau_wait"].astype(float)
    ts, tw = ts[np.isfinite(ts)], tw[np.isfinite(tw) & (tw > 0)]
    return (f"Dynamic regime map: {n} runs ({E.size} x {B.size} log grid, E {E.min():.3g}-{E.max():.3g}, "
            f"B {B.min():.3g}-{B.max():.3g}) from Zm = 0.001 to rest. Top left: the static map on the same axes; "
            f"top right: the final regime of each run (film states labelled as the sharp regimes), circles where "
            f"several static branches coexist and the run selected one ({counts.get('selected', 0)}), crosses "
            f"where it ends at rest in no admissible static state ({counts.get('not_static', 0)}), magenta "
            f"squares where it did not come to rest ({counts.get('not_at_rest', 0)}). Bottom: t*/tau_ve "
            + (f"({ts.min():.3g} to {ts.max():.3g})" if len(ts) else "(none at rest)")
            + " and tau_wait/tau_ve "
            + (f"({tw.min():.3g} to {tw.max():.3g} where positive)" if len(tw) else "(no plateau)") + "."
            + ("" if boundaries is None else
               f" Curves: {int((boundaries['status'] == 'ok').sum())} traced crossings (bisected in ln E to "
               f"{(boundaries['E_above'] - boundaries['E_below']).div(boundaries['E_boundary']).max():.2g} of E at "
               f"most) by kind, beside the static regime-I upper edge (solid black) and II/III edge (dashed)."))


def dynamic_regime_map(table, regime_map, equilibria, out_stem, *, boundaries=None, edges=None,
                       formats=("png", "pdf"), dpi=150):
    """Four panels on the map's (E, B) range: the static regimes (the Fig. 2 map) with the static edges, the
    final regime of each run with the points where dynamics and statics differ marked and the traced dynamic
    boundaries as curves beside the static edges, t*/tau_ve and tau_wait. Returns the caption."""
    at_rest = table["run_status"].isin(["equilibrium", "filled"])
    finals = table["final_regime"].fillna("failed").astype(str).where(at_rest, "failed")
    E, B, _ = _grid(table, np.zeros(len(table)))
    E_lo, E_hi = _log_edges(E)[[0, -1]]
    B_lo, B_hi = _log_edges(B)[[0, -1]]
    inside = regime_map["E"].between(E_lo, E_hi) & regime_map["B"].between(B_lo, B_hi)
    with style.context():
        fig = style.figure((11.0, 8.2))
        axes = fig.subplots(2, 2)
        _static_panel(axes[0, 0], regime_map[inside], equilibria, edges, E, B)
        _final_panel(axes[0, 1], table, finals, E, B, boundaries, edges)
        _time_panel(fig, axes[1, 0], table, "t_star_over_tau_ve", f"{sym('tstar')} / {sym('tau_ve')}", E, B)
        _time_panel(fig, axes[1, 1], table, "tau_wait", r"$\tau_{wait}$ / " + sym("tau_ve"), E, B)
        style.save(fig, out_stem, formats, dpi)
    return _caption(table, E, B, boundaries)
