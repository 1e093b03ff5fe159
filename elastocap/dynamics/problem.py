"""Discretised dynamic free-boundary problem (model.md section 3; paper eqs 3.9-3.10 and Table 1).

Formulation (chosen for conditioning; see the module notes in simulate.py):

* the wet region ``Zc <= Z <= Zm`` is mapped to ``0 <= S <= 1`` (``Zc = 0`` outside regime III) and cut into
  ``N`` equal intervals; at every node the unknowns are the gap ``H``, its slope ``H_Z``, the moment ``H_ZZ``,
  the shear ``H_ZZZ`` and the liquid pressure ``P``;
* the plate ``H_ZZZZ = q`` (``q = P`` in the sharp model, ``q = P + Pi(H)`` with the film) is integrated
  exactly across each interval for a load linear between the nodes: four Taylor rows per interval, banded,
  with O(1) coefficients. Nothing of order ``1/dZ^4`` appears, which is what made the ghost-point version
  singular to working precision at small ``Zm``;
* the dry part ``Zm < Z <= 1`` (``H_ZZZZ = 0``, ``H(1) = 1``, ``H_Z(1) = 0``) is eliminated exactly: the two
  matching conditions of Table 1 close the plate;
* mass ``H_T + Q_Z = 0`` with ``Q = -H^3 (P_Z + E B)`` is discretised by vertex-centred finite volumes on the
  moving grid (arbitrary Lagrangian-Eulerian form): the content ``c_i = (Zm - Zc) w_i H_i`` of cell ``i``
  obeys ``dc_i/dT + F_{i+1/2} - F_{i-1/2} = 0`` with ``F = Q - (dZ_face/dT) H``. The face at the meniscus
  carries ``F = Q - H dZm/dT = 0`` (the kinematic condition, paper eq. 3.9), so the last half cell is the
  meniscus equation and the scheme conserves ``sum c_i`` exactly up to the flux through ``Z = Zc``;
* ``P(Zc) = 0`` (bath), Laplace ``P(Zm) = -E cos(theta_d) / H(Zm)``, and Tanner ``theta_d^3 = k dZm/dT``
  written for ``s = theta_d^2`` (the Jacobian stays regular as ``theta_d -> 0``; ``s < 0`` stands for a
  receding meniscus, for which ``theta_d = 0``);
* lower end: ``H_ZZ = 0`` and ``H_ZZZ = 0`` (I, and the film model), ``H = 0`` (II: the flux through the
  touching tips is zero, the channel is sealed), ``H = H_Z = H_ZZ = 0`` at the free point ``Zc`` (III).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from elastocap.model import disjoining_pressure
from elastocap.dynamics.stepper import DAEProblem

NODE_FIELDS = ("H", "th", "M", "V", "P")
IH, ITH, IM, IV, IP = range(5)


def contact_angle_cos(s):
    """cos(theta_d) with s = theta_d^2 (s < 0: receding, theta_d = 0) and its derivative in s."""
    if s > 0:
        r = np.sqrt(s)
        return float(np.cos(r)), float(-np.sin(r) / (2 * r))
    return 1.0, -0.5 if s == 0 else 0.0


def tanner_phi(s):
    """phi(s) = theta_d^3 = s^(3/2) (s >= 0), continued by s for s < 0, and its derivative."""
    if s >= 0:
        return float(s**1.5), float(1.5 * np.sqrt(s))
    return float(s), 1.0


def disjoining_derivative(H, delta, amplitude, n=9, m=3):
    r = delta / H
    return amplitude * (-n * r**n + m * r**m) / H


class _CSRPattern:
    """The fixed sparsity of a Jacobian: entries (rows, cols) with repeats, summed into CSR data by bincount."""

    def __init__(self, rows, cols, shape):
        linear = rows.astype(np.int64) * shape[1] + cols
        unique, self.inverse = np.unique(linear, return_inverse=True)
        self.indices = (unique % shape[1]).astype(np.int32)
        self.indptr = np.searchsorted(unique // shape[1], np.arange(shape[0] + 1)).astype(np.int32)
        self.shape = shape
        self.nnz = unique.size

    def matrix(self, values):
        data = np.bincount(self.inverse, weights=values, minlength=self.nnz)
        return sp.csr_matrix((data, self.indices, self.indptr), shape=self.shape)


class ElastocapillaryProblem(DAEProblem):
    """Residual and Jacobian of the semi-discrete problem for one regime (see module docstring)."""

    def __init__(self, E, B, k=0.0, n_intervals=100, regime="I", film=None):
        if regime not in ("I", "II", "III"):
            raise ValueError(f"unknown regime {regime!r}")
        if film is not None and regime != "I":
            raise ValueError("the film model uses the regime-I end conditions only")
        self.E, self.B, self.k = float(E), float(B), float(k)
        self.G = self.E * self.B
        self.N = int(n_intervals)
        self.regime = regime
        self.film = film  # (delta, amplitude) or None
        self.n_nodes = self.N + 1
        self.izm = 5 * self.n_nodes
        self.isq = self.izm + 1
        self.izc = self.izm + 2 if regime == "III" else None
        self.nvar = self.izm + (3 if regime == "III" else 2)
        N = self.N
        self.weights = np.full(self.n_nodes, 1.0 / N)
        self.weights[0] = self.weights[-1] = 0.5 / N
        self.m = N + (2 if regime == "III" else 1)
        self.S = np.linspace(0.0, 1.0, self.n_nodes)
        self.sealed = regime in ("II", "III")
        self._pattern = None

    # ---- layout helpers -------------------------------------------------------------------------
    def col(self, node, field):
        return 5 * np.asarray(node) + field

    def unpack(self, y):
        nodes = y[: self.izm].reshape(self.n_nodes, 5)
        zm = y[self.izm]
        zc = y[self.izc] if self.izc is not None else 0.0
        s = y[self.isq]
        return {"H": nodes[:, IH], "th": nodes[:, ITH], "M": nodes[:, IM], "V": nodes[:, IV],
                "P": nodes[:, IP], "zm": zm, "zc": zc, "s": s,
                "theta_d": float(np.sqrt(max(s, 0.0))), "Z": zc + (zm - zc) * self.S}

    def load(self, H, P):
        if self.film is None:
            return P, np.zeros_like(P)
        delta, amp = self.film
        return P + disjoining_pressure(H, delta, amp), disjoining_derivative(H, delta, amp)

    # ---- conserved quantities ---------------------------------------------------------------------
    def g(self, t, y):
        u = self.unpack(y)
        L = u["zm"] - u["zc"]
        out = np.empty(self.m)
        out[: self.N] = L * self.weights[1:] * u["H"][1:]
        out[self.N] = u["zm"]
        if self.izc is not None:
            out[self.N + 1] = u["zc"]
        return out

    def g_jacobian(self, t, y):
        u = self.unpack(y)
        L = u["zm"] - u["zc"]
        N = self.N
        i = np.arange(1, N + 1)
        rows = [i - 1, i - 1, [N]]
        cols = [self.col(i, IH), np.full(N, self.izm), [self.izm]]
        vals = [L * self.weights[1:], self.weights[1:] * u["H"][1:], [1.0]]
        if self.izc is not None:
            rows += [i - 1, [N + 1]]
            cols += [np.full(N, self.izc), [self.izc]]
            vals += [-self.weights[1:] * u["H"][1:], [1.0]]
        return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                             shape=(self.m, self.nvar))

    def volume(self, y):
        """Trapezoidal integral of H over the wet part (the discrete conserved volume incl. the tip cell)."""
        u = self.unpack(y)
        return float((u["zm"] - u["zc"]) * np.dot(self.weights, u["H"]))

    def unknown_scale(self, y):
        """Per-field maxima over the nodes (H, H_Z, H_ZZ, H_ZZZ, P), |Zm| for Zm and Zc, 1 for theta_d^2."""
        nodes = np.abs(y[: self.izm].reshape(self.n_nodes, 5))
        out = np.empty_like(y)
        out[: self.izm] = np.broadcast_to(nodes.max(axis=0), nodes.shape).ravel()
        out[self.izm] = abs(y[self.izm])
        if self.izc is not None:
            out[self.izc] = abs(y[self.izm])
        out[self.isq] = 1.0
        return out

    def cell_content(self, y):
        """Sum of the conserved cell contents (cells 1..N): d/dT of it equals ``first_face_flux``."""
        return float(np.sum(self.g(0.0, y)[: self.N]))

    def first_face_flux(self, y, zmdot, zcdot=0.0):
        """ALE flux into cell 1 through the face S = 1/(2N): -H^3 (P_Z + E B) - (dZ_face/dT) H (0 if sealed)."""
        if self.sealed:
            return 0.0
        u = self.unpack(y)
        H, P = u["H"], u["P"]
        h = (u["zm"] - u["zc"]) / self.N
        Hf = 0.5 * (H[0] + H[1])
        Sf = 0.5 / self.N
        return float(-Hf**3 * ((P[1] - P[0]) / h + self.G) - (zcdot + Sf * (zmdot - zcdot)) * Hf)

    # ---- residual and Jacobian ------------------------------------------------------------------
    def residual(self, t, y, gdot):
        return self._assemble(y, gdot, jac=False)

    def jacobians(self, t, y, gdot):
        return self._assemble(y, gdot, jac=True)

    def admissible(self, t, y):
        u = self.unpack(y)
        H = u["H"]
        if not (u["zc"] < u["zm"] < 1.0) or not np.all(np.isfinite(y)):
            return False
        if self.film is not None:
            return bool(np.all(H > 0))
        # sharp model: a gap closing above the lower end is the event "interior_contact", located on
        # accepted steps, so a non-positive H there must not be rejected here
        return True

    def _assemble(self, y, gdot, jac):
        N, n = self.N, self.n_nodes
        u = self.unpack(y)
        H, th, M, V, P = u["H"], u["th"], u["M"], u["V"], u["P"]
        zm, zc, s = u["zm"], u["zc"], u["s"]
        L = zm - zc
        h = L / N
        q, dqdH = self.load(H, P)
        R = np.zeros(self.nvar)
        rows, cols, vals = [], [], []
        rg_rows, rg_cols, rg_vals = [], [], []

        pattern = self._pattern
        sizes = pattern["sizes"] if pattern is not None else []

        def add(r, c, v):
            if pattern is None:
                r = np.atleast_1d(r)
                rows.append(np.broadcast_to(r, np.broadcast(r, np.atleast_1d(c)).shape).ravel())
                cols.append(np.broadcast_to(np.atleast_1d(c), rows[-1].shape).ravel())
                sizes.append(rows[-1].size)
            n = sizes[len(vals)]
            v = np.asarray(v, dtype=float).ravel()
            vals.append(v if v.size == n else np.full(n, v[0]))

        i0 = np.arange(N)
        i1 = i0 + 1
        q0, q1 = q[i0], q[i1]
        rV = 4 * i0
        rM, rT, rH = rV + 1, rV + 2, rV + 3
        R[rV] = V[i1] - V[i0] - h * (q0 + q1) / 2
        R[rM] = M[i1] - M[i0] - h * V[i0] - h**2 * (q0 / 3 + q1 / 6)
        R[rT] = th[i1] - th[i0] - h * M[i0] - h**2 * V[i0] / 2 - h**3 * (q0 / 8 + q1 / 24)
        R[rH] = (H[i1] - H[i0] - h * th[i0] - h**2 * M[i0] / 2 - h**3 * V[i0] / 6
                 - h**4 * (q0 / 30 + q1 / 120))
        if jac:
            dh_zm, dh_zc = 1.0 / N, -1.0 / N
            # load coefficients (c0 for q_i, c1 for q_{i+1}) of each row
            for r, c0, c1 in ((rV, h / 2, h / 2), (rM, h**2 / 3, h**2 / 6), (rT, h**3 / 8, h**3 / 24),
                              (rH, h**4 / 30, h**4 / 120)):
                add(r, self.col(i0, IP), -c0)
                add(r, self.col(i1, IP), -c1)
                if self.film is not None:
                    add(r, self.col(i0, IH), -c0 * dqdH[i0])
                    add(r, self.col(i1, IH), -c1 * dqdH[i1])
            add(rV, self.col(i1, IV), 1.0)
            add(rV, self.col(i0, IV), -1.0)
            add(rM, self.col(i1, IM), 1.0)
            add(rM, self.col(i0, IM), -1.0)
            add(rM, self.col(i0, IV), -h)
            add(rT, self.col(i1, ITH), 1.0)
            add(rT, self.col(i0, ITH), -1.0)
            add(rT, self.col(i0, IM), -h)
            add(rT, self.col(i0, IV), -h**2 / 2)
            add(rH, self.col(i1, IH), 1.0)
            add(rH, self.col(i0, IH), -1.0)
            add(rH, self.col(i0, ITH), -h)
            add(rH, self.col(i0, IM), -h**2 / 2)
            add(rH, self.col(i0, IV), -h**3 / 6)
            dV = -(q0 + q1) / 2
            dM = -V[i0] - 2 * h * (q0 / 3 + q1 / 6)
            dT = -M[i0] - h * V[i0] - 3 * h**2 * (q0 / 8 + q1 / 24)
            dH = -th[i0] - h * M[i0] - h**2 * V[i0] / 2 - 4 * h**3 * (q0 / 30 + q1 / 120)
            for r, d in ((rV, dV), (rM, dM), (rT, dT), (rH, dH)):
                add(r, self.izm, d * dh_zm)
                if self.izc is not None:
                    add(r, self.izc, d * dh_zc)

        r = 4 * N
        # lower end: zero moment
        R[r] = M[0]
        if jac:
            add(r, self.col(0, IM), 1.0)
        r += 1
        if self.regime == "I":
            R[r] = V[0]
            if jac:
                add(r, self.col(0, IV), 1.0)
        else:
            R[r] = H[0]
            if jac:
                add(r, self.col(0, IH), 1.0)
        r += 1
        # dry region eliminated: Table 1 matching conditions
        Lc = 1.0 - zm
        R[r] = H[N] - 1.0 - V[N] * Lc**3 / 3 - M[N] * Lc**2 / 2
        R[r + 1] = th[N] + V[N] * Lc**2 / 2 + M[N] * Lc
        if jac:
            add(r, self.col(N, IH), 1.0)
            add(r, self.col(N, IV), -Lc**3 / 3)
            add(r, self.col(N, IM), -Lc**2 / 2)
            add(r, self.izm, V[N] * Lc**2 + M[N] * Lc)
            add(r + 1, self.col(N, ITH), 1.0)
            add(r + 1, self.col(N, IV), Lc**2 / 2)
            add(r + 1, self.col(N, IM), Lc)
            add(r + 1, self.izm, -V[N] * Lc - M[N])
        r += 2
        # bath pressure at the lower end of the wet region
        R[r] = P[0]
        if jac:
            add(r, self.col(0, IP), 1.0)
        r += 1
        # Laplace at the meniscus
        c, dc = contact_angle_cos(s)
        R[r] = P[N] + self.E * c / H[N]
        if jac:
            add(r, self.col(N, IP), 1.0)
            add(r, self.col(N, IH), -self.E * c / H[N] ** 2)
            add(r, self.isq, self.E * dc / H[N])
        r += 1
        # Tanner
        zmdot = gdot[N]
        zcdot = gdot[N + 1] if self.izc is not None else 0.0
        if self.k > 0:
            phi, dphi = tanner_phi(s)
            R[r] = phi - self.k * zmdot
            if jac:
                add(r, self.isq, dphi)
                rg_rows.append([r]); rg_cols.append([N]); rg_vals.append([-self.k])
        else:
            R[r] = s
            if jac:
                add(r, self.isq, 1.0)
        r += 1
        # mass: vertex-centred finite volumes, ALE fluxes on faces j+1/2, j = 0..N-1
        j = np.arange(N)
        Hf = 0.5 * (H[j] + H[j + 1])
        dP = P[j + 1] - P[j]
        Sf = (j + 0.5) / N
        wdot = zcdot + Sf * (zmdot - zcdot)
        grad = dP / h + self.G
        F = -Hf**3 * grad - wdot * Hf
        live = np.ones(N)
        if self.sealed:
            live[0] = 0.0
        F = F * live
        rm = r + np.arange(N)  # row of cell i = 1..N  -> r + i - 1
        cell = np.arange(1, N + 1)
        R[rm] = gdot[cell - 1]
        R[rm[:-1]] += F[1:]            # right face of cell i is face i  (i < N)
        R[rm] -= F                      # left face of cell i is face i-1
        if jac:
            rg_rows.append(rm); rg_cols.append(cell - 1); rg_vals.append(np.ones(N))
            dF_dHf = (-3 * Hf**2 * grad - wdot) * live
            dF_dP = (-Hf**3 / h) * live
            dF_dh = (Hf**3 * dP / h**2) * live
            dF_dzmdot = -Sf * Hf * live
            dF_dzcdot = -(1 - Sf) * Hf * live
            for sign, rr, jj in ((1.0, rm[:-1], j[1:]), (-1.0, rm, j)):
                add(rr, self.col(jj, IH), sign * 0.5 * dF_dHf[jj])
                add(rr, self.col(jj + 1, IH), sign * 0.5 * dF_dHf[jj])
                add(rr, self.col(jj + 1, IP), sign * dF_dP[jj])
                add(rr, self.col(jj, IP), -sign * dF_dP[jj])
                add(rr, self.izm, sign * dF_dh[jj] / N)
                rg_rows.append(rr); rg_cols.append(np.full(rr.size, N)); rg_vals.append(sign * dF_dzmdot[jj])
                if self.izc is not None:
                    add(rr, self.izc, -sign * dF_dh[jj] / N)
                    rg_rows.append(rr); rg_cols.append(np.full(rr.size, N + 1))
                    rg_vals.append(sign * dF_dzcdot[jj])
        r += N
        if self.regime == "III":
            R[r] = th[0]
            if jac:
                add(r, self.col(0, ITH), 1.0)
            r += 1
        assert r == self.nvar
        if not jac:
            return R
        rg_data = np.concatenate([np.ravel(v) for v in rg_vals])
        if pattern is None:
            pattern = self._pattern = {
                "sizes": sizes,
                "Ry": _CSRPattern(np.concatenate(rows), np.concatenate(cols), (self.nvar, self.nvar)),
                "Rg": _CSRPattern(np.concatenate([np.ravel(v) for v in rg_rows]),
                                  np.concatenate([np.ravel(v) for v in rg_cols]), (self.nvar, self.m)),
            }
        return pattern["Ry"].matrix(np.concatenate(vals)), pattern["Rg"].matrix(rg_data)

    # ---- quasi-static plate for a given pressure (used for initial states) ---------------------------
    def plate_state(self, zm, P, zc=0.0, s=0.0):
        """Solve the plate rows for H_Z, H_ZZ, H_ZZZ given nodal pressures P and the meniscus.

        Newton from H = 1; one iteration is exact for the sharp model, whose plate is linear.
        """
        y = np.zeros(self.nvar)
        y[IH: self.izm: 5] = 1.0
        y[self.izm] = zm
        if self.izc is not None:
            y[self.izc] = zc
        y[self.isq] = s
        y[IP: self.izm: 5] = P
        plate_rows = np.arange(4 * self.N + 4)
        plate_cols = np.array([5 * i + f for i in range(self.n_nodes) for f in (IH, ITH, IM, IV)])
        gdot = np.zeros(self.m)
        for _ in range(1 if self.film is None else 30):
            R = self._assemble(y, gdot, jac=False)[plate_rows]
            Ry, _ = self._assemble(y, gdot, jac=True)
            A = Ry.tocsr()[plate_rows][:, plate_cols].tocsc()
            x = spla.spsolve(A, -R)
            y[plate_cols] += x
            if np.max(np.abs(x)) < 1e-15:
                break
        return y

    def dry_profile(self, y, Z):
        """The clamped cubic on Zm <= Z <= 1 continuing the wet solution (H, H', H'', H''' continuous)."""
        u = self.unpack(y)
        zm = u["zm"]
        Hm, tm, Mm, Vm = u["H"][-1], u["th"][-1], u["M"][-1], u["V"][-1]
        d = np.asarray(Z) - zm
        return Hm + tm * d + Mm * d**2 / 2 + Vm * d**3 / 6
