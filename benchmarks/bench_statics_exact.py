"""Time the exact static enumeration on the paper's Fig. 2 grid against per-point solve_bvp and a baseline's.

Grid: 400 E values log-spaced in [0.1, 1000] x 300 B values log-spaced in [1, 10] (120,000 points; --quick:
40 x 30). Peer: scipy.integrate.solve_bvp on the full wet + dry problem (the reference formulation of
tests/test_statics_exact.py), one solve per point per regime from the rigid initial guess, on a small
random sample (--sample, default 20; --quick 3). Against ``--baseline`` (``benchmarks/_baseline.py``): the
enumeration's time and the whole command ``python -m elastocap equilibria`` at two points.
Run: .venv/bin/python benchmarks/bench_statics_exact.py [--quick] [--sample N] [--baseline REV] [--rounds N]
"""

from __future__ import annotations

import argparse
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))

import _baseline  # noqa: E402
from elastocap.statics import exact  # noqa: E402
from helpers import static_bvp as bvp_equilibrium  # noqa: E402

COMMANDS = [(f"equilibria --E {E} --B {B}", ["equilibria", "--E", E, "--B", B], None)
            for E, B in (("12", "2"), ("200", "4"))]


def grid(n_E=400, n_B=300):
    E, B = np.meshgrid(np.geomspace(0.1, 1000.0, n_E), np.geomspace(1.0, 10.0, n_B), indexing="ij")
    return E.ravel(), B.ravel()


def time_enumeration(E, B, repeats=3):
    exact.enumerate_equilibria(E[:100], B[:100])
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        branches = exact.enumerate_equilibria(E, B)
        times.append(time.perf_counter() - t0)
    tracemalloc.start()
    exact.enumerate_equilibria(E, B)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return branches, min(times), peak


def time_baseline(E, B, n_sample=20, seed=0):
    rng = np.random.default_rng(seed)
    idx = rng.choice(len(E), n_sample, replace=False)
    out = {}
    for regime in ("I", "II", "III"):
        t0 = time.perf_counter()
        converged = 0
        for i in idx:
            zm = min(1.0 / B[i], 0.9)
            sol = bvp_equilibrium(regime, E[i], B[i], zm, zm / 3 if regime == "III" else 0.0, tol=1e-6,
                                  max_nodes=5000)
            converged += sol.status == 0
        out[regime] = ((time.perf_counter() - t0) / n_sample, converged)
    return out


def measure(n_E=400, n_B=300, n_sample=20):
    """Prints the report; returns the seconds of the enumeration (whole grid and a point) and of solve_bvp."""
    E, B = grid(n_E, n_B)
    branches, t_exact, peak = time_enumeration(E, B)
    m = branches.per_point(len(E))
    print(f"exact enumeration: {len(E)} points, {len(branches)} branches, {t_exact:.2f} s "
          f"({1e3 * t_exact / len(E):.4f} ms/point, all regimes), peak traced memory {peak / 2**20:.0f} MiB")
    print(f"  points with I {m['has_I'].sum()}, II {m['has_II'].sum()}, III {m['has_III'].sum()}, "
          f"filled {m['filled'].sum()}, >1 branch {(m['n_branches'] > 1).sum()}, "
          f"none {(m['n_branches'] == 0).sum()}; max residual {branches.residual.max():.1e}")
    base = time_baseline(E, B, n_sample)
    per_point = t_exact / len(E)
    for regime, (t, conv) in base.items():
        print(f"solve_bvp regime {regime}: {1e3 * t:.1f} ms/point ({conv}/{n_sample} converged); "
              f"ratio to exact (all regimes) {t / per_point:.0f}x")
    total = sum(t for t, _ in base.values())
    print(f"solve_bvp, three regimes per point: {1e3 * total:.1f} ms/point; estimated full grid "
          f"{total * len(E) / 60:.0f} min; ratio {total / per_point:.0f}x (and it finds one root per regime "
          f"per initial guess, not all branches)")
    return {"exact enumeration, whole grid s": t_exact, "exact enumeration, us a point": 1e6 * per_point,
            **{f"solve_bvp regime {regime}, ms a point": 1e3 * t for regime, (t, _) in base.items()}}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a 40 x 30 grid, 3 solve_bvp points")
    parser.add_argument("--sample", type=int, help="solve_bvp sample points (default 20, quick 3)")
    _baseline.add_arguments(parser)
    args = parser.parse_args(argv)
    if args.worker:
        n_E, n_B = (40, 30) if args.quick else (400, 300)
        _baseline.emit(measure(n_E, n_B, args.sample or (3 if args.quick else 20)))
        return 0
    return _baseline.compare(__file__, argv, args, COMMANDS)


if __name__ == "__main__":
    sys.exit(main())
