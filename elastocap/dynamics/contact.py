"""Contact: the regime switches of the sharp model, and the regime labels of the film model.

Sharp model (model.md section 3, Table 1). Each transition is an event located in time, after which the run
continues in the next regime from the same state:

* I -> II   when the tip gap ``H(0)`` reaches 0;
* II -> I   when the contact reaction ``H'''(0)`` (the multiplier of ``H(0) = 0``) reaches 0 from above:
  after it the bath pressure and the flux through the tips apply again;
* II -> III when the tip slope ``H'(0)`` reaches 0 (the sheets become tangent and start to coalesce);
* III -> II when the coalesced length ``Zc`` returns to 0.

Terminal events: the edge force ``H'''(Zc+)`` of III reaching 0 while ``Zc > 0`` (``edge_released``: a peeling
front is outside the model), a gap closing to ``INTERIOR_CONTACT_GAP`` at an interior minimum of ``H``
(``interior_contact``: the topology "touching above open tips" is outside I/II/III), and the meniscus at the
clamp (``filled``).

Interior minima are the minima of the cubic Hermite interpolant of (H, H') on intervals whose slope changes
sign from - to +, the first interval (at the tip or at the contact edge) excluded: a local minimum of the
smooth solution, located to O(dZ^4), so that the event does not depend on where the nodes fall.

Each event of ``regime_events`` carries its outcome: a ``NextRegime`` (the run switches and goes on) or a
terminal ``RunStatus`` (the run stops).

Film model: one formulation, no switching; its states get the sharp labels (``film_regime``) so that regimes,
events and figures mean the same thing for both models. ``FilmLabels`` gives the label of a state and the event
functions whose zeros are the label changes (records, not restarts).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from elastocap.dynamics.contact_model import FilmParameters
from elastocap.dynamics.layout import State
from elastocap.dynamics.problem import ElastocapillaryProblem
from elastocap.dynamics.status import RunStatus
from elastocap.numerics.ivp import Event

FILL_LEVEL = 1.0 - 1e-4
INTERIOR_CONTACT_GAP = 1e-4
"""A gap this small at an interior minimum counts as an interior contact. The squeeze film there slows the
approach without bound (the time to close a smooth minimum diverges), so a gap, not H = 0, marks it."""



class RegimeLabel(NamedTuple):
    """The regime label of a state (the sharp model's regime; a film state's sharp label, ``film_regime``) and
    its contact length ``zc``."""

    regime: str
    zc: float


@dataclass(frozen=True)
class NextRegime:
    """Outcome of a regime event that switches the sharp model to ``regime`` ("I", "II" or "III")."""

    regime: str


def film_parameters(E, delta, amplitude) -> FilmParameters:
    """The ``FilmParameters`` of a film run; the amplitude defaults to E (the capillary pressure scale)."""
    if delta is None or not (delta > 0):
        raise ValueError("contact='film' needs a film thickness delta > 0")
    return FilmParameters(float(delta), float(E if amplitude is None else amplitude))


def interior_minimum(state: State) -> float:
    """Smallest interior local minimum of H (module docstring); 1.0 when there is none."""
    H, slope, Z = state.H, state.slope, state.Z
    i = np.flatnonzero((slope[1:-1] < 0) & (slope[2:] >= 0)) + 1
    if i.size == 0:
        return 1.0
    d = Z[i + 1] - Z[i]
    H0, H1, s0, s1 = H[i], H[i + 1], d * slope[i], d * slope[i + 1]
    a = s0 + s1 - 2.0 * (H1 - H0)
    b = 3.0 * (H1 - H0) - 2.0 * s0 - s1
    # p'(x) = 3a x^2 + 2b x + s0 = 0 with p'' = 6a x + 2b > 0, on [0, 1]
    disc = np.maximum(b * b - 3.0 * a * s0, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.where(np.abs(a) > 1e-14 * (np.abs(b) + np.abs(s0)), (-b + np.sqrt(disc)) / (3.0 * a), -s0 / (2.0 * b))
    x = np.clip(np.nan_to_num(x, nan=0.0), 0.0, 1.0)
    p = a * x**3 + b * x**2 + s0 * x + H0
    return float(min(p.min(), H0.min(), H1.min()))


def reaction(problem: ElastocapillaryProblem, y) -> float:
    """Contact force: the tip reaction H'''(0) in II, the edge force H'''(Zc+) in III, 0 in I; for the film
    the total disjoining force int Pi(H) dZ over the wet region (positive: pushing the sheets apart)."""
    if problem.film is not None:
        return float(problem.diagnostics(y, None)[3])
    return 0.0 if problem.regime == "I" else float(y[problem.layout.index(0, "shear")])


def regime_events(problem: ElastocapillaryProblem):
    """Events that end the current regime: list of (Event, outcome), the outcome a ``NextRegime`` or a terminal
    ``RunStatus``."""
    lay = problem.layout
    fill = (Event(lambda t, y: FILL_LEVEL - y[lay.izm], direction=-1, name="filled"), RunStatus.FILLED)
    if problem.film is not None:
        return [fill]
    HN = lay.index(lay.N, "H")
    meniscus = (Event(lambda t, y: y[HN] - INTERIOR_CONTACT_GAP, direction=-1, name="meniscus_closed", tol=1e-13),
                RunStatus.MENISCUS_CLOSED)
    interior = (Event(lambda t, y: interior_minimum(lay.unpack(y)) - INTERIOR_CONTACT_GAP, direction=-1,
                      name="interior_contact", tol=1e-13), RunStatus.INTERIOR_CONTACT)
    H0, slope0, shear0 = lay.index(0, "H"), lay.index(0, "slope"), lay.index(0, "shear")
    if problem.regime == "I":
        events = [(Event(lambda t, y: y[H0], direction=-1, name="I->II", tol=1e-13), NextRegime("II"))]
    elif problem.regime == "II":
        events = [(Event(lambda t, y: y[shear0], direction=-1, name="II->I", tol=1e-11), NextRegime("I")),
                  (Event(lambda t, y: y[slope0], direction=-1, name="II->III", tol=1e-13), NextRegime("III"))]
    else:
        events = [(Event(lambda t, y: y[lay.izc], direction=-1, name="III->II", tol=1e-13), NextRegime("II")),
                  (Event(lambda t, y: y[shear0], direction=-1, name="edge_released", tol=1e-11),
                   RunStatus.EDGE_RELEASED)]
    return events + [interior, meniscus, fill]


def switch_state(old: ElastocapillaryProblem, new: ElastocapillaryProblem, y):
    """Carry a state across a regime change (nodes keep their S positions; Zc appears/disappears at 0).

    The quantity whose zero fired the event is set to its value exactly; the bath pressure returns with
    II -> I. The stepper restarts with BDF1 and solves the algebraic rows in its first step.
    """
    lay = new.layout
    out = old.layout.transfer(y, lay)
    if new.regime in ("II", "III"):
        out[lay.index(0, "H")] = 0.0
    if new.regime == "III":
        out[lay.index(0, "slope")] = 0.0
    if new.regime == "I":
        out[lay.index(0, "shear")] = 0.0
        out[lay.index(0, "pressure")] = 0.0
    return out


def film_regime(state: State, delta: float, factor: float):
    """Sharp-model label of a film state, and its contact length: ("I" | "II" | "III", zc).

    The sheets touch where H <= factor * delta. Open tips (H(0) above that) are I. Touching tips are II when the
    gap rises from the tip like a wedge and III when the sheets lie flat on the film over a zone [0, zc]: the
    mean slope over the zone, (factor delta - H(0)) / zc, is then below half the slope at its edge (a wedge
    gives a ratio of 1; a flat zone with the cubic rise of a coalesced edge gives a ratio that falls like
    (delta / zc^3)^(1/3)). zc is where H first exceeds factor * delta (linear between nodes).
    """
    label, zc, _ = film_zone(state, delta, factor)
    return RegimeLabel(label, zc)


def contact_length(state: State, delta: float, factor: float) -> float:
    """Where H first exceeds ``factor * delta`` (linear between nodes): the length of the zone in film contact
    (0 with open tips, the whole wet region if it all touches)."""
    gap = factor * delta
    H, Z = state.H, state.Z
    if H[0] > gap:
        return 0.0
    i = int(np.argmax(H > gap))
    if not H[i] > gap:
        return float(Z[-1])
    return float(Z[i - 1] + (gap - H[i - 1]) * (Z[i] - Z[i - 1]) / (H[i] - H[i - 1]))


def film_zone(state: State, delta: float, factor: float):
    """``film_regime``'s (label, zc) and the zone criterion as a continuous value whose zero is the II/III
    label change: (mean - edge/2) / (|mean| + |edge|) of the slopes above, negative in III (1 with open tips,
    -1 when the whole wet region touches)."""
    gap = factor * delta
    H, Z, slope = state.H, state.Z, state.slope
    if H[0] > gap:
        return "I", 0.0, 1.0
    zc = contact_length(state, delta, factor)
    if not np.any(H > gap):
        return "III", zc, -1.0
    edge_slope = float(np.interp(zc, Z, slope))
    mean_slope = (gap - H[0]) / max(zc - float(Z[0]), 1e-300)
    zone = (mean_slope - 0.5 * edge_slope) / max(abs(mean_slope) + abs(edge_slope), 1e-300)
    if mean_slope < 0.5 * edge_slope:
        return "III", zc, zone
    return "II", 0.0, zone


class FilmLabels:
    """The film label (``film_zone``) of a state and the zeros at which it can change: the tip reaching or
    leaving the film, and the zone criterion between a wedge (II) and a flat zone (III). The last state asked
    about is remembered (by identity), so that the events and the recorded row of one step share one pass."""

    def __init__(self, problem: ElastocapillaryProblem, delta, factor):
        self.layout, self.delta, self.factor = problem.layout, delta, factor
        self.gap = factor * delta
        self._tip = problem.layout.index(0, "H")
        self._y = None
        self._values = None

    def _evaluate(self, y):
        if y is self._y:
            return self._values
        tip = float(y[self._tip])
        if tip > self.gap:
            self._y, self._values = y, (tip - self.gap, 1.0, RegimeLabel("I", 0.0))
            return self._values
        label, zc, zone = film_zone(self.layout.unpack(y), self.delta, self.factor)
        self._y, self._values = y, (tip - self.gap, zone, RegimeLabel(label, zc))
        return self._values

    def label(self, y):
        """The ``RegimeLabel`` of the state y."""
        return self._evaluate(y)[2]

    def events(self):
        """The label-change events: the tip gap at the film (``film_tip``) and the zone criterion (``film_zone``),
        records (not terminal: a label changes no equation)."""
        return [Event(lambda t, y: self._evaluate(y)[0], direction=0.0, name="film_tip", tol=1e-13 * self.gap,
                      terminal=False),
                Event(lambda t, y: self._evaluate(y)[1], direction=0.0, name="film_zone", tol=1e-12, terminal=False)]

    def across(self, name, value_before, state: State):
        """The ``RegimeLabel`` just past a located zero of the label event ``name`` (the located state may sit a
        rounding error short of it): the side the event function crossed to decides."""
        if name == "film_tip":
            if value_before < 0:
                return RegimeLabel("I", 0.0)
            return film_regime(state, self.delta, self.factor * (1 + 1e-9))
        label, zc = film_regime(state, self.delta, self.factor)
        if label == "I":
            return RegimeLabel(label, zc)
        if value_before > 0:  # the zone's length whichever side of the zero the located state sits
            return RegimeLabel("III", contact_length(state, self.delta, self.factor))
        return RegimeLabel("II", 0.0)
