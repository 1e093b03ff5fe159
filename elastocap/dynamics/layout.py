"""Where each unknown of the discretised dynamic problem lives, and the grid it lives on.

The wet region ``Zc <= Z <= Zm`` (``Zc = 0`` outside regime III) is mapped to ``0 <= S <= 1`` by
``Z = Zc + (Zm - Zc) S`` (the paper's ``S = Z/Zm``, section 4). Every node carries five unknowns, in this
order: the gap ``H``, its ``slope`` ``H_Z``, the ``moment`` ``H_ZZ``, the ``shear`` ``H_ZZZ`` and the liquid
``pressure`` ``P`` (``FIELDS``). After the nodes come the global unknowns (``GLOBALS``): ``zm``, ``theta_sq``
(the square of the dynamic contact angle, so that Tanner's law stays regular as ``theta_d -> 0``) and, in
regime III only, ``zc``. Node-major order keeps the Newton matrix banded apart from these last columns.

Nodes are graded towards ``S = 0`` (``tip_graded_nodes``): see its docstring for the error analysis behind it.
This module is the only place that knows the layout; everything else asks it for indices (the compiled Newton
iterations too: ``native.c_header`` writes these names and positions as C macros).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from elastocap.model import REGIMES

FIELDS = ("H", "slope", "moment", "shear", "pressure")
"""The unknowns of every node, in their order within the node."""
N_FIELDS = len(FIELDS)
GLOBALS = ("zm", "theta_sq", "zc")
"""The global unknowns after the nodes, in their order (``zc`` in regime III only)."""
KINDS = FIELDS + GLOBALS
"""The kinds of unknown: each node field, then each global. ``StateLayout.kinds`` gives every unknown's."""


def tip_graded_nodes(n_nodes: int) -> np.ndarray:
    """Nodes S_i = s(i/N) with s(x) = x^3 (3 - 2x): spacing 3/N^3 at the tip, 1/N at the meniscus.

    Why: when the tips approach contact (gap ``a = H(0) -> 0`` with slope ``b = H'(0)``) the liquid squeezed
    out of the neck sets a lubrication force ~ (dH(0)/dT / b^3) ln(b l / a): the approach slows down
    logarithmically, and a grid of spacing ``dZ`` cuts that logarithm off at ``a ~ b dZ``. On a uniform grid
    this made the contact time converge at order 0.8 in the nodes (E = 12.5, B = 2: T = 0.10195 / 0.10509 /
    0.10694 / 0.10801 at 41 / 81 / 161 / 321 nodes). With the tip spacing O(N^-3) the cut-off error is below
    the O(N^-2) error of the rest of the scheme, and the observed order is 2 (README, tests). The map is
    smooth with s'(1) = 1, so the meniscus keeps the resolution of a uniform grid; the spacing is at most
    1.69/N (at x = 3/4).
    """
    if n_nodes < 3:
        raise ValueError(f"need at least 3 nodes, got {n_nodes}")
    x = np.linspace(0.0, 1.0, n_nodes)
    S = x**3 * (3.0 - 2.0 * x)
    S[-1] = 1.0
    return S


@dataclass(frozen=True)
class State:
    """The unknowns of one state vector, by name (arrays over the nodes; floats for the globals)."""

    H: np.ndarray
    slope: np.ndarray
    moment: np.ndarray
    shear: np.ndarray
    pressure: np.ndarray
    zm: float
    zc: float
    theta_sq: float
    Z: np.ndarray

    @property
    def theta_d(self) -> float:
        """The dynamic contact angle (theta_sq < 0 stands for a receding meniscus, theta_d = 0)."""
        return float(np.sqrt(max(self.theta_sq, 0.0)))


class StateLayout:
    """Index map of the state vector for ``n_nodes`` nodes in one regime (module docstring)."""

    def __init__(self, n_nodes: int, regime: str = "I"):
        if regime not in REGIMES:
            raise ValueError(f"unknown regime {regime!r}")
        self.n_nodes = int(n_nodes)
        self.N = self.n_nodes - 1
        self.regime = regime
        self.S = tip_graded_nodes(self.n_nodes)
        self.dS = np.diff(self.S)
        self.S.flags.writeable = self.dS.flags.writeable = False
        n_node_unknowns = N_FIELDS * self.n_nodes
        self.global_names = GLOBALS if regime == "III" else GLOBALS[:-1]
        self.izm, self.itheta = (n_node_unknowns + GLOBALS.index(name) for name in ("zm", "theta_sq"))
        self.izc = n_node_unknowns + GLOBALS.index("zc") if regime == "III" else None
        self.size = n_node_unknowns + len(self.global_names)
        self.globals = [n_node_unknowns + GLOBALS.index(name) for name in self.global_names]

    def field(self, name: str) -> slice:
        """Slice of ``name`` (one of FIELDS) over all nodes."""
        return slice(FIELDS.index(name), self.izm, N_FIELDS)

    def index(self, node, name: str):
        """Index (or array of indices) of ``name`` at ``node``."""
        return N_FIELDS * np.asarray(node) + FIELDS.index(name)

    def kinds(self) -> np.ndarray:
        """The index in ``KINDS`` of every unknown."""
        out = np.empty(self.size, dtype=np.int64)
        out[: self.izm] = np.tile(np.arange(N_FIELDS), self.n_nodes)
        out[self.globals] = [KINDS.index(name) for name in self.global_names]
        return out

    def error_mask(self) -> np.ndarray:
        """Unknowns in the local error norm: the gap at every node, Zm and Zc (the rest are algebraic)."""
        mask = np.zeros(self.size, bool)
        mask[self.field("H")] = True
        mask[self.izm] = True
        if self.izc is not None:
            mask[self.izc] = True
        return mask

    def error_groups(self) -> list[np.ndarray]:
        """The unknowns of ``error_mask`` in groups whose local errors are judged separately (the RMS over a group,
        the largest over the groups): the gap at the nodes, Zm, and Zc. Zm alone is its own group, so that its
        error is not diluted by the many nodal gaps."""
        groups = [np.arange(self.size)[self.field("H")], np.array([self.izm])]
        if self.izc is not None:
            groups.append(np.array([self.izc]))
        return groups

    def unpack(self, y) -> State:
        """The unknowns by name (the node fields are views into ``y``)."""
        nodes = y[: self.izm].reshape(self.n_nodes, N_FIELDS)
        zm = float(y[self.izm])
        zc = float(y[self.izc]) if self.izc is not None else 0.0
        return State(nodes[:, 0], nodes[:, 1], nodes[:, 2], nodes[:, 3], nodes[:, 4], zm=zm, zc=zc,
                     theta_sq=float(y[self.itheta]), Z=zc + (zm - zc) * self.S)

    def empty(self) -> np.ndarray:
        return np.zeros(self.size)

    def transfer(self, y, other: "StateLayout") -> np.ndarray:
        """``y`` (laid out by ``self``) in the layout ``other`` (same nodes; Zc = 0 where it appears)."""
        if other.n_nodes != self.n_nodes:
            raise ValueError("layouts with different nodes")
        out = other.empty()
        out[: self.izm] = y[: self.izm]
        out[other.izm] = y[self.izm]
        out[other.itheta] = y[self.itheta]
        if other.izc is not None:
            out[other.izc] = y[self.izc] if self.izc is not None else 0.0
        return out
