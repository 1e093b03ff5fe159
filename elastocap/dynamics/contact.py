"""Regime logic of the sharp model and the parameters of the film model (model.md section 3, Table 1).

Sharp model transitions (each one an event located in time by the stepper):

* I -> II   when the tip gap ``H(0)`` reaches 0 (the tips touch);
* II -> I   when the tip contact force ``H'''(0)`` would turn tensile (crosses 0 downwards);
* II -> III when the tip slope ``H'(0)`` reaches 0 (the sheets start to coalesce, ``Zc = 0``);
* III -> II when the contact length ``Zc`` returns to 0;
* any regime stops with status "interior_contact" when the gap falls to ``INTERIOR_CONTACT_GAP`` at a node
  above the lower end
  while the end is open (the sheets touch at an interior point: a contact topology outside I/II/III, which
  the film model covers);
* III stops with a failure status if the edge force ``H'''(Zc^+)`` turns tensile (peeling at a
  non-smooth edge is outside the model as stated).

At each switch the state is continuous: at I -> II both ``H(0) = 0`` and ``H'''(0) = 0`` hold, at II -> I
the same, at II -> III ``H(0) = H'(0) = H''(0) = 0`` with ``Zc = 0``. The meniscus reaching the clamp
(``Zm -> 1``) is the event "filled".

Blocked reopening: in the sharp model the mobility H^3 vanishes at touching tips, so after II -> I no
liquid can enter to open the gap and the tips close again at once (H(0) turns negative in the first step).
The tension is then carried by the suction of the sealed liquid near the tip: the run records the event
"II->I blocked" and stays in II with a tensile tip force. The film model is the physically consistent
alternative (liquid seeps through the film and the tips can separate).

Film model: one formulation on ``[0, Zm]`` with the regime-I end conditions; the plate carries the liquid
pressure plus the disjoining pressure ``Pi(H)`` of ``elastocap.model.disjoining_pressure`` with amplitude
``E`` unless stated (the capillary pressure scale ``E / H``, with ``H ~ 1``).
"""

from __future__ import annotations

import numpy as np

from elastocap.dynamics.problem import ElastocapillaryProblem, IH, ITH, IV
from elastocap.dynamics.stepper import Event

FILL_LEVEL = 1.0 - 1e-4
INTERIOR_CONTACT_GAP = 1e-4
"""A gap this small above open tips counts as an interior contact: the approach there is singular in time
(the step size collapses below 1e-14 before H reaches 0 at E = 300, B = 5)."""


def film_parameters(E, delta, amplitude):
    if delta is None or not (delta > 0):
        raise ValueError("contact='film' needs a film thickness delta > 0")
    return float(delta), float(E if amplitude is None else amplitude)


def tip_force(problem: ElastocapillaryProblem, y):
    """H'''(0) in II, the edge shear H'''(Zc+) in III, 0 in I (the tips are force free)."""
    if problem.regime == "I":
        return 0.0
    return float(y[5 * 0 + IV])


def regime_events(problem: ElastocapillaryProblem, reopen=True):
    """Events that end the current regime: list of (Event, next regime or terminal status).

    ``reopen=False`` drops II -> I: used after a reopening was blocked (see ``simulate``).
    """
    fill = (Event(lambda t, y: FILL_LEVEL - y[problem.izm], direction=-1, name="filled", tol=1e-12), "filled")
    if problem.film is not None:
        return [fill]
    interior = (Event(lambda t, y: float(np.min(y[IH + 5: problem.izm: 5])) - INTERIOR_CONTACT_GAP,
                      direction=-1, name="interior_contact", tol=1e-13), "interior_contact")
    if problem.regime == "I":
        return [(Event(lambda t, y: y[IH], direction=-1, name="I->II", tol=1e-13), "II"), interior, fill]
    if problem.regime == "II":
        opening = [(Event(lambda t, y: y[IV], direction=-1, name="II->I", tol=1e-11), "I")] if reopen else []
        return opening + [(Event(lambda t, y: y[ITH], direction=-1, name="II->III", tol=1e-13), "III"),
                          interior, fill]
    return [(Event(lambda t, y: y[problem.izc], direction=-1, name="III->II", tol=1e-13), "II"),
            (Event(lambda t, y: y[IV], direction=-1, name="III:tensile_edge", tol=1e-11), "tensile_edge"),
            interior, fill]


def switch_state(old: ElastocapillaryProblem, new: ElastocapillaryProblem, y):
    """Carry a state across a regime change (nodes keep their S positions; Zc appears/disappears at 0)."""
    out = np.zeros(new.nvar)
    out[: old.izm] = y[: old.izm]
    out[new.izm] = y[old.izm]
    out[new.isq] = y[old.isq]
    if new.izc is not None:
        out[new.izc] = y[old.izc] if old.izc is not None else 0.0
    if new.regime in ("II", "III"):
        out[IH] = 0.0
    if new.regime == "III":
        out[ITH] = 0.0
    if new.regime == "I" and old.regime == "II":
        out[IV] = 0.0
    return out
