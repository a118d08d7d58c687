"""Real-time preload redistribution: a small strictly convex QP, solved two ways.

Formulation (one control step). Decision: the six spring preloads l ∈ R⁶ (m). Leg forces,
compression positive, are affine in l: f(l) = f0 − K l, K = diag(k) (N/m), f0 (N) the forces at
zero preload from the current leg lengths and rates (legs.py: ∂f_i/∂l_c,i = −k_i). The legs'
wrench on the upper platform is w(l) = Jᵀ f(l) (platform.jacobian; moments about the upper
centroid, or about ``moment_point_m``), expressed in the wind frame of α: x' = (cos α, sin α, 0)
normal to the wind plane Q, y' = (−sin α, cos α, 0) downwind, z up. In-plane components are
F_y', F_z and M_x' (the return moment about the axis normal to Q); out-of-plane F_x', M_y', M_z.

    min  ½ Σ w_i k_i (l_i − l_sched,i)² + ½ ε ‖l − l_prev‖²        (J: preload-energy metric)
    s.t. M_x'(l) = M_ref,  F_x'(l) = M_y'(l) = M_z(l) = 0           (4 equalities, default)
         max(0, l_prev − r Δt, (f0 − f_rating)/k) ≤ l ≤ min(l_max, l_prev + r Δt, (f0 + f_rating)/k)

The force rating |f_i| ≤ f_rating,i is a box on l_i because f_i depends on l_i only. Why it is
well posed: with six legs and a fixed pose, prescribing all six wrench components would fix f,
hence l, uniquely (manipulator reference, "Force and preload distribution"); prescribing four
leaves a two-dimensional affine set. The Hessian diag(w k + ε) is positive definite, so the
problem is strictly convex: a unique minimiser whenever the feasible set is non-empty. The set of
prescribed rows is configurable (any of the six wind-frame components, or "work": seed 000
eq. 20's scalar k Σ (Δl_i/2 + l_i) Δl_i = M_s φ1 as the single equality).

Normalised form (what both solvers see, :class:`PreloadQPData`): x = l / L_s with L_s the largest
l_max; rows of A scaled to unit norm; objective divided by h_max = max(w k + ε) L_s². Then

    min ½ xᵀ diag(h) x + gᵀ x   s.t.  A x = b,  lo ≤ x ≤ hi.

Infeasible requests (no x in the box meets A x = b): the least-violation answer is DEFINED as
the minimiser over the box of ½ μ ‖A x − b‖² + the objective, with the fixed normalised penalty
μ = ``penalty_mu`` (default 1e6) on the unit-norm rows; status "infeasible_least_violation",
never an exception. Both implementations use this same definition, so they agree.

A singular pose (κ of the homogenised J above ``SINGULAR_CONDITION_LIMIT``, or the equality
matrix rank-deficient) is refused by STATUS: :func:`build_preload_qp` marks the data
"singular_pose" with a message, and both solvers return that status, holding l = l_prev,
without raising. Bad inputs (shapes, signs, l_prev outside [0, l_max]) raise ValueError.

Implementations: :class:`PreloadQPCvxpy` (cvxpy + Clarabel, one DPP problem built once and
re-solved, tight tolerances) and :class:`PreloadQPFast` (the control-loop path: the dual
active-set method of Goldfarb & Idnani, Math. Prog. 27 (1983), exact and finite, warm-started
from the previous active set, ending with one re-solve of the final KKT system).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple

import numpy as np
from scipy.linalg.lapack import dposv as _dposv

from ..errors import NotConvergedError
from ..physics.legs import LegModel, leg_force_N
from ..physics.platform import (
    SINGULAR_CONDITION_LIMIT,
    PlatformGeometry,
    condition_number,
    jacobian,
    leg_length_changes_m,
    tilt_pose,
)

WRENCH_COMPONENTS = ("F_x'", "F_y'", "F_z", "M_x'", "M_y'", "M_z")
WORK_COMPONENT = "work"
DEFAULT_PRESCRIBED = ("M_x'", "F_x'", "M_y'", "M_z")
OPTIMAL = "optimal"
INFEASIBLE = "infeasible_least_violation"
SINGULAR = "singular_pose"
# σ_min/σ_max of the unit-row equality matrix below this counts as rank-deficient
EQUALITY_RANK_TOL = 1e-10
# bound within this distance (normalised x) counts as active in the cvxpy path's report
ACTIVE_TOL = 1e-9


def _per_leg(name: str, value, *, positive=False, nonnegative=False, finite=True) -> np.ndarray:
    arr = np.asarray(value, dtype=float).ravel()
    if arr.size == 1:
        arr = np.full(6, arr[0])
    ok = arr.shape == (6,) and not np.isnan(arr).any()
    if ok and finite:
        ok = bool(np.isfinite(arr).all())
    if ok and positive:
        ok = bool((arr > 0).all())
    if ok and nonnegative:
        ok = bool((arr >= 0).all())
    if not ok:
        rule = "> 0" if positive else ">= 0" if nonnegative else "finite"
        raise ValueError(f"{name} must be a scalar or 6 values, each {rule}, got {value!r}")
    return arr


def _scalar(name: str, value, allow_zero=False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    if not (math.isfinite(v) and (v > 0 or (allow_zero and v == 0))):
        rule = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be a finite number {rule}, got {value!r}")
    return v


@dataclass(frozen=True, eq=False)
class PreloadQPConfig:
    """Fixed data of the preload QP: ``stiffness_N_m`` k (N/m), ``l_max_m`` the preload stroke
    (m), ``force_rating_N`` |f| limit (N, inf = none), ``rate_max_m_s`` preload rate limit
    (m/s, inf = none) over the step ``dt_s`` (s), ``weights`` w (dimensionless), ``smoothing``
    ε as a fraction of mean(w k), ``prescribed`` the equality rows (names in
    ``WRENCH_COMPONENTS`` or "work"), ``penalty_mu`` the normalised μ of the least-violation
    answer, ``singular_condition_limit`` the κ above which a pose is refused. Scalars broadcast
    to the six legs."""

    stiffness_N_m: np.ndarray
    l_max_m: np.ndarray
    force_rating_N: np.ndarray = math.inf
    rate_max_m_s: np.ndarray = math.inf
    dt_s: float = 0.01
    weights: np.ndarray = 1.0
    smoothing: float = 1e-3
    prescribed: tuple[str, ...] = DEFAULT_PRESCRIBED
    penalty_mu: float = 1e6
    singular_condition_limit: float = SINGULAR_CONDITION_LIMIT

    def __post_init__(self):
        put = object.__setattr__
        put(self, "stiffness_N_m", _per_leg("stiffness_N_m", self.stiffness_N_m, positive=True))
        put(self, "l_max_m", _per_leg("l_max_m", self.l_max_m, nonnegative=True))
        put(self, "force_rating_N", _per_leg("force_rating_N", self.force_rating_N,
                                             nonnegative=True, finite=False))
        put(self, "rate_max_m_s", _per_leg("rate_max_m_s", self.rate_max_m_s,
                                           nonnegative=True, finite=False))
        put(self, "weights", _per_leg("weights", self.weights, positive=True))
        for name in ("dt_s", "penalty_mu", "singular_condition_limit", "smoothing"):
            put(self, name, _scalar(f"PreloadQPConfig.{name}", getattr(self, name),
                                    allow_zero=name == "smoothing"))
        names = tuple(self.prescribed)
        allowed = WRENCH_COMPONENTS + (WORK_COMPONENT,)
        if not names or len(set(names)) != len(names) or len(names) > 5 or any(
                n not in allowed for n in names):
            raise ValueError(f"PreloadQPConfig.prescribed must be 1 to 5 distinct names from "
                             f"{allowed}, got {self.prescribed!r}")
        put(self, "prescribed", names)

    @property
    def length_scale_m(self) -> float:
        """L_s (m): the largest preload stroke (1 m if all are zero)."""
        top = float(np.max(self.l_max_m))
        return top if top > 0 else 1.0

    @property
    def smoothing_N_m(self) -> float:
        """ε (N/m) = smoothing · mean(w k)."""
        return float(self.smoothing * np.mean(self.weights * self.stiffness_N_m))


@dataclass(frozen=True, eq=False)
class PreloadQPData:
    """One step's QP in normalised form (see module docstring), x = l / ``length_scale_m``.

    ``sched_weight`` and ``smooth_weight`` (6,) are w k / h_max and ε / h_max (h = their sum is
    the Hessian diagonal); ``x_sched``, ``x_prev`` (6,) schedule and previous preload; ``A``
    (m, 6) unit-norm rows, ``b`` (m,); ``lower``, ``upper`` (6,) the box; ``row_scale`` (m,)
    turns a row residual A x − b back into its component's unit (N, N·m or J):
    A_phys l − b_phys = (A x − b)·row_scale. ``condition_number`` κ of the homogenised J;
    ``status`` "ok" or "singular_pose" (then ``message`` says why); ``rating_relaxed_legs``
    legs whose force rating could not be met inside their stroke and rate limits."""

    config: PreloadQPConfig
    sched_weight: np.ndarray
    smooth_weight: np.ndarray
    x_sched: np.ndarray
    x_prev: np.ndarray
    A: np.ndarray
    b: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    row_scale: np.ndarray
    f0_N: np.ndarray
    length_scale_m: float
    condition_number: float
    status: str = "ok"
    message: str = ""
    rating_relaxed_legs: tuple[int, ...] = ()

    @cached_property
    def hessian_diag(self) -> np.ndarray:
        """h (6,): the diagonal of the normalised Hessian."""
        return self.sched_weight + self.smooth_weight

    @cached_property
    def linear(self) -> np.ndarray:
        """g (6,): the linear term of the normalised objective."""
        return -(self.sched_weight * self.x_sched + self.smooth_weight * self.x_prev)

    @property
    def mu(self) -> float:
        return self.config.penalty_mu


class KKTResidual(NamedTuple):
    """KKT residuals of a result in the normalised problem (x = l/L_s ∈ [0, 1], unit-norm rows):
    ``stationarity`` ‖∇f + ∇c − ν_lo + ν_hi‖∞ relative to max(1, the largest of its terms)
    (∇c = Aᵀy, or μAᵀ(Ax − b) for the least-violation QP, where μ makes the terms large);
    ``primal`` the largest equality (when optimal) or bound violation, absolute; ``dual`` the most
    negative bound multiplier and ``complementarity`` max |ν·slack|, both relative to
    max(1, ‖ν‖∞). NaN when nothing was solved (singular pose)."""

    stationarity: float
    primal: float
    dual: float
    complementarity: float

    @property
    def max(self) -> float:
        return max(self.stationarity, self.primal, self.dual, self.complementarity)


@dataclass(frozen=True, eq=False)
class PreloadQPResult:
    """``l_m`` (6, m) preloads, ``forces_N`` (6, N) f0 − K l, ``active_set`` ((leg, "lower" |
    "upper"), ...), ``status``, ``feasible`` (optimal and no rating relaxed),
    ``equality_residual`` (m,) A l − b in the components' units (N, N·m, J), ``iterations``,
    multipliers ``y`` (m,) and ``nu_lower``/``nu_upper`` (6,) of the normalised problem,
    ``solver``, ``message``, and ``kkt`` (:class:`KKTResidual`, computed on first access so
    that the control loop pays for it only when it asks)."""

    l_m: np.ndarray
    forces_N: np.ndarray
    active_set: tuple[tuple[int, str], ...]
    status: str
    feasible: bool
    equality_residual: np.ndarray
    iterations: int
    y: np.ndarray
    nu_lower: np.ndarray
    nu_upper: np.ndarray
    solver: str
    message: str
    data: PreloadQPData = field(repr=False)

    @cached_property
    def kkt(self) -> KKTResidual:
        return kkt_residual(self.data, self)


# --- building the data ------------------------------------------------------------------------


def zero_preload_forces_N(legs: Sequence[LegModel], lengths_m, rates_m_s) -> np.ndarray:
    """f0 (6, N): each leg's force at zero preload from its length (m) and rate (m/s)
    (legs.leg_force_N, compression positive)."""
    if len(legs) != 6:
        raise ValueError(f"legs must be 6 LegModel, got {len(legs)}")
    L = _per_leg("lengths_m", lengths_m, positive=True)
    v = _per_leg("rates_m_s", rates_m_s)
    return np.array([float(leg_force_N(leg, L[i], v[i], 0.0)) for i, leg in enumerate(legs)])


def wind_frame_rows(alpha_rad: float) -> np.ndarray:
    """3×3 matrix whose rows are x' = (cos α, sin α, 0), y' = (−sin α, cos α, 0), z (base axes)."""
    c, s = math.cos(alpha_rad), math.sin(alpha_rad)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def _equality_rows(config, J, f0, alpha_rad, targets, dl, shift_m):
    """Rows of A_phys l = b_phys in physical units (N/m, N·m/m, J/m; N, N·m, J)."""
    T = wind_frame_rows(alpha_rad)
    JT = J.T.copy()
    if shift_m is not None:  # M_c = M_p + (p − c) × F
        d = shift_m
        JT[3:] += np.cross(np.broadcast_to(d, (6, 3)), JT[:3].T).T
    W = np.vstack([T @ JT[:3], T @ JT[3:]])  # wind-frame wrench per unit leg force
    k = config.stiffness_N_m
    rows, rhs = [], []
    for name in config.prescribed:
        if name == WORK_COMPONENT:
            rows.append(k * dl)
            rhs.append(targets[name] - 0.5 * float(np.sum(k * dl * dl)))
        else:
            j = WRENCH_COMPONENTS.index(name)
            rows.append(-W[j] * k)
            rhs.append(targets[name] - float(W[j] @ f0))
    return np.array(rows), np.array(rhs)


def _targets(config, M_ref_Nm, targets, dl_m):
    out = {n: 0.0 for n in WRENCH_COMPONENTS}
    out["M_x'"] = float(M_ref_Nm)
    for name, value in (targets or {}).items():
        if name not in out and name != WORK_COMPONENT:
            raise ValueError(f"targets key {name!r} is not one of {WRENCH_COMPONENTS + ('work',)}")
        if not math.isfinite(float(value)):
            raise ValueError(f"targets[{name!r}] must be finite, got {value!r}")
        out[name] = float(value)
    if WORK_COMPONENT in config.prescribed:
        if WORK_COMPONENT not in out or dl_m is None:
            raise ValueError("prescribing 'work' needs targets['work'] = M_s·φ1 (J) and dl_m")
    return out


def _box(config, f0, l_prev):
    """Box [lo, hi] (m): hard limits (stroke, rate) first; a force rating that cannot be met
    inside them is relaxed to the hard box's nearest point and the leg reported."""
    k, r = config.stiffness_N_m, config.rate_max_m_s * config.dt_s
    hard_lo = np.maximum(0.0, l_prev - r)
    hard_hi = np.minimum(config.l_max_m, l_prev + r)
    F = config.force_rating_N
    with np.errstate(invalid="ignore"):
        rating_lo = np.where(np.isinf(F), -np.inf, (f0 - F) / k)
        rating_hi = np.where(np.isinf(F), np.inf, (f0 + F) / k)
    lo, hi = np.maximum(hard_lo, rating_lo), np.minimum(hard_hi, rating_hi)
    bad = lo > hi
    nearest = np.clip(np.where(rating_hi < hard_lo, hard_lo, hard_hi), hard_lo, hard_hi)
    lo = np.where(bad, nearest, lo)
    hi = np.where(bad, nearest, hi)
    return lo, hi, tuple(int(i) for i in np.flatnonzero(bad))


def build_preload_qp(config: PreloadQPConfig, geom: PlatformGeometry, p_m, R, f0_N, alpha_rad,
                     l_sched_m, l_prev_m, M_ref_Nm=0.0, targets: Mapping[str, float] | None = None,
                     dl_m=None, moment_point_m=None) -> PreloadQPData:
    """The QP of one control step at pose (p_m, R) of ``geom``: f0_N (6, N) forces at zero
    preload, ``alpha_rad`` wind direction (rad), ``l_sched_m``/``l_prev_m`` (6, m) schedule and
    previous preload (l_prev within [0, l_max]), ``M_ref_Nm`` the return-moment target M_x'
    (N·m); ``targets`` override any target (N, N·m; "work" in J); ``dl_m`` (6, m) the Δl of
    the work row; ``moment_point_m`` (3, m, base frame) the point moments are taken about
    (default the upper centroid p). Numpy only. Singular poses give status "singular_pose"."""
    f0 = _per_leg("f0_N", f0_N)
    l_sched = _per_leg("l_sched_m", l_sched_m)
    l_prev = _per_leg("l_prev_m", l_prev_m)
    if not math.isfinite(float(alpha_rad)):
        raise ValueError(f"alpha_rad must be finite, got {alpha_rad!r}")
    if np.any(l_prev < 0) or np.any(l_prev > config.l_max_m):
        raise ValueError(f"l_prev_m must lie in [0, l_max_m] = [0, {config.l_max_m}], "
                         f"got {l_prev_m!r}")
    tg = _targets(config, M_ref_Nm, targets, dl_m)
    dl = None if dl_m is None else _per_leg("dl_m", dl_m)
    p = np.asarray(p_m, dtype=float).ravel()
    shift = None if moment_point_m is None else p - np.asarray(moment_point_m, dtype=float).ravel()
    if shift is not None and (shift.shape != (3,) or not np.isfinite(shift).all()):
        raise ValueError(f"moment_point_m must be a finite 3-vector (m), got {moment_point_m!r}")
    J = jacobian(geom, p, R)
    kappa = condition_number(geom, p, R)
    Ls = config.length_scale_m
    A_phys, b_phys = _equality_rows(config, J, f0, float(alpha_rad), tg, dl, shift)
    norms = np.linalg.norm(A_phys, axis=1)
    safe = np.where(norms > 0, norms, 1.0)
    A = A_phys / safe[:, None]
    b = b_phys / (safe * Ls)
    lo, hi, relaxed = _box(config, f0, l_prev)
    wk = config.weights * config.stiffness_N_m
    h_max = float(np.max(wk + config.smoothing_N_m))
    status, message = "ok", ""
    if not kappa <= config.singular_condition_limit:
        status = SINGULAR
        message = (f"singular pose: condition number {kappa:.3g} of the homogenised Jacobian "
                   f"exceeds {config.singular_condition_limit:.0e}")
    else:
        s = np.linalg.svd(A, compute_uv=False)
        if np.any(norms == 0) or s[-1] <= EQUALITY_RANK_TOL * s[0]:
            status = SINGULAR
            message = (f"singular pose: the {A.shape[0]}×6 equality matrix of "
                       f"{config.prescribed} is rank-deficient (σ_min/σ_max = "
                       f"{(s[-1] / s[0]) if s[0] > 0 else 0.0:.2g})")
    return PreloadQPData(config, wk / h_max, np.full(6, config.smoothing_N_m / h_max),
                         l_sched / Ls, l_prev / Ls, A, b, lo / Ls, hi / Ls, safe * Ls, f0, Ls,
                         kappa, status, message, relaxed)


# --- checking a result --------------------------------------------------------------------------


def _kkt(data: PreloadQPData, x, status, y, nu_lo, nu_hi, row_res) -> KKTResidual:
    if status == SINGULAR:
        nan = float("nan")
        return KKTResidual(nan, nan, nan, nan)
    grad_f = data.hessian_diag * x + data.linear
    grad_c = (data.A.T @ y) if status == OPTIMAL else data.mu * (data.A.T @ row_res)
    nu = np.abs(nu_lo - nu_hi)
    terms = max(1.0, float(np.abs(grad_f).max()), float(np.abs(grad_c).max()), float(nu.max()))
    nu_scale = max(1.0, float(nu.max()))
    s_lo, s_hi = x - data.lower, data.upper - x
    primal = max(0.0, -float(s_lo.min()), -float(s_hi.min()))
    if status == OPTIMAL:
        primal = max(primal, float(np.abs(row_res).max()))
    dual = max(0.0, -float(nu_lo.min()), -float(nu_hi.min())) / nu_scale
    comp = max(float(np.abs(nu_lo * s_lo).max()), float(np.abs(nu_hi * s_hi).max())) / nu_scale
    stat = float(np.abs(grad_f + grad_c - nu_lo + nu_hi).max()) / terms
    return KKTResidual(stat, primal, dual, comp)


def kkt_residual(data: PreloadQPData, result: PreloadQPResult) -> KKTResidual:
    """KKT residuals of ``result`` for ``data`` (normalised units, see :class:`KKTResidual`):
    of the equality-constrained QP when the status is optimal, of the least-violation QP
    (no equality rows, μ-penalty in the gradient) when it is infeasible; NaN when singular."""
    x = result.l_m / data.length_scale_m
    return _kkt(data, x, result.status, result.y, result.nu_lower, result.nu_upper,
                data.A @ x - data.b)


def _result(data, x, status, y, nu_lo, nu_hi, iterations, solver, active, message=""):
    l = x * data.length_scale_m
    return PreloadQPResult(l, data.f0_N - data.config.stiffness_N_m * l, active, status,
                           status == OPTIMAL and not data.rating_relaxed_legs,
                           (data.A @ x - data.b) * data.row_scale, iterations, y, nu_lo, nu_hi,
                           solver, message, data)


def _singular_result(data: PreloadQPData, solver: str) -> PreloadQPResult:
    m = data.A.shape[0]
    return _result(data, data.x_prev.copy(), SINGULAR, np.zeros(m), np.zeros(6), np.zeros(6), 0,
                   solver, (), data.message)


def _messages(data, status):
    text = [] if status == OPTIMAL else ["no preload in the box meets the prescribed rows: "
                                         "least-violation answer (normalised μ penalty)"]
    if data.rating_relaxed_legs:
        text.append(f"force rating unattainable within stroke/rate limits for legs "
                    f"{data.rating_relaxed_legs}")
    return "; ".join(text)


# --- (a) cvxpy + Clarabel -----------------------------------------------------------------------


# Tolerances near double precision; a small static regularisation and more iterative
# refinement keep degenerate (weakly active) bounds accurate to ~1e-12 in x.
_CLARABEL_TIGHT = {"tol_gap_abs": 1e-14, "tol_gap_rel": 1e-14, "tol_feas": 1e-14,
                   "tol_ktratio": 1e-12, "max_iter": 400, "static_regularization_constant": 1e-12,
                   "iterative_refinement_reltol": 1e-18, "iterative_refinement_abstol": 1e-18,
                   "iterative_refinement_max_iter": 30}


class PreloadQPCvxpy:
    """Reference path: the equality QP and the least-violation QP as two DPP-parametrised cvxpy
    problems (Parameters A, b, box, schedule, previous preload), built once per config and
    re-solved with Clarabel at tight tolerances (gap and feasibility 1e-14; Clarabel reports
    "optimal_inaccurate" when it stops at its reduced tolerances, which is accepted). The
    equality QP is solved first; any other outcome (a primal-infeasible certificate) switches
    to the least-violation QP."""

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
        if data.status == SINGULAR:
            return _singular_result(data, "cvxpy-clarabel")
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
        return _result(data, x, status, y, nu_lo, nu_hi, iters, "cvxpy-clarabel", active,
                       _messages(data, status))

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


# --- (b) the control-loop path: Goldfarb–Idnani dual active set ----------------------------------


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

    def solve(self, G, a, E, e, lo, hi, warm: np.ndarray, tol: float = 1e-12):
        """(x, λ_E, u (6,), sgn (6,): +1 lower / −1 upper / 0 free, iterations, feasible,
        finished: False only if ``max_iter`` stopped it).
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
                    return x, np.zeros(E.shape[0]), np.zeros(6), sgn, iters, False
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
        return x, lam, u, sgn, iters, feasible, done


class PreloadQPFast:
    """Control-loop path: exact finite dual active-set solves (numpy + LAPACK dposv, no cvxpy)
    of the same normalised problem, warm-started from the previous step's working set (one per
    problem kind), ending with a re-solve of the final reduced KKT system."""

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
        if data.status == SINGULAR:
            return _singular_result(data, "fast-active-set")
        h, a = data.hessian_diag, data.linear
        m = data.A.shape[0]
        x, lam, u, sgn, iters, ok, done = self._run(h, a, data.A, data.b, data, self._warm_eq)
        status, y = OPTIMAL, -lam
        if ok:
            self._warm_eq = sgn
        else:
            status, y = INFEASIBLE, np.zeros(m)
            G = np.diag(h) + data.mu * (data.A.T @ data.A)
            a = a - data.mu * (data.A.T @ data.b)
            x, _, u, sgn, more, _, done = self._run(G, a, self._no_rows, self._no_rhs, data,
                                                    self._warm_lv)
            iters += more
            self._warm_lv = sgn
        active = tuple((i, "lower" if sgn[i] > 0 else "upper") for i in range(6) if sgn[i])
        message = _messages(data, status)
        if not done:
            message = "; ".join(filter(None, [message, "iteration limit reached: check kkt"]))
        return _result(data, x, status, y, np.where(sgn > 0, u, 0.0), np.where(sgn < 0, u, 0.0),
                       iters, "fast-active-set", active, message)

    def _run(self, G, a, E, e, data, warm):
        out = self._gi.solve(G, a, E, e, data.lower, data.upper, warm)
        if out[-1]:
            return out
        # GI is finite; only round-off cycling could get here: retry cold with a larger budget
        retry = _DualActiveSet(4 * self._gi.max_iter).solve(G, a, E, e, data.lower, data.upper,
                                                            np.zeros(6))
        return retry[:4] + (out[4] + retry[4],) + retry[5:]


# --- benchmark -------------------------------------------------------------------------------------


@dataclass
class _BenchSetup:
    geom: PlatformGeometry
    config: PreloadQPConfig
    legs: list[LegModel]
    pivot_m: float
    beta_rad: float
    omega_rad_s: float
    extra: dict = field(default_factory=dict)


def _bench_setup() -> _BenchSetup:
    geom = PlatformGeometry.octahedral(0.8, 1.6, 1.0)
    k = 4e4 * np.array([1.0, 1.01, 0.99, 1.0, 1.02, 0.98])
    legs = [LegModel(stiffness_N_m=float(k[i]), free_length_m=float(geom.home_leg_lengths_m[i])
                     + 0.02, damping_N_s_m=1500.0) for i in range(6)]
    config = PreloadQPConfig(stiffness_N_m=k, l_max_m=0.25, force_rating_N=8000.0,
                             rate_max_m_s=0.5, dt_s=0.01)
    return _BenchSetup(geom, config, legs, 2.0, math.radians(5.0), 2 * math.pi / 4.0)


def bench_sequence(n_steps: int = 10000, seed: int = 0) -> tuple[PreloadQPConfig, list]:
    """A realistic control sequence (numpy only): the working body swings φ = β sin ωt
    (β = 5°, period 4 s, Δt = 10 ms) about S 2 m above the upper centroid while the wind
    direction drifts (random walk); f0 from springs (+20 mm compression at home) and dampers;
    the schedule follows the per-leg form of eq. 20 with a slowly varying moment; M_ref tracks
    the return moment of the schedule with ±10 % modulation. Returns (config, list of the
    arguments of :func:`build_preload_qp` after config)."""
    from ..physics.springs import per_leg_preload_m

    if int(n_steps) != n_steps or n_steps < 1:
        raise ValueError(f"n_steps must be an integer >= 1, got {n_steps!r}")
    s = _bench_setup()
    rng = np.random.default_rng(seed)
    cfg, dt = s.config, s.config.dt_s
    alpha = 0.4
    steps = []
    l_home = s.geom.home_leg_lengths_m
    for n in range(int(n_steps)):
        t = n * dt
        alpha += 0.003 * rng.normal()
        phi = s.beta_rad * math.sin(s.omega_rad_s * t)
        phi_dot = s.beta_rad * s.omega_rad_s * math.cos(s.omega_rad_s * t)
        p, R = tilt_pose(s.geom, alpha, phi, s.pivot_m)
        p2, R2 = tilt_pose(s.geom, alpha, phi + 1e-6 * phi_dot, s.pivot_m)
        L = l_home + leg_length_changes_m(s.geom, p, R)
        rates = (l_home + leg_length_changes_m(s.geom, p2, R2) - L) / 1e-6
        f0 = zero_preload_forces_N(s.legs, L, rates)
        dl = leg_length_changes_m(s.geom, *tilt_pose(s.geom, alpha, s.beta_rad, s.pivot_m))
        moment = 150.0 * (1.0 + 0.3 * math.sin(0.05 * t))
        sched = per_leg_preload_m(moment, 1.5 * s.beta_rad, cfg.stiffness_N_m, dl, 0.2).l_c_m
        sched = 0.05 + 0.5 * sched
        J = jacobian(s.geom, p, R)
        w = wind_frame_rows(alpha)
        Mx = float(w[0] @ (J.T[3:] @ (f0 - cfg.stiffness_N_m * sched)))
        M_ref = Mx * (1.0 + 0.1 * math.sin(3.0 * t))
        steps.append((s.geom, p, R, f0, alpha, sched, M_ref))
    return cfg, steps


def bench_preload_qp(n_steps: int = 10000, seed: int = 0) -> dict:
    """Latency of both paths on the same :func:`bench_sequence`. Pass 1 builds each step's data
    (timed apart) with l_prev the fast path's previous answer; passes 2 and 3 time a fresh
    fast solver and the cvxpy solver over that same list of data, so neither path's timing
    disturbs the other's caches. Returns a dict: n_steps; build/fast/cvxpy median and 99th
    percentile per call (µs); max disagreement |Δl| (m) between the paths; the fraction of
    steps solved "optimal"; the max KKT residual of the fast path; whether the two paths'
    statuses agree on every step."""
    cfg, steps = bench_sequence(n_steps, seed)
    first = PreloadQPFast(cfg)
    l_prev = np.full(6, 0.05)
    t_build, datas = [], []
    for geom, p, R, f0, alpha, sched, M_ref in steps:
        t0 = time.perf_counter()
        data = build_preload_qp(cfg, geom, p, R, f0, alpha, sched, l_prev, M_ref)
        t_build.append(time.perf_counter() - t0)
        datas.append(data)
        l_prev = np.clip(first.solve(data).l_m, 0.0, cfg.l_max_m)
    timings, results = {}, {}
    for name, solver in (("fast", PreloadQPFast(cfg)), ("cvxpy", PreloadQPCvxpy(cfg))):
        ts, rs = [], []
        for data in datas:
            t0 = time.perf_counter()
            rs.append(solver.solve(data))
            ts.append(time.perf_counter() - t0)
        timings[name], results[name] = ts, rs
    timings["build"] = t_build
    pairs = list(zip(results["fast"], results["cvxpy"], strict=True))
    out = {
        "n_steps": len(steps),
        "max_disagreement_m": max(float(np.abs(a.l_m - b.l_m).max()) for a, b in pairs),
        "feasible_fraction": sum(a.status == OPTIMAL for a, _ in pairs) / len(pairs),
        "statuses_agree": all(a.status == b.status for a, b in pairs),
        "fast_max_kkt_residual": max(a.kkt.max for a, _ in pairs),
    }
    for name in ("build", "fast", "cvxpy"):
        us = 1e6 * np.asarray(timings[name])
        out[f"{name}_median_us"] = float(np.median(us))
        out[f"{name}_p99_us"] = float(np.percentile(us, 99))
    return out
