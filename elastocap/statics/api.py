"""The public entry point of the statics: :func:`equilibria` (``elastocap.equilibria``, the CLI's
``equilibria``). Importing this module loads no solver; the call does.
"""

from __future__ import annotations

from elastocap.inputs import STATICS as _STATICS

COLLOCATION_NODES = (int(_STATICS["n_nodes"].lo), int(_STATICS["n_nodes"].hi))
"""The collocation node counts per region that the statics accept: the CLI's ``equilibria --n-nodes`` and the
configuration's ``statics.collocation.n_nodes`` (tested against the schema)."""


def equilibria(E, B, *, allow_tensile=False, collocation_only=False, n_nodes=None):
    """Every admissible static equilibrium at one (E, B): a DataFrame with one row per branch.

    The statics of model.md section 2 (paper section 3 with the hydrostatic load, Table 1): in the wet region
    ``0 < Z < Zm`` the plate obeys ``H'''' = -G Z`` (eq. 3.2 with ``p = -rho g z``), the dry region is
    eliminated by the clamp ``H(1) = 1, H'(1) = 0`` (the matching conditions of Table 1), and the Laplace
    condition ``H''''(Zm) = -E / H(Zm)`` reads ``Zm H(Zm) = 1/B``. The lower end is open in regime I
    (``H'' = H''' = 0``), touching in II (``H = H'' = 0``), coalesced on ``0 <= Z <= Zc`` in III; "filled"
    when the liquid reaches the clamp. By default the branches are the exact polynomial roots of each regime,
    each verified by the CasADi collocation of the BVP; ``collocation_only`` finds them by collocation alone
    from a sweep of guesses (the independent check; ``stable`` from two more collocation solves at
    B (1 -+ 1e-4), None only where those do not straddle the branch, as at a fold). ``allow_tensile`` accepts
    tensile tip and edge contact forces (the default admits only compressive ones, ``H'''(0) >= 0``).
    ``n_nodes``: collocation nodes per region.

    Columns, in order, as ``elastocap equilibria --json`` prints them: regime, zm, zc, h_tip, tip_force,
    slope_tip, stable (R(s) = 1 - B s H(s) changes sign from + to -), residual, method, status. No
    admissible branch: an empty frame with these columns. The arguments are checked as on the command line
    (``elastocap.inputs.STATICS``): ``ValueError`` names one outside its range (E above
    ``inputs.MAX_STATICS_E`` among them), ``TypeError`` one of the wrong type.
    """
    import pandas as pd

    from elastocap.inputs import STATICS

    from .branch import JSON_FIELDS
    from .search import equilibria_at

    E, B = STATICS["E"].check(E), STATICS["B"].check(B)
    if n_nodes is not None:
        n_nodes = STATICS["n_nodes"].check(n_nodes)
    rows = equilibria_at(E, B, allow_tensile=allow_tensile, collocation_only=collocation_only, n_nodes=n_nodes)
    return pd.DataFrame(rows, columns=list(JSON_FIELDS))
