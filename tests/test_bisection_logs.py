"""Issue 26, item 3: the workflow's long bisections log one INFO line a run (E, the outcome, CPU) through their
module's logger, and the workflow scripts' ``setup_log`` sends those lines to the job's log file. Fake probes
and outcomes stand in for the runs (none is made)."""

import importlib.util
import logging
import math
import re
import types

import pytest

from conftest import ROOT
from helpers import fake_contact_outcome as fake_outcome
from elastocap.dynamics.status import RunStatus
from elastocap.studies import boundaries as bd
from elastocap.studies import contact_threshold as ct
from elastocap.studies.options import BoundaryOptions, ContactThresholdOptions, MapOptions, ThresholdCheck


def threshold_lines(caplog):
    return [r.getMessage() for r in caplog.records
            if r.name == "elastocap.studies.contact_threshold" and r.levelno == logging.INFO]


def test_threshold_bisection_logs_one_line_a_run(caplog):
    calls = []

    def probe(E):
        calls.append(E)
        return fake_outcome(E)

    with caplog.at_level(logging.INFO, logger="elastocap.studies.contact_threshold"):
        b = ct.bisect_threshold(probe, E_lo=5.0, E_hi=40.0, rel_tol=1e-3)
    lines = threshold_lines(caplog)
    assert b.status == "ok" and len(lines) == len(calls) == len(b.runs) > 3
    for n, (E, line) in enumerate(zip(calls, lines), start=1):
        m = re.fullmatch(r"B=2 bisection run (\d+) E=(\S+): (touches|no contact) \(equilibrium\), (\S+) s CPU", line)
        assert m, line
        assert int(m.group(1)) == n and float(m.group(2)) == pytest.approx(E, rel=1e-7)
        assert m.group(3) == ("touches" if E > 7.3 else "no contact") and float(m.group(4)) >= 0.0


def test_an_undecided_run_is_logged_as_such(caplog):
    with caplog.at_level(logging.INFO, logger="elastocap.studies.contact_threshold"):
        b = ct.bisect_threshold(lambda E: fake_outcome(E, undecided=[math.sqrt(200.0)]), E_lo=5.0, E_hi=40.0,
                                rel_tol=1e-3)
    assert b.status == "run_failed"
    assert threshold_lines(caplog)[-1].startswith("B=2 bisection run 3 E=14.142136: undecided (max_steps)")


def test_threshold_curve_logs_its_runs_its_check_and_each_row(caplog, monkeypatch):
    """The curve over two rows with a check at the first: every run (bisection and check) a line, and a line a row
    with its bracket."""
    made = []

    def run_outcome(E, B, *, options, **kw):
        made.append((B, E, options.n_nodes))
        return fake_outcome(E, B=B)

    monkeypatch.setattr(ct, "run_outcome", run_outcome)
    threshold = ContactThresholdOptions(aspect=0.0072, tanner_gamma=60.0, E_range=(5.0, 40.0), rel_tol=1e-2,
                                        check=ThresholdCheck(B=(2.0,), n_nodes=81))
    with caplog.at_level(logging.INFO, logger="elastocap.studies.contact_threshold"):
        table, runs = ct.contact_threshold_curve([2.0, 4.0], threshold, ct.SolverOptions().updated(n_nodes=41))
    lines = threshold_lines(caplog)
    assert len(runs) == len(made) and len(lines) == len(made) + 2
    assert sum(" check (81 nodes) run E=" in line for line in lines) == 2
    rows = [line for line in lines if re.match(r"B=\S+: E_c ", line)]
    assert [line.split(":")[0] for line in rows] == ["B=2", "B=4"]
    assert all(", ok, " in line for line in rows) and list(table["status"]) == ["ok", "ok"]


class Synthetic(bd.RowTracer):
    """Runs replaced by rows: the sheets touch above E = 10, every run at rest, 0.25 s CPU each."""

    def run(self, E):
        if E not in self.rows:
            self.add({"E": E, "B": self.B, "run_status": RunStatus.EQUILIBRIUM, "reason": "", "final_regime": "I",
                      "touched": E > 10, "coalesced": False, "relation": "same", "cpu_s": 0.25})
        return self.rows[E]


def test_boundary_bisection_logs_one_line_a_run(caplog):
    tracer = Synthetic(2.0, MapOptions(boundaries=BoundaryOptions(rel_tol=0.005)), None)
    for E in (5.0, 15.0):
        tracer.run(E)
    with caplog.at_level(logging.INFO, logger="elastocap.studies.boundaries"):
        crossings = tracer.trace(sorted(tracer.rows))
    lines = [r.getMessage() for r in caplog.records if r.name == "elastocap.studies.boundaries"]
    assert [c["kind"] for c in crossings] == ["contact"]
    assert len(lines) == crossings[0]["n_runs"] == math.ceil(math.log2(math.log(3.0) / math.log(1.005)))
    for line in lines:
        m = re.fullmatch(r"B=2 contact bisection in \[\S+, \S+\] E=(\S+): (touches|no_contact) \(equilibrium\), "
                         r"0\.250 s CPU", line)
        assert m, line
        assert m.group(2) == ("touches" if float(m.group(1)) > 10 else "no_contact")


def test_setup_log_sends_the_studies_lines_to_the_jobs_log_file(tmp_path):
    """workflow/scripts/_common.setup_log as a script calls it: the bisection's lines end up in snakemake.log[0]."""
    spec = importlib.util.spec_from_file_location("_common", ROOT / "workflow" / "scripts" / "_common.py")
    common = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(common)
    root = logging.getLogger()
    saved = root.handlers[:], root.level
    path = tmp_path / "job.log"
    try:
        common.setup_log(types.SimpleNamespace(log=[str(path)], rule="dynamics_contact_threshold"))
        ct.bisect_threshold(fake_outcome, E_lo=5.0, E_hi=40.0, rel_tol=0.1)
        tracer = Synthetic(2.0, MapOptions(boundaries=BoundaryOptions(rel_tol=0.1)), None)
        for E in (5.0, 15.0):
            tracer.run(E)
        tracer.trace(sorted(tracer.rows))
        for handler in root.handlers:
            handler.flush()
    finally:
        for handler in root.handlers:
            if handler not in saved[0]:
                handler.close()
        root.handlers[:] = saved[0]
        root.setLevel(saved[1])
    text = path.read_text()
    assert re.search(r" INFO B=2 bisection run 1 E=5: no contact \(equilibrium\), \S+ s CPU$", text, re.M), text
    assert re.search(r" INFO B=2 contact bisection in \[5, 15\] E=8\.660254\d*: no_contact", text, re.M), text
