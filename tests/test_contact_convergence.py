"""After contact: the statuses and event times of the sharp model converge with the grid (issue: contact
dynamics that converge). Each case is run at 41, 81 and 161 nodes; a status or an event sequence that changed
with the grid would be an artefact, and the event times must converge at second order.

Measured (README, results table "Contact in the sharp model"): observed orders 1.92 to 2.19; at 81 nodes the
first contacts are within 0.13-0.31 % of the Richardson limit, II -> I within 1.6 %, the interior contact
within 0.39 %. The tests below bound them at order >= 1.85 and at 0.4 %, 2 % and 0.5 % respectively.

* E = 12.5, B = 2 (Tanner, h0/l = 0.0072), first contact: T = 0.109995 / 0.109469 / 0.109340 / 0.109308 at
  41 / 81 / 161 / 321 nodes;
* Fig. 4(c) sharp: contact, reopening (II -> I), interior contact; V100, l = 30 mm and E = 17, B = 2: contact,
  then the sealed stall below the static state;
* Fig. 4(b): no contact, closest approach min H(0) = 0.139129 / 0.138943 / 0.138895;
* the contact threshold at B = 2 lies between E = 11.848 and 11.863 at 41 and 81 nodes.
"""

import math

import pytest

from elastocap import params
from elastocap.dynamics.simulate import simulate
from elastocap.dynamics.status import RunStatus
from elastocap.statics.search import equilibria_at

CASES = {
    "fig4c": dict(E=44.21033249158251, B=2.834109, k=0.0023265408120765993),
    "E17_B2": dict(E=17.0, B=2.0, k=0.00847),
    "V100_l30": (lambda d: dict(E=d.E, B=d.B, k=d.k))(
        params.dimensionless(0.030, 0.00018, params.GLASS.stiffness, 0.096, 963.0, 0.021, 60.0)),
}
EXPECTED = {
    "fig4c": (RunStatus.INTERIOR_CONTACT, ["I->II", "II->I", "interior_contact"]),
    "E17_B2": (RunStatus.STALLED_SEALED, ["I->II"]),
    "V100_l30": (RunStatus.STALLED_SEALED, ["I->II"]),
}
NODES = (41, 81, 161)
LIMIT_FRACTION = {"I->II": 0.004, "II->I": 0.02, "interior_contact": 0.005}
"""How far the 81-node event time may lie from the Richardson limit of 81 and 161 nodes, per event kind."""


@pytest.fixture(scope="module", params=sorted(CASES))
def ladder(request):
    case = CASES[request.param]
    return request.param, [simulate(**case, contact="sharp", n_nodes=n) for n in NODES]


def test_status_and_event_sequence_agree_at_every_resolution(ladder):
    name, runs = ladder
    status, kinds = EXPECTED[name]
    for run in runs:
        assert run.status == status, (name, run.message)
        assert list(run.events["kind"]) == kinds, name


def test_event_times_converge_at_second_order(ladder):
    """Every event time: the differences 41 -> 81 -> 161 shrink at order >= 1.85, and 81 nodes are within
    ``LIMIT_FRACTION`` of the Richardson extrapolation of 81 and 161."""
    name, runs = ladder
    times = [run.events["T"].to_numpy() for run in runs]
    for j, kind in enumerate(runs[0].events["kind"]):
        t41, t81, t161 = (t[j] for t in times)
        order = math.log2(abs(t41 - t81) / abs(t81 - t161))
        assert order >= 1.85, (name, kind, t41, t81, t161)
        limit = t161 + (t161 - t81) / 3.0
        assert abs(t81 - limit) <= LIMIT_FRACTION[kind] * limit, (name, kind, t81, limit)


def test_end_state_agrees(ladder):
    """The height at which the run ends (stall or interior contact) agrees to 1e-4 between 81 and 161 nodes; a
    sealed stall ends below every static equilibrium at its (E, B) (no liquid enters once the tips seal)."""
    name, runs = ladder
    zm = [run.trajectory["zm"].iloc[-1] for run in runs]
    assert abs(zm[1] - zm[2]) < 1e-4 and abs(zm[0] - zm[2]) < 3e-4, (name, zm)
    if EXPECTED[name][0] == RunStatus.STALLED_SEALED:
        static = [b["zm"] for b in equilibria_at(CASES[name]["E"], CASES[name]["B"])]
        assert static and max(zm) < min(static) - 0.1, (name, zm, static)


def test_first_contact_converges_at_second_order():
    """E = 12.5, B = 2 with Tanner (Gamma = 60, h0/l = 0.0072): on a uniform grid this contact time converged
    at order 0.8 (the lubrication neck at the closing tips); on the tip-graded grid at order 2."""
    E, B = 12.5, 2.0
    k = params.tanner_constant(E, 0.0072, 60.0)
    runs = [simulate(E, B, k=k, contact="sharp", n_nodes=n, t_end=0.2) for n in NODES]
    for run in runs:
        assert run.status == RunStatus.T_END and list(run.events["kind"]) == ["I->II"]
    t = [float(run.events["T"].iloc[0]) for run in runs]
    assert math.log2(abs(t[0] - t[1]) / abs(t[1] - t[2])) > 1.85
    limit = t[2] + (t[2] - t[1]) / 3.0
    assert abs(t[1] - limit) < LIMIT_FRACTION["I->II"] * limit


def test_fig4b_closest_approach_converges_without_contact():
    """The paper's Fig. 4(b) case (l = 25 mm, V100) comes to rest in I without touching at every resolution;
    its closest approach min H(0) (0.1391 near T = 0.128) converges at second order."""
    d = params.dimensionless(0.025, 0.00018, params.GLASS.stiffness, 0.096, 963.0, 0.021, 60.0)
    runs = [simulate(d.E, d.B, k=d.k, contact="sharp", n_nodes=n) for n in NODES]
    for run in runs:
        assert run.status == RunStatus.EQUILIBRIUM and run.events.empty
    h = [float(run.trajectory["h_tip"].min()) for run in runs]
    assert math.log2(abs(h[0] - h[1]) / abs(h[1] - h[2])) > 1.85
    limit = h[2] + (h[2] - h[1]) / 3.0
    assert abs(h[1] - limit) < 5e-4 * limit


@pytest.mark.parametrize("n_nodes", [41, 81])
def test_contact_threshold_bracket_at_B_2(n_nodes):
    """README: the sharp contact threshold at B = 2 (Gamma = 60, h0/l = 0.0072) lies in (11.848, 11.863)."""
    touched = []
    for E in (11.848, 11.863):
        run = simulate(E, 2.0, k=params.tanner_constant(E, 0.0072, 60.0), contact="sharp", n_nodes=n_nodes,
                       t_end=1.0)
        touched.append("I->II" in list(run.events["kind"]))
    assert touched == [False, True]
