"""Dynamic solver against what it did not produce: closed forms, conservation, convergence, the statics."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy.optimize import brentq

from elastocap import params
from elastocap.dynamics.problem import ElastocapillaryProblem
from elastocap.dynamics.simulate import early_state, error_mask, simulate
from elastocap.dynamics.stepper import integrate
from elastocap.model import early_profile, rigid_rise_time_hat
from elastocap.rigid import time_to_reach
from elastocap.statics.search import equilibria_at

FIG4A = dict(E=6.90148148148148, B=1.7814399428571428, k=0.023710324236244605)
FIG4C = dict(E=44.21033249158251, B=2.834109, k=0.0023265408120765993)


def numeric(result):
    tr = result.trajectory
    return tr[tr["source"] == "numeric"]


@pytest.fixture(scope="module")
def rigid_run():
    return simulate(1e-3, 2.0, k=0.0, t_end=2e4, n_nodes=21)


@pytest.fixture(scope="module")
def fig4c_run():
    return simulate(**FIG4C, t_end=0.02, n_nodes=41)


def test_rigid_limit_follows_eq_4_3(rigid_run):
    E, B = 1e-3, 2.0
    tr = numeric(rigid_run)
    t_hat = tr["T"].to_numpy() * E * B * B
    z_hat = tr["zm"].to_numpy() * B
    exact = np.array([brentq(lambda z: rigid_rise_time_hat(z) - th, 1e-14, 1 - 1e-15) for th in t_hat])
    assert np.max(np.abs(z_hat - exact)) < 2e-3
    t99 = np.interp(0.99, z_hat, t_hat)
    assert abs(t99 - 3.6) < 0.02
    assert rigid_run.status == "equilibrium"


def test_early_times_profile_eq_4_1_and_sqrt_law():
    E = 1.0
    result = simulate(E, 1e-3, k=0.0, t_end=2e-5, n_nodes=41, profile_times=[2e-5])
    tr = numeric(result)
    ratio = tr["zm"] / np.sqrt(2 * E * tr["T"])
    assert np.max(np.abs(ratio - 1)) < 2e-3
    last = result.profiles[result.profiles["T"] == result.profiles["T"].max()]
    wet = last[last["wet"]]
    zm = float(tr["zm"].iloc[-1])
    deflection = 1 - wet["H"].to_numpy()
    expected = 1 - early_profile(wet["Z"].to_numpy(), zm, E)
    assert np.max(np.abs(deflection - expected)) < 1e-2 * np.max(np.abs(expected))


def test_volume_balance_while_open_and_sealed_after_contact(fig4c_run):
    tr = numeric(fig4c_run)
    open_ = tr[tr["regime"] == "I"]
    T, C, q = open_["T"].to_numpy(), open_["cell_volume"].to_numpy(), open_["inflow"].to_numpy()
    # discrete: the BDF2 derivative of the conserved content equals the face flux at every step (from step 2)
    h, hp = T[2:] - T[1:-1], T[1:-1] - T[:-2]
    w = h / hp
    dC = ((1 + 2 * w) / (h * (1 + w))) * C[2:] - ((1 + w) / h) * C[1:-1] + (w * w / (h * (1 + w))) * C[:-2]
    assert np.max(np.abs(dC - q[2:]) / np.abs(q[2:])) < 1e-7
    # continuous: the trapezoid-in-time integral of the inflow accounts for the volume gained
    gained = np.concatenate([[0.0], np.cumsum(0.5 * (q[1:] + q[:-1]) * np.diff(T))])
    assert np.max(np.abs((C - C[0]) - gained)) < 1e-3 * (C.max() - C[0])
    sealed = tr[tr["regime"] == "II"]
    assert len(sealed) > 20
    assert np.ptp(sealed["volume"].to_numpy()) < 1e-9 * sealed["volume"].iloc[0]


def test_contact_event_located_in_time(fig4c_run):
    ev = fig4c_run.events
    assert list(ev["kind"][:1]) == ["I->II"]
    tr = numeric(fig4c_run)
    at = tr[tr["T"] == ev["T"].iloc[0]]
    assert abs(at["h_tip"].iloc[0]) < 1e-12
    before = tr[tr["T"] < ev["T"].iloc[0]]
    assert before["h_tip"].min() > 0
    after = tr[tr["regime"] == "II"]
    assert (after["tip_force"].iloc[1:] > 0).all()


def test_every_accepted_step_converged_to_1e_10(fig4c_run, rigid_run):
    for run in (fig4c_run, rigid_run):
        res = numeric(run)["newton_residual"].dropna()
        assert len(res) > 50 and res.max() < 1e-10


def test_spatial_order_of_convergence():
    zm = [simulate(11.4, 2.0, k=0.0126, t_end=0.02, n_nodes=n, rtol=1e-7, profile_times=[])
          .trajectory["zm"].iloc[-1] for n in (11, 21, 41)]
    order = math.log2(abs(zm[1] - zm[0]) / abs(zm[2] - zm[1]))
    assert order > 1.8


def test_temporal_order_of_convergence():
    """Fixed steps h, h/2, h/4 from a common state at T = 1e-4 (BDF1 first step, then BDF2)."""
    E, B, k = 11.4, 2.0, 0.0126
    problem = ElastocapillaryProblem(E, B, k=k, n_intervals=30)
    T0 = time_to_reach(1e-3, E, B, k)
    mask = error_mask(problem)
    start = integrate(problem, T0, early_state(problem, 1e-3), 1e-4, rtol=1e-8, atol=1e-11, h0=1e-3 * T0,
                      error_mask=mask)
    assert start.status == "t_end"
    zm = []
    for h in (4e-5, 2e-5, 1e-5):
        run = integrate(problem, start.t, start.y, 1e-3, rtol=1.0, atol=1.0, h0=h, h_max=h, max_ratio=1.0,
                        error_mask=mask)
        assert run.status == "t_end" and run.n_rejected == 0
        zm.append(run.y[problem.izm])
    order = math.log2(abs(zm[1] - zm[0]) / abs(zm[2] - zm[1]))
    assert order > 1.8


def test_fig4a_settles_on_the_static_regime_I_equilibrium():
    result = simulate(**FIG4A, t_end=1e3, n_nodes=41)
    assert result.status == "equilibrium"
    static = [b for b in equilibria_at(FIG4A["E"], FIG4A["B"]) if b["regime"] == "I"]
    assert len(static) == 1
    final = result.trajectory.iloc[-1]
    assert abs(final["zm"] - static[0]["zm"]) < 1e-4
    assert abs(final["h_tip"] - static[0]["h_tip"]) < 1e-4


def test_viscosity_only_sets_the_time_scale():
    """V10/V50/V100 differ in viscosity (and slightly in density): viscosity must drop out of (E, B, k)."""
    oil = params.FLUIDS["V100"]
    runs = [params.dimensionless(25e-3, 0.18e-3, params.GLASS.stiffness, mu, oil.density, oil.surface_tension)
            for mu in (0.0093, 0.048, 0.096)]
    for other in runs[1:]:
        assert (other.E, other.B, other.k) == (runs[0].E, runs[0].B, runs[0].k)
    assert runs[2].tau_ve / runs[0].tau_ve == pytest.approx(0.096 / 0.0093, rel=1e-12)
    assert runs[2].tau_r / runs[0].tau_r == pytest.approx(0.096 / 0.0093, rel=1e-12)


def test_film_model_agrees_with_sharp_before_contact(fig4c_run):
    film = simulate(**FIG4C, contact="film", delta=1e-3, t_end=2e-3, n_nodes=41)
    assert film.success
    t_contact = fig4c_run.events["T"].iloc[0]
    sharp = numeric(fig4c_run)
    f = numeric(film)
    T = f["T"][(f["T"] < 0.5 * t_contact)].to_numpy()
    diff = np.interp(T, f["T"], f["zm"]) - np.interp(T, sharp["T"], sharp["zm"])
    assert np.max(np.abs(diff)) < 1e-4


def test_film_equilibrium_is_the_film_regularised_static_state():
    """The film run settles (delta = 0.05) on the collocation solution of the film statics (model.md 3)."""
    from elastocap.statics.collocation import solve_film_continued

    delta = 0.05
    run = simulate(**FIG4C, contact="film", delta=delta, t_end=1e4, n_nodes=41, steady_tol=1e-8)
    assert run.status == "equilibrium"
    static = solve_film_continued(FIG4C["E"], FIG4C["B"], delta, FIG4C["E"])
    assert static.status[0] == "ok"
    final = run.trajectory.iloc[-1]
    # n_nodes = 41 is second order: 3.9e-4 in zm here, 1.1e-4 at 81 nodes (closing note)
    assert abs(final["zm"] - static.zm[0]) < 1e-3
    assert abs(final["h_tip"] - static.h_tip[0]) < 3e-3
    assert final["h_tip"] > 0


def test_same_inputs_same_trajectory_bit_for_bit():
    a = simulate(11.4, 2.0, k=0.0126, t_end=1e-3, n_nodes=21).trajectory
    b = simulate(11.4, 2.0, k=0.0126, t_end=1e-3, n_nodes=21).trajectory
    pd.testing.assert_frame_equal(a, b, check_exact=True)


@pytest.mark.parametrize("zm0", [1e-3, 0.3])
@pytest.mark.parametrize("h", [1e-8, 1e-4])
def test_newton_matrix_is_well_conditioned(zm0, h):
    """Row-equilibrated Newton matrix of one BDF step at Zm = zm0 (ghost-point FD: 1e19 to 1e30)."""
    problem = ElastocapillaryProblem(11.4, 2.0, k=0.0126, n_intervals=40)
    y = early_state(problem, zm0)
    Ry, Rg = problem.jacobians(0.0, y, np.zeros(problem.m))
    J = (Ry + (1.0 / h) * (Rg @ problem.g_jacobian(0.0, y))).toarray()
    J /= np.abs(J).max(axis=1)[:, None]
    assert np.linalg.cond(J) < 1e9


def test_interior_contact_is_an_event_at_the_contact_gap():
    """E = 300, B = 5: the sheets close above open tips; the run stops there with its own status."""
    from elastocap.dynamics.contact import INTERIOR_CONTACT_GAP

    run = simulate(300.0, 5.0, k=0.0, t_end=5.0, n_nodes=80)
    assert run.status == "interior_contact" and not run.success
    last = run.trajectory.iloc[-1]
    assert last["status"] == "interior_contact" and last["h_tip"] > INTERIOR_CONTACT_GAP
    assert abs(last["h_min"] - INTERIOR_CONTACT_GAP) < 1e-9
    assert list(run.events["kind"]) == ["interior_contact"]
