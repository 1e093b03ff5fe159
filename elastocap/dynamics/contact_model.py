"""The physics of contact a run is given (not a solver setting): the contact model (one of
``model.CONTACT_MODELS``) and the film thickness.

``dynamics.solver.contact`` and ``dynamics.solver.delta`` in the configuration are the cases' defaults of these
(``elastocap.config.resolve_case``); ``simulate``'s ``contact=`` and ``delta=`` take them per run. The film model
is ``contact.film_parameters``, a ``FilmParameters`` (model.md section 3).
"""

from __future__ import annotations

from dataclasses import dataclass

DEFAULT_CONTACT = "film"
"""The paper's experiments keep a liquid film between touching sheets."""
DEFAULT_DELTA = 1e-2
"""Film thickness in units of h0 (1.8 um for h0 = 0.18 mm)."""
PHYSICS_KEYS = ("contact", "delta")
"""The keys of ``dynamics.solver`` that are physics, not ``SolverOptions``."""


@dataclass(frozen=True)
class FilmParameters:
    """The film model's residual film: thickness ``delta`` (units of h0) and the ``amplitude`` A of the
    disjoining pressure ``A[(delta/H)^9 - (delta/H)^3]`` (``model.disjoining_pressure``)."""

    delta: float
    amplitude: float
