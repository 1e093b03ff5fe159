"""One dynamic run of elastocapillary rise (paper sections 3-4; model.md section 3).

Start: the early-time solution (``problem.early_state``; paper eq. 4.1 generalised to the discrete plate and to
Tanner's law): at ``Zm = zm0`` the pressure is linear in Z (no flux divergence while the gap is uniform), the
plate takes its static shape under it, and the start time ``T0`` is the rigid-sheet rise time to ``zm0`` with the
same contact angle law, ``dZm/dT = E cos(theta_d)/Zm - E B`` (paper eq. 4.2 in these units). Rows for ``T < T0``
come from that analytic law (column ``source = "analytic"``).

A ``Run`` owns the state of one integration: the rows, profiles and events recorded so far, the counters, the
rest test and the regime switches. It integrates regime after regime (``_integrate``), each with its own
problem, stepper and events, driven by ``numerics.ivp.event_loop`` (``_regime``) with the run's hooks: the
budgets before a step (``_budget``); after an accepted step its records and stops (``_after_step``: what falls
inside the step, ``_inside_step``; its row, ``_record_step``; stop_at_contact, the monitor, the rest test
``_rest``). A regime event ends the regime (``_regime_end``: a switch, chattering or a terminal status), and
``t_end`` ends the run (``_t_end``). Sharp-model regime switches are terminal events (``contact.py``); film runs
never switch, but their rows carry the sharp labels of ``contact.FilmLabels``, whose label changes are record
events (timed inside the step, the step kept), so that both models report regimes, events and contact times
alike.

Rest: ``T |dZm/dT| < steady_tol`` at every accepted step while T doubles (``options.SolverOptions``). In the
sealed regimes of the sharp model that is ``stalled_sealed``: no liquid can enter, so a meniscus at rest there
is not the static equilibrium (whose volume differs) but the sharp model's stall.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from elastocap.dynamics.contact import (FilmLabels, RegimeLabel, film_parameters, reaction, regime_events,
                                        switch_state)
from elastocap.dynamics.contact_model import DEFAULT_CONTACT, DEFAULT_DELTA
from elastocap.dynamics.options import SolverOptions
from elastocap.dynamics.problem import ElastocapillaryProblem, early_state
from elastocap.dynamics.rest import UNCHECKED, RestCheck, check_rest
from elastocap.dynamics.rows import InterpolatedRow, PendingRow, complete
from elastocap.dynamics.status import RunStatus
from elastocap.numerics.bdf import VariableOrderBDF
from elastocap.numerics.ivp import AcceptedStep, Crossing, event_loop
from elastocap.inputs import check_run
from elastocap.model import CONTACT_REGIMES, early_profile, tanner_angle
from elastocap.rigid import meniscus_speed, time_to_reach

CHATTER_SWITCHES, CHATTER_SPAN = 4, 1e-4
"""Four regime switches within 1e-4 T of each other (close, reopen, close, reopen) stop a run as chattering: no
regime is consistent there (a tip at zero gap with zero reaction that neither opens nor stays shut)."""


def rapid_switching(switch_times, T):
    """The chattering rule: the last ``CHATTER_SWITCHES`` regime switches (their times, in order) lie within
    ``CHATTER_SPAN`` T of each other at the current time T."""
    recent = list(switch_times)[-CHATTER_SWITCHES:]
    return len(recent) == CHATTER_SWITCHES and recent[-1] - recent[0] <= CHATTER_SPAN * T

ROWS_PENDING = 512
"""Rows kept as states before they are completed (``rows.complete``): a run's memory stays bounded however many
steps it takes (a state is 3-7 KB at 41-81 nodes)."""

_LABEL, _ROW, _PROFILE = 0, 1, 2
"""What falls inside a step (``Run._inside_step``), in the order handled at equal times."""


class _Mark(NamedTuple):
    """Something that falls inside a step at ``T``: a ``kind`` (``_LABEL``, ``_ROW``, ``_PROFILE``) and, for a
    label change, its ``ivp.Crossing``."""

    T: float
    kind: int
    crossing: Crossing | None

TRAJECTORY_COLUMNS = ["T", "zm", "zc", "h_tip", "h_min", "regime", "tip_force", "theta_d", "volume",
                      "inflow", "cell_volume", "dzm_dT", "newton_residual", "status", "source"]
EVENT_COLUMNS = ["T", "kind", "zm", "zc", "h_tip", "tip_force"]
PROFILE_COLUMNS = ["T", "Z", "H", "wet"]


@dataclass
class RunTables:
    """The records of a run as they were taken: trajectory and event rows (dicts keyed by ``TRAJECTORY_COLUMNS``
    and ``EVENT_COLUMNS``) and the profiles as (T, Z, H, wet) arrays, one tuple per profile."""

    rows: list
    profiles: list
    events: list


@dataclass
class SimulationResult:
    """Outcome of ``simulate``: ``status`` (a ``RunStatus``), ``success``, ``message``, the tables, counters.

    ``trajectory``, ``profiles`` and ``events`` are DataFrames built from ``records`` when first read (pandas
    is imported then, not before: a caller that writes the rows itself, as the CLI does, never loads it)."""

    status: RunStatus
    success: bool
    message: str
    records: RunTables
    parameters: dict = field(default_factory=dict)
    n_steps: int = 0
    n_rejected: int = 0
    n_newton: int = 0
    n_jacobians: int = 0
    n_factorisations: int = 0
    rest: RestCheck = UNCHECKED
    cpu_s: float = 0.0

    @functools.cached_property
    def trajectory(self):
        import pandas as pd

        return pd.DataFrame(self.records.rows, columns=TRAJECTORY_COLUMNS)

    @functools.cached_property
    def profiles(self):
        import pandas as pd

        arrays = self.records.profiles
        if not arrays:
            return pd.DataFrame(columns=PROFILE_COLUMNS)
        return pd.DataFrame({name: np.concatenate([p[i] for p in arrays]) for i, name in enumerate(PROFILE_COLUMNS)})

    @functools.cached_property
    def events(self):
        import pandas as pd

        return pd.DataFrame(self.records.events, columns=EVENT_COLUMNS)

    def table_rows(self, name):
        """(columns, rows) of the table ``name`` (trajectory, profiles, events) as plain Python rows, without
        pandas."""
        if name == "trajectory":
            return TRAJECTORY_COLUMNS, [[r[c] for c in TRAJECTORY_COLUMNS] for r in self.records.rows]
        if name == "events":
            return EVENT_COLUMNS, [[r[c] for c in EVENT_COLUMNS] for r in self.records.events]
        if name == "profiles":
            return PROFILE_COLUMNS, [list(row) for p in self.records.profiles for row in zip(*p)]
        raise ValueError(f"no table {name!r}")


START_HEIGHT = 1e-3
"""The paper's start, Zm = 0.001 (section 4), where the early-time state of eq. (4.1) fits."""
START_DEFLECTION = 0.05
"""Largest deflection 1 - H(0) ~ E Zm / 6 of the early-time profile (eq. 4.1 at small Zm) that the start allows."""


def start_height(E, B):
    """The default start ``zm0``: the paper's ``START_HEIGHT``, lowered where the early-time profile (eq. 4.1,
    ``1 - H(0) = E Zm / 6`` to leading order) would deflect the tips by more than ``START_DEFLECTION``, and kept
    below a tenth of the rigid height ``1/B`` (model.md section 3.5)."""
    return min(START_HEIGHT, 6.0 * START_DEFLECTION / E, 0.1 / B)


def rigid_speed(zm, E, B, k):
    """Rigid-sheet meniscus speed and contact angle at height Zm (``elastocap.rigid``, paper eq. 4.2)."""
    speed = meniscus_speed(zm, E, B, k)
    return speed, float(tanner_angle(speed, k))


class Run:
    """One dynamic run from the early-time state to rest, a terminal event, or ``t_end`` (module docstring)."""

    def __init__(self, E, B, k, contact, delta, film_amplitude, options: SolverOptions, profile_times=None,
                 analytic_rows=True, monitor=None):
        self.E, self.B, self.k = float(E), float(B), float(k)
        self.options = options
        self.contact = contact
        if contact not in ("sharp", "film"):
            raise ValueError(f"contact must be 'sharp' or 'film', got {contact!r}")
        self.film = film_parameters(E, delta, film_amplitude) if contact == "film" else None
        self.film_contact_factor = options.film_contact_factor
        self.film_labels = None
        self.parameters = {**options.as_dict(), "E": self.E, "B": self.B, "k": self.k, "contact": contact,
                           "delta": self.film.delta if self.film is not None else None,
                           "film_amplitude": self.film.amplitude if self.film is not None else None}
        self.profile_times = profile_times
        self.analytic_rows = analytic_rows
        self.rows, self.profiles, self.events = [], [], []
        self._completed = 0
        self.counters = dict(n_steps=0, n_rejected=0, n_newton=0, n_jacobians=0, n_factorisations=0)
        self.quiet_since = None
        self.switches = 0
        self.label = "I"
        self.rest = UNCHECKED
        self.monitor = monitor
        self.last_state = None
        self.cpu_start = time.process_time()

    # ---- recording -----------------------------------------------------------------------------------
    def _labels(self, problem, y) -> RegimeLabel:
        if self.film is None:
            return RegimeLabel(problem.regime, float(problem.unpack(y).zc))
        return self.film_labels.label(y)

    def _record(self, problem, y, T, gdot, residual, label=None, source="numeric"):
        """A row of the state y at T (``rows.PendingRow``, completed in batches); dZm/dT."""
        zm = float(y[problem.layout.izm])
        zmdot = float(gdot[problem.ig_zm]) if gdot is not None else rigid_speed(zm, self.E, self.B, self.k)[0]
        self._append(PendingRow(problem, y, T, gdot, zmdot, residual, label, source))
        return zmdot

    def _append(self, row):
        self.rows.append(row)
        if len(self.rows) - self._completed >= ROWS_PENDING:
            self._complete_rows()

    def _last_T(self):
        last = self.rows[-1]
        return last.T if isinstance(last, PendingRow) else last["T"]

    def _complete_rows(self):
        """Complete the rows recorded since the last completion (``rows.complete``)."""
        self.rows[self._completed:] = complete(self.rows[self._completed:], self._labels, self.film is not None)
        self._completed = len(self.rows)

    def _set_last(self, column, value):
        """Set a column of the last row (recorded or completed)."""
        last = self.rows[-1]
        if isinstance(last, PendingRow):
            last.set(column, value)
        else:
            last[column] = value

    def _profile(self, problem, y, T):
        """The sheet profile at T (wet nodes, 40 points of the dry cubic, and in III 10 points of the coalesced
        zone at H = 0), kept as arrays; the table is built once, by ``_result``."""
        u = problem.unpack(y)
        Zd = np.linspace(u.zm, 1.0, 41)[1:]
        Z, H = [u.Z, Zd], [u.H, problem.dry_profile(y, Zd)]
        wet = [np.ones(u.Z.size, bool), np.zeros(Zd.size, bool)]
        if u.zc > 0:
            Zcs = np.linspace(0.0, u.zc, 11)[:-1]
            Z, H, wet = [Zcs] + Z, [np.zeros(Zcs.size)] + H, [np.zeros(Zcs.size, bool)] + wet
        Z = np.concatenate(Z)
        self.profiles.append((np.full(Z.size, T, dtype=float), Z, np.concatenate(H).astype(float),
                              np.concatenate(wet)))

    def _event(self, kind, problem, y, T, label=None):
        u = problem.unpack(y)
        regime, zc = label or self._labels(problem, y)
        self.events.append(dict(T=T, kind=kind, zm=u.zm, zc=zc, h_tip=float(u.H[0]), tip_force=reaction(problem, y)))

    def _analytic_rows(self, zm0, T0):
        E, B, k = self.E, self.B, self.k
        for z in np.geomspace(zm0 * 1e-3, zm0, 31)[:-1]:
            speed, th = rigid_speed(z, E, B, k)
            Zs = np.linspace(0, z, 201)
            Hs = early_profile(Zs, z, E)
            vol = float(np.sum((Hs[1:] + Hs[:-1]) * np.diff(Zs)) / 2)
            self.rows.append(dict(T=time_to_reach(z, E, B, k), zm=z, zc=0.0, h_tip=float(Hs[0]),
                                  h_min=float(Hs.min()), regime="I", tip_force=0.0, theta_d=th, volume=vol,
                                  inflow=speed, cell_volume=vol, dzm_dT=speed, newton_residual=np.nan,
                                  status="ok", source="analytic"))

    # ---- the run -------------------------------------------------------------------------------------
    def _stepper(self, problem, t, y, h0):
        o = self.options
        return VariableOrderBDF(problem, t, y, rtol=o.rtol, atol=o.atol,
                                error_groups=problem.layout.error_groups(), h0=h0, h_max_rel=o.h_max_rel,
                                max_order=o.max_order, newton_tol=o.newton_tol)

    def _count(self, stepper):
        for key in self.counters:
            self.counters[key] += getattr(stepper, key)

    def execute(self) -> SimulationResult:
        o = self.options
        E, B, k = self.E, self.B, self.k
        zm0 = start_height(E, B) if o.zm0 is None else o.zm0
        self.parameters["zm0"] = zm0
        if not 0.0 < zm0 or zm0 * B >= 1.0:
            return self._result(RunStatus.INITIALISATION_FAILED,
                                f"zm0 = {zm0!r} is not below the rigid height 1/B = {1.0 / B!r}")
        T0 = time_to_reach(zm0, E, B, k)
        if self.analytic_rows:
            self._analytic_rows(zm0, T0)
        problem = ElastocapillaryProblem(E, B, k=k, n_nodes=o.n_nodes, regime="I", film=self.film)
        if self.film is not None:
            self.film_labels = FilmLabels(problem, self.film.delta, self.film_contact_factor)
        try:
            y = early_state(problem, zm0)
        except (ValueError, RuntimeError, ArithmeticError) as exc:
            return self._result(RunStatus.INITIALISATION_FAILED, f"early state: {exc}")
        self._record(problem, y, T0, None, np.nan)
        self._profile(problem, y, T0)
        self.last_state = (problem, y, T0)
        status, message = self._integrate(problem, y, T0, self._profile_schedule(T0))
        if self.rest is UNCHECKED and status not in (RunStatus.FILLED, RunStatus.INITIALISATION_FAILED,
                                                     RunStatus.INTERRUPTED, RunStatus.CONTACT_REACHED):
            self.rest = check_rest(*self.last_state)
            message = f"{message}; end state: {self._rest_summary()}"
        if status not in (RunStatus.T_END, RunStatus.EQUILIBRIUM):
            self._set_last("status", str(status))
        return self._result(status, message)

    def _rest_summary(self):
        r = self.rest
        verdict = "static equilibrium" if r.verified else f"not static ({r.reason})"
        return f"hydrostatic residual {r.residual:.2g}, distance to the static branch {r.distance:.2g}: {verdict}"

    def _profile_schedule(self, T0):
        """Times after T0 at which a profile is due: the given ones, or ``profiles_per_decade`` up to t_end."""
        o = self.options
        if self.profile_times is not None:
            return sorted(float(p) for p in self.profile_times if p > T0)
        first = math.ceil(o.profiles_per_decade * math.log10(T0))
        last = math.floor(o.profiles_per_decade * math.log10(o.t_end))
        pending = [10.0 ** (j / o.profiles_per_decade) for j in range(first, last + 1)]
        return [p for p in pending if p > T0]

    def _integrate(self, problem, y, T, pending):
        """Regime after regime from (T, y) until the run stops: (status, message). Each regime's stepper is
        counted once, when the regime ends."""
        h0 = 1e-3 * T
        while True:
            stepper = self._stepper(problem, T, y, h0)
            outcome, message = self._regime(problem, stepper, self._watch(problem), pending)
            self._count(stepper)
            if isinstance(outcome, RunStatus):
                return outcome, message
            T = stepper.t
            problem, y = self._switch(problem, stepper.y, outcome.regime)
            if self.options.stop_at_contact and problem.regime in CONTACT_REGIMES:
                return RunStatus.CONTACT_REACHED, f"{message}: the sheets touch (stop_at_contact)"
            h0 = max(1e-8 * T, 1e-14)

    def _watch(self, problem):
        """The events of a regime and their outcomes: ``contact.regime_events``' (terminal; a ``NextRegime`` or a
        terminal ``RunStatus``), then the film's label events (records; outcome None)."""
        ended = regime_events(problem)
        labels = self.film_labels.events() if self.film is not None else []
        return [e for e, _ in ended] + labels, [o for _, o in ended] + [None] * len(labels)

    def _regime(self, problem, stepper, watched, pending):
        """Accepted steps in one regime until it ends (``ivp.event_loop`` with the hooks ``_budget`` and
        ``_after_step``): (outcome, message), the outcome a ``NextRegime`` or the run's final ``RunStatus``."""
        events, outcomes = watched
        end = event_loop(stepper, events, self.options.t_end, before_step=self._budget,
                         after_step=functools.partial(self._after_step, problem, pending))
        if end.status == "event":
            return self._regime_end(problem, stepper, events[end.event], outcomes[end.event])
        if end.status == "t_end":
            return self._t_end(problem, stepper.t, stepper.y)
        return RunStatus(end.status), end.message

    def _budget(self, stepper):
        """The budgets, before a step: (status, message) once ``max_steps`` or ``max_cpu_s`` is spent, else None."""
        o = self.options
        if self.counters["n_steps"] + stepper.n_steps >= o.max_steps:
            return RunStatus.MAX_STEPS, f"max_steps={o.max_steps} reached at T={stepper.t:.6g}"
        if time.process_time() - self.cpu_start > o.max_cpu_s:
            return RunStatus.MAX_CPU, f"max_cpu_s={o.max_cpu_s:g} reached at T={stepper.t:.6g}"
        return None

    def _after_step(self, problem, pending, stepper, step: AcceptedStep):
        """An accepted step (ended on its regime event if ``step.event``): what falls inside it, its row, then the
        stops in order: stop_at_contact (film label), the monitor, and, unless a regime event ends the step, the
        rest test. (status, message) or None."""
        o = self.options
        self._inside_step(problem, stepper, step.t_old, step.crossings, pending)
        zmdot = self._record_step(problem, stepper, pending)
        self.last_state = (problem, stepper.y, stepper.t)
        if o.stop_at_contact and self.label in CONTACT_REGIMES:
            return RunStatus.CONTACT_REACHED, f"film label {self.label} at T={stepper.t:.6g} (stop_at_contact)"
        if self.monitor is not None and self.monitor(stepper.t, self.counters["n_steps"] + stepper.n_steps,
                                                     self.label if self.film is not None else problem.regime):
            return RunStatus.INTERRUPTED, f"interrupted at T={stepper.t:.6g}"
        if step.event is None:
            return self._rest(problem, stepper.t, stepper.y, zmdot)
        return None

    def _record_step(self, problem, stepper, pending):
        """The row of an accepted step, the profiles due by then, and the film label change it shows; dZm/dT."""
        T, y = stepper.t, stepper.y
        label = self._labels(problem, y)
        zmdot = self._record(problem, y, T, stepper.gdot, stepper.newton_residual, label)
        while pending and T >= pending[0]:
            pending.pop(0)
            self._profile(problem, y, T)
        if self.film is not None and label.regime != self.label:
            kind = f"{self.label}->{label.regime}"
            self.label = label.regime
            self._event(kind, problem, y, T)
        return zmdot

    def _regime_end(self, problem, stepper, event, outcome):
        """A regime event at the last step: recorded with a profile; (outcome, message), chattering when the
        switches are too many or too close (``rapid_switching``)."""
        T, y = stepper.t, stepper.y
        self._event(event.name, problem, y, T)
        self._profile(problem, y, T)
        if isinstance(outcome, RunStatus):
            return outcome, f"{event.name} at T={T:.6g}"
        self.switches += 1
        if self.switches >= self.options.max_switches or rapid_switching([e["T"] for e in self.events], T):
            return RunStatus.CHATTERING, f"{self.switches} regime switches; last {event.name} at T={T:.6g}"
        return outcome, f"{event.name} at T={T:.6g}"

    def _switch(self, problem, y, regime):
        """The problem of the next regime and the state carried into it (``contact.switch_state``)."""
        new = ElastocapillaryProblem(self.E, self.B, k=self.k, n_nodes=self.options.n_nodes, regime=regime)
        self._set_last("regime", regime)
        self.quiet_since = None
        return new, switch_state(problem, new, y)

    def _rest(self, problem, T, y, zmdot):
        """The rest test (module docstring) after an accepted step: (status, message), or None. A run quiet while
        T doubled is checked against the statics of its model (``rest.check_rest``); one that is not static there
        goes on (a slow plateau is integrated through)."""
        if not T * abs(zmdot) < self.options.steady_tol:
            self.quiet_since = None
        elif self.quiet_since is None:
            self.quiet_since = T
        elif T >= 2.0 * self.quiet_since:
            self.rest = check_rest(problem, y, T)
            if self.rest.verified:
                self._profile(problem, y, T)
                if problem.sealed:
                    return RunStatus.STALLED_SEALED, (f"at rest in the sealed regime {problem.regime} at T={T:.6g}; "
                                                      + self._rest_summary())
                return RunStatus.EQUILIBRIUM, f"at rest at T={T:.6g}; {self._rest_summary()}"
            self.quiet_since = None
        return None

    def _t_end(self, problem, T, y):
        """t_end reached before rest: the end state's profile and its check against the statics; (status,
        message)."""
        self._profile(problem, y, T)
        self.rest = check_rest(problem, y, T)
        return RunStatus.T_END, (f"reached t_end = {self.options.t_end:g} before a verified equilibrium; "
                                 + self._rest_summary())

    def _inside_step(self, problem, stepper, t_old, crossings, pending):
        """What falls inside the last step (from t_old), in time order, from the stepper's dense output (the step
        is kept): the film label changes of ``crossings`` (``ivp.Crossing``: the label events timed inside the
        step), each an interpolated row with the label of the side it crossed to and an event; the rows due on the
        log grid ``(1 + row_spacing_rel)^j``; and the profiles due (popped from ``pending``), each with a row at
        its time."""
        T = stepper.t
        marks = [_Mark(c.t, _LABEL, c) for c in crossings]
        marks += [_Mark(t, _ROW, None) for t in self._row_times(t_old, T)]
        while pending and pending[0] < T:
            marks.append(_Mark(max(pending.pop(0), t_old), _PROFILE, None))
        marks = [m for m in marks if m.T < T]
        if not marks:
            return
        dense = stepper.dense_output()
        for te, kind, crossing in sorted(marks, key=lambda m: (m.T, m.kind)):
            if kind == _ROW:
                if self._last_T() != te:
                    self._append(InterpolatedRow(problem, dense.nodes, dense.states, te))
                continue
            ye, rate = dense.with_rate(te, problem.layout.izm)
            gdot = np.zeros(problem.m)
            gdot[problem.ig_zm] = rate
            if kind == _PROFILE:
                if self._last_T() != te:
                    self._record(problem, ye, te, gdot, np.nan, source="interpolated")
                self._profile(problem, ye, te)
                continue
            label = self.film_labels.across(crossing.event.name, crossing.value_before, problem.unpack(ye))
            if label.regime == self.label:
                continue
            self._record(problem, ye, te, gdot, np.nan, label, source="interpolated")
            self._event(f"{self.label}->{label.regime}", problem, ye, te, label)
            self.label = label.regime

    def _row_times(self, t0, t1):
        """The row grid's times strictly inside (t0, t1): (1 + row_spacing_rel)^j; none in a step no longer than
        the spacing (its own rows are close enough)."""
        if t0 <= 0.0 or t1 <= t0 * (1.0 + self.options.row_spacing_rel) * (1.0 + 1e-9):
            return []
        base = math.log1p(self.options.row_spacing_rel)
        first, last = math.floor(math.log(t0) / base) + 1, math.ceil(math.log(t1) / base) - 1
        return [t for t in (math.exp(j * base) for j in range(first, last + 1)) if t0 < t < t1]

    def _result(self, status, message) -> SimulationResult:
        status = RunStatus(status)
        self._complete_rows()
        return SimulationResult(status=status, success=status.is_success, message=message,
                                records=RunTables(self.rows, self.profiles, self.events),
                                parameters=dict(self.parameters), rest=self.rest,
                                cpu_s=time.process_time() - self.cpu_start, **self.counters)


def simulate(E, B, *, k=None, contact=None, delta=None, film_amplitude=None, options: SolverOptions | None = None,
             profile_times=None, analytic_rows=True, monitor=None, **settings) -> SimulationResult:
    """The implementation of ``elastocap.simulate`` (``dynamics.api.simulate``, whose docstring is the contract).

    Every argument is checked first by ``inputs.check_run`` (the CLI's checks), so a bad one raises before any
    solve; a failure of the run itself never raises (the result says why it stopped).
    """
    unknown = set(settings) - set(SolverOptions.names())
    if unknown:
        raise TypeError(f"unknown settings: {', '.join(sorted(unknown))}")
    given = {key: value for key, value in settings.items() if value is not None}
    if options is not None and given:
        raise TypeError(f"give options or settings ({', '.join(sorted(given))}), not both")
    if options is not None and not isinstance(options, SolverOptions):
        raise TypeError(f"options must be a SolverOptions, got {type(options).__name__}")
    contact = DEFAULT_CONTACT if contact is None else contact
    checked = check_run(E, B, k, contact, delta, film_amplitude, options.as_dict() if options is not None else given)
    opts = options if options is not None else SolverOptions(**{key: checked[key] for key in given})
    if contact == "film" and delta is None:
        delta = DEFAULT_DELTA
    run = Run(checked["E"], checked["B"], checked["k"], contact, delta, film_amplitude, opts,
              profile_times=profile_times, analytic_rows=analytic_rows, monitor=monitor)
    return run.execute()
