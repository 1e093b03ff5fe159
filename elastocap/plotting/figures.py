"""The paper's Figs. 2-4 (Duprat, Aristoff & Stone 2011) drawn from result tables (Figs. 5-6 are in
``plotting.power_laws``, the film thickness in ``plotting.film``, the dynamic map in ``plotting.dynamic_map``).

Each function takes DataFrames / dicts (the table contracts of ``elastocap.analysis``), writes
``out_stem.<fmt>`` through ``style.save`` and returns the caption text. Nothing here solves a model or
fits: the rigid-sheet curves, profiles and measures arrive as tables.

A dynamic case is passed as a pair ``(trajectory, params)``: the trajectory table (T, zm, regime, ...) and
the case parameters (E, B, k and, when dimensional, length [m], h0 [m], tau_r [s], tau_ve [s], fluid).

Every line and marker is named by a legend or, when its label starts with ``CAPTION`` (``"_caption:"``, which
matplotlib keeps out of legends), by the phrase after it, which the returned caption contains (tested).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from matplotlib import colormaps
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from elastocap import paper
from elastocap.plotting import style
from elastocap.plotting.style import math as sym
from elastocap.statics.branch import REGIME_ORDER, combination

CATEGORY_ORDER = REGIME_ORDER
CAPTION = "_caption:"
"""Label prefix of an artist the caption explains: the rest of the label is the caption's phrase for it."""
FLUID_MARKERS = {"V100": "D", "V50": "*", "V10": "+"}
FLUID_ORDER = ("V10", "V50", "V100")


def _fluids(table):
    names = table["fluid"].astype(str).unique()
    return sorted(names, key=lambda f: (FLUID_ORDER.index(f) if f in FLUID_ORDER else len(FLUID_ORDER), f))


def _fluid_style(fluid):
    marker = FLUID_MARKERS.get(fluid, "o")
    return dict(marker=marker, ms=8 if marker == "D" else 6, mfc="none" if marker in "Do" else None)


def _marker(regime):
    return style.REGIME_MARKERS.get(regime, "v")


def regime_labels(regime_map, equilibria=None, stable_only=False):
    """The category of each regime-map row: the combination of its admissible equilibria, 'I', 'I+II',
    'II+II', 'filled', ... (the labels of regime_map.parquet's ``combination``; 'none' for no branch).

    With ``equilibria`` (one row per branch, matched on point, or on E and B) the branches are taken from
    it, optionally the stable ones only; from the map alone, its ``combination`` column.
    """
    if equilibria is None:
        if stable_only:
            raise ValueError("stable_only needs the equilibria table")
        return regime_map["combination"].astype(str)
    eq = equilibria[equilibria["stable"].astype(bool)] if stable_only else equilibria
    key = ["point"] if "point" in eq.columns and "point" in regime_map.columns else ["E", "B"]
    per_point = {}
    for *where, regime in zip(*(eq[c] for c in key), eq["regime"].astype(str)):
        per_point.setdefault(tuple(where), []).append(regime)
    points = zip(*(regime_map[c] for c in key))
    return pd.Series([combination(per_point.get(tuple(p), [])) for p in points], index=regime_map.index)


def _order_key(label):
    parts = label.split("+")
    distinct = list(dict.fromkeys(parts))
    rank = CATEGORY_ORDER.index(parts[0]) if parts[0] in CATEGORY_ORDER else len(CATEGORY_ORDER)
    return (label == "none", len(distinct), len(parts) > len(distinct), rank, label)


def _log_edges(values):
    v = np.asarray(values, dtype=float)
    if v.size == 1:
        return np.array([v[0] / 1.1, v[0] * 1.1])
    mid = np.sqrt(v[1:] * v[:-1])
    return np.concatenate(([v[0] ** 2 / mid[0]], mid, [v[-1] ** 2 / mid[-1]]))


FOLD_STYLE = {"fold_I": dict(color="k", lw=1.3), "fold_II": dict(color="k", lw=1.3),
              "edge_h_tip": dict(color="0.15", lw=0.8, ls=":"), "edge_slope_tip": dict(color="0.15", lw=0.8, ls="-.")}
"""How fig2_regime_map draws each curve of results/tables/fold_curves.csv (edge_tip_force is edge_h_tip)."""


def _fold_overlay(ax, fold_curves, fold_points):
    """The exact fold curves (solid where the fold shape is admissible, dashed where not), the lower-end
    edges, the cusps and the lowest B of I + I + II coexistence; returns legend handles."""
    handles = []
    for curve, look in FOLD_STYLE.items():
        part = fold_curves[fold_curves["curve"] == curve]
        for _, seg in part.groupby("segment", sort=True):
            seg = seg.sort_values("zm")
            ok = seg["admissible"].to_numpy(bool)
            E, B = seg["E"].to_numpy(), seg["B"].to_numpy()
            change = np.flatnonzero(ok[1:] != ok[:-1]) + 1
            for a, b in zip(np.concatenate([[0], change]), np.concatenate([change, [len(ok)]])):
                sl = slice(max(a - 1, 0), b)
                ax.plot(E[sl], B[sl], **{**look, "ls": look.get("ls", "-" if ok[a] else "--")}, zorder=4)
    handles += [Line2D([], [], color="k", lw=1.3, label="fold of I / II (exact; dashed: inadmissible)"),
                Line2D([], [], **FOLD_STYLE["edge_h_tip"], label="edge H(0) = 0 = tip force"),
                Line2D([], [], **FOLD_STYLE["edge_slope_tip"], label="edge H'(0) = 0 (II)")]
    if fold_points is not None:
        cusp = fold_points[fold_points["kind"] == "cusp"]
        ax.plot(cusp["E"], cusp["B"], "o", ms=5, mfc="w", mec="k", zorder=5)
        handles.append(Line2D([], [], ls="", marker="o", mfc="w", mec="k", label="cusp"))
        low = fold_points[fold_points["kind"] == "coexistence_lowest_B"]
        ax.plot(low["E"], low["B"], "*", ms=9, mfc="y", mec="k", zorder=5)
        handles += [Line2D([], [], ls="", marker="*", ms=9, mfc="y", mec="k",
                           label=f"lowest B of I+I+II: {low['B'].iloc[0]:.6f}" if len(low) else "lowest B of I+I+II")]
    return handles


def _regime_pixels(ax, regime_map, labels, cats, E_vals, B_vals):
    """Each point of ``regime_map`` shaded by its label: pixels where the points fill a grid, else squares;
    the points with an unverified branch crossed. Returns whether the points were drawn as a grid."""
    code = {c: i for i, c in enumerate(cats)}
    cmap = ListedColormap([style.regime_colour(c) for c in cats])
    norm = BoundaryNorm(np.arange(len(cats) + 1) - 0.5, len(cats))
    gridded = E_vals.size * B_vals.size <= 4 * len(regime_map)
    if gridded:
        grid = np.full((B_vals.size, E_vals.size), np.nan)
        iE = np.searchsorted(E_vals, regime_map["E"].to_numpy(float))
        iB = np.searchsorted(B_vals, regime_map["B"].to_numpy(float))
        grid[iB, iE] = [code[c] for c in labels]
        ax.pcolormesh(_log_edges(E_vals), _log_edges(B_vals), np.ma.masked_invalid(grid),
                      cmap=cmap, norm=norm, shading="flat", rasterized=True)
    else:
        ax.scatter(regime_map["E"], regime_map["B"], c=[code[c] for c in labels], cmap=cmap,
                   norm=norm, marker="s", s=12, linewidths=0)
    if "status" in regime_map.columns:
        bad = regime_map["status"].astype(str).isin(["unverified"]).to_numpy()
        if bad.any():
            ax.plot(regime_map["E"][bad], regime_map["B"][bad], "x", color="k", ms=3, mew=0.6,
                    label=CAPTION + "x marks points with an unverified branch")
    return gridded


def _paper_marks(ax, cats, boundaries, examples):
    """The paper's stated boundaries (dashed verticals) and example points. Returns the legend handles of the
    regimes ``cats`` and of these marks."""
    for E in boundaries:
        ax.axvline(E, color="k", ls="--", lw=1.0)
    for E, B, regime in examples:
        ax.plot(E, B, _marker(regime), color="k", ms=7, mec="w", mew=0.8)
    handles = [Patch(facecolor=style.regime_colour(c), edgecolor="0.4", lw=0.4, label=c) for c in cats]
    handles.append(Line2D([], [], color="k", ls="--", lw=1.0,
                          label=r"paper: $\mathcal{E}$ = " + ", ".join(f"{b:g}" for b in boundaries)))
    handles += [Line2D([], [], ls="", marker=_marker(r), color="k", mec="w",
                       label=f"paper example {r} ({E:g}, {B:g})" if r else f"example ({E:g}, {B:g})")
                for E, B, r in examples]
    return handles


def _dynamic_finals_overlay(ax, dynamic_finals):
    """One marker per run's final state, by final regime, white at rest and hollow magenta otherwise. Returns
    the legend handles and the number of runs drawn."""
    handles, n_dyn = [], 0
    if dynamic_finals is None or not len(dynamic_finals):
        return handles, n_dyn
    finals = dynamic_finals.assign(
        settled=(dynamic_finals["run_status"] == "equilibrium") if "run_status" in dynamic_finals else True)
    for (regime, settled), group in finals.groupby(["final_regime", "settled"], sort=True):
        look = dict(mfc="w", mec="k") if settled else dict(mfc="none", mec="m")
        ax.plot(group["E"], group["B"], _marker(str(regime)), ls="", ms=8, mew=1.4, **look)
        label = f"dynamics ends in {regime}" + (", at rest" if settled else ", not at rest")
        handles.append(Line2D([], [], ls="", marker=_marker(str(regime)), mew=1.4, ms=8, label=label, **look))
        n_dyn += len(group)
    return handles, n_dyn


def _fig2_caption(regime_map, labels, cats, E_vals, B_vals, gridded, stable_only, boundaries, examples,
                  fold_curves, n_dyn):
    n = len(regime_map)
    share = labels.value_counts()
    parts = ", ".join(f"{c}: {share[c]} ({100 * share[c] / n:.1f} %)" for c in cats)
    caption = (f"Static regime map on {n} (E, B) points"
               + (f" ({E_vals.size} x {B_vals.size} log grid)" if gridded else "")
               + ", shaded by the set of admissible equilibria"
               + (" (stable branches only)" if stable_only else "")
               + f" -- {parts}. 'A+B' marks coexistence of regimes A and B, 'A+A' two branches of A"
               + ("; x marks points with an unverified branch" if "status" in regime_map.columns
                  and (regime_map["status"].astype(str) == "unverified").any() else "")
               + ". Dashed lines: the paper's stated boundaries E = "
               + ", ".join(f"{b:g}" for b in boundaries)
               + "; black markers: the examples "
               + ", ".join(f"({E:g}, {B:g}) {r or '(not in the paper)'}" for E, B, r in examples) + ".")
    if fold_curves is not None:
        caption += (" Black curves: the exact fold curves of regimes I and II (solid where the fold shape is"
                    " admissible under the model.md table, dashed where not), starting at their cusps (circles);"
                    " dotted: the edge H(0) = 0 of I, which is the zero-tip-force edge of II; dash-dotted: the"
                    " edge H'(0) = 0 of II. The I + I + II region lies between the dotted edge and the admissible"
                    " I fold above the star (its lowest B).")
    if n_dyn:
        caption += f" Open markers: final states of {n_dyn} dynamic runs, by final regime."
    return caption


def fig2_regime_map(regime_map, out_stem, *, equilibria=None, dynamic_finals=None, stable_only=False,
                    examples=paper.EXAMPLES, boundaries=paper.BOUNDARIES, fold_curves=None, fold_points=None,
                    formats=("png", "pdf"), dpi=150):
    """Paper Fig. 2: the static regimes and their coexistence in the (E, B) plane, on log axes.

    ``dynamic_finals`` (optional; columns E, B, final_regime, optionally run_status) overlays the final
    states of dynamic runs, one marker per final regime, white when the run came to rest at an equilibrium
    and hollow magenta when it stopped otherwise: the 'regime map with dynamic final states'.
    ``examples``: (E, B, regime) markers, the paper's regime of each (None: a configured point the paper does
    not place; ``paper.example_regimes``).
    ``fold_curves``, ``fold_points`` (optional; results/tables/fold_curves.csv and fold_points.csv): the
    exact fold curves, admissibility edges, cusps and lowest coexistence B drawn over the pixels.
    """
    labels = regime_labels(regime_map, equilibria, stable_only)
    cats = sorted(labels.unique(), key=_order_key)
    E_vals = np.unique(regime_map["E"].to_numpy(float))
    B_vals = np.unique(regime_map["B"].to_numpy(float))
    with style.context():
        fig = style.figure("map")
        ax = fig.add_subplot()
        gridded = _regime_pixels(ax, regime_map, labels, cats, E_vals, B_vals)
        handles = _paper_marks(ax, cats, boundaries, examples)
        if fold_curves is not None:
            handles += _fold_overlay(ax, fold_curves, fold_points)
        dynamic_handles, n_dyn = _dynamic_finals_overlay(ax, dynamic_finals)
        handles += dynamic_handles
        ax.set(xscale="log", yscale="log", xlabel=f"elastocapillary number {sym('E')}",
               ylabel=f"Bond number {sym('B')}")
        ax.set_xlim(_log_edges(E_vals)[[0, -1]])
        ax.set_ylim(_log_edges(B_vals)[[0, -1]])
        fig.legend(handles=handles, loc="outside right upper", fontsize=7.5)
        style.save(fig, out_stem, formats, dpi)
    return _fig2_caption(regime_map, labels, cats, E_vals, B_vals, gridded, stable_only, boundaries, examples,
                         fold_curves, n_dyn)


def _split_wet(profile):
    """Wet and dry parts of one profile sorted by Z, each including the meniscus point so they join."""
    p = profile.sort_values("Z")
    wet = p["wet"].astype(bool).to_numpy()
    Z, H = p["Z"].to_numpy(float), p["H"].to_numpy(float)
    if wet.any():
        i = int(np.flatnonzero(wet)[-1])
        zm, hm = Z[i], H[i]
        dry_idx = np.concatenate(([i], np.flatnonzero(~wet & (Z > zm))))
    else:
        zm, hm, dry_idx = math.nan, math.nan, np.flatnonzero(~wet)
    return (Z[wet], H[wet]), (Z[dry_idx], H[dry_idx]), (zm, hm)


PROFILE_PHRASES = {"dry": "dry region dashed", "meniscus": "meniscus dotted with dots",
                   "axis": "thin grey line: the mid-plane"}
"""The caption phrases of a profile's dry part, meniscus and mid-plane (fig2_profiles, fig4)."""


def _draw_profile(ax, profile, colour, z_scale=1.0, label=None, fill=True):
    (Zw, Hw), (Zd, Hd), (zm, hm) = _split_wet(profile)
    for sign in (1, -1):
        ax.plot(sign * Hw, Zw * z_scale, "-", color=colour, label=label if sign == 1 else "_" + (label or ""))
        ax.plot(sign * Hd, Zd * z_scale, "--", color=colour, lw=1.0, label=CAPTION + PROFILE_PHRASES["dry"])
    if fill and Zw.size:
        ax.fill_betweenx(Zw * z_scale, -Hw, Hw, color=colour, alpha=0.15, lw=0)
    if math.isfinite(zm):
        ax.plot([-hm, hm], [zm * z_scale] * 2, ":", color=colour, lw=1.0, label=CAPTION + PROFILE_PHRASES["meniscus"])
        ax.plot([-hm, hm], [zm * z_scale] * 2, "o", color=colour, ms=3.5, label=CAPTION + PROFILE_PHRASES["meniscus"])
    return zm


def _point_title(key, plain=False):
    if isinstance(key, tuple) and len(key) == 2:
        E, B = ("E", "B") if plain else (sym("E"), sym("B"))
        return f"{E} = {key[0]:g}, {B} = {key[1]:g}"
    return str(key)


def fig2_profiles(profiles_by_point, out_stem, *, formats=("png", "pdf"), dpi=150):
    """Paper Fig. 2 profiles: static sheet shapes H(Z) at the example points, both sheets drawn (+-H).

    ``profiles_by_point`` maps a point (an (E, B) tuple or a label) to a long-form table Z, H, wet and
    optionally regime (one curve per regime when several branches coexist). Wet part solid and shaded,
    dry part dashed, the meniscus marked by a dotted chord with dots.
    """
    keys = list(profiles_by_point)
    with style.context():
        fig = style.figure((3.0 * max(len(keys), 1) + 0.6, 3.8))
        axes = fig.subplots(1, max(len(keys), 1), sharey=True, squeeze=False)[0]
        notes = []
        for ax, key in zip(axes, keys):
            table = profiles_by_point[key]
            groups = list(table.groupby("regime", sort=False)) if "regime" in table.columns else [("", table)]
            for regime, prof in groups:
                colour = style.REGIME_COLOURS.get(str(regime), "k") if regime != "" else "k"
                zm = _draw_profile(ax, prof, colour, label=str(regime) if regime != "" else None)
                notes.append(f"{_point_title(key, plain=True)}"
                             + (f" regime {regime}" if regime != "" else "") + f": Zm = {zm:.3f}")
            ax.set_title(_point_title(key))
            ax.set_xlabel(r"$\pm H = \pm h/h_0$")
            ax.set_xlim(-1.15, 1.15)
            ax.axvline(0, color="0.8", lw=0.6, zorder=0, label=CAPTION + PROFILE_PHRASES["axis"])
            if len(groups) > 1:
                ax.legend(loc="lower right")
        axes[0].set_ylabel(r"$Z = z/\ell$")
        axes[0].set_ylim(0, 1.02)
        style.save(fig, out_stem, formats, dpi)
    return ("Static sheet profiles, both sheets drawn (+-H against Z, the bath at Z = 0 and the clamp at "
            f"Z = 1; {PROFILE_PHRASES['axis']}); wet region solid and shaded, {PROFILE_PHRASES['dry']}, "
            f"{PROFILE_PHRASES['meniscus']}; colour: the regime of the branch (legend) where several coexist. "
            + "; ".join(notes) + ".")


def _finite(df, *cols):
    ok = np.ones(len(df), dtype=bool)
    for c in cols:
        ok &= np.isfinite(pd.to_numeric(df[c], errors="coerce").to_numpy(float))
    return df[ok]


def _omitted(df, value, reason):
    bad = df[~np.isfinite(pd.to_numeric(df[value], errors="coerce").to_numpy(float))]
    if bad.empty:
        return ""
    reasons = bad[reason].astype(str).value_counts() if reason in bad.columns else pd.Series({"?": len(bad)})
    return (f" {len(bad)} case(s) without {value} are not drawn ("
            + "; ".join(f"{n} x {r}" for r, n in reasons.items()) + ").")


def _default_runs(m, default_contact, default_delta):
    """True for the rows run with the default contact model and film thickness (all rows when the table or
    the call does not say which those are)."""
    keep = np.ones(len(m), dtype=bool)
    if default_contact is not None and "contact" in m.columns:
        keep &= (m["contact"].astype(str) == default_contact).to_numpy()
    if default_delta is not None and "delta" in m.columns:
        delta = pd.to_numeric(m["delta"], errors="coerce").to_numpy(float)
        keep &= ~np.isfinite(delta) | np.isclose(delta, default_delta, rtol=1e-9)
    return keep


def _ladder_markers(ax, ladder, x, y, norm, cmap):
    """The runs off the default film thickness: faded markers, coloured by delta, sharp runs as grey crosses;
    no line joins them. Returns the scatter of the film runs (for the colour bar) or None."""
    film_runs = ladder[np.isfinite(pd.to_numeric(ladder.get("delta", pd.Series(dtype=float)), errors="coerce"))] \
        if "delta" in ladder.columns else ladder.iloc[:0]
    sharp = ladder.drop(film_runs.index)
    scatter = None
    for fluid in _fluids(film_runs) if len(film_runs) else []:
        g = film_runs[film_runs["fluid"].astype(str) == fluid]
        marker = FLUID_MARKERS.get(fluid, "o")
        scatter = ax.scatter(g[x], g[y], c=g["delta"].astype(float), cmap=cmap, norm=norm, marker=marker,
                             s=22, alpha=0.55, linewidths=0.8 if marker == "+" else 0.4, zorder=1,
                             label=f"{fluid or 'dimensionless'}, other $\\delta$ (colour bar)")
    if len(sharp):
        ax.scatter(sharp[x], sharp[y], marker="x", color="0.55", s=18, alpha=0.7, zorder=1,
                   label=r"sharp contact ($\delta \to 0$)")
    return scatter


def fig3(measures, out_stem, *, h0=0.18e-3, default_delta=None, default_contact=None, formats=("png", "pdf"),
         dpi=150):
    """Paper Fig. 3: (a) t* in seconds against l in mm at h0 = 0.18 mm for V10, V50, V100;
    (b) t*/tau_r against B^2 E with t* = 3.6 tau_r (dotted) and t*/tau_r = B^2 E (solid).

    ``measures``: one row per case with length, h0, fluid, t_star_s, t_star_over_tau_r, B2E (from
    ``measures_row.measures_row``), t_star_reason and, optionally, contact and delta. One series per fluid joins the
    runs at ``default_contact`` and ``default_delta`` (the configured defaults) as the paper draws it; the
    runs at other film thicknesses (the delta ladders) and the sharp runs are faded markers coloured by delta,
    joined by no line.
    """
    from matplotlib.colors import LogNorm

    m = measures.copy()
    if "B2E" not in m.columns:
        m["B2E"] = m["B"] ** 2 * m["E"]
    m["length_mm"] = pd.to_numeric(m["length"], errors="coerce") * 1e3 if "length" in m.columns else math.nan
    default = _default_runs(m, default_contact, default_delta)
    deltas = pd.to_numeric(m.loc[~default, "delta"], errors="coerce") if "delta" in m.columns else pd.Series(dtype=float)
    deltas = deltas[np.isfinite(deltas) & (deltas > 0)]
    norm = LogNorm(deltas.min(), deltas.max()) if len(deltas) and deltas.min() < deltas.max() else \
        LogNorm(deltas.min() / 3, deltas.min() * 3) if len(deltas) else None
    cmap = colormaps["viridis"]
    with style.context():
        fig = style.figure("wide")
        ax_a, ax_b = fig.subplots(1, 2)
        at_h0 = np.isclose(pd.to_numeric(m["h0"], errors="coerce"), h0, rtol=1e-6)
        drawn_a = _finite(m[at_h0 & default], "t_star_s", "length")
        ladder_a = _finite(m[at_h0 & ~default], "t_star_s", "length")
        for fluid in _fluids(drawn_a):
            g = drawn_a[drawn_a["fluid"].astype(str) == fluid].sort_values("length")
            ax_a.plot(g["length_mm"], g["t_star_s"], ls="-", lw=0.8, label=fluid, zorder=2, **_fluid_style(fluid))
        scatter = _ladder_markers(ax_a, ladder_a, "length_mm", "t_star_s", norm, cmap)
        ax_a.set(yscale="log", xlabel=r"sheet length $\ell$ (mm)", ylabel=r"$t^*$ (s)",
                 title=rf"(a) $h_0$ = {h0 * 1e3:g} mm")
        if len(drawn_a) or len(ladder_a):
            ax_a.legend()
        drawn_b = _finite(m[default], "t_star_over_tau_r", "B2E")
        ladder_b = _finite(m[~default], "t_star_over_tau_r", "B2E")
        for fluid in _fluids(drawn_b):
            g = drawn_b[drawn_b["fluid"].astype(str) == fluid]
            ax_b.plot(g["B2E"], g["t_star_over_tau_r"], ls="", label=fluid or "dimensionless", zorder=2,
                      **_fluid_style(fluid))
        scatter = _ladder_markers(ax_b, ladder_b, "B2E", "t_star_over_tau_r", norm, cmap) or scatter
        both = pd.concat([drawn_b, ladder_b])
        x = (np.geomspace(max(both["B2E"].min() / 3, 1e-3), both["B2E"].max() * 3, 50)
             if len(both) else np.geomspace(0.1, 1e3, 50))
        ax_b.plot(x, np.full_like(x, 3.6), ":", color="k", label=r"$t^* = 3.6\,\tau_r$")
        ax_b.plot(x, x, "-", color="k", lw=1.0, label=r"$t^*/\tau_r = \mathcal{B}^2\mathcal{E}$")
        ax_b.set(xscale="log", yscale="log", xlabel=r"$\mathcal{B}^2\mathcal{E} = \tau_{ve}/\tau_r$",
                 ylabel=r"$t^*/\tau_r$", title="(b)")
        ax_b.legend()
        if scatter is not None:   # under both panels: the faded markers of each are coloured by it
            fig.colorbar(scatter, ax=[ax_a, ax_b], location="bottom", shrink=0.6, aspect=40, pad=0.02,
                         label=r"film thickness $\delta$ (units of $h_0$) of the faded markers, both panels")
        style.save(fig, out_stem, formats, dpi)
    which = ("" if default_delta is None and default_contact is None else
             f" Lines and solid markers: the runs at the default {default_contact or ''} contact"
             + (f" with delta = {default_delta:g}" if default_delta is not None else "") + ", one series per fluid;"
             f" faded markers, coloured by delta and joined by no line: {len(ladder_b)} runs at other film "
             "thicknesses or with sharp contact (grey crosses).")
    return ("Time to reach equilibrium, t* = first time zm reaches 99 % of its final value. (a) t* in seconds "
            f"against the sheet length for h0 = {h0 * 1e3:g} mm ({len(drawn_a)} cases). (b) t*/tau_r against "
            f"B^2 E ({len(drawn_b)} cases); dotted t* = 3.6 tau_r (rigid sheets), solid t* = tau_ve." + which
            + _omitted(m, "t_star_over_tau_r", "t_star_reason"))


def _case_axes_units(params):
    length, tau_ve = params.get("length"), params.get("tau_ve")
    if length is not None and tau_ve is not None and all(np.isfinite([float(length), float(tau_ve)])):
        return float(length) * 1e3, float(tau_ve), True
    return 1.0, 1.0, False


def _profile_times(profile_table, n_max=5):
    times = np.unique(profile_table["T"].to_numpy(float))
    if times.size <= n_max:
        return times
    pick = np.unique(np.round(np.linspace(0, times.size - 1, n_max)).astype(int))
    return times[pick]


FIG4_MARKS = "circles on the curves mark the times of the profiles below, in their colours"


def fig4(trajectories, rigid_curves, profiles, out_stem, *, n_profiles=5, formats=("png", "pdf"), dpi=150):
    """Paper Fig. 4: meniscus height zm (mm) against t (s) for the three regimes (panels a, b, c), each with
    its rigid-sheet curve (same contact-angle law), and the sheet profiles at the marked times below.

    ``trajectories``: key -> (trajectory, params); ``rigid_curves``: key -> table T, zm; ``profiles``:
    key -> long-form table T, Z, H, wet. Falls back to Zm against T when a case is not dimensional.
    """
    keys = list(trajectories)
    ncol = max(len(keys), 1)
    notes = []
    with style.context():
        fig = style.figure((3.3 * ncol, 6.4))
        axes = fig.subplots(2, ncol, squeeze=False, height_ratios=[1.0, 1.1])
        for j, key in enumerate(keys):
            traj, params = trajectories[key]
            z_mm, t_s, dim = _case_axes_units(params)
            ax, axp = axes[0, j], axes[1, j]
            ax.plot(traj["T"] * t_s, traj["zm"] * z_mm, color="0.45", lw=2.0, label="elastic sheets")
            if key in rigid_curves:
                rc = rigid_curves[key]
                ax.plot(rc["T"] * t_s, rc["zm"] * z_mm, color="k", lw=1.0, label="rigid sheets")
            final = str(traj["regime"].iloc[-1]) if "regime" in traj.columns and len(traj) else "?"
            title = f"({chr(97 + j)}) {sym('E')} = {params['E']:.3g}, {sym('B')} = {params['B']:.3g}"
            ax.set_title(title)
            ax.set_xlabel(r"$t$ (s)" if dim else r"$T = t/\tau_{ve}$")
            ax.set_ylabel(r"$z_m$ (mm)" if dim else r"$Z_m = z_m/\ell$")
            ax.set_ylim(bottom=0)
            ax.set_xscale("log")
            positive = traj["T"][traj["T"] > 0] * t_s
            if len(positive):
                ax.set_xlim(max(float(positive.min()), float(positive.max()) * 1e-7), float(positive.max()))
            if j == 0:
                ax.legend(loc="upper left")
            prof = profiles.get(key) if profiles is not None else None
            if prof is not None and len(prof):
                times = _profile_times(prof, n_profiles)
                colours = [colormaps["viridis"](x) for x in np.linspace(0.0, 0.85, times.size)]
                for t, c in zip(times, colours):
                    zm_t = _draw_profile(axp, prof[prof["T"] == t], c, z_scale=z_mm,
                                         label=(f"t = {t * t_s:.3g} s" if dim else f"T = {t:.3g}"), fill=False)
                    ax.plot(t * t_s, np.interp(t, traj["T"], traj["zm"]) * z_mm, "o", color=c, ms=5,
                            mec="k", mew=0.5, zorder=5, label=CAPTION + FIG4_MARKS)
                axp.legend(loc="upper left", fontsize=7)
            axp.set_xlabel(r"$\pm H = \pm h/h_0$")
            axp.set_ylabel(r"$z$ (mm)" if dim else r"$Z$")
            axp.set_xlim(-1.15, 1.15)
            axp.set_ylim(0, z_mm * 1.02)
            notes.append(f"({chr(97 + j)}) E = {params['E']:.3g}, B = {params['B']:.3g}"
                         + (f", l = {z_mm:.3g} mm" if dim else "") + f", final regime {final}")
        style.save(fig, out_stem, formats, dpi)
    return ("Meniscus height against time (grey: elastic sheets; black: rigid sheets with the same dynamic "
            f"contact angle) and sheet profiles at the marked times ({FIG4_MARKS}; wet region solid, "
            f"{PROFILE_PHRASES['dry']}, {PROFILE_PHRASES['meniscus']}). " + "; ".join(notes) + ".")
