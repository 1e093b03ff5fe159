"""Power laws from plateaus of the local exponent n(T) (paper Fig. 6), on manufactured trajectories whose
n(T) and prefactors are known in closed form: piecewise power laws joined by smooth steps, with their exact
meniscus speed."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy.optimize import brentq

from elastocap.analysis import power_laws as pl

E = 11.4
TOL = pl.TOL          # the defaults the tests rely on: +-0.025 about one level over >= 0.5 decades
LN2 = math.log(2.0)


def smoothstep(t):
    """C2 step from 0 (t <= 0) to 1 (t >= 1): 10 t^3 - 15 t^4 + 6 t^5."""
    t = np.clip(t, 0.0, 1.0)
    return t**3 * (10 - 15 * t + 6 * t**2)


def step_integral(t):
    """int_0^t smoothstep: t^6 - 3 t^5 + 5 t^4 / 2 on [0, 1], t - 1/2 beyond."""
    return np.where(t <= 0, 0.0, np.where(t >= 1, t - 0.5, t**4 * (2.5 - 3 * t + t**2)))


class Manufactured:
    """ln Zm = ln(c_1 sqrt(2E)) + int n d ln T with n = levels[0] + sum_k (levels[k] - levels[k-1]) s((ln T
    - ln starts[k-1]) / L): exact power laws Zm = c_k sqrt(2E) T^levels[k] between the steps, with
    ln c_k = ln c_(k-1) - (levels[k] - levels[k-1]) (ln starts[k-1] + L / 2)."""

    def __init__(self, levels, starts, c1=0.65, L=LN2):
        self.levels, self.starts, self.L = list(levels), list(starts), L
        self.c = [c1]
        for k in range(1, len(levels)):
            self.c.append(self.c[-1] * math.exp(-(levels[k] - levels[k - 1]) * (math.log(starts[k - 1]) + L / 2)))

    def n(self, T):
        x = np.log(np.asarray(T, dtype=float))
        out = np.full_like(x, self.levels[0])
        for k in range(1, len(self.levels)):
            out += (self.levels[k] - self.levels[k - 1]) * smoothstep((x - math.log(self.starts[k - 1])) / self.L)
        return out

    def table(self, T):
        x = np.log(T)
        lnz = math.log(self.c[0] * math.sqrt(2 * E)) + self.levels[0] * x
        for k in range(1, len(self.levels)):
            lnz += (self.levels[k] - self.levels[k - 1]) * self.L * step_integral(
                (x - math.log(self.starts[k - 1])) / self.L)
        zm = np.exp(lnz)
        return pd.DataFrame({"T": T, "zm": zm, "dzm_dT": zm * self.n(T) / T, "regime": "I", "source": "solver"})

    def constant_part(self, k):
        """[T_a, T_b] on which n = levels[k] exactly."""
        lo = self.starts[k - 1] * math.exp(self.L) if k > 0 else 0.0
        hi = self.starts[k] if k < len(self.starts) else math.inf
        return lo, hi

    def within(self, k, d):
        """The T interval about the constant part k on which |n - levels[k]| <= d (n is monotone in a step)."""
        lo, hi = self.constant_part(k)
        f = lambda x: abs(float(self.n(math.exp(x))) - self.levels[k]) - d
        if k > 0:
            lo = math.exp(brentq(f, math.log(self.starts[k - 1]), math.log(lo), xtol=1e-14))
        if k < len(self.starts):
            hi = math.exp(brentq(f, math.log(hi), math.log(hi) + self.L, xtol=1e-14))
        return lo, hi


FIVE = Manufactured([1.0, 0.5, 1 / 3, 1 / 13, 0.0], [1e-8, 1e-6, 1e-4, 1e-2])


def five_stage_times():
    """Log-spaced, with a density that changes by a factor 4 at T = 1e-5 (the weights are in ln T)."""
    return np.unique(np.concatenate((np.geomspace(1e-9, 1e-5, 401), np.geomspace(1e-5, 10.0, 1201))))


def test_manufactured_plateaus_give_exponents_prefactors_and_ranges():
    T = five_stage_times()
    run = FIVE.table(T)
    run.loc[:40, "source"] = "analytic"            # the analytic start counts like any other row
    table = pl.power_law_table(run, E, case="five")
    assert list(table.columns) == pl.POWER_LAW_COLUMNS
    assert list(table["stage"]) == ["early", "wedge", "late", "capped", "rest"]
    assert (table["status"] == "plateau").all() and (table["case"] == "five").all()
    for k, stage in ((1, "early"), (2, "wedge"), (3, "late"), (0, "capped"), (4, "rest")):
        row = table[table["stage"] == stage].iloc[0]
        # the weighted median of n is the level: more than half the plateau is exactly constant
        assert row["exponent"] == pytest.approx(FIVE.levels[k], abs=1e-12)
        # the ends may reach into the steps where |n - level| <= 2 tol, so the fixed-exponent fit of ln Zm
        # is off by less than 2 tol L (the largest such deviation of ln Zm from the law): a bound of 3.5 %
        assert row["prefactor"] == pytest.approx(FIVE.c[k], rel=2 * TOL * LN2)
        assert abs(math.log(row["prefactor"] / FIVE.c[k])) < 5e-4      # and in fact much less
        inner, outer = FIVE.constant_part(k), FIVE.within(k, 2 * TOL)
        inner = (max(inner[0], T[0]), min(inner[1], T[-1]))
        assert row["T_from"] <= inner[0] * (1 + 1e-12) and row["T_to"] >= inner[1] * (1 - 1e-12)
        assert row["T_from"] >= outer[0] * (1 - 1e-12) and row["T_to"] <= outer[1] * (1 + 1e-12)
    paper = table.set_index("stage")
    assert paper.loc["early", "paper_exponent"] == 0.5 and paper.loc["early", "paper_prefactor"] == 0.65
    assert paper.loc["wedge", "paper_prefactor"] == 0.28 and paper.loc["late", "paper_prefactor"] == 0.11
    assert paper.loc["late", "paper_exponent"] == pytest.approx(1 / 13)
    assert math.isnan(paper.loc["rest", "paper_exponent"])


def test_rows_without_speed_are_skipped_and_no_speed_is_reported():
    T = five_stage_times()
    run = FIVE.table(T)
    holed = run.copy()
    holed.loc[::7, "dzm_dT"] = np.nan
    a = pl.power_law_table(run, E).set_index("stage")
    b = pl.power_law_table(holed, E).set_index("stage")
    np.testing.assert_allclose(b["exponent"], a["exponent"], atol=1e-12)
    none = pl.power_law_table(run.drop(columns="dzm_dT"), E)
    assert list(none["stage"]) == ["early", "wedge", "late"] and (none["status"] == "no_speed").all()


def sweep_table(n0=1.0, n1=0.2, T0=1e-6, T1=1e-2, n_rows=801):
    """n linear in ln T from n0 at T0 to n1 at T1: ln Zm = n0 x + s (x - x0)^2 / 2, s = (n1 - n0)/(x1 - x0)."""
    x0, x1 = math.log(T0), math.log(T1)
    s = (n1 - n0) / (x1 - x0)
    T = np.geomspace(T0, T1, n_rows)
    x = np.log(T)
    zm = 0.1 * np.exp(n0 * (x - x0) + 0.5 * s * (x - x0) ** 2)
    n = n0 + s * (x - x0)
    return pd.DataFrame({"T": T, "zm": zm, "dzm_dT": zm * n / T}), (lambda level: math.exp(x0 + (level - n0) / s))


def test_a_sweep_without_plateau_reports_the_range_in_each_stage_band():
    """|dn/d ln T| = 0.8 / (4 ln 10) = 0.087 > 2 tol / (0.5 ln 10) = 0.043: no plateau anywhere."""
    run, T_at = sweep_table()
    table = pl.power_law_table(run, E).set_index("stage")
    assert list(table.index) == ["early", "wedge", "late"] and (table["status"] == "no_plateau").all()
    assert table["exponent"].isna().all() and table["prefactor"].isna().all()
    ratio = math.exp(math.log(1e4) / 800)        # one sample spacing
    # bands: n nearer the stage's exponent than 1, 1/2, 1/3, 1/13, 0; late's band is cut by the run's end
    mid = (1 / 3 + 1 / 13) / 2
    for stage, hi, lo in (("early", 0.75, 5 / 12), ("wedge", 5 / 12, mid), ("late", mid, 0.2)):
        assert T_at(hi) <= table.loc[stage, "T_from"] <= T_at(hi) * ratio
        assert T_at(lo) / ratio <= table.loc[stage, "T_to"] <= T_at(lo)
        assert "no plateau" in table.loc[stage, "reason"] and "sweeps from" in table.loc[stage, "reason"]
    assert "to 0.2 at T = 0.01" in table.loc["late", "reason"]


def test_a_band_never_reached_is_said():
    run, _ = sweep_table(n0=0.6, n1=0.45, T0=1e-6, T1=1e-5, n_rows=201)     # 0.065 per ln T: no plateau
    table = pl.power_law_table(run, E).set_index("stage")
    assert table.loc["early", "status"] == "no_plateau" and math.isnan(table.loc["late", "T_from"])
    assert "never within" in table.loc["late", "reason"] and "from 0.6 at T = 1e-06" in table.loc["late", "reason"]


def test_fixed_windows_override_the_nearest_rule():
    run = FIVE.table(five_stage_times())
    table = pl.power_law_table(run, E, windows={"early": (3e-6, 1e-4)})
    early = table[table["stage"] == "early"]
    primary, secondary = early.iloc[0], early.iloc[1]
    assert primary["status"] == "plateau" and "fixed window" in primary["reason"]
    assert primary["exponent"] == pytest.approx(1 / 3, abs=1e-12)        # the window holds the 1/3 law
    assert 3e-6 <= primary["T_from"] and primary["T_to"] <= 1e-4
    assert secondary["status"] == "secondary" and secondary["exponent"] == pytest.approx(0.5, abs=1e-12)
    with pytest.raises(ValueError):
        pl.power_law_table(run, E, windows={"middle": (1e-3, 1e-2)})


def test_a_fixed_window_without_plateau_gives_the_sweep_there():
    run, T_at = sweep_table()
    window = (0.999e-5, 1.001e-3)                 # about the samples at 1e-5 and 1e-3
    row = pl.power_law_table(run, E, windows={"early": window}).set_index("stage").loc["early"]
    assert row["status"] == "no_plateau" and (row["T_from"], row["T_to"]) == window
    n = lambda T: 1.0 - 0.8 * math.log(T / 1e-6) / math.log(1e4)
    assert f"from {n(1e-5):.4g} at T = 1e-05 to {n(1e-3):.4g} at T = 0.001" in row["reason"]
    # the free fit of ln Zm over the window has the mean slope (n is linear in ln T): (n(1e-5) + n(1e-3)) / 2
    assert f"free fit over the window gives exponent {(n(1e-5) + n(1e-3)) / 2:.4g}" in row["reason"]


def test_secondary_and_out_of_order_plateaus():
    back = Manufactured([0.5, 0.1, 0.48], [1e-4, 1e-3])
    table = pl.power_law_table(back.table(np.geomspace(1e-6, 1e-2, 801)), E)
    early = table[table["stage"] == "early"]
    assert list(early["status"]) == ["plateau", "secondary"]
    assert early.iloc[0]["T_to"] <= 2e-4 and early.iloc[1]["T_from"] >= 1e-3
    assert early.iloc[1]["exponent"] == pytest.approx(0.48, abs=1e-12)
    assert table.set_index("stage").loc["late", "exponent"] == pytest.approx(0.1, abs=1e-12)
    assert table.set_index("stage").loc["wedge", "status"] == "no_plateau"
    swapped = Manufactured([0.1, 0.5], [1e-4])
    table = pl.power_law_table(swapped.table(np.geomspace(1e-6, 1e-2, 801)), E).set_index("stage")
    assert table.loc["early", "status"] == "plateau" and table.loc["late", "status"] == "out_of_order"
    assert "starts before the early plateau" in table.loc["late", "reason"]


def test_a_band_reentered_later_reports_its_first_pass_and_says_it_returns():
    """n falls linearly in ln T from 0.8 to 0.2 over two decades and rises back to 0.6 over the next one
    (0.3 and 0.4 per decade: no plateau); the early band [5/12, 3/4] is crossed once going down, once going up."""
    x = np.linspace(0.0, 3.0 * math.log(10), 1501)
    turn = 2.0 * math.log(10)
    n = np.where(x <= turn, 0.8 - 0.6 * x / turn, 0.2 + 0.4 * (x - turn) / (x[-1] - turn))
    lnz = np.concatenate(([0.0], np.cumsum(0.5 * (n[1:] + n[:-1]) * np.diff(x))))
    T, zm = 1e-6 * np.exp(x), 0.01 * np.exp(lnz)
    run = pd.DataFrame({"T": T, "zm": zm, "dzm_dT": zm * n / T})
    early = pl.power_law_table(run, E).set_index("stage").loc["early"]
    down = lambda level: 1e-6 * math.exp((0.8 - level) / 0.6 * turn)
    assert early["status"] == "no_plateau"
    assert down(0.75) <= early["T_from"] <= down(0.75) * 1.01 and down(5 / 12) / 1.01 <= early["T_to"] <= down(5 / 12)
    assert "back within the band 1 more time(s)" in early["reason"]
