"""Capillary rise between rigid sheets with the dynamic contact angle (paper eqs. 4.2-4.3).

In the dimensionless variables of the elastic problem (Zm = zm/l, T = t/tau_ve) the rigid-sheet rise of
paper eq. 4.2, dZhat/dThat = cos(theta_d)/Zhat - 1 with Zhat = Zm B and That = T E B^2, reads

    dZm/dT = E cos(theta_d) / Zm - E B,          theta_d^3 = k dZm/dT    (Tanner, paper eq. 3.3).

The speed relation is implicit; for 0 < Zm < 1/B it has exactly one root with 0 < theta_d < pi/2, since
theta^3 - k E (cos(theta)/Zm - B) increases strictly in theta from a negative value at 0 to a positive one
at pi/2. With k = 0 the rise is eq. 4.3, That = -Zhat - ln(1 - Zhat).

Without gravity (B Zm << 1) the problem has no length scale besides k E: with Zm = k E zeta and
T = k^2 E tau it is zeta dzeta/dtau = cos(theta), theta^3 = dzeta/dtau, solved exactly in parametric form by
``gravity_free_rise`` (theta from pi/2 at tau = 0 down to 0 as tau -> infinity). The early-time law
Zm = alpha sqrt(2 E T) therefore has no constant alpha: alpha^2 = zeta^2 / (2 tau) is a function of
tau = T / (k^2 E) only, rising from alpha^2 ~ (pi/2)^6 tau / 2 (tau << 1, meniscus at the speed
(pi/2)^3 / k) to alpha^2 ~ 1 - (3/4) (2 tau)^(-1/3) (tau >> 1).
"""

from __future__ import annotations

import math

import numpy as np
from elastocap.model import tanner_angle
from elastocap.numerics.roots import bracketed_root

HALF_PI = 0.5 * math.pi


def meniscus_speed(zm, E, B, k):
    """dZm/dT of the rigid-sheet rise at height Zm: the root of the implicit Tanner relation (eq. 4.2).

    Returns E (1/Zm - B) when k = 0. For Zm >= 1/B the meniscus does not advance and theta_d = 0
    (``model.tanner_angle`` gives a receding meniscus no dynamic angle).
    """
    if not zm > 0.0:
        raise ValueError(f"zm must be positive, got {zm!r}")
    drive = 1.0 / zm - B
    if k == 0.0 or drive <= 0.0:
        return E * drive
    kE = k * E
    theta = bracketed_root(lambda th: th**3 - kE * (math.cos(th) / zm - B), 0.0, HALF_PI,
                           xtol=1e-300, rtol=4.0 * np.finfo(float).eps, maxiter=200)
    return theta**3 / k


def dynamic_angle(zm, E, B, k):
    """theta_d of the rigid-sheet rise at height Zm, consistent with ``model.tanner_angle`` (eq. 3.3)."""
    return float(tanner_angle(meniscus_speed(zm, E, B, k), k))


def time_to_reach(zm, E, B, k):
    """T at which the rigid-sheet meniscus, starting from Zm = 0 at T = 0, reaches Zm: int_0^Zm dZ / v(Z).

    k = 0: the closed form of paper eq. 4.3, T = (-B Zm - ln(1 - B Zm)) / (E B^2) (Zm^2 / (2 E) at B = 0).
    k > 0: the speed relation is explicit in the angle, Zm(theta) = k E cos(theta) / (theta^3 + k E B) and
    v = theta^3 / k, so T = int_theta(Zm)^(pi/2) (-dZm/dtheta) k / theta^3 dtheta with a smooth integrand
    (``_time_in_angle``): one root for theta(Zm) instead of one per quadrature node. The root is found for
    eps = pi/2 - theta, which a small Zm puts far below the rounding of pi/2.
    """
    if zm == 0.0:
        return 0.0
    if zm * B >= 1.0:
        raise ValueError(f"the rigid rise never reaches Zm = {zm!r}: it stays below 1/B = {1.0 / B!r}")
    if k == 0.0:
        x = zm * B
        if x < 1e-4:
            return zm * zm / E * (0.5 + x / 3.0 + x * x / 4.0 + x**3 / 5.0 + x**4 / 6.0)
        return (-x - math.log1p(-x)) / (E * B * B)
    kE = k * E
    eps = bracketed_root(lambda e: kE * (math.sin(e) / zm - B) - (HALF_PI - e) ** 3, 0.0, HALF_PI,
                         xtol=1e-300, rtol=4.0 * np.finfo(float).eps, maxiter=200)
    return _time_in_angle(eps, E, B, k)


_GAUSS = np.polynomial.legendre.leggauss(24)


def _time_in_angle(eps0, E, B, k, rtol=1e-14):
    """int_theta0^(pi/2) k^2 E [sin(x) (x^3 + k E B) + 3 x^2 cos(x)] / (x^3 (x^3 + k E B)^2) dx (``time_to_reach``)
    in eps = pi/2 - x from 0 to eps0 = pi/2 - theta0, by adaptive 24-point Gauss-Legendre: a panel is split
    until its rule and the sum over its halves agree to ``rtol`` of the total."""
    kEB = k * E * B
    nodes, weights = _GAUSS

    def integrand(e):
        x = HALF_PI - e
        c = x**3 + kEB
        return k * k * E * (np.cos(e) * c + 3.0 * x * x * np.sin(e)) / (x**3 * c * c)

    def rule(a, b):
        half = 0.5 * (b - a)
        return half * float(np.dot(weights, integrand(a + half * (nodes + 1.0))))

    total = 0.0
    panels = [(0.0, eps0, rule(0.0, eps0))]
    scale = abs(panels[0][2])
    while panels:
        a, b, whole = panels.pop()
        m = 0.5 * (a + b)
        left, right = rule(a, m), rule(m, b)
        if abs(left + right - whole) <= rtol * scale or b - a < 1e-12 * HALF_PI:
            total += left + right
        else:
            panels += [(a, m, left), (m, b, right)]
    return total


def rigid_rise(E, B, k, T, zm0=0.0, rtol=1e-12):
    """Zm(T) of the rigid-sheet rise with the Tanner contact angle (paper eq. 4.2), for an array T >= 0.

    The rise starts from Zm = zm0 at T = 0 (zm0 = 0: the classical start; zm0 > 0 matches the initial
    meniscus height of a dynamic run). It is integrated with solve_ivp (LSODA: the approach to 1/B is stiff
    in ln T, and an explicit method failed on it at T ~ 1e3) in the logarithmic variables ln Zm against
    ln T, where the early law is smooth, from a start Zm_s at 1e-9 of the
    smallest length scale (1, 1/B, k E) whose time is the exact quadrature ``time_to_reach``. When B <= 1
    the liquid reaches the clamp (Zm = 1, "filled") and Zm stays 1 afterwards; otherwise, once Zm is within
    1e-12 of 1/B, Zm = 1/B.
    """
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    T = np.asarray(T, dtype=float)
    if np.any(~np.isfinite(T)) or np.any(T < 0):
        raise ValueError("T must be finite and non-negative")
    if not (E > 0 and B >= 0 and k >= 0 and 0 <= zm0 < 1):
        raise ValueError(f"need E > 0, B >= 0, k >= 0, 0 <= zm0 < 1; got E={E}, B={B}, k={k}, zm0={zm0}")
    if B > 0 and zm0 >= 1.0 / B:
        raise ValueError(f"zm0 = {zm0} is at or above the rigid equilibrium 1/B = {1.0 / B}")
    shift = time_to_reach(zm0, E, B, k)
    times = T.ravel() + shift
    out = np.empty_like(times)

    scales = [1.0] + ([1.0 / B] if B > 0 else []) + ([k * E] if k > 0 else [])
    zm_start = 1e-9 * min(scales)
    t_start = time_to_reach(zm_start, E, B, k)

    early = times < t_start
    for i in np.flatnonzero(early):
        out[i] = 0.0 if times[i] == 0 else brentq(
            lambda z: time_to_reach(z, E, B, k) - times[i], 0.0, zm_start, xtol=1e-300, rtol=1e-14)

    late = ~early
    if np.any(late):
        order = np.argsort(times[late])
        s_eval = np.log(times[late][order])

        def rhs(s, y):
            zm = math.exp(y[0])
            return [math.exp(s) * meniscus_speed(zm, E, B, k) / zm]

        # the rise ends at the clamp (B <= 1) or, to 1e-12, at its height 1/B: beyond, Zm is that end value
        # (integrating the exponential approach in ln T further only accumulates rounding)
        zm_end = 1.0 if B <= 1 else (1.0 - 1e-12) / B

        def arrives(s, y):
            return y[0] - math.log(zm_end)
        arrives.terminal = True
        arrives.direction = 1

        s0 = math.log(t_start)
        s1 = max(s_eval[-1], s0)
        sol = solve_ivp(rhs, (s0, s1), [math.log(zm_start)], method="LSODA", t_eval=s_eval,
                        rtol=rtol, atol=rtol * 1e-2, events=arrives)
        if sol.status < 0:
            raise RuntimeError(f"rigid_rise integration failed: {sol.message}")
        zm_late = np.full(s_eval.size, 1.0 if B <= 1 else 1.0 / B)
        zm_late[:sol.y.shape[1]] = np.exp(sol.y[0])
        tmp = np.empty_like(zm_late)
        tmp[order] = zm_late
        out[late] = tmp
    return out.reshape(T.shape)


def gravity_free_rise(theta):
    """Exact parametric solution of the gravity-free rigid rise with the Tanner angle (module docstring).

    Returns (zeta, tau) with Zm = k E zeta and T = k^2 E tau, as functions of the dynamic angle
    theta in (0, pi/2]: zeta = cos(theta) / theta^3 and tau = F(pi/2) - F(theta), where
    F(x) = [x^6 Ci(x) - x^5 sin x + x^4 cos x + 2 x^3 sin x - 6 x^2 cos x - 24 x sin x - 120 cos x] / (240 x^6)
    is an antiderivative of sin(x)/x^6 + 3 cos(x)/x^7 = -(dzeta/dx) / x^3.
    """
    from scipy.special import sici

    theta = np.asarray(theta, dtype=float)

    def F(x):
        s, c = np.sin(x), np.cos(x)
        ci = sici(x)[1]
        return (x**6 * ci - x**5 * s + x**4 * c + 2 * x**3 * s - 6 * x**2 * c - 24 * x * s - 120 * c) / (
            240.0 * x**6)

    zeta = np.cos(theta) / theta**3
    tau = F(HALF_PI) - F(theta)
    return zeta, tau


def early_prefactor(tau):
    """alpha in Zm = alpha sqrt(2 E T) for the gravity-free rigid rise, as a function of tau = T/(k^2 E).

    alpha^2 = zeta^2 / (2 tau) on the exact solution of ``gravity_free_rise``; tau is inverted for theta
    by bracketing (tau decreases strictly in theta). Valid while B Zm << 1.
    """
    from scipy.optimize import brentq

    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    alpha = np.empty_like(tau)
    for i, t in enumerate(tau):
        if not t > 0:
            raise ValueError("tau must be positive")
        lo = 1e-3
        while gravity_free_rise(lo)[1] < t:
            lo *= 0.5
        theta = brentq(lambda th: gravity_free_rise(th)[1] - t, lo, HALF_PI, xtol=1e-300, rtol=1e-15)
        zeta, _ = gravity_free_rise(theta)
        alpha[i] = zeta / math.sqrt(2.0 * t)
    return alpha


def _gravity_free_speed(zeta):
    """dzeta/dtau = theta^3 of the gravity-free rise at height zeta >= 0: the root theta in (0, pi/2] of
    zeta theta^3 = cos(theta), which increases strictly in theta from -1 at 0 to zeta (pi/2)^3 at pi/2.
    Below zeta = 1 the root is found for eps = pi/2 - theta (cos(theta) = sin(eps)), so that it stays
    accurate where eps ~ zeta (pi/2)^3 is far below the rounding of pi/2."""
    from scipy.optimize import brentq

    tol = dict(xtol=1e-300, rtol=4.0 * np.finfo(float).eps, maxiter=200)
    if zeta <= 0.0:
        return HALF_PI**3
    if zeta < 1.0:
        eps = brentq(lambda e: zeta * (HALF_PI - e) ** 3 - math.sin(e), 0.0, HALF_PI, **tol)
        return (HALF_PI - eps) ** 3
    return brentq(lambda th: zeta * th**3 - math.cos(th), 0.0, HALF_PI, **tol) ** 3


def _collapse_ode(tau_min, tau_max, rtol, t_eval=None, events=None):
    """solve_ivp of the gravity-free rise in (ln tau, ln zeta) from tau_0 = 1e-12 min(tau_min, 1) to
    tau_max (``early_prefactor_ode``)."""
    from scipy.integrate import solve_ivp

    v0 = HALF_PI**3
    tau0 = 1e-12 * min(tau_min, 1.0)
    zeta0 = v0 * tau0 * (1.0 - 1.5 * HALF_PI**2 * v0 * tau0)

    def rhs(s, y):
        return [math.exp(s - y[0]) * _gravity_free_speed(math.exp(y[0]))]

    sol = solve_ivp(rhs, (math.log(tau0), max(math.log(tau_max), math.log(tau0))), [math.log(zeta0)],
                    method="DOP853", t_eval=t_eval, events=events, rtol=rtol, atol=rtol * 1e-2)
    if sol.status < 0:
        raise RuntimeError(f"gravity-free rise integration failed: {sol.message}")
    return sol


def early_prefactor_ode(tau, rtol=1e-12):
    """alpha(tau) of Zm = alpha sqrt(2 E T), tau = T / (k^2 E), from the gravity-free, bending-free rise
    integrated as an ODE (paper eqs. 3.3 and 4.2 with B = 0; the collapse of Fig. 5), independent of the
    closed form of ``gravity_free_rise`` / ``early_prefactor``.

    The ODE is zeta dzeta/dtau = cos(theta), theta^3 = dzeta/dtau (module docstring), i.e.
    dzeta/dtau = v(zeta) with v the root of zeta v = cos(v^(1/3)). It is integrated with solve_ivp (DOP853,
    relative tolerance ``rtol``) in ln zeta against ln tau, starting at tau_0 = 1e-12 min(tau, 1) from
    the tau -> 0 asymptotics zeta = v0 tau (1 - (3/2)(pi/2)^2 v0 tau), v0 = (pi/2)^3 (the meniscus at the
    capped speed, theta = pi/2; the second term comes from v = v0 (1 - 3 (pi/2)^2 zeta) near zeta = 0).
    Then alpha = zeta / sqrt(2 tau). No fitted constant enters.
    """
    tau = np.asarray(tau, dtype=float)
    flat = tau.ravel()
    if np.any(~np.isfinite(flat)) or np.any(flat <= 0):
        raise ValueError("tau must be finite and positive")
    unique, inverse = np.unique(flat, return_inverse=True)
    s_eval = np.log(unique)
    sol = _collapse_ode(float(unique[0]), float(unique[-1]), rtol, t_eval=s_eval)
    alpha = np.exp(sol.y[0] - 0.5 * (math.log(2.0) + s_eval))
    return alpha[inverse].reshape(tau.shape)


def early_prefactor_time(alpha, rtol=1e-12):
    """The tau = T / (k^2 E) at which alpha(tau) of ``early_prefactor_ode`` equals ``alpha`` (paper §4:
    "alpha = 0.65"; Fig. 5): alpha rises strictly from 0 to 1, and the crossing is the terminal event
    ln zeta - (ln 2 + ln tau) / 2 = ln alpha of the same integration, searched up to tau = 1e12."""
    if not 0.0 < alpha < 1.0:
        raise ValueError(f"alpha must lie in (0, 1), got {alpha!r}")

    def reached(s, y):
        return y[0] - 0.5 * (math.log(2.0) + s) - math.log(alpha)
    reached.terminal = True
    reached.direction = 1
    sol = _collapse_ode(1e-12, 1e12, rtol, events=reached)
    if not sol.t_events[0].size:
        raise ValueError(f"alpha = {alpha!r} is not reached for tau <= 1e12")
    return math.exp(float(sol.t_events[0][0]))
