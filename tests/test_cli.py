import json
import subprocess
import sys

import pytest

from conftest import subprocess_env
from helpers import assert_stopped_by_max_steps, assert_usage_error


def cli(*args):
    return subprocess.run([sys.executable, "-m", "elastocap", *args], capture_output=True, text=True,
                          env=subprocess_env(), timeout=120)


def test_params_json_matches_library():
    from elastocap import params

    proc = cli("params", "--length", "0.025", "--h0", "0.00018", "--fluid", "V100", "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    lib = params.dimensionless(0.025, 0.00018, 0.022, **vars(params.fluid("V100")))
    assert out["E"] == pytest.approx(lib.E) and out["k"] == pytest.approx(lib.k)


def test_params_table():
    from elastocap import params

    proc = cli("params", "--length", "0.022", "--h0", "0.00018", "--viscosity", "0.1", "--density", "960",
               "--surface-tension", "0.021")
    assert proc.returncode == 0, proc.stderr
    table = {line.split()[0]: float(line.split()[1]) for line in proc.stdout.splitlines()}
    lib = params.dimensionless(0.022, 0.00018, 0.022, 0.1, 960, 0.021, 60)
    assert list(table) == ["E", "B", "G", "k", "l_cg", "l_ec", "l_eg", "tau_r", "tau_ve"]
    for name, value in table.items():  # printed to 6 significant digits
        assert value == pytest.approx(getattr(lib, name), rel=1e-5), name


@pytest.mark.parametrize("command, listed", [
    (None, ["params", "equilibria", "simulate"]),
    ("params", ["--length", "--h0", "--stiffness", "--fluid", "--tanner-gamma", "--json"]),
    ("equilibria", ["--E", "--B", "--json", "--collocation-only", "--allow-tensile", "--n-nodes"]),
])
def test_help_lists_the_commands_and_options(command, listed):
    proc = cli(*([command] if command else []), "--help")
    assert proc.returncode == 0 and proc.stdout.startswith("usage")
    for name in listed:
        assert name in proc.stdout, name


@pytest.mark.parametrize("args, name", [
    (["params", "--length", "-1", "--h0", "1e-4", "--fluid", "V10"], "--length"),
    (["params", "--length", "nan", "--h0", "1e-4", "--fluid", "V10"], "--length"),
    (["params", "--length", "0.02", "--h0", "inf", "--fluid", "V10"], "--h0"),
    (["params", "--length", "0.02", "--h0", "abc", "--fluid", "V10"], "--h0"),
    (["params", "--length", "0.02", "--h0", "1e-4", "--fluid", "water"], "--fluid"),
    (["params", "--length", "0.02", "--h0", "1e-4"], "--fluid"),
    (["params", "--length", "0.02", "--h0", "1e-4", "--fluid", "V10", "--tanner-gamma", "-3"], "--tanner-gamma"),
    (["params", "--h0", "1e-4", "--fluid", "V10"], "--length"),
    (["equilibria", "--E", "1e9", "--B", "2"], "--E"),
    (["frobnicate"], "frobnicate"),
])
def test_bad_arguments_one_line_exit_2(args, name):
    assert_usage_error(cli(*args), name)


def test_simulate_contract(tmp_path):
    out = tmp_path / "run.csv"
    proc = cli("simulate", "--E", "11.4", "--B", "2", "--gamma", "60", "--aspect", "0.0072", "--t-end", "0.01",
               "--n-nodes", "21", "--out", str(out))
    # t_end is a safety bound: a run stopped by it is not at rest, so it is not a success (exit 1)
    assert proc.returncode == 1 and proc.stdout.startswith("t_end: reached t_end = 0.01"), proc.stdout + proc.stderr
    import pandas as pd

    table = pd.read_csv(out)
    for column in ("T", "zm", "zc", "h_tip", "regime", "tip_force", "theta_d", "volume", "status"):
        assert column in table
    assert len(table) >= 200
    assert set(table["regime"]) <= {"I", "II", "III"}
    assert (tmp_path / "run.profiles.csv").exists()


def test_simulate_parquet_and_failure_exit_1(tmp_path):
    out = tmp_path / "run.parquet"
    proc = cli("simulate", "--E", "11.4", "--B", "2", "--k", "0.0126", "--max-steps", "5", "--n-nodes", "21",
               "--out", str(out))
    import pandas as pd

    assert_stopped_by_max_steps(proc, pd.read_parquet(out))


def test_simulate_csv_is_the_api_table_and_loads_no_pandas(tmp_path):
    """The CLI writes its CSV tables from the run's rows without pandas; they are byte for byte what
    ``io.write_table`` writes from the API's DataFrames for the same run (sharp, with a regime switch)."""
    from elastocap.dynamics.simulate import simulate
    from elastocap.io import write_table

    out = tmp_path / "run.csv"
    code = ("import runpy, sys; sys.argv = ['elastocap'] + sys.argv[1:]\n"
            "try:\n    runpy.run_module('elastocap', run_name='__main__')\n"
            "except SystemExit:\n    pass\n"
            "print('pandas' in sys.modules, 'scipy.sparse' in sys.modules)")
    proc = subprocess.run([sys.executable, "-c", code, "simulate", "--E", "20", "--B", "2", "--k", "0.01",
                           "--contact", "sharp", "--t-end", "0.05", "--n-nodes", "21", "--out", str(out)],
                          capture_output=True, text=True, env=subprocess_env(), timeout=120)
    assert proc.stdout.splitlines()[-2].startswith("t_end: "), proc.stdout + proc.stderr
    assert proc.stdout.splitlines()[-1] == "False False"
    run = simulate(20.0, 2.0, k=0.01, contact="sharp", t_end=0.05, n_nodes=21)
    assert len(run.events) >= 1
    for name, path in (("trajectory", out), ("profiles", tmp_path / "run.profiles.csv"),
                       ("events", tmp_path / "run.events.csv")):
        write_table(getattr(run, name), tmp_path / f"api.{name}.csv")
        assert path.read_bytes() == (tmp_path / f"api.{name}.csv").read_bytes(), name


def test_equilibria_collocation_only_is_quiet_and_tells_stability():
    """`equilibria --E 12 --B 1.9 --collocation-only` (the README's example): no RuntimeWarning (the regime-III
    sweep's unconverged guesses are no longer profiled) and the one branch's stability computed by collocation,
    as the exact method gives it."""
    from elastocap.statics.api import equilibria

    proc = subprocess.run([sys.executable, "-W", "error::RuntimeWarning", "-m", "elastocap", "equilibria", "--E",
                           "12", "--B", "1.9", "--collocation-only", "--json"], capture_output=True, text=True,
                          env=subprocess_env(), timeout=120)
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    (row,) = json.loads(proc.stdout)
    (exact,) = equilibria(12, 1.9).to_dict("records")
    assert row["regime"] == exact["regime"] == "I" and row["stable"] is True and exact["stable"] is True
    assert row["zm"] == pytest.approx(exact["zm"], abs=1e-10)


def test_equilibria_table_fits_100_columns():
    from elastocap.statics.api import equilibria
    from elastocap.statics.summary import EQUILIBRIA_COLUMNS, equilibria_table

    rows = equilibria(40, 50, allow_tensile=True).to_dict("records")   # five branches, exact+collocation
    wide = dict(rows[0], zm=-1.234567891234e-05, zc=-9.876543210987e-05, h_tip=-1.111111111111e-11,
                tip_force=-2.222222222222e+11, stable=None)
    for table in (equilibria_table(rows), equilibria_table([*rows, wide])):
        lines = table.splitlines()
        assert max(map(len, lines)) <= 100, table
        assert lines[0].split() == list(EQUILIBRIA_COLUMNS)
    assert float(equilibria_table(rows).splitlines()[1].split()[1]) == pytest.approx(rows[0]["zm"], rel=1e-9)
    with_unknown = equilibria_table([*rows, wide]).splitlines()
    assert with_unknown[-2].split()[5] == "unknown" and with_unknown[-1].startswith("stable unknown:")


LONG_RUN = ["simulate", "--E", "44", "--B", "2.8", "--k", "0.0023", "--delta", "1e-4", "--n-nodes", "401",
            "--rtol", "1e-10"]
"""A run of several seconds (a thin film at 401 nodes and rtol 1e-10), to be interrupted."""


@pytest.mark.parametrize("signum", ["SIGINT", "SIGTERM"])
def test_an_interrupted_run_writes_its_rows_and_exits_130(tmp_path, signum):
    import signal
    import time

    out = tmp_path / "run.csv"
    proc = subprocess.Popen([sys.executable, "-m", "elastocap", *LONG_RUN, "--out", str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=subprocess_env())
    time.sleep(3.0)
    proc.send_signal(getattr(signal, signum))
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stdout + stderr
    assert stdout.startswith("interrupted: interrupted at T=") and "Traceback" not in stderr, stdout + stderr
    import pandas as pd

    rows = pd.read_csv(out)
    assert len(rows) > 10 and rows["status"].iloc[-1] == "interrupted"
    assert (tmp_path / "run.profiles.csv").exists() and (tmp_path / "run.events.csv").exists()


def test_progress_is_shown_on_a_terminal_only(tmp_path):
    import os
    import pty

    master, slave = pty.openpty()
    args = [sys.executable, "-m", "elastocap", "simulate", "--E", "11.4", "--B", "2", "--k", "0.0126", "--n-nodes",
            "401", "--rtol", "1e-9"]
    proc = subprocess.run([*args, "--out", str(tmp_path / "a.csv")], stderr=slave, stdout=subprocess.PIPE,
                          text=True, env=subprocess_env(), timeout=300)
    os.close(slave)
    shown = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:
            break
        if not chunk:
            break
        shown += chunk
    os.close(master)
    assert proc.returncode == 0 and b"T = " in shown and b"steps" in shown and b"regime I" in shown, shown[-300:]
    quiet = subprocess.run([*args, "--out", str(tmp_path / "b.csv")], capture_output=True, text=True,
                           env=subprocess_env(), timeout=300)
    assert quiet.returncode == 0 and quiet.stderr == ""
