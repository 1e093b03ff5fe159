"""The contract of a solver of implicit DAEs (``DAESolver``) and of its dense output (``DenseOutput``), the events
watched over an integration (``Event``, ``EventSet``), and the one loop that drives a solver from accepted step
to accepted step until a bound, an event or a caller's hook ends it (``event_loop``). No physics here.

``event_loop`` is what every integration runs: ``numerics.bdf.integrate`` is it with a callback, and a dynamic
run (``dynamics.simulate.Run``) is it with hooks for its budgets, records and rest test.
"""

from __future__ import annotations

import abc
import math
from dataclasses import dataclass
from typing import Callable, NamedTuple

import numpy as np

from elastocap.numerics.roots import bracketed_root

T_BOUND_RTOL = 1e-12
"""The bound ``t_bound`` of ``event_loop`` counts as reached at ``t >= t_bound (1 - T_BOUND_RTOL)``: a last step
that falls short of it by rounding alone ends the integration there."""

__all__ = ["DenseOutput", "DAESolver", "Event", "EventSet", "Crossing", "AcceptedStep", "LoopEnd", "event_loop",
           "reached", "crossed", "locate_event", "interpolate_event", "T_BOUND_RTOL"]


class DenseOutput(abc.ABC):
    """The solution over one accepted step as a function of time: ``t_old`` and ``t`` the step's ends,
    ``dense(s)`` the state at s (meant for ``t_old <= s <= t``; equal to the accepted states at both ends)."""

    def __init__(self, t_old, t):
        self.t_old, self.t = t_old, t

    @abc.abstractmethod
    def __call__(self, t):
        """The state at t."""


class DAESolver(abc.ABC):
    """One integration of an implicit DAE, advanced one accepted step at a time.

    The contract:

    * ``t``, ``y``: the last accepted point (at first the initial one); ``t_old``: where the last accepted step
      started (None before the first step);
    * ``step(t_bound)``: advance by one accepted step not beyond ``t_bound``; ``(True, "")``, or ``(False,
      message)`` when no step can be accepted, ``status`` then naming why (it is ``"running"`` until then);
    * ``dense_output()``: a ``DenseOutput`` over the last accepted step;
    * ``redo_last_step(t_target)``: replace the last accepted step by one from the same start to ``t_target``
      (not later than its end); ``(ok, y)`` (the terminal event location of ``locate_event``);
    * counters ``n_steps`` (accepted) and ``n_rejected`` (rejected attempts).
    """

    status = "running"
    n_steps = 0
    n_rejected = 0

    @property
    @abc.abstractmethod
    def t(self):
        """Time of the last accepted point."""

    @property
    @abc.abstractmethod
    def y(self):
        """State at the last accepted point."""

    @property
    @abc.abstractmethod
    def t_old(self):
        """Start of the last accepted step, None before the first."""

    @abc.abstractmethod
    def step(self, t_bound=math.inf):
        """One accepted step, not beyond ``t_bound``: (ok, message)."""

    @abc.abstractmethod
    def dense_output(self) -> DenseOutput:
        """The ``DenseOutput`` of the last accepted step."""

    @abc.abstractmethod
    def redo_last_step(self, t_target):
        """The last accepted step replaced by one to ``t_target``: (ok, y)."""


@dataclass
class Event:
    """A scalar function of (t, y) whose zero is watched (``direction`` < 0: falling zeros only, > 0: rising, 0:
    both). A ``terminal`` event ends the integration at its zero (located to ``tol`` in its value, the step
    redone to end there); one not terminal is a record: its zero inside a step is found on the dense output and
    the step is kept."""

    function: object
    direction: float = 0.0
    name: str = "event"
    tol: float = 1e-12
    terminal: bool = True


def locate_event(solver: DAESolver, event: Event, t0, v0):
    """Stop ``solver`` exactly at the zero of ``event`` inside its last step (which started at t0 with value
    v0): the root of the dense output, then steps redone to it and refined by secant updates."""
    t1 = solver.t
    v1 = float(event.function(t1, solver.y))
    dense = solver.dense_output()
    f = lambda s: float(event.function(s, dense(s)))
    try:
        te = bracketed_root(f, t0, t1, xtol=1e-14 * max(1.0, abs(t1))) if v0 * v1 < 0 else t1
    except ValueError:
        te = t1
    ta, va = t0, v0
    shortest = max(1e-9 * (t1 - t0), 64 * np.finfo(float).eps * max(abs(t0), 1e-300))
    if t1 - t0 <= shortest:
        return True
    for _ in range(8):
        te = min(max(te, t0 + shortest), t1)
        ok, ye = solver.redo_last_step(te)
        if not ok:
            return False
        v = float(event.function(te, ye))
        if abs(v) <= event.tol or abs(te - ta) < 1e-15 * max(1.0, abs(te)) or v == va:
            return True
        te, ta, va = te - v * (te - ta) / (v - va), te, v
    return True


def interpolate_event(solver: DAESolver, event: Event, t0, v0):
    """Time of the zero of ``event`` inside the last step (which started at t0 with value v0), on the dense
    output, leaving the step as it is (for events that change no equation: a record, not a restart)."""
    t1 = solver.t
    dense = solver.dense_output()
    f = lambda s: float(event.function(s, dense(s)))
    if v0 * f(t1) >= 0:
        return t1
    return bracketed_root(f, t0, t1, xtol=1e-14 * max(1.0, abs(t1)))


def crossed(event: Event, v0, v, armed):
    """Whether ``event`` fired between values v0 and v; an event not armed (it started on its zero) fires only
    when it moves clearly to the far side."""
    if armed:
        if event.direction < 0:
            return v0 > 0 >= v
        if event.direction > 0:
            return v0 < 0 <= v
        return v0 * v <= 0 and v0 != 0
    return (v < -event.tol) if event.direction < 0 else (v > event.tol) if event.direction > 0 else False


class EventSet:
    """The events watched over an integration: each event's value at the last accepted point (``values``) and
    at the one before (``before``), and whether it is armed. An event that starts on its zero (within ``tol``)
    is not armed: it fires only when it moves clearly to the far side (``crossed``), and it arms once it has
    left its zero."""

    def __init__(self, events, t, y):
        self.events = list(events)
        self.values = self._evaluate(t, y)
        self.before = list(self.values)
        self.armed = [abs(v) > e.tol for v, e in zip(self.values, self.events)]

    def _evaluate(self, t, y):
        return [float(e.function(t, y)) for e in self.events]

    def update(self, t, y):
        """Values at the accepted point (t, y); the indices, in order, of the events that fired since the last."""
        self.before, self.values, fired = self.values, [], []
        for j, e in enumerate(self.events):
            v = float(e.function(t, y))
            self.values.append(v)
            if crossed(e, self.before[j], v, self.armed[j]):
                fired.append(j)
            if not self.armed[j]:
                self.armed[j] = abs(v) > e.tol
        return fired

    def locate(self, solver: DAESolver, j, t0):
        """Stop ``solver`` at the zero of event j inside its last step (from t0); the values are then those at
        the located point, and event j, on its zero, is disarmed. False if the zero could not be reached."""
        if not locate_event(solver, self.events[j], t0, self.before[j]):
            return False
        self.values = self._evaluate(solver.t, solver.y)
        self.armed[j] = False
        return True

    def disarm(self, indices):
        for j in indices:
            self.armed[j] = False


class Crossing(NamedTuple):
    """A record event (not terminal) that fired inside a step: the ``event``, the time ``t`` of its zero on the
    dense output (``interpolate_event``) and its value at the step's start (``value_before``)."""

    event: Event
    t: float
    value_before: float


class AcceptedStep(NamedTuple):
    """What ``event_loop`` hands its ``after_step`` hook about a step just accepted: where it started
    (``t_old``); the index of the terminal event it ends on (located: the solver stands on its zero), or None;
    and the record events that fired in it (``Crossing``, in event order; none when a terminal event ended it)."""

    t_old: float
    event: int | None
    crossings: tuple


class LoopEnd(NamedTuple):
    """How ``event_loop`` ended: ``status`` and ``message``; ``event`` the index of the terminal event it ended
    on (status ``"event"``), else None."""

    status: object
    message: str
    event: int | None = None


def reached(t, t_bound):
    """Whether t has reached ``t_bound`` (to the relative ``T_BOUND_RTOL``)."""
    return t >= t_bound * (1 - T_BOUND_RTOL)


def _settle(solver: DAESolver, watched: EventSet, t_old):
    """The events of the step just accepted (from t_old): the first terminal event that fired is located (the
    solver then stands on its zero), else the record events that fired are timed on the dense output and
    disarmed. An ``AcceptedStep``, or the ``LoopEnd`` of a terminal event that could not be located."""
    fired = watched.update(solver.t, solver.y)
    ended = [j for j in fired if watched.events[j].terminal]
    if ended:
        if not watched.locate(solver, ended[0], t_old):
            return LoopEnd("event_location_failed", f"could not locate event {watched.events[ended[0]].name}")
        return AcceptedStep(t_old, ended[0], ())
    crossings = tuple(Crossing(watched.events[j], interpolate_event(solver, watched.events[j], t_old,
                                                                    watched.before[j]), watched.before[j])
                      for j in fired)
    watched.disarm(fired)
    return AcceptedStep(t_old, None, crossings)


def event_loop(solver: DAESolver, events, t_bound, *,
               before_step: Callable | None = None, after_step: Callable | None = None) -> LoopEnd:
    """Drive ``solver`` from accepted step to accepted step until one of, in the order checked:

    * ``t_bound`` is reached (``reached``): status ``"t_end"``;
    * ``before_step(solver)`` returns a (status, message) pair (a budget): that status;
    * the solver cannot step: its ``status``;
    * a terminal event fires and cannot be located: ``"event_location_failed"``;
    * ``after_step(solver, step)``, called on every accepted step (an ``AcceptedStep``, the step's events
      settled by ``_settle``), returns a (status, message) pair: that status;
    * the step ended on a terminal event: ``"event"``, with the event's index.

    ``events`` (``Event``) are watched from the solver's current point (``EventSet``). A ``LoopEnd``.
    """
    watched = EventSet(events, solver.t, solver.y)
    while not reached(solver.t, t_bound):
        stop = before_step(solver) if before_step is not None else None
        if stop is not None:
            return LoopEnd(*stop)
        t_old = solver.t
        ok, message = solver.step(t_bound)
        if not ok:
            return LoopEnd(solver.status, message)
        step = _settle(solver, watched, t_old)
        if isinstance(step, LoopEnd):
            return step
        stop = after_step(solver, step) if after_step is not None else None
        if stop is not None:
            return LoopEnd(*stop)
        if step.event is not None:
            return LoopEnd("event", f"event {watched.events[step.event].name} at t={solver.t:.10g}", step.event)
    return LoopEnd("t_end", f"reached t_end = {t_bound:.10g}")
