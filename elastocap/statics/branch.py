"""A static equilibrium branch: the one record the statics share, its table and JSON columns, and the names
of regime combinations.

A branch is one admissible equilibrium at one (E, B) point (model.md section 2). The exact enumeration
(:mod:`elastocap.statics.exact`) and the collocation-only search (:mod:`elastocap.statics.search`) both
return :class:`Branches`; the grid (:mod:`elastocap.statics.grid`) writes it, with its verification, as
``results/statics/equilibria.parquet`` (``EQUILIBRIA_COLUMNS``), and the CLI prints ``JSON_FIELDS``.

Regimes are ordered I, II, III, filled (``REGIME_ORDER``): branches within a point are sorted by it, then by
zm, and the regimes of a point's branches joined by "+" in that order name its combination ("I+II" is I/II
coexistence, "II+II" two regime-II branches, "none" no branch), as in regime_map.parquet's ``combination``.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from ..model import FILLED, REGIMES

REGIME_ORDER = REGIMES + (FILLED,)

# results/statics/equilibria.parquet: the record's columns (without shape_regime), then the verification's.
RECORD_COLUMNS = ("point", "E", "B", "regime", "zm", "zc", "h_tip", "stable", "tip_force", "slope_tip",
                  "dR_ds", "residual")
VERIFICATION_COLUMNS = ("residual_collocation", "dzm", "dzc", "method", "status")
EQUILIBRIA_COLUMNS = RECORD_COLUMNS + VERIFICATION_COLUMNS
# `elastocap equilibria --json`: one object per branch with these keys, in this order.
JSON_FIELDS = ("regime", "zm", "zc", "h_tip", "tip_force", "slope_tip", "stable", "residual", "method", "status")


def regime_rank(regime) -> np.ndarray:
    """Position of each regime name in REGIME_ORDER (vectorised)."""
    names = np.array(REGIME_ORDER)
    order = np.argsort(names)
    regime = np.atleast_1d(np.asarray(regime).astype(str))
    idx = np.minimum(np.searchsorted(names[order], regime), len(names) - 1)
    if np.any(names[order][idx] != regime):
        raise ValueError(f"unknown regime among {sorted(set(regime.tolist()) - set(REGIME_ORDER))}")
    return order[idx].astype(np.int64)


def combination(regimes) -> str:
    """The combination label of one point's branch regimes: "I+II", "II+II", "filled", or "none"."""
    names = sorted((str(r) for r in regimes), key=REGIME_ORDER.index)
    return "+".join(names) if names else "none"


def combinations(point, regime, n) -> np.ndarray:
    """The combination label of each of the points 0..n-1, given the point index and regime of every branch."""
    per_point = [[] for _ in range(n)]
    for i, r in zip(np.asarray(point).tolist(), np.asarray(regime).tolist()):
        per_point[i].append(r)
    return np.array([combination(r) for r in per_point], dtype=object)


def per_point(n, point, regime, stable) -> dict:
    """has_I, has_II, has_III, filled (bool) and n_branches, n_stable (int) of each of the points 0..n-1."""
    point, regime = np.asarray(point), np.asarray(regime)
    out = {f"has_{r}": np.bincount(point[regime == r], minlength=n) > 0 for r in REGIMES}
    out["filled"] = np.bincount(point[regime == FILLED], minlength=n) > 0
    out["n_branches"] = np.bincount(point, minlength=n)
    out["n_stable"] = np.bincount(point[np.asarray(stable, dtype=bool)], minlength=n)
    return out


@dataclass
class Branches:
    """One entry per admissible equilibrium branch (flat arrays of equal length).

    point indexes the (E, B) inputs; regime is "I", "II", "III" or "filled" (shape_regime then says which
    regime's shape fills the sheet; otherwise it equals regime); zm is the meniscus height; zc the top of
    the coalesced zone (0 except in III); h_tip = H(0) in I (0 otherwise); tip_force is H'''(0) in II, the
    edge force H'''(Zc+) in III, 0 in I (positive = compressive); slope_tip = H'(0) in II (0 otherwise);
    dR_ds the stability slope and stable its verdict (NaN and None where a method does not compute them);
    residual the method's own residual (exact: |1 - B zm H(zm)| from the closed-form profile, for filled
    branches the clamp residual |H(1) - 1|; collocation: its scaled residual).
    """

    point: np.ndarray
    E: np.ndarray
    B: np.ndarray
    regime: np.ndarray
    zm: np.ndarray
    zc: np.ndarray
    h_tip: np.ndarray
    tip_force: np.ndarray
    slope_tip: np.ndarray
    dR_ds: np.ndarray
    stable: np.ndarray
    residual: np.ndarray
    shape_regime: np.ndarray

    @classmethod
    def of(cls, E, B, point, regime, *, zm, dR_ds, stable, residual, zc=None, h_tip=None, tip_force=None,
           slope_tip=None, shape_regime=None) -> Branches:
        """Branches of one regime at the points ``point`` of the inputs (E, B); a field not given is 0."""
        n = len(point)
        given = lambda v: np.zeros(n) if v is None else v  # noqa: E731
        return cls(point=np.asarray(point).astype(np.int64), E=E[point], B=B[point],
                   regime=np.full(n, regime, dtype="<U6"), zm=zm, zc=given(zc), h_tip=given(h_tip),
                   tip_force=given(tip_force), slope_tip=given(slope_tip), dR_ds=dR_ds,
                   stable=stable if stable.dtype == object else np.asarray(stable, bool), residual=residual,
                   shape_regime=np.full(n, shape_regime or regime, dtype="<U6"))

    def __len__(self):
        return len(self.point)

    def take(self, idx) -> Branches:
        return Branches(**{f.name: getattr(self, f.name)[idx] for f in fields(self)})

    @staticmethod
    def concatenate(parts) -> Branches:
        return Branches(**{f.name: np.concatenate([getattr(p, f.name) for p in parts])
                           for f in fields(Branches)})

    def sorted(self) -> Branches:
        """Sorted by point, then regime (REGIME_ORDER), then zm."""
        return self.take(np.lexsort((self.zm, regime_rank(self.regime), self.point)))

    def as_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def per_point(self, n) -> dict:
        """Per point 0..n-1: has_I, has_II, has_III, filled, n_branches, n_stable (see :func:`per_point`)."""
        return per_point(n, self.point, self.regime, self.stable)
