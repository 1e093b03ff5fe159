"""One dynamic run of elastocapillary rise (paper sections 3-4; model.md section 3).

Start: the early-time solution (paper eq. 4.1 generalised to the discrete plate and to Tanner's law): at
``Zm = zm0`` the pressure is linear in Z (no flux divergence while the gap is uniform), the plate takes its
static shape under it, and the start time ``T0`` is the rigid-sheet rise time to ``zm0`` with the same contact
angle law, ``dZm/dT = E cos(theta_d)/Zm - E B`` (paper eq. 4.2 in these units). Rows for ``T < T0`` come from
that analytic law (column ``source = "analytic"``).

A ``Run`` owns the state of one integration: the current regime's problem and stepper, the rows, profiles and
events recorded so far, and the rest test. Sharp-model regime switches are events (``contact.py``); film runs
never switch, but their rows carry the sharp labels of ``contact.film_regime`` and its label changes are located
as events too, so that both models report regimes, events and contact times alike.

Rest: ``T |dZm/dT| < steady_tol`` at every accepted step while T doubles (``options.SolverOptions``). In the
sealed regimes of the sharp model that is ``stalled_sealed``: no liquid can enter, so a meniscus at rest there
is not the static equilibrium (whose volume differs) but the sharp model's stall.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from elastocap.dynamics.contact import (TRANSITIONS, film_parameters, film_regime, film_zone, reaction,
                                        regime_events, switch_state)
from elastocap.dynamics.options import DEFAULTS, SolverOptions
from elastocap.dynamics.problem import ElastocapillaryProblem
from elastocap.dynamics.status import RunStatus
from elastocap.dynamics.stepper import BDF2, Event, crossed, interpolate_event, locate_event
from elastocap.model import early_profile, tanner_angle
from elastocap.rigid import meniscus_speed, time_to_reach
from elastocap.roots import bracketed_root

CHATTER_SWITCHES, CHATTER_SPAN = 4, 1e-4
"""Four regime switches within 1e-4 T of each other (close, reopen, close, reopen) stop a run as chattering: no
regime is consistent there (a tip at zero gap with zero reaction that neither opens nor stays shut)."""


def rapid_switching(switch_times, T):
    """The chattering rule: the last ``CHATTER_SWITCHES`` regime switches (their times, in order) lie within
    ``CHATTER_SPAN`` T of each other at the current time T."""
    recent = list(switch_times)[-CHATTER_SWITCHES:]
    return len(recent) == CHATTER_SWITCHES and recent[-1] - recent[0] <= CHATTER_SPAN * T

STEPPER_ORDER = 5
"""Highest order of the variable-order BDF stepper (``stepper.BDF2`` with ``max_order``; 2 is plain BDF2)."""

TRAJECTORY_COLUMNS = ["T", "zm", "zc", "h_tip", "h_min", "regime", "tip_force", "theta_d", "volume",
                      "inflow", "cell_volume", "dzm_dT", "newton_residual", "status", "source"]
EVENT_COLUMNS = ["T", "kind", "zm", "zc", "h_tip", "tip_force"]
PROFILE_COLUMNS = ["T", "Z", "H", "wet"]


@dataclass
class SimulationResult:
    """Outcome of ``simulate``: ``status`` (a ``RunStatus``), ``success``, ``message``, the tables, counters."""

    status: RunStatus
    success: bool
    message: str
    trajectory: pd.DataFrame
    profiles: pd.DataFrame
    events: pd.DataFrame
    parameters: dict = field(default_factory=dict)
    n_steps: int = 0
    n_rejected: int = 0
    n_newton: int = 0
    n_jacobians: int = 0
    n_factorisations: int = 0


def rigid_speed(zm, E, B, k):
    """Rigid-sheet meniscus speed and contact angle at height Zm (``elastocap.rigid``, paper eq. 4.2)."""
    speed = meniscus_speed(zm, E, B, k)
    return speed, float(tanner_angle(speed, k))


def early_state(problem: ElastocapillaryProblem, zm0):
    """Consistent start at Zm = zm0: linear pressure, static plate, Laplace + Tanner with the kinematic speed."""
    E, k, G = problem.E, problem.k, problem.G
    lay = problem.layout
    iH_N = lay.index(lay.N, "H")
    y0 = problem.plate_state(zm0, np.zeros(lay.n_nodes))
    y1 = problem.plate_state(zm0, problem.S)
    HN0, HN1 = y0[iH_N], y1[iH_N] - y0[iH_N]

    def lam_of(th):
        """Pressure gradient lam with lam H(Zm) = -E cos(th), H(Zm) = HN0 + lam HN1 (the root near -E cos/HN0)."""
        c = E * math.cos(th)
        if HN1 == 0.0:
            return -c / HN0
        return -2.0 * c / (HN0 + math.sqrt(HN0 * HN0 - 4.0 * HN1 * c))

    def speed_of(th):
        lam = lam_of(th)
        return -(HN0 + lam * HN1) ** 2 * (lam / zm0 + G)

    if k > 0 and speed_of(0.0) > 0:
        th = bracketed_root(lambda t: t**3 - k * speed_of(t), 0.0, math.pi / 2, xtol=1e-15)
    else:
        th = 0.0
    return problem.plate_state(zm0, lam_of(th) * problem.S, theta_sq=th * th)


class _FilmLabels:
    """The film label (``contact.film_zone``) of a state and the zeros at which it can change: the tip reaching
    or leaving the film, and the zone criterion between a wedge (II) and a flat zone (III). The last state asked
    about is remembered (by identity), so that the events and the recorded row of one step share one pass."""

    def __init__(self, problem: ElastocapillaryProblem, delta, factor):
        self.layout, self.delta, self.factor = problem.layout, delta, factor
        self.gap = factor * delta
        self._y = None
        self._values = None

    def _evaluate(self, y):
        if y is self._y:
            return self._values
        u = self.layout.unpack(y)
        label, zc, zone = film_zone(u, self.delta, self.factor)
        self._y, self._values = y, (float(u.H[0]) - self.gap, zone, (label, zc))
        return self._values

    def label(self, y):
        return self._evaluate(y)[2]

    def events(self):
        return [(Event(lambda t, y: self._evaluate(y)[0], direction=0.0, name="film_tip", tol=1e-13 * self.gap),
                 "label"),
                (Event(lambda t, y: self._evaluate(y)[1], direction=0.0, name="film_zone", tol=1e-12), "label")]


class Run:
    """One dynamic run from the early-time state to rest, a terminal event, or ``t_end`` (module docstring)."""

    def __init__(self, E, B, k, contact, delta, film_amplitude, options: SolverOptions, profile_times=None):
        self.E, self.B, self.k = float(E), float(B), float(k)
        self.options = options
        self.contact = contact
        if contact not in ("sharp", "film"):
            raise ValueError(f"contact must be 'sharp' or 'film', got {contact!r}")
        self.film = film_parameters(E, delta, film_amplitude) if contact == "film" else None
        self.film_contact_factor = options.film_contact_factor
        self.gap = self.film_contact_factor * self.film[0] if self.film else None
        self._film_labels = None
        self.parameters = {**options.as_dict(), "E": self.E, "B": self.B, "k": self.k, "contact": contact,
                           "delta": self.film[0] if self.film else None,
                           "film_amplitude": self.film[1] if self.film else None}
        self.profile_times = profile_times
        self.rows, self.profiles, self.events = [], [], []
        self.counters = dict(n_steps=0, n_rejected=0, n_newton=0, n_jacobians=0, n_factorisations=0)
        self.quiet_since = None
        self.label = "I"
        self.label_zc = 0.0

    # ---- recording -----------------------------------------------------------------------------------
    def _labels(self, problem, y):
        if self.film is None:
            return problem.regime, float(problem.unpack(y).zc)
        if self._film_labels is None:
            self._film_labels = _FilmLabels(problem, self.film[0], self.film_contact_factor)
        return self._film_labels.label(y)

    def _record(self, problem, y, T, gdot, residual, label=None, source="numeric"):
        u = problem.unpack(y)
        zmdot = float(gdot[problem.ig_zm]) if gdot is not None else rigid_speed(u.zm, self.E, self.B, self.k)[0]
        regime, zc = label or self._labels(problem, y)
        inflow, content, volume, film_force = problem.diagnostics(y, gdot)
        force = float(film_force) if self.film else reaction(problem, y)
        self.rows.append(dict(T=T, zm=u.zm, zc=zc, h_tip=float(u.H[0]), h_min=float(u.H.min()), regime=regime,
                              tip_force=force, theta_d=u.theta_d, volume=float(volume),
                              inflow=float(inflow) if gdot is not None else zmdot, cell_volume=float(content),
                              dzm_dT=zmdot, newton_residual=residual, status="ok", source=source))
        return zmdot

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
        return BDF2(problem, t, y, rtol=o.rtol, atol=1e-3 * o.rtol, error_mask=problem.layout.error_mask(),
                    h0=h0, h_max_rel=o.h_max_rel, max_order=STEPPER_ORDER)

    def _count(self, stepper):
        for key in self.counters:
            self.counters[key] += getattr(stepper, key)

    def execute(self) -> SimulationResult:
        o = self.options
        E, B, k = self.E, self.B, self.k
        if not 0.0 < o.zm0 or o.zm0 * B >= 1.0:
            return self._result(RunStatus.INITIALISATION_FAILED,
                                f"zm0 = {o.zm0!r} is not below the rigid height 1/B = {1.0 / B!r}")
        T0 = time_to_reach(o.zm0, E, B, k)
        self._analytic_rows(o.zm0, T0)
        problem = ElastocapillaryProblem(E, B, k=k, n_nodes=o.n_nodes, regime="I", film=self.film)
        try:
            y = early_state(problem, o.zm0)
        except (ValueError, RuntimeError, ArithmeticError) as exc:
            return self._result(RunStatus.INITIALISATION_FAILED, f"early state: {exc}")
        self._record(problem, y, T0, None, np.nan)
        self._profile(problem, y, T0)
        if self.profile_times is not None:
            pending = sorted(float(p) for p in self.profile_times if p > T0)
        else:
            first = math.ceil(o.profiles_per_decade * math.log10(T0))
            last = math.floor(o.profiles_per_decade * math.log10(o.t_end))
            pending = [10.0 ** (j / o.profiles_per_decade) for j in range(first, last + 1)]
            pending = [p for p in pending if p > T0]
        status, message = self._integrate(problem, y, T0, pending)
        if status not in (RunStatus.T_END, RunStatus.EQUILIBRIUM):
            self.rows[-1]["status"] = str(status)
        return self._result(status, message)

    def _integrate(self, problem, y, t, pending):
        o = self.options
        stepper = self._stepper(problem, t, y, h0=1e-3 * t)
        if self.film:
            self._film_labels = _FilmLabels(problem, self.film[0], self.film_contact_factor)
        events = regime_events(problem) + (self._film_labels.events() if self.film else [])
        values = [float(e.function(t, y)) for e, _ in events]
        armed = [abs(v) > e.tol for v, (e, _) in zip(values, events)]
        switches = 0
        while True:
            if self.counters["n_steps"] + stepper.n_steps >= o.max_steps:
                self._count(stepper)
                return RunStatus.MAX_STEPS, f"max_steps={o.max_steps} reached at T={stepper.t:.6g}"
            t_old = stepper.t
            ok, message = stepper.step(o.t_end)
            if not ok:
                self._count(stepper)
                return RunStatus(stepper.status), message
            switch, labels, new = None, [], []
            for j, (e, target) in enumerate(events):
                v = float(e.function(stepper.t, stepper.y))
                new.append(v)
                if crossed(e, values[j], v, armed[j]):
                    if target == "label":
                        labels.append(j)
                    elif switch is None:
                        switch = j
                if not armed[j]:
                    armed[j] = abs(v) > e.tol
            if switch is not None:
                event, _ = events[switch]
                if not locate_event(stepper, event, t_old, values[switch]):
                    self._count(stepper)
                    return RunStatus.EVENT_LOCATION_FAILED, f"could not locate event {event.name}"
                new = [float(e.function(stepper.t, stepper.y)) for e, _ in events]
                armed[switch] = False
                labels = []
            elif labels:
                self._label_changes(problem, stepper, [(events[j][0], values[j]) for j in labels], t_old)
                for j in labels:
                    armed[j] = False
            fired = switch
            T, y = stepper.t, stepper.y
            values = new
            zmdot = self._record(problem, y, T, stepper.gdot, stepper.newton_residual)
            while pending and T >= pending[0]:
                pending.pop(0)
                self._profile(problem, y, T)
            if self.film is not None and self.rows[-1]["regime"] != self.label:
                kind = f"{self.label}->{self.rows[-1]['regime']}"
                self.label = self.rows[-1]["regime"]
                self._event(kind, problem, y, T)
            if fired is not None:
                event, target = events[fired]
                self._event(event.name, problem, y, T)
                self._profile(problem, y, T)
                if target not in TRANSITIONS.values():
                    self._count(stepper)
                    return RunStatus(target), f"{event.name} at T={T:.6g}"
                switches += 1
                if switches >= o.max_switches or rapid_switching([e["T"] for e in self.events], T):
                    self._count(stepper)
                    return RunStatus.CHATTERING, f"{switches} regime switches; last {event.name} at T={T:.6g}"
                self._count(stepper)
                new_problem = ElastocapillaryProblem(self.E, self.B, k=self.k, n_nodes=o.n_nodes, regime=target)
                y = switch_state(problem, new_problem, y)
                problem = new_problem
                self.rows[-1]["regime"] = target
                stepper = self._stepper(problem, T, y, h0=max(1e-8 * T, 1e-14))
                events = regime_events(problem)
                values = [float(e.function(T, y)) for e, _ in events]
                armed = [abs(v) > e.tol for v, (e, _) in zip(values, events)]
                self.quiet_since = None
                continue
            if T * abs(zmdot) < o.steady_tol:
                if self.quiet_since is None:
                    self.quiet_since = T
                elif T >= 2.0 * self.quiet_since:
                    self._count(stepper)
                    self._profile(problem, y, T)
                    if problem.sealed:
                        return RunStatus.STALLED_SEALED, f"at rest in the sealed regime {problem.regime} at T={T:.6g}"
                    return RunStatus.EQUILIBRIUM, f"at rest at T={T:.6g}"
            else:
                self.quiet_since = None
            if T >= o.t_end * (1 - 1e-12):
                self._count(stepper)
                self._profile(problem, y, T)
                return RunStatus.T_END, f"reached t_end = {o.t_end:g}"

    def _label_changes(self, problem, stepper, fired, t_old):
        """Film label events inside the last step: each located on the dense output (the step is kept: no
        equation changes), recorded as an interpolated row with the label of the side it crossed to."""
        located = sorted((interpolate_event(stepper, e, t_old, v0), e.name, v0) for e, v0 in fired)
        dense, rate = stepper.dense_output(), stepper.dense_output(derivative=True)
        for te, name, v0 in located:
            if te >= stepper.t:
                continue
            ye = dense(te)
            label = self._film_label_across(name, v0, problem, ye)
            if label[0] == self.label:
                continue
            gdot = np.zeros(problem.m)
            gdot[problem.ig_zm] = rate(te)[problem.layout.izm]
            self._record(problem, ye, te, gdot, np.nan, label, source="interpolated")
            self._event(f"{self.label}->{label[0]}", problem, ye, te, label)
            self.label = label[0]

    def _film_label_across(self, name, value_before, problem, y):
        """The film label just past a located zero of a film event (the located state may sit a rounding
        error short of it): the side the event function crossed to decides."""
        u = problem.unpack(y)
        if name == "film_tip":
            if value_before < 0:
                return "I", 0.0
            label, zc = film_regime(u, self.film[0], self.film_contact_factor * (1 + 1e-9))
            return label, zc
        label, zc = film_regime(u, self.film[0], self.film_contact_factor)
        if label == "I":
            return label, zc
        return ("III", zc) if value_before > 0 else ("II", 0.0)

    def _result(self, status, message) -> SimulationResult:
        status = RunStatus(status)
        traj = pd.DataFrame(self.rows, columns=TRAJECTORY_COLUMNS)
        profiles = (pd.DataFrame({name: np.concatenate([p[i] for p in self.profiles])
                                  for i, name in enumerate(PROFILE_COLUMNS)}) if self.profiles
                    else pd.DataFrame(columns=PROFILE_COLUMNS))
        events = pd.DataFrame(self.events, columns=EVENT_COLUMNS)
        return SimulationResult(status=status, success=status.is_success, message=message, trajectory=traj,
                                profiles=profiles, events=events, parameters=dict(self.parameters),
                                **self.counters)


def simulate(E, B, *, k=0.0, contact=None, delta=None, film_amplitude=None, options: SolverOptions | None = None,
             profile_times=None, **settings) -> SimulationResult:
    """Dynamic rise at (E, B, k) from Zm = zm0 to rest, a terminal event or ``t_end``; never raises on a failure
    of the run (the result says why it stopped).

    ``settings`` override ``options`` (default ``options.DEFAULTS``) by name: ``n_nodes``, ``rtol``, ``t_end``,
    ``zm0``, ``steady_tol``, ``max_steps``, ``max_switches``, ``h_max_rel``, ``profiles_per_decade``,
    ``film_contact_factor``. ``contact``
    is ``"sharp"`` or ``"film"`` (default the options'); ``delta`` the film thickness (default the options').
    """
    unknown = set(settings) - set(SolverOptions.names())
    if unknown:
        raise TypeError(f"unknown settings: {', '.join(sorted(unknown))}")
    opts = (options or DEFAULTS).updated(**settings)
    contact = contact or opts.contact
    if contact == "film" and delta is None:
        delta = opts.delta
    run = Run(E, B, k, contact, delta, film_amplitude, opts, profile_times=profile_times)
    return run.execute()
