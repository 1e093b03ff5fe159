"""Is an end state a static equilibrium of its own model? (model.md section 3.4)

A run's end state is measured against the statics of the discretised problem it was integrated with, never
inferred from slow motion. Two numbers decide it:

* the **hydrostatic residual** ``r = max_i |P_i - P(Zm) - E B (Zm - Z_i)| / |P(Zm)|`` over the wet nodes: at a
  static equilibrium no liquid moves, so every face flux ``-H^3 (P_Z + E B)`` vanishes and the pressure is
  hydrostatic from the meniscus down; where the tips are open the bath pressure ``P(0) = 0`` then gives
  ``P(Zm) = -E B Zm`` as well, the Laplace condition at rest (paper Table 1). ``|P(Zm)| = E cos(theta_d)/H(Zm)``
  is the capillary pressure, the scale of every pressure in the problem;
* the **distance to the nearest static branch**, ``|Zm - Zm_s|``: ``Zm_s`` is the static state of the same
  discretisation that the end state relaxes to (``static_state``: a backward-Euler step of practically infinite
  length, whose end is steady and hydrostatic). In the sealed regimes of the sharp model (II, III) the liquid is
  trapped, and the scheme conserves it, so the static state is the one with the end state's liquid content.

``RESIDUAL_TOL`` and ``DISTANCE_TOL`` are stated and justified in model.md section 3.4.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

RESIDUAL_TOL = 1e-4
"""Largest hydrostatic residual of a verified equilibrium (relative to the capillary pressure)."""
DISTANCE_TOL = 1e-4
"""Largest |Zm - Zm_s| of a verified equilibrium, Zm in units of l."""
NEWTON_MAX_ITER = 60
DAMPING_HALVINGS = 30
NEWTON_TOL = 1e-12
STEP_TO_REST = 1e8
"""The step to rest (``static_state``) in units of max(T, 1)."""
STATIC_RESIDUAL = 1e-6
"""The hydrostatic residual below which the end of the step to rest counts as a static state (it is 1e-8 or less
where Newton converges)."""


@dataclass(frozen=True)
class RestCheck:
    """The measured relation of a state to the statics of its model: ``residual`` (hydrostatic, relative),
    ``distance`` (|Zm - Zm_s|, inf where no static state was found), ``static_zm`` (NaN then), ``verified``
    (both within their tolerances) and ``reason`` (why not, empty when verified)."""

    residual: float
    distance: float
    static_zm: float
    verified: bool
    reason: str = ""

    def as_dict(self) -> dict:
        """The columns every table of runs records: ``static_residual``, ``static_distance``, ``rest_zm`` (Zm_s)
        and ``verified``."""
        return {"static_residual": self.residual, "static_distance": self.distance, "rest_zm": self.static_zm,
                "verified": self.verified}


UNCHECKED = RestCheck(math.nan, math.nan, math.nan, False, "no end state to check")


def hydrostatic_residual(problem, y) -> float:
    """``r`` of the module docstring at the state y."""
    u = problem.unpack(y)
    P = u.pressure
    scale = abs(P[-1])
    if not (scale > 0 and np.all(np.isfinite(P))):
        return math.inf
    return float(np.max(np.abs(P - P[-1] - problem.G * (u.zm - u.Z))) / scale)


def static_state(problem, y, T):
    """The static state nearest y: one backward-Euler step of length ``STEP_TO_REST`` * max(T, 1) from y, solved by
    Newton's method on the stepper's own factorisation (``problem.factorise``). A step that long leaves every
    mode of the linearised motion damped by ``1 / (1 + lambda h)``, so its end is the steady state that y relaxes
    to; the scheme conserves the liquid content exactly, so in the sealed regimes it is the steady state with y's
    content. (state, message), the state None where Newton does not converge or the end is not hydrostatic."""
    h = STEP_TO_REST * max(T, 1.0)
    a0 = 1.0 / h
    g0 = problem.g(T, y)
    ghist = -a0 * g0
    x = np.array(y, dtype=float)
    for _ in range(NEWTON_MAX_ITER):
        R, g = problem.bdf_residual(T, x, a0, ghist)
        A, Bm = problem.linearise(T, x, a0 * g + ghist)
        with np.errstate(all="ignore"):
            dx = problem.factorise(A + a0 * Bm).solve(R)
        if not np.all(np.isfinite(dx)):
            return None, "the step to rest is singular at the end state"
        for _ in range(DAMPING_HALVINGS):
            if problem.admissible(T, x - dx):
                break
            dx = 0.5 * dx
        else:
            return None, "Newton on the step to rest left the admissible states"
        x = x - dx
        if np.max(np.abs(dx)) <= NEWTON_TOL * max(1.0, np.max(np.abs(x))):
            if hydrostatic_residual(problem, x) > STATIC_RESIDUAL:
                return None, "the step to rest ended on a state that is not hydrostatic"
            return x, ""
    return None, f"Newton on the step to rest did not converge in {NEWTON_MAX_ITER} iterations"


def check_rest(problem, y, T) -> RestCheck:
    """The state y at time T against the statics of ``problem`` (module docstring)."""
    residual = hydrostatic_residual(problem, y)
    static, message = static_state(problem, y, T)
    zm = float(y[problem.layout.izm])
    if static is None:
        return RestCheck(residual, math.inf, math.nan, False, message)
    zm_s = float(static[problem.layout.izm])
    distance = abs(zm - zm_s)
    reasons = []
    if not residual <= RESIDUAL_TOL:
        reasons.append(f"hydrostatic residual {residual:.3g} > {RESIDUAL_TOL:g}")
    if not distance <= DISTANCE_TOL:
        reasons.append(f"Zm = {zm:.6g} is {distance:.3g} from the static Zm = {zm_s:.6g}")
    return RestCheck(residual, distance, zm_s, not reasons, "; ".join(reasons))
