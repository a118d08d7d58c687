"""Control-loop path of the preload QP: the dual active-set method of Goldfarb & Idnani,
Math. Prog. 27 (1983), exact and finite, warm-started from the previous active set, ending with
one re-solve of the final KKT system (numpy + LAPACK dposv, no cvxpy; the formulation is in
:mod:`.formulation`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.linalg.lapack import dposv as _dposv

from .formulation import (
    INFEASIBLE,
    OPTIMAL,
    SINGULAR,
    PreloadQPConfig,
    PreloadQPData,
    PreloadQPResult,
    qp_result,
    singular_result,
    status_message,
)


@dataclass(frozen=True, eq=False, slots=True)
class ActiveSetSolution:
    """What one :meth:`_DualActiveSet.solve` returns.

    The solver is unit-free: it works in the units of its G, a, E, e, lo, hi;
    :class:`PreloadQPFast` passes the normalised problem of :class:`~.formulation.PreloadQPData`,
    so there every field is dimensionless.

    Parameters
    ----------
    x : numpy.ndarray
        (6,): the minimiser (in :class:`PreloadQPFast` the normalised preload x = l / L_s).
    lam : numpy.ndarray
        (m,): equality multipliers λ_E with stationarity G x + a = Eᵀλ_E + Σ u_j n_j
        (normalised objective per unit of the unit-norm row; the QP's y is −λ_E).
    u : numpy.ndarray
        (6,): bound multipliers, ≥ 0 on the active legs and 0 on the free ones (normalised
        objective per unit of x).
    sgn : numpy.ndarray
        (6,): +1 at the lower bound, −1 at the upper bound, 0 free (the working set, the next
        solve's warm start).
    iterations : int
        Working-set solves and dual steps taken (count).
    feasible : bool
        False when no point in the box meets E x = e.
    finished : bool
        False only if ``max_iter`` stopped the solve.
    """

    x: np.ndarray
    lam: np.ndarray
    u: np.ndarray
    sgn: np.ndarray
    iterations: int
    feasible: bool
    finished: bool


class _DualActiveSet:
    """min ½ xᵀGx + aᵀx s.t. E x = e, lo ≤ x ≤ hi (n = 6) by Goldfarb & Idnani (1983).

    Two shapes occur: G diagonal with equality rows (the QP) and G dense without (the
    least-violation QP). Bounds are the only inequalities, so a working set is a set of legs
    held at one of their bounds; every system is solved in reduced form on the free legs, an
    SPD system of size m (diagonal G) or |free| (dense G) by LAPACK dposv. Stationarity is kept
    as G x + a = Eᵀλ + Σ u_j n_j with n_j = ±e_j (+ lower, − upper) and u ≥ 0. Infeasible: a
    violated bound that no primal step can reach and no dual step can free (t1 = t2 = ∞)."""

    def __init__(self, max_iter: int = 60):
        self.max_iter = max_iter
        self._eye = np.eye(6)
        self._no_lam = np.zeros(0)

    def _point(self, x, act, sgn):
        """Minimiser with the active legs fixed at their bounds (x[act] already set): fills
        x[free] and returns (λ_E, per-leg gradient G x + a − Eᵀλ) or None when singular."""
        free = ~act
        a, E = self.a, self.E
        if self.dense:
            G = self.G
            Gf = G[free][:, free]
            if Gf.size:
                _, xf, info = _dposv(Gf, -a[free] - G[free][:, act] @ x[act])
                if info:
                    return None
                x[free] = xf
            return self._no_lam, G @ x + a
        w = self.d * free
        Ew = E * w
        _, lam, info = _dposv(Ew @ E.T, self.e - E @ (x * act) + Ew @ a)
        if info:
            return None
        ETl = E.T @ lam
        x[free] = (w * (ETl - a))[free]
        return lam, self.h * x + a - ETl

    def _direction(self, act, q, s_q):
        """Primal step z and dual steps (r_E, r per leg) for adding bound ±e_q: the solution of
        [G Cᵀ; C 0][z; r] = [s_q e_q; 0] in reduced form (z = 0 on the active legs)."""
        free = ~act
        z = np.zeros(6)
        n_q = s_q * self._eye[q]
        if self.dense:
            G = self.G
            _, zf, info = _dposv(G[free][:, free], n_q[free])
            z[free] = zf if not info else 0.0
            return z, self._no_lam, -(G @ z)
        E, d = self.E, self.d
        if int(free.sum()) <= E.shape[0]:  # working set spans R⁶: n_q is dependent
            rE = np.linalg.lstsq(E[:, free].T, n_q[free], rcond=None)[0]
            return z, rE, -(E.T @ rE)
        Ef, df = E[:, free], d[free]
        _, rE, info = _dposv((Ef * df) @ Ef.T, Ef @ (df * n_q[free]))
        if info:
            return z, np.zeros(E.shape[0]), np.zeros(6)
        z[free] = df * (n_q[free] - Ef.T @ rE)
        return z, rE, n_q - E.T @ rE

    def solve(self, G, a, E, e, lo, hi, warm: np.ndarray,
              tol: float = 1e-12) -> ActiveSetSolution:
        """The minimiser, multipliers and working set as an :class:`ActiveSetSolution`.
        ``G`` is the Hessian diagonal (6,) when E has rows, a dense (6, 6) SPD matrix when not;
        ``warm`` the sgn array of a previous working set."""
        self.dense = G.ndim == 2
        if self.dense:
            self.G = G
        else:
            self.h, self.d = G, 1.0 / G
        self.a, self.E, self.e = a, E, e
        sgn = warm.copy()
        act = sgn != 0.0
        x = np.where(sgn > 0, lo, hi)
        iters = 0
        while True:  # a valid start: the working-set minimiser with all multipliers ≥ 0
            iters += 1
            out = self._point(x, act, sgn)
            if out is None:
                if not act.any():  # E itself rank-deficient: cannot happen after the builder
                    return ActiveSetSolution(x, np.zeros(E.shape[0]), np.zeros(6), sgn,
                                             iters, False, True)
                act[:], sgn[:] = False, 0.0
                continue
            lam, grad = out
            u = np.where(act, sgn * grad, 0.0)
            if not (u < 0.0).any():
                break
            act &= u >= 0.0
            sgn[~act] = 0.0
        n_start, feasible, done = iters, True, False
        while iters < self.max_iter:
            s_lo, s_hi = x - lo, hi - x
            if iters == n_start and s_lo.min() >= -tol and s_hi.min() >= -tol:
                done = True  # the warm start is already optimal
                break
            s_lo[act] = np.inf
            s_hi[act] = np.inf
            q_lo, q_hi = int(s_lo.argmin()), int(s_hi.argmin())
            q, s_q, slack = (q_lo, 1.0, s_lo[q_lo]) if s_lo[q_lo] <= s_hi[q_hi] else \
                (q_hi, -1.0, s_hi[q_hi])
            if slack >= -tol:
                done = True
                break
            u_q = 0.0
            while iters < self.max_iter:
                iters += 1
                z, rE, r = self._direction(act, q, s_q)
                r = np.where(act, sgn * r, 0.0)
                zn = s_q * z[q]
                ratios = np.where(act & (r > 1e-14), u / np.where(r > 1e-14, r, 1.0), np.inf)
                k = int(ratios.argmin())
                t1 = float(ratios[k])
                t2 = -slack / zn if zn > 1e-12 else math.inf
                t = min(t1, t2)
                if t == math.inf:
                    feasible, done = False, True
                    break
                lam = lam - t * rE
                u = u - t * r
                u_q += t
                if t2 < math.inf:
                    x = x + t * z
                    slack += t * zn
                if t == t2:
                    act[q], sgn[q], u[q] = True, s_q, u_q
                    x[q] = lo[q] if s_q > 0 else hi[q]
                    break
                act[k], sgn[k], u[k] = False, 0.0, 0.0
            if not feasible:
                break
        if iters > n_start:  # one exact re-solve of the final working set
            x[act] = np.where(sgn > 0, lo, hi)[act]
            out = self._point(x, act, sgn)
            if out is not None:
                lam, grad = out
                u = np.where(act, sgn * grad, 0.0)
        return ActiveSetSolution(x, lam, u, sgn, iters, feasible, done)


class PreloadQPFast:
    """Control-loop path: exact finite dual active-set solves of the normalised problem.

    Numpy + LAPACK dposv, no cvxpy; warm-started from the previous step's working set (one per
    problem kind), ending with a re-solve of the final reduced KKT system.

    Parameters
    ----------
    config : PreloadQPConfig
        The fixed data.
    max_iter : int, optional
        Iteration limit of one solve.
    """

    def __init__(self, config: PreloadQPConfig, max_iter: int = 60):
        self.config = config
        self._gi = _DualActiveSet(max_iter)
        self._warm_eq = np.zeros(6)
        self._warm_lv = np.zeros(6)
        self._no_rows = np.zeros((0, 6))
        self._no_rhs = np.zeros(0)

    def reset(self) -> None:
        """Forget the warm start."""
        self._warm_eq, self._warm_lv = np.zeros(6), np.zeros(6)

    def solve(self, data: PreloadQPData) -> PreloadQPResult:
        """Solve one step's QP, warm-started from the previous step's working set.

        Parameters
        ----------
        data : PreloadQPData
            The QP (:func:`~.formulation.build_preload_qp`).

        Returns
        -------
        PreloadQPResult
            Preloads (m), forces (N), status and multipliers.
        """
        if data.status == SINGULAR:
            return singular_result(data, "fast-active-set")
        h, a = data.hessian_diag, data.linear
        m = data.A.shape[0]
        sol = self._run(h, a, data.A, data.b, data, self._warm_eq)
        iters = sol.iterations
        status, y = OPTIMAL, -sol.lam
        if sol.feasible:
            self._warm_eq = sol.sgn
        else:
            status, y = INFEASIBLE, np.zeros(m)
            G = np.diag(h) + data.mu * (data.A.T @ data.A)
            a = a - data.mu * (data.A.T @ data.b)
            sol = self._run(G, a, self._no_rows, self._no_rhs, data, self._warm_lv)
            iters += sol.iterations
            self._warm_lv = sol.sgn
        x, u, sgn, done = sol.x, sol.u, sol.sgn, sol.finished
        active = tuple((i, "lower" if sgn[i] > 0 else "upper") for i in range(6) if sgn[i])
        message = status_message(data, status)
        if not done:
            message = "; ".join(filter(None, [message, "iteration limit reached: check kkt"]))
        return qp_result(data, x, status, y, np.where(sgn > 0, u, 0.0),
                         np.where(sgn < 0, u, 0.0), iters, "fast-active-set", active, message)

    def _run(self, G, a, E, e, data, warm) -> ActiveSetSolution:
        out = self._gi.solve(G, a, E, e, data.lower, data.upper, warm)
        if out.finished:
            return out
        # GI is finite; only round-off cycling could get here: retry cold with a larger budget
        retry = _DualActiveSet(4 * self._gi.max_iter).solve(G, a, E, e, data.lower, data.upper,
                                                            np.zeros(6))
        return replace(retry, iterations=out.iterations + retry.iterations)
