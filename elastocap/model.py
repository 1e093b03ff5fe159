"""The dimensionless elastocapillary-rise problem shared by the statics and the dynamics.

Variables (model.md section 1): H = h/h0, Z = z/l, Zm = zm/l, T = t/tau_ve. Parameters: the
elastocapillary number E, the Bond number B, the elastogravity number G = B E, the Tanner constant k.
"""

from __future__ import annotations

import numpy as np

REGIMES = ("I", "II", "III")
CONTACT_REGIMES = ("II", "III")
"""The regimes in which the sheets touch (the tips in II, a coalesced zone in III)."""
CONTACT_MODELS = ("sharp", "film")
"""How touching sheets are modelled: sharp contact with regimes I/II/III, or a residual film (model.md section 3)."""
FILLED = "filled"


def elastogravity_number(E, B):
    """G = B E (paper section 2.1)."""
    return B * E


def rigid_rise_time_hat(zhat):
    """Classical rigid rise with theta_d = 0 (paper eq. 4.3): That = -Zhat - ln(1 - Zhat)."""
    zhat = np.asarray(zhat, dtype=float)
    return -zhat - np.log1p(-zhat)


def early_profile(Z, zm, E):
    """Early-time wet-region profile (paper eq. 4.1), valid while the deflection is small."""
    Z = np.asarray(Z, dtype=float)
    return (1.0 - E * Z**5 / (120.0 * zm)
            + (zm**3 / 8.0 - zm**2 / 3.0 + zm / 4.0) * E * Z
            + (zm / 6.0 - zm**3 / 30.0 - 1.0 / 6.0) * E * zm)


def tanner_angle(speed, k):
    """Tanner's law made dimensionless (paper eq. 3.3): theta_d = (k dZm/dT)^(1/3), capped at pi/2.

    A receding meniscus (speed < 0) is given theta_d = 0: the law describes advancing wetting only.
    """
    speed = np.asarray(speed, dtype=float)
    return np.minimum(np.cbrt(np.maximum(k * speed, 0.0)), np.pi / 2)


def disjoining_pressure(H, delta, amplitude, n=9, m=3):
    """Repulsive film pressure Pi(H) = A[(delta/H)^n - (delta/H)^m] (Hosoi & Mahadevan 2004).

    Positive (pushing the sheets apart) for H < delta and zero at H = delta; it enters the plate load as
    H'''' = p + Pi(H), with p the liquid pressure, so that touching sheets keep a film of order delta.
    H may be a number, a numpy array or a CasADi symbol.
    """
    r = delta / H
    return amplitude * (r**n - r**m)
