"""Time the static regime-map chain (exact enumeration + collocation verification) against the exact
enumeration alone and against per-point scipy solve_bvp.

Run: .venv/bin/python benchmarks/bench_statics_map.py [--quick] [--sample N] [--no-large] [--baseline REV]
     [--rounds N]

Grid and solver settings: ``config/config.yaml`` checked against the workflow schema (defaults filled in, as
the Snakefile does): 400 x 300 = 120,000 (E, B) points, E log-spaced in [0.1, 1000], B in [1, 10]; the
collocation verification with the schema's n_nodes, tol and threads (1), the agreement tolerances.

Measured, each in a fresh process (as a workflow job is: the CasADi functions are built inside the timed
call), single-threaded (BLAS/OpenMP threads 1):
  * exact alone: ``elastocap.statics.exact.enumerate_equilibria`` on the whole grid;
  * full chain: ``elastocap.statics.grid.solve_points`` on the whole grid in one piece, i.e. what one
    ``statics_chunk`` job computes (enumeration, collocation polish of every branch, agreement check, map);
  * peak memory: the peak resident set (VmHWM) of that process, and its value after the imports, before
    the call;
  * baseline: ``scipy.integrate.solve_bvp`` on the full wet + dry problem (``static_bvp`` of
    tests/helpers.py), once per regime at each of --sample random grid points (the same points
    for the three regimes), from the rigid initial guess (zm = min(1/B, 0.9), zc = zm/3 in III), tol 1e-8;
    its mean time per solve per regime times 120,000 points, summed over the three regimes, is the
    extrapolated cost of a per-point map. It is reported with how often it converged and how often its root
    is one of the exact branches (|dzm| < 1e-6) - it finds at most one root per regime and guess;
  * unless --quick or --no-large: the 1.2-million-point grid (1200 x 1000, same ranges) in 16 chunks of
    ``elastocap.grids.chunk_bounds``, one fresh process per chunk, time and peak memory each.
Also printed: the steps of the chain timed one by one (enumeration; verification cold, i.e. with the CasADi
build, and warm; the map). --quick: an 80 x 60 grid, 3 sample points, no 1.2-million grid.

Against ``--baseline`` (``benchmarks/_baseline.py``): the CPU of each step above and of the large grid's
chunks, and the whole command ``python -m elastocap equilibria`` at two points.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "VECLIB_MAXIMUM_THREADS",
             "NUMEXPR_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import copy  # noqa: E402
import multiprocessing as mp  # noqa: E402
import resource  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import yaml  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))

import _baseline  # noqa: E402
from elastocap.grids import chunk_bounds, grid_points  # noqa: E402

N_LARGE = (1200, 1000)
CHUNKS_LARGE = 16
COMMANDS = [(f"equilibria --E {E} --B {B}", ["equilibria", "--E", E, "--B", B], None)
            for E, B in (("12", "2"), ("200", "4"))]


def load_config():
    """config/config.yaml with the schema defaults filled in (snakemake.utils.validate, as the Snakefile)."""
    from snakemake.utils import validate

    with open(ROOT / "config" / "config.yaml") as fh:
        config = yaml.safe_load(fh)
    validate(config, str(ROOT / "workflow" / "schemas" / "config.schema.yaml"))
    return config


def maxrss_mib():
    """Peak resident memory of this process in MiB: VmHWM (Linux; reset by exec, unlike ru_maxrss, which a
    spawned child inherits from its parent), else ru_maxrss."""
    try:
        with open("/proc/self/status") as fh:
            for text in fh:
                if text.startswith("VmHWM:"):
                    return int(text.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


# ---- work done in fresh processes ---------------------------------------------------------------------
def _points(grid, chunks, index):
    E, B = grid_points(grid)
    lo, hi = chunk_bounds(E.size, chunks, index)
    return np.arange(lo, hi), E[lo:hi], B[lo:hi]


def work_exact(grid, allow_tensile):
    from elastocap.statics import exact

    point, E, B = _points(grid, 1, 0)
    before = maxrss_mib()
    t0, c0 = time.perf_counter(), time.process_time()
    branches = exact.enumerate_equilibria(E, B, allow_tensile=allow_tensile)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    regimes, counts = np.unique(branches.regime.astype(str), return_counts=True)
    return dict(points=E.size, wall=wall, cpu=cpu, rss_before=before, rss_peak=maxrss_mib(),
                branches=len(branches), by_regime=dict(zip(regimes.tolist(), counts.tolist())))


def work_chain(grid, chunks, index, statics):
    from elastocap.statics.grid import solve_points

    point, E, B = _points(grid, chunks, index)
    colloc = dict(statics["collocation"])
    before = maxrss_mib()
    t0, c0 = time.perf_counter(), time.process_time()
    equilibria, regime_map = solve_points(point, E, B, allow_tensile=statics["allow_tensile"],
                                          collocation_options=colloc, agreement=statics["agreement"])
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    status, counts = np.unique(regime_map["status"].astype(str), return_counts=True)
    return dict(points=E.size, wall=wall, cpu=cpu, rss_before=before, rss_peak=maxrss_mib(),
                branches=len(equilibria), unverified=int((equilibria["status"] != "ok").sum()),
                map_status=dict(zip(status.tolist(), counts.tolist())))


def work_breakdown(grid, statics):
    """The steps of solve_points timed one by one (CPU s): enumeration, verification cold (CasADi functions
    built inside), verification again (warm: the cost without the build), the one-row-per-point map."""
    from elastocap.statics import exact
    from elastocap.statics.grid import regime_map, verify

    point, E, B = _points(grid, 1, 0)
    agreement = statics["agreement"]
    out = {}
    c0 = time.process_time()
    branches = exact.enumerate_equilibria(E, B, allow_tensile=statics["allow_tensile"])
    branches.point = point[branches.point]
    out["enumerate"] = time.process_time() - c0
    for key in ("verify (cold)", "verify (warm)"):
        c0 = time.process_time()
        equilibria = verify(branches, zm_tol=agreement["zm"], zc_tol=agreement["zc"], **statics["collocation"])
        out[key] = time.process_time() - c0
    c0 = time.process_time()
    regime_map(point, E, B, equilibria)
    out["regime_map"] = time.process_time() - c0
    return out


def in_fresh_process(fn, *args):
    ctx = mp.get_context("spawn")
    with ctx.Pool(1, maxtasksperchild=1) as pool:
        return pool.apply(fn, args)


# ---- the solve_bvp baseline ---------------------------------------------------------------------------
def bvp_sample(grid, n_sample, allow_tensile, seed=0, tol=1e-8):
    from elastocap.statics import exact
    from helpers import static_bvp as bvp_equilibrium

    E_all, B_all = grid_points(grid)
    rng = np.random.default_rng(seed)
    idx = rng.choice(E_all.size, n_sample, replace=False)
    E, B = E_all[idx], B_all[idx]
    branches = exact.enumerate_equilibria(E, B, allow_tensile=allow_tensile)
    out = {}
    for regime in ("I", "II", "III"):
        times, converged, agree, exists = [], 0, 0, 0
        for j in range(n_sample):
            zm = min(1.0 / B[j], 0.9)
            t0 = time.process_time()
            sol = bvp_equilibrium(regime, E[j], B[j], zm, zm / 3 if regime == "III" else 0.0, tol=tol)
            times.append(time.process_time() - t0)
            mine = branches.zm[(branches.point == j) & (branches.regime.astype(str) == regime)]
            exists += mine.size > 0
            if sol.status == 0:
                converged += 1
                agree += bool(mine.size and np.min(np.abs(mine - sol.p[0])) < 1e-6)
        out[regime] = dict(mean=float(np.mean(times)), max=float(np.max(times)), converged=converged,
                           agree=agree, exists=exists, n=n_sample)
    return out


# ---- report -------------------------------------------------------------------------------------------
def line(name, r):
    extra = f"{r['branches']:9d} {r.get('unverified', '-'):>10}"
    return (f"{name:38} {r['points']:9d} {r['wall']:8.2f} {r['cpu']:8.2f} {r['rss_before']:8.0f} "
            f"{r['rss_peak']:8.0f} {extra}")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="80 x 60 grid, 3 sample points, no large grid")
    ap.add_argument("--sample", type=int, help="solve_bvp sample points (default 24, quick 3)")
    ap.add_argument("--no-large", action="store_true", help="skip the 1.2-million-point grid")
    _baseline.add_arguments(ap)
    a = ap.parse_args(argv)
    if a.worker:
        _baseline.emit(measure(a))
        return 0
    return _baseline.compare(__file__, argv, a, COMMANDS)


def measure(a):
    """Prints the report; returns the CPU seconds of each step, of solve_bvp a point and of the large grid."""
    warnings.filterwarnings("ignore")
    config = load_config()
    statics = config["statics"]
    grid = copy.deepcopy(statics["grid"])
    if a.quick:
        grid["E"]["n"], grid["B"]["n"] = 80, 60
    n_sample = a.sample or (3 if a.quick else 24)
    n_points = grid["E"]["n"] * grid["B"]["n"]
    print(f"grid {grid['E']['n']} x {grid['B']['n']} = {n_points} points (E {grid['E']['min']}..{grid['E']['max']}, "
          f"B {grid['B']['min']}..{grid['B']['max']}, {grid['E']['spacing']}); collocation {statics['collocation']}, "
          f"agreement {statics['agreement']}, allow_tensile {statics['allow_tensile']}")

    print(f"\n{'step (fresh process each)':38} {'points':>9} {'wall s':>8} {'CPU s':>8} {'RSS0 MiB':>8} "
          f"{'peak MiB':>8} {'branches':>9} {'unverified':>10}")
    ex = in_fresh_process(work_exact, grid, statics["allow_tensile"])
    print(line("exact enumeration alone", ex) + f"  {ex['by_regime']}")
    ch = in_fresh_process(work_chain, grid, 1, 0, statics)
    print(line("full chain (exact + collocation)", ch) + f"  map status {ch['map_status']}")

    parts = in_fresh_process(work_breakdown, grid, statics)
    print("  chain steps one by one (CPU s, fresh process): " + ", ".join(f"{k} {v:.2f}" for k, v in parts.items())
          + f"; CasADi build ~ {parts['verify (cold)'] - parts['verify (warm)']:.2f}")

    bvp = bvp_sample(grid, n_sample, statics["allow_tensile"])
    print(f"\nsolve_bvp per point (CPU time; {n_sample} random grid points, the same for each regime; rigid guess)")
    print(f"{'regime':6} {'mean ms':>8} {'max ms':>8} {'converged':>9} {'= exact':>7} {'exists':>6}")
    for regime, r in bvp.items():
        print(f"{regime:6} {1e3 * r['mean']:8.1f} {1e3 * r['max']:8.1f} {r['converged']:5d}/{r['n']:<3d} "
              f"{r['agree']:7d} {r['exists']:6d}")
    per_point = sum(r["mean"] for r in bvp.values())
    extrap = per_point * n_points
    print(f"solve_bvp, 3 regimes per point: {1e3 * per_point:.1f} ms/point; extrapolated to {n_points} points: "
          f"{extrap:.0f} s ({extrap / 3600:.2f} h)")

    print("\nratios (CPU time)")
    print(f"  solve_bvp extrapolated / full chain = {extrap / ch['cpu']:.0f}")
    print(f"  full chain / exact alone            = {ch['cpu'] / ex['cpu']:.2f}")
    print(f"  (wall: full chain / exact alone = {ch['wall'] / ex['wall']:.2f}; "
          f"per point: exact {1e6 * ex['cpu'] / n_points:.1f} us, chain {1e6 * ch['cpu'] / n_points:.1f} us, "
          f"solve_bvp {1e6 * per_point:.0f} us)")

    costs = {"exact enumeration alone, CPU s": ex["cpu"], "full chain, CPU s": ch["cpu"],
             "full chain, wall s": ch["wall"], "full chain, peak MiB": ch["rss_peak"],
             **{f"chain step {k}, CPU s": v for k, v in parts.items()},
             "solve_bvp, 3 regimes, CPU s a point": per_point}
    if a.quick or a.no_large:
        return costs
    big = copy.deepcopy(grid)
    big["E"]["n"], big["B"]["n"] = N_LARGE
    n_big = N_LARGE[0] * N_LARGE[1]
    print(f"\n{N_LARGE[0]} x {N_LARGE[1]} = {n_big} points in {CHUNKS_LARGE} chunks (fresh process per chunk)")
    print(f"{'chunk':38} {'points':>9} {'wall s':>8} {'CPU s':>8} {'RSS0 MiB':>8} {'peak MiB':>8} "
          f"{'branches':>9} {'unverified':>10}")
    rows = []
    for i in range(CHUNKS_LARGE):
        r = in_fresh_process(work_chain, big, CHUNKS_LARGE, i, statics)
        rows.append(r)
        print(line(f"chunk {i}", r), flush=True)
    tot = {k: sum(r[k] for r in rows) for k in ("points", "wall", "cpu", "branches", "unverified")}
    print(f"total: {tot['points']} points, {tot['wall']:.1f} s wall, {tot['cpu']:.1f} s CPU "
          f"({1e6 * tot['cpu'] / tot['points']:.1f} us/point), {tot['branches']} branches, "
          f"{tot['unverified']} unverified; largest chunk peak RSS {max(r['rss_peak'] for r in rows):.0f} MiB")
    return {**costs, f"{n_big} points in {CHUNKS_LARGE} chunks, CPU s": tot["cpu"],
            "largest chunk, peak MiB": max(r["rss_peak"] for r in rows)}


if __name__ == "__main__":
    sys.exit(main())
