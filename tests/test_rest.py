"""At rest means at equilibrium (model.md section 3.4): a run's success is an end state measured against the statics
of its own model, and the collocation film statics (an independent method) are the reference the dynamics must
settle on; slow motion alone stops nothing."""

import math

import pytest

from elastocap.dynamics.rest import DISTANCE_TOL, RESIDUAL_TOL
from elastocap.dynamics.simulate import simulate
from elastocap.dynamics.status import RunStatus
from elastocap.statics.collocation import solve_film_continued

THIN_FILMS = {
    # (E, B, k, delta): fig4c's (E, B) with a thin film, and thin films elsewhere in (E, B);
    # k = 60 (h0/l = 0.0072) / (3 E)
    "E44_B2.8_d1e-4": (44.0, 2.8, 0.0023, 1e-4),
    "E20_B2.5_d1e-4": (20.0, 2.5, 0.0072, 1e-4),
    "E100_B4_d3e-5": (100.0, 4.0, 0.00144, 3e-5),
    "E8_B1.8_d1e-5": (8.0, 1.8, 0.018, 1e-5),
}
NODES = (41, 81)
FILM_STATICS_AGREEMENT = 3e-5
"""|Zm(dynamics at rest) - Zm(collocation film statics)| allowed: the finite-difference grid's error at these
films, measured 1e-7 to 1.6e-5 at 41 nodes and 1e-7 to 9.4e-6 at 81 (the collocation at its default nodes)."""


@pytest.fixture(scope="module", params=sorted(THIN_FILMS))
def thin_film(request):
    E, B, k, delta = THIN_FILMS[request.param]
    static = solve_film_continued([E], [B], [delta], [E])
    assert static.status[0] == "ok"
    runs = {n: simulate(E, B, k=k, contact="film", delta=delta, n_nodes=n, profile_times=[]) for n in NODES}
    return request.param, float(static.zm[0]), runs


def test_thin_films_end_on_the_collocation_film_statics_at_two_resolutions(thin_film):
    name, static_zm, runs = thin_film
    for n, run in runs.items():
        assert run.status == RunStatus.EQUILIBRIUM and run.success, (name, n, run.message)
        assert run.rest.verified and run.rest.residual <= RESIDUAL_TOL and run.rest.distance <= DISTANCE_TOL
        zm = float(run.trajectory["zm"].iloc[-1])
        assert abs(zm - static_zm) < FILM_STATICS_AGREEMENT, (name, n, zm, static_zm)
        assert abs(run.rest.static_zm - zm) <= DISTANCE_TOL


def test_the_film_wait_after_contact_is_not_a_rest():
    """Under the slow-motion test alone the first thin film would stop "at rest" at T = 125 with Zm = 0.4595:
    there the liquid is far from hydrostatic (residual 0.63) and no static state is reached from it. Stopped
    there by t_end the run is not a success and records its residual; run on, it rests at T ~ 1e8 on the film
    statics."""
    E, B, k, delta = THIN_FILMS["E44_B2.8_d1e-4"]
    stopped = simulate(E, B, k=k, contact="film", delta=delta, t_end=125.0, profile_times=[])
    assert stopped.status == RunStatus.T_END and not stopped.success
    assert not stopped.rest.verified and stopped.rest.residual > 0.1
    assert "before a verified equilibrium" in stopped.message and "residual" in stopped.message
    assert float(stopped.trajectory["zm"].iloc[-1]) < 0.5
    full = simulate(E, B, k=k, contact="film", delta=delta, profile_times=[])
    assert full.status == RunStatus.EQUILIBRIUM and float(full.trajectory["T"].iloc[-1]) > 1e7
    assert float(full.trajectory["zm"].iloc[-1]) == pytest.approx(0.5731, abs=1e-3)


def test_a_sealed_rest_is_verified_against_the_trapped_liquids_statics():
    """Sharp model, E = 17, B = 2 (touches, seals in II): stalled_sealed is checked like an equilibrium, with the
    static state of the trapped content; at two resolutions."""
    for n in NODES:
        run = simulate(17.0, 2.0, k=60 * 0.0072 / 51, contact="sharp", n_nodes=n, profile_times=[])
        assert run.status == RunStatus.STALLED_SEALED and run.rest.verified, run.message
        assert run.trajectory["regime"].iloc[-1] in ("II", "III")


def test_every_limit_is_its_own_status_and_never_a_success():
    for settings, status in (({"max_steps": 20}, RunStatus.MAX_STEPS), ({"max_cpu_s": 1e-9}, RunStatus.MAX_CPU),
                             ({"t_end": 0.01}, RunStatus.T_END)):
        run = simulate(11.4, 2.0, k=0.0126, n_nodes=21, profile_times=[], **settings)
        assert run.status == status and not run.success, (settings, run.status)
        assert not run.rest.verified and math.isfinite(run.rest.residual)
        # the last row carries the run's status, but for t_end (model.md section 3.4; README's trajectory table)
        assert run.trajectory["status"].iloc[-1] == ("ok" if status == RunStatus.T_END else status.value)


def test_a_monitor_interrupts_a_run_with_its_rows():
    seen = []

    def monitor(T, n_steps, regime):
        seen.append((T, n_steps, regime))
        return n_steps >= 30

    run = simulate(11.4, 2.0, k=0.0126, n_nodes=21, profile_times=[], monitor=monitor)
    assert run.status == RunStatus.INTERRUPTED and not run.success
    assert seen[-1][1] == 30 and len(run.trajectory) >= 30
    assert [s[2] for s in seen] == ["I"] * len(seen)


def test_large_E_starts_from_the_early_time_state():
    """E = 3000 and 1e4 (the paper's zm0 = 1e-3 would have pulled the tips halfway shut): the start is lowered to
    0.3 / E and the run ends verified."""
    for E in (3000.0, 1e4):
        run = simulate(E, 2.0, k=0.01, n_nodes=41, profile_times=[])
        assert run.parameters["zm0"] == pytest.approx(0.3 / E)
        assert run.status == RunStatus.EQUILIBRIUM and run.rest.verified, run.message
