"""The public entry point of the dynamics: :func:`simulate` (``elastocap.simulate``, the CLI's ``simulate``).

Importing this module loads no solver; the call imports ``elastocap.dynamics.simulate`` (CasADi, scipy,
pandas) and forwards to it.
"""

from __future__ import annotations


def simulate(E, B, *, k=None, contact=None, delta=None, film_amplitude=None, options=None, profile_times=None,
             analytic_rows=True, monitor=None, **settings):
    """One dynamic run at (E, B, k) from ``Zm = zm0`` to rest, a terminal event or ``t_end``: a
    ``SimulationResult`` (``elastocap.dynamics.simulate``, which this forwards to). It never raises for a
    failed run; the result says why it stopped.

    The free-boundary problem of model.md section 3: the lubrication equation ``H_T + Q_Z = 0``,
    ``Q = -H^3 (P_Z + E B)`` with the plate ``P = H_ZZZZ`` (paper eq. 3.9), the meniscus speed
    ``dZm/dT = -H^2 (H_ZZZZZ + E B)`` at ``Z = Zm`` (eq. 3.8), the boundary conditions of Table 1 with the
    Laplace condition ``P(Zm) = -E cos(theta_d) / H(Zm)``, and Tanner's law ``theta_d^3 = k dZm/dT``
    (eq. 3.3), ``k`` required: 0 for theta_d = 0, as on the command line. It starts from the early-time state
    (eqs. 4.1-4.2) at ``zm0`` (default: 1e-3 where the early-time profile fits, lower for large E).
    ``contact`` is ``"sharp"`` (regimes I/II/III with switches both ways) or ``"film"`` (a residual film of
    thickness ``delta`` in units of h0 with the disjoining pressure ``A[(delta/H)^9 - (delta/H)^3]``,
    ``A = film_amplitude``, default E).

    The numerical settings are ``options`` (a complete ``SolverOptions``, used whole) or, without it, keyword
    ``settings`` by name (``n_nodes``, ``rtol``, ``t_end``, ``zm0``, ``steady_tol``, ``max_steps``, ...; the
    rest ``elastocap.dynamics.options.DEFAULT_SOLVER``'), ``profile_times`` asks for the sheet profiles at given
    times, and ``analytic_rows=False`` leaves out the rows of the rigid rise before the start. ``monitor``, if
    given, is called as ``monitor(T, n_steps, regime)`` after every accepted step; a true return ends the run with
    status ``interrupted`` and its rows so far (the CLI's progress line and Ctrl-C).

    Every argument is checked against its domain (``elastocap.inputs.DYNAMICS``, model.md section 3.8) before
    any solve: ``ValueError`` names an argument outside its range, ``TypeError`` one of the wrong type, an
    unknown setting, a missing ``k``, or both ``options`` and ``settings``.

    ``status`` is ``equilibrium`` only for an end state verified against the statics of its model
    (``result.rest``: the hydrostatic residual and the distance to the static branch, model.md section 3.4);
    ``t_end``, ``max_steps`` and ``max_cpu`` are the limits' own statuses, never a success.

    The result: ``status`` (a ``RunStatus``), ``success``, ``message``, ``trajectory`` (one row per accepted
    step: T, zm, zc, h_tip, regime, tip_force, theta_d, volume, ...), ``profiles`` (T, Z, H, wet) and
    ``events`` as DataFrames, ``rest`` (a ``dynamics.rest.RestCheck``), ``cpu_s``, ``parameters`` and the
    solver counters.
    """
    from .simulate import simulate as run

    return run(E, B, k=k, contact=contact, delta=delta, film_amplitude=film_amplitude, options=options,
               profile_times=profile_times, analytic_rows=analytic_rows, monitor=monitor, **settings)
