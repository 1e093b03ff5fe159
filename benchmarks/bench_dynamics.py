"""The dynamic solver against a baseline commit's, in the same run: kernel CPU, whole command, IDAS, the map.

Run: .venv/bin/python benchmarks/bench_dynamics.py [--baseline COMMIT] [--repeats R] [--map-points M] [--quick]

Baseline: ``git archive COMMIT elastocap`` (default f352d25, the solver at the start of issue 17) unpacked in a
temporary directory and put first on the path of its processes; each solver runs in its own processes, one
BLAS thread, and every time below is the minimum over ``--repeats`` repetitions (the machine is shared).

1. Kernel: the three film runs of the default configuration (fig4a, fig4b, fig4c: dynamics.solver defaults,
   81 nodes, rtol 1e-6, film delta = 0.01, to rest), CPU seconds of ``simulate`` only (process time, after one
   warm-up run that builds the CasADi functions). Printed: CPU, steps, Newton iterations, final Zm of both and
   their difference (issue 17: within 1e-5), the ratio (target >= 3).
2. Whole command: ``python -m elastocap simulate`` for the same three cases, wall time and the child's CPU,
   start-up, imports, function building and writing the tables included (target >= 2 on wall time).
3. Peer: SUNDIALS IDAS (CasADi ``integrator``) on the same film DAE (regime I with the disjoining pressure:
   the film model never switches, so one fixed-regime DAE is the whole run, label events aside), in
   semi-explicit form: the conserved quantities c = g(y) (cell contents, Zm) are the differential states with
   dc/dT = the cell's net flux and dZm/dT = theta_d^3 / k from Tanner's row; every other row and g(y) - c = 0
   are the algebraic equations in y. From the same early state to the current solver's end time, rtol 1e-6,
   atol 1e-9, error control on c only (``suppress_algebraic``); CPU of the integrator call (one output, no
   recording, no rest test). Its ratio to the current kernel and its final Zm.
Generated C (``--codegen``, default ``workflow``): the current solver's processes compile what the workflow's jobs
compile (the kernel and the commands ``codegen.HOT``, the residual and the Newton iterations, as every dynamics
job; the map as its jobs choose, ``codegen.for_runs``), in a cache compiled before any timing (its wall time is
printed, not counted); ``0`` times the interpreter.

4. The map: ``dynamics.map`` of config/config.yaml (film, 41 nodes, rtol 1e-5; each solver with the map's
   options as its own code reads them: the baseline caps steps at 0.05 T, the current map at ``h_max_rel``),
   ``--map-points`` points spread over the grid (every j-th point), ``dynamic_map.run_point`` as the workflow
   calls it; mean ``cpu_s`` per point of both (target <= 0.09 s for the current solver), each point's least over
   the repeats (interleaved, as the kernel's; the outcomes must be the same at every repeat).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE = "f352d25"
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
except ImportError:   # the baseline's map module sat at the package top
    from elastocap.dynamic_map import map_points, run_point
from elastocap.dynamics.options import DEFAULT_SOLVER
cfg = yaml.safe_load(open(sys.argv[1]))
m = cfg["dynamics"]["map"]
try:
    from elastocap.studies.options import MapOptions
    m = MapOptions.from_section(m)
    options = m.solver_options(cfg["dynamics"]["solver"])
except ImportError:   # the baseline: the section as a mapping, the map's n_nodes and rtol over dynamics.solver
    solver = {k: v for k, v in cfg["dynamics"]["solver"].items() if k in DEFAULT_SOLVER.names()}
    options = DEFAULT_SOLVER.updated(**solver).updated(n_nodes=m["n_nodes"], rtol=m["rtol"])
points = map_points(m)
try:   # as the map jobs choose (workflow/scripts/dynamics_map_chunk.py); the baseline has no generated C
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default=BASELINE, help="commit of the baseline solver")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-idas", action="store_true")
    parser.add_argument("--map-points", type=int, default=48, help="map points sampled (0: skip the map)")
    parser.add_argument("--codegen", choices=("workflow", "0", "1", "all"), default="workflow",
                        help="generated C for the current solver: as the workflow's jobs (kernel and commands "
                             "HOT, the map as its jobs choose), or ELASTOCAP_CODEGEN for every process")
    args = parser.parse_args()
    config = str(ROOT / "config" / "config.yaml")
    cases = _python(ROOT, SETUP, config, ",".join(CASES))
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        archive = tmp / "baseline.tar"
        subprocess.run(["git", "-C", str(ROOT), "archive", "-o", str(archive), args.baseline, "elastocap"],
                       check=True)
        base_dir = tmp / "baseline"
        with tarfile.open(archive) as tar:
            tar.extractall(base_dir, filter="data")
        cache = {"ELASTOCAP_CACHE": str(tmp / "casadi")}
        runs = {**cache, "ELASTOCAP_CODEGEN": "1" if args.codegen == "workflow" else args.codegen}
        maps_env = cache if args.codegen == "workflow" else runs
        warm = _python(ROOT, WARM, extra=cache) if args.codegen != "0" else 0.0
        ours, base = {}, {}
        for _ in range(args.repeats):   # interleaved, so that both see the same load
            for path, store, extra in ((base_dir, base, None), (ROOT, ours, runs)):
                out = kernel(path, cases, 1, extra)
                for name, row in out.items():
                    if name not in store or row["cpu"] < store[name]["cpu"]:
                        store[name] = row
        cmd = {name: {"base": command(base_dir, c, args.repeats, tmp),
                      "ours": command(ROOT, c, args.repeats, tmp, runs)}
               for name, c in cases.items()}
        maps, map_means = {}, {"base": [], "ours": []}
        for _ in range(args.repeats if args.map_points else 0):   # interleaved; each point's least cpu_s
            for key, path, extra in (("base", base_dir, None), ("ours", ROOT, maps_env)):
                rows = _python(path, MAP, config, str(args.map_points), extra=extra)
                map_means[key].append(sum(r["cpu_s"] for r in rows) / len(rows))
                if key in maps:
                    assert [(r["status"], r["regime"], r["zm"]) for r in rows] == \
                        [(r["status"], r["regime"], r["zm"]) for r in maps[key]], f"{key}: the map changed between repeats"
                    rows = [dict(r, cpu_s=min(r["cpu_s"], q["cpu_s"])) for r, q in zip(rows, maps[key])]
                maps[key] = rows

    peer = {} if args.no_idas else idas(cases, {name: ours[name]["T"] for name in cases})
    print(f"baseline {args.baseline} vs {ROOT}; min over {args.repeats} repeats; one BLAS thread")
    print(f"generated C for ours: {args.codegen} (ELASTOCAP_CODEGEN {runs['ELASTOCAP_CODEGEN']} for the kernel and "
          f"commands, the map {'as its jobs choose' if args.codegen == 'workflow' else 'the same'}); cold "
          f"compile of the film sets before timing: {warm:.1f} s wall (not in the times below)")
    print("1. kernel, CPU s of simulate (81 nodes, rtol 1e-6, to rest)")
    print(" | ".join(("case", "base s", "ours s", "ratio", "base steps", "ours steps", "base Newton", "ours Newton",
                      "base Zm", "ours Zm", "|dZm|")))
    for name in cases:
        b, o = base[name], ours[name]
        print(" | ".join([name, f"{b['cpu']:.3f}", f"{o['cpu']:.3f}", f"{b['cpu'] / o['cpu']:.2f}", str(b["steps"]),
                          str(o["steps"]), str(b["newton"]), str(o["newton"]), f"{b['zm']:.9f}", f"{o['zm']:.9f}",
                          f"{abs(b['zm'] - o['zm']):.1e}"]))
    tb, to = sum(v["cpu"] for v in base.values()), sum(v["cpu"] for v in ours.values())
    print(f"kernel total: baseline {tb:.3f} s, ours {to:.3f} s, ratio {tb / to:.2f} (target >= 3)")
    print("2. whole command python -m elastocap simulate (wall s / child CPU s)")
    for name, v in cmd.items():
        print(f"{name}: baseline {v['base'][0]:.2f} / {v['base'][1]:.2f}, ours {v['ours'][0]:.2f} / "
              f"{v['ours'][1]:.2f}, wall ratio {v['base'][0] / v['ours'][0]:.2f}, CPU ratio "
              f"{v['base'][1] / v['ours'][1]:.2f}")
    wb, wo = sum(v["base"][0] for v in cmd.values()), sum(v["ours"][0] for v in cmd.values())
    cb, co = sum(v["base"][1] for v in cmd.values()), sum(v["ours"][1] for v in cmd.values())
    print(f"command total: wall ratio {wb / wo:.2f} (target >= 2), CPU ratio {cb / co:.2f}")
    if peer:
        print("3. peer: SUNDIALS IDAS (CasADi integrator, fixed-regime film DAE, 81 nodes) to the same end time")
        for name, (cpu, zm, status) in peer.items():
            print(f"{name}: IDAS {cpu:.3f} s CPU ({status}), Zm {zm:.9f} (ours {ours[name]['zm']:.9f}); "
                  f"ours {ours[name]['cpu']:.3f} s; IDAS / ours {cpu / ours[name]['cpu']:.2f}")
        ti = sum(v[0] for v in peer.values())
        print(f"IDAS total {ti:.3f} s CPU; ours / IDAS {to / ti:.2f}; baseline / IDAS {tb / ti:.2f}")
    if maps:
        mb = sum(r["cpu_s"] for r in maps["base"]) / len(maps["base"])
        mo = sum(r["cpu_s"] for r in maps["ours"]) / len(maps["ours"])
        same = sum((a["status"], a["regime"]) == (b["status"], b["regime"]) for a, b in zip(maps["base"], maps["ours"]))
        dzm = max(abs(a["zm"] - b["zm"]) for a, b in zip(maps["base"], maps["ours"]) if a["zm"] and b["zm"])
        print(f"4. map ({len(maps['ours'])} points of dynamics.map, 41 nodes, rtol 1e-5): mean cpu_s baseline "
              f"{mb:.3f} s, ours {mo:.3f} s (target <= 0.09), ratio {mb / mo:.2f}; status and final regime "
              f"equal at {same}/{len(maps['ours'])} points, max |dZm| {dzm:.1e}")
        print("   mean cpu_s of each repeat: baseline " + ", ".join(f"{v:.3f}" for v in map_means["base"])
              + "; ours " + ", ".join(f"{v:.3f}" for v in map_means["ours"]))


if __name__ == "__main__":
    main()
