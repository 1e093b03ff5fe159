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
        allowed = self.abs + self.rel * np.maximum(np.abs(a), np.abs(b))
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.where(allowed > 0, np.abs(a - b) / np.where(allowed > 0, allowed, 1.0), np.inf)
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
    """A table as {column: array}."""
    if path.suffix == ".json":
        flat = _flatten(json.loads(path.read_text()))
        return {key: np.array([value], dtype=object) for key, value in flat.items()}
    from elastocap.io import read_table

    frame = read_table(path)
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
        x, y = a[column], b[column]
        kinds = {_kind(x), _kind(y)}
        if kinds == {"float"} or kinds <= {"float", "int"} and rule.column != "*":
            excess = rule.tolerance.excess(_as_float(x), _as_float(y)) if len(x) else np.zeros(0)
            i = int(np.argmax(excess)) if len(excess) else 0
            worst = float(excess[i]) if len(excess) else 0.0
            detail = f"row {i}: {x[i]!r} vs {y[i]!r}" if worst > 0 else "equal"
        else:
            differ = [i for i, (p, q) in enumerate(zip(x, y)) if not (p == q or (_isnan(p) and _isnan(q)))]
            worst = math.inf if differ else 0.0
            detail = f"row {differ[0]}: {x[differ[0]]!r} vs {y[differ[0]]!r} ({len(differ)} rows)" if differ \
                else "identical"
        out.append(Finding(name, column, worst, detail, rule.reason if rule.column != "*" or worst else "exact"))
    return out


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
