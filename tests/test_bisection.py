"""The one bisection in ln E (elastocap.numerics.bisection) against known thresholds."""

import math

import numpy as np
import pytest

from elastocap.numerics.bisection import arithmetic, bisect, steps_to


def test_scalar_bracket_in_E_closes_on_a_known_threshold():
    E_c, asked = 7.3, []

    def side(E):
        asked.append(E)
        return E >= E_c

    end = bisect(side, 1.0, 100.0, narrow=lambda lo, hi: hi / lo <= 1 + 1e-6)
    assert not end.stopped and end.n_evaluated == len(asked)
    assert end.lo < E_c <= end.hi and end.hi / end.lo <= 1 + 1e-6
    # each midpoint is the geometric mean of the bracket before it
    lo, hi = 1.0, 100.0
    for E in asked:
        assert E == math.sqrt(lo * hi)
        lo, hi = (lo, E) if E >= E_c else (E, hi)


def test_array_brackets_in_ln_E_take_a_fixed_number_of_halvings():
    E_c = np.array([2.0, 30.0, 500.0])
    lo, hi = np.full(3, math.log(1.0)), np.full(3, math.log(1.0e3))
    n = steps_to(hi[0] - lo[0], 1e-8)
    end = bisect(lambda x: np.exp(x) >= E_c, lo, hi, steps=n, midpoint=arithmetic)
    assert end.n_evaluated == n == math.ceil(math.log2(math.log(1e3) / 1e-8))
    assert np.all(end.hi - end.lo <= 1e-8)
    assert np.allclose(np.exp(0.5 * (end.lo + end.hi)), E_c, rtol=1e-8, atol=0)


def test_an_answer_neither_above_nor_below_stops_at_that_midpoint():
    end = bisect(lambda E: "third" if E < 3 else True, 1.0, 16.0, narrow=lambda lo, hi: hi / lo < 1.01)
    assert end.stopped and end.stopped_by == "third" and end.stopped_at == 2.0
    assert (end.lo, end.hi, end.n_evaluated) == (1.0, 4.0, 2)


def test_exactly_one_stopping_rule():
    with pytest.raises(TypeError):
        bisect(lambda E: True, 1.0, 2.0)
    with pytest.raises(TypeError):
        bisect(lambda E: True, 1.0, 2.0, narrow=lambda lo, hi: True, steps=3)
