"""One place for the figure style: rcParams, regime colours, sizes, the paper's symbols, and ``save``.

The paper writes the elastocapillary number with \\mathscr{E}, which mathtext lacks; the figures use
\\mathcal{E} and \\mathcal{B} throughout (``SYMBOL``). Figures are built on ``matplotlib.figure.Figure``
directly (no pyplot state) inside ``context()``, and ``save`` writes byte-identical files for identical
figures: PDF without CreationDate, PNG without Software, SVG without Date and with a fixed hash salt.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

import matplotlib
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure

SYMBOL = {"E": r"\mathcal{E}", "B": r"\mathcal{B}", "Zm": r"Z_m", "T": r"T", "Tp": r"T'",
          "tstar": r"t^*", "tau_r": r"\tau_r", "tau_ve": r"\tau_{ve}", "l_ec": r"\ell_{ec}"}


def math(name):
    """The paper's symbol for ``name`` wrapped for mathtext, e.g. math('E') -> '$\\mathcal{E}$'."""
    return f"${SYMBOL[name]}$"


REGIME_COLOURS = {
    "I": "#4c8fd6",
    "II": "#f0a030",
    "III": "#c8424a",
    "filled": "#8fcf8f",
    "none": "#f4f4f4",
    "failed": "#555555",
}

REGIME_MARKERS = {"I": "o", "II": "D", "III": "s", "filled": "^"}

SIZES = {
    "single": (4.8, 3.6),
    "wide": (9.6, 3.8),
    "tall": (9.6, 6.6),
    "map": (6.4, 4.6),
}

RC = {
    "font.size": 9.5,
    "axes.labelsize": 10.5,
    "axes.titlesize": 10.5,
    "legend.fontsize": 8.5,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "lines.linewidth": 1.5,
    "lines.markersize": 5,
    "axes.grid": False,
    "axes.spines.top": True,
    "axes.spines.right": True,
    "legend.frameon": False,
    "mathtext.fontset": "cm",
    "svg.fonttype": "path",
    "svg.hashsalt": "elastocap",
    "path.simplify": True,
    "savefig.dpi": 150,
}

_METADATA = {"png": {"Software": None}, "pdf": {"CreationDate": None, "ModDate": None},
             "svg": {"Date": None}}


def regime_colour(label):
    """Colour of a regime-map category: a pure regime, or for a combination such as 'I+II' or 'II+II' the
    mean of its regimes' colours, a repeated regime drawn darker."""
    if label in REGIME_COLOURS:
        return to_rgb(REGIME_COLOURS[label])
    parts = label.split("+")
    rgbs = []
    for name in dict.fromkeys(parts):
        rgb = to_rgb(REGIME_COLOURS.get(name, REGIME_COLOURS["failed"]))
        rgbs.append(tuple(0.7 * c for c in rgb) if parts.count(name) > 1 else rgb)
    return tuple(sum(c) / len(rgbs) for c in zip(*rgbs))


def plain_log_ticks(ax, which="both"):
    """On a log axis spanning less than two decades, label the ticks as plain numbers (2, 5, 10, 20) rather than
    2x10^0: every decade, and the minor ticks at 2 and 5 of each."""
    import math

    from matplotlib.ticker import FuncFormatter

    def minor(v, _):
        mantissa = round(v / 10 ** math.floor(math.log10(v)), 6) if v > 0 else 0
        return f"{v:g}" if mantissa in (2, 5) else ""

    for name in ("x", "y") if which == "both" else (which,):
        axis = getattr(ax, f"{name}axis")
        lo, hi = sorted(getattr(ax, f"get_{name}lim")())
        if axis.get_scale() == "log" and lo > 0 and hi / lo < 100:
            axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
            axis.set_minor_formatter(FuncFormatter(minor))


@contextlib.contextmanager
def context():
    """The project's rcParams, for building and saving a figure."""
    with matplotlib.rc_context(RC):
        yield


def figure(size="single", **kwargs):
    """A new constrained-layout Figure of a named size (``SIZES``) or an explicit (width, height)."""
    figsize = SIZES[size] if isinstance(size, str) else size
    return Figure(figsize=figsize, layout="constrained", **kwargs)


def save(fig, stem, formats=("png", "pdf"), dpi=150):
    """Write ``fig`` to ``stem.<fmt>`` for each format, atomically and deterministically; returns paths."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    with context():
        for fmt in formats:
            if fmt not in _METADATA:
                raise ValueError(f"unsupported format {fmt!r}; use one of {sorted(_METADATA)}")
            path = stem.parent / f"{stem.name}.{fmt}"
            fd, tmp = tempfile.mkstemp(prefix=f".{stem.name}.", suffix=f".{fmt}", dir=stem.parent)
            try:
                with os.fdopen(fd, "wb") as handle:
                    fig.savefig(handle, format=fmt, dpi=dpi, metadata=_METADATA[fmt])
                os.chmod(tmp, 0o644)
                os.replace(tmp, path)
            except BaseException:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(tmp)
                raise
            paths.append(path)
    return paths
