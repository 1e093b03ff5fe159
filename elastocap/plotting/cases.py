"""The dynamic cases of a configuration placed in the (E, B) plane."""

from __future__ import annotations

from pathlib import Path

from . import style


def cases_plane(cases, outputs, dpi=150):
    """Scatter of each case's (E, B) on log axes, labelled by case name; one file per output path."""
    with style.context():
        fig = style.figure((5.0, 3.6))
        ax = fig.add_subplot()
        ax.scatter(cases["E"], cases["B"], s=18, color="k", label="a dynamic case (its name beside it)")
        for _, row in cases.iterrows():
            ax.annotate(row["case"], (row["E"], row["B"]), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set(xscale="log", yscale="log", xlabel=f"elastocapillary number {style.math('E')}",
               ylabel=f"Bond number {style.math('B')}", title="dynamic cases")
        ax.legend(loc="best", fontsize=7)
    stems = {str(Path(p).with_suffix("")) for p in outputs}
    formats = [Path(p).suffix[1:] for p in outputs]
    style.save(fig, stems.pop(), formats=formats, dpi=dpi)
