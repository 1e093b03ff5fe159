"""The near-threshold figure: t*, its local exponent d ln t* / d ln |eps|, and the closest approach and the
contact time against |eps| = |E - E_c| / E_c, from threshold_scaling.csv and threshold_scaling_laws.csv."""

from __future__ import annotations

import numpy as np

from elastocap.plotting import style

SIDE_MARKERS = {"below": "o", "above": "s"}
NODE_STYLES = ("-", "--", ":", "-.")


def _series(rows):
    for (model, n_nodes, side), g in rows[rows["side"].isin(list(SIDE_MARKERS))].groupby(["model", "n_nodes", "side"]):
        yield model, int(n_nodes), side, g.assign(a=g["eps"].abs()).sort_values("a")


def threshold_scaling(rows, laws, out_stem, *, formats=("png", "pdf"), dpi=150):
    """Three panels against |eps|: t*/tau_ve, d ln t*/d ln |eps| between neighbouring eps, and min H(0) below the
    threshold with the contact time above it. Colour: model; marker: side (circle below, square above); line:
    resolution. Returns the caption."""
    models = list(dict.fromkeys(rows["model"]))
    nodes = sorted({int(n) for n in rows["n_nodes"].dropna()})
    colour = {m: f"C{i}" for i, m in enumerate(models)}
    with style.context():
        fig = style.figure((10.5, 3.6))
        ax_t, ax_n, ax_h = fig.subplots(1, 3)
        for model, n, side, g in _series(rows):
            ls = NODE_STYLES[nodes.index(n) % len(NODE_STYLES)]
            kw = dict(color=colour[model], marker=SIDE_MARKERS[side], ms=3.5, ls=ls, lw=1,
                      mfc="none" if side == "below" else colour[model])
            label = f"{model}, {side}, N = {n}"
            ok = np.isfinite(g["t_star"].astype(float))
            a, t = g["a"][ok].to_numpy(float), g["t_star"][ok].to_numpy(float)
            ax_t.plot(a, t, label=label, **kw)
            if a.size > 1:
                ax_n.plot(np.sqrt(a[1:] * a[:-1]), np.diff(np.log(t)) / np.diff(np.log(a)), **kw)
            q = "h_tip_min" if side == "below" else "t_contact"
            v = g[q].to_numpy(float)
            ok = np.isfinite(v) & (v > 0)
            ax_h.plot(g["a"].to_numpy(float)[ok], v[ok], **kw)
        ax_t.set(xscale="log", yscale="log", xlabel=r"$|\epsilon| = |\mathcal{E} - \mathcal{E}_c| / \mathcal{E}_c$",
                 ylabel=r"$t^* / \tau_{ve}$")
        ax_n.axhline(0.0, color="0.6", lw=0.6, label="_caption:grey line: exponent 0")
        ax_n.set(xscale="log", xlabel=r"$|\epsilon|$", ylabel=r"$d \ln t^* / d \ln |\epsilon|$")
        ax_h.set(xscale="log", yscale="log", xlabel=r"$|\epsilon|$",
                 ylabel=r"min $H(0)$ (o, below); $T$ of contact (s, above)")
        ax_t.legend(fontsize=6, loc="best")
        style.save(fig, out_stem, formats, dpi)
    return caption(rows, laws)


def caption(rows, laws):
    """The figure's caption: each model's threshold and the verdict on t* per side, from the tables."""
    parts = []
    for (model, n), g in rows.groupby(["model", "n_nodes"]):
        E_c = g["E_c"].dropna()
        parts.append(f"{model} at N = {int(n)}: E_c = {E_c.iloc[0]:.7g}" if len(E_c) else f"{model} at N = {int(n)}: "
                     "no threshold")
    verdicts = []
    for _, r in laws[laws["quantity"] == "t_star"].iterrows():
        law = f" ({r['law']} for {r['eps_from']:.2g} <= |eps| <= {r['eps_to']:.2g})" if r["law"] else ""
        verdicts.append(f"{r['model']} {r['side']} N = {int(r['n_nodes'])}: local exponent "
                        f"{r['exponent_min']:.3g} to {r['exponent_max']:.3g}, {r['verdict']}{law}")
    return ("t*/tau_ve, its local exponent (grey line: exponent 0) and the closest approach (below E_c) or the "
            "contact time (above) against |eps| = |E - E_c|/E_c at fixed B, each model about its own threshold; "
            "colour: model, marker: side (open circles below, filled squares above), line style: resolution. " + "; ".join(parts) + ". "
            + "; ".join(verdicts) + ".")
