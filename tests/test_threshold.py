"""The contact threshold E_c(B) (elastocap.studies.contact_threshold) and the study near it
(elastocap.studies.threshold_scaling)."""

import math

import pytest

from elastocap.dynamics.options import DEFAULT_SOLVER
from elastocap.studies.contact_threshold import bisect_threshold, contact_threshold_curve
from helpers import fake_contact_outcome
from elastocap.studies.options import ContactThresholdOptions, ThresholdCheck


def fake(E_c, undecided=()):
    """A probe with a sharp threshold at E_c; runs at the E values in ``undecided`` decide nothing."""
    calls = []

    def probe(E):
        calls.append(E)
        return fake_contact_outcome(E, E_c, undecided=undecided)

    probe.calls = calls
    return probe


@pytest.mark.parametrize("guess", [None, 7.3, 5.2, 9.9, 1e3])
def test_bisection_brackets_the_threshold_to_rel_tol(guess):
    """From the configured bracket or from a guess on either side (widened until it holds)."""
    probe = fake(7.3)
    b = bisect_threshold(probe, E_lo=5.0, E_hi=40.0, rel_tol=1e-3, guess=guess, width=0.005)
    assert b.status == "ok" and b.E_below <= 7.3 < b.E_above <= b.E_below * (1 + 1e-3)
    assert not b.below.touched and b.above.touched
    assert len(b.runs) == len(set(probe.calls)) == len(probe.calls)


def test_a_narrow_guess_costs_fewer_runs_than_the_full_bracket():
    full = bisect_threshold(fake(7.3), E_lo=5.0, E_hi=40.0, rel_tol=1e-3)
    near = bisect_threshold(fake(7.3), E_lo=5.0, E_hi=40.0, rel_tol=1e-3, guess=7.31, width=0.005)
    assert len(near.runs) < len(full.runs) - 3


@pytest.mark.parametrize("E_c, reason", [(4.0, "already touches"), (50.0, "does not touch")])
def test_a_bracket_that_does_not_hold_is_a_status_not_a_number(E_c, reason):
    b = bisect_threshold(fake(E_c), E_lo=5.0, E_hi=40.0, rel_tol=1e-3, guess=7.0)
    assert b.status == "bracket_failed" and reason in b.reason
    assert math.isnan(b.E_below) and math.isnan(b.E_above)


def test_a_run_that_decides_nothing_stops_the_row_with_its_status():
    """The first bisection midpoint sqrt(5 * 40) ends without contact and not at rest."""
    b = bisect_threshold(fake(7.3, undecided=[math.sqrt(200.0)]), E_lo=5.0, E_hi=40.0, rel_tol=1e-3)
    assert b.status == "run_failed" and "max_steps" in b.reason
    assert (b.E_below, b.E_above) == (5.0, 40.0)


@pytest.mark.parametrize("E_c_second, status", [(10.0 * (1 - 1e-5), "same"), (10.005, "same"),
                                                 (10.0 * (1 - 2e-3), "differs"), (10.01 * (1 + 2e-3), "differs")])
def test_the_resolution_check_asks_agreement_to_the_bracket_s_precision(E_c_second, status):
    """A second resolution's threshold 1e-5 below the bracket [10, 10.01] (what moves it at B = 2) or inside it is
    the same E_c to the bracket's precision; twice the bracket's width outside it is not."""
    from elastocap.studies.contact_threshold import _check

    second = fake(E_c_second)
    runs = []
    out = _check(lambda E, opts=None: second(E), 10.0, 10.01, DEFAULT_SOLVER.updated(n_nodes=81), runs)
    assert out["check_status"] == status, out
    assert len(runs) == 2 and all(r["role"] == "check" for r in runs)


def test_above_the_static_edge_the_tips_close_as_one_over_T_an_asymptotic_closure():
    """B = 8, E = 12.3586 (above the static regime-I edge 12.358): the tip gap falls as H(0) = c/T (local exponent
    within 5 % of -1 from T = 1e3, within 1 % from 1e6 to 1e7; H(0) T from 0.049 to 0.043) with Zm fixed, and the contact event comes only once H(0) is below the
    stepper's absolute tolerance: an asymptotic closure, its contact time inf."""
    import numpy as np

    from elastocap.studies.contact_threshold import run_outcome
    from elastocap.dynamics.simulate import simulate
    from elastocap.params import tanner_constant

    E, B = 12.358585, 8.0
    options = DEFAULT_SOLVER.updated(n_nodes=41, stop_at_contact=True)
    out = run_outcome(E, B, aspect=0.0072, tanner_gamma=60.0, options=options)
    assert out.touched and out.closure == "asymptotic" and out.t_contact == math.inf
    assert out.h_tip_decade_before < 1e-8
    assert out.run_status == "contact_reached"
    tr = simulate(E, B, k=tanner_constant(E, 0.0072, 60.0), contact="sharp", options=options.updated(t_end=1e7),
                  profile_times=[]).trajectory
    T, h = tr["T"].to_numpy(), tr["h_tip"].to_numpy()
    window = (T > 1e3) & (T < 1e7)
    slope = np.diff(np.log(h[window])) / np.diff(np.log(T[window]))
    assert np.all(np.abs(slope + 1) < 0.05) and np.all(np.abs(slope[T[window][1:] > 1e6] + 1) < 0.01)
    c = h[window] * T[window]
    assert 0.04 < c.min() and c.max() < 0.05
    assert np.ptp(tr["zm"].to_numpy()[window]) < 1e-5


def test_below_the_crossing_a_contact_is_finite_and_timed():
    """B = 2 above E_c: the tips close at a resolved time (the gap before it above the stepper's tolerance)."""
    from elastocap.studies.contact_threshold import run_outcome

    out = run_outcome(11.87, 2.0, aspect=0.0072, tanner_gamma=60.0,
                      options=DEFAULT_SOLVER.updated(n_nodes=41, stop_at_contact=True))
    assert out.touched and out.closure == "finite" and 0.1 < out.t_contact < 2.0
    assert out.h_tip_decade_before > 1e-2


def test_sharp_threshold_at_B_2_same_bracket_at_41_and_81_nodes():
    """The 0.1 % bracket found at 41 nodes holds at 81 nodes (check_status "same"); every run ends at rest without
    contact or at its first contact, which it reports as the trajectory's first row in II or III."""
    threshold = ContactThresholdOptions(aspect=0.0072, tanner_gamma=60.0, E_range=(11.5, 12.5), rel_tol=1e-3,
                                        check=ThresholdCheck(B=(2.0,), n_nodes=81))
    table, runs = contact_threshold_curve([2.0], threshold, DEFAULT_SOLVER.updated(n_nodes=41, rtol=1e-6))
    row = table.iloc[0]
    assert row["status"] == "ok" and row["E_above"] / row["E_below"] <= 1.001
    assert row["check_status"] == "same", row["check_reason"]
    assert set(runs["run_status"]) <= {"equilibrium", "contact_reached", "interior_contact"}
    touched = runs[runs["touched"]]
    assert len(touched) and (touched["run_status"] == "contact_reached").all()
    assert (touched["T_end"] == touched["t_contact"]).all()
    assert runs.loc[~runs["touched"], "verified"].all()
    assert set(runs["n_nodes"]) == {41, 81}


def ladder(values_of, sides=("below",), eps=(1e-4, 0.3), n=9):
    import numpy as np
    import pandas as pd

    from elastocap.studies.threshold_scaling import SCALING_COLUMNS

    rows = [dict(model="m", n_nodes=41, side=side, eps=(-1 if side == "below" else 1) * a, t_star=values_of(a),
                 t_contact=math.nan, h_tip_min=math.nan, tau_wait=0.0)
            for side in sides for a in np.geomspace(*eps, n)]
    return pd.DataFrame(rows, columns=SCALING_COLUMNS)


def law(table, **kw):
    from elastocap.studies.options import LawOptions
    from elastocap.studies.threshold_scaling import fit_laws

    laws = fit_laws(table, LawOptions(**kw)).set_index(["side", "quantity"])
    return laws.loc[("below", "t_star")]


def test_a_power_law_is_found_with_its_exponent_and_prefactor():
    r = law(ladder(lambda a: 0.7 * a ** -0.45))
    assert r["verdict"] == "power_law" and r["plateau_points"] == 9
    assert math.isclose(r["exponent"], -0.45, rel_tol=1e-9) and math.isclose(r["prefactor"], 0.7, rel_tol=1e-9)
    assert math.isclose(r["exponent_min"], -0.45, rel_tol=1e-9) and math.isclose(r["exponent_max"], -0.45,
                                                                                   rel_tol=1e-9)


def test_a_logarithm_is_told_from_a_power_law():
    r = law(ladder(lambda a: 1.0 - 0.5 * math.log(a)))
    assert r["verdict"] == "logarithm" and r["plateau_points"] == 9
    assert math.isclose(r["slope"], -0.5, rel_tol=1e-9) and math.isclose(r["offset"], 1.0, rel_tol=1e-9)
    assert r["exponent_max"] - r["exponent_min"] > 0.15


def test_neither_when_exponent_and_slope_both_wander():
    r = law(ladder(lambda a: math.exp(math.sin(3 * math.log(a)))))
    assert r["verdict"] == "neither" and "no 4 consecutive values" in r["reason"]


def test_a_plateau_over_part_of_the_range_is_fitted_there_only():
    """t* = |eps|^-1 up to |eps| = 1e-2, flat above: the power law over the five points below only."""
    r = law(ladder(lambda a: min(a, 1e-2) ** -1.0))
    assert r["verdict"] == "power_law" and math.isclose(r["exponent"], -1.0, rel_tol=1e-9)
    assert r["eps_from"] == pytest.approx(1e-4) and r["eps_to"] <= 1e-2 and r["plateau_points"] == 5


def test_threshold_scaling_figure_and_caption(tmp_path):
    from elastocap.plotting.threshold import threshold_scaling
    from elastocap.studies.threshold_scaling import fit_laws

    table = ladder(lambda a: 0.7 * a ** -0.45, sides=("below", "above")).assign(E_c=11.85, h_tip_min=0.01,
                                                                                t_contact=1.0)
    caption = threshold_scaling(table, fit_laws(table), str(tmp_path / "threshold_scaling"), formats=("png",), dpi=40)
    assert (tmp_path / "threshold_scaling.png").stat().st_size > 0
    assert "E_c = 11.85" in caption and "power_law (0.7 |eps|^-0.45" in caption


@pytest.mark.parametrize("scaling, key", [
    ({"eps": {"min": 0.3, "max": 1e-4}}, "dynamics.threshold_scaling.eps"),
    ({"models": [{"name": "a", "contact": "sharp", "sides": ["below"]},
                 {"name": "a", "contact": "film", "delta": 0.01, "sides": ["above"]}]},
     "dynamics.threshold_scaling.models"),
    ({"models": [{"name": "a", "contact": "sharp", "sides": ["middle"]}]}, "dynamics.threshold_scaling.models"),
    ({"n_nodes": []}, "dynamics.threshold_scaling.n_nodes"),
])
def test_bad_threshold_scaling_config_names_the_key(root, scaling, key):
    import yaml

    from elastocap.config import check_config, load_schema

    config = yaml.safe_load((root / "config/config.yaml").read_text())
    config["dynamics"]["threshold_scaling"] = scaling
    errors = check_config(config, load_schema(root / "workflow/schemas/config.schema.yaml"))
    assert any(e.startswith(key) for e in errors), errors


def test_removed_contact_threshold_keys_are_refused(root):
    """contact_threshold.t_end is gone (runs go to rest) and .B too (the rows are the map's and extra_B)."""
    import yaml

    from elastocap.config import check_config, load_schema

    config = yaml.safe_load((root / "config/config.yaml").read_text())
    config["dynamics"]["contact_threshold"] = {"t_end": 2.0}
    errors = check_config(config, load_schema(root / "workflow/schemas/config.schema.yaml"))
    assert any("contact_threshold" in e and "t_end" in e for e in errors), errors
