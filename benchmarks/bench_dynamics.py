"""Time the dynamic solver on the Fig. 4(b) case against a scipy solve_ivp(method="BDF") method-of-lines baseline.

Run: .venv/bin/python benchmarks/bench_dynamics.py [--quick] [--n-nodes N] [--rtol R] [--t-start T]

Case: Fig. 4(b) (l = 25 mm, h0 = 0.18 mm, glass, V100: ``elastocap.params.dimensionless(0.025, 0.18e-3,
0.022, 0.096, 963.0, 0.021)``, E = 11.5, B = 2.02, k = 0.0125), from Zm = 0.001 to T = 10 (or equilibrium),
single core (BLAS/OpenMP threads set to 1 before numpy is imported, the process pinned to one CPU).
Issue target: ours at least 3 times faster than the baseline, same grid and tolerance, same run.

Ours: ``elastocap.dynamics.simulate.simulate`` (the DAE ``R(T, y, d/dT g(y)) = 0`` of
``elastocap.dynamics.problem``, variable-step BDF2 with the exact sparse Jacobian).

Baseline: the SAME semi-discretisation, reduced to an ODE for x = g(y) = (cell contents c_1..c_N, Zm):
  * the gap at nodes 1..N is H_i = c_i / (Zm w_i);
  * the rows of R without d/dT g (found from the sparsity of R_gdot) are algebraic: the 4N plate rows, the two
    lower-end rows, the two dry-region matching rows, the bath pressure P(0) = 0 and Laplace at the meniscus.
    All but Laplace are linear in the remaining unknowns (H_0 and H_Z, H_ZZ, H_ZZZ, P at every node) for the
    sharp model, so one sparse LU of the problem's own Jacobian restricted to those rows and columns gives
    them exactly; Laplace then gives theta_d^2 = s in closed form from cos(theta_d) = -P(Zm) H(Zm) / E;
  * the Tanner row and the N mass rows are linear in d/dT g: one sparse solve with R_gdot restricted to them
    gives dx/dT.
  The Jacobian of the reduced ODE is structurally dense (the plate couples every node, so jac_sparsity would
  gain nothing); by default the baseline gets the EXACT dense Jacobian, by implicit differentiation of the
  problem's sparse Jacobians (``--baseline-jac fd`` gives scipy its own finite differences instead).
  solve_ivp(method="BDF") is a loop over ``scipy.integrate.BDF.step``; the script runs that loop itself so that
  it can stop the baseline at a wall-clock budget, and builds the same ``OdeSolution`` dense output.
  Tolerances: the same rtol; atol = 1e-3 rtol on Zm (as ours) and 1e-3 rtol w_i Zm(start) on c_i, i.e. the
  same relative control as ours has on H_i (the RMS norm over all of x, as ours over H and Zm).
  Domain: for a state x where -P(Zm) H(Zm)/E > 1 the problem has no consistent s (its receding meniscus has
  cos(theta_d) = 1); the baseline continues s = -arccosh(c)^2 there, which makes f total and equals the
  problem on every consistent state (the Fig. 4(b) meniscus recedes only at |dZm/dT| < 1e-7 near equilibrium).

Ill-conditioning (printed by the script): the reduced ODE recovers the pressure from the gap through the
plate, P ~ H_ZZZZ, so the linear algebraic block has an equilibrated condition number that grows like
(N/Zm)^4 (measured for N = 79: 5e11 at Zm = 0.001, 5e6 at 0.29, 1e6 near equilibrium), rounding-level
perturbations of x change dx/dT by O(1) relatively at Zm <= 0.02 (dc/dT at every Zm), and the eigenvalues
of df/dx span 1e-1 .. 1e32. After a BDF Newton solve that noise is ~1e5 times scipy's Newton tolerance
at Zm <= 0.02: from Zm = 0.001 the baseline fails at once (case A; the script records what it reached).
Both methods are therefore also started from the SAME later state (case B): our solver's state at
T = --t-start (default 0.1, Zm ~ 0.51, i.e. after most of the rise), ours continued by the same stepper
call that ``simulate`` makes (``stepper.integrate`` with simulate's error mask, atol, step cap and regime
events), the baseline by BDF from g(that state). There the baseline works, but its Newton iteration fails
about once per accepted step (LU factorisations ~ 2 x steps; probably because the dense Jacobian, with
eigenvalues 1e0..1e15, carries rounding errors far above its slow eigenvalues), so it takes ~10 times more
steps than ours.

Reference: ``simulate`` with twice the intervals (n_nodes 2N+1) and rtol/100 from Zm = 0.001 (total error,
space + time). In case B also the same-N run from the same state with rtol/100 (time-integration error
alone). Zm between accepted steps: ours and the references by the quadratic through the three nearest
accepted points (BDF2's own interpolant), the baseline by its dense output.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "VECLIB_MAXIMUM_THREADS",
             "NUMEXPR_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402
from scipy.integrate import BDF, OdeSolution  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from elastocap.dynamics.contact import regime_events  # noqa: E402
from elastocap.dynamics.problem import IH, IP, ElastocapillaryProblem  # noqa: E402
from elastocap.dynamics.simulate import early_state, error_mask, simulate  # noqa: E402
from elastocap.dynamics.stepper import integrate  # noqa: E402
from elastocap.params import dimensionless  # noqa: E402
from elastocap.rigid import time_to_reach  # noqa: E402

FIG4B = (0.025, 0.18e-3, 0.022, 0.096, 963.0, 0.021)
ZM0 = 1e-3
H_MAX_REL = 0.05  # simulate's default step cap (fraction of T)


def pin_one_cpu():
    try:
        cpu = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        return cpu
    except (AttributeError, OSError):
        return None


def clock():
    return time.perf_counter(), time.process_time()


def since(start):
    return time.perf_counter() - start[0], time.process_time() - start[1]


# ---- the reduced ODE (baseline) -------------------------------------------------------------------------
def s_of_cos(c):
    """s = theta^2 with cos(theta) = c (continued by s = -arccosh(c)^2 for c > 1) and ds/dc; NaN for c <= -1."""
    if not c > -1.0:
        return math.nan, math.nan
    if c <= 1.0:
        th = math.acos(c)
        return th * th, (-2.0 * th / math.sqrt(1.0 - c * c) if c < 1.0 else -2.0)
    a = math.acosh(c)
    return -a * a, -2.0 * a / math.sqrt(c * c - 1.0)


class ReducedODE:
    """dx/dT = f(x) for x = g(y) = (c_1..c_N, Zm), built from the problem's own residual and Jacobians."""

    def __init__(self, problem: ElastocapillaryProblem, y_ref):
        p = problem
        if p.film is not None or p.regime != "I" or not p.k > 0:
            raise ValueError("the reduction is written for the sharp model in regime I with k > 0")
        self.p, N = p, p.N
        Ry, Rg = p.jacobians(0.0, y_ref, np.zeros(p.m))
        Rg = Rg.tocsr()
        Rg.eliminate_zeros()
        Ry = Ry.tocsc()
        Ry.eliminate_zeros()
        has_gdot = Rg.getnnz(axis=1) > 0
        algebraic = np.flatnonzero(~has_gdot)
        self.dif = np.flatnonzero(has_gdot)                      # Tanner + N mass rows
        self.hcols = np.r_[IH + 5 * np.arange(1, N + 1), p.izm]    # unknowns fixed by x
        s_rows = np.intersect1d(Ry[:, p.isq].nonzero()[0], algebraic)
        if s_rows.size != 1 or self.dif.size != p.m:
            raise RuntimeError("unexpected row structure")
        self.laplace = int(s_rows[0])
        self.lin_rows = algebraic[algebraic != self.laplace]
        self.lin_cols = np.setdiff1d(np.arange(p.nvar), np.r_[self.hcols, p.isq])
        if self.lin_rows.size != self.lin_cols.size:
            raise RuntimeError("algebraic block is not square")
        self.iPN, self.iHN = 5 * N + IP, 5 * N + IH
        self.w = p.weights[1:]
        self.zero = np.zeros(p.m)
        self.nfev = self.njev = 0
        self.deadline = None
        self.last_jac = None

    def consistent(self, x):
        p, N = self.p, self.p.N
        y = np.zeros(p.nvar)
        y[self.hcols[:N]] = x[:N] / (x[N] * self.w)
        y[p.izm] = x[N]
        R = p.residual(0.0, y, self.zero)
        Ry = p.jacobians(0.0, y, self.zero)[0].tocsr()
        lu = spla.splu(Ry[self.lin_rows][:, self.lin_cols].tocsc())
        y[self.lin_cols] = -lu.solve(R[self.lin_rows])  # the rows are linear in these unknowns
        c = -y[self.iPN] * y[self.iHN] / p.E
        y[p.isq], dsdc = s_of_cos(c)
        return y, lu, dsdc

    def algebraic_block(self, x):
        y = self.consistent(x)[0]
        Ry = self.p.jacobians(0.0, y, self.zero)[0].tocsr()
        return Ry[self.lin_rows][:, self.lin_cols].toarray()

    def _gdot(self, y):
        R0 = self.p.residual(0.0, y, self.zero)[self.dif]
        Rg = self.p.jacobians(0.0, y, self.zero)[1].tocsr()[self.dif].tocsc()
        lu = spla.splu(Rg)
        return -lu.solve(R0), lu

    def rhs(self, t, x):
        self.nfev += 1
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise TimeoutError
        try:
            y = self.consistent(x)[0]
            if not np.isfinite(y[self.p.isq]):
                return np.full(x.size, np.nan)
            return self._gdot(y)[0]
        except RuntimeError:  # singular factor: BDF treats a non-finite f as a failed Newton iteration
            return np.full(x.size, np.nan)

    def jac(self, t, x):
        """Exact df/dx: d/dx of [linear rows, Laplace, gdot rows] = 0 (implicit differentiation)."""
        self.njev += 1
        p, N = self.p, self.p.N
        try:
            y, lu, dsdc = self.consistent(x)
            gdot, lug = self._gdot(y)
        except RuntimeError:
            return self.last_jac
        zm = x[N]
        D = np.zeros((self.hcols.size, N + 1))
        D[np.arange(N), np.arange(N)] = 1.0 / (zm * self.w)
        D[np.arange(N), N] = -x[:N] / (zm**2 * self.w)
        D[N, N] = 1.0
        Ry = p.jacobians(0.0, y, gdot)[0].tocsr()
        dy = np.zeros((p.nvar, N + 1))
        dy[self.hcols] = D
        dy[self.lin_cols] = -lu.solve(Ry[self.lin_rows][:, self.hcols] @ D)
        dc = -(dy[self.iPN] * y[self.iHN] + y[self.iPN] * dy[self.iHN]) / p.E
        dy[p.isq] = dsdc * dc
        J = -lug.solve(Ry[self.dif] @ dy)
        if np.all(np.isfinite(J)) or self.last_jac is None:
            self.last_jac = J
        return self.last_jac


def run_baseline(problem, t0, y0, t_end, rtol, budget, jac_mode):
    """scipy BDF on the reduced ODE from g(y0) at t0 (what solve_ivp(method='BDF') does), with a wall budget."""
    ode = ReducedODE(problem, y0)
    x0 = problem.g(t0, y0)
    atol = np.r_[1e-3 * rtol * problem.weights[1:] * y0[problem.izm], 1e-3 * rtol]
    start = clock()
    ode.deadline = start[0] + budget
    out = dict(status="failed", message="", t=t0, steps=0, sol=None)
    ts, interps = [t0], []
    try:
        solver = BDF(ode.rhs, t0, x0, t_end, rtol=rtol, atol=atol,
                     jac=ode.jac if jac_mode == "exact" else None, first_step=1e-3 * t0)
        while solver.status == "running":
            message = solver.step()
            if solver.status == "failed":
                out["message"] = message
                break
            ts.append(solver.t)
            interps.append(solver.dense_output())
            if time.perf_counter() > ode.deadline:
                raise TimeoutError
        if solver.status == "finished":
            out["status"], out["message"] = "finished", "reached t_end"
    except TimeoutError:
        out["status"], out["message"] = "budget", f"wall-clock budget {budget:.0f} s exhausted"
    except (ValueError, np.linalg.LinAlgError) as exc:  # e.g. a finite-difference Jacobian with NaNs
        out["status"], out["message"] = "failed", f"{type(exc).__name__}: {exc}"
    out["wall"], out["cpu"] = since(start)
    out["t"], out["steps"] = ts[-1], len(ts) - 1
    out["nfev"], out["njev"] = ode.nfev, ode.njev
    out["nlu"] = getattr(solver, "nlu", 0) if "solver" in locals() else 0
    if interps:
        out["sol"] = OdeSolution(ts, interps)
    out["zm"] = lambda T, s=out["sol"]: float(s(T)[-1])
    return out


# ---- ours ---------------------------------------------------------------------------------------------
def quadratic_at(ts, zs, T):
    """Zm(T) from the quadratic through the accepted points bracketing T and the one before (BDF2's interpolant)."""
    ts, zs = np.asarray(ts), np.asarray(zs)
    i = int(np.clip(np.searchsorted(ts, T), 2, ts.size - 1))
    t3, z3 = ts[i - 2: i + 1], zs[i - 2: i + 1]
    out = 0.0
    for j in range(3):
        wj = 1.0
        for m in range(3):
            if m != j:
                wj *= (T - t3[m]) / (t3[j] - t3[m])
        out += wj * z3[j]
    return float(out)


def run_simulate(E, B, k, n_nodes, rtol, t_end, h_max_rel=H_MAX_REL):
    start = clock()
    res = simulate(E, B, k=k, t_end=t_end, n_nodes=n_nodes, rtol=rtol, zm0=ZM0, h_max_rel=h_max_rel)
    wall, cpu = since(start)
    tr = res.trajectory[res.trajectory["source"] == "numeric"].drop_duplicates("T")
    ts, zs = tr["T"].to_numpy(), tr["zm"].to_numpy()
    return dict(status=res.status, wall=wall, cpu=cpu, steps=res.n_steps, rejected=res.n_rejected,
                t=float(ts[-1]), zm=lambda T: quadratic_at(ts, zs, T), events=len(res.events))


def stepper_kwargs(problem, rtol):
    """The arguments simulate() gives stepper.integrate (regime I, sharp model)."""
    return dict(rtol=rtol, atol=1e-3 * rtol, error_mask=error_mask(problem), h_max_rel=H_MAX_REL,
                events=[e for e, _ in regime_events(problem)])


def march(problem, rtol, times):
    """Our solver's states at the given times (one integrate call per interval, as from a restart)."""
    T0 = time_to_reach(ZM0, problem.E, problem.B, problem.k)
    t, y, h0 = T0, early_state(problem, ZM0), 1e-3 * T0
    states = {}
    for T in times:
        if T > t:
            r = integrate(problem, t, y, T, h0=h0, **stepper_kwargs(problem, rtol))
            if r.status != "t_end":
                raise RuntimeError(f"march stopped at T={r.t}: {r.status}")
            t, y, h0 = r.t, r.y, 1e-3 * r.t
        states[T] = (t, y.copy())
    return T0, states


def run_stepper(problem, t0, y0, t_end, rtol):
    ts, zs = [t0], [float(y0[problem.izm])]

    def callback(t, y, info):
        ts.append(t)
        zs.append(float(y[problem.izm]))

    start = clock()
    r = integrate(problem, t0, y0, t_end, h0=1e-3 * t0, callback=callback, **stepper_kwargs(problem, rtol))
    wall, cpu = since(start)
    return dict(status=r.status, wall=wall, cpu=cpu, steps=r.n_steps, rejected=r.n_rejected, t=r.t,
                zm=lambda T: quadratic_at(ts, zs, T))


# ---- diagnostics of the reduced ODE -------------------------------------------------------------------
def conditioning(problem, states, rtol, rng):
    """Per state: Zm, equilibrated condition number of the algebraic block, relative change of f under
    rounding-level perturbations of x, that noise after a BDF Newton solve with h = 0.01 T (in units of
    atol + rtol |x|, against scipy's Newton tolerance), spectral range of df/dx, density of df/dx."""
    print(f"\nreduced ODE along our trajectory (N = {problem.N} intervals, rtol = {rtol:g}); scipy BDF Newton "
          f"tolerance {max(10 * np.finfo(float).eps / rtol, min(0.03, rtol ** 0.5)):.0e}")
    print(f"{'T':>9} {'Zm':>7} {'cond(alg)':>9} {'df/f zmdot':>10} {'df/f c':>8} {'newton noise':>12} "
          f"{'max|eig J|':>10} {'min|eig J|':>10} {'J density':>9}")
    for T, (t, y) in states.items():
        ode = ReducedODE(problem, y)
        x = problem.g(t, y)
        A = ode.algebraic_block(x)
        A = A / np.abs(A).max(axis=1, keepdims=True)
        A = A / np.abs(A).max(axis=0, keepdims=True)
        f = ode.rhs(t, x)
        J = ode.jac(t, x)
        eig = np.abs(np.linalg.eigvals(J))
        scale = np.r_[1e-3 * rtol * problem.weights[1:] * x[-1], 1e-3 * rtol] + rtol * np.abs(x)
        M = np.eye(x.size) - 0.01 * t * J
        dz = dc = newton = 0.0
        for _ in range(4):
            df = ode.rhs(t, x * (1 + np.finfo(float).eps * rng.standard_normal(x.size))) - f
            dz = max(dz, abs(df[-1] / f[-1]))
            dc = max(dc, np.abs(df[:-1]).max() / np.abs(f[:-1]).max())
            newton = max(newton, float(np.sqrt(np.mean((np.linalg.solve(M, 0.01 * t * df) / scale) ** 2))))
        print(f"{t:9.2e} {x[-1]:7.4f} {np.linalg.cond(A):9.1e} {dz:10.1e} {dc:8.1e} {newton:12.1e} "
              f"{eig.max():10.1e} {eig.min():10.1e} {np.mean(J != 0):9.2f}")


# ---- report -------------------------------------------------------------------------------------------
def row(name, r):
    return (f"{name:34} {r['status']:>9} {r['t']:9.3g} {r['steps']:6d} {r['wall']:8.2f} {r['cpu']:8.2f}")


def error_table(runs, ref_runs, T_points):
    header = f"{'|Zm - Zm_ref| at T':34}" + "".join(f"{T:>10.0e}" for T in T_points)
    print(header)
    for ref_name, ref in ref_runs.items():
        for name, r in runs.items():
            vals = []
            for T in T_points:
                if r is None or r.get("sol", True) is None or T > r["t"] * (1 + 1e-12):
                    vals.append(f"{'-':>10}")
                else:
                    vals.append(f"{abs(r['zm'](T) - ref['zm'](T)):10.1e}")
            print(f"{name + ' vs ' + ref_name:34}" + "".join(vals))
    first = next(iter(ref_runs.values()))
    print(f"{'Zm_ref':34}" + "".join(f"{first['zm'](T):10.6f}" for T in T_points))


def ratio_line(label, base, ours, target=3.0):
    if base["status"] == "finished":
        rw, rc = base["wall"] / ours["wall"], base["cpu"] / ours["cpu"]
        verdict = "met" if min(rw, rc) >= target else "NOT met"
        print(f"{label}: speed ratio baseline/ours = {rw:.1f} (wall), {rc:.1f} (CPU); target >= {target:g}: "
              f"{verdict}")
    elif base["status"] == "budget":
        print(f"{label}: baseline unfinished after {base['wall']:.0f} s (reached T = {base['t']:.3g} of "
              f"{ours['t']:.3g}); ratio baseline/ours > {base['wall'] / ours['wall']:.1f} (wall), "
              f"> {base['cpu'] / ours['cpu']:.1f} (CPU) (lower bounds)")
    else:
        print(f"{label}: baseline FAILED at T = {base['t']:.3g} after {base['steps']} steps, "
              f"{base['wall']:.1f} s: {base['message']}; no ratio")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes (< 1 minute)")
    ap.add_argument("--n-nodes", type=int, help="nodes of the wet region (default 80, quick 20)")
    ap.add_argument("--rtol", type=float, help="tolerance of both methods (default 1e-6, quick 1e-4)")
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--t-start", type=float, default=0.1, help="start time of case B (default 0.1)")
    ap.add_argument("--budget-a", type=float, help="baseline wall budget from Zm = 0.001 [s] (120, quick 5)")
    ap.add_argument("--budget-b", type=float, help="baseline wall budget from T = t-start [s] (400, quick 10)")
    ap.add_argument("--baseline-jac", choices=("exact", "fd"), default="exact")
    ap.add_argument("--no-pin", action="store_true", help="do not pin the process to one CPU")
    a = ap.parse_args(argv)
    n_nodes = a.n_nodes or (20 if a.quick else 80)
    rtol = a.rtol or (1e-4 if a.quick else 1e-6)
    budget_a = a.budget_a or (5.0 if a.quick else 120.0)
    budget_b = a.budget_b or (10.0 if a.quick else 400.0)
    cpu = None if a.no_pin else pin_one_cpu()
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    d = dimensionless(*FIG4B)
    E, B, k = d.E, d.B, d.k
    N = n_nodes - 1
    T0 = time_to_reach(ZM0, E, B, k)
    print(f"Fig. 4(b): E = {E:.4f}, B = {B:.4f}, k = {k:.5f}; Zm0 = {ZM0:g} at T0 = {T0:.3e}; t_end = {a.t_end:g}; "
          f"n_nodes = {n_nodes} (N = {N} intervals), rtol = {rtol:g}; pinned to CPU {cpu}; "
          f"baseline Jacobian: {a.baseline_jac}")

    ours = run_simulate(E, B, k, n_nodes, rtol, a.t_end)
    ours_nocap = run_simulate(E, B, k, n_nodes, rtol, a.t_end, h_max_rel=math.inf)
    ref = run_simulate(E, B, k, 2 * N + 1, rtol / 100, a.t_end)
    t_end = ours["t"]

    problem = ElastocapillaryProblem(E, B, k=k, n_intervals=N, regime="I")
    diag_times = sorted({T for T in (1e-4, 1e-3, 1e-2, a.t_start, 1.0, t_end) if T0 < T <= t_end})
    _, states = march(problem, rtol, diag_times)
    conditioning(problem, {T0: (T0, early_state(problem, ZM0)), **states}, rtol, np.random.default_rng(0))

    # case A: both from Zm = 0.001
    base_a = run_baseline(problem, T0, early_state(problem, ZM0), t_end, rtol, budget_a, a.baseline_jac)
    # case B: both from our state at t_start
    tB, yB = states[a.t_start]
    ours_b = run_stepper(problem, tB, yB, t_end, rtol)
    tight_b = run_stepper(problem, tB, yB, t_end, rtol / 100)
    base_b = run_baseline(problem, tB, yB, t_end, rtol, budget_b, a.baseline_jac)

    print(f"\n{'run':34} {'status':>9} {'T end':>9} {'steps':>6} {'wall s':>8} {'CPU s':>8}")
    print(row(f"ours simulate N={N}", ours) + f"  (rejected {ours['rejected']}, events {ours['events']})")
    print(row("ours simulate, no step cap", ours_nocap))
    print(row(f"reference simulate N={2 * N}, rtol/100", ref))
    print(f"case A (from Zm = {ZM0:g}, T = {T0:.2e}):")
    print(row("baseline scipy BDF", base_a) + f"  (nfev {base_a['nfev']}, njev {base_a['njev']}, "
          f"nlu {base_a['nlu']})")
    print(f"case B (from our state at T = {tB:g}, Zm = {yB[problem.izm]:.4f}):")
    print(row("ours stepper.integrate", ours_b) + f"  (rejected {ours_b['rejected']})")
    print(row("same N, rtol/100 (time reference)", tight_b))
    print(row("baseline scipy BDF", base_b) + f"  (nfev {base_b['nfev']}, njev {base_b['njev']}, "
          f"nlu {base_b['nlu']})")

    T_a = [T for T in (1e-4, 1e-3, 1e-2, 1e-1, 1.0, t_end) if T0 < T <= t_end]
    print("\naccuracy, case A")
    error_table({"ours": ours, "ours (no cap)": ours_nocap, "baseline": base_a}, {"ref": ref}, T_a)
    T_b = [T for T in (2 * tB, 0.3, 1.0, 3.0, t_end) if tB < T <= t_end]
    print("\naccuracy, case B")
    error_table({"ours": ours_b, "baseline": base_b}, {"ref": ref, "tight": tight_b}, T_b)
    print()
    ratio_line("case A (from Zm = 0.001)", base_a, ours)
    ratio_line(f"case B (from T = {tB:g})", base_b, ours_b)
    return 0


if __name__ == "__main__":
    sys.exit(main())
