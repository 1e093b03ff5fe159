"""The one vocabulary of how a dynamic run ends, used by the solver, the CLI, the workflow and the analysis."""

from __future__ import annotations

from enum import Enum


class RunStatus(str, Enum):
    """How a run ended. ``is_success``: an end state of the model (or the end time asked for), not a stop the
    model or the solver could not get past."""

    EQUILIBRIUM = "equilibrium"
    FILLED = "filled"
    T_END = "t_end"
    STALLED_SEALED = "stalled_sealed"
    INTERIOR_CONTACT = "interior_contact"
    MENISCUS_CLOSED = "meniscus_closed"
    EDGE_RELEASED = "edge_released"
    CHATTERING = "chattering"
    MAX_STEPS = "max_steps"
    MAX_CPU = "max_cpu"
    NEWTON_FAILED = "newton_failed"
    STEP_TOO_SMALL = "step_too_small"
    EVENT_LOCATION_FAILED = "event_location_failed"
    INITIALISATION_FAILED = "initialisation_failed"
    INTERRUPTED = "interrupted"
    CONTACT_REACHED = "contact_reached"

    @property
    def is_success(self) -> bool:
        return self in _SUCCESS

    @property
    def description(self) -> str:
        return _DESCRIPTIONS[self]

    def __str__(self) -> str:
        return self.value


_SUCCESS = {RunStatus.EQUILIBRIUM, RunStatus.FILLED, RunStatus.STALLED_SEALED}

_DESCRIPTIONS = {
    RunStatus.EQUILIBRIUM: "a static equilibrium of the run's model, verified (rest.check_rest), with liquid "
                           "free to enter (regime I or the film model)",
    RunStatus.FILLED: "the liquid reached the clamp",
    RunStatus.T_END: "reached t_end (a safety bound) before a verified equilibrium",
    RunStatus.STALLED_SEALED: "a verified static state of the sealed sharp model (II or III): no liquid can enter, "
                              "so this is the trapped liquid's equilibrium, not the bath-connected statics",
    RunStatus.INTERIOR_CONTACT: "the sheets closed to the contact gap above open tips: a contact topology "
                                "outside I/II/III (the film model covers it)",
    RunStatus.MENISCUS_CLOSED: "the sharp model's gap at the meniscus closed to the contact gap: the Laplace "
                               "pressure E/H(Zm) diverges there (the film model carries this through)",
    RunStatus.EDGE_RELEASED: "the edge force of the coalesced zone (III) reached zero with Zc > 0: the sharp "
                             "model has no peeling front (the film model covers it)",
    RunStatus.CHATTERING: "regime switches accumulated (close, reopen, close, ...): the sharp model is "
                          "ill-posed here",
    RunStatus.MAX_STEPS: "the step budget ran out",
    RunStatus.MAX_CPU: "the CPU budget ran out",
    RunStatus.NEWTON_FAILED: "Newton's method did not converge down to the smallest step",
    RunStatus.STEP_TOO_SMALL: "the error test failed down to the smallest step",
    RunStatus.EVENT_LOCATION_FAILED: "an event could not be located in time",
    RunStatus.INITIALISATION_FAILED: "no consistent initial state",
    RunStatus.INTERRUPTED: "stopped on request (Ctrl-C or SIGTERM on the command line, or the caller's monitor)",
    RunStatus.CONTACT_REACHED: "the sheets touched, and the run stopped there as asked (stop_at_contact: the "
                               "contact threshold needs the first contact only)",
}

SUCCESS = tuple(s.value for s in RunStatus if s.is_success)
