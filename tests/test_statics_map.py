"""The regime map: exact enumeration against collocation, one row per point, failures kept, the CLI."""

import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import subprocess_env
from elastocap.statics import edge, exact, grid, search


def test_one_row_per_point_and_zero_disagreements():
    rng = np.random.default_rng(3)
    E = np.exp(rng.uniform(np.log(0.1), np.log(1000), 400))
    B = np.exp(rng.uniform(0, np.log(10), 400))
    points = np.arange(1000, 1400)
    equilibria, regime_map = grid.solve_points(points, E, B)
    assert regime_map["point"].tolist() == points.tolist()
    assert (regime_map["n_branches"] == equilibria.groupby("point").size().reindex(points, fill_value=0).values).all()
    assert (equilibria["status"] == "ok").all()
    assert equilibria["dzm"].max() < 1e-10 and equilibria["dzc"].max() < 1e-9
    assert set(regime_map["status"]) <= {"ok", "no_equilibrium"}


def test_multi_branch_points_are_all_kept():
    E, B = np.geomspace(5, 40, 80), np.full(80, 10.0)
    equilibria, regime_map = grid.solve_points(np.arange(80), E, B)
    assert (regime_map["n_branches"] >= 2).any()
    multi = regime_map[regime_map["n_branches"] >= 2]
    assert (multi["status"] == "ok").all()


def test_failed_verification_is_recorded_not_dropped():
    br = exact.enumerate_equilibria(np.array([7.2, 192.0]), np.array([1.7, 3.9]))
    br.zm = br.zm + 1e-3
    frame = grid.verify(br)
    assert len(frame) == len(br)
    assert (frame["status"] != "ok").all()


def test_regime_I_edge_matches_the_grid():
    B = np.array([1.3, 2.0, 5.0])
    e = edge.regime_I_upper_edge(B)
    assert (e["status"] == "ok").all()
    below = edge.has_regime_I(e["E_edge"].to_numpy() * 0.99, B)
    above = edge.has_regime_I(e["E_edge"].to_numpy() * 1.01, B)
    assert below.all() and not above.any()


def cli(*args):
    return subprocess.run([sys.executable, "-m", "elastocap", "equilibria", *args], capture_output=True,
                          text=True, env=subprocess_env(), timeout=300)


def test_cli_json_contract():
    proc = cli("--E", "192", "--B", "3.9", "--json")
    assert proc.returncode == 0, proc.stderr
    rows = json.loads(proc.stdout)
    assert rows and {"regime", "zm", "zc", "h_tip", "stable", "tip_force", "method"} <= set(rows[0])
    assert rows[0]["regime"] in {"I", "II", "III", "filled"}
    for row in rows:
        if row["regime"] in ("I", "II"):
            assert row["zc"] == 0
        if row["regime"] in ("II", "III"):
            assert row["h_tip"] == 0


def test_cli_table_and_empty_list():
    proc = cli("--E", "7.2", "--B", "1.7")
    assert proc.returncode == 0 and "regime" in proc.stdout


@pytest.mark.parametrize("args, name", [(["--E", "-1", "--B", "2"], "--E"), (["--E", "nan", "--B", "2"], "--E"),
                                        (["--E", "1", "--B", "inf"], "--B"), (["--E", "1"], "--B"),
                                        (["--E", "1", "--B", "2", "--n-nodes", "2"], "--n-nodes")])
def test_cli_bad_input(args, name):
    proc = cli(*args)
    assert proc.returncode == 2 and name in proc.stderr and "Traceback" not in proc.stderr
