"""The one event loop (numerics.ivp.event_loop), the solver contract (ivp.DAESolver) and the BDF dense output
(bdf.LagrangeDenseOutput), on y = t^2 (y' = 2t), which every BDF step from exact past points reproduces to
rounding; and that the loop a dynamic run is driven by is this one."""

import math

import numpy as np
import pytest

import elastocap.dynamics.simulate as dyn
from elastocap.numerics import bdf, ivp
from elastocap.numerics.bdf import LagrangeDenseOutput, VariableOrderBDF
from elastocap.numerics.ivp import DAESolver, DenseOutput, Event, event_loop

from test_stepper import Linear

EPS = np.finfo(float).eps


def square(**options):
    """A solver of y' = 2t at t = 1, y = 1 with the exact past points at 0.8 and 0.9."""
    problem = Linear([[0.0]], lambda t: np.array([2.0 * t]))
    return VariableOrderBDF(problem, 1.0, np.array([1.0]), rtol=1e-6, atol=1e-9, h0=0.05, max_order=5,
                            history=[(t, np.array([t * t])) for t in (0.8, 0.9)], **options)


def test_the_loop_stops_on_a_terminal_event_at_its_exact_time_and_times_a_record_event():
    """y = t^2 reaches 2 at sqrt(2) (terminal: the step is redone to end there) and passes 1.44 at 1.2 (a record:
    timed on the dense output, the step kept); every accepted step goes through ``after_step``."""
    events = [Event(lambda t, y: y[0] - 1.44, direction=1, name="record", terminal=False),
              Event(lambda t, y: y[0] - 2.0, direction=1, name="two", tol=1e-15)]
    solver, steps = square(), []
    end = event_loop(solver, events, 10.0, after_step=lambda s, step: steps.append((s.t, step)) or None)
    assert end.status == "event" and end.event == 1
    assert abs(solver.t - math.sqrt(2.0)) <= 8 * EPS and abs(solver.y[0] - 2.0) <= 1e-15
    assert steps[-1][0] == solver.t and steps[-1][1].event == 1 and steps[-1][1].crossings == ()
    crossings = [c for _, step in steps for c in step.crossings]
    assert [c.event.name for c in crossings] == ["record"] and abs(crossings[0].t - 1.2) <= 8 * EPS
    assert all(step.t_old < t for t, step in steps) and len(steps) == solver.n_steps


def test_the_loop_ends_at_its_bound_or_where_a_hook_says():
    """Without events the loop ends at t_bound (the last step cut to it); a budget before a step or a stop after
    one ends it with the status the hook gives, at the step it gives it."""
    solver = square()
    end = event_loop(solver, [], 1.3)
    assert end.status == "t_end" and solver.t == 1.3 and abs(solver.y[0] - 1.69) <= 1e-14

    solver = square()
    end = event_loop(solver, [], 10.0, before_step=lambda s: ("budget", "spent") if s.n_steps >= 3 else None)
    assert end == ("budget", "spent", None) and solver.n_steps == 3

    solver = square()
    end = event_loop(solver, [], 10.0, after_step=lambda s, step: ("far", "") if s.t > 1.5 else None)
    assert end.status == "far" and solver.t > 1.5 and solver.t_old <= 1.5


def test_integrate_is_the_loop_with_a_callback():
    """``bdf.integrate`` ends as ``event_loop`` does and reports its terminal event by name and its records."""
    events = [Event(lambda t, y: y[0] - 1.44, direction=1, name="record", terminal=False),
              Event(lambda t, y: y[0] - 2.0, direction=1, name="two", tol=1e-15)]
    problem = Linear([[0.0]], lambda t: np.array([2.0 * t]))
    res = bdf.integrate(problem, 1.0, np.array([1.0]), 10.0, events=events, rtol=1e-6, atol=1e-9, h0=0.05,
                        history=[(t, np.array([t * t])) for t in (0.8, 0.9)])
    assert res.status == "event" and res.event == "two" and abs(res.t - math.sqrt(2.0)) <= 8 * EPS
    assert [name for name, _ in res.crossings] == ["record"] and abs(res.crossings[0][1] - 1.2) <= 8 * EPS


def test_a_run_is_driven_by_the_tested_loop(monkeypatch):
    """``simulate`` and ``integrate`` call ``ivp.event_loop`` itself; a run's budget is a hook of it: the loop
    ends with the run's status at the step the budget allows."""
    assert dyn.event_loop is ivp.event_loop and bdf.event_loop is ivp.event_loop
    ends = []

    def recorded(*args, **kwargs):
        ends.append(ivp.event_loop(*args, **kwargs))
        return ends[-1]

    monkeypatch.setattr(dyn, "event_loop", recorded)
    result = dyn.simulate(11.4, 2.0, k=0.0126, contact="sharp", n_nodes=21, max_steps=25, profile_times=[])
    assert [e.status for e in ends] == [dyn.RunStatus.MAX_STEPS] and result.status == "max_steps"
    assert result.n_steps == 25 and result.message.startswith(ends[0].message)


def test_the_solver_meets_the_contract():
    assert isinstance(square(), DAESolver) and issubclass(LagrangeDenseOutput, DenseOutput)
    with pytest.raises(TypeError):
        DAESolver()
    solver = square()
    assert solver.t_old is None and solver.status == "running"
    with pytest.raises(RuntimeError):
        solver.dense_output()


def test_dense_output_is_the_step_polynomial():
    """At its ends the dense output is the accepted states bit for bit; between them, on y = t^2, it is s^2 to
    the rounding the states carry (their distance from t^2 at the nodes, at most 1e-14), and its rate 2 s to
    rounding."""
    solver = square()
    for _ in range(4):
        assert solver.step(10.0) == (True, "")
        dense = solver.dense_output()
        start = solver.history[-2]
        assert (dense.t_old, dense.t) == (solver.t_old, solver.t) == (start[0], solver.t)
        assert np.array_equal(dense(dense.t), solver.y) and np.array_equal(dense(dense.t_old), start[1])
        rounding = max(abs(state[0] - t * t) for t, state in zip(dense.nodes, dense.states))
        assert rounding <= 1e-14
        for s in np.linspace(dense.t_old, dense.t, 7)[1:-1]:
            y, rate = dense.with_rate(s, 0)
            assert np.array_equal(y, dense(s))
            assert abs(y[0] - s * s) <= 2 * rounding + 4 * EPS * s * s
            assert abs(rate - 2.0 * s) <= 1e-12 * 2.0 * s
