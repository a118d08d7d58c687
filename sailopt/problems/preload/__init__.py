"""Real-time preload redistribution: a small strictly convex QP, solved two ways.

:mod:`.formulation` states the QP of one control step (the six spring preloads l (m) that meet
the prescribed wind-frame wrench rows within the stroke, rate and force-rating box) in the
normalised form both solvers see, and checks a result's KKT residuals. Implementations:
:class:`PreloadQPCvxpy` (:mod:`.cvxpy_solver`: cvxpy + Clarabel, one DPP problem built once and
re-solved, tight tolerances) and :class:`PreloadQPFast` (:mod:`.active_set`: the control-loop
path, the dual active-set method of Goldfarb & Idnani, Math. Prog. 27 (1983), exact and finite,
warm-started from the previous active set, ending with one re-solve of the final KKT system).
"""

from .active_set import ActiveSetSolution, PreloadQPFast
from .cvxpy_solver import PreloadQPCvxpy
from .formulation import (
    ACTIVE_TOL,
    DEFAULT_PRESCRIBED,
    EQUALITY_RANK_TOL,
    INFEASIBLE,
    OPTIMAL,
    SINGULAR,
    WORK_COMPONENT,
    WRENCH_COMPONENTS,
    KKTResidual,
    PreloadQPConfig,
    PreloadQPData,
    PreloadQPResult,
    build_preload_qp,
    kkt_residual,
    wind_frame_rows,
    zero_preload_forces_N,
)

__all__ = [
    "ACTIVE_TOL", "DEFAULT_PRESCRIBED", "EQUALITY_RANK_TOL", "INFEASIBLE", "OPTIMAL", "SINGULAR",
    "WORK_COMPONENT", "WRENCH_COMPONENTS", "ActiveSetSolution", "KKTResidual", "PreloadQPConfig",
    "PreloadQPCvxpy", "PreloadQPData", "PreloadQPFast", "PreloadQPResult", "build_preload_qp",
    "kkt_residual", "wind_frame_rows", "zero_preload_forces_N",
]
