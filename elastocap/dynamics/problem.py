"""The discretised dynamic free-boundary problem of one regime (model.md section 3; paper eqs 3.9-3.10, Table 1).

Unknowns and grid: ``elastocap.dynamics.layout`` (five fields per node on the tip-graded grid of the wet region
``Zc <= Z <= Zm``, then Zm, theta_d^2 and, in III, Zc). The equations, in the DAE form ``R(T, y, dg(y)/dT) = 0``
of ``elastocap.numerics.bdf``:

* plate ``H'''' = q`` (``q = P`` sharp, ``q = P + Pi(H)`` with the film of ``model.disjoining_pressure``),
  integrated exactly across each interval for a load linear between its nodes: four Taylor rows per interval
  with O(1) coefficients, nothing of order ``1/dZ^4`` (ghost-point differences are singular to working
  precision at small Zm, model.md section 3). In the first interval (length O(N^-3)) the liquid load is the
  pressure extrapolated linearly from the two nodes above it, in every regime: while the neck at the tips is
  open that is the bath's to second order, and once it chokes (gap below the interval) the bath pressure holds
  only in a layer thinner than the interval, so the load there is the liquid's. The load is then continuous
  across the regime switches, which only change the tip conditions;
* the dry part ``Zm < Z <= 1`` eliminated exactly: the two matching conditions of Table 1;
* mass ``H_T + Q_Z = 0``, ``Q = -H^3 (P_Z + E B)``, by vertex-centred finite volumes on the moving grid: the
  content ``L w_i H_i`` of cell ``i = 1..N`` (``L = Zm - Zc``) changes by the fluxes through its faces relative
  to the moving faces, ``F = Q - (dZ_face/dT) H``. The face at the meniscus carries ``F = 0`` (the kinematic
  condition, paper eq. 3.8), so the meniscus speed is the one that conserves mass. The mobility of a face is
  ``2 H_a^2 H_b^2 / (H_a + H_b)``, the exact value of ``(int dZ / H^3)^-1`` for a gap linear between its nodes:
  it chokes a closing neck at the tips as the continuum does, and equals ``H^3`` to second order elsewhere;
* Laplace ``P(Zm) = -E cos(theta_d) / H(Zm)`` and Tanner ``theta_d^3 = k dZm/dT`` (written for
  ``s = theta_d^2``; ``s < 0`` stands for a receding meniscus with ``theta_d = 0``; ``k = 0``: ``s = 0``; below
  ``TANNER_LINEAR_BELOW`` continued linearly in ``s``);
* lower end, by regime (Table 1):

  - I (open): moment ``H_ZZ = 0``, shear ``H_ZZZ = 0``, bath pressure ``P = 0`` at the tip node;

  in every regime the half cell at the tip belongs to cell 1 (with its content for a gap linear between the
  first two nodes), and the liquid enters it from the bath through the neck, with the mobility above: as the
  tips close that flux vanishes like ``H(0)^2``, so at ``H(0) = 0`` the open and the sealed equations coincide
  but for the end condition that selects the regime;
  - II (tips touch): ``H_ZZ = 0`` and ``H = 0``; the shear ``H_ZZZ(0)`` is the contact reaction, the multiplier
    of ``H(0) = 0``. The tip is sealed: no flux enters, and the tip pressure is not the bath's but the liquid's,
    extrapolated linearly from the two nodes above it;
  - III (coalesced on ``0 <= Z <= Zc``): ``H = H_Z = H_ZZ = 0`` at ``Zc``, sealed like II; the shear at ``Zc``
    is the edge force and ``Zc`` an unknown.

The equations are written once, as CasADi expressions (``_equations``); residuals and exact sparse Jacobians
(automatic differentiation) are evaluated through CasADi's buffer interface on preallocated arrays. The
compiled functions depend only on the regime, the node count and the contact model and are cached; E, B, k
and the film parameters are inputs.
"""

from __future__ import annotations

import functools
import math

import casadi as ca
import numpy as np

from elastocap.dynamics import codegen
from elastocap.dynamics.contact_model import FilmParameters
from elastocap.dynamics.layout import KINDS, N_FIELDS, StateLayout
from elastocap.numerics.linalg import BorderedBandedLayout, BorderedBandedLU, Pattern, band_storage
from elastocap.dynamics.native import NativeNewton
from elastocap.model import disjoining_pressure
from elastocap.numerics.roots import bracketed_root

N_GROUPS = len(KINDS)
"""Unknowns grouped by size: by kind (``layout.KINDS``: the five node fields, Zm, theta_d^2, Zc)."""
ZC_SLACK = 1e-12
"""A Newton iterate with Zc below -ZC_SLACK is not admissible."""
DIAGNOSTICS_BATCH = 32
"""States per mapped diagnostics call when a run's rows are completed (``rows.complete``)."""
THETA_SERIES = 1e-6
"""Below this theta_d^2, cos(theta_d) is its Taylor series (regular derivative at theta_d = 0)."""
TANNER_LINEAR_BELOW = 1e-6
"""Below this theta_d^2 (theta_d < 1e-3 rad) Tanner's theta_d^3 = k dZm/dT is continued linearly in theta_d^2
(C1). theta_d^3 has a vanishing derivative at 0, so Newton's method for a meniscus coming to rest converged
only linearly; the continuation changes cos(theta_d), hence the Laplace pressure, by less than 5e-7."""
RECEDING_WIDTH = 1e-7
"""cos(theta_d) uses theta_d^2 = w log(1 + exp(s / w)) with this w (s the unknown theta_sq): 0 for a receding
meniscus (s < 0, theta_d = 0), s once s >> w, and smooth between. At rest s swings about 0 with the meniscus
speed; an abrupt switch there made Newton cycle (the Laplace residual flipped sign at every iteration)."""


def _row_order(N, regime):
    """Row groups and their banded order: each row is anchored at the node around which it couples."""
    groups = [("moment0", 1, [0.0]), ("tip", 1, [0.0])]
    for name in ("plate_V", "plate_M", "plate_T", "plate_H"):
        groups.append((name, N, np.arange(N) + 0.5))
    groups += [("pressure0", 1, [1.0]), ("mass", N, np.arange(1, N + 1)), ("match_H", 1, [float(N)]),
               ("match_slope", 1, [float(N)])]
    anchors = np.concatenate([np.asarray(a, dtype=float) for _, _, a in groups])
    order = np.argsort(anchors, kind="stable")
    position = np.empty_like(order)
    position[order] = np.arange(order.size)
    rows, start = {}, 0
    for name, size, _ in groups:
        rows[name] = position[start:start + size]
        start += size
    border = ["laplace", "tanner"] + (["slope0"] if regime == "III" else [])
    for i, name in enumerate(border):
        rows[name] = np.array([start + i])
    return [name for name, _, _ in groups] + border, rows, np.concatenate([order, start + np.arange(len(border))])


def _plate_rows(H, sl, M, V, q, h):
    """The plate equation ``H'''' = q`` integrated exactly over each cell for a load linear in the cell: the
    jumps of V, M, slope and H from one node to the next."""
    qa, qb = q[:-1], q[1:]
    Va, Ma, sa = V[:-1], M[:-1], sl[:-1]
    h2 = h * h
    return {"plate_V": V[1:] - Va - h * (qa + qb) / 2,
            "plate_M": M[1:] - Ma - h * Va - h2 * (qa / 3 + qb / 6),
            "plate_T": sl[1:] - sa - h * Ma - h2 * (Va / 2 + h * (qa / 8 + qb / 24)),
            "plate_H": H[1:] - H[:-1] - h * sa - h2 * (Ma / 2 + h * (Va / 6 + h * (qa / 30 + qb / 120)))}


def _contact_line_rows(P_m, H_m, E, k, theta_sq, zmdot):
    """The Laplace condition at the meniscus and Tanner's law, for theta_d^2 = ``theta_sq``."""
    # a receding meniscus (theta_sq < 0) has theta_d = 0; the switch is smoothed over RECEDING_WIDTH
    x = theta_sq / RECEDING_WIDTH
    advancing = ca.if_else(x > 40, theta_sq, ca.if_else(x < -40, 0.0, RECEDING_WIDTH * ca.log1p(ca.exp(x))))
    cos_theta = ca.if_else(advancing < THETA_SERIES, 1 - advancing / 2 + advancing**2 / 24,
                           ca.cos(ca.sqrt(advancing)))
    laplace = P_m + E * cos_theta / H_m
    phi = ca.if_else(theta_sq >= TANNER_LINEAR_BELOW, theta_sq**1.5,
                     TANNER_LINEAR_BELOW**1.5 + 1.5 * TANNER_LINEAR_BELOW**0.5 * (theta_sq - TANNER_LINEAR_BELOW))
    return laplace, ca.if_else(k > 0, phi - k * zmdot, theta_sq)


def _mass_rows(lay: StateLayout, H, P, h, E, Bo, gdot, sealed):
    """The mass balance of each cell on the moving grid, and the flux from the bath into the wet region."""
    N = lay.N
    zmdot = gdot[N]
    zcdot = gdot[N + 1] if lay.izc is not None else 0.0
    S_face = 0.5 * (lay.S[:-1] + lay.S[1:])
    Ha, Hb = H[:-1], H[1:]
    mobility = 2.0 * Ha**2 * Hb**2 / (Ha + Hb)
    face_speed = zcdot + S_face * (zmdot - zcdot)
    F = -mobility * ((P[1:] - P[:-1]) / h + E * Bo) - face_speed * 0.5 * (Ha + Hb)
    # the half cell at the tip belongs to cell 1, so its lower face is the end of the wet region itself: the
    # flux from the bath through the neck (at rest: the tips do not move) while open, none once sealed
    tip_flux = 0.0 if sealed else -mobility[0] * ((P[1] - P[0]) / h[0] + E * Bo)
    # cell i = 1..N: dg/dT + F(above) - F(below); the face above cell N is the meniscus (F = 0)
    return gdot[:N] + ca.vertcat(F[1:], 0.0) - ca.vertcat(tip_flux, F[1:]), tip_flux


def _equations(lay: StateLayout, with_film: bool, y, gdot, p):
    """Residual groups (name -> column expression), the conserved quantities g, and diagnostics.

    ``p = [E, B, k, delta, amplitude]``. Works on CasADi SX symbols.
    """
    N, n = lay.N, lay.n_nodes
    regime = lay.regime
    sealed = regime in ("II", "III")
    E, Bo, k, delta, amp = (p[i] for i in range(5))
    nodes = ca.reshape(y[: lay.izm], N_FIELDS, n).T
    H, sl, M, V, P = (nodes[:, i] for i in range(N_FIELDS))
    zm = y[lay.izm]
    zc = y[lay.izc] if lay.izc is not None else 0.0
    dS = lay.dS
    weights = np.zeros(n)
    weights[:-1] += 0.5 * dS
    weights[1:] += 0.5 * dS
    L = zm - zc
    h = L * dS
    r = dS[0] / dS[1]
    tip_pressure = P[1] - r * (P[2] - P[1])
    P_load = ca.vertcat(tip_pressure, P[1:])
    q = P_load + disjoining_pressure(H, delta, amp) if with_film else P_load
    R = _plate_rows(H, sl, M, V, q, h)
    R["moment0"] = M[0]
    R["tip"] = V[0] if regime == "I" else H[0]
    R["pressure0"] = P[0] - tip_pressure if sealed else P[0]
    Lc = 1.0 - zm
    R["match_H"] = H[N] - 1.0 - V[N] * Lc**3 / 3 - M[N] * Lc**2 / 2
    R["match_slope"] = sl[N] + V[N] * Lc**2 / 2 + M[N] * Lc
    R["laplace"], R["tanner"] = _contact_line_rows(P[N], H[N], E, k, y[lay.itheta], gdot[N])
    if regime == "III":
        R["slope0"] = sl[0]
    R["mass"], tip_flux = _mass_rows(lay, H, P, h, E, Bo, gdot, sealed)
    content = L * weights[1:] * H[1:]
    content[0] += L * dS[0] * (3.0 * H[0] + H[1]) / 8.0
    g = ca.vertcat(content, zm, *([zc] if lay.izc is not None else []))
    diagnostics = ca.vertcat(tip_flux, ca.sum1(content), L * ca.dot(weights, H),
                             L * ca.dot(weights, disjoining_pressure(H, delta, amp)) if with_film else 0.0)
    return R, g, diagnostics


class _Buffered:
    """A CasADi function called through its buffer interface on preallocated numpy arrays."""

    def __init__(self, fn: ca.Function):
        self._buffer, self._trigger = fn.buffer()
        self.inputs = [np.zeros(fn.nnz_in(i)) for i in range(fn.n_in())]
        self.outputs = [np.zeros(fn.nnz_out(i)) for i in range(fn.n_out())]
        for i, a in enumerate(self.inputs):
            self._buffer.set_arg(i, memoryview(a))
        for i, a in enumerate(self.outputs):
            self._buffer.set_res(i, memoryview(a))

    def __call__(self, *args):
        for dest, src in zip(self.inputs, args):
            dest[:] = src
        self._trigger()
        return [o.copy() for o in self.outputs]


class _Compiled:
    """The CasADi functions of one (regime, node count, contact model) and their state layout (shared by
    every problem of that key). The functions named in ``generated`` (or all, ``codegen.ALL``) are compiled
    generated C (``elastocap.dynamics.codegen``) where a compiler is found; the others, and all by default,
    go through CasADi's interpreter."""

    def __init__(self, regime, n_nodes, with_film, generated=()):
        self.layout = lay = StateLayout(n_nodes, regime)
        y = ca.SX.sym("y", lay.size)
        m = lay.N + (2 if regime == "III" else 1)
        gdot = ca.SX.sym("gdot", m)
        p = ca.SX.sym("p", 5)
        R, g, diagnostics = _equations(lay, with_film, y, gdot, p)
        self.names, self.rows, order = _row_order(lay.N, regime)
        R_natural = ca.vertcat(*[R[name] for name in self.names])
        R_banded = R_natural[order.tolist()]
        A = ca.jacobian(R_banded, y)
        Rg = ca.jacobian(R_banded, gdot)
        Bm = ca.mtimes(Rg, ca.jacobian(g, y))
        union = A.sparsity() + Bm.sparsity()
        A, Bm = ca.project(A, union), ca.project(Bm, union)
        rows, cols = union.get_triplet()
        self.pattern = Pattern(rows, cols, (lay.size, lay.size))
        rg_rows, rg_cols = Rg.sparsity().get_triplet()
        self.gdot_pattern = Pattern(rg_rows, rg_cols, (lay.size, m))
        ghist, a0 = ca.SX.sym("ghist", m), ca.SX.sym("a0")
        functions = {
            "residual": ca.Function("residual", [y, gdot, p], [R_banded]),
            "linearise": ca.Function("linearise", [y, gdot, p], [A, Bm, Rg]),
            "g": ca.Function("g", [y], [g]),
            # the residual with gdot = a0 g(y) + ghist formed inside: one call per Newton iteration
            "bdf_residual": ca.Function("bdf_residual", [y, ghist, a0, p],
                                        [ca.substitute(R_banded, gdot, a0 * g + ghist), g]),
            "diagnostics": ca.Function("diagnostics", [y, gdot, p], [diagnostics]),
        }
        chosen = {name: fn for name, fn in functions.items() if generated == codegen.ALL or name in generated}
        self.generated = ()
        self.newton = None
        if chosen:
            key = f"elastocap_{regime}_{n_nodes}_{'film' if with_film else 'sharp'}_"
            native = codegen.compile_functions(chosen, key)
            if native is not None:
                self.newton = native.pop("newton", None)
                functions, self.generated = {**functions, **native}, tuple(native)
        for name, fn in functions.items():
            setattr(self, name, _Buffered(fn))
        self._diagnostics = functions["diagnostics"]
        self.m = m

    @functools.cached_property
    def diagnostics_batch(self):
        """``diagnostics`` of ``DIAGNOSTICS_BATCH`` states at once (CasADi's serial map: each column evaluated as
        one call would)."""
        return _Buffered(self._diagnostics.map(DIAGNOSTICS_BATCH, "serial"))


def compiled(regime: str, n_nodes: int, with_film: bool) -> _Compiled:
    return _cached(regime, n_nodes, with_film, codegen.generated())


@functools.lru_cache(maxsize=16)
def _cached(regime, n_nodes, with_film, generated) -> _Compiled:
    return _Compiled(regime, n_nodes, with_film, generated)


class ElastocapillaryProblem:
    """Residual, conserved quantities and Newton matrix of one regime (module docstring).

    ``film`` is the ``contact_model.FilmParameters`` of the film model (regime-I end conditions only) or None.
    """

    zc_slack = ZC_SLACK

    def __init__(self, E, B, k=0.0, n_nodes=81, regime="I", film: FilmParameters | None = None):
        if film is not None and regime != "I":
            raise ValueError("the film model uses the regime-I end conditions only")
        self.E, self.B, self.k = float(E), float(B), float(k)
        self.G = self.E * self.B
        self._fn = compiled(regime, int(n_nodes), film is not None)
        self.layout = lay = self._fn.layout
        self.regime = regime
        self.film = film
        self.sealed = regime in ("II", "III")
        self.N = lay.N
        self.S, self.dS = lay.S, lay.dS
        self.weights = np.zeros(lay.n_nodes)
        self.weights[:-1] += 0.5 * self.dS
        self.weights[1:] += 0.5 * self.dS
        self.rows = self._fn.rows
        self.m = self._fn.m
        self.ig_zm = self.N
        self.ig_zc = self.N + 1 if regime == "III" else None
        self.pattern = self._fn.pattern
        self.n_rows = lay.size
        self.banded = BorderedBandedLayout(self.pattern, len(lay.globals))
        self._row_group = self.pattern.rows * N_GROUPS + lay.kinds()[self.pattern.cols]
        delta, amp = (film.delta, film.amplitude) if film is not None else (0.0, 0.0)
        self.p = np.array([self.E, self.B, self.k, delta, amp])
        self.n_groups = N_GROUPS
        self.iterations = NativeNewton(self._fn.newton, self) if self._fn.newton is not None else None

    def unpack(self, y):
        return self.layout.unpack(y)

    # ---- the stepper's contract ---------------------------------------------------------------------
    def g(self, t, y):
        """Conserved quantities: the cell contents (cells 1..N), Zm and (III) Zc."""
        return self._fn.g(y)[0]

    def residual(self, t, y, gdot):
        return self._fn.residual(y, gdot, self.p)[0]

    def bdf_residual(self, t, y, a0, ghist):
        """(R(t, y, a0 g(y) + ghist), g(y)) in one evaluation."""
        return self._fn.bdf_residual(y, ghist, a0, self.p)

    def linearise(self, t, y, gdot):
        """(dR/dy, dR/dgdot dg/dy) as values on ``self.pattern``; magnitudes are kept for ``row_scale``."""
        A, Bm, Rg = self._fn.linearise(y, gdot, self.p)
        self._abs_A_by_group = np.bincount(self._row_group, weights=np.abs(A),
                                           minlength=self.n_rows * N_GROUPS).reshape(self.n_rows, N_GROUPS)
        self._abs_Rg = np.abs(Rg)
        self._magnitudes = (np.ascontiguousarray(self._abs_A_by_group), self._abs_Rg)
        return A, Bm

    def linearisation_magnitudes(self):
        """(sum of |dR/dy| by row and unknown group, |dR/dgdot| on ``gdot_pattern_entries``) of the last
        linearisation, as ``row_scale`` uses them (the same arrays until the next linearisation)."""
        return self._magnitudes

    def gdot_pattern_entries(self):
        """(rows, cols) of the entries of dR/dgdot."""
        return self._fn.gdot_pattern.rows, self._fn.gdot_pattern.cols

    def row_scale(self, y, gterms):
        """Per row, the sum of the magnitudes of its terms at the last linearisation: sum_j |dR/dy_j| times the
        size of unknown j (the largest |value| of its field over the nodes; |Zm| for Zm and Zc; 1 for theta_d^2),
        plus sum_g |dR/dgdot_g| times the size of the BDF terms of g (``gterms``). Residuals are judged
        against this."""
        rows, cols = self._fn.gdot_pattern.rows, self._fn.gdot_pattern.cols
        return (self._abs_A_by_group @ self._group_scale(y)
                + np.bincount(rows, weights=self._abs_Rg * gterms[cols], minlength=self.n_rows))

    def _group_scale(self, y):
        lay = self.layout
        out = np.ones(N_GROUPS)
        out[:N_FIELDS] = np.abs(y[: lay.izm].reshape(lay.n_nodes, N_FIELDS)).max(axis=0)
        out[KINDS.index("zm")] = out[KINDS.index("zc")] = abs(y[lay.izm])
        return out

    def factorise(self, values):
        """LU of the Newton matrix with ``values`` on ``self.pattern`` (banded with a border of globals)."""
        if self.regime == "III":
            return BorderedBandedLU(self.banded, values, refine_with=self.pattern)
        if self.iterations is not None:
            return self.iterations.factorise(values)
        return BorderedBandedLU(self.banded, values)

    def admissible(self, t, y) -> bool:
        """False rejects a Newton iterate: non-finite, Zm outside (Zc, 1), or a gap the mobility cannot take."""
        lay = self.layout
        zm = y[lay.izm]
        zc = y[lay.izc] if lay.izc is not None else 0.0
        if not (zc < zm < 1.0) or zc < -self.zc_slack:
            return False
        H = y[lay.field("H")]
        if self.film is not None:
            return bool(H.min() > 0)
        return bool((H[:-1] + H[1:]).min() > 0)

    # ---- diagnostics --------------------------------------------------------------------------------
    def diagnostics(self, y, gdot):
        """(inflow through the face above the tip node relative to the moving face (0 if sealed), the content
        the scheme conserves, the trapezoidal volume, the film's total disjoining force)."""
        return self._fn.diagnostics(y, np.zeros(self.m) if gdot is None else gdot, self.p)[0]

    def diagnostics_many(self, Y, gdots):
        """``diagnostics`` of the states in the rows of ``Y`` (with the rows of ``gdots``), as rows of an array."""
        n = len(Y)
        out = np.empty((n, 4))
        batch = DIAGNOSTICS_BATCH
        p = np.tile(self.p, batch)
        for start in range(0, n, batch):
            y, g = Y[start:start + batch], gdots[start:start + batch]
            size = len(y)
            if size < batch:
                y = np.concatenate([y, np.repeat(y[-1:], batch - size, axis=0)])
                g = np.concatenate([g, np.repeat(g[-1:], batch - size, axis=0)])
            out[start:start + size] = self._fn.diagnostics_batch(y.ravel(), g.ravel(), p)[0].reshape(batch, 4)[:size]
        return out

    def content(self, y) -> float:
        return float(self.diagnostics(y, None)[1])

    def volume(self, y) -> float:
        return float(self.diagnostics(y, None)[2])

    # ---- quasi-static plate for a given pressure (initial states) --------------------------------------
    def plate_state(self, zm, P, zc=0.0, theta_sq=0.0):
        """Solve the plate rows (and end and matching conditions) for H, slope, moment, shear given P.

        One Newton step is exact for the sharp model, whose plate is linear; the film needs a few.
        """
        lay = self.layout
        y = lay.empty()
        y[lay.field("H")] = 1.0
        y[lay.izm] = zm
        if lay.izc is not None:
            y[lay.izc] = zc
        y[lay.itheta] = theta_sq
        y[lay.field("pressure")] = P
        plate_rows = np.sort(np.concatenate([self.rows[n] for n in ("moment0", "tip", "plate_V", "plate_M",
                                                                    "plate_T", "plate_H", "match_H",
                                                                    "match_slope")]))
        plate_cols = np.sort(np.concatenate([np.arange(lay.izm)[lay.field(n)]
                                             for n in ("H", "slope", "moment", "shear")]))
        gdot = np.zeros(self.m)
        entries = np.nonzero(self.pattern.dense(np.ones(self.pattern.size), plate_rows, plate_cols))
        for _ in range(1 if self.film is None else 50):
            R = self.residual(0.0, y, gdot)[plate_rows]
            A, _ = self.linearise(0.0, y, gdot)
            J = self.pattern.dense(A, plate_rows, plate_cols)
            x = (self.iterations.solve_banded(J, -R, entries) if self.iterations is not None
                 else solve_banded_dense(J, -R, entries))
            y[plate_cols] += x
            if np.max(np.abs(x)) < 1e-14:
                break
        return y

    def dry_profile(self, y, Z):
        """The clamped cubic on Zm <= Z <= 1 continuing the wet solution (H, H', H'', H''' continuous)."""
        u = self.unpack(y)
        d = np.asarray(Z) - u.zm
        return u.H[-1] + u.slope[-1] * d + u.moment[-1] * d**2 / 2 + u.shear[-1] * d**3 / 6


def solve_banded_dense(J, rhs, entries=None):
    """x with J x = rhs for a square J whose nonzeros lie in a narrow band (the plate block in the rows' banded
    order): LAPACK's banded LU (``scipy.linalg.solve_banded``), unblocked at this bandwidth, so no BLAS threads
    contend with the other jobs (docs/decisions/measured-choices.md); ``entries`` as ``linalg.band_storage``'s."""
    from scipy.linalg import solve_banded

    ab, kl, ku = band_storage(J, entries=entries)
    return solve_banded((kl, ku), ab, rhs)


def early_state(problem: ElastocapillaryProblem, zm0):
    """Consistent start at Zm = zm0 (paper eq. 4.1 generalised to the discrete plate and to Tanner's law): linear
    pressure, static plate, Laplace + Tanner with the kinematic speed."""
    E, k, G = problem.E, problem.k, problem.G
    lay = problem.layout
    iH_N = lay.index(lay.N, "H")
    y0 = problem.plate_state(zm0, np.zeros(lay.n_nodes))
    y1 = problem.plate_state(zm0, problem.S)
    HN0, HN1 = y0[iH_N], y1[iH_N] - y0[iH_N]

    def lam_of(th):
        """Pressure gradient lam with lam H(Zm) = -E cos(th), H(Zm) = HN0 + lam HN1 (the root near -E cos/HN0)."""
        c = E * math.cos(th)
        if HN1 == 0.0:
            return -c / HN0
        return -2.0 * c / (HN0 + math.sqrt(HN0 * HN0 - 4.0 * HN1 * c))

    def speed_of(th):
        lam = lam_of(th)
        return -(HN0 + lam * HN1) ** 2 * (lam / zm0 + G)

    if k > 0 and speed_of(0.0) > 0:
        th = bracketed_root(lambda theta: theta**3 - k * speed_of(theta), 0.0, math.pi / 2, xtol=1e-15)
    else:
        th = 0.0
    return problem.plate_state(zm0, lam_of(th) * problem.S, theta_sq=th * th)
