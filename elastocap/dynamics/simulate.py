"""Drive one dynamic run of elastocapillary rise (paper sections 3-4; model.md section 3).

Start: the early-time solution (paper eq. 4.1 generalised to the discrete plate and to Tanner's law): at
``Zm = zm0`` the pressure is linear in Z (no flux divergence while the gap is uniform), the plate takes its
static shape under it, and the start time ``T0`` is the rigid-sheet rise time to ``zm0`` with the same contact
angle law, ``dZm/dT = E cos(theta_d)/Zm - E B`` (paper eq. 4.2 in these units). Rows for ``T < T0`` come from
that analytic law (column ``source = "analytic"``).

Equilibrium criterion: ``|dZm/dT| < steady_tol`` at every accepted step over an interval ``[T_q, T]`` with
``T >= 2 T_q`` (the meniscus stays quiet while time doubles). In the sealed regimes of the sharp model the
same criterion gives the status ``stalled_sealed``: the channel receives no liquid, so a quiet meniscus there
is not the static equilibrium (whose volume differs) but the sharp model's stall.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from elastocap.model import early_profile, tanner_angle
from elastocap.rigid import meniscus_speed, time_to_reach
from elastocap.dynamics.contact import (film_parameters, regime_events, switch_state, tip_force)
from elastocap.dynamics.problem import IH, IP, IV, ITH, ElastocapillaryProblem
from elastocap.dynamics.stepper import integrate

TRAJECTORY_COLUMNS = ["T", "zm", "zc", "h_tip", "h_min", "regime", "tip_force", "theta_d", "volume",
                      "inflow", "cell_volume", "dzm_dT", "newton_residual", "status", "source"]


SUCCESS = ("t_end", "equilibrium", "stalled_sealed", "filled")
"""End states of the model: reached t_end; at rest in I or with a film; at rest while the sharp model is sealed
(II or III: no inflow, so the meniscus waits for a volume it cannot receive); liquid at the clamp. Every other
status is a stop the model or the solver could not get past (``interior_contact``, ``newton_failed``, ...)."""


@dataclass
class SimulationResult:
    status: str
    success: bool
    message: str
    trajectory: pd.DataFrame
    profiles: pd.DataFrame
    events: pd.DataFrame
    parameters: dict = field(default_factory=dict)
    n_steps: int = 0
    n_rejected: int = 0


def rigid_speed(zm, E, B, k):
    """Rigid-sheet meniscus speed and contact angle at height Zm (``elastocap.rigid``, paper eq. 4.2)."""
    speed = meniscus_speed(zm, E, B, k)
    return speed, float(tanner_angle(speed, k))


def early_state(problem: ElastocapillaryProblem, zm0):
    """Consistent start at Zm = zm0: linear pressure, static plate, Laplace + Tanner with the kinematic speed."""
    E, k, G = problem.E, problem.k, problem.G
    S = problem.S
    y0 = problem.plate_state(zm0, np.zeros_like(S))
    y1 = problem.plate_state(zm0, S)
    HN0, HN1 = y0[5 * problem.N + IH], y1[5 * problem.N + IH] - y0[5 * problem.N + IH]

    def lam_of(th):
        """Pressure gradient lam with lam H(Zm) = -E cos(th), H(Zm) = HN0 + lam HN1 (the root near -E cos/HN0)."""
        c = E * math.cos(th)
        if HN1 == 0.0:
            return -c / HN0
        disc = HN0 * HN0 - 4.0 * HN1 * c
        return -2.0 * c / (HN0 + math.sqrt(disc))

    def speed_of(th):
        lam = lam_of(th)
        return -(HN0 + lam * HN1) ** 2 * (lam / zm0 + G)

    if k > 0 and speed_of(0.0) > 0:
        th = brentq(lambda t: t**3 - k * speed_of(t), 0.0, math.pi / 2, xtol=1e-15)
    else:
        th = 0.0
    lam = lam_of(th)
    y = problem.plate_state(zm0, lam * S, s=th * th)
    return y


def _profile_rows(problem, y, T):
    u = problem.unpack(y)
    Zd = np.linspace(u["zm"], 1.0, 41)[1:]
    rows = pd.DataFrame({"T": T, "Z": np.concatenate([u["Z"], Zd]),
                         "H": np.concatenate([u["H"], problem.dry_profile(y, Zd)]),
                         "wet": np.concatenate([np.ones(u["Z"].size, bool), np.zeros(Zd.size, bool)])})
    if u["zc"] > 0:
        Zcs = np.linspace(0.0, u["zc"], 11)[:-1]
        rows = pd.concat([pd.DataFrame({"T": T, "Z": Zcs, "H": 0.0, "wet": False}), rows], ignore_index=True)
    return rows


def error_mask(problem):
    """Unknowns in the local error norm: the gap at every node, Zm and Zc (the rest are algebraic)."""
    mask = np.zeros(problem.nvar, bool)
    mask[IH: problem.izm: 5] = True
    mask[problem.izm] = True
    if problem.izc is not None:
        mask[problem.izc] = True
    return mask


def simulate(E, B, *, k=0.0, contact="sharp", delta=None, film_amplitude=None, t_end=10.0, n_nodes=101,
             rtol=1e-6, zm0=1e-3, steady_tol=1e-7, max_steps=20000, profile_times=None, max_events=40,
             h_max_rel=0.05) -> SimulationResult:
    """Dynamic rise from the early-time state at Zm = zm0 to equilibrium or t_end (never raises on failure).

    ``n_nodes`` nodes cover the wet region; ``rtol`` is the local error tolerance of the BDF2 stepper on the
    gap and the meniscus position. See the module docstring for the start and the equilibrium criterion.
    """
    params = dict(E=E, B=B, k=k, contact=contact, delta=delta, film_amplitude=film_amplitude, t_end=t_end,
                  n_nodes=n_nodes, rtol=rtol, zm0=zm0, steady_tol=steady_tol, max_steps=max_steps)
    if contact not in ("sharp", "film"):
        raise ValueError(f"contact must be 'sharp' or 'film', got {contact!r}")
    film = film_parameters(E, delta, film_amplitude) if contact == "film" else None
    if film is not None:
        params["film_amplitude"] = film[1]
    N = n_nodes - 1
    problem = ElastocapillaryProblem(E, B, k=k, n_intervals=N, regime="I", film=film)
    rows, prof, events = [], [], []

    if not 0.0 < zm0 or zm0 * B >= 1.0:
        return _result("initialisation_failed", f"zm0 = {zm0!r} is not below the rigid height 1/B = {1.0 / B!r}",
                       [], [], [], params)
    T0 = time_to_reach(zm0, E, B, k)
    for z in np.geomspace(zm0 * 1e-3, zm0, 31)[:-1]:
        speed, th = rigid_speed(z, E, B, k)
        Zs = np.linspace(0, z, 201)
        Hs = early_profile(Zs, z, E)
        vol = float(np.sum((Hs[1:] + Hs[:-1]) * np.diff(Zs)) / 2)
        rows.append(dict(T=time_to_reach(z, E, B, k), zm=z, zc=0.0, h_tip=float(Hs[0]), h_min=float(Hs.min()),
                         regime="I", tip_force=0.0, theta_d=th, volume=vol, inflow=speed * 1.0, cell_volume=vol,
                         dzm_dT=speed, newton_residual=np.nan, status="ok", source="analytic"))
    try:
        y = early_state(problem, zm0)
    except (ValueError, RuntimeError) as exc:
        return _result("initialisation_failed", f"early state: {exc}", rows, prof, events, params)

    if profile_times is None:
        profile_times = np.geomspace(max(T0, 1e-6), t_end, 12)
    pending = sorted(float(p) for p in profile_times if p > T0)
    state = {"quiet_since": None, "steps": 0, "problem": problem}

    def record(t, yv, res, zmdot, zcdot=0.0):
        p = state["problem"]
        u = p.unpack(yv)
        rows.append(dict(T=t, zm=u["zm"], zc=u["zc"], h_tip=float(u["H"][0]), h_min=float(u["H"].min()),
                         regime=p.regime, tip_force=tip_force(p, yv), theta_d=u["theta_d"],
                         volume=p.volume(yv), inflow=p.first_face_flux(yv, zmdot, zcdot),
                         cell_volume=p.cell_content(yv), dzm_dT=zmdot, newton_residual=res,
                         status="ok", source="numeric"))

    zmdot0, _ = rigid_speed(zm0, E, B, k)
    record(T0, y, np.nan, zmdot0)
    prof.append(_profile_rows(problem, y, T0))

    def callback(t, yv, info):
        p = state["problem"]
        zmdot = float(info["gdot"][p.N])
        zcdot = float(info["gdot"][p.N + 1]) if p.izc is not None else 0.0
        record(t, yv, info["newton_residual"], zmdot, zcdot)
        state["steps"] += 1
        while pending and t >= pending[0]:
            pending.pop(0)
            prof.append(_profile_rows(p, yv, t))
        if abs(zmdot) < steady_tol:
            if state["quiet_since"] is None:
                state["quiet_since"] = t
            elif t >= 2.0 * state["quiet_since"]:
                return "stalled_sealed" if p.sealed else "equilibrium"
        else:
            state["quiet_since"] = None
        return None

    n_rej = 0
    hist = None
    h0 = 1e-3 * T0
    t = T0
    status, message = "t_end", "reached t_end"
    while True:
        p = state["problem"]
        mask = error_mask(p)
        evs = regime_events(p, reopen=state.get("reopen", True))
        res = integrate(p, t, y, t_end, rtol=rtol, atol=1e-3 * rtol, error_mask=mask, h0=h0,
                        max_steps=max_steps - state["steps"], events=[e for e, _ in evs], callback=callback,
                        history=hist, h_max_rel=h_max_rel)
        n_rej += res.n_rejected
        t, y = res.t, res.y
        if res.status != "event":
            status, message = res.status, res.message
            break
        target = dict((e.name, nxt) for e, nxt in evs)[res.event]
        if res.event == "I->II" and events and events[-1]["kind"] == "II->I" and \
                state["steps"] - state.get("steps_at_switch", -10) <= 1:
            events[-1]["kind"] = "II->I blocked"
            state["reopen"] = False
        else:
            events.append(dict(T=t, kind=res.event, zm=float(y[p.izm])))
            state["reopen"] = True
        if target not in ("I", "II", "III"):
            status, message = target, f"{res.event} at T={t:.6g}"
            break
        if len(events) >= max_events:
            status, message = "chattering", f"{len(events)} regime switches; last {res.event} at T={t:.6g}"
            break
        new = ElastocapillaryProblem(E, B, k=k, n_intervals=N, regime=target, film=None)
        y = switch_state(p, new, y)
        state["problem"] = new
        state["steps_at_switch"] = state["steps"]
        rows[-1]["regime"] = target
        hist = None
        h0 = max(1e-8 * t, 1e-14)
    p = state["problem"]
    prof.append(_profile_rows(p, y, t))
    if status not in ("t_end", "equilibrium"):
        rows[-1]["status"] = status
    out = _result(status, message, rows, prof, events, params)
    out.n_steps, out.n_rejected = state["steps"], n_rej
    return out


def _result(status, message, rows, prof, events, params):
    traj = pd.DataFrame(rows, columns=TRAJECTORY_COLUMNS)
    profiles = pd.concat(prof, ignore_index=True) if prof else pd.DataFrame(columns=["T", "Z", "H", "wet"])
    ev = pd.DataFrame(events, columns=["T", "kind", "zm"])
    return SimulationResult(status=status, success=status in SUCCESS, message=message,
                            trajectory=traj, profiles=profiles, events=ev, parameters=params)
