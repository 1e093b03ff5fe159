"""The settings of the studies of many runs and their defaults: the dynamic regime map and its boundary tracing
(the ``dynamics.map`` configuration section and its ``boundaries`` subsection, ``MapOptions``), the contact
threshold (``dynamics.contact_threshold``, ``ContactThresholdOptions``) and the near-threshold scaling
(``dynamics.threshold_scaling``, ``ThresholdScalingOptions``): the one source read by ``dynamic_map``,
``boundaries``, ``contact_threshold`` and ``threshold_scaling`` (the schema's sections are checked against them
by a test). Built once, by ``from_section`` (``elastocap.sections``), where the section enters."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from elastocap.dynamics.contact_model import DEFAULT_CONTACT, DEFAULT_DELTA
from elastocap.model import CONTACT_MODELS
from elastocap.dynamics.options import SolverOptions
from elastocap.grids import grid_axis, grid_points
from elastocap.params import TANNER_GAMMA
from elastocap.sections import SectionOptions

FIG4B_ASPECT = 0.0072
"""h0 / l of the paper's Fig. 4(b) sheets (the map's and the contact threshold's default)."""


def _tuples(section: dict, *keys) -> dict:
    """``section`` with the lists at ``keys`` (where present) as tuples, as the frozen options hold them."""
    return {**section, **{k: tuple(section[k]) for k in keys if k in section}}


@dataclass(frozen=True)
class Axis(SectionOptions):
    """One grid axis: ``n`` values from ``min`` to ``max``, evenly spaced in ``log`` or ``linear``."""

    SECTION = "dynamics.map.grid.E"

    min: float
    max: float
    n: int
    spacing: str = "log"

    def values(self) -> np.ndarray:
        return grid_axis(asdict(self))


@dataclass(frozen=True)
class Grid(SectionOptions):
    """The map's (E, B) grid."""

    SECTION = "dynamics.map.grid"

    E: Axis
    B: Axis

    @classmethod
    def _from_mapping(cls, section, where) -> dict:
        return {name: Axis.from_section(axis, f"{where}.{name}") for name, axis in section.items()}

    def points(self) -> tuple[np.ndarray, np.ndarray]:
        """Flattened (E, B), E varying fastest (``grids.grid_points``)."""
        return grid_points(self.as_dict())


@dataclass(frozen=True)
class BoundaryOptions(SectionOptions):
    """The map's boundaries traced (``studies.boundaries``): on every B row of the map and ``extra_B``, each
    pair of neighbouring points whose outcome differs is bisected in ln E until the bracket
    (E_above - E_below) / E_boundary is below ``rel_tol``; the rows split into ``chunks`` jobs."""

    SECTION = "dynamics.map.boundaries"

    enabled: bool = True
    rel_tol: float = 0.005
    extra_B: tuple[float, ...] = (2.0, 4.0)
    chunks: int = 8

    @classmethod
    def _from_mapping(cls, section, where) -> dict:
        return _tuples(section, "extra_B")


DEFAULT_GRID = Grid(E=Axis(min=1.0, max=300.0, n=48), B=Axis(min=1.2, max=8.0, n=32))


@dataclass(frozen=True)
class MapOptions(SectionOptions):
    """The dynamic regime map (``studies.dynamic_map``): one run to rest per point of ``grid``, with
    k = Gamma h0 / (3 E l) from ``tanner_gamma`` and ``aspect`` = h0 / l (or the fixed ``k``), the contact
    model ``contact`` with film thickness ``delta`` (physics, defaults of ``dynamics.contact_model``), at
    ``n_nodes``, ``rtol`` and steps up to ``h_max_rel`` T (the rest of the solver options from
    ``dynamics.solver``), split into ``chunks`` jobs; ``boundaries`` for the boundary tracing.

    ``h_max_rel`` = 1 lets the map's runs take the steps their error allows on the long approach to rest (the
    cases keep ``dynamics.solver``'s 0.05); their rows stay log-spaced (``row_spacing_rel``)."""

    SECTION = "dynamics.map"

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
    def _from_mapping(cls, section, where) -> dict:
        """A ``dynamics.map`` section's values (``boundaries`` may be absent, as in the map rule's params)."""
        section = dict(section)
        if "grid" in section:
            section["grid"] = Grid.from_section(section["grid"], f"{where}.grid")
        if "boundaries" in section:
            section["boundaries"] = BoundaryOptions.from_section(section["boundaries"], f"{where}.boundaries")
        return section

    def solver_options(self, solver: dict) -> SolverOptions:
        """The solver options of every map and boundary run: the ``dynamics.solver`` section with the map's
        n_nodes, rtol and h_max_rel."""
        return SolverOptions.from_section(solver, n_nodes=self.n_nodes, rtol=self.rtol, h_max_rel=self.h_max_rel)

    def as_dict(self) -> dict:
        out = asdict(self)
        out["boundaries"]["extra_B"] = list(out["boundaries"]["extra_B"])
        return out


DEFAULT_MAP = MapOptions()


@dataclass(frozen=True)
class ThresholdCheck(SectionOptions):
    """The threshold of the rows nearest each ``B`` bracketed again at ``n_nodes``, to the first bracket's
    precision (the check_status column, ``contact_threshold._check``)."""

    SECTION = "dynamics.contact_threshold.check"

    B: tuple[float, ...] = (1.2, 2.0, 8.0)
    n_nodes: int = 81

    @classmethod
    def _from_mapping(cls, section, where) -> dict:
        return _tuples(section, "B")


@dataclass(frozen=True)
class ContactThresholdOptions(SectionOptions):
    """The contact threshold E_c(B) of the sharp model (``studies.contact_threshold``): bisected in ln E on
    every B row of the map and ``extra_B`` until E_above / E_below <= 1 + ``rel_tol``, within ``E_range`` (the
    first row's bracket), each next row from the extrapolated curve times (1 + ``bracket_width``)^(-1, +1);
    Tanner with ``tanner_gamma`` and ``aspect`` = h0 / l; runs at ``n_nodes``, ``rtol`` and steps up to
    ``h_max_rel`` T (the rest of the solver options from ``dynamics.solver``); ``check`` for the second
    resolution. ``h_max_rel`` is 0.05: near the threshold the closest approach is H(0) ~ 2e-5, and longer steps
    let a time error decide whether a run touches (docs/decisions/measured-choices.md)."""

    SECTION = "dynamics.contact_threshold"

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
    def _from_mapping(cls, section, where) -> dict:
        section = _tuples(section, "extra_B", "E_range")
        if "check" in section:
            section["check"] = ThresholdCheck.from_section(section["check"], f"{where}.check")
        return section

    def solver_options(self, solver: dict) -> SolverOptions:
        """The solver options of the bisection runs: the ``dynamics.solver`` section with this n_nodes, rtol
        and h_max_rel."""
        return SolverOptions.from_section(solver, n_nodes=self.n_nodes, rtol=self.rtol, h_max_rel=self.h_max_rel)

    def as_dict(self) -> dict:
        out = asdict(self)
        for key in ("extra_B", "E_range"):
            out[key] = list(out[key])
        out["check"]["B"] = list(out["check"]["B"])
        return out


@dataclass(frozen=True)
class EpsLadder(SectionOptions):
    """|eps| from ``min`` to ``max``, ``n`` values evenly spaced in ln |eps| (``threshold_scaling.eps_ladder``)."""

    SECTION = "dynamics.threshold_scaling.eps"

    min: float = 1.0e-4
    max: float = 0.3
    n: int = 9


@dataclass(frozen=True)
class ScalingModel(SectionOptions):
    """One model of the near-threshold study: its ``name``, ``contact`` model, film thickness ``delta`` (film;
    None: not given) and the ``sides`` of its threshold run ("below", "above")."""

    SECTION = "dynamics.threshold_scaling.models"

    name: str
    contact: str
    sides: tuple[str, ...]
    delta: float | None = None

    @classmethod
    def _from_mapping(cls, section, where) -> dict:
        return _tuples(section, "sides")

    def as_dict(self) -> dict:
        out = {"name": self.name, "contact": self.contact, "sides": list(self.sides)}
        return out if self.delta is None else {**out, "delta": self.delta}


@dataclass(frozen=True)
class LawOptions(SectionOptions):
    """A plateau of the near-threshold laws (``threshold_scaling.fit_laws``): at least ``min_points`` consecutive
    eps over which the local exponent stays within ``tolerance`` of its mean (the local slope within that
    fraction, for a logarithm)."""

    SECTION = "dynamics.threshold_scaling.laws"

    tolerance: float = 0.05
    min_points: int = 4


SCALING_MODELS = (ScalingModel("sharp", "sharp", ("below", "above")),
                  ScalingModel("film_1e-2", "film", ("below", "above"), 0.01),
                  ScalingModel("film_1e-3", "film", ("below", "above"), 0.001))


@dataclass(frozen=True)
class ThresholdScalingOptions(SectionOptions):
    """The near-threshold study (``studies.threshold_scaling``): for each of ``models`` at each resolution of
    ``n_nodes``, the model's own threshold E_c at ``B`` bisected in ln E to ``threshold_rel_tol`` from
    ``E_guess`` (1 + ``bracket_width``)^(-1, +1), then one run to rest at E = E_c (1 + eps) for each eps of
    ``eps`` on each side asked for; Tanner with ``tanner_gamma`` and ``aspect`` = h0 / l, runs at ``rtol`` (the
    rest of the solver options from ``dynamics.solver``); ``laws`` for the fits."""

    SECTION = "dynamics.threshold_scaling"

    enabled: bool = True
    B: float = 2.0
    aspect: float = FIG4B_ASPECT
    tanner_gamma: float = TANNER_GAMMA
    E_guess: float = 11.85
    bracket_width: float = 0.05
    threshold_rel_tol: float = 2.0e-6
    eps: EpsLadder = field(default_factory=EpsLadder)
    n_nodes: tuple[int, ...] = (41, 81)
    rtol: float = 1.0e-6
    models: tuple[ScalingModel, ...] = SCALING_MODELS
    laws: LawOptions = field(default_factory=LawOptions)

    @classmethod
    def _from_mapping(cls, section, where) -> dict:
        section = _tuples(section, "n_nodes")
        if "eps" in section:
            section["eps"] = EpsLadder.from_section(section["eps"], f"{where}.eps")
        if "models" in section:
            section["models"] = tuple(ScalingModel.from_section(m, f"{where}.models.{i}")
                                      for i, m in enumerate(section["models"]))
        if "laws" in section:
            section["laws"] = LawOptions.from_section(section["laws"], f"{where}.laws")
        return section

    def solver_options(self, solver: dict) -> SolverOptions:
        """The solver options of the study's runs: the ``dynamics.solver`` section with this rtol (each
        resolution's n_nodes set per run)."""
        return SolverOptions.from_section(solver, rtol=self.rtol)

    def as_dict(self) -> dict:
        out = asdict(self)
        out["n_nodes"] = list(self.n_nodes)
        out["models"] = [m.as_dict() for m in self.models]
        return out


__all__ = ["Axis", "Grid", "BoundaryOptions", "MapOptions", "DEFAULT_GRID", "DEFAULT_MAP", "ThresholdCheck",
           "ContactThresholdOptions", "EpsLadder", "ScalingModel", "LawOptions", "SCALING_MODELS",
           "ThresholdScalingOptions"]
