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

The two solvers of this data live beside it: :mod:`.cvxpy_solver` (:class:`PreloadQPCvxpy`)
and :mod:`.active_set` (:class:`PreloadQPFast`); both return :class:`PreloadQPResult`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple

import numpy as np

from ...physics.legs import LegModel, leg_force_N
from ...physics.platform import SINGULAR_CONDITION_LIMIT, condition_number, jacobian
from ...physics.platform_geometry import PlatformGeometry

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
    """Fixed data of the preload QP; scalars broadcast to the six legs.

    Parameters
    ----------
    stiffness_N_m : float or array_like
        k in N/m.
    l_max_m : float or array_like
        The preload stroke in m.
    force_rating_N : float or array_like, optional
        |f| limit in N (inf = none).
    rate_max_m_s : float or array_like, optional
        Preload rate limit in m/s (inf = none) over the step ``dt_s``.
    dt_s : float, optional
        The control step in s.
    weights : float or array_like, optional
        w (dimensionless).
    smoothing : float, optional
        ε as a fraction of mean(w k).
    prescribed : tuple of str, optional
        The equality rows (names in ``WRENCH_COMPONENTS`` or "work").
    penalty_mu : float, optional
        The normalised μ of the least-violation answer.
    singular_condition_limit : float, optional
        The κ above which a pose is refused.
    """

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

    h = sched_weight + smooth_weight is the Hessian diagonal.

    Parameters
    ----------
    config : PreloadQPConfig
        The fixed data.
    sched_weight, smooth_weight : numpy.ndarray
        (6,) w k / h_max and ε / h_max (dimensionless).
    x_sched, x_prev : numpy.ndarray
        (6,) schedule and previous preload (normalised).
    A : numpy.ndarray
        (m, 6) unit-norm rows.
    b : numpy.ndarray
        (m,).
    lower, upper : numpy.ndarray
        (6,) the box (normalised).
    row_scale : numpy.ndarray
        (m,) turns a row residual A x − b back into its component's unit (N, N·m or J):
        A_phys l − b_phys = (A x − b)·row_scale.
    f0_N : numpy.ndarray
        (6,) forces at zero preload in N.
    length_scale_m : float
        L_s in m.
    condition_number : float
        κ of the homogenised J.
    status : str, optional
        "ok" or "singular_pose" (then ``message`` says why).
    message : str, optional
        Why a pose was refused.
    rating_relaxed_legs : tuple of int, optional
        Legs whose force rating could not be met inside their stroke and rate limits.
    """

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
        """The normalised penalty μ of the least-violation QP (``config.penalty_mu``)."""
        return self.config.penalty_mu


class KKTResidual(NamedTuple):
    """KKT residuals of a result in the normalised problem (x = l/L_s ∈ [0, 1], unit-norm rows).

    NaN when nothing was solved (singular pose).

    Parameters
    ----------
    stationarity : float
        ‖∇f + ∇c − ν_lo + ν_hi‖∞ relative to max(1, the largest of its terms) (∇c = Aᵀy, or
        μAᵀ(Ax − b) for the least-violation QP, where μ makes the terms large).
    primal : float
        The largest equality (when optimal) or bound violation, absolute.
    dual : float
        The most negative bound multiplier, relative to max(1, ‖ν‖∞).
    complementarity : float
        max |ν·slack|, relative to max(1, ‖ν‖∞).
    """

    stationarity: float
    primal: float
    dual: float
    complementarity: float

    @property
    def max(self) -> float:
        """The largest of the four residuals (dimensionless)."""
        return max(self.stationarity, self.primal, self.dual, self.complementarity)


@dataclass(frozen=True, eq=False)
class PreloadQPResult:
    """The answer of one preload QP solve.

    Parameters
    ----------
    l_m : numpy.ndarray
        (6,) preloads in m.
    forces_N : numpy.ndarray
        (6,) f0 − K l in N.
    active_set : tuple of (int, str)
        ((leg, "lower" | "upper"), ...).
    status : str
        "optimal", "infeasible_least_violation" or "singular_pose".
    feasible : bool
        Optimal and no rating relaxed.
    equality_residual : numpy.ndarray
        (m,) A l − b in the components' units (N, N·m, J).
    iterations : int
        The solver's count.
    y : numpy.ndarray
        (m,) equality multipliers of the normalised problem.
    nu_lower, nu_upper : numpy.ndarray
        (6,) bound multipliers of the normalised problem.
    solver : str
        Which solver.
    message : str
        What went wrong, if anything.
    data : PreloadQPData
        The QP; ``kkt`` (:class:`KKTResidual`) is computed on first access so that the control loop
        pays for it only when it asks.
    """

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
    """f0 (6, N): each leg's force at zero preload from its length and rate.

    (legs.leg_force_N, compression positive).

    Parameters
    ----------
    legs : sequence of LegModel
        The six legs.
    lengths_m, rates_m_s : float or array_like
        Lengths in m and rates in m/s (a scalar or 6).

    Returns
    -------
    numpy.ndarray
        f0 (6) in N.
    """
    if len(legs) != 6:
        raise ValueError(f"legs must be 6 LegModel, got {len(legs)}")
    L = _per_leg("lengths_m", lengths_m, positive=True)
    v = _per_leg("rates_m_s", rates_m_s)
    return np.array([float(leg_force_N(leg, L[i], v[i], 0.0)) for i, leg in enumerate(legs)])


def wind_frame_rows(alpha_rad: float) -> np.ndarray:
    """3×3 matrix whose rows are x' = (cos α, sin α, 0), y' = (−sin α, cos α, 0), z (base axes).

    Parameters
    ----------
    alpha_rad : float
        Wind direction α in rad.

    Returns
    -------
    numpy.ndarray
        The 3×3 rows (dimensionless).
    """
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
    """The QP of one control step at pose (p_m, R) of ``geom`` (numpy only).

    Singular poses give status "singular_pose".

    Parameters
    ----------
    config : PreloadQPConfig
        The fixed data.
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like
        The pose: upper centroid (3, m) and rotation (3×3).
    f0_N : array_like
        (6, N) forces at zero preload.
    alpha_rad : float
        Wind direction in rad.
    l_sched_m, l_prev_m : array_like
        (6, m) schedule and previous preload (l_prev within [0, l_max]).
    M_ref_Nm : float, optional
        The return-moment target M_x' in N·m.
    targets : mapping of str to float, optional
        Override any target (N, N·m; "work" in J).
    dl_m : array_like, optional
        (6, m) the Δl of the work row.
    moment_point_m : array_like, optional
        (3, m, base frame) the point moments are taken about (default the upper centroid p).

    Returns
    -------
    PreloadQPData
        The normalised QP.
    """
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
    """KKT residuals of ``result`` for ``data`` (normalised units, see :class:`KKTResidual`).

    Of the equality-constrained QP when the status is optimal, of the least-violation QP (no
    equality rows, μ-penalty in the gradient) when it is infeasible; NaN when singular.

    Parameters
    ----------
    data : PreloadQPData
        The QP.
    result : PreloadQPResult
        Its answer.

    Returns
    -------
    KKTResidual
        The residuals (dimensionless).
    """
    x = result.l_m / data.length_scale_m
    return _kkt(data, x, result.status, result.y, result.nu_lower, result.nu_upper,
                data.A @ x - data.b)


def qp_result(data, x, status, y, nu_lo, nu_hi, iterations, solver, active, message=""):
    """The :class:`PreloadQPResult` of a solver's scaled answer.

    Parameters
    ----------
    data : PreloadQPData
        The QP.
    x : numpy.ndarray
        The scaled preloads l / length_scale_m (6, -).
    status : str
        The solver's status (``OPTIMAL``, ``INFEASIBLE``, ...).
    y : numpy.ndarray
        Multipliers of the rows (scaled).
    nu_lo, nu_hi : numpy.ndarray
        Multipliers of the lower and upper preload bounds (6, scaled).
    iterations : int
        The solver's iterations.
    solver : str
        The solver's name.
    active : sequence of int
        The active rows.
    message : str, optional
        What the result says beside its status.

    Returns
    -------
    PreloadQPResult
        Preloads in m, forces in N, the rows' residuals in their own units.
    """
    l = x * data.length_scale_m
    return PreloadQPResult(l, data.f0_N - data.config.stiffness_N_m * l, active, status,
                           status == OPTIMAL and not data.rating_relaxed_legs,
                           (data.A @ x - data.b) * data.row_scale, iterations, y, nu_lo, nu_hi,
                           solver, message, data)


def singular_result(data: PreloadQPData, solver: str) -> PreloadQPResult:
    """The result of a QP whose rows are singular: the previous preloads kept, status SINGULAR.

    Parameters
    ----------
    data : PreloadQPData
        The QP.
    solver : str
        The solver's name.

    Returns
    -------
    PreloadQPResult
        The previous preloads (m) and their forces (N).
    """
    m = data.A.shape[0]
    return qp_result(data, data.x_prev.copy(), SINGULAR, np.zeros(m), np.zeros(6), np.zeros(6),
                     0, solver, (), data.message)


def status_message(data, status):
    """What a result says beside its status: the least-violation answer, relaxed force ratings.

    Parameters
    ----------
    data : PreloadQPData
        The QP.
    status : str
        The solver's status.

    Returns
    -------
    str
        The messages joined by "; " (empty when there is nothing to say).
    """
    text = [] if status == OPTIMAL else ["no preload in the box meets the prescribed rows: "
                                         "least-violation answer (normalised μ penalty)"]
    if data.rating_relaxed_legs:
        text.append(f"force rating unattainable within stroke/rate limits for legs "
                    f"{data.rating_relaxed_legs}")
    return "; ".join(text)
