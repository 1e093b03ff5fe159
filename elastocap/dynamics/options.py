"""The dynamic solver's settings and their defaults: the one source read by ``simulate``, the CLI and the
workflow (``dynamics.solver`` in the configuration schema, less its physics keys, is checked against it by a
test). The contact model and the film thickness are physics (``contact_model``), not options."""

from __future__ import annotations

from dataclasses import dataclass

from elastocap.dynamics.contact_model import PHYSICS_KEYS
from elastocap.sections import SectionOptions


@dataclass(frozen=True)
class SolverOptions(SectionOptions):
    """Numerical settings of one dynamic run (units: T in tau_ve, Zm in l).

    * ``n_nodes``: nodes on the wet region (tip-graded, ``layout.tip_graded_nodes``); odd counts nest when
      halved (41, 81, 161);
    * ``rtol``: local error tolerance of the variable-order BDF stepper on the gap and the meniscus position;
    * ``t_end``: a safety bound; a run normally stops at rest (``steady_tol``);
    * ``zm0``: initial meniscus height; None: ``simulate.start_height`` (the paper's 0.001 where the early-time
      profile fits, lower for large E);
    * ``steady_tol``: at rest when T |dZm/dT| < steady_tol at every step while T doubles (Zm would move less
      than steady_tol per e-fold of time; a slow plateau does not stop the run);
    * ``max_steps``: step budget over the whole run;
    * ``max_cpu_s``: CPU budget of the whole run in seconds (status ``max_cpu``);
    * ``max_switches``: regime switches after which the run stops as ``chattering``;
    * ``h_max_rel``: largest step as a fraction of T;
    * ``row_spacing_rel``: largest gap between trajectory rows as a fraction of T: inside a longer step rows
      come from the stepper's interpolant at the times ``(1 + row_spacing_rel)^j`` (``source = "interpolated"``),
      so the rows are log-spaced whatever the steps;
    * ``profiles_per_decade``: sheet profiles recorded per decade of T (and at every event and the end);
    * ``film_contact_factor``: film states count as touching where H <= this times delta (their regime labels,
      ``contact.film_regime``);
    * ``atol_rel``: the stepper's absolute error tolerance as a fraction of ``rtol`` (``atol = atol_rel rtol``);
    * ``max_order``: highest order of the variable-order BDF stepper (``numerics.bdf.VariableOrderBDF``; 2 is plain
      BDF2, 5 the highest it has);
    * ``newton_tol``: a Newton iterate is accepted when every row's residual is below this relative to the sum
      of the magnitudes of that row's terms;
    * ``stop_at_contact``: end the run at the first contact of the sheets (a sharp run's switch to II or III, a
      film run's label II or III) with status ``contact_reached``: what the contact threshold needs, and no
      more.
    """

    SECTION = "dynamics.solver"

    n_nodes: int = 81
    rtol: float = 1e-6
    t_end: float = 1e15
    zm0: float | None = None
    steady_tol: float = 1e-6
    max_steps: int = 200000
    max_cpu_s: float = 600.0
    max_switches: int = 40
    h_max_rel: float = 0.05
    row_spacing_rel: float = 0.05
    profiles_per_decade: int = 4
    film_contact_factor: float = 1.5
    atol_rel: float = 1e-3
    max_order: int = 5
    newton_tol: float = 1e-10
    stop_at_contact: bool = False

    @property
    def atol(self) -> float:
        """The stepper's absolute error tolerance, ``atol_rel rtol``."""
        return self.atol_rel * self.rtol

    @classmethod
    def from_section(cls, section=None, where=None, **overrides) -> "SolverOptions":
        """The options of a ``dynamics.solver`` section (its physics keys, ``contact_model.PHYSICS_KEYS``,
        left out) with ``overrides`` in place of its values, built in one step; an unknown key is refused
        (``sections.known_keys``)."""
        if isinstance(section, cls) and not overrides:
            return section
        section = section.as_dict() if isinstance(section, cls) else dict(section or {})
        settings = {k: v for k, v in section.items() if k not in PHYSICS_KEYS}
        return super().from_section({**settings, **overrides}, where)


DEFAULT_SOLVER = SolverOptions()

from elastocap.inputs import DYNAMICS as _DYNAMICS  # noqa: E402

NODE_COUNTS = (int(_DYNAMICS["n_nodes"].lo), int(_DYNAMICS["n_nodes"].hi))
"""The node counts on the wet region that every dynamic run accepts: the CLI's ``simulate --n-nodes`` and each
``n_nodes`` of the configuration's dynamic sections (tested against the schema)."""
