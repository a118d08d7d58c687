"""Periodic power cycles by direct collocation with a free period (issue "Design optimisation",
part 2; the formulation of awebox's periodic AWE cycles, anchors.md).

The core, :class:`PeriodicCollocation`, takes any ẋ = f(x, u, p, d, t) (:class:`CycleDynamics`):
states x, controls u piecewise constant over N intervals, parameters p (fixed per solve, the NLP
parameter), free design variables d (constant over the cycle) and the time t ∈ [0, T] since the
cycle start. On each interval of length h = T/N the state is the degree-K polynomial through
X_k0 and the collocation points τ_1…τ_K (``ca.collocation_points``, Radau IIA or Gauss–Legendre);
the constraints are

* collocation Σ_r C_rj X_kr = h f(X_kj, U_k, p, d, t_kj), j = 1…K;
* continuity Σ_r D_r X_kr = X_(k+1)0, and for k = N − 1 the periodicity x(T) = x(0);
* a phase condition ψ(x(0), p) = 0 (autonomous cycles: it removes the time-shift family);
* path constraints g_lo ≤ g(x, u, p, d) ≤ g_hi at every polynomial node; bounds on x, u, d, T.

The objective maximises the cycle average (1/T)∫₀ᵀ P dt = (1/N) Σ_k Σ_j B_j P(X_kj, …), exact to
the quadrature order, so it does not divide by the free T. IPOPT with the exact Hessian (CasADi
AD of the expanded SX graph) solves it; the NLP is built once, and a new wind speed is a new
parameter value. A returned :class:`OrbitResult` always comes from IPOPT's "Solve_Succeeded";
anything else raises :class:`~sailopt.errors.NotConvergedError` (the statistics stay in
``last_stats``).

:class:`~sailopt.problems.collocation.station_cycle.PeriodicOrbitProblem` specialises the core to
the station (:mod:`sailopt.problems.collocation.station_cycle`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from sailopt.errors import NotConvergedError

NO_BOUND = 1e20
"""IPOPT's "no bound" (nlp_lower/upper_bound_inf = ±1e19): every bound is clipped to ±NO_BOUND."""


def _bounds(name: str, value, n: int, default: float) -> np.ndarray:
    if value is None:
        return np.full(n, default)
    arr = np.asarray(value, dtype=float).ravel()
    if arr.size == 1:
        arr = np.full(n, arr[0])
    if arr.shape != (n,) or np.any(np.isnan(arr)):
        raise ValueError(f"{name} must be a scalar or {n} numbers (no NaN), got {value!r}")
    return np.clip(arr, -NO_BOUND, NO_BOUND)


@dataclass(frozen=True)
class CycleDynamics:
    """A periodic optimal-control problem's ingredients, all CasADi-compatible callables.

    The NLP works in x/scale and divides each state's collocation and continuity rows by its
    scale, so that IPOPT sees numbers of order one. Bounds default to ±∞.

    Parameters
    ----------
    rhs : callable
        ``rhs(x, u, p, d, t)`` → ẋ (SI per state).
    power_W : callable
        ``power_W(x, u, p, d, t)`` → the power whose cycle average is maximised (W, or any
        integrand).
    n_state, n_control, n_parameter, n_design : int
        Sizes of x (≥ 1), u, p and d.
    phase : callable, optional
        ``phase(x, p)`` → scalar that must vanish at t = 0 (None: no phase condition, for a cycle
        whose phase is fixed by a forcing).
    path : callable, optional
        ``path(x, u, p, d)`` → vector bounded by ``path_lower``/``path_upper``.
    path_lower, path_upper : tuple
        The path bounds.
    state_lower, state_upper, control_lower, control_upper : tuple, optional
        Bounds on x and u (SI).
    time_invariant : bool, optional
        rhs does not depend on t (then, with no controls, the cycle is an autonomous orbit and has
        the Floquet multiplier 1).
    state_names : tuple, optional
        For reports.
    state_scale, control_scale, design_scale : tuple, optional
        Nominal magnitudes (units of each entry, default 1).
    """

    rhs: Callable
    power_W: Callable
    n_state: int
    n_control: int = 0
    n_parameter: int = 0
    n_design: int = 0
    phase: Callable | None = None
    path: Callable | None = None
    path_lower: tuple = ()
    path_upper: tuple = ()
    state_lower: tuple | None = None
    state_upper: tuple | None = None
    control_lower: tuple | None = None
    control_upper: tuple | None = None
    time_invariant: bool = True
    state_names: tuple = ()
    state_scale: tuple | None = None
    control_scale: tuple | None = None
    design_scale: tuple | None = None

    def __post_init__(self):
        for name in ("n_state", "n_control", "n_parameter", "n_design"):
            value = getattr(self, name)
            low = 1 if name == "n_state" else 0
            if not (isinstance(value, int) and value >= low):
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
        if not (callable(self.rhs) and callable(self.power_W)):
            raise ValueError(f"rhs and power_W must be callable, got {self.rhs!r}, "
                             f"{self.power_W!r}")
        for name, n in (("state_scale", self.n_state), ("control_scale", self.n_control),
                        ("design_scale", self.n_design)):
            scale = getattr(self, name)
            if scale is not None and not (len(scale) == n and all(
                    math.isfinite(v) and v > 0 for v in scale)):
                raise ValueError(f"{name} must be {n} finite numbers > 0, got {scale!r}")
        if len(self.path_lower) != len(self.path_upper):
            raise ValueError(f"path_lower and path_upper must have equal lengths, got "
                             f"{len(self.path_lower)} and {len(self.path_upper)}")

    def scales(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(state, control, design) nominal magnitudes, ones where not given.

        Returns
        -------
        state_scale, control_scale, design_scale : numpy.ndarray
            In the units of each entry.
        """
        return tuple(np.ones(n) if v is None else np.asarray(v, dtype=float) for v, n in (
            (self.state_scale, self.n_state), (self.control_scale, self.n_control),
            (self.design_scale, self.n_design)))

    def functions(self) -> dict[str, ca.Function]:
        """SX functions of rhs, power, phase and path (built once per NLP).

        Returns
        -------
        dict of str to casadi.Function
            ``"rhs"``, ``"power"``, ``"phase"`` and ``"path"``.
        """
        x = ca.SX.sym("x", self.n_state)
        u = ca.SX.sym("u", self.n_control)
        p = ca.SX.sym("p", self.n_parameter)
        d = ca.SX.sym("d", self.n_design)
        t = ca.SX.sym("t")
        out = {"rhs": ca.Function("rhs", [x, u, p, d, t], [self.rhs(x, u, p, d, t)]),
               "power": ca.Function("power", [x, u, p, d, t], [self.power_W(x, u, p, d, t)])}
        phase = self.phase(x, p) if self.phase is not None else ca.SX(0, 1)
        out["phase"] = ca.Function("phase", [x, p], [phase])
        path = self.path(x, u, p, d) if self.path is not None else ca.SX(0, 1)
        if path.numel() != len(self.path_lower):
            raise ValueError(f"path returns {path.numel()} values but {len(self.path_lower)} "
                             "bounds were given")
        out["path"] = ca.Function("path", [x, u, p, d], [path])
        return out


@dataclass(frozen=True)
class CycleGuess:
    """Initial guess of a periodic cycle.

    Parameters
    ----------
    period_s : float
        The period in s.
    time_s : numpy.ndarray
        Samples (M) in [0, T], in s.
    states : numpy.ndarray
        States at the samples (M × n_x, SI).
    controls : numpy.ndarray, optional
        Controls (M × n_u, sampled likewise).
    design : numpy.ndarray, optional
        Design (n_d).
    """

    period_s: float
    time_s: np.ndarray
    states: np.ndarray
    controls: np.ndarray | None = None
    design: np.ndarray | None = None


@dataclass(frozen=True)
class OrbitResult:
    """A converged periodic cycle (IPOPT "Solve_Succeeded").

    Parameters
    ----------
    status : str
        IPOPT's return status.
    period_s : float
        The period T in s.
    time_s : numpy.ndarray
        (N + 1) interval boundaries in s.
    states : numpy.ndarray
        ((N + 1) × n_x; last row = first, the periodicity), SI.
    collocation_time_s, collocation_states : numpy.ndarray
        Every polynomial node (s; SI).
    controls : numpy.ndarray
        (N × n_u, piecewise constant).
    design, parameters : numpy.ndarray
        d (n_d) and p (n_p).
    mean_power_W : float
        The cycle average of the objective integrand (W).
    iterations : int
        IPOPT's count.
    wall_s : float
        Solver wall time in s.
    constraint_violation : float
        Max bound/constraint violation (constraint rows in scaled units).
    primal : numpy.ndarray
        The NLP variables (physical units), kept for warm starts.
    lam_x, lam_g : numpy.ndarray
        IPOPT's multipliers (scaled NLP), kept for warm starts.
    """

    status: str
    period_s: float
    time_s: np.ndarray
    states: np.ndarray
    collocation_time_s: np.ndarray
    collocation_states: np.ndarray
    controls: np.ndarray
    design: np.ndarray
    parameters: np.ndarray
    mean_power_W: float
    iterations: int
    wall_s: float
    constraint_violation: float
    primal: np.ndarray = field(repr=False)
    lam_x: np.ndarray = field(repr=False)
    lam_g: np.ndarray = field(repr=False)

    @property
    def converged(self) -> bool:
        """True when IPOPT reported Solve_Succeeded."""
        return self.status == "Solve_Succeeded"


IPOPT_DEFAULTS = {
    "print_level": 0, "sb": "yes", "tol": 1e-9, "max_iter": 500,
    "hessian_approximation": "exact", "linear_solver": "mumps",
    # the final point is projected into the variable bounds (IPOPT relaxes them by 1e-8)
    "honor_original_bounds": "yes",
    # one setting serves cold and warm starts: guesses come from simulations near the cycle,
    # and a barrier parameter started at IPOPT's 0.1 would throw a warm start away
    "warm_start_init_point": "yes", "mu_init": 1e-5,
    "warm_start_bound_push": 1e-9, "warm_start_bound_frac": 1e-9,
    "warm_start_slack_bound_push": 1e-9, "warm_start_slack_bound_frac": 1e-9,
    "warm_start_mult_bound_push": 1e-9,
}
"""IPOPT options of :class:`PeriodicCollocation` (exact Hessian, MUMPS; a cold start passes
zero multipliers to the warm-start initialisation)."""


def collocation_residuals(fn: dict, T, Z, U, p, d, tau, state_scale):
    """Collocation and continuity rows and the cycle-mean power of one periodic block.

    Works on MX and SX alike (each per-point function is mapped over the nodes).

    Parameters
    ----------
    fn : dict
        The functions of :meth:`CycleDynamics.functions`.
    T : casadi.MX or SX
        The period in s.
    Z : casadi.MX or SX
        The node states (n_x × N(K+1), column k(K+1) + r = X_kr, r = 0 the interval start).
    U : casadi.MX or SX
        The controls (n_u × N).
    p, d : casadi.MX or SX
        Parameters and design (columns, repeated over the nodes).
    tau : sequence of float
        The K collocation points (dimensionless in (0, 1]).
    state_scale : array_like
        (n_x) divides each state's rows (units of each state).

    Returns
    -------
    colloc : casadi.MX or SX
        Collocation rows, n_x × NK (scaled).
    continuity : casadi.MX or SX
        Continuity rows, n_x × N, the last column the periodicity x(T) = x(0) (scaled).
    mean_power : casadi.MX or SX
        The cycle-mean power, 1 × 1 (W).
    """
    K = len(tau)
    N = Z.shape[1] // (K + 1)
    nu = U.shape[0]
    C, D, Bq = (np.asarray(m) for m in ca.collocation_coeff(list(tau)))
    eye = np.eye(N)
    n_c = N * K
    sym = type(Z)
    Xc = Z[:, [k * (K + 1) + j for k in range(N) for j in range(1, K + 1)]]
    Uc = ca.mtimes(U, ca.DM(np.kron(eye, np.ones((1, K))))) if nu else sym(0, n_c)
    tc = T * ca.DM(((np.arange(N)[:, None] + np.asarray(tau)[None, :]) / N).ravel()).T
    pc, dc = ca.repmat(p, 1, n_c), ca.repmat(d, 1, n_c)
    slopes = fn["rhs"].map(n_c)(Xc, Uc, pc, dc, tc)
    row_scale = ca.DM(1.0 / np.asarray(state_scale, dtype=float))  # rows in nominal units
    colloc = (ca.mtimes(Z, ca.DM(np.kron(eye, C))) - (T / N) * slopes) \
        * ca.repmat(row_scale, 1, n_c)
    ends = ca.mtimes(Z, ca.DM(np.kron(eye, D)))
    next_starts = Z[:, [((k + 1) % N) * (K + 1) for k in range(N)]]  # k = N−1: periodicity
    continuity = (ends - next_starts) * ca.repmat(row_scale, 1, N)
    power = fn["power"].map(n_c)(Xc, Uc, pc, dc, tc)
    mean_power = ca.mtimes(power, ca.DM(np.tile(Bq.ravel(), N) / N))
    return colloc, continuity, mean_power


class PeriodicCollocation:
    """The collocation NLP of one :class:`CycleDynamics`, built once (module docstring).

    Parameters
    ----------
    dynamics : CycleDynamics
        The problem.
    n_intervals : int, optional
        N ≥ 2.
    degree : int, optional
        K in 1…9.
    scheme : str, optional
        "radau" or "legendre".
    power_scale_W : float, optional
        Divides the objective (IPOPT works best with an objective of order one), in W.
    ipopt_options : dict, optional
        Merged over :data:`IPOPT_DEFAULTS`.
    """

    def __init__(self, dynamics: CycleDynamics, n_intervals: int = 50, degree: int = 3,
                 scheme: str = "radau", power_scale_W: float = 1.0,
                 ipopt_options: dict | None = None):
        if not isinstance(dynamics, CycleDynamics):
            raise ValueError(f"dynamics must be a CycleDynamics, got {dynamics!r}")
        if not (isinstance(n_intervals, int) and n_intervals >= 2):
            raise ValueError(f"n_intervals must be an integer >= 2, got {n_intervals!r}")
        if not (isinstance(degree, int) and 1 <= degree <= 9):
            raise ValueError(f"degree must be an integer in 1…9, got {degree!r}")
        if scheme not in ("radau", "legendre"):
            raise ValueError(f"scheme must be 'radau' or 'legendre', got {scheme!r}")
        if not (math.isfinite(power_scale_W) and power_scale_W > 0):
            raise ValueError(f"power_scale_W must be finite and > 0, got {power_scale_W!r}")
        self.dynamics = dynamics
        self.n_intervals, self.degree, self.scheme = n_intervals, degree, scheme
        self.tau = np.asarray(ca.collocation_points(degree, scheme))
        sx, su, sd = dynamics.scales()
        self._state_scale = sx
        self._w_scale = np.concatenate([[1.0], sd, np.tile(sx, n_intervals * (degree + 1)),
                                        np.tile(su, n_intervals)])
        w_scaled = ca.MX.sym("w", self._w_scale.size)
        p = ca.MX.sym("p", dynamics.n_parameter)
        mean_power, g, n_eq = self._expressions(w_scaled * ca.DM(self._w_scale), p)
        self._mean_power = ca.Function("mean_power", [w_scaled, p], [mean_power])
        self._g = ca.Function("g", [w_scaled, p], [g])
        n_nodes = n_intervals * (degree + 1)
        lo = np.tile(np.asarray(dynamics.path_lower, dtype=float), n_nodes)
        hi = np.tile(np.asarray(dynamics.path_upper, dtype=float), n_nodes)
        self._lbg = np.concatenate([np.zeros(n_eq), np.clip(lo, -NO_BOUND, NO_BOUND)])
        self._ubg = np.concatenate([np.zeros(n_eq), np.clip(hi, -NO_BOUND, NO_BOUND)])
        nlp = {"x": w_scaled, "p": p, "f": -mean_power / power_scale_W, "g": g}
        options = {"expand": True, "print_time": False,
                   "ipopt": IPOPT_DEFAULTS | dict(ipopt_options or {})}
        self._solver = ca.nlpsol("periodic_orbit", "ipopt", nlp, options)
        self.last_stats: dict = {}

    # --- layout: w = [T; d; Z (n_x × N(K+1), column k(K+1) + r = X_kr); U (n_u × N)] -------------

    def _layout(self):
        dyn, N, K = self.dynamics, self.n_intervals, self.degree
        nz = dyn.n_state * N * (K + 1)
        return 1 + dyn.n_design, nz, dyn.n_control * N

    def node_times(self, period_s: float) -> np.ndarray:
        """Times (s) of the columns of Z: (k + τ_r)/N · T with τ_0 = 0.

        Parameters
        ----------
        period_s : float
            T in s.

        Returns
        -------
        numpy.ndarray
            The node times in s.
        """
        tau = np.concatenate([[0.0], self.tau])
        k = np.repeat(np.arange(self.n_intervals), self.degree + 1)
        return period_s * (k + np.tile(tau, self.n_intervals)) / self.n_intervals

    def _expressions(self, w, p):
        """(mean power, g, number of equality rows) of the physical variables w; every
        per-point function is mapped over the nodes (one SX function, expanded by nlpsol)."""
        dyn, N, K = self.dynamics, self.n_intervals, self.degree
        fn = dyn.functions()
        head, nz, _ = self._layout()
        T, d = w[0], w[1:head]
        Z = ca.reshape(w[head:head + nz], dyn.n_state, N * (K + 1))
        U = ca.reshape(w[head + nz:], dyn.n_control, N)
        colloc, continuity, mean_power = collocation_residuals(
            fn, T, Z, U, p, d, self.tau, self._state_scale)
        n_n = N * (K + 1)
        Un = ca.mtimes(U, ca.DM(np.kron(np.eye(N), np.ones((1, K + 1))))) if dyn.n_control \
            else ca.MX(0, n_n)
        phase = fn["phase"](Z[:, 0], p)
        path = fn["path"].map(n_n)(Z, Un, ca.repmat(p, 1, n_n), ca.repmat(d, 1, n_n))
        g = ca.vertcat(ca.vec(colloc), ca.vec(continuity), ca.vec(phase), ca.vec(path))
        return mean_power, g, colloc.numel() + continuity.numel() + phase.numel()

    # --- solving -----------------------------------------------------------------------------

    def _initial_point(self, guess: CycleGuess) -> np.ndarray:
        dyn = self.dynamics
        T = float(guess.period_s)
        if not (math.isfinite(T) and T > 0):
            raise ValueError(f"guess.period_s must be finite and > 0 s, got {guess.period_s!r}")
        t = np.asarray(guess.time_s, dtype=float).ravel()
        xs = np.asarray(guess.states, dtype=float)
        if xs.shape != (t.size, dyn.n_state) or t.size < 2:
            raise ValueError(f"guess.states must be {t.size} × {dyn.n_state} (one row per "
                             f"guess.time_s sample), got shape {xs.shape}")
        nodes = self.node_times(T)
        Z = np.column_stack([np.interp(nodes, t, xs[:, i], period=T) for i in range(xs.shape[1])])
        mid = T * (np.arange(self.n_intervals) + 0.5) / self.n_intervals
        if dyn.n_control and guess.controls is not None:
            us = np.asarray(guess.controls, dtype=float).reshape(t.size, dyn.n_control)
            U = np.column_stack([np.interp(mid, t, us[:, i], period=T)
                                 for i in range(dyn.n_control)])
        else:
            U = np.zeros((self.n_intervals, dyn.n_control))
        design = np.zeros(dyn.n_design) if guess.design is None else _bounds(
            "guess.design", guess.design, dyn.n_design, 0.0)
        return np.concatenate([[T], design, Z.ravel(), U.ravel()])

    def _variable_bounds(self, period_bounds_s, design_lower, design_upper):
        dyn = self.dynamics
        t_lo, t_hi = (float(v) for v in period_bounds_s)
        if not (0 < t_lo <= t_hi < math.inf):
            raise ValueError(f"period_bounds_s must satisfy 0 < T_min <= T_max < inf (s), got "
                             f"{period_bounds_s!r}")
        n_nodes = self.n_intervals * (self.degree + 1)
        lo = [[t_lo], _bounds("design_lower", design_lower, dyn.n_design, -NO_BOUND),
              np.tile(_bounds("state_lower", dyn.state_lower, dyn.n_state, -NO_BOUND), n_nodes),
              np.tile(_bounds("control_lower", dyn.control_lower, dyn.n_control, -NO_BOUND),
                      self.n_intervals)]
        hi = [[t_hi], _bounds("design_upper", design_upper, dyn.n_design, NO_BOUND),
              np.tile(_bounds("state_upper", dyn.state_upper, dyn.n_state, NO_BOUND), n_nodes),
              np.tile(_bounds("control_upper", dyn.control_upper, dyn.n_control, NO_BOUND),
                      self.n_intervals)]
        return np.concatenate(lo), np.concatenate(hi)

    def solve(self, parameters, guess: CycleGuess | OrbitResult, period_bounds_s,
              design_lower=None, design_upper=None) -> OrbitResult:
        """Solve for ``parameters`` (n_p) from ``guess``.

        Raises NotConvergedError unless IPOPT reports Solve_Succeeded.

        Parameters
        ----------
        parameters : array_like
            p (n_p).
        guess : CycleGuess or OrbitResult
            A :class:`CycleGuess` (cold start, zero multipliers) or a previous :class:`OrbitResult`
            of this NLP (warm start: its primal point and both multiplier vectors).
        period_bounds_s : tuple of float
            (T_min, T_max) in s; equal values fix the period.
        design_lower, design_upper : array_like, optional
            Bounds on d.

        Returns
        -------
        OrbitResult
            The converged cycle.
        """
        dyn = self.dynamics
        p = _bounds("parameters", parameters, dyn.n_parameter, 0.0)
        if not np.all(np.isfinite(p)):
            raise ValueError(f"parameters must be finite, got {parameters!r}")
        lbx, ubx = self._variable_bounds(period_bounds_s, design_lower, design_upper)
        args = {"p": p, "lbx": lbx / self._w_scale, "ubx": ubx / self._w_scale,
                "lbg": self._lbg, "ubg": self._ubg}
        if isinstance(guess, OrbitResult):
            if guess.primal.shape != lbx.shape or guess.lam_g.shape != self._lbg.shape:
                raise ValueError("guess is an OrbitResult of a different NLP (sizes differ)")
            args.update(x0=guess.primal / self._w_scale, lam_x0=guess.lam_x,
                        lam_g0=guess.lam_g)
        elif isinstance(guess, CycleGuess):
            args.update(x0=np.clip(self._initial_point(guess), lbx, ubx) / self._w_scale)
        else:
            raise ValueError(f"guess must be a CycleGuess or an OrbitResult, got {guess!r}")
        start = time.perf_counter()
        sol = self._solver(**args)
        wall = time.perf_counter() - start
        stats = self._solver.stats()
        self.last_stats = stats
        status = str(stats.get("return_status", "unknown"))
        iterations = int(stats.get("iter_count", -1))
        if status != "Solve_Succeeded":
            raise NotConvergedError("periodic orbit (IPOPT)", status,
                                    f"{iterations} iterations, p = {p.tolist()}")
        return self._result(sol, p, lbx, ubx, status, iterations, wall)

    def _result(self, sol, p, lbx, ubx, status, iterations, wall) -> OrbitResult:
        dyn, N, K = self.dynamics, self.n_intervals, self.degree
        head, nz, _ = self._layout()
        w_scaled = np.asarray(sol["x"]).ravel()
        w = w_scaled * self._w_scale
        T = float(w[0])
        Z = w[head:head + nz].reshape(N * (K + 1), dyn.n_state)
        starts = Z[:: K + 1]
        U = w[head + nz:].reshape(N, dyn.n_control)
        g = np.asarray(self._g(w_scaled, p)).ravel()
        violation = max(float(np.max(np.maximum(self._lbg - g, g - self._ubg), initial=0.0)),
                        float(np.max(np.maximum(lbx - w, w - ubx), initial=0.0)))
        return OrbitResult(
            status=status, period_s=T, time_s=T * np.arange(N + 1) / N,
            states=np.vstack([starts, starts[:1]]), collocation_time_s=self.node_times(T),
            collocation_states=Z, controls=U, design=w[1:head].copy(), parameters=p.copy(),
            mean_power_W=float(self._mean_power(w_scaled, p)), iterations=iterations, wall_s=wall,
            constraint_violation=violation, primal=w, lam_x=np.asarray(sol["lam_x"]).ravel(),
            lam_g=np.asarray(sol["lam_g"]).ravel())
