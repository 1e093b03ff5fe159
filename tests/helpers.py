"""Test helpers, one per idea, shared by several test modules (kept out of the library)."""

from __future__ import annotations

import copy
import math

import numpy as np


def rounds_to(value: float, quoted: str) -> bool:
    """``value`` agrees with a figure quoted in the README to the digits quoted: within half a unit of the
    last quoted digit (``"25.3"``: +-0.05; ``"92"``: +-0.5; ``"9.5e-6"``: +-0.05e-6)."""
    mantissa, _, exponent = quoted.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    unit = 10.0 ** (int(exponent or 0) - decimals)
    return abs(value - float(quoted)) <= 0.5 * unit * (1 + 1e-12)


def convergence(coarse: float, medium: float, fine: float) -> tuple[float, float, float]:
    """Three values at N, 2N and 4N nodes: the observed order log2(|coarse - medium| / |medium - fine|), the
    Richardson limit of the two finest for a second-order method, fine + (fine - medium) / 3, and the
    relative distance |medium - limit| / |limit| of the middle resolution from it."""
    order = math.log2(abs(coarse - medium) / abs(medium - fine))
    limit = fine + (fine - medium) / 3.0
    return order, limit, abs(medium - limit) / abs(limit)


# ---------------------------------------------------------------- shared cases

FIG4C = dict(E=44.21033249158251, B=2.834109, k=0.0023265408120765993)
"""The paper's Fig. 4(c) case (l = 35 mm, h0 = 0.18 mm, V100), dimensionless."""
V100 = dict(viscosity=0.096, density=963.0, surface_tension=0.021, tanner_gamma=60.0)
"""Silicone oil V100 as the paper gives it (SI units) and Tanner's Gamma."""


def v100_case(length: float, h0: float = 0.00018) -> dict:
    """(E, B, k) of glass sheets of length ``length`` (m) and gap h0 with V100 (model.md section 1)."""
    from elastocap import params

    d = params.dimensionless(length, h0, params.GLASS.stiffness, V100["viscosity"], V100["density"],
                             V100["surface_tension"], V100["tanner_gamma"])
    return dict(E=d.E, B=d.B, k=d.k)


# ---------------------------------------------------------------- closed forms

def classical_zhat(that):
    """Paper eq. 4.3, That = -Zhat - ln(1 - Zhat), inverted by bracketing (independent of rigid.py): Zhat at
    each That (0 at That = 0)."""
    from scipy.optimize import brentq

    from elastocap.model import rigid_rise_time_hat

    return np.array([0.0 if t == 0 else brentq(lambda z: rigid_rise_time_hat(z) - t, 0.0, 1.0 - 1e-16,
                                               xtol=1e-16, rtol=1e-15) for t in np.ravel(that)])


# ---------------------------------------------------------------- configurations

DELETE = object()
"""A value for :func:`with_setting` that removes the key."""


def with_setting(config: dict, path, value) -> dict:
    """A deep copy of ``config`` with the key at ``path`` (a tuple of keys) set to ``value`` (intermediate
    mappings created as needed), or removed if ``value`` is DELETE."""
    config = copy.deepcopy(config)
    node = config
    for key in path[:-1]:
        node = node.setdefault(key, {})
    if value is DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return config


# ---------------------------------------------------------------- refusals and failures

def assert_refused_by_snakemake(proc, key, wrote_results=False):
    """Snakemake stopped on a bad configuration: non-zero exit, the offending key (or message) in stderr, no
    traceback, and no results written."""
    assert proc.returncode != 0
    assert key in proc.stderr, proc.stderr[-2000:]
    output = proc.stdout + proc.stderr
    assert "Traceback" not in output and 'File "' not in output, output[-3000:]
    assert not wrote_results


def assert_usage_error(proc, argument):
    """The command line refused an argument: exit status 2, one line on stderr naming it, no traceback."""
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert argument in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr


def assert_stopped_by_max_steps(proc, trajectory):
    """`simulate` stopped by --max-steps: exit 1 saying so, no traceback, and the rows so far kept, the last
    one with status max_steps."""
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "max_steps" in proc.stdout + proc.stderr and "Traceback" not in proc.stderr
    assert len(trajectory) > 1
    assert trajectory["status"].iloc[-1] == "max_steps"
    assert (trajectory["status"].iloc[:-1] == "ok").all()


# ---------------------------------------------------------------- an independent static solver

def static_bvp(regime, E, B, zm, zc=0.0, n=60, tol=1e-10, bc_tol=None, max_nodes=20000):
    """The static problem of model.md section 2 solved directly with scipy.integrate.solve_bvp.

    Wet region Z = z0 + (s - z0) xi and dry region Z = s + (1 - s) xi, both on xi in [0, 1]; unknowns
    H..H''' in each; parameters s (and c in III). Boundary conditions: the regime's lower-end conditions,
    continuity of H..H''' at the meniscus, the clamp H(1) = 1, H'(1) = 0 and B s H(s) = 1. No use of the
    Table 1 matching formulas, of any polynomial of exact.py or of collocation. zm, zc are the initial
    guesses; the initial profile is the rigid one, H = 1 / (B zm) at the meniscus, a linear ramp on the wet
    part (from 0 where the tips touch) and up to 1 on the dry part; bc_tol None is solve_bvp's default (tol).
    Returns solve_bvp's result (y[0:4] wet H..H''', y[4:8] dry, p = [s] or [s, c]).
    """
    from scipy.integrate import solve_bvp

    G = B * E
    three = regime == "III"

    def rhs(xi, y, p):
        s, c = p[0], (p[1] if three else 0.0)
        Lw, Ld = s - c, 1.0 - s
        Z = c + Lw * xi
        return np.vstack([Lw * y[1], Lw * y[2], Lw * y[3], -Lw * G * Z,
                          Ld * y[5], Ld * y[6], Ld * y[7], 0.0 * xi])

    def bc(ya, yb, p):
        s = p[0]
        lower = {"I": [ya[2], ya[3]], "II": [ya[0], ya[2]], "III": [ya[0], ya[1], ya[2]]}[regime]
        return np.array(lower + list(yb[:4] - ya[4:]) + [yb[4] - 1.0, yb[5], B * s * yb[0] - 1.0])

    xi = np.linspace(0.0, 1.0, n)
    y0 = np.zeros((8, n))
    h_s = 1.0 / (B * zm)
    y0[0] = (h_s if regime == "I" else 0.0) + (h_s - (h_s if regime == "I" else 0.0)) * xi
    y0[4] = h_s + (1.0 - h_s) * xi
    p0 = [zm, zc] if three else [zm]
    return solve_bvp(rhs, bc, xi, y0, p=np.array(p0), tol=tol, bc_tol=bc_tol, max_nodes=max_nodes)


def fake_contact_outcome(E, E_c=7.3, B=2.0, undecided=()):
    """The ``ContactOutcome`` of a run at E against a sharp threshold at E_c (touching above it, at a finite time);
    a run at an E in ``undecided`` decides nothing (``max_steps``)."""
    import math

    from elastocap.studies.contact_threshold import ContactOutcome

    decided = not any(math.isclose(E, u) for u in undecided)
    touched = decided and E > E_c
    return ContactOutcome(B=B, E=E, k=0.0, contact="sharp", delta=math.nan, n_nodes=41, rtol=1e-6, touched=touched,
                          closure="finite" if touched else "", h_tip_decade_before=math.nan, decided=decided, t_contact=math.nan, h_tip_min=0.1,
                          T_h_tip_min=1.0, h_tip_end=0.1, run_status="equilibrium" if decided else "max_steps",
                          T_end=10.0, zm_end=0.5, static_residual=0.0, static_distance=0.0, verified=decided,
                          n_steps=1)
