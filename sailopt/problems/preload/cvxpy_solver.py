"""Reference path of the preload QP: cvxpy + Clarabel, one DPP problem built once per config
and re-solved at tight tolerances (the formulation is in :mod:`.formulation`)."""

from __future__ import annotations

import numpy as np

from ...errors import NotConvergedError
from .formulation import (
    ACTIVE_TOL,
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

# Tolerances near double precision; a small static regularisation and more iterative
# refinement keep degenerate (weakly active) bounds accurate to ~1e-12 in x.
_CLARABEL_TIGHT = {"tol_gap_abs": 1e-14, "tol_gap_rel": 1e-14, "tol_feas": 1e-14,
                   "tol_ktratio": 1e-12, "max_iter": 400, "static_regularization_constant": 1e-12,
                   "iterative_refinement_reltol": 1e-18, "iterative_refinement_abstol": 1e-18,
                   "iterative_refinement_max_iter": 30}


class PreloadQPCvxpy:
    """Reference path: the equality QP and the least-violation QP as two DPP cvxpy problems.

    Parameters A, b, box, schedule, previous preload; built once per config and re-solved with
    Clarabel at tight tolerances (gap and feasibility 1e-14; Clarabel reports
    "optimal_inaccurate" when it stops at its reduced tolerances, which is accepted). The
    equality QP is solved first; any other outcome (a primal-infeasible certificate) switches
    to the least-violation QP.

    Parameters
    ----------
    config : PreloadQPConfig
        The fixed data.
    """

    def __init__(self, config: PreloadQPConfig):
        import cvxpy as cp

        self.config = config
        self._cp = cp
        m = len(config.prescribed)
        wk = config.weights * config.stiffness_N_m
        h_max = float(np.max(wk + config.smoothing_N_m))
        self._x = x = cp.Variable(6)
        self._A = cp.Parameter((m, 6))
        self._b = cp.Parameter(m)
        self._lo = cp.Parameter(6)
        self._hi = cp.Parameter(6)
        self._sched = cp.Parameter(6)
        self._prev = cp.Parameter(6)
        sqrt_w = np.sqrt(wk / h_max)
        smooth = config.smoothing_N_m / h_max
        objective = 0.5 * cp.sum_squares(cp.multiply(sqrt_w, x - self._sched)) \
            + 0.5 * smooth * cp.sum_squares(x - self._prev)
        self._box = [x >= self._lo, x <= self._hi]
        self._eq = self._A @ x == self._b
        self.problem = cp.Problem(cp.Minimize(objective), [self._eq] + self._box)
        penalty = 0.5 * config.penalty_mu * cp.sum_squares(self._A @ x - self._b)
        self.least_violation = cp.Problem(cp.Minimize(objective + penalty), list(self._box))
        if not (self.problem.is_dpp() and self.least_violation.is_dpp()):
            raise RuntimeError("preload QP is not DPP: it would be recompiled at every solve")

    def solve(self, data: PreloadQPData) -> PreloadQPResult:
        """Solve one step's QP with Clarabel.

        Parameters
        ----------
        data : PreloadQPData
            The QP (:func:`~.formulation.build_preload_qp`), of this solver's config.

        Returns
        -------
        PreloadQPResult
            Preloads (m), forces (N), status and multipliers.
        """
        if data.status == SINGULAR:
            return singular_result(data, "cvxpy-clarabel")
        self._check_compatible(data.config)
        cp = self._cp
        self._A.value, self._b.value = data.A, data.b
        self._lo.value, self._hi.value = data.lower, data.upper
        self._sched.value, self._prev.value = data.x_sched, data.x_prev
        status = OPTIMAL
        try:
            self.problem.solve(solver=cp.CLARABEL, **_CLARABEL_TIGHT)
            outcome = self.problem.status
        except cp.error.SolverError:
            outcome = "solver_error"
        problem = self.problem
        if outcome not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
            status, problem = INFEASIBLE, self.least_violation
            try:
                problem.solve(solver=cp.CLARABEL, **_CLARABEL_TIGHT)
            except cp.error.SolverError as exc:
                raise NotConvergedError("preload least-violation QP (clarabel)", "solver_error",
                                        str(exc)) from exc
            if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
                raise NotConvergedError("preload least-violation QP (clarabel)", problem.status)
        x = np.asarray(self._x.value, dtype=float)
        m = data.A.shape[0]
        y = np.asarray(self._eq.dual_value, dtype=float) if status == OPTIMAL else np.zeros(m)
        nu_lo = np.asarray(self._box[0].dual_value, dtype=float)
        nu_hi = np.asarray(self._box[1].dual_value, dtype=float)
        active = tuple(sorted(
            [(i, "lower") for i in range(6) if x[i] - data.lower[i] <= ACTIVE_TOL]
            + [(i, "upper") for i in range(6) if data.upper[i] - x[i] <= ACTIVE_TOL]))
        iters = int(problem.solver_stats.num_iters or 0)
        return qp_result(data, x, status, y, nu_lo, nu_hi, iters, "cvxpy-clarabel", active,
                         status_message(data, status))

    def _check_compatible(self, other: PreloadQPConfig) -> None:
        """The compiled objective bakes in k, w, ε, μ and the number of rows."""
        mine = self.config
        if other is mine:
            return
        same = (len(other.prescribed) == len(mine.prescribed)
                and np.array_equal(other.stiffness_N_m, mine.stiffness_N_m)
                and np.array_equal(other.weights, mine.weights)
                and other.smoothing == mine.smoothing and other.penalty_mu == mine.penalty_mu)
        if not same:
            raise ValueError("data was built with a config whose stiffness, weights, smoothing, "
                             "penalty or number of prescribed rows differ from this solver's")
