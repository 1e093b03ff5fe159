"""Time per branch of the collocation polish, and its accuracy against the node count, beside a baseline's.

Run: .venv/bin/python benchmarks/bench_collocation.py [n_branches] [--baseline REV] [--rounds N]

Batches of regime-I branches (E in [0.1, 8], B in [1.2, 6]) and regime-II branches (E in [12, 40],
B in [1.8, 3]), started from the simple guess zm = min(1/B, 0.95) (the rigid Jurin height), solved with 1
and 2 threads. Accuracy: for regime I the hand closed form f(s) = B s H(s) - 1 (see tests/test_collocation.py)
gives the error estimate |f(zm)/f'(zm)|; for all regimes the spread of zm over n_nodes = 2, 4, 8.

Against ``--baseline`` (``benchmarks/_baseline.py``): the CPU per branch of every (regime, nodes, threads)
polish, and the whole command ``python -m elastocap equilibria --collocation-only`` at two points.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import _baseline  # noqa: E402
from elastocap.statics import collocation as col  # noqa: E402

COMMANDS = [(f"equilibria --collocation-only --E {E} --B {B}",
             ["equilibria", "--collocation-only", "--E", E, "--B", B], None) for E, B in (("5", "2"), ("20", "2.5"))]


def closed_form_error(E, B, s):
    """|f(s)/f'(s)| for the regime-I closed form (Newton step length = error estimate of the root)."""
    G = B * E

    def f(s):
        L = 1 - s
        dH = G * s**3 * L / 6 + G * s**2 * L**2 / 4
        return B * s * (1 - dH * L + G * s**3 * L**2 / 12 + G * s**2 * L**3 / 12) - 1

    h = 1e-6
    return np.abs(f(s) / ((f(s + h) - f(s - h)) / (2 * h)))


def branches(regime, n, rng):
    if regime == "I":
        E, B = rng.uniform(0.1, 8.0, n), rng.uniform(1.2, 6.0, n)
    else:
        E, B = rng.uniform(12.0, 40.0, n), rng.uniform(1.8, 3.0, n)
    return E, B, np.minimum(1 / B, 0.95)


def timed(regime, E, B, zm0, threads, n_nodes, repeats=3):
    col.polish(regime, E[:16], B[:16], zm0[:16], 0.0, threads=threads, n_nodes=n_nodes)  # build, cache
    best, cpu = np.inf, np.inf
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        r = col.polish(regime, E, B, zm0, 0.0, threads=threads, n_nodes=n_nodes)
        best, cpu = min(best, time.perf_counter() - t0), min(cpu, time.process_time() - c0)
    return r, best, cpu


def measure(n=10_000):
    """Prints the report; returns the CPU microseconds per branch of each polish."""
    costs = {}
    rng = np.random.default_rng(20110101)
    print(f"{'regime':6} {'nodes':5} {'threads':7} {'wall us/br':>10} {'cpu us/br':>9} {'converged':>9} "
          f"{'max resid':>9}")
    results = {}
    for regime in ("I", "II"):
        E, B, zm0 = branches(regime, n, rng)
        for n_nodes in (2, 4, 8):
            for threads in (1, 2):
                r, dt, cpu = timed(regime, E, B, zm0, threads, n_nodes)
                results[regime, n_nodes] = r
                costs[f"polish {regime}, {n_nodes} nodes, {threads} threads: CPU us a branch"] = cpu / n * 1e6
                print(f"{regime:6} {n_nodes:5d} {threads:7d} {dt / n * 1e6:10.1f} {cpu / n * 1e6:9.1f} "
                      f"{r.converged.mean():9.4f} "
                      f"{np.nanmax(r.residual[r.converged]):9.1e}")
        ok = np.all([results[regime, k].converged for k in (2, 4, 8)], axis=0)
        spread = np.ptp([results[regime, k].zm[ok] for k in (2, 4, 8)], axis=0).max()
        print(f"regime {regime}: max |zm(n=2,4,8) spread| = {spread:.1e} over {ok.sum()} branches")
        if regime == "I":
            for k in (2, 4, 8):
                r = results[regime, k]
                err = closed_form_error(E[r.converged], B[r.converged], r.zm[r.converged])
                print(f"regime I, n_nodes={k}: max closed-form error estimate |dzm| = {err.max():.1e}")
        failed = results[regime, 4]
        reasons, counts = np.unique(failed.status, return_counts=True)
        print(f"regime {regime} status counts (n=4): {dict(zip(reasons, counts.tolist()))}")
        print(f"regime {regime} admissible-looking roots (n=4): h_min>0 {np.mean(failed.h_min > 0):.3f}, "
              f"tip force>=0 {np.mean(failed.tip_force >= 0):.3f}")
    return costs


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("n_branches", type=int, nargs="?", default=10_000)
    _baseline.add_arguments(parser)
    args = parser.parse_args(argv)
    if args.worker:
        _baseline.emit(measure(args.n_branches))
        return 0
    return _baseline.compare(__file__, argv, args, COMMANDS)


if __name__ == "__main__":
    sys.exit(main())
