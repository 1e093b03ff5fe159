"""The dynamic solver against the solver of the commit before the rewrite, in the same run, at equal work.

Run: .venv/bin/python benchmarks/bench_dynamics.py [--quick] [--baseline COMMIT] [--n-nodes N]

Cases (the film runs of the speed issue): Fig. 4(c) (E = 44.2, B = 2.83, k = 0.00233) and E = 17, B = 2,
k = 0.00847 at delta = 0.01; E = 83.46, B = 1.84, Gamma = 60, h0/l = 0.0072 at delta = 1e-3. Each solver runs
each case from Zm = 0.001 to the same end time (the time at which the current solver comes to rest; fixed
here so that both do the same work: the baseline's own rest test, |dZm/dT| < 1e-6, stopped the third case
inside its seepage plateau at Zm = 0.612), with the same nodes and rtol, in its own process, one thread
(BLAS threads set to 1), CPU time of the runs only (imports and start-up excluded).

Baseline: ``git archive COMMIT`` (default a8371cc, the solver at the start of the speed issue) unpacked in a
temporary directory and put first on the path of its process. Printed per case: CPU seconds, steps, the
final Zm of both and their difference (the issue asks for 2e-4), the final Zm of the film statics
(collocation, an independent reference), and for the current solver the cost per step and per Newton
iteration; then the total ratio.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE = "a8371cc"

CASES = {
    "fig4c_delta_1e-2": dict(E=44.21033249158251, B=2.834109, k=0.0023265408120765993, delta=1e-2, T=1700.0),
    "E17_B2_delta_1e-2": dict(E=17.0, B=2.0, k=0.00847, delta=1e-2, T=1200.0),
    "E83_B1.84_delta_1e-3": dict(E=83.46, B=1.84, k=60.0 * 0.0072 / (3 * 83.46), delta=1e-3, T=1.0e6),
}
QUICK_T = {"fig4c_delta_1e-2": 1.0, "E17_B2_delta_1e-2": 1.0, "E83_B1.84_delta_1e-3": 1.0}

RUNNER = r'''
import json, sys, time
from elastocap.dynamics.simulate import simulate
spec = json.loads(sys.argv[1])
out = {}
for name, c in spec["cases"].items():
    kwargs = dict(k=c["k"], contact="film", delta=c["delta"], t_end=c["T"], n_nodes=spec["n_nodes"],
                  rtol=1e-6, max_steps=10**6, profile_times=[])
    if spec["current"]:
        kwargs["steady_tol"] = 1e-300
    else:
        kwargs["steady_tol"] = 0.0
    t0 = time.process_time()
    r = simulate(c["E"], c["B"], **kwargs)
    cpu = time.process_time() - t0
    out[name] = dict(cpu=cpu, status=str(r.status), zm=float(r.trajectory["zm"].iloc[-1]),
                     T=float(r.trajectory["T"].iloc[-1]), steps=int(r.n_steps),
                     newton=int(getattr(r, "n_newton", -1)), jacobians=int(getattr(r, "n_jacobians", -1)))
print(json.dumps(out))
'''


def run(path: Path, cases, n_nodes, current):
    env = dict(os.environ, PYTHONPATH=str(path), OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
               MKL_NUM_THREADS="1")
    spec = json.dumps({"cases": cases, "n_nodes": n_nodes, "current": current})
    check = subprocess.run([sys.executable, "-c", "import elastocap; print(elastocap.__file__)"], env=env,
                           capture_output=True, text=True, check=True, cwd=path).stdout.strip()
    assert check.startswith(str(path)), (check, path)
    proc = subprocess.run([sys.executable, "-c", RUNNER, spec], env=env, capture_output=True, text=True,
                          check=True, cwd=path)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def film_statics(cases):
    from elastocap.statics.collocation import solve_film_continued

    return {name: float(solve_film_continued(c["E"], c["B"], c["delta"], c["E"]).zm[0]) for name, c in cases.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short runs (to T = 1) as a smoke test")
    parser.add_argument("--baseline", default=BASELINE, help="commit of the baseline solver")
    parser.add_argument("--n-nodes", type=int, default=81)
    args = parser.parse_args()
    cases = {k: dict(v, T=QUICK_T[k]) if args.quick else dict(v) for k, v in CASES.items()}
    with tempfile.TemporaryDirectory() as tmp:
        archive = Path(tmp) / "baseline.tar"
        subprocess.run(["git", "-C", str(ROOT), "archive", "-o", str(archive), args.baseline, "elastocap"],
                       check=True)
        with tarfile.open(archive) as tar:
            tar.extractall(Path(tmp) / "baseline", filter="data")
        base = run(Path(tmp) / "baseline", cases, args.n_nodes, current=False)
    ours = run(ROOT, cases, args.n_nodes, current=True)
    statics = {} if args.quick else film_statics(cases)
    print(f"baseline: commit {args.baseline}; current: {ROOT}; n_nodes {args.n_nodes}, rtol 1e-6, one thread")
    header = ("case", "T_end", "base s", "ours s", "ratio", "base steps", "ours steps", "base Zm", "ours Zm",
              "|dZm|", "statics Zm", "ours us/step", "ours us/Newton it")
    print(" | ".join(header))
    for name in cases:
        b, o = base[name], ours[name]
        print(" | ".join([name, f"{o['T']:.4g}", f"{b['cpu']:.2f}", f"{o['cpu']:.2f}", f"{b['cpu'] / o['cpu']:.1f}",
                          str(b["steps"]), str(o["steps"]), f"{b['zm']:.6f}", f"{o['zm']:.6f}",
                          f"{abs(b['zm'] - o['zm']):.1e}", f"{statics.get(name, float('nan')):.6f}",
                          f"{1e6 * o['cpu'] / o['steps']:.0f}", f"{1e6 * o['cpu'] / max(o['newton'], 1):.0f}"]))
    total_b = sum(v["cpu"] for v in base.values())
    total_o = sum(v["cpu"] for v in ours.values())
    print(f"total: baseline {total_b:.2f} s, current {total_o:.2f} s, ratio {total_b / total_o:.2f} (target >= 4)")


if __name__ == "__main__":
    main()
