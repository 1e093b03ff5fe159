"""The film thickness figure: t*/tau_ve against the film thickness delta for each touching case, with the paper's
t* ~ tau_ve marked and the effective thickness of each case (``analysis.film_thickness``), from the tables."""

from __future__ import annotations

import numpy as np

from elastocap import paper
from elastocap.plotting import style
from elastocap.plotting.style import math as sym


def film_thickness(study, thickness, out_stem, *, band=2.0, formats=("png", "pdf"), dpi=150):
    """``study``: the film study (case, E, B, k, delta, t_star); ``thickness``: film_thickness.csv (E, B, k,
    delta_eff, status). The paper's t*/tau_ve = 1 is drawn with a band of a factor ``band`` either side
    (Fig. 3(b) shows an order-of-magnitude scaling). Returns the caption."""
    fams = thickness[thickness["status"] == "ok"]
    notes = []
    with style.context():
        fig = style.figure("single")
        ax = fig.add_subplot()
        ax.axhspan(paper.T_STAR_VISCOELASTIC / band, paper.T_STAR_VISCOELASTIC * band, color="0.85", lw=0,
                   label=f"within a factor {band:g} of it")
        ax.axhline(paper.T_STAR_VISCOELASTIC, color="0.4", lw=0.8,
                   label=rf"paper: $t^* \sim \tau_{{ve}}$ ($t^*/\tau_{{ve}}$ = {paper.T_STAR_VISCOELASTIC:g})")
        for _, f in fams.iterrows():
            runs = study[np.isclose(study["E"], f["E"]) & np.isclose(study["B"], f["B"]) & np.isclose(study["k"], f["k"])]
            runs = runs[np.isfinite(runs["t_star"].astype(float))].sort_values("delta")
            line, = ax.plot(runs["delta"], runs["t_star"], "o-", ms=4, label=f"E = {f['E']:.3g}, B = {f['B']:.3g}")
            ax.plot([f["delta_eff"]], [f["target"]], "*", ms=11, color=line.get_color(), mec="k", mew=0.5,
                    label="_caption:stars: delta_eff")
            notes.append(f"E = {f['E']:.3g}, B = {f['B']:.3g}: delta_eff = {f['delta_eff']:.3g} h0")
        ax.set(xscale="log", yscale="log", xlabel=r"film thickness $\delta$ / $h_0$",
               ylabel=f"{sym('tstar')} / {sym('tau_ve')}")
        ax.legend(fontsize=7, loc="upper right")
        style.save(fig, out_stem, formats, dpi)
    return ("t*/tau_ve of the touching cases against the film thickness delta (units of h0); grey: the paper's "
            f"t* ~ tau_ve within a factor {band:g}; stars: delta_eff, where t*/tau_ve reaches the matching target "
            "(film_thickness.csv). " + "; ".join(notes) + ".")
