"""Generated C (``elastocap.dynamics.codegen``) against CasADi's interpreter, measured in the same run.

Run: .venv/bin/python benchmarks/bench_codegen.py [--repeats R] [--map-points M] [--nodes 41 81] [--sharp]
     [--cflags ...] [--quick] [--baseline REV] [--rounds N]

Both evaluations run in this one process (one BLAS thread); every CPU time is ``time.process_time`` (the
compiler's own CPU from ``os.times`` of the children) and the minimum over ``--repeats`` repetitions, the
two evaluations interleaved so that both see the same load. The cache of compiled libraries is a fresh
temporary directory, so every compile below is cold.

1. Per call: each function of the film problem (regime I) at each ``--nodes``, called as the stepper calls it
   (``_Buffered``: inputs copied in, outputs copied out) at the early state; microseconds per call, the ratio
   interpreted / compiled, and the CPU seconds to compile that function alone.
2. Compile: CPU seconds to generate, compile and load one (regime, n_nodes, contact model) set, for
   ``codegen.HOT`` and for all functions, against the seconds to build the interpreted functions (film; with
   ``--sharp`` also the sharp model's three regimes).
3. Whole runs: ``--map-points`` points of ``dynamics.map`` (config/config.yaml: film, 41 nodes, rtol 1e-5,
   ``dynamic_map.run_point`` with the map's solver options) and the fig4c film case at 81 nodes
   (dynamics.solver, rtol 1e-6, to rest), interpreted, with ``HOT`` generated and with all generated, each
   run in the three modes back to back and timed by its minimum over the repeats; CPU of the runs (kernel:
   functions built) and the ratio to the interpreter, then the ratio with the set's compile
   charged once to those runs (a cold cache), the number of runs that pay for one compile, and the largest
   |dZm| of the final states against the interpreter's (the same expression graph: rounding).

Against ``--baseline`` (``benchmarks/_baseline.py``): every cost above of both trees, and the whole command
``python -m elastocap simulate`` of fig4c interpreted and with ``ELASTOCAP_CODEGEN=1`` (on a cache warmed by
one untimed run of each tree).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import numpy as np  # noqa: E402
import yaml  # noqa: E402

import _baseline  # noqa: E402

from elastocap.config import resolve_case  # noqa: E402
from elastocap.dynamics import codegen  # noqa: E402
from elastocap.dynamics.contact_model import FilmParameters  # noqa: E402
from elastocap.dynamics.problem import ElastocapillaryProblem, _Compiled, early_state  # noqa: E402
from elastocap.dynamics.simulate import simulate  # noqa: E402
from elastocap.studies.dynamic_map import map_points, run_point  # noqa: E402
from elastocap.studies.options import MapOptions  # noqa: E402

FUNCTIONS = ("residual", "linearise", "g", "bdf_residual", "diagnostics")
FIG4C = ["--E", "44.21033249158251", "--B", "2.834109", "--k", "0.0023265408120765993", "--contact", "film",
         "--delta", "0.01", "--out", "{tmp}/fig4c.csv", "--quiet"]
"""The fig4c case of config/config.yaml on the command line (its E, B and k; film, delta 0.01, 81 nodes)."""
CACHE = {"ELASTOCAP_CACHE": "{tmp}/casadi"}
COMMANDS = [("simulate fig4c, interpreted", ["simulate", *FIG4C], {**CACHE, "ELASTOCAP_CODEGEN": "0"}),
            ("simulate fig4c, ELASTOCAP_CODEGEN=1", ["simulate", *FIG4C], {**CACHE, "ELASTOCAP_CODEGEN": "1"})]
"""The whole commands; the compiled one on a cache warmed by ``WARM_UP`` (each tree its own libraries)."""
WARM_UP = COMMANDS[1:]


def _cpu_with_children():
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def build(n_nodes, generated, regime="I", film=True):
    """(the functions of the problem at n_nodes with ``generated`` compiled (film: regime I), CPU seconds to
    build them, compiler included)."""
    t0 = _cpu_with_children()
    fns = _Compiled(regime, n_nodes, film, generated=generated)
    return fns, _cpu_with_children() - t0


def per_call(fns, n_nodes, calls):
    """Microseconds per call of each function at the early state of a film problem."""
    problem = ElastocapillaryProblem(30.0, 2.0, k=0.006, n_nodes=n_nodes, film=FilmParameters(0.01, 1.0))
    y = early_state(problem, 1e-3)
    gdot = np.zeros(problem.m)
    args = {"residual": (y, gdot, problem.p), "linearise": (y, gdot, problem.p), "g": (y,),
            "bdf_residual": (y, gdot, 1.0, problem.p), "diagnostics": (y, gdot, problem.p)}
    out = {}
    for name in FUNCTIONS:
        fn, a = getattr(fns, name), args[name]
        t0 = time.process_time()
        for _ in range(calls):
            fn(*a)
        out[name] = (time.process_time() - t0) / calls * 1e6
    return out


def whole_runs(points, map_options, case, case_options, modes, repeats):
    """Per mode (a set of generated functions): CPU seconds and final Zm of the map points and of the fig4c
    run. Every run is repeated in every mode back to back (the modes see the same load) and timed by its
    minimum over ``repeats``."""
    runs = [("map", p) for p in points] + [("case", None)]
    best = {mode: [np.inf] * len(runs) for mode in modes}
    final = {mode: [None] * len(runs) for mode in modes}
    for _ in range(repeats):
        for j, (kind, point) in enumerate(runs):
            for mode, chosen in modes.items():
                codegen.enable(chosen)
                t0 = time.process_time()
                if kind == "map":
                    row = run_point(point, map_options)
                    out = (row.get("zm_end", np.nan), row["run_status"], 0)
                else:
                    run = simulate(case["E"], case["B"], k=case["k"], contact="film", delta=case["delta"],
                                   options=case_options, profile_times=[])
                    out = (float(run.trajectory["zm"].iloc[-1]), str(run.status), int(run.n_steps))
                best[mode][j] = min(best[mode][j], time.process_time() - t0)
                final[mode][j] = out
    codegen.enable(())
    return {mode: dict(map=sum(best[mode][:-1]), case=best[mode][-1],
                       map_zm=np.array([f[0] for f in final[mode][:-1]], float),
                       statuses=[f[1] for f in final[mode][:-1]], case_zm=final[mode][-1][0],
                       case_status=final[mode][-1][1], steps=final[mode][-1][2]) for mode in modes}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--calls", type=int, default=2000)
    parser.add_argument("--nodes", type=int, nargs="+", default=[41, 81])
    parser.add_argument("--map-points", type=int, default=16, help="map points sampled (0: skip whole runs)")
    parser.add_argument("--cflags", nargs="+", default=None, help=f"compiler flags (default {codegen.CFLAGS})")
    parser.add_argument("--sharp", action="store_true", help="also the compile CPU of the sharp sets (I, II, III)")
    parser.add_argument("--quick", action="store_true", help="41 nodes, one repeat, 4 map points")
    _baseline.add_arguments(parser)
    args = parser.parse_args(argv)
    if args.worker:
        _baseline.emit(measure(args))
        return 0
    return _baseline.compare(__file__, argv, args, COMMANDS, WARM_UP)


def measure(args):
    """Prints the report; returns every cost: per call (us), per compile and per whole run (CPU s)."""
    costs = {}
    if args.quick:
        args.nodes, args.repeats, args.map_points, args.calls = [41], 1, 4, 500
    if codegen.compiler() is None:
        print("no C compiler ($CC, cc, gcc): nothing to compare")
        return costs
    if args.cflags:
        codegen.CFLAGS = tuple(args.cflags)
    cfg = yaml.safe_load(open(ROOT / "config" / "config.yaml"))
    sets = {"hot": codegen.HOT, "all": codegen.ALL}
    with tempfile.TemporaryDirectory() as cache:
        os.environ[codegen.ENV_CACHE] = cache
        os.environ.pop(codegen.ENV_SWITCH, None)
        print(f"compiler {' '.join(codegen.compiler())}, flags {' '.join(codegen.CFLAGS)}; min over "
              f"{args.repeats} repeats, process CPU (compiler: children's CPU); hot = {', '.join(codegen.HOT)}")
        print("1. per call (us, through the buffer interface), film problem, regime I")
        print(" | ".join(["nodes", "function", "interpreted us", "compiled us", "ratio", "compile alone s"]))
        compile_s = {}
        for n in args.nodes:
            interp, build_i = build(n, ())
            alone = {name: build(n, (name,))[1] for name in FUNCTIONS}
            compile_s[n] = {key: build(n, chosen)[1] for key, chosen in sets.items()}
            native = build(n, codegen.ALL)[0]
            assert set(native.generated) == set(FUNCTIONS), "compilation failed"
            best_i, best_c = {}, {}
            for _ in range(args.repeats):
                for fns, best in ((interp, best_i), (native, best_c)):
                    for name, us in per_call(fns, n, args.calls).items():
                        best[name] = min(best.get(name, np.inf), us)
            for name in FUNCTIONS:
                costs[f"{n} nodes, {name}: interpreted us a call"] = best_i[name]
                costs[f"{n} nodes, {name}: compiled us a call"] = best_c[name]
                print(f"{n} | {name} | {best_i[name]:.1f} | {best_c[name]:.1f} | {best_i[name] / best_c[name]:.1f} | "
                      f"{alone[name]:.2f}")
            costs.update({f"{n} nodes, build interpreted s": build_i, f"{n} nodes, compile hot s": compile_s[n]["hot"],
                          f"{n} nodes, compile all s": compile_s[n]["all"]})
            print(f"2. {n} nodes, build CPU s: interpreted {build_i:.2f}; generated, compiled and loaded: hot "
                  f"{compile_s[n]['hot']:.2f}, all {compile_s[n]['all']:.2f}")
            if args.sharp:
                sharp = {regime: {key: build(n, chosen, regime, False)[1] for key, chosen in sets.items()}
                         for regime in ("I", "II", "III")}
                print(f"2. {n} nodes, sharp, compile CPU s hot / all: "
                      + ", ".join(f"{r} {v['hot']:.2f} / {v['all']:.2f}" for r, v in sharp.items()))
        if not args.map_points:
            return costs
        section = MapOptions.from_section(cfg["dynamics"]["map"])
        map_options = section.solver_options(cfg["dynamics"]["solver"])
        points = map_points(section)
        every = max(1, len(points) // args.map_points)
        sample = points.iloc[::every].to_dict("records")
        case, case_options = resolve_case(cfg["dynamics"]["cases"]["fig4c"], cfg["dynamics"]["solver"])
        for n in {map_options.n_nodes, case_options.n_nodes} - set(compile_s):
            compile_s[n] = {key: build(n, chosen)[1] for key, chosen in sets.items()}
        modes = {"interpreted": (), **sets}
        for n in {map_options.n_nodes, case_options.n_nodes}:   # built before timing
            for chosen in modes.values():
                build(n, chosen)
        results = whole_runs(sample, map_options, case, case_options, modes, args.repeats)
        i = results["interpreted"]
        n_map, n_case = map_options.n_nodes, case_options.n_nodes
        print("3. whole runs, kernel CPU s; ratio interpreted / generated; with the compile charged once")
        print(f"map, {len(sample)} points at {n_map} nodes, interpreted {i['map']:.2f} s "
              f"({i['map'] / len(sample):.3f} s per point); fig4c film at {n_case} nodes ({i['steps']} steps), "
              f"interpreted {i['case']:.2f} s")
        for mode, c in results.items():
            costs[f"map, {len(sample)} points, {mode}: CPU s"] = c["map"]
            costs[f"fig4c, {mode}: CPU s"] = c["case"]
        for mode in sets:
            c = results[mode]
            saved_point = (i["map"] - c["map"]) / len(sample)
            dzm = np.nanmax(np.abs(i["map_zm"] - c["map_zm"]))
            print(f"{mode}: map {c['map']:.2f} s, ratio {i['map'] / c['map']:.2f}, with the "
                  f"{compile_s[n_map][mode]:.1f} s compile {i['map'] / (c['map'] + compile_s[n_map][mode]):.2f}, "
                  f"compile paid after {compile_s[n_map][mode] / saved_point if saved_point > 0 else np.inf:.0f} "
                  f"points; statuses equal {i['statuses'] == c['statuses']}, max |dZm| {dzm:.1e}")
            saved_run = i["case"] - c["case"]
            print(f"{mode}: fig4c {c['case']:.2f} s, ratio {i['case'] / c['case']:.2f}, with the "
                  f"{compile_s[n_case][mode]:.1f} s compile {i['case'] / (c['case'] + compile_s[n_case][mode]):.2f}, "
                  f"compile paid after {compile_s[n_case][mode] / saved_run if saved_run > 0 else np.inf:.0f} runs; "
                  f"status {c['case_status']} (interpreted {i['case_status']}), "
                  f"|dZm| {abs(i['case_zm'] - c['case_zm']):.1e}")
    return costs


if __name__ == "__main__":
    sys.exit(main())
