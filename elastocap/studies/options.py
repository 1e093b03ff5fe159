"""The settings of the studies of many runs and their defaults: the dynamic regime map and its boundary tracing
(the ``dynamics.map`` configuration section and its ``boundaries`` subsection, ``MapOptions``) and the contact
threshold (``dynamics.contact_threshold``, ``ContactThresholdOptions``): the one source read by
``dynamic_map``, ``boundaries`` and ``contact_threshold`` (the schema's sections are checked against them by a
test). Built once, by ``from_section``, where the section enters."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields, replace

import numpy as np

from elastocap.dynamics.contact_model import CONTACT_MODELS, DEFAULT_CONTACT, DEFAULT_DELTA
from elastocap.dynamics.options import SolverOptions
from elastocap.grids import grid_axis, grid_points
from elastocap.params import TANNER_GAMMA

FIG4B_ASPECT = 0.0072
"""h0 / l of the paper's Fig. 4(b) sheets (the map's and the contact threshold's default)."""


def _known(cls, section, where: str) -> dict:
    """``section`` as a dict, refused with a message naming every key ``cls`` has no field for."""
    section = dict(section or {})
    unknown = sorted(set(section) - {f.name for f in fields(cls)})
    if unknown:
        raise ValueError(f"unknown keys {', '.join(f'{where}.{k}' for k in unknown)}; "
                         f"known: {sorted(f.name for f in fields(cls))}")
    return section


@dataclass(frozen=True)
class Axis:
    """One grid axis: ``n`` values from ``min`` to ``max``, evenly spaced in ``log`` or ``linear``."""

    min: float
    max: float
    n: int
    spacing: str = "log"

    def values(self) -> np.ndarray:
        return grid_axis(asdict(self))


@dataclass(frozen=True)
class Grid:
    """The map's (E, B) grid."""

    E: Axis
    B: Axis

    @classmethod
    def from_section(cls, section, where="dynamics.map.grid") -> "Grid":
        section = _known(cls, section, where)
        return cls(**{name: Axis(**_known(Axis, axis, f"{where}.{name}")) for name, axis in section.items()})

    def points(self) -> tuple[np.ndarray, np.ndarray]:
        """Flattened (E, B), E varying fastest (``grids.grid_points``)."""
        return grid_points(self.as_dict())

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class BoundaryOptions:
    """The map's boundaries traced (``studies.boundaries``): on every B row of the map and ``extra_B``, each
    pair of neighbouring points whose outcome differs is bisected in ln E until the bracket
    (E_above - E_below) / E_boundary is below ``rel_tol``; the rows split into ``chunks`` jobs."""

    enabled: bool = True
    rel_tol: float = 0.005
    extra_B: tuple[float, ...] = (2.0, 4.0)
    chunks: int = 8

    @classmethod
    def from_section(cls, section, where="dynamics.map.boundaries") -> "BoundaryOptions":
        section = _known(cls, section, where)
        if "extra_B" in section:
            section["extra_B"] = tuple(section["extra_B"])
        return cls(**section)


DEFAULT_GRID = Grid(E=Axis(min=1.0, max=300.0, n=48), B=Axis(min=1.2, max=8.0, n=32))


@dataclass(frozen=True)
class MapOptions:
    """The dynamic regime map (``studies.dynamic_map``): one run to rest per point of ``grid``, with
    k = Gamma h0 / (3 E l) from ``tanner_gamma`` and ``aspect`` = h0 / l (or the fixed ``k``), the contact
    model ``contact`` with film thickness ``delta`` (physics, defaults of ``dynamics.contact_model``), at
    ``n_nodes``, ``rtol`` and steps up to ``h_max_rel`` T (the rest of the solver options from
    ``dynamics.solver``), split into ``chunks`` jobs; ``boundaries`` for the boundary tracing.

    ``h_max_rel`` = 1 lets the map's runs take the steps their error allows on the long approach to rest (the
    cases keep ``dynamics.solver``'s 0.05); their rows stay log-spaced (``row_spacing_rel``)."""

    enabled: bool = True
    grid: Grid = DEFAULT_GRID
    aspect: float = FIG4B_ASPECT
    tanner_gamma: float = TANNER_GAMMA
    k: float | None = None
    contact: str = DEFAULT_CONTACT
    delta: float = DEFAULT_DELTA
    n_nodes: int = 41
    rtol: float = 1.0e-5
    h_max_rel: float = 1.0
    chunks: int = 16
    boundaries: BoundaryOptions = field(default_factory=BoundaryOptions)

    def __post_init__(self):
        if self.contact not in CONTACT_MODELS:
            raise ValueError(f"dynamics.map.contact must be one of {list(CONTACT_MODELS)}, got {self.contact!r}")

    @classmethod
    def from_section(cls, section, where="dynamics.map") -> "MapOptions":
        """The options of a ``dynamics.map`` section (missing keys take the defaults; ``boundaries`` may be
        absent, as in the map rule's params); an unknown key raises ``ValueError`` naming it. Options are
        returned as they are."""
        if isinstance(section, cls):
            return section
        section = _known(cls, section, where)
        if "grid" in section:
            section["grid"] = Grid.from_section(section["grid"], f"{where}.grid")
        if "boundaries" in section:
            section["boundaries"] = BoundaryOptions.from_section(section["boundaries"], f"{where}.boundaries")
        return cls(**section)

    def solver_options(self, solver: dict) -> SolverOptions:
        """The solver options of every map and boundary run: the ``dynamics.solver`` section with the map's
        n_nodes, rtol and h_max_rel."""
        return SolverOptions.from_section(solver, n_nodes=self.n_nodes, rtol=self.rtol, h_max_rel=self.h_max_rel)

    def updated(self, **changes) -> "MapOptions":
        return replace(self, **changes)

    def as_dict(self) -> dict:
        out = asdict(self)
        out["boundaries"]["extra_B"] = list(out["boundaries"]["extra_B"])
        return out


DEFAULTS = MapOptions()


@dataclass(frozen=True)
class ThresholdCheck:
    """The final bracket of the rows nearest each ``B`` run again at ``n_nodes`` (the check_status column)."""

    B: tuple[float, ...] = (1.2, 2.0, 8.0)
    n_nodes: int = 81


@dataclass(frozen=True)
class ContactThresholdOptions:
    """The contact threshold E_c(B) of the sharp model (``studies.contact_threshold``): bisected in ln E on
    every B row of the map and ``extra_B`` until E_above / E_below <= 1 + ``rel_tol``, within ``E_range`` (the
    first row's bracket), each next row from the extrapolated curve times (1 + ``bracket_width``)^(-1, +1);
    Tanner with ``tanner_gamma`` and ``aspect`` = h0 / l; runs at ``n_nodes``, ``rtol`` and steps up to
    ``h_max_rel`` T (the rest of the solver options from ``dynamics.solver``); ``check`` for the second
    resolution. ``h_max_rel`` is 0.05: near the threshold the closest approach is H(0) ~ 2e-5, and longer steps
    let a time error decide whether a run touches (docs/decisions/measured-choices.md)."""

    enabled: bool = True
    extra_B: tuple[float, ...] = (2.0, 4.0)
    aspect: float = FIG4B_ASPECT
    tanner_gamma: float = TANNER_GAMMA
    E_range: tuple[float, float] = (5.0, 40.0)
    rel_tol: float = 1.0e-3
    bracket_width: float = 5.0e-3
    n_nodes: int = 41
    rtol: float = 1.0e-6
    h_max_rel: float = 0.05
    check: ThresholdCheck = field(default_factory=ThresholdCheck)

    @classmethod
    def from_section(cls, section, where="dynamics.contact_threshold") -> "ContactThresholdOptions":
        """The options of a ``dynamics.contact_threshold`` section (missing keys take the defaults); an unknown
        key raises ``ValueError`` naming it. Options are returned as they are."""
        if isinstance(section, cls):
            return section
        section = _known(cls, section, where)
        for key in ("extra_B", "E_range"):
            if key in section:
                section[key] = tuple(section[key])
        if "check" in section:
            check = _known(ThresholdCheck, section["check"], f"{where}.check")
            if "B" in check:
                check["B"] = tuple(check["B"])
            section["check"] = ThresholdCheck(**check)
        return cls(**section)

    def solver_options(self, solver: dict) -> SolverOptions:
        """The solver options of the bisection runs: the ``dynamics.solver`` section with this n_nodes, rtol
        and h_max_rel."""
        return SolverOptions.from_section(solver, n_nodes=self.n_nodes, rtol=self.rtol, h_max_rel=self.h_max_rel)

    def updated(self, **changes) -> "ContactThresholdOptions":
        return replace(self, **changes)

    def as_dict(self) -> dict:
        out = asdict(self)
        for key in ("extra_B", "E_range"):
            out[key] = list(out[key])
        out["check"]["B"] = list(out["check"]["B"])
        return out


__all__ = ["Axis", "Grid", "BoundaryOptions", "MapOptions", "DEFAULT_GRID", "DEFAULTS", "ThresholdCheck",
           "ContactThresholdOptions"]
