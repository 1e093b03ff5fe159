"""Dynamic solver against what it did not produce: closed forms, conservation, convergence, the statics."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy.interpolate import CubicSpline

from helpers import FIG4C, classical_zhat, rounds_to

from elastocap import params
from elastocap.analysis.primitives import first_crossing
from elastocap.dynamics.contact import interior_minimum
from elastocap.dynamics.contact_model import FilmParameters
from elastocap.dynamics.layout import StateLayout, tip_graded_nodes
from elastocap.dynamics.problem import ElastocapillaryProblem, early_state
from elastocap.dynamics.simulate import simulate
from elastocap.dynamics.status import RunStatus
from elastocap.numerics.bdf import bdf_weights, integrate
from elastocap.model import early_profile, rigid_rise_time_hat
from elastocap.rigid import time_to_reach
from elastocap.statics.search import equilibria_at

FIG4A = dict(E=6.90148148148148, B=1.7814399428571428, k=0.023710324236244605)


def numeric(result):
    tr = result.trajectory
    return tr[tr["source"] == "numeric"]


def test_rigid_limit_follows_eq_4_3():
    """E = 1e-5: the classical rise That = -Zhat - ln(1 - Zhat) (eq. 4.3). README: max error 4.0e-6 in Zhat at
    rtol = 1e-8 (8.0e-5 at the default 1e-6: the stepper's global error, not the elasticity, which shifts the
    final height by 1.6e-7 here)."""
    E, B = 1e-5, 2.0
    run = simulate(E, B, k=0.0, contact="sharp", n_nodes=21, rtol=1e-8)
    assert run.status == RunStatus.EQUILIBRIUM
    tr = numeric(run)
    t_hat = tr["T"].to_numpy() * E * B * B
    z_hat = tr["zm"].to_numpy() * B
    exact = classical_zhat(t_hat)
    assert np.max(np.abs(z_hat - exact)) < 4.5e-6
    assert 0 < z_hat[-1] - 1 < 1e-6
    # Zhat = 0.99 at That = 3.6152 (eq. 4.3), located on the dense solution (Hermite with the solver's speed)
    t99 = first_crossing(t_hat, z_hat, 0.99, tr["dzm_dT"].to_numpy() * B / (E * B * B))
    assert abs(t99 - rigid_rise_time_hat(0.99)) < 5e-4


def test_early_times_profile_eq_4_1_and_sqrt_law():
    """Gravity-free start (B = 1e-3, k = 0): Zm = sqrt(2 E T) to 2e-4 and the deflection of eq. 4.1 to 1e-3.

    Converged in time the relative departure from sqrt(2 E T) reaches 1.8e-4 at T = 2e-5 (1.77e-4 with BDF2 at
    rtol 1e-9, 1.79e-4 with order 5 at rtol 1e-8 and 1e-9: the sheets' inward deflection slows the rise); the
    1e-4 quoted before held only through BDF2's time error at rtol 1e-6 (9.5e-5)."""
    E = 1.0
    result = simulate(E, 1e-3, k=0.0, contact="sharp", t_end=2e-5, n_nodes=41, profile_times=[2e-5])
    tr = numeric(result)
    assert np.max(np.abs(tr["zm"] / np.sqrt(2 * E * tr["T"]) - 1)) < 2e-4
    last = result.profiles[result.profiles["T"] == result.profiles["T"].max()]
    wet = last[last["wet"]]
    zm = float(tr["zm"].iloc[-1])
    deflection = 1 - wet["H"].to_numpy()
    expected = 1 - early_profile(wet["Z"].to_numpy(), zm, E)
    assert np.max(np.abs(deflection - expected)) < 1e-3 * np.max(np.abs(expected))


@pytest.mark.parametrize("regime", ["I", "II", "III"])
@pytest.mark.parametrize("film", [None, FilmParameters(0.05, 12.0)])
def test_newton_matrix_is_the_derivative_of_the_residual(regime, film):
    """The automatic-differentiation Jacobian against central differences of the residual, in every regime."""
    if film is not None and regime != "I":
        pytest.skip("the film model has regime-I end conditions only")
    rng = np.random.default_rng(1)
    p = ElastocapillaryProblem(12.0, 2.0, k=0.01, n_nodes=12, regime=regime, film=film)
    lay = p.layout
    y = lay.empty()
    y[lay.field("H")] = 0.5 + 0.3 * rng.random(lay.n_nodes)
    for name in ("slope", "moment", "shear", "pressure"):
        y[lay.field(name)] = rng.normal(size=lay.n_nodes)
    y[lay.izm], y[lay.itheta] = 0.4, 0.3
    if lay.izc is not None:
        y[lay.izc] = 0.05
    a0, hist = 37.0, rng.normal(size=p.m)
    gdot = lambda v: a0 * p.g(0, v) + hist
    A, Bm = p.linearise(0, y, gdot(y))
    J = p.pattern.csr(A + a0 * Bm).toarray()
    J_fd = np.zeros_like(J)
    for i in range(y.size):
        e = np.zeros_like(y)
        e[i] = 1e-6 * max(1.0, abs(y[i]))
        J_fd[:, i] = (p.residual(0, y + e, gdot(y + e)) - p.residual(0, y - e, gdot(y - e))) / (2 * e[i])
    assert np.abs(J - J_fd).max() < 1e-8 * np.abs(J_fd).max()
    rhs = rng.normal(size=y.size)
    x = p.factorise(A + a0 * Bm).solve(rhs)
    # backward error of the bordered banded solve, relative to |J| |x| + |rhs| row by row
    assert np.all(np.abs(J @ x - rhs) <= 1e-12 * (np.abs(J) @ np.abs(x) + np.abs(rhs)))


def test_tip_graded_nodes():
    S = tip_graded_nodes(41)
    assert S[0] == 0 and S[-1] == 1 and np.all(np.diff(S) > 0)
    assert S[1] == pytest.approx(3 / 40**3 * (1 - 2 / 120), rel=1e-12)
    assert (S[-1] - S[-2]) * 40 == pytest.approx(1.0 + 3 / 40, rel=0.01)


def _balance(run):
    """max over the steps of |V(T) - V(T0) - int_T0^T q dT| / (V(T_end) - V(T0)): V the liquid volume
    int_0^Zm H dZ by a cubic spline through each step's wet profile (not the scheme's finite-volume content),
    q the inflow from the bath, integrated by a cubic spline of q T in ln T over the rows (the steps' and those
    interpolated inside them; the trapezoid rule's own error, 6e-4 here, would hide the volume's); at every
    profile (each has a row at its time)."""
    tr = run.trajectory[run.trajectory["source"] != "analytic"]
    T, q = tr["T"].to_numpy(), tr["inflow"].to_numpy()
    wet = run.profiles[run.profiles["wet"]].drop_duplicates(["T", "Z"])
    V = {t: CubicSpline(g["Z"].to_numpy(), g["H"].to_numpy()).integrate(0.0, g["Z"].max())
         for t, g in wet.groupby("T")}
    at = np.flatnonzero(np.isin(T, list(V)))
    assert at[0] == 0 and at[-1] == T.size - 1 and at.size > 100, "profiles from the start to the end"
    V = np.array([V[t] for t in T[at]])
    inflow = CubicSpline(np.log(T), q * T)
    gained = np.array([inflow.integrate(np.log(T[0]), np.log(t)) for t in T[at]])
    return np.max(np.abs((V - V[0]) - gained)) / (V[-1] - V[0])


def test_volume_balance_while_open():
    """Regime I: the liquid volume, int_0^Zm H dZ by quadrature of the profiles, against the inflow from the
    bath integrated over time: within 1e-4 of the volume gained at 41 nodes (measured 5.38e-5), and the
    imbalance is the discretisation's, not a leak: it falls with the grid (measured 3.8x at 81 nodes, 1.41e-5),
    not with rtol (5.30e-5 and 1.34e-5 at rtol 1e-9: at the rtol 1e-8 used here the time error is below it; at
    1e-6 it is not: 6.3e-5 and 2.4e-5, the profiles being interpolated at their due times).
    Also, by construction, the BDF derivative of the scheme's own content (of the order the step used, 2 to 5)
    equals the inflow at every step (to the Newton tolerance of the mass rows, 1e-10 of their BDF terms):
    discrete conservation."""
    often = list(np.geomspace(1e-6, 3e-3, 300))
    run = simulate(**FIG4C, contact="sharp", t_end=3e-3, n_nodes=41, rtol=1e-8, profile_times=often)
    fine = simulate(**FIG4C, contact="sharp", t_end=3e-3, n_nodes=81, rtol=1e-8, profile_times=often)
    assert (numeric(run)["regime"] == "I").all() and run.events.empty
    imbalance, imbalance_fine = _balance(run), _balance(fine)
    assert imbalance < 1e-4 and imbalance_fine < imbalance / 3, (imbalance, imbalance_fine)
    tr = numeric(run)
    T, C, q = tr["T"].to_numpy(), tr["cell_volume"].to_numpy(), tr["inflow"].to_numpy()
    for i in range(2, T.size):
        balanced = []
        for order in range(2, min(5, i) + 1):
            a0, weights = bdf_weights(T[i], T[i - 1:i - order - 1:-1] if i - order - 1 >= 0 else T[i - 1::-1])
            terms = [a0 * C[i]] + [w * C[i - 1 - j] for j, w in enumerate(weights)]
            balanced.append(abs(sum(terms) - q[i]) <= 1e-10 * sum(abs(x) for x in terms))
        assert any(balanced), i


def test_meniscus_moves_as_the_local_kinematic_condition_says():
    """The scheme's meniscus speed comes from global mass conservation; paper eq. 3.8 gives it locally,
    dZm/dT = -H^2 (P_Z + E B) at Zm. The two agree to O(dZ) (one-sided P_Z over the last interval)."""
    E, B, k = FIG4A["E"], FIG4A["B"], FIG4A["k"]
    problem = ElastocapillaryProblem(E, B, k=k, n_nodes=81)
    run = simulate(E, B, k=k, contact="sharp", t_end=0.05, n_nodes=81, profile_times=[0.05])
    last = run.profiles[run.profiles["T"] == run.profiles["T"].max()].drop_duplicates("Z")
    wet = last[last["wet"]]
    Z, H = wet["Z"].to_numpy(), wet["H"].to_numpy()
    tr = numeric(run)
    speed = float(tr["dzm_dT"].iloc[-1])
    assert problem.layout.n_nodes == Z.size
    # P from the plate: P = H'''' of the quintic through the last nodes' H (independent of the solver's P)
    coeff = np.polyfit(Z[-8:] - Z[-1], H[-8:], 5)
    P_Z = 120 * coeff[0]
    local = -H[-1] ** 2 * (P_Z + E * B)
    assert abs(local - speed) < 0.05 * abs(speed)


def test_spatial_order_of_convergence():
    """README: order 2.0 in space (measured 1.98 on 11 / 21 / 41 nodes)."""
    zm = [simulate(11.4, 2.0, k=0.0126, contact="sharp", t_end=0.02, n_nodes=n, rtol=1e-8, profile_times=[])
          .trajectory["zm"].iloc[-1] for n in (11, 21, 41)]
    order = math.log2(abs(zm[1] - zm[0]) / abs(zm[2] - zm[1]))
    assert order > 1.9


def test_temporal_order_of_convergence():
    """Fixed steps h, h/2, h/4 from a common state at T = 1e-4 (BDF1 first step, then BDF2). README: order 1.9
    (measured 1.89)."""
    E, B, k = 11.4, 2.0, 0.0126
    problem = ElastocapillaryProblem(E, B, k=k, n_nodes=31)
    T0 = time_to_reach(1e-3, E, B, k)
    mask = problem.layout.error_mask()
    start = integrate(problem, T0, early_state(problem, 1e-3), 1e-4, rtol=1e-8, atol=1e-11, h0=1e-3 * T0,
                      error_mask=mask)
    assert start.status == "t_end"
    zm = []
    for h in (4e-5, 2e-5, 1e-5):
        run = integrate(problem, start.t, start.y, 1e-3, rtol=1.0, atol=1.0, h0=h, h_max=h, max_ratio=1.0,
                        error_mask=mask)
        assert run.status == "t_end" and run.n_rejected == 0
        zm.append(run.y[problem.layout.izm])
    order = math.log2(abs(zm[1] - zm[0]) / abs(zm[2] - zm[1]))
    assert order > 1.85


@pytest.mark.parametrize("contact", ["sharp", "film"])
def test_fig4a_settles_on_the_static_regime_I_equilibrium(contact):
    """README: within 2e-7 of the static regime-I Zm (sharp 9e-8, film 1.5e-7: the film repels only below
    the gap delta = 0.01, far below this tip gap of 0.66)."""
    result = simulate(**FIG4A, contact=contact, n_nodes=41)
    assert result.status == RunStatus.EQUILIBRIUM
    static = [b for b in equilibria_at(FIG4A["E"], FIG4A["B"]) if b["regime"] == "I"]
    assert len(static) == 1
    final = result.trajectory.iloc[-1]
    assert final["regime"] == "I"
    assert abs(final["zm"] - static[0]["zm"]) < 2e-7
    assert abs(final["h_tip"] - static[0]["h_tip"]) < 3e-6


def test_viscosity_only_sets_the_time_scale():
    """V10/V50/V100 differ in viscosity (and slightly in density): viscosity must drop out of (E, B, k)."""
    oil = params.FLUIDS["V100"]
    runs = [params.dimensionless(25e-3, 0.18e-3, params.GLASS.stiffness, mu, oil.density, oil.surface_tension)
            for mu in (0.0093, 0.048, 0.096)]
    for other in runs[1:]:
        assert (other.E, other.B, other.k) == (runs[0].E, runs[0].B, runs[0].k)
    assert runs[2].tau_ve / runs[0].tau_ve == pytest.approx(0.096 / 0.0093, rel=1e-12)


def test_film_model_approaches_sharp_before_contact_like_delta_cubed():
    """README: at half the sharp contact time Zm(film) - Zm(sharp) = 9.5e-6 (delta = 1e-2) and 9.4e-9 (1e-3)
    at 81 nodes (9.492e-6, 9.447e-9); 9.511e-6 and 9.451e-9 at the 41 nodes here, the same to 4 digits at rtol
    1e-7 and 1e-8. Both runs have a row at exactly that time (a profile time), so no interpolation enters.
    Tested: the README's first figure to the digits quoted (the second, 9.451e-9 at 41 nodes, sits on the
    rounding boundary of the 81-node 9.4e-9), and the ratio against delta^3 (1000; measured 1006 at 41 and 81
    nodes)."""
    sharp = simulate(**FIG4C, contact="sharp", t_end=6e-3, n_nodes=41)
    assert sharp.status == "t_end" and list(sharp.events["kind"]) == ["I->II"]
    half = 0.5 * float(sharp.events["T"].iloc[0])

    def zm_at_half(**model):
        tr = simulate(**FIG4C, **model, t_end=3e-3, n_nodes=41, profile_times=[half]).trajectory
        return float(tr.loc[tr["T"] == half, "zm"].iloc[0])

    s = zm_at_half(contact="sharp")
    diff = {delta: zm_at_half(contact="film", delta=delta) - s for delta in (1e-2, 1e-3)}
    assert rounds_to(diff[1e-2], "9.5e-6"), diff
    assert 900 < diff[1e-2] / diff[1e-3] < 1100, diff


FILM_EQUILIBRIUM_README = {41: ("1.4e-5", "5.3e-5"), 81: ("3.7e-6", "1.4e-5"), 161: ("9.7e-7", "3.5e-6")}
"""README: Fig. 4(c) at delta = 0.01 at rest against the film statics, |dZm| and |dH(0)| at 41 / 81 / 161 nodes."""


def test_film_equilibrium_is_the_film_regularised_static_state():
    """Fig. 4(c) at delta = 0.01 settles (through contact, coalescence and reopening, the same events at every
    resolution) on the collocation solution of the film statics (model.md 3), at the README's figures at 41,
    81 and 161 nodes (measured 1.42e-5 / 3.68e-6 / 9.73e-7 in Zm), converging at second order."""
    from elastocap.statics.collocation import solve_film_continued

    delta = 1e-2
    static = solve_film_continued(FIG4C["E"], FIG4C["B"], delta, FIG4C["E"])
    assert static.status[0] == "ok"
    dzm = []
    for n_nodes, (zm_quoted, tip_quoted) in FILM_EQUILIBRIUM_README.items():
        run = simulate(**FIG4C, contact="film", delta=delta, n_nodes=n_nodes)
        assert run.status == RunStatus.EQUILIBRIUM
        assert list(run.events["kind"]) == ["I->II", "II->III", "III->II"], n_nodes
        final = run.trajectory.iloc[-1]
        assert final["regime"] == "II"
        dzm.append(abs(final["zm"] - static.zm[0]))
        assert rounds_to(dzm[-1], zm_quoted), (n_nodes, dzm[-1])
        assert rounds_to(abs(final["h_tip"] - static.h_tip[0]), tip_quoted), (n_nodes, final["h_tip"])
    assert all(math.log2(coarse / fine) > 1.85 for coarse, fine in zip(dzm, dzm[1:])), dzm


def test_film_equilibrium_at_delta_3e_4():
    """README (towards the sharp limit): the delta = 3e-4 run comes to rest at Zm = 0.57036, on the film
    statics at 0.57037 (collocation); the same events as at delta = 0.01. 41 nodes: 0.570357 (0.570370)."""
    from elastocap.statics.collocation import solve_film_continued

    static = solve_film_continued(FIG4C["E"], FIG4C["B"], 3e-4, FIG4C["E"])
    assert static.status[0] == "ok" and rounds_to(static.zm[0], "0.57037"), static.zm
    run = simulate(**FIG4C, contact="film", delta=3e-4, n_nodes=41)
    assert run.status == RunStatus.EQUILIBRIUM
    assert list(run.events["kind"]) == ["I->II", "II->III", "III->II"]
    assert rounds_to(run.trajectory["zm"].iloc[-1], "0.57036"), run.trajectory["zm"].iloc[-1]


def _first_quiet(T, quantity, tol=1e-6):
    """Index of the first step at which ``quantity`` < tol has held at every step since T/2 or earlier (a rest
    rule applied to a recorded trajectory), or None."""
    quiet = None
    for i, (t, q) in enumerate(zip(T, quantity)):
        if q >= tol:
            quiet = None
        elif quiet is None:
            quiet = t
        elif t >= 2.0 * quiet:
            return i
    return None


def test_rest_is_reached_past_the_seepage_plateau():
    """README: E = 83.46, B = 1.84, delta = 1e-3 (Tanner, h0/l = 0.0072) rests at Zm = 0.7315, its film statics
    (collocation, 0.73148); the previous rule, |dZm/dT| < 1e-6 while T doubles, applied to the same
    trajectory stops inside the seepage plateau at Zm = 0.61 (81 nodes, the default: 0.612 at T = 8.8e4 on the
    steps of plain BDF2 (max_order 2), 0.615 at T = 9.2e4 on the variable-order steps, the rule reading whichever steps
    were taken), where T |dZm/dT| < 1e-6 (today's rule, the run's own stop) does not hold."""
    from elastocap.statics.collocation import solve_film_continued

    E, B, delta = 83.46, 1.84, 1e-3
    static = solve_film_continued(E, B, delta, E)
    assert static.status[0] == "ok" and rounds_to(static.zm[0], "0.7315"), static.zm
    run = simulate(E, B, k=params.tanner_constant(E, 0.0072, 60.0), contact="film", delta=delta, n_nodes=81)
    assert run.status == RunStatus.EQUILIBRIUM
    tr = numeric(run)
    T, zm, speed = tr["T"].to_numpy(), tr["zm"].to_numpy(), np.abs(tr["dzm_dT"].to_numpy())
    assert rounds_to(zm[-1], "0.7315"), zm[-1]
    old = _first_quiet(T, speed)
    assert old is not None and 0.60 < zm[old] < 0.62 and T[old] < 1e-1 * T[-1], (zm[old], T[old])
    assert _first_quiet(T, T * speed) == len(T) - 1


def test_same_inputs_same_trajectory_bit_for_bit():
    a = simulate(11.4, 2.0, k=0.0126, t_end=1e-3, n_nodes=21).trajectory
    b = simulate(11.4, 2.0, k=0.0126, t_end=1e-3, n_nodes=21).trajectory
    pd.testing.assert_frame_equal(a, b, check_exact=True)


def test_a_dynamic_run_is_bit_identical_across_processes(tmp_path):
    """The same simulate command in two fresh interpreters (different hash seeds) writes the same trajectory,
    bit for bit, and the same as this process computes."""
    import subprocess
    import sys

    from conftest import subprocess_env

    args = ["--E", "11.4", "--B", "2", "--k", "0.0126", "--t-end", "1e-3", "--n-nodes", "21"]
    frames = []
    for seed in ("1", "2"):
        out = tmp_path / f"run{seed}.parquet"
        proc = subprocess.run([sys.executable, "-m", "elastocap", "simulate", *args, "--out", str(out)],
                              capture_output=True, text=True, env={**subprocess_env(), "PYTHONHASHSEED": seed},
                              timeout=300)
        assert proc.returncode == 1 and proc.stdout.startswith("t_end: "), proc.stdout + proc.stderr
        frames.append(pd.read_parquet(out))
    pd.testing.assert_frame_equal(frames[0], frames[1], check_exact=True)
    here = simulate(11.4, 2.0, k=0.0126, t_end=1e-3, n_nodes=21).trajectory
    assert np.array_equal(frames[0]["zm"].to_numpy(), here["zm"].to_numpy())
    assert np.array_equal(frames[0]["T"].to_numpy(), here["T"].to_numpy())


@pytest.mark.parametrize("zm0", [1e-3, 0.3])
@pytest.mark.parametrize("h", [1e-8, 1e-4])
def test_newton_matrix_is_well_conditioned(zm0, h):
    """Row-equilibrated Newton matrix of one BDF step at Zm = zm0 (ghost-point FD: 1e19 to 1e30)."""
    problem = ElastocapillaryProblem(11.4, 2.0, k=0.0126, n_nodes=41)
    y = early_state(problem, zm0)
    A, Bm = problem.linearise(0.0, y, np.zeros(problem.m))
    J = problem.pattern.csr(A + (1.0 / h) * Bm).toarray()
    J /= np.abs(J).max(axis=1)[:, None]
    assert np.linalg.cond(J) < 1e12


def test_interior_minimum_is_the_minimum_of_the_smooth_gap():
    """A gap with a known interior minimum, sampled on the tip-graded nodes: the Hermite minimum is located to
    O(dZ^4), independently of where the nodes fall, and the tip (a boundary minimum) is not an interior one."""
    lay = StateLayout(41, "I")
    for centre in (0.31, 0.3137):
        y = lay.empty()
        Z = 0.5 * lay.S
        y[lay.izm] = 0.5
        y[lay.field("H")] = 2e-3 + 3.0 * (Z - centre) ** 2 + 0.2 * Z
        y[lay.field("slope")] = 6.0 * (Z - centre) + 0.2
        exact_Z = centre - 0.2 / 6.0
        exact = 2e-3 + 3.0 * (exact_Z - centre) ** 2 + 0.2 * exact_Z
        assert interior_minimum(lay.unpack(y)) == pytest.approx(exact, abs=1e-12)
    y = lay.empty()
    y[lay.izm] = 0.5
    y[lay.field("H")] = 1e-3 + 0.5 * lay.S
    y[lay.field("slope")] = 1.0
    assert interior_minimum(lay.unpack(y)) == 1.0


def test_filled_when_the_rigid_height_is_above_the_clamp():
    """B < 1: the meniscus reaches the clamp (the static map's 'filled')."""
    run = simulate(0.3, 0.81, k=0.0, contact="sharp", n_nodes=21)
    assert run.status == RunStatus.FILLED and run.success
    assert list(run.events["kind"]) == ["filled"]
    assert run.trajectory["zm"].iloc[-1] == pytest.approx(1 - 1e-4, abs=1e-9)


def test_the_switch_cap_stops_a_run_as_chattering():
    """Fig. 4(c), sharp: touch then reopen; with ``max_switches = 2`` it stops at the second switch as
    chattering, with the rows kept (the other rule, four switches within 1e-4 T, is
    ``test_four_switches_within_1e_4_T_are_chattering``; no configured case meets it)."""
    run = simulate(**FIG4C, contact="sharp", n_nodes=41, t_end=1.0, max_switches=2)
    assert run.status == RunStatus.CHATTERING and not run.success
    assert list(run.events["kind"]) == ["I->II", "II->I"]
    assert run.trajectory["status"].iloc[-1] == "chattering"


@pytest.mark.parametrize("contact, delta", [("sharp", None), ("film", 1e-2)])
def test_stop_at_contact_ends_the_run_at_the_first_contact_of_the_full_run(contact, delta):
    """Fig. 4(c) touches on the way up: with ``stop_at_contact`` the run ends ``contact_reached`` (not a success,
    no rest claimed) at the end of the step that holds the first contact of the same run without it (a film
    label's change is located inside its step), its rows up to there the same."""
    from elastocap.analysis.measures import t_contact

    full = simulate(**FIG4C, contact=contact, delta=delta, n_nodes=41, t_end=0.05)
    stopped = simulate(**FIG4C, contact=contact, delta=delta, n_nodes=41, t_end=0.05, stop_at_contact=True)
    assert stopped.status == RunStatus.CONTACT_REACHED and not stopped.success and not stopped.rest.verified
    first = t_contact(full.trajectory)
    assert first.ok and t_contact(stopped.trajectory).value == first.value
    after = stopped.trajectory["T"] > first.value
    assert after.sum() <= 1
    assert stopped.trajectory["regime"].iloc[-1] in ("II", "III")
    n = len(stopped.trajectory)
    assert stopped.trajectory["zm"].tolist() == full.trajectory["zm"].iloc[:n].tolist()


def test_four_switches_within_1e_4_T_are_chattering():
    from elastocap.dynamics.simulate import rapid_switching

    T = 10.0
    assert rapid_switching([1.0, 9.9995, 9.9996, 9.9998, 9.9999], T)       # the last four span 4e-4 <= 1e-3
    assert not rapid_switching([9.9995, 9.9996, 9.9998], T)                 # three switches only
    assert not rapid_switching([9.990, 9.9996, 9.9998, 9.9999], T)          # span 9.9e-3 > 1e-4 T


def test_edge_released_is_the_zero_of_the_regime_III_edge_force():
    """No configured case reaches III in the sharp model (the sharp runs of the default configuration, and
    E = 120-300 with B = 2-8 at 41 nodes, all end I -> II stalled or in an interior contact before any III),
    so no run exercises ``edge_released``; this checks the event itself: in III it is the edge force
    H'''(Zc+) (the contact reaction) crossing zero downwards, and it ends the run as EDGE_RELEASED, not a
    success."""
    from elastocap.dynamics.contact import reaction, regime_events
    from elastocap.numerics.ivp import crossed

    problem = ElastocapillaryProblem(192.0, 3.9, k=0.00075, n_nodes=12, regime="III")
    (event, target), = [(e, t) for e, t in regime_events(problem) if e.name == "edge_released"]
    assert RunStatus(target) == RunStatus.EDGE_RELEASED and not RunStatus(target).is_success
    rng = np.random.default_rng(4)
    lay = problem.layout
    values = []
    for force in (0.3, -0.2):
        y = lay.empty()
        y[lay.field("H")] = 0.5 + 0.3 * rng.random(lay.n_nodes)
        y[lay.izm], y[lay.izc] = 0.6, 0.1
        y[lay.index(0, "shear")] = force
        assert event.function(0.0, y) == reaction(problem, y) == force
        values.append(event.function(0.0, y))
    assert crossed(event, values[0], values[1], armed=True)
    assert not crossed(event, values[1], values[0], armed=True)


def test_run_status_vocabulary():
    assert {s.value for s in RunStatus if s.is_success} == {"equilibrium", "filled", "stalled_sealed"}
    assert all(s.description for s in RunStatus)
    assert RunStatus("chattering") == "chattering"


def test_newton_failures_at_high_order_do_not_trap_the_step():
    """A sharp run just below the contact threshold (B = 2, eps = -5.5e-3 of the 81-node E_c, the near-threshold
    study's row) whose Newton iteration fails at order 5 for steps above ~3e-10 near T = 1.09: retried at the same
    order, its step stayed there (111,596 steps to rest); a Newton failure now lowers the order, and the run comes
    to rest in a few hundred steps, as it did when every rejection lowered it (425)."""
    E = 11.788174866839556
    run = simulate(E, 2.0, k=params.tanner_constant(E, 0.0072, 60.0), contact="sharp", n_nodes=81, rtol=1e-6,
                   profile_times=[], max_steps=2000)
    assert run.status == RunStatus.EQUILIBRIUM, run.message
    assert run.n_steps < 1000
