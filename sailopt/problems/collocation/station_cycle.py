""":class:`PeriodicOrbitProblem`: the core of :mod:`sailopt.problems.collocation.periodic`
specialised to the station (:mod:`sailopt.physics.dynamics` or the planar model of
:mod:`sailopt.physics.planar`): windage free per interval or given by a windage law, constant
preloads, steady wind p = [V (m/s), α (rad), l_c (6, m)], objective the electrical PTO power
Σ η c L̇² (legs module), tilt ≤ β and leg strokes as path constraints
(:func:`station_cycle_dynamics`), started from a time-domain run (:func:`simulation_guess`).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from sailopt.errors import NotConvergedError
from sailopt.physics.dynamics import (
    STATE_NAMES,
    STATE_SIZE,
    StationModel,
    controls_vector,
    motion_from_state,
    state_derivative,
)
from sailopt.physics.legs import electrical_power_W
from sailopt.physics.planar import (
    PLANAR_STATE_NAMES,
    PLANAR_STATE_SIZE,
    planar_motion,
    planar_state_derivative,
    project_to_plane,
)
from sailopt.physics.platform import jacobian, leg_lengths_m
from sailopt.physics.rotations import downwind_unit_vector
from sailopt.problems.collocation.periodic import (
    NO_BOUND,
    CycleDynamics,
    CycleGuess,
    OrbitResult,
    PeriodicCollocation,
)
from sailopt.problems.simulation import StationSimulator, simulate_planar, static_equilibrium
from sailopt.problems.windage_laws import WindageLaw, downwind_speed_m_s, in_phase_windage_law

PLANAR_STATE_SCALE = (0.01, 0.001, 0.05, 0.02, 0.01, 0.1)
"""Nominal swing magnitudes of the planar state (m, m, rad, m/s, m/s, rad/s) for NLP scaling."""
STATE_SCALE = (0.01, 0.01, 0.001, 0.05, 0.05, 0.01, 0.02, 0.02, 0.01, 0.1, 0.1, 0.02)
"""Nominal swing magnitudes of the 12-state (m, rad, m/s, rad/s) for NLP scaling."""
STATION_PARAMETERS = ("wind_speed_m_s", "wind_direction_rad", *(f"preload_{i + 1}_m"
                                                                  for i in range(6)))


def _station_motion(model, planar_alpha_rad, x):
    return motion_from_state(x) if planar_alpha_rad is None else planar_motion(planar_alpha_rad, x)


def _leg_rates_and_lengths(model, motion):
    L = leg_lengths_m(model.geometry, motion.p_m, motion.R)
    J = jacobian(model.geometry, motion.p_m, motion.R)
    return L, ca.mtimes(J, ca.vertcat(motion.v_m_s, motion.omega_rad_s))


def station_cycle_dynamics(model: StationModel, windage_law: WindageLaw | None = None,
                           planar_alpha_rad: float | None = None,
                           tilt_max_rad: float = math.radians(10.0)) -> CycleDynamics:
    """The station as a :class:`CycleDynamics`.

    The 12-state model (or, with ``planar_alpha_rad``, the planar 6-state model in the plane of
    that wind direction, then p[1] is ignored), p = [V (m/s), α (rad), l_c (6, m)], control
    u ∈ [u_min, 1] if ``windage_law`` is None else u = law(model, motion, wind) and no control;
    power the electrical Σ η_i c_i L̇_i² (W, legs module); phase ψ = v_dw(x(0)) = 0, the downwind
    speed of the aerodynamic centre (the cycle starts at a turning point); path: the mast tilt ≤
    ``tilt_max_rad`` (β, seed 000 §3.1: ±10°) as cos(tilt) ≥ cos β (smooth where |φ| is not)
    and every leg length within [length_min_m, length_max_m] of its LegModel.

    Parameters
    ----------
    model : StationModel
        The station.
    windage_law : callable, optional
        law(model, motion, wind) → u (-); None leaves the windage free.
    planar_alpha_rad : float, optional
        Wind direction in rad of the planar model.
    tilt_max_rad : float, optional
        β in rad, in (0, π/2).

    Returns
    -------
    CycleDynamics
        The problem's ingredients.
    """
    if not isinstance(model, StationModel):
        raise ValueError(f"model must be a StationModel, got {model!r}")
    if not (math.isfinite(tilt_max_rad) and 0 < tilt_max_rad < 0.5 * math.pi):
        raise ValueError(f"tilt_max_rad must lie in (0, π/2) rad, got {tilt_max_rad!r}")
    if planar_alpha_rad is not None:
        planar_alpha_rad = float(planar_alpha_rad)
        if not math.isfinite(planar_alpha_rad):
            raise ValueError(f"planar_alpha_rad must be finite (rad), got {planar_alpha_rad!r}")
    planar = planar_alpha_rad is not None
    nx = PLANAR_STATE_SIZE if planar else STATE_SIZE
    free = windage_law is None

    def windage(x, u, p):
        if free:
            return u[0]
        return windage_law(model, _station_motion(model, planar_alpha_rad, x), p[0:2])

    def rhs(x, u, p, d, t):
        controls = ca.vertcat(windage(x, u, p), p[2:8])
        if planar:
            return planar_state_derivative(model, planar_alpha_rad, x, controls, p[0])
        return state_derivative(model, x, controls, p[0:2])

    def power(x, u, p, d, t):
        _, rates = _leg_rates_and_lengths(model, _station_motion(model, planar_alpha_rad, x))
        return sum(electrical_power_W(leg, rates[i]) for i, leg in enumerate(model.legs))

    def phase(x, p):
        wind = ca.vertcat(p[0], planar_alpha_rad if planar else p[1])
        return downwind_speed_m_s(model, _station_motion(model, planar_alpha_rad, x), wind)

    def path(x, u, p, d):
        motion = _station_motion(model, planar_alpha_rad, x)
        lengths, _ = _leg_rates_and_lengths(model, motion)
        return ca.vertcat(motion.R[2, 2], lengths)

    lower = (math.cos(tilt_max_rad), *(leg.length_min_m for leg in model.legs))
    upper = (1.0, *(min(leg.length_max_m, NO_BOUND) for leg in model.legs))
    return CycleDynamics(
        rhs=rhs, power_W=power, n_state=nx, n_control=1 if free else 0, n_parameter=8,
        phase=phase, path=path, path_lower=lower, path_upper=upper,
        control_lower=(model.windage_min,) if free else None,
        control_upper=(1.0,) if free else None, time_invariant=True,
        state_names=PLANAR_STATE_NAMES if planar else STATE_NAMES,
        state_scale=PLANAR_STATE_SCALE if planar else STATE_SCALE)


def _upward_crossings(time_s: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Times (s) where ``values`` crosses zero from below, linearly interpolated."""
    i = np.nonzero((values[:-1] < 0) & (values[1:] >= 0))[0]
    frac = values[i] / (values[i] - values[i + 1])
    return time_s[i] + frac * (time_s[i + 1] - time_s[i])


def simulation_guess(dynamics: CycleDynamics, model: StationModel, wind_speed_m_s: float,
                     wind_direction_rad: float, preloads_m=0.0,
                     planar_alpha_rad: float | None = None,
                     windage_law: WindageLaw | None = None, duration_s: float = 90.0,
                     step_s: float = 0.01, kick_rad_s: float = 0.05) -> CycleGuess:
    """Initial cycle from a time-domain run.

    RK4 (:mod:`sailopt.problems.simulation`) with the windage law (default
    :func:`in_phase_windage_law`) for ``duration_s`` from the static equilibrium plus a tilt-rate
    kick; the last cycle between two upward zero crossings of the phase function ψ = v_dw is the
    guess (period = their distance). If the dynamics has a windage control, its guess is the law's
    windage along that cycle. Raises NotConvergedError when the run does not oscillate (fewer than
    two crossings).

    Parameters
    ----------
    dynamics : CycleDynamics
        The problem the guess is for.
    model : StationModel
        The station.
    wind_speed_m_s : float
        Steady wind V in m/s.
    wind_direction_rad : float
        Direction α in rad.
    preloads_m : float or array_like, optional
        Constant preloads l_c in m (a scalar or 6).
    planar_alpha_rad : float, optional
        Wind direction in rad of the planar model.
    windage_law : callable, optional
        The law run in the simulation.
    duration_s, step_s : float, optional
        Run length and RK4 step in s.
    kick_rad_s : float, optional
        The initial tilt rate in rad/s.

    Returns
    -------
    CycleGuess
        The guess.
    """
    law = windage_law or in_phase_windage_law(0.05)
    n = int(round(duration_s / step_s))
    lc = controls_vector(1.0, preloads_m)[1:]
    x_eq = static_equilibrium(model, lc, wind_speed_m_s, wind_direction_rad)
    if planar_alpha_rad is None:
        axis = np.cross([0.0, 0.0, 1.0], downwind_unit_vector(wind_direction_rad))
        x0 = np.concatenate([x_eq[:9], kick_rad_s * axis])
        traj = StationSimulator(model, law).simulate(x0, step_s, n, wind_speed_m_s,
                                                     wind_direction_rad, lc).state
    else:
        s0 = project_to_plane(planar_alpha_rad, x_eq)
        s0[5] = kick_rad_s
        _, traj = simulate_planar(model, planar_alpha_rad, s0, step_s, n, wind_speed_m_s, lc,
                                  law)
    t = step_s * np.arange(n + 1)
    wind = np.array([wind_speed_m_s, wind_direction_rad])
    x = ca.SX.sym("x", dynamics.n_state)
    motion = _station_motion(model, planar_alpha_rad, x)
    along = ca.Function("phase_and_windage", [x], [downwind_speed_m_s(model, motion, wind),
                                                   law(model, motion, wind)]).map(n + 1)
    v_dw, u = (np.asarray(a).ravel() for a in along(traj.T))
    crossings = _upward_crossings(t, v_dw)
    if crossings.size < 2:
        raise NotConvergedError("initial guess", "the simulated motion does not oscillate",
                                f"V = {wind_speed_m_s} m/s over {duration_s} s")
    t_a, t_b = crossings[-2], crossings[-1]
    keep = (t >= t_a) & (t <= t_b)
    return CycleGuess(period_s=float(t_b - t_a), time_s=t[keep] - t_a, states=traj[keep],
                      controls=u[keep, None] if dynamics.n_control else None)


class PeriodicOrbitProblem:
    """The station's power cycle NLP, built once; :meth:`solve` per wind speed.

    :func:`station_cycle_dynamics` on :class:`PeriodicCollocation`.

    Parameters
    ----------
    model : StationModel
        The station.
    n_intervals, degree : int, optional
        Collocation intervals and degree.
    windage_law : callable, optional
        None: windage free per interval in [u_min, 1]; else the law fixes it (then the orbit is an
        autonomous limit cycle and the NLP only locates it).
    scheme : str, optional
        "radau" or "legendre".
    planar_alpha_rad : float, optional
        Wind direction in rad of the planar model.
    tilt_max_rad : float, optional
        Largest mast tilt in rad.
    period_bounds_s : tuple of float, optional
        Bounds of the free period in s.
    power_scale_W : float, optional
        Scales the objective (W).
    guess_duration_s : float, optional
        The simulation that makes a cold guess, in s.
    ipopt_options : dict, optional
        IPOPT options over :data:`~sailopt.problems.collocation.periodic.IPOPT_DEFAULTS`.
    """

    def __init__(self, model: StationModel, n_intervals: int = 50, degree: int = 3,
                 windage_law: WindageLaw | None = None, scheme: str = "radau",
                 planar_alpha_rad: float | None = None, tilt_max_rad: float = math.radians(10.0),
                 period_bounds_s=(1.0, 10.0), power_scale_W: float = 10.0,
                 guess_duration_s: float = 90.0, ipopt_options: dict | None = None):
        self.model = model
        self.windage_law = windage_law
        self.planar_alpha_rad = planar_alpha_rad
        self.period_bounds_s = tuple(float(v) for v in period_bounds_s)
        self.guess_duration_s = float(guess_duration_s)
        self.dynamics = station_cycle_dynamics(model, windage_law, planar_alpha_rad, tilt_max_rad)
        self.collocation = PeriodicCollocation(self.dynamics, n_intervals, degree, scheme,
                                               power_scale_W, ipopt_options)

    def parameters(self, wind_speed_m_s: float, wind_direction_rad: float,
                   preloads_m=0.0) -> np.ndarray:
        """p = [V (m/s), α (rad), l_c (6, m)], checked.

        Parameters
        ----------
        wind_speed_m_s : float
            Steady wind V in m/s.
        wind_direction_rad : float
            Direction α in rad.
        preloads_m : float or array_like, optional
            Constant preloads l_c in m (a scalar or 6).

        Returns
        -------
        numpy.ndarray
            p (8).
        """
        V, alpha = float(wind_speed_m_s), float(wind_direction_rad)
        if not (math.isfinite(V) and V >= 0):
            raise ValueError(f"wind_speed_m_s must be finite and >= 0 m/s, got {wind_speed_m_s!r}")
        if self.planar_alpha_rad is not None and abs(math.remainder(
                alpha - self.planar_alpha_rad, 2 * math.pi)) > 1e-12:
            raise ValueError(f"wind_direction_rad must equal the planar model's direction "
                             f"{self.planar_alpha_rad} rad, got {wind_direction_rad!r}")
        return np.concatenate([[V, alpha], controls_vector(1.0, preloads_m)[1:]])

    def initial_guess(self, wind_speed_m_s: float, wind_direction_rad: float,
                      preloads_m=0.0) -> CycleGuess:
        """:func:`simulation_guess` for this problem.

        Parameters
        ----------
        wind_speed_m_s : float
            Steady wind V in m/s.
        wind_direction_rad : float
            Direction α in rad.
        preloads_m : float or array_like, optional
            Constant preloads l_c in m (a scalar or 6).

        Returns
        -------
        CycleGuess
            The guess.
        """
        self.parameters(wind_speed_m_s, wind_direction_rad, preloads_m)
        return simulation_guess(self.dynamics, self.model, wind_speed_m_s, wind_direction_rad,
                                preloads_m, self.planar_alpha_rad, self.windage_law,
                                self.guess_duration_s)

    def solve(self, wind_speed_m_s: float, wind_direction_rad: float,
              guess: CycleGuess | OrbitResult | None = None, preloads_m=0.0) -> OrbitResult:
        """The cycle at steady wind, direction and constant preloads.

        Cold from a simulation (``guess`` None) or a given CycleGuess, warm from an OrbitResult
        (e.g. the neighbouring wind speed's). Raises NotConvergedError unless IPOPT succeeds.

        Parameters
        ----------
        wind_speed_m_s : float
            Steady wind V in m/s.
        wind_direction_rad : float
            Direction α in rad.
        guess : CycleGuess or OrbitResult, optional
            The start.
        preloads_m : float or array_like, optional
            Constant preloads l_c in m.

        Returns
        -------
        OrbitResult
            The converged cycle.
        """
        p = self.parameters(wind_speed_m_s, wind_direction_rad, preloads_m)
        if guess is None:
            guess = self.initial_guess(wind_speed_m_s, wind_direction_rad, preloads_m)
        return self.collocation.solve(p, guess, self.period_bounds_s)
