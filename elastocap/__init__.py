"""elastocap: elastocapillary rise between two flexible sheets clamped at their tops.

Reproduces and extends Duprat, Aristoff & Stone (2011), J. Fluid Mech. 679, "Dynamics of
elastocapillary rise". The physics lives in this package; Snakemake lives in ``workflow/``.

The public API, the same functions the command line runs (``python -m elastocap params | equilibria |
simulate``):

* :func:`parameters`: a dimensional set-up -> E, B, G, k and the scales (model.md section 1);
* :func:`equilibria`: every admissible static branch at one (E, B), a DataFrame (model.md section 2);
* :func:`simulate`: one dynamic run, a :class:`SimulationResult` (model.md section 3).

``import elastocap`` loads none of the solvers (CasADi, scipy, pandas): each function imports what it needs
when it is called, and the result types (``SimulationResult``, ``RunStatus``, ``Dimensionless``,
``SolverOptions``) are loaded on first access.
"""

__version__ = "0.1.0"

__all__ = ["parameters", "equilibria", "simulate", "Dimensionless", "SimulationResult", "RunStatus",
           "SolverOptions"]

_LAZY = {
    "Dimensionless": "elastocap.params",
    "SimulationResult": "elastocap.dynamics.simulate",
    "RunStatus": "elastocap.dynamics.status",
    "SolverOptions": "elastocap.dynamics.options",
}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'elastocap' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


def parameters(length, h0, *, stiffness=None, fluid=None, viscosity=None, density=None, surface_tension=None,
               tanner_gamma=None):
    """The dimensionless numbers and scales of one dimensional set-up (SI units), as ``params.Dimensionless``.

    Paper section 2.1, eqs. (2.1)-(2.2), and model.md section 1:
    ``l_cg = gamma/(rho g h0)``, ``l_ec = (Bs h0^2/gamma)^(1/4)``, ``l_eg = (Bs h0/(rho g))^(1/5)``;
    ``B = l/l_cg``, ``E = (l/l_ec)^4``, ``G = B E``; the rigid rise time ``tau_r = 3 mu gamma/(h0^3 (rho g)^2)``
    and the visco-elastic time ``tau_ve = 3 mu l^6/(Bs h0^3) = B^2 E tau_r`` (paper section 2.3); and the
    Tanner constant ``k = Gamma h0/(3 E l)`` of Tanner's law (paper eq. 3.3) made dimensionless,
    ``theta_d^3 = k dZm/dT``.

    ``length`` is the sheet length l, ``h0`` half the clamped gap (m). ``stiffness`` is the bending stiffness
    per unit width Bs (N m; default the paper's glass, ``params.GLASS``). The liquid is either ``fluid``, a
    preset name (``"V10"``, ``"V50"``, ``"V100"``, paper section 2.1) or a ``params.Fluid``, or all three of
    ``viscosity`` (Pa s), ``density`` (kg/m^3), ``surface_tension`` (N/m). ``tanner_gamma`` is Tanner's
    Gamma (default ``params.TANNER_GAMMA`` = 60; 0 for no dynamic contact angle).

    Returns the frozen ``Dimensionless`` record (fields E, B, G, k, l_cg, l_ec, l_eg, tau_r, tau_ve, length,
    h0; ``.as_dict()`` is what ``elastocap params --json`` prints). Raises ``ValueError`` for a non-positive
    or non-finite input, an unknown fluid, or a liquid given both ways or incompletely.
    """
    from . import params

    liquid = params.resolve_fluid(fluid, viscosity, density, surface_tension)
    return params.dimensionless(
        length, h0, params.GLASS.stiffness if stiffness is None else stiffness, liquid.viscosity,
        liquid.density, liquid.surface_tension, params.TANNER_GAMMA if tanner_gamma is None else tanner_gamma)


def equilibria(E, B, *, allow_tensile=False, collocation_only=False, n_nodes=None):
    """Every admissible static equilibrium at one (E, B): a DataFrame with one row per branch.

    The statics of model.md section 2 (paper section 3 with the hydrostatic load, Table 1): in the wet region
    ``0 < Z < Zm`` the plate obeys ``H'''' = -G Z`` (eq. 3.2 with ``p = -rho g z``), the dry region is
    eliminated by the clamp ``H(1) = 1, H'(1) = 0`` (the matching conditions of Table 1), and the Laplace
    condition ``H''''(Zm) = -E / H(Zm)`` reads ``Zm H(Zm) = 1/B``. The lower end is open in regime I
    (``H'' = H''' = 0``), touching in II (``H = H'' = 0``), coalesced on ``0 <= Z <= Zc`` in III; "filled"
    when the liquid reaches the clamp. By default the branches are the exact polynomial roots of each regime,
    each verified by the CasADi collocation of the BVP; ``collocation_only`` finds them by collocation alone
    from a sweep of guesses (the independent check; ``stable`` is then None). ``allow_tensile`` accepts
    tensile tip and edge contact forces (the default admits only compressive ones, ``H'''(0) >= 0``).
    ``n_nodes``: collocation nodes per region.

    Columns, in order, as ``elastocap equilibria --json`` prints them: regime, zm, zc, h_tip, tip_force,
    slope_tip, stable (R(s) = 1 - B s H(s) changes sign from + to -), residual, method, status. No
    admissible branch: an empty frame with these columns. Raises ``ValueError`` for E or B not positive and
    finite, or E above the largest supported (``config.MAX_STATICS_E``).
    """
    import math
    from numbers import Real

    import pandas as pd

    from .config import MAX_STATICS_E
    from .statics.branch import JSON_FIELDS
    from .statics.search import equilibria_at

    for name, value in (("E", E), ("B", B)):
        if not (isinstance(value, Real) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    if E > MAX_STATICS_E:
        raise ValueError(f"E = {E:g} is above the largest supported E ({MAX_STATICS_E:g})")
    rows = equilibria_at(E, B, allow_tensile=allow_tensile, collocation_only=collocation_only, n_nodes=n_nodes)
    return pd.DataFrame(rows, columns=list(JSON_FIELDS))


def simulate(E, B, *, k=0.0, contact=None, delta=None, film_amplitude=None, options=None, **settings):
    """One dynamic run at (E, B, k) from ``Zm = zm0`` to rest, a terminal event or ``t_end``: a
    ``SimulationResult`` (``elastocap.dynamics.simulate``). It never raises for a failed run; the result
    says why it stopped.

    The free-boundary problem of model.md section 3: the lubrication equation ``H_T + Q_Z = 0``,
    ``Q = -H^3 (P_Z + E B)`` with the plate ``P = H_ZZZZ`` (paper eq. 3.9), the meniscus speed
    ``dZm/dT = -H^2 (H_ZZZZZ + E B)`` at ``Z = Zm`` (eq. 3.8), the boundary conditions of Table 1 with the
    Laplace condition ``P(Zm) = -E cos(theta_d) / H(Zm)``, and Tanner's law ``theta_d^3 = k dZm/dT``
    (eq. 3.3; ``k = 0`` for theta_d = 0). It starts from the early-time state (eqs. 4.1-4.2) at ``zm0``.
    ``contact`` is ``"sharp"`` (regimes I/II/III with switches both ways) or ``"film"`` (a residual film of
    thickness ``delta`` in units of h0 with the disjoining pressure ``A[(delta/H)^9 - (delta/H)^3]``,
    ``A = film_amplitude``, default E).

    Settings not given come from ``options`` (a ``SolverOptions``), default
    ``elastocap.dynamics.options.DEFAULTS``; keyword ``settings`` override it by name (``n_nodes``,
    ``rtol``, ``t_end``, ``zm0``, ``steady_tol``, ``max_steps``, ...), and ``profile_times`` asks for the
    sheet profiles at given times. Raises ``TypeError`` for an unknown setting.

    The result: ``status`` (a ``RunStatus``), ``success``, ``message``, ``trajectory`` (one row per accepted
    step: T, zm, zc, h_tip, regime, tip_force, theta_d, volume, ...), ``profiles`` (T, Z, H, wet) and
    ``events`` as DataFrames, ``parameters`` and the solver counters.
    """
    from .dynamics.simulate import simulate as run

    return run(E, B, k=k, contact=contact, delta=delta, film_amplitude=film_amplitude, options=options,
               **settings)
