"""Chebyshev collocation of the static free-boundary problem (model.md sections 2 and 3), solved with CasADi.

Sharp statics (paper Table 1 with a hydrostatic liquid): wet region a < Z < zm with H'''' = -G Z (G = B E),
a = 0 in regimes I and II and a = Zc in regime III; dry region zm < Z <= 1 with H'''' = 0 and the clamp
H(1) = 1, H'(1) = 0; H, H', H'', H''' continuous at the meniscus Z = zm; Laplace at the meniscus
p(zm) = -E/H(zm) with p = -G Z, i.e. B zm H(zm) = 1. Lower end: I  H''(0) = H'''(0) = 0;  II  H(0) = H''(0) = 0;
III  H = H' = H'' = 0 at Zc (Zc unknown; the contact zone 0 <= Z <= Zc is flat).

Film-regularised statics ("film"): one wet region 0 < Z < zm with the regime-I end conditions and the plate
load H'''' = -G Z + Pi(H), Pi the repulsive disjoining pressure of :func:`elastocap.model.disjoining_pressure`;
dry region, clamp, continuity and Laplace as above. Nonlinear in H.

Discretisation (integral, or Greengard, form of Chebyshev collocation): each region is mapped to [-1, 1].
On the wet region the unknowns are q_j = d^4H/dx^4 at n Chebyshev-Lobatto nodes and the four Taylor
constants c_k = d^kH/dx^k at the lower end; H is the Taylor cubic plus the fourfold integral of the degree
n-1 interpolant of q, and the plate equation is collocated at all n nodes. On the dry region H'''' = 0 holds
exactly, so H is the cubic of its four Taylor constants d_k at the meniscus. With zm (and Zc) this gives
n + 9 (n + 10) unknowns and as many equations. Integration matrices are O(1) where the differentiation
matrices of the row-replacement form grow like n^8 (measured: that form lost 1e-9 in zm at n = 24 and 6e-7
at n = 48 on a problem whose exact solution it represents). The sharp load is linear in Z, so any n >= 2
reproduces the sharp solution (a quintic) up to rounding.

The nonlinear system is solved by ``casadi.rootfinder`` with the ``fast_newton`` plugin (plain Newton on the
AD Jacobian; cheaper than the ``newton`` plugin with the qr or csparse linear solvers,
docs/decisions/measured-choices.md), batched with ``Function.map(..., "thread", threads)``; the sharp regimes get their
initial shape from an expanded-QR solve of the linear problem at the guessed zm inside the same call. CasADi's Newton stops on a small step whatever the residual, so the
scaled residual is recomputed here and decides ``converged``; a failed point gets a status string and is
never an exception.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from elastocap.numerics import chebyshev as cheb
from elastocap.model import REGIMES, disjoining_pressure

REGIMES_AND_FILM = REGIMES + ("film",)
DEFAULT_NODES = 8
"""Chebyshev nodes per region when a caller gives none: the default of ``statics.collocation.n_nodes`` in the
configuration (tested against the schema), so that the API, the CLI and the workflow verify alike."""
DEFAULT_FILM_NODES = 64
MAX_ITER = 50
_CHUNK = 4096
_MAX_RERUNS = 64
_CHECK_POINTS = 17


@dataclass(frozen=True)
class CollocationResult:
    """Per-branch results of a batch solve of one regime ("I", "II", "III", or "film"); every field but
    regime and n_nodes is an array with one entry (row) per branch. This is the solver's output (status,
    iterations, the collocated unknowns); the static branch record is :class:`elastocap.statics.branch.Branches`.

    zm: meniscus height; zc: top of the coalesced zone (regime III; 0 otherwise); h_tip, slope_tip: H and
    H' at the lower end of the wet region (Z = 0, or Z = Zc^+ in III); tip_force: H''' there (II: tip
    contact force; III: edge force, the jump of H''' at Zc; I and film: the computed H'''(0), zero by the
    end condition); h_min: min of H at 17 Lobatto points of the wet region (the lower end excluded in II and
    III; for the film also at the nodes; a check of the gap, not a proof of positivity); residual: max
    abs of the scaled collocation residual (plate rows relative to the size of their terms); converged:
    residual <= tol, finite, 0 < Zc < zm < 1, and for the film H > 0 at the wet nodes; status: "ok" or the
    reason ("residual", "max_iter", "nonfinite", "out_of_domain", "nonpositive_gap"); iterations: Newton
    iterations where CasADi reports them (failures are re-solved singly to get them), else -1.
    q_wet, c_wet, c_dry: the collocated solution (see :class:`_Problem`), for :func:`profile`.
    """

    regime: str
    n_nodes: int
    E: np.ndarray
    B: np.ndarray
    zm: np.ndarray
    zc: np.ndarray
    h_tip: np.ndarray
    tip_force: np.ndarray
    slope_tip: np.ndarray
    h_min: np.ndarray
    residual: np.ndarray
    converged: np.ndarray
    status: np.ndarray
    iterations: np.ndarray
    q_wet: np.ndarray = field(repr=False)
    c_wet: np.ndarray = field(repr=False)
    c_dry: np.ndarray = field(repr=False)
    delta: np.ndarray | None = None
    amplitude: np.ndarray | None = None

    def __len__(self) -> int:
        return self.zm.shape[0]

    def unknowns(self) -> np.ndarray:
        """The solution as solver unknowns, one column per branch (for continuation)."""
        rows = [self.q_wet.T, self.c_wet.T, self.c_dry.T, self.zm[None, :]]
        if self.regime == "III":
            rows.append(self.zc[None, :])
        return np.vstack(rows)


class _Problem:
    """The CasADi functions of one (regime, n): residual, rootfinder, linear initial guess, outputs.

    Unknowns u = [q (n), c (4), d (4), zm, (Zc)]: q_j = d^4H/dx^4 at the wet nodes (x the mapped variable,
    Z = a + hw (x + 1), hw = (zm - a)/2), c_k = d^kH/dx^k at the wet lower end, d_k = d^kH/dy^k at the
    meniscus on the dry side (Z = zm + hd (y + 1), hd = (1 - zm)/2). Equations, in order: the plate equation
    at the n wet nodes, the lower-end conditions, continuity of H..H''' at zm, the clamp, Laplace.
    """

    def __init__(self, regime: str, n: int):
        if regime not in REGIMES_AND_FILM:
            raise ValueError(f"unknown regime {regime!r}; expected one of {REGIMES_AND_FILM}")
        if n < 2:
            raise ValueError(f"need n_nodes >= 2 (the sharp load is linear in Z), got {n}")
        self.regime, self.n = regime, n
        self.n_unknowns = n + 9 + (1 if regime == "III" else 0)
        self.n_params = 4 if regime == "film" else 2
        self.x = cheb.lobatto_nodes(n)
        points = np.append(self.x, 1.0)
        self.K = [ca.DM(cheb.integration_matrix(n, 4 - m, points)) for m in range(4)]
        check = cheb.lobatto_nodes(_CHECK_POINTS)
        self.check_K = ca.DM(cheb.integration_matrix(n, 4, check))
        self.check_taylor = ca.DM(np.vstack([(check + 1) ** k / math.factorial(k) for k in range(4)]).T)

        u = ca.SX.sym("u", self.n_unknowns)
        p = ca.SX.sym("p", self.n_params)
        residual, report, outputs = self._equations(u, p)
        self.residual = ca.Function("residual", [u, p], [residual])
        self.post = ca.Function("post", [u, p], [ca.mmax(ca.fabs(report))] + outputs)
        self.rootfinder = ca.rootfinder(
            "rf", "fast_newton", self.residual,
            {"error_on_fail": False, "max_iter": MAX_ITER, "abstol": 1e-15, "abstolStep": 1e-15})

        # Linear sub-problem at fixed zm (and Zc): the sharp equations without the Laplace row (and, in III,
        # without H''(Zc) = 0, which with Laplace then fixes Zc).
        linear_regime = "I" if regime == "film" else regime
        n_lin = n + 8
        v = ca.SX.sym("v", n_lin)
        geom = ca.SX.sym("geom", 2 if linear_regime == "III" else 1)
        r_full = self._equations(ca.vertcat(v, geom), p[:2], regime=linear_regime)[0]
        keep = [i for i in range(r_full.shape[0] - 1) if not (linear_regime == "III" and i == n + 2)]
        r_lin = r_full[keep]
        A = ca.jacobian(r_lin, v)
        b = -ca.substitute(r_lin, v, ca.DM.zeros(n_lin))
        self.linear = ca.Function("linear", [geom, p[:2]], [A, b])
        # Expanded (SX) QR: a singular system gives non-finite numbers rather than an exception.
        self._linear_solve_sx = ca.Function("linear_solve", [geom, p[:2]], [ca.solve(A, b)])

        # One CasADi call per batch: (guess) -> Newton -> residual and outputs.
        u0_mx = ca.MX.sym("u0", self.n_unknowns)
        p_mx = ca.MX.sym("p", self.n_params)
        g_mx = ca.MX.sym("geom", geom.shape[0])
        self.linear_solve = _problem("I", n).linear_solve if regime == "film" else self._linear_solve_sx
        u_mx = self.rootfinder(u0_mx, p_mx)
        self.solve_u0 = ca.Function("solve_u0", [u0_mx, p_mx], [u_mx] + list(self.post(u_mx, p_mx)))
        if regime != "film":
            start = ca.vertcat(self.linear_solve(g_mx, p_mx[:2]), g_mx)
            u_mx = self.rootfinder(start, p_mx)
            self.solve_geom = ca.Function("solve_geom", [g_mx, p_mx],
                                          [u_mx] + list(self.post(u_mx, p_mx)) + [start])
        self._maps: dict = {}

    def wet_derivatives(self, q, c):
        """d^mH/dx^m, m = 0..3, at the wet nodes and (last entry) at x = +1."""
        points = np.append(self.x, 1.0)
        out = []
        for m in range(4):
            taylor = sum(c[k] * ca.DM((points + 1) ** (k - m) / math.factorial(k - m)) for k in range(m, 4))
            out.append(taylor + ca.mtimes(self.K[m], q))
        return out

    def _equations(self, u, p, regime=None):
        regime = self.regime if regime is None else regime
        n = self.n
        q, c, d, zm = u[:n], u[n:n + 4], u[n + 4:n + 8], u[n + 8]
        zc = u[n + 9] if regime == "III" else 0.0
        E, B = p[0], p[1]
        G = B * E
        hw, hd = (zm - zc) / 2, (1 - zm) / 2
        W = self.wet_derivatives(q, c)
        Hw = W[0][:n]
        Zw = zc + hw * ca.DM(self.x + 1)
        # Pi depends on H only through delta/H, so Pi(H; delta, A) = Pi(1; delta/H, A).
        film_pressure = disjoining_pressure(1.0, p[2] / Hw, p[3]) if regime == "film" else ca.DM.zeros(n)
        plate = q - hw**4 * (-G * Zw + film_pressure)
        if regime in ("I", "film"):
            lower = [c[2], c[3]]
        elif regime == "II":
            lower = [c[0], c[2]]
        else:
            lower = [c[0], c[1], c[2]]
        matching = [(W[m][n] * hd**m - d[m] * hw**m) / (hw**m + hd**m) for m in range(4)]
        clamp = [d[0] + 2 * d[1] + 2 * d[2] + 4 * d[3] / 3 - 1, d[1] + 2 * d[2] + 2 * d[3]]
        laplace = B * zm * W[0][n] - 1
        rest = ca.vertcat(*lower, *matching, *clamp, laplace)
        residual = ca.vertcat(plate / (1 + G * hw**4), rest)
        report = ca.vertcat(plate / (1 + hw**4 * (G + ca.fabs(film_pressure))), rest)
        first = 1 if regime in ("II", "III") else 0
        h_check = ca.mtimes(self.check_taylor[first:, :], c) + ca.mtimes(self.check_K[first:, :], q)
        if regime == "film":
            h_check = ca.vertcat(h_check, Hw)
        outputs = [zm, zc, c[0], c[1] / hw, c[3] / hw**3, ca.mmin(h_check)]
        return residual, report, outputs

    def mapped(self, name: str, threads: int, size: int):
        key = (name, threads, size)
        if key not in self._maps:
            f = getattr(self, name)
            self._maps[key] = f.map(size, "thread", threads) if threads > 1 else f.map(size)
        return self._maps[key]


_CACHE: dict[tuple[str, int], _Problem] = {}


def _problem(regime: str, n: int) -> _Problem:
    key = (regime, int(n))
    if key not in _CACHE:
        _CACHE[key] = _Problem(regime, int(n))
    return _CACHE[key]


def _chunked(problem: _Problem, name: str, threads: int, *columns):
    """Evaluate the mapped Function over column blocks of at most _CHUNK branches, concatenated.

    Returns (outputs, failed): a block whose batched call raises is redone column by column, and a column
    that raises on its own is NaN with failed = True.
    """
    total = columns[0].shape[1]
    size = min(_CHUNK, total)
    f = problem.mapped(name, threads, size)
    pieces, failed = [], np.zeros(total, dtype=bool)
    for start in range(0, total, size):
        stop = min(start + size, total)
        pad = size - (stop - start)
        args = [np.concatenate([col[:, start:stop], np.repeat(col[:, start:start + 1], pad, axis=1)], axis=1)
                for col in columns]
        try:
            out = f(*args)
            out = out if isinstance(out, (list, tuple)) else [out]
            pieces.append([np.asarray(o.full())[:, : (stop - start) * (o.shape[1] // size)] for o in out])
        except RuntimeError:
            block, bad = _column_by_column(problem, name, *(col[:, start:stop] for col in columns))
            pieces.append(block)
            failed[start:stop] = bad
    return [np.concatenate([pc[i] for pc in pieces], axis=1) for i in range(len(pieces[0]))], failed


def _column_by_column(prob: _Problem, name: str, *columns):
    """Each column alone; a column whose evaluation raises is filled with NaN and flagged."""
    f = getattr(prob, name)
    m = columns[0].shape[1]
    out = [np.full((f.size1_out(k), m), np.nan) for k in range(f.n_out())]
    failed = np.zeros(m, dtype=bool)
    for i in range(m):
        try:
            res = f(*(col[:, i] for col in columns))
        except RuntimeError:
            failed[i] = True
            continue
        for k, value in enumerate(res if isinstance(res, (list, tuple)) else [res]):
            out[k][:, i] = np.asarray(value.full()).ravel()
    return out, failed


def linear_guess(regime: str, zm, zc, E, B, *, n_nodes: int = DEFAULT_NODES, threads: int = 1) -> np.ndarray:
    """Unknowns [q, c, d] (rows) of the regime's linear problem with the meniscus held at zm (and Zc).

    The sheet shape under the hydrostatic load without the Laplace condition (the "held meniscus" of
    model.md section 2); for the film the regime-I shape. Shape (n + 8, n_branches).
    """
    prob = _problem(regime, n_nodes)
    zm, zc, E, B = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float)) for v in (zm, zc, E, B)))
    geom = np.vstack([zm, zc]) if regime == "III" else zm[None, :]
    return _chunked(prob, "linear_solve", threads, geom, np.vstack([E, B]))[0][0]


def _status(prob: _Problem, u0, params, u, res, zm, zc, h_tip, h_min, tol, skip):
    m = u.shape[1]
    finite = np.all(np.isfinite(u), axis=0) & np.isfinite(res)
    in_domain = (zm > 0) & (zm < 1)
    if prob.regime == "III":
        in_domain &= (zc > 0) & (zc < zm)
    status = np.full(m, "ok", dtype=object)
    status[~finite] = "nonfinite"
    status[finite & ~(res <= tol)] = "residual"
    status[(status == "ok") & ~in_domain] = "out_of_domain"
    if prob.regime == "film":
        status[(status == "ok") & ~(np.minimum(h_min, h_tip) > 0)] = "nonpositive_gap"
    iterations = np.full(m, -1, dtype=int)
    for i in np.flatnonzero((status != "ok") & ~skip)[:_MAX_RERUNS]:
        if not np.all(np.isfinite(u0[:, i])):
            status[i] = "nonfinite_start"
            continue
        try:
            prob.rootfinder(u0[:, i], params[:, i])
        except RuntimeError:
            continue
        stats = prob.rootfinder.stats()
        iterations[i] = int(stats.get("iter_count", -1))
        if status[i] == "residual" and (iterations[i] >= MAX_ITER
                                        or stats.get("return_status") == "max_iteration_reached"):
            status[i] = "max_iter"
    return status, iterations


def _solve(prob: _Problem, start: np.ndarray, params: np.ndarray, threads: int, tol: float,
           from_geometry: bool = False) -> dict:
    """Newton on each column (a full initial u, or for the sharp regimes just zm (and Zc), completed by the
    linear shape); the solution, its outputs and a status per column."""
    name = "solve_geom" if from_geometry else "solve_u0"
    invalid = ~np.all(np.isfinite(start), axis=0) | ~np.all(np.isfinite(params), axis=0)
    if from_geometry:
        zm = start[0]
        invalid |= ~((zm > 0) & (zm < 1))
        if prob.regime == "III":
            invalid |= ~((start[1] >= 0) & (start[1] < zm))
    failed_eval = np.zeros(invalid.size, dtype=bool)
    if np.all(invalid):
        f = getattr(prob, name)
        out = [np.full((f.size1_out(k), invalid.size), np.nan) for k in range(f.n_out())]
    else:
        j = np.flatnonzero(~invalid)[0]
        start, params = start.copy(), params.copy()
        start[:, invalid] = start[:, [j]]
        params[:, invalid] = params[:, [j]]
        out, failed_eval = _chunked(prob, name, threads, start, params)
    u, res, zm, zc, h_tip, slope_tip, tip_force, h_min = out[0], *(o[0] for o in out[1:8])
    u0 = out[8] if from_geometry else start
    bad = invalid | failed_eval
    status, iterations = _status(prob, u0, params, u, res, zm, zc, h_tip, h_min, tol, bad)
    status[failed_eval] = "evaluation_error"
    status[invalid] = "invalid_guess"
    status = status.astype(str)
    for arr in (res, zm, zc, h_tip, slope_tip, tip_force, h_min):
        arr[bad] = np.nan
    u[:, bad] = np.nan
    n = prob.n
    return dict(zm=zm, zc=zc, h_tip=h_tip, slope_tip=slope_tip, tip_force=tip_force, h_min=h_min,
                residual=res, converged=status == "ok", status=status, iterations=iterations,
                q_wet=u[:n].T.copy(), c_wet=u[n:n + 4].T.copy(), c_dry=u[n + 4:n + 8].T.copy())


def _as_arrays(*values):
    arrays = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float)) for v in values))
    return [a.copy() for a in arrays]


def polish(regime, E, B, zm, zc, *, n_nodes: int = DEFAULT_NODES, threads: int = 2,
           tol: float = 1e-11) -> CollocationResult:
    """Solve the sharp static problem of one regime for each branch, from the guesses (zm, zc).

    The initial unknowns are the regime's linear shape with the meniscus held at the guessed zm (and Zc)
    (:func:`linear_guess`); Newton then moves the shape, zm (and Zc) together. ``zc`` is used in regime III
    only. E, B, zm, zc broadcast to 1-D arrays, one entry per branch.
    """
    if regime not in REGIMES:
        raise ValueError(f"unknown regime {regime!r}; expected one of {REGIMES}")
    E, B, zm, zc = _as_arrays(E, B, zm, zc)
    prob = _problem(regime, n_nodes)
    geom = np.vstack([zm, zc] if regime == "III" else [zm])
    out = _solve(prob, geom, np.vstack([E, B]), threads, tol, from_geometry=True)
    if regime != "III":
        out["zc"] = np.zeros_like(zm)
    return CollocationResult(regime=regime, n_nodes=prob.n, E=E, B=B, **out)


def _film_start(E, B, delta, zm_guess, n, threads):
    """Regime-I shape at zm_guess; where its gap is not positive, the regime-II shape lifted by delta."""
    v = linear_guess("film", zm_guess, 0.0, E, B, n_nodes=n, threads=threads)
    vII = linear_guess("II", zm_guess, 0.0, E, B, n_nodes=n, threads=threads)
    prob = _problem("film", n)
    K0 = cheb.integration_matrix(n, 4)
    taylor = np.vstack([(prob.x + 1) ** k / math.factorial(k) for k in range(4)]).T
    gap = lambda w: taylor @ w[n:n + 4] + K0 @ w[:n]
    closed = ~(np.min(gap(v), axis=0) > 0)
    vII[n, :] += delta
    vII[n + 4, :] += delta
    v[:, closed] = vII[:, closed]
    return v


def solve_film(E, B, delta, amplitude, zm_guess, *, n_nodes: int = DEFAULT_FILM_NODES, threads: int = 2,
               tol: float = 1e-11, initial: CollocationResult | None = None,
               delta_path=None) -> CollocationResult:
    """Film-regularised statics (model.md section 3): H'''' = -G Z + Pi(H) on 0 < Z < zm, regime-I ends.

    ``amplitude`` is the prefactor A of Pi (the project's default is A = E; pass it explicitly). Initial
    guess: ``initial`` (a previous film result with the same n_nodes and batch, for continuation), else the
    regime-I linear shape at ``zm_guess``, replaced by the tip-contact (regime-II) shape lifted by delta where
    the regime-I gap is not positive. ``delta_path``: optional decreasing film thicknesses (shared by all
    branches) solved in turn before ``delta``, each starting from the previous solution.
    """
    E, B, delta, amplitude, zm_guess = _as_arrays(E, B, delta, amplitude, zm_guess)
    prob = _problem("film", n_nodes)
    steps = [] if delta_path is None else [float(d) for d in delta_path]
    if initial is not None:
        if initial.n_nodes != prob.n or len(initial) != E.shape[0] or initial.regime != "film":
            raise ValueError("initial must be a film result with the same n_nodes and batch size")
        u0 = initial.unknowns()
    else:
        first = np.full_like(delta, steps[0]) if steps else delta
        u0 = np.vstack([_film_start(E, B, first, zm_guess, prob.n, threads), zm_guess])
    for d in steps:
        out = _solve(prob, u0, np.vstack([E, B, np.full_like(delta, d), amplitude]), threads, tol)
        u0 = np.vstack([out["q_wet"].T, out["c_wet"].T, out["c_dry"].T, out["zm"]])
    out = _solve(prob, u0, np.vstack([E, B, delta, amplitude]), threads, tol)
    return CollocationResult(regime="film", n_nodes=prob.n, E=E, B=B, delta=delta, amplitude=amplitude, **out)


def profile(result: CollocationResult, Z, branch: int | None = None) -> np.ndarray:
    """H at heights Z (0 <= Z <= 1) from the collocated solution (the integral form evaluated at Z).

    Wet region [a, zm] (a = Zc in regime III, where H = 0 on the contact zone 0 <= Z <= Zc): Taylor cubic plus
    the fourfold integral of the barycentric interpolant of q; dry region (zm, 1]: the cubic. Returns shape
    (n_branches, len(Z)), or (len(Z),) when ``branch`` is given.
    """
    Z = np.atleast_1d(np.asarray(Z, dtype=float))
    idx = np.arange(len(result)) if branch is None else np.atleast_1d(branch)
    n = result.n_nodes
    out = np.zeros((idx.size, Z.size))
    for row, i in enumerate(idx):
        zm = result.zm[i]
        a = result.zc[i] if result.regime == "III" else 0.0
        wet = (Z >= a) & (Z <= zm)
        dry = Z > zm
        x = cheb.map_from_interval(Z[wet], a, zm)
        taylor = sum(result.c_wet[i, k] * (x + 1) ** k / math.factorial(k) for k in range(4))
        out[row, wet] = taylor + cheb.integration_matrix(n, 4, x) @ result.q_wet[i]
        y = cheb.map_from_interval(Z[dry], zm, 1.0)
        out[row, dry] = sum(result.c_dry[i, k] * (y + 1) ** k / math.factorial(k) for k in range(4))
    return out[0] if branch is not None else out


def _concat(results: list[CollocationResult]) -> CollocationResult:
    first = results[0]
    fields = {}
    for name in CollocationResult.__dataclass_fields__:
        value = getattr(first, name)
        if isinstance(value, np.ndarray):
            fields[name] = np.concatenate([getattr(r, name) for r in results])
        else:
            fields[name] = value
    return CollocationResult(**fields)


def solve_film_continued(E, B, delta, amplitude, *, n_nodes: int = DEFAULT_FILM_NODES, E_start: float = 1.0,
                         tol: float = 1e-11, max_steps: int = 400) -> CollocationResult:
    """Film statics reached by continuation from a nearly rigid state, one branch at a time.

    Homotopy E_l = l E, A_l = l A (B, delta fixed; the ratio A/E kept), from l = E_start/E, where the sheets
    are open and the regime-I start converges, to l = 1, with an adaptive step (x1.5 on success, /2 on
    failure). Needed where the sharp statics touch: Newton from a cold start then crosses the film
    singularity H = 0. A branch whose continuation stalls is returned with status "continuation_stalled".
    """
    E, B, delta, amplitude = _as_arrays(E, B, delta, amplitude)
    out = []
    for i in range(E.shape[0]):
        args = lambda lam, guess, init: solve_film(lam * E[i], B[i], delta[i], lam * amplitude[i], guess,
                                                   n_nodes=n_nodes, threads=1, tol=tol, initial=init)
        lam = min(1.0, E_start / E[i])
        current = args(lam, min(0.9, 1.0 / B[i]), None)
        step, steps = lam, 0
        while current.converged[0] and lam < 1.0 and steps < max_steps and step > 1e-8:
            trial_lam = min(1.0, lam + step)
            trial = args(trial_lam, current.zm[0], current)
            steps += 1
            if trial.converged[0]:
                current, lam, step = trial, trial_lam, step * 1.5
            else:
                step /= 2
        if lam < 1.0 or not current.converged[0]:
            failed = args(1.0, current.zm[0], current if current.converged[0] else None)
            status = failed.status.copy()
            status[:] = "continuation_stalled"
            current = CollocationResult(**{**failed.__dict__, "status": status,
                                           "converged": np.zeros(1, dtype=bool)})
        out.append(current)
    return _concat(out)
