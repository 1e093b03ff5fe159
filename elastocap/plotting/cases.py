"""The dynamic cases of a configuration placed in the (E, B) plane."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def cases_plane(cases, outputs, dpi=150):
    """Scatter of each case's (E, B) on log axes, labelled by case name; one file per output path."""
    fig, ax = plt.subplots(figsize=(5.0, 3.6), layout="constrained")
    ax.scatter(cases["E"], cases["B"], s=18, color="k")
    for _, row in cases.iterrows():
        ax.annotate(row["case"], (row["E"], row["B"]), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set(xscale="log", yscale="log", xlabel=r"elastocapillary number $\mathcal{E}$",
           ylabel=r"Bond number $\mathcal{B}$", title="dynamic cases")
    for path in outputs:
        meta = {"CreationDate": None} if Path(path).suffix == ".pdf" else {"Software": None}
        fig.savefig(path, dpi=dpi, metadata=meta)
    plt.close(fig)
