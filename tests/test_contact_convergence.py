"""After contact: the statuses and event times of the sharp model converge with the grid (issue: contact
dynamics that converge). Each case is run at 41, 81 and 161 nodes; a status or an event sequence that changed
with the grid would be an artefact, and the event times must converge at second order.

Measured (README, results section):

* E = 12.5, B = 2 (Tanner, h0/l = 0.0072), first contact: T = 0.109942 / 0.109462 / 0.109339 / 0.109310 at
  41 / 81 / 161 / 321 nodes (order 1.97; 81 nodes within 0.15 % of the limit);
* Fig. 4(c) sharp: contact, reopening (II -> I), interior contact; V100, l = 30 mm and E = 17, B = 2: contact,
  then the sealed stall.
"""

import math

import pytest

from elastocap import params
from elastocap.dynamics.simulate import simulate
from elastocap.dynamics.status import RunStatus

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
    """Every event time: the differences 41 -> 81 -> 161 shrink at least by 3.3 (order >= 1.7), and 81 nodes
    are within 2 % of the Richardson extrapolation of 81 and 161 (first contact: 0.5 %)."""
    name, runs = ladder
    times = [run.events["T"].to_numpy() for run in runs]
    for j, kind in enumerate(runs[0].events["kind"]):
        t41, t81, t161 = (t[j] for t in times)
        order = math.log2(abs(t41 - t81) / abs(t81 - t161))
        assert order >= 1.7, (name, kind, t41, t81, t161)
        limit = t161 + (t161 - t81) / 3.0
        assert abs(t81 - limit) <= (0.005 if j == 0 else 0.02) * limit, (name, kind, t81, limit)


def test_end_state_agrees(ladder):
    """The height at which the run ends (stall or interior contact) agrees to 1e-4 between 81 and 161 nodes."""
    name, runs = ladder
    zm = [run.trajectory["zm"].iloc[-1] for run in runs]
    assert abs(zm[1] - zm[2]) < 1e-4 and abs(zm[0] - zm[2]) < 3e-4, (name, zm)


def test_first_contact_converges_at_second_order():
    """E = 12.5, B = 2 with Tanner (Gamma = 60, h0/l = 0.0072): on a uniform grid this contact time converged
    at order 0.8 (the lubrication neck at the closing tips); on the tip-graded grid at order 2."""
    E, B = 12.5, 2.0
    k = params.tanner_constant(E, 0.0072, 60.0)
    t = [simulate(E, B, k=k, contact="sharp", n_nodes=n, t_end=0.2).events["T"].iloc[0] for n in NODES]
    assert math.log2(abs(t[0] - t[1]) / abs(t[1] - t[2])) > 1.8
    limit = t[2] + (t[2] - t[1]) / 3.0
    assert abs(t[1] - limit) < 0.005 * limit
