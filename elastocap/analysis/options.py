"""The settings of the analysis of a trajectory (the ``analysis:`` configuration section) and their defaults:
the one source read by the measures, the analysis tables and the comparison (the schema's ``analysis`` section is
checked against it by a test). Built once, by ``AnalysisOptions.from_section``, where the section enters."""

from __future__ import annotations

from dataclasses import dataclass, fields

from elastocap.sections import SectionOptions

FINAL_VALUES = ("last_row", "equilibrium")
POWER_LAW_STAGES = ("early", "wedge", "late")

Windows = tuple[tuple[str, tuple[float, float]], ...]
"""Named windows [T0, T1] (units of tau_ve), sorted by name: immutable, read with ``dict()``."""


def _windows(mapping) -> Windows:
    return tuple((str(name), (float(w[0]), float(w[1]))) for name, w in sorted(dict(mapping).items()))


DEFAULT_FITS = _windows({"early": (1.0e-5, 1.0e-3), "wedge": (1.0e-2, 1.0e-1), "late": (0.3, 3.0)})


@dataclass(frozen=True)
class AnalysisOptions(SectionOptions):
    """How the measures of a trajectory are read (times in units of tau_ve; ``analysis.measures``,
    ``analysis.crossover``, ``analysis.power_laws``).

    * ``t_star_fraction``: t* is when Zm reaches this fraction of its final value;
    * ``t_prime_departure``: T' is where Zm departs from the rigid-sheet rise by this fraction;
    * ``plateau_exponent``: a plateau (tau_wait) is where d ln Zm / d ln T stays below this;
    * ``settled_exponent``: a run is settled when its final local exponent is below this;
    * ``exponent_smoothing``: smoothing of the local exponent (0: none);
    * ``final_value``: t*'s final Zm from the run's ``last_row`` or from the matching static ``equilibrium``;
    * ``contact_gap``: override: the tips touch where H(0) is below this (None: the run's regime labels);
    * ``t_prime_t_min``: T' is looked for after this time;
    * ``power_law_windows``: override: fixed windows of power_laws.csv stages (early, wedge, late);
    * ``fits``: fixed-window power-law fits, per named law (the fit_* columns of the measures table).
    """

    SECTION = "analysis"

    t_star_fraction: float = 0.99
    t_prime_departure: float = 0.05
    plateau_exponent: float = 0.05
    settled_exponent: float = 1.0e-3
    exponent_smoothing: float = 0.0
    final_value: str = "last_row"
    contact_gap: float | None = None
    t_prime_t_min: float = 0.0
    power_law_windows: Windows = ()
    fits: Windows = DEFAULT_FITS

    def __post_init__(self):
        if self.final_value not in FINAL_VALUES:
            raise ValueError(f"analysis.final_value must be one of {list(FINAL_VALUES)}, got {self.final_value!r}")
        unknown = sorted(set(dict(self.power_law_windows)) - set(POWER_LAW_STAGES))
        if unknown:
            raise ValueError(f"analysis.power_law_windows: unknown stages {unknown}; stages: {list(POWER_LAW_STAGES)}")

    @classmethod
    def _from_mapping(cls, section, where) -> dict:
        """An ``analysis:`` section's values (None takes the default: contact_gap None is its default; windows
        as {name: [T0, T1]})."""
        given = {k: v for k, v in section.items() if v is not None}
        for key in ("fits", "power_law_windows"):
            if key in given:
                given[key] = _windows(given[key])
        return given

    def as_dict(self) -> dict:
        """The options as the ``analysis:`` section would give them (windows as {name: [T0, T1]})."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        for key in ("fits", "power_law_windows"):
            out[key] = {name: list(w) for name, w in out[key]}
        return out


DEFAULT_ANALYSIS = AnalysisOptions()

__all__ = ["AnalysisOptions", "DEFAULT_ANALYSIS", "DEFAULT_FITS", "FINAL_VALUES", "POWER_LAW_STAGES", "Windows"]
