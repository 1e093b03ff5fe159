"""Compare two results trees table by table, each quantity against its stated tolerance: ``make compare A=dir
B=dir`` (``python -m elastocap.compare A B``).

Every table (``*.parquet``, ``*.csv``) and record (``*.json``) present in either tree is read; they must hold the
same files, columns and rows. A column is compared by the first rule of ``RULES`` whose table and column patterns
match it: outcomes (strings, booleans, integers not named by a rule) must be identical, numbers within their
``Tolerance``, and measured costs (CPU, wall time) are not compared. The report gives, per table, its worst
quantity as the ratio of the difference to the tolerance (at most 1 where it holds); the exit status is 1 where
any fails.
"""

from __future__ import annotations

import argparse
import fnmatch
import json
import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

TABLES = ("*.parquet", "*.csv", "*.json")


@dataclass(frozen=True)
class Tolerance:
    """``|a - b| <= abs + rel max(|a|, |b|)``; NaN equals NaN, and infinities must be equal."""

    rel: float = 0.0
    abs: float = 0.0

    def excess(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Per element, |a - b| over what the tolerance allows (0 where equal, > 1 where it fails)."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        same = (a == b) | (np.isnan(a) & np.isnan(b))
        a_fin, b_fin = np.where(np.isfinite(a), a, 0.0), np.where(np.isfinite(b), b, 0.0)
        allowed = self.abs + self.rel * np.maximum(np.abs(a_fin), np.abs(b_fin))
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.where(allowed > 0, np.abs(a_fin - b_fin) / np.where(allowed > 0, allowed, 1.0), np.inf)
        ratio = np.where(np.isfinite(a) & np.isfinite(b), ratio, np.inf)
        return np.where(same, 0.0, ratio)


EXACT = Tolerance()


@dataclass(frozen=True)
class Rule:
    """Columns ``column`` (fnmatch) of tables ``table`` (a path pattern relative to the tree) are compared with
    ``tolerance`` (None: not compared), for the stated ``reason``."""

    table: str
    column: str
    tolerance: Tolerance | None
    reason: str


@dataclass(frozen=True)
class RowExemption:
    """On the rows of tables ``table`` where column ``where[0]`` is ``where[1]`` in both trees, ``columns`` are not
    compared (every other row meets their rule), for the stated ``reason``; the ``where`` column is compared as
    usual."""

    table: str
    where: tuple[str, str]
    columns: tuple[str, ...]
    reason: str


EXEMPTIONS = (
    RowExemption("*contact_threshold_runs*", ("closure", "asymptotic"),
                 ("T_end", "T_h_tip_min", "h_tip_min", "h_tip_end", "h_tip_decade_before", "zm_end", "n_steps"),
                 "an asymptotic closure ends at the step where H(0) ~ 1/T crosses zero by rounding "
                 "(studies.contact_threshold.closure)"),
)


RULES = (
    Rule("*", "cpu_s*", None, "CPU time is measured, not computed"),
    Rule("*", "*cpu*", None, "CPU time is measured, not computed"),
    Rule("*", "wall*", None, "wall time is measured"),
    Rule("*", "n_steps", Tolerance(rel=0.1, abs=5), "step counts follow the rounding of the error estimates"),
    Rule("*", "n_rejected", Tolerance(rel=0.5, abs=5), "rejections follow the rounding of the error estimates"),
    Rule("*", "n_newton", Tolerance(rel=0.1, abs=10), "iteration counts follow the rounding"),
    Rule("*", "n_jacobians", Tolerance(rel=0.2, abs=5), "iteration counts follow the rounding"),
    Rule("*", "n_factorisations", Tolerance(rel=0.2, abs=5), "iteration counts follow the rounding"),
    Rule("*", "newton_residual", None, "Newton's final residual is below its tolerance, its digits are rounding"),
    Rule("*", "static_residual", Tolerance(abs=1e-6), "a residual below 1e-6 is rounding (verified below 1e-4)"),
    Rule("*", "static_distance", Tolerance(abs=1e-6), "a distance below 1e-6 is rounding (verified below 1e-4)"),
    Rule("*", "T_h_tip_min", Tolerance(rel=0.05), "the time of the sampled minimum of H(0), on rows 5 % of T apart"),
    Rule("*", "final_exponent", Tolerance(abs=1e-6), "the local exponent of a run at rest: a plateau at zero"),
    Rule("*power_laws*", "exponent", Tolerance(abs=0.025),
         "a plateau is n(T) within 0.025 of one level, so its level is defined to 0.025"),
    Rule("*power_laws*", "T_from", Tolerance(rel=0.1), "a fit window's end, picked by a threshold on n(T)"),
    Rule("*power_laws*", "T_to", Tolerance(rel=0.1), "a fit window's end, picked by a threshold on n(T)"),
    Rule("*power_laws*", "prefactor", Tolerance(rel=0.03), "fitted on a window picked by a threshold"),
    Rule("*trajectory*", "inflow", Tolerance(rel=1e-3, abs=1e-7), "the inflow at rest is the film's seepage"),
    Rule("*trajectory*", "dzm_dT", Tolerance(rel=1e-3, abs=1e-8), "the speed at rest: rounding of Zm over a step"),
    Rule("*trajectory*", "theta_d", Tolerance(rel=1e-3, abs=1e-6), "(k dZm/dT)^(1/3) of a speed near zero"),
    Rule("*", "T_end*", Tolerance(rel=1e-4), "the time a rest is verified, after a doubling of T"),
    Rule("*", "reason", EXACT, "a sentence, compared with its numbers masked (they are columns of their own)"),
    Rule("*", "*", Tolerance(rel=1e-6, abs=1e-12), "a computed number, to the solvers' tolerances"),
)


def rule_for(table: str, column: str) -> Rule:
    for rule in RULES:
        if fnmatch.fnmatch(table, rule.table) and fnmatch.fnmatch(column, rule.column):
            return rule
    raise LookupError(column)


def _files(root: Path):
    return sorted({str(p.relative_to(root)) for pattern in TABLES for p in root.rglob(pattern)})


def _flatten(record, prefix=""):
    if isinstance(record, dict):
        out = {}
        for key, value in record.items():
            out.update(_flatten(value, f"{prefix}{key}."))
        return out
    if isinstance(record, list):
        out = {}
        for i, value in enumerate(record):
            out.update(_flatten(value, f"{prefix}{i}."))
        return out
    return {prefix.rstrip("."): record}


def _read(path: Path):
    """A table as {column: array}; a summary table of (quantity, value) rows as one column per quantity, so
    that each quantity meets its own rule."""
    if path.suffix == ".json":
        flat = _flatten(json.loads(path.read_text()))
        return {key: np.array([value], dtype=object) for key, value in flat.items()}
    from elastocap.io import read_table

    frame = read_table(path)
    if list(frame.columns) == ["quantity", "value"]:
        return {str(q): np.array([v]) for q, v in zip(frame["quantity"], frame["value"])}
    return {column: frame[column].to_numpy() for column in frame.columns}


def _kind(values: np.ndarray) -> str:
    """"float", "int" (not bool) or "other" for a column's values."""
    if values.dtype.kind in "fc":
        return "float"
    if values.dtype.kind in "iu":
        return "int"
    if values.dtype.kind == "O" and len(values):
        if all(isinstance(v, float) or v is None for v in values):
            return "float"
        if all(isinstance(v, int) and not isinstance(v, bool) for v in values):
            return "int"
    return "other"


def _as_float(values):
    return np.array([math.nan if v is None else v for v in values], dtype=float)


@dataclass
class Finding:
    table: str
    column: str
    worst: float
    detail: str
    reason: str

    @property
    def holds(self) -> bool:
        return self.worst <= 1.0


def compare_table(name: str, a: dict, b: dict) -> list[Finding]:
    """Every column's finding, or one finding for a difference of shape."""
    if set(a) != set(b):
        only = sorted(set(a) ^ set(b))
        return [Finding(name, "(columns)", math.inf, f"columns in one tree only: {only}", "same columns")]
    rows = {len(v) for v in a.values()} | {len(v) for v in b.values()}
    if len(rows) > 1:
        return [Finding(name, "(rows)", math.inf, f"row counts {sorted(rows)}", "same rows")]
    out = []
    for column in a:
        rule = rule_for(name, column)
        if rule.tolerance is None:
            continue
        x, y = a[column], _exempted(name, column, a, b)
        kinds = {_kind(x), _kind(y)}
        if kinds == {"float"} or kinds <= {"float", "int"} and rule.column != "*":
            excess = rule.tolerance.excess(_as_float(x), _as_float(y)) if len(x) else np.zeros(0)
            i = int(np.argmax(excess)) if len(excess) else 0
            worst = float(excess[i]) if len(excess) else 0.0
            detail = f"row {i}: {x[i]!r} vs {y[i]!r}" if worst > 0 else "equal"
        else:
            if column == "reason":
                x, y = [_masked(v) for v in x], [_masked(v) for v in y]
            differ = [i for i, (p, q) in enumerate(zip(x, y)) if not _same_value(p, q, rule.tolerance)]
            worst = math.inf if differ else 0.0
            detail = f"row {differ[0]}: {x[differ[0]]!r} vs {y[differ[0]]!r} ({len(differ)} rows)" if differ \
                else "identical"
        out.append(Finding(name, column, worst, detail, rule.reason))
    return out


def _exempted(table: str, column: str, a: dict, b: dict) -> np.ndarray:
    """b's column with a's values on the rows an ``EXEMPTIONS`` entry takes out of the comparison."""
    y = b[column]
    for e in EXEMPTIONS:
        if fnmatch.fnmatch(table, e.table) and column in e.columns and e.where[0] in a:
            name, value = e.where
            y = np.where((a[name] == value) & (b[name] == value), a[column], y)
    return y


def _as_number(v):
    """A string that spells a number, as that number; None otherwise."""
    if isinstance(v, str):
        try:
            return float(v)
        except ValueError:
            return None
    return None


_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _masked(text):
    """A sentence with its numbers replaced by '#': what it says, not the digits it quotes (those are columns)."""
    return _NUMBER.sub("#", text) if isinstance(text, str) else text


def _same_value(p, q, tolerance: Tolerance) -> bool:
    """Equal, both NaN, or both spelling numbers within ``tolerance`` (a column of mixed text and numbers)."""
    if p == q or (_isnan(p) and _isnan(q)):
        return True
    a, b = _as_number(p), _as_number(q)
    return a is not None and b is not None and float(tolerance.excess([a], [b])[0]) <= 1.0


def _isnan(v):
    return isinstance(v, float) and math.isnan(v)


def compare_trees(a: Path, b: Path) -> list[Finding]:
    files_a, files_b = _files(a), _files(b)
    out = [Finding(f, "(file)", math.inf, "in one tree only", "same files")
           for f in sorted(set(files_a) ^ set(files_b))]
    for name in sorted(set(files_a) & set(files_b)):
        out += compare_table(name, _read(a / name), _read(b / name))
    return out


def report(findings: list[Finding]) -> str:
    """Per table its worst quantity, then every quantity that fails."""
    lines = [f"{'table':<58} {'worst column':<26} {'excess':>9}  detail"]
    by_table = {}
    for f in findings:
        if f.table not in by_table or f.worst > by_table[f.table].worst:
            by_table[f.table] = f
    for name, f in sorted(by_table.items()):
        lines.append(f"{name:<58} {f.column:<26} {f.worst:>9.3g}  {f.detail}")
    failed = [f for f in findings if not f.holds]
    lines.append(f"{len(by_table)} tables, {len(findings)} quantities compared; {len(failed)} outside tolerance")
    lines += [f"  FAIL {f.table} {f.column}: {f.detail} ({f.reason})" for f in failed]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m elastocap.compare", description=__doc__.split("\n\n")[0])
    parser.add_argument("A", type=Path, help="a results tree")
    parser.add_argument("B", type=Path, help="another results tree")
    args = parser.parse_args(argv)
    for tree in (args.A, args.B):
        if not tree.is_dir():
            parser.error(f"{tree} is not a directory")
    findings = compare_trees(args.A, args.B)
    print(report(findings))
    return 0 if all(f.holds for f in findings) else 1


if __name__ == "__main__":
    sys.exit(main())
