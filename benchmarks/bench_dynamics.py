"""The dynamic solver against a baseline commit's, in the same run: kernel CPU, whole command, IDAS, the map.

Run: .venv/bin/python benchmarks/bench_dynamics.py [--baseline REV] [--repeats R] [--map-points M] [--no-idas]
     [--codegen workflow|0|1|all]

Baseline: ``git archive REV elastocap`` (default HEAD~1, HEAD's parent; ``none``: the working tree alone;
``benchmarks/_baseline.py``) unpacked in a temporary directory and put first on the path of its processes;
each solver runs in its own processes, one BLAS thread, and every time below is the minimum over
``--repeats`` repetitions (the machine is shared). Every ratio is baseline / working tree (above 1: the
working tree is cheaper), measured in the same run; no targets.

1. Kernel: the three film runs of the default configuration (fig4a, fig4b, fig4c: dynamics.solver defaults,
   81 nodes, rtol 1e-6, film delta = 0.01, to rest), CPU seconds of ``simulate`` only (process time, after one
   warm-up run that builds the CasADi functions). Printed: CPU, steps, Newton iterations, final Zm of both and
   their difference, the ratio.
2. Whole command (as a user waits for it): ``python -m elastocap simulate`` for the same three cases, wall
   time and the child's CPU, start-up, imports, function building and writing the tables included.
3. Peer: SUNDIALS IDAS (CasADi ``integrator``) on the same film DAE (regime I with the disjoining pressure:
   the film model never switches, so one fixed-regime DAE is the whole run, label events aside), in
   semi-explicit form: the conserved quantities c = g(y) (cell contents, Zm) are the differential states with
   dc/dT = the cell's net flux and dZm/dT = theta_d^3 / k from Tanner's row; every other row and g(y) - c = 0
   are the algebraic equations in y. From the same early state to the current solver's end time, rtol 1e-6,
   atol 1e-9, error control on c only (``suppress_algebraic``); CPU of the integrator call (one output, no
   recording, no rest test). Its ratio to the current kernel and its final Zm.
Generated C (``--codegen``, default ``workflow``): both trees' processes compile what the workflow's jobs
compile (the kernel and the commands ``codegen.HOT``, the residual and the Newton iterations, as every dynamics
job; the map as its jobs choose, ``codegen.for_runs``), in a cache compiled before any timing (its wall time is
printed, not counted); ``0`` times the interpreter.

4. The map: ``dynamics.map`` of config/config.yaml (film, 41 nodes, rtol 1e-5; each solver with the map's
   options as its own code reads them),
   ``--map-points`` points spread over the grid (every j-th point), ``dynamic_map.run_point`` as the workflow
   calls it; mean ``cpu_s`` per point of both, each point's least over the repeats (interleaved, as the
   kernel's; the outcomes must be the same at every repeat).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import _baseline  # noqa: E402

CASES = ("fig4a", "fig4b", "fig4c")

SETUP = r'''
import json, sys, yaml
from elastocap.config import resolve_case
cfg = yaml.safe_load(open(sys.argv[1]))
out = {}
for name in sys.argv[2].split(","):
    r = resolve_case(cfg["dynamics"]["cases"][name], cfg["dynamics"]["solver"])
    r = r if isinstance(r, dict) else {**r[0], "n_nodes": r[1].n_nodes}
    out[name] = dict(E=r["E"], B=r["B"], k=r["k"], delta=r["delta"], n_nodes=r["n_nodes"])
print(json.dumps(out))
'''

KERNEL = r'''
import json, sys, time
from elastocap.dynamics.simulate import simulate
spec = json.loads(sys.argv[1])
simulate(5.0, 2.0, k=0.01, contact="film", delta=0.01, n_nodes=spec["n_nodes"], t_end=1e-3)
out = {}
for name, c in spec["cases"].items():
    t0 = time.process_time()
    r = simulate(c["E"], c["B"], k=c["k"], contact="film", delta=c["delta"], n_nodes=c["n_nodes"])
    cpu = time.process_time() - t0
    out[name] = dict(cpu=cpu, status=str(r.status), zm=float(r.trajectory["zm"].iloc[-1]),
                     T=float(r.trajectory["T"].iloc[-1]), steps=int(r.n_steps), newton=int(r.n_newton))
print(json.dumps(out))
'''

MAP = r'''
import json, sys, yaml
try:
    from elastocap.studies.dynamic_map import map_points, run_point
except ImportError:   # older trees: the map module at the package top
    from elastocap.dynamic_map import map_points, run_point
try:
    from elastocap.dynamics.options import DEFAULT_SOLVER
except ImportError:   # older trees: the one options object was named DEFAULTS
    from elastocap.dynamics.options import DEFAULTS as DEFAULT_SOLVER
cfg = yaml.safe_load(open(sys.argv[1]))
m = cfg["dynamics"]["map"]
try:
    from elastocap.studies.options import MapOptions
    m = MapOptions.from_section(m)
    options = m.solver_options(cfg["dynamics"]["solver"])
except ImportError:   # older trees: the section as a mapping, the map's n_nodes and rtol over dynamics.solver
    solver = {k: v for k, v in cfg["dynamics"]["solver"].items() if k in DEFAULT_SOLVER.names()}
    options = DEFAULT_SOLVER.updated(**solver).updated(n_nodes=m["n_nodes"], rtol=m["rtol"])
points = map_points(m)
try:   # as the map jobs choose (workflow/scripts/dynamics_map_chunk.py); older trees have no generated C
    from elastocap.dynamics import codegen
    codegen.enable(codegen.for_runs(len(points)))
except ImportError:
    pass
every = max(1, len(points) // int(sys.argv[2]))
rows = [run_point(p, options) for p in points.iloc[::every].to_dict("records")]
print(json.dumps([dict(point=int(r["point"]), cpu_s=r["cpu_s"], status=r["run_status"],
                       regime=r.get("final_regime"), zm=r.get("zm_end")) for r in rows]))
'''


WARM = r'''
import sys, time
from elastocap.dynamics import codegen
from elastocap.dynamics.problem import _Compiled
t0 = time.perf_counter()
for nodes, functions in ((81, codegen.HOT), (41, codegen.ALL)):
    _Compiled("I", nodes, True, generated=functions)
print(time.perf_counter() - t0)
'''
CODEGEN = {}
"""Extra environment of the current solver's processes (``--codegen``; the cache a temporary directory)."""


def _env(path: Path, extra=None):
    return dict(os.environ, PYTHONPATH=str(path), OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
                MKL_NUM_THREADS="1", **(extra or {}))


def _python(path: Path, code: str, *args, extra=None):
    proc = subprocess.run([sys.executable, "-c", code, *args], env=_env(path, extra), capture_output=True,
                          text=True, check=True, cwd=path)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def kernel(path: Path, cases, repeats, extra=None):
    best = None
    for _ in range(repeats):
        out = _python(path, KERNEL, json.dumps({"cases": cases, "n_nodes": 81}), extra=extra)
        if best is None:
            best = out
        else:
            for name in out:
                best[name]["cpu"] = min(best[name]["cpu"], out[name]["cpu"])
    return best


def command(path: Path, case, repeats, tmp: Path, extra=None):
    """Wall and child CPU seconds of one ``python -m elastocap simulate`` (minimum over repeats)."""
    args = [sys.executable, "-m", "elastocap", "simulate", "--E", repr(case["E"]), "--B", repr(case["B"]),
            "--k", repr(case["k"]), "--contact", "film", "--delta", repr(case["delta"]),
            "--out", str(tmp / "run.csv")]
    wall, cpu = [], []
    for _ in range(repeats):
        before = os.times()
        t0 = time.perf_counter()
        subprocess.run(args, env=_env(path, extra), cwd=path, check=True, capture_output=True)
        wall.append(time.perf_counter() - t0)
        after = os.times()
        cpu.append((after.children_user - before.children_user) + (after.children_system - before.children_system))
    return min(wall), min(cpu)


def idas(cases, t_ends):
    """The film DAE through CasADi's IDAS (module docstring, item 3): {case: (cpu, final Zm, status)}."""
    import casadi as ca
    import numpy as np

    from elastocap.dynamics.layout import StateLayout
    from elastocap.dynamics.contact_model import FilmParameters
    from elastocap.dynamics.problem import ElastocapillaryProblem, _equations
    from elastocap.dynamics.simulate import early_state
    from elastocap.rigid import time_to_reach

    out = {}
    for name, c in cases.items():
        n = c["n_nodes"]
        lay = StateLayout(n, "I")
        m = lay.N + 1
        y, gdot, x, p = ca.SX.sym("y", lay.size), ca.SX.sym("gdot", m), ca.SX.sym("c", m), ca.SX.sym("p", 5)
        R, g, _ = _equations(lay, True, y, gdot, p)
        zmdot = ca.substitute(R["tanner"], gdot, ca.DM.zeros(m)) / p[2]
        rates = ca.vertcat(ca.DM.zeros(lay.N), zmdot)
        ode = ca.vertcat(-ca.substitute(R["mass"], gdot, rates), zmdot)
        others = [key for key in R if key not in ("mass", "tanner")]
        alg = ca.vertcat(*[R[key] for key in others], g - x)
        problem = ElastocapillaryProblem(c["E"], c["B"], k=c["k"], n_nodes=n, film=FilmParameters(c["delta"], c["E"]))
        y0 = early_state(problem, 1e-3)
        T0 = time_to_reach(1e-3, c["E"], c["B"], c["k"])
        F = ca.integrator("F", "idas", {"x": x, "z": y, "p": p, "ode": ode, "alg": alg}, T0, t_ends[name],
                          {"reltol": 1e-6, "abstol": 1e-9, "suppress_algebraic": True, "calc_ic": True,
                           "max_num_steps": 200000})
        t0 = time.process_time()
        try:
            res = F(x0=problem.g(T0, y0), z0=y0, p=problem.p)
            status, zm = "ok", float(np.asarray(res["xf"])[lay.N, -1])
        except RuntimeError as exc:
            status, zm = f"failed: {str(exc).splitlines()[0][:60]}", float("nan")
        out[name] = (time.process_time() - t0, zm, status)
    return out


def _ratio(base, ours):
    return f"{base / ours:.2f}" if base is not None and ours else "-"


def _warm(path, cache):
    """Wall seconds to compile a tree's film sets into ``cache`` (0 for a tree without generated C)."""
    try:
        return _python(path, WARM, extra=cache)
    except subprocess.CalledProcessError:
        return 0.0


def measure(args, found, cases, config):
    """Kernel, commands and map of each tree in ``found`` (the baseline first, if any), interleaved."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cache = {"ELASTOCAP_CACHE": str(tmp / "casadi")}
        runs = {**cache, "ELASTOCAP_CODEGEN": "1" if args.codegen == "workflow" else args.codegen}
        maps_env = cache if args.codegen == "workflow" else runs
        warm = {label: _warm(path, cache) if args.codegen != "0" else 0.0 for label, path in found}
        extra = {label: runs for label, _ in found}   # the same switches for both trees (older ones ignore them)
        map_extra = {label: maps_env for label, _ in found}
        kernels = {label: {} for label, _ in found}
        for _ in range(args.repeats):   # interleaved, so that both see the same load
            for label, path in found:
                for name, row in kernel(path, cases, 1, extra[label]).items():
                    if name not in kernels[label] or row["cpu"] < kernels[label][name]["cpu"]:
                        kernels[label][name] = row
        cmd = {name: {label: command(path, c, args.repeats, tmp, extra[label]) for label, path in found}
               for name, c in cases.items()}
        maps, means = {}, {label: [] for label, _ in found}
        for _ in range(args.repeats if args.map_points else 0):   # interleaved; each point's least cpu_s
            for label, path in found:
                rows = _python(path, MAP, config, str(args.map_points), extra=map_extra[label])
                means[label].append(sum(r["cpu_s"] for r in rows) / len(rows))
                if label in maps:
                    assert [(r["status"], r["regime"], r["zm"]) for r in rows] == \
                        [(r["status"], r["regime"], r["zm"]) for r in maps[label]], f"{label}: the map changed"
                    rows = [dict(r, cpu_s=min(r["cpu_s"], q["cpu_s"])) for r, q in zip(rows, maps[label])]
                maps[label] = rows
    return dict(warm=warm, codegen=runs["ELASTOCAP_CODEGEN"], kernels=kernels, cmd=cmd, maps=maps, means=means)


def report_kernel(cases, base, ours):
    print("1. kernel, CPU s of simulate (81 nodes, rtol 1e-6, to rest)")
    print(" | ".join(("case", "base s", "ours s", "ratio", "base steps", "ours steps", "base Newton", "ours Newton",
                      "base Zm", "ours Zm", "|dZm|")))
    for name in cases:
        b, o = base.get(name, {}), ours[name]
        print(" | ".join([name, f"{b.get('cpu', math.nan):.3f}", f"{o['cpu']:.3f}", _ratio(b.get("cpu"), o["cpu"]),
                          str(b.get("steps", "-")), str(o["steps"]), str(b.get("newton", "-")), str(o["newton"]),
                          f"{b.get('zm', math.nan):.9f}", f"{o['zm']:.9f}",
                          f"{abs(b.get('zm', math.nan) - o['zm']):.1e}"]))
    tb = sum(v["cpu"] for v in base.values()) if base else None
    to = sum(v["cpu"] for v in ours.values())
    print(f"kernel total: baseline {tb if tb is None else f'{tb:.3f} s'}, ours {to:.3f} s, ratio {_ratio(tb, to)}")
    return tb, to


def report_commands(cmd, base_label, ours_label):
    print("2. whole command python -m elastocap simulate, as a user waits for it (wall s / child CPU s)")
    for name, v in cmd.items():
        b, o = v.get(base_label), v[ours_label]
        print(f"{name}: baseline {'-' if b is None else f'{b[0]:.2f} / {b[1]:.2f}'}, ours {o[0]:.2f} / {o[1]:.2f}, "
              f"wall ratio {_ratio(b and b[0], o[0])}, CPU ratio {_ratio(b and b[1], o[1])}")
    wo, co = sum(v[ours_label][0] for v in cmd.values()), sum(v[ours_label][1] for v in cmd.values())
    if base_label is not None:
        wb, cb = sum(v[base_label][0] for v in cmd.values()), sum(v[base_label][1] for v in cmd.values())
        print(f"command total: wall ratio {wb / wo:.2f}, CPU ratio {cb / co:.2f}")


def report_map(maps, means, base_label, ours_label):
    ours = maps[ours_label]
    mo = sum(r["cpu_s"] for r in ours) / len(ours)
    line = f"4. map ({len(ours)} points of dynamics.map, 41 nodes, rtol 1e-5): mean cpu_s ours {mo:.3f} s"
    if base_label is not None:
        base = maps[base_label]
        mb = sum(r["cpu_s"] for r in base) / len(base)
        same = sum((a["status"], a["regime"]) == (b["status"], b["regime"]) for a, b in zip(base, ours))
        dzm = max((abs(a["zm"] - b["zm"]) for a, b in zip(base, ours) if a["zm"] and b["zm"]), default=math.nan)
        line += (f", baseline {mb:.3f} s, ratio {mb / mo:.2f}; status and final regime equal at {same}/{len(ours)} "
                 f"points, max |dZm| {dzm:.1e}")
    print(line)
    print("   mean cpu_s of each repeat: " + "; ".join(f"{label} " + ", ".join(f"{v:.3f}" for v in values)
                                                   for label, values in means.items()))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default=_baseline.DEFAULT_BASELINE,
                        help=f"commit of the baseline solver (default {_baseline.DEFAULT_BASELINE}; none: no baseline)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-idas", action="store_true")
    parser.add_argument("--map-points", type=int, default=48, help="map points sampled (0: skip the map)")
    parser.add_argument("--codegen", choices=("workflow", "0", "1", "all"), default="workflow",
                        help="generated C for the current solver: as the workflow's jobs (kernel and commands "
                             "HOT, the map as its jobs choose), or ELASTOCAP_CODEGEN for every process")
    args = parser.parse_args()
    config = str(ROOT / "config" / "config.yaml")
    cases = _python(ROOT, SETUP, config, ",".join(CASES))
    with _baseline.trees(args.baseline) as found:
        out = measure(args, found, cases, config)
    labels = [label for label, _ in found]
    base_label, ours_label = (labels[0] if len(labels) > 1 else None), labels[-1]
    ours, base = out["kernels"][ours_label], out["kernels"].get(base_label, {})
    peer = {} if args.no_idas else idas(cases, {name: ours[name]["T"] for name in cases})
    print(f"{' vs '.join(labels)} ({ROOT}); min over {args.repeats} repeats; one BLAS thread")
    print(f"generated C for both trees: {args.codegen} (ELASTOCAP_CODEGEN {out['codegen']} for the kernel and "
          f"commands, the map {'as its jobs choose' if args.codegen == 'workflow' else 'the same'}); cold "
          "compile of the film sets before timing (not in the times below): "
          + ", ".join(f"{label} {seconds:.1f} s wall" for label, seconds in out["warm"].items()))
    tb, to = report_kernel(cases, base, ours)
    report_commands(out["cmd"], base_label, ours_label)
    if peer:
        print("3. peer: SUNDIALS IDAS (CasADi integrator, fixed-regime film DAE, 81 nodes) to the same end time")
        for name, (cpu, zm, status) in peer.items():
            print(f"{name}: IDAS {cpu:.3f} s CPU ({status}), Zm {zm:.9f} (ours {ours[name]['zm']:.9f}); "
                  f"ours {ours[name]['cpu']:.3f} s; IDAS / ours {cpu / ours[name]['cpu']:.2f}")
        ti = sum(v[0] for v in peer.values())
        print(f"IDAS total {ti:.3f} s CPU; ours / IDAS {to / ti:.2f}; baseline / IDAS {_ratio(tb, ti)}")
    if out["maps"]:
        report_map(out["maps"], out["means"], base_label, ours_label)

if __name__ == "__main__":
    main()
