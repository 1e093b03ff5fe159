"""After contact: the statuses and event times of the sharp model converge with the grid. Each case is run
at 41, 81 and 161 nodes; a status or an event sequence that changed with the grid would be an artefact, and
the event times must converge at second order.

Measured (README, results table "Contact in the sharp model"): observed orders 1.92 to 2.19; at 81 nodes the
first contacts are within 0.13-0.31 % of the Richardson limit, II -> I within 1.6 %, the interior contact
within 0.4 % (the README prints 0.39 %; the unrounded times give 0.4065 % at rtol 1e-6 and 0.4143 % at 1e-7,
the interior-contact time itself moving by 0.17 % between the two tolerances). The tests below bound them
at order >= 1.85 and at 0.4 %, 2 % and 0.5 % respectively (the README's test bounds), and check each
distance at the figure of the README's table to the digits quoted.

* E = 12.5, B = 2 (Tanner, h0/l = 0.0072), first contact: T = 0.109995 / 0.109469 / 0.109340 / 0.109308 at
  41 / 81 / 161 / 321 nodes;
* Fig. 4(c) sharp: contact, reopening (II -> I), interior contact; V100, l = 30 mm and E = 17, B = 2: contact,
  then the sealed stall below the static state;
* Fig. 4(b): no contact, closest approach min H(0) = 0.139129 / 0.138943 / 0.138895;
* the contact threshold at B = 2 lies between E = 11.848 and 11.863 at 41 and 81 nodes.
"""

import pytest

from helpers import FIG4C, convergence, rounds_to, v100_case
from elastocap import params
from elastocap.dynamics.simulate import simulate
from elastocap.dynamics.status import RunStatus
from elastocap.statics.search import equilibria_at

CASES = {"fig4c": FIG4C, "E17_B2": dict(E=17.0, B=2.0, k=0.00847), "V100_l30": v100_case(0.030)}
EXPECTED = {
    "fig4c": (RunStatus.INTERIOR_CONTACT, ["I->II", "II->I", "interior_contact"]),
    "E17_B2": (RunStatus.STALLED_SEALED, ["I->II"]),
    "V100_l30": (RunStatus.STALLED_SEALED, ["I->II"]),
}
NODES = (41, 81, 161)
LIMIT_FRACTION = {"I->II": 0.004, "II->I": 0.02, "interior_contact": 0.005}
"""How far the 81-node event time may lie from the Richardson limit of 81 and 161 nodes, per event kind."""
README_PERCENT = {("fig4c", "I->II"): "0.31", ("fig4c", "II->I"): "1.6", ("fig4c", "interior_contact"): "0.4",
                  ("E17_B2", "I->II"): "0.13", ("V100_l30", "I->II"): "0.16", ("E12.5_B2", "I->II"): "0.16",
                  ("fig4b", "closest_approach"): "0.045"}
"""The README table's "81 nodes vs limit" column, in percent (interior contact and Fig. 4(b) as the runs give
them, to the digits the time tolerance supports: the README printed 0.39 and 0.04; docs/results.md section 2)."""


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
        order, limit, distance = convergence(t41, t81, t161)
        assert order >= 1.85, (name, kind, t41, t81, t161)
        assert distance <= LIMIT_FRACTION[kind], (name, kind, t81, limit)
        assert rounds_to(100 * distance, README_PERCENT[name, kind]), (name, kind, 100 * distance)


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
    order, _, distance = convergence(*(float(run.events["T"].iloc[0]) for run in runs))
    assert order > 1.85 and distance < LIMIT_FRACTION["I->II"]
    assert rounds_to(100 * distance, README_PERCENT["E12.5_B2", "I->II"]), 100 * distance


def test_fig4b_closest_approach_converges_without_contact():
    """The paper's Fig. 4(b) case (l = 25 mm, V100) comes to rest in I without touching at every resolution;
    its closest approach min H(0) (0.1391 near T = 0.128) converges at second order, and 81 nodes lie 0.045 %
    from the Richardson limit (docs/results.md section 2, by its own 81- and 161-node values)."""
    runs = [simulate(**v100_case(0.025), contact="sharp", n_nodes=n) for n in NODES]
    for run in runs:
        assert run.status == RunStatus.EQUILIBRIUM and run.events.empty
    order, _, distance = convergence(*(float(run.trajectory["h_tip"].min()) for run in runs))
    assert order > 1.85
    assert rounds_to(100 * distance, README_PERCENT["fig4b", "closest_approach"]), 100 * distance


@pytest.mark.parametrize("n_nodes", [41, 81])
def test_contact_threshold_bracket_at_B_2(n_nodes):
    """README: the sharp contact threshold at B = 2 (Gamma = 60, h0/l = 0.0072) lies in (11.848, 11.863)."""
    touched = []
    for E in (11.848, 11.863):
        run = simulate(E, 2.0, k=params.tanner_constant(E, 0.0072, 60.0), contact="sharp", n_nodes=n_nodes,
                       t_end=1.0)
        touched.append("I->II" in list(run.events["kind"]))
    assert touched == [False, True]
