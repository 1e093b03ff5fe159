"""The robustness figure: where each end status of the robustness sweep (``studies.robustness``) falls in the
(E, B) plane and the (k, delta) plane, one marker per status, film and sharp runs in separate panels."""

from __future__ import annotations

import numpy as np

from elastocap.plotting import style

_MARKERS = "osD^v<>phX*"


def robustness_map(table, out_stem, *, formats=("png", "pdf"), dpi=150):
    """``table``: robustness.csv (E, B, k, delta, contact, status, verified). Returns the caption."""
    statuses = sorted(table["status"].astype(str).unique())
    counts = table["status"].astype(str).value_counts()
    names = {st: f"{st} ({counts[st]} runs)" for st in statuses}
    marker = {s: _MARKERS[i % len(_MARKERS)] for i, s in enumerate(statuses)}
    colour = {s: f"C{i % 10}" for i, s in enumerate(statuses)}
    with style.context():
        fig = style.figure((9.0, 6.5))
        axes = fig.subplots(2, 2)
        for row, contact in enumerate(("film", "sharp")):
            runs = table[table["contact"] == contact]
            for s in statuses:
                at = runs[runs["status"].astype(str) == s]
                if not len(at):
                    continue
                label = names[s]
                axes[row, 0].scatter(at["E"], at["B"], s=12, marker=marker[s], color=colour[s], label=label)
                if contact == "film":
                    axes[row, 1].scatter(at["k"], at["delta"], s=12, marker=marker[s], color=colour[s],
                                         label=label)
                else:
                    axes[row, 1].scatter(at["k"], at["E"], s=12, marker=marker[s], color=colour[s], label=label)
            axes[row, 0].set(xscale="log", yscale="log", xlabel="elastocapillary number E", ylabel="Bond number B",
                             title=f"{contact} model: end status over (E, B)")
            axes[row, 1].set(xscale="log", yscale="log", xlabel="Tanner constant k",
                             ylabel=r"film thickness $\delta$ / $h_0$" if contact == "film" else
                             "elastocapillary number E",
                             title=f"{contact} model: end status over (k, " + (r"$\delta$)" if contact == "film"
                                                                                else "E)"))
        handles = [axes[0, 0].scatter([], [], s=12, marker=marker[st], color=colour[st], label=names[st])
                   for st in statuses]
        fig.legend(handles=handles, loc="outside lower center", ncol=min(5, len(handles)), fontsize=7,
                   title="end status (both models)", title_fontsize=7)
        style.save(fig, out_stem, formats, dpi)
    n_verified = int(np.sum(table["verified"].astype(bool)))
    return (f"End status of each of the {len(table)} robustness runs (scrambled Sobol points, log-uniform in E, B, k "
            f"and delta; each point with the film and the sharp model) at the default numerics; {n_verified} end states are "
            "verified static equilibria of their model (robustness.csv).")
