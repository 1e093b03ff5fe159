"""make compare: two results trees table by table, each quantity against its stated tolerance."""

import json

import pandas as pd
import pytest

from elastocap.compare import compare_trees, main, report


def tree(root, zm=0.5731, status="equilibrium", cpu=1.0, n_steps=100, extra=False):
    (root / "tables").mkdir(parents=True)
    pd.DataFrame({"E": [44.0, 12.0], "zm_end": [zm, 0.6], "run_status": [status, "filled"], "cpu_s": [cpu, 2.0],
                  "n_steps": [n_steps, 50], "touched": [True, False]}).to_parquet(root / "tables" / "map.parquet")
    pd.DataFrame({"quantity": ["n"], "value": [3.0]}).to_csv(root / "tables" / "summary.csv", index=False)
    (root / "result.json").write_text(json.dumps({"status": status, "run": {"E": 44.0, "zm": zm}, "n_steps": n_steps}))
    if extra:
        (root / "tables" / "more.csv").write_text("a\n1\n")
    return root


@pytest.mark.parametrize("change, holds, column", [
    ({}, True, None),
    ({"zm": 0.5731 * (1 + 1e-8)}, True, None),
    ({"cpu": 9.0}, True, None),
    ({"n_steps": 103}, True, None),
    ({"zm": 0.5741}, False, "zm_end"),
    ({"status": "t_end"}, False, "run_status"),
    ({"n_steps": 200}, False, "n_steps"),
    ({"extra": True}, False, "(file)"),
])
def test_each_quantity_against_its_tolerance(tmp_path, change, holds, column):
    a, b = tree(tmp_path / "a"), tree(tmp_path / "b", **change)
    findings = compare_trees(a, b)
    failed = [f for f in findings if not f.holds]
    assert (not failed) == holds, report(findings)
    if column:
        assert column in {f.column for f in failed}
    assert main([str(a), str(b)]) == (0 if holds else 1)


def test_the_report_names_each_tables_worst_quantity(tmp_path, capsys):
    a, b = tree(tmp_path / "a"), tree(tmp_path / "b", zm=0.5731 * (1 + 5e-7))
    assert main([str(a), str(b)]) == 0
    out = capsys.readouterr().out
    assert "tables/map.parquet" in out and "zm_end" in out and "0 outside tolerance" in out


def runs_table(root, closure, T_end, h_tip_end):
    (root / "tables").mkdir(parents=True)
    pd.DataFrame({"E": [12.36, 11.0], "closure": [closure, "finite"], "T_end": [T_end, 3.1],
                  "h_tip_end": [h_tip_end, 1e-13]}).to_csv(root / "tables" / "contact_threshold_runs.csv", index=False)
    return root


@pytest.mark.parametrize("b_closure, b_T_end, holds", [("asymptotic", 9.8e11, True), ("finite", 9.8e11, False),
                                                        ("asymptotic", 5.77e12, True)])
def test_an_asymptotic_closure_s_end_is_not_compared_but_its_closure_is(tmp_path, b_closure, b_T_end, holds):
    """The step at which H(0) ~ 1/T crosses zero is rounding: on rows that close asymptotically in both trees its
    time and gap are not compared; the closure itself, and every other row, are."""
    a = runs_table(tmp_path / "a", "asymptotic", 5.77e12, -3.2e-9)
    b = runs_table(tmp_path / "b", b_closure, b_T_end, 3.8e-11)
    failed = [f.column for f in compare_trees(a, b) if not f.holds]
    assert (not failed) == holds, failed
    if not holds:
        assert "closure" in failed
    c = runs_table(tmp_path / "c", "asymptotic", 5.77e12, -3.2e-9)
    (c / "tables" / "contact_threshold_runs.csv").write_text(
        (c / "tables" / "contact_threshold_runs.csv").read_text().replace("3.1", "3.2"))
    assert [f.column for f in compare_trees(a, c) if not f.holds] == ["T_end"]
