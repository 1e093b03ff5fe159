"""The paper's Fig. 2 under every admissibility convention its wording allows, and which of them reproduce
its three statements about the map.

The paper (section 2.2 and Table 1) states the boundary conditions of each regime but no inequality, so a
reader solving Table 1 had to choose what to admit. The choices, each an option of
:func:`elastocap.statics.exact.enumerate_equilibria` or of how a point is named, and why the wording
allows each:

  tip_force   "compressive" (model.md, the default) or "any": the II tip force H'''(0) of either sign. The
              paper says only that touching sheets "exert an equal but opposite force on each other".
  tip_slope   "nonnegative" (the default) or "any": II without H'(0) >= 0. Regime II is "the sheets touch
              at the tip, but there is a nonzero angle between them", a sign the paper does not give;
              with H'(0) < 0 the sheets cross just above the tips.
  branches    "all" (the default) or "stable": only quasi-statically stable branches (model.md section 2),
              a reading of "the permissible equilibrium configuration(s)", compared with experiments.
  regime_I    "alone" or "present": what "For E <~ 10 ... (Regime I)" names. Fig. 2 shades a region
              "labeled I/II" apart from the region I, so region I is where I is the only regime
              ("alone"); a reader may instead count a point as I wherever an I branch exists ("present").
              It changes only how statement 1 is read, not the map.

Not conventions, because the wording leaves no choice or the choice changes nothing: regime I with
H(0) <= 0 (the paper defines I by "the lower ends remain open"); a strictly positive II angle, H'(0) > 0
("nonzero angle") instead of >= 0 (differs on a set of measure zero: no grid point has H'(0) = 0); a
tensile regime III edge force (H > 0 above the contact zone forces it compressive; see exact.py).

The three statements (section 2.2 and the Fig. 2 caption), read at B = 2 (the Bond number of the Fig. 4(b)
and Fig. 6 case, E = 11.4, that the paper calls regime II, and the nearest round value to the example
(12, 1.9)), on the grid row nearest to it, with each of the paper's round numbers taken within a factor of
TOLERANCE = 2 (they are read off a figure whose E axis is logarithmic over four decades; a factor of 2 is
0.3 decade, and 10 and 30 are the only values the paper gives):

  1. "I for E <~ 10": the grid point of smallest E on the row is regime I (in the convention's regime_I
     sense) and the run of regime-I points from there ends at an E (``E_I_upper``) in [10/2, 10*2].
  2. "I/II coexistence for 10 <~ E <~ 30": some points of the row have both an I and a II branch; the
     smallest such E (``coexist_E_min``) is in [10/2, 10*2] and the largest (``coexist_E_max``) in
     [30/2, 30*2].
  3. "(12, 1.9) in II": an admissible II branch at exactly (E, B) = (12, 1.9) (that point lies in the
     paper's band 10 <~ E <~ 30, so I may coexist with it).

Reported beside them, outside the tests: the smallest E with a II branch on the row (``E_II_lower``), and
the grid-wide extent of I/II coexistence (any B), since the paper's "10 <~ E <~ 30" names no B. Every E
is a grid value: an edge lies between it and the next grid point, and an extent that starts or ends at
the grid's first or last E may continue beyond it.
"""

from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

from . import exact
from .branch import combinations

TOLERANCE = 2.0
PAPER = {"B": 2.0, "I_upper": 10.0, "coexist": (10.0, 30.0), "example_II": (12.0, 1.9)}
"""The paper's numbers behind the three statements (section 2.2, Fig. 2 caption) and the B they are read at."""
B_ROW_RTOL = 0.05
"""The grid must have a B row within this relative distance of PAPER["B"]."""

MAP_COLUMNS = ["point", "E", "B", "has_I", "has_II", "has_III", "n_branches", "n_stable", "filled",
               "combination"]
"""The columns of results/statics/regime_map.parquet that do not concern the collocation check."""
STATEMENTS = ["I_for_E_below_10", "I_II_coexist_10_to_30", "II_at_12_1p9"]
SETTINGS = {"tip_force": ("compressive", "any"), "tip_slope": ("nonnegative", "any"),
            "branches": ("all", "stable"), "regime_I": ("alone", "present")}
"""Each setting of a Convention and its values, the model.md one first."""


@dataclass(frozen=True)
class Convention:
    """One reading of the paper's admissibility rules (see the module docstring for each setting)."""

    tip_force: str = "compressive"
    tip_slope: str = "nonnegative"
    branches: str = "all"
    regime_I: str = "alone"

    def __post_init__(self):
        for name, allowed in SETTINGS.items():
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name} must be one of {allowed}, not {getattr(self, name)!r}")

    @property
    def name(self) -> str:
        return "/".join(f"{k}={v}" for k, v in asdict(self).items())

    @property
    def options(self) -> dict:
        """The keyword options of :func:`exact.enumerate_equilibria` that give this convention's map."""
        return {"allow_tensile": self.tip_force == "any", "require_tip_slope": self.tip_slope == "nonnegative",
                "stable_only": self.branches == "stable"}

    @property
    def default_map(self) -> bool:
        """True when the map is the one of model.md (the workflow's results/statics/regime_map.parquet)."""
        return self.options == Convention().options


CONVENTIONS = tuple(Convention(**dict(zip(SETTINGS, values)))
                    for values in itertools.product(*SETTINGS.values()))
"""Every combination of the settings, the model.md one first."""


def regime_map(E, B, convention: Convention) -> pd.DataFrame:
    """One row per point (E, B): the regimes of its admissible branches under ``convention`` (MAP_COLUMNS,
    as in results/statics/regime_map.parquet)."""
    E, B = np.asarray(E, dtype=float), np.asarray(B, dtype=float)
    branches = exact.enumerate_equilibria(E, B, **convention.options)
    return pd.DataFrame({"point": np.arange(len(E)), "E": E, "B": B, **branches.per_point(len(E)),
                         "combination": combinations(branches.point, branches.regime, len(E))})[MAP_COLUMNS]


def regime_maps(E, B, conventions=CONVENTIONS) -> dict[Convention, pd.DataFrame]:
    """The map under each convention; conventions that differ only in regime_I share one enumeration."""
    by_options = {}
    out = {}
    for convention in conventions:
        key = tuple(sorted(convention.options.items()))
        if key not in by_options:
            by_options[key] = regime_map(E, B, convention)
        out[convention] = by_options[key]
    return out


def _within(value, target) -> bool:
    return bool(np.isfinite(value) and target / TOLERANCE <= value <= target * TOLERANCE)


def _row(frame: pd.DataFrame) -> pd.DataFrame:
    """The grid row of B nearest PAPER["B"] (in log B), sorted by E."""
    B = frame["B"].to_numpy()
    nearest = B[np.argmin(np.abs(np.log(B / PAPER["B"])))]
    if abs(nearest / PAPER["B"] - 1.0) > B_ROW_RTOL:
        raise ValueError(f"the grid has no B within {B_ROW_RTOL:.0%} of {PAPER['B']} (nearest {nearest:g})")
    return frame[frame["B"] == nearest].sort_values("E")


def _regime_I_labels(frame: pd.DataFrame, convention: Convention) -> np.ndarray:
    has_I = frame["has_I"].to_numpy()
    if convention.regime_I == "present":
        return has_I
    return has_I & ~(frame["has_II"] | frame["has_III"] | frame["filled"]).to_numpy()


def _run_end(E, labels) -> float:
    """The largest E of the run of True labels that starts at the smallest E (NaN if that one is False)."""
    if len(labels) == 0 or not labels[0]:
        return np.nan
    return float(E[len(labels) - 1 if labels.all() else np.argmin(labels) - 1])


def _extent(E, mask):
    return (float(E[mask].min()), float(E[mask].max())) if mask.any() else (np.nan, np.nan)


def _example(convention: Convention) -> dict:
    """The regimes at the paper's regime-II example and the tip force and slope of its II branches."""
    E, B = PAPER["example_II"]
    branches = exact.enumerate_equilibria(np.array([E]), np.array([B]), **convention.options)
    ii = branches.regime == "II"
    fmt = lambda values: ";".join(f"{v:.12g}" for v in values)  # noqa: E731
    return {"example_E": E, "example_B": B,
            "example_regimes": combinations(branches.point, branches.regime, 1)[0],
            "example_II_tip_force": fmt(branches.tip_force[ii]), "example_II_slope": fmt(branches.slope_tip[ii]),
            "II_at_12_1p9": bool(ii.any())}


def statements(frame: pd.DataFrame, convention: Convention) -> dict:
    """The numbers behind the paper's three statements on one map (a :func:`regime_map` frame) under
    ``convention``, the verdict on each (module docstring) and ``all_three``."""
    row = _row(frame)
    E = row["E"].to_numpy()
    E_I_upper = _run_end(E, _regime_I_labels(row, convention))
    both = (row["has_I"] & row["has_II"]).to_numpy()
    lo, hi = _extent(E, both)
    anywhere = (frame["has_I"] & frame["has_II"]).to_numpy()
    grid_E, grid_B = _extent(frame["E"].to_numpy(), anywhere), _extent(frame["B"].to_numpy(), anywhere)
    out = {"B_row": float(row["B"].iloc[0]), "row_E_min": float(E[0]), "row_E_max": float(E[-1]),
           "E_I_upper": E_I_upper,
           "E_II_lower": _extent(E, row["has_II"].to_numpy())[0],
           "coexist_E_min": lo, "coexist_E_max": hi, "n_coexist": int(both.sum()),
           "grid_coexist_E_min": grid_E[0], "grid_coexist_E_max": grid_E[1],
           "grid_coexist_B_min": grid_B[0], "grid_coexist_B_max": grid_B[1],
           **_example(convention)}
    out["I_for_E_below_10"] = _within(E_I_upper, PAPER["I_upper"])
    out["I_II_coexist_10_to_30"] = _within(lo, PAPER["coexist"][0]) and _within(hi, PAPER["coexist"][1])
    out["II_at_12_1p9"] = out.pop("II_at_12_1p9")  # the verdicts last, in the order of STATEMENTS
    out["all_three"] = all(out[s] for s in STATEMENTS)
    return out


def convention_table(E, B, conventions=CONVENTIONS) -> pd.DataFrame:
    """One row per convention on the points (E, B) (a grid with a row at B = PAPER["B"]): its name and
    settings, whether its map is model.md's, the numbers behind the paper's three statements, one boolean
    per statement, and all_three."""
    maps = regime_maps(E, B, conventions)
    rows = [{"convention": c.name, **asdict(c), "default_map": c.default_map, **statements(maps[c], c)}
            for c in conventions]
    return pd.DataFrame(rows)
