"""T' at several departure thresholds and the prefactor of T' = c E^(-3/2) (paper Fig. 5 inset), on
manufactured departures from the closed-form rigid rise (paper eq. 4.3)."""

import math

import numpy as np
import pandas as pd
import pytest

from helpers import classical_zhat
from elastocap.analysis import crossover
from elastocap.analysis.primitives import fit_scaling

T_975_1DOF = 12.706204736174707      # Student's t quantile 0.975 with one degree of freedom (tables)


def classical_zm(T, E, B):
    """Zm of paper eq. 4.3 (k = 0) by bracketing That = -Zhat - ln(1 - Zhat): independent of rigid.py."""
    return classical_zhat(np.asarray(T) * E * B**2) / B


def run(E, B, T1, a=0.05, T_end=None, n=600):
    """Zm = Zm_rigid (1 - a (T/T1)^2): relative departure a (T/T1)^2, so T'(d) = T1 sqrt(d / a)."""
    T = np.geomspace(1e-7 / E, T_end or 2 * T1, n)
    zm = classical_zm(T, E, B) * (1 - a * (T / T1) ** 2)
    return pd.DataFrame({"T": T, "zm": zm, "regime": "I", "dzm_dT": np.nan})


def test_thresholds_of_one_run():
    E, B, T1 = 4.0, 1.5, 0.05
    table = crossover.t_prime_thresholds(run(E, B, T1, a=0.1, T_end=0.06), {"E": E, "B": B, "k": 0.0,
                                                                          "case": "c"},
                                         departures=(0.01, 0.05, 0.1, 0.5))
    assert list(table.columns) == crossover.THRESHOLD_COLUMNS
    expected = T1 * np.sqrt(np.array([0.01, 0.05, 0.1]) / 0.1)
    ok = table.iloc[:3]
    np.testing.assert_allclose(ok["T_prime"], expected, rtol=1e-3)
    assert (ok["direction"] == "below").all() and (ok["reason"] == "").all()
    zm_at = classical_zm(expected, E, B) * (1 - np.array([0.01, 0.05, 0.1]))
    np.testing.assert_allclose(ok["zm_over_lec"], zm_at * E**0.25, rtol=1e-3)
    np.testing.assert_allclose(ok["T_prime_E32"], expected * E**1.5, rtol=1e-3)
    never = table.iloc[3]
    assert math.isnan(never["T_prime"]) and "never departs" in never["reason"] and never["case"] == "c"


def test_prefactor_over_runs_that_follow_the_paper_scaling():
    """Runs built so that T'(5 %) = 0.25 E^(-3/2) exactly: c = 0.25 at 5 % with a zero-width interval,
    and c = 0.25 sqrt(d / 0.05) at the other thresholds (T'(d) = T1 sqrt(d / a) with a = 0.05)."""
    tables = []
    for E in (4.0, 11.4, 43.9):
        T1 = 0.25 * E**-1.5
        tables.append(crossover.t_prime_thresholds(run(E, 1.5, T1), {"E": E, "B": 1.5, "k": 0.0}))
    fit = crossover.t_prime_prefactor(pd.concat(tables, ignore_index=True))
    assert list(fit.columns) == crossover.PREFACTOR_COLUMNS
    np.testing.assert_allclose(fit["departure"], [0.01, 0.05, 0.1])
    np.testing.assert_allclose(fit["prefactor"], 0.25 * np.sqrt(fit["departure"] / 0.05), rtol=2e-3)
    np.testing.assert_allclose(fit["ci_high"] / fit["ci_low"], 1.0, atol=2e-3)
    assert (fit["n_runs"] == 3).all() and (fit["reason"] == "").all()


def test_prefactor_interval_is_students_t_on_the_logs():
    """Two runs at c e^(+-d): geometric mean c, interval c exp(+-t_{1, 0.975} d) (s = d sqrt 2, n = 2)."""
    c, d = 0.3, 0.1
    E = np.array([5.0, 20.0, 30.0])
    tp = c * E**-1.5 * np.array([math.exp(d), math.exp(-d), math.nan])
    table = pd.DataFrame({"E": E, "departure": 0.05, "T_prime": tp, "zm_over_lec": [0.5, 0.5, math.nan]})
    fit = crossover.t_prime_prefactor(table).iloc[0]
    assert fit["prefactor"] == pytest.approx(c, rel=1e-12)
    assert fit["ci_low"] == pytest.approx(c * math.exp(-T_975_1DOF * d), rel=1e-9)
    assert fit["ci_high"] == pytest.approx(c * math.exp(T_975_1DOF * d), rel=1e-9)
    assert fit["zm_over_lec"] == pytest.approx(0.5) and fit["n_runs"] == 2
    assert "1 runs without T' left out" in fit["reason"]
    one = fit_scaling([4.0], [0.25 / 8], -1.5)
    assert one.value == pytest.approx(0.25) and all(math.isnan(v) for v in one.details["ci"])


def test_one_case_per_parameters_prefers_the_default_film():
    from elastocap.analysis.crossover import representative_cases

    runs = pd.DataFrame({"case": ["c_sharp", "c_thin", "c", "d_thin", "e"], "E": [44.0, 44.0, 44.0, 12.0, 5.0],
                         "B": [2.8, 2.8, 2.8, 2.0, 1.5], "k": [0.002, 0.002, 0.002, 0.01, 0.02],
                         "delta": [np.nan, 1e-3, 1e-2, 1e-3, 1e-2]})
    assert representative_cases(runs, 1e-2) == ["c", "d_thin", "e"]
    assert representative_cases(runs) == ["c_sharp", "d_thin", "e"]
