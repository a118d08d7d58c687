"""Periodic cycles by collocation (sailopt.problems.collocation.periodic, the station's in
sailopt.problems.collocation.station_cycle) and their Floquet certificates
(sailopt.problems.collocation.floquet): analytic oscillators first, then the benchmark station."""

import math

import casadi as ca
import numpy as np
import pytest
import scipy.linalg

from sailopt.bench.simulation import benchmark_station
from sailopt.errors import NotConvergedError
from sailopt.physics import planar as P
from sailopt.physics.dynamics import controls_vector
from sailopt.physics.energy import powers
from sailopt.physics.limits import drag_device_power_coefficient_max, wind_power_W
from sailopt.problems.collocation import floquet as F
from sailopt.problems.collocation.periodic import CycleDynamics, CycleGuess, PeriodicCollocation
from sailopt.problems.collocation.station_cycle import PeriodicOrbitProblem, station_cycle_dynamics
from sailopt.problems.simulation import simulate_planar
from sailopt.problems.windage_laws import in_phase_windage_law

# forced mass–spring–damper: m ẍ + (b + c) ẋ + k x = F0 sin ωt, c the PTO damping (design d[0])
MASS, STIFF, PARASITIC, FORCE, OMEGA = 2.0, 50.0, 0.5, 3.0, 3.0
PERIOD = 2 * math.pi / OMEGA


def _oscillator() -> CycleDynamics:
    def rhs(x, u, p, d, t):
        return ca.vertcat(x[1], (FORCE * ca.sin(OMEGA * t) - STIFF * x[0]
                                 - (PARASITIC + d[0]) * x[1]) / MASS)

    def power(x, u, p, d, t):
        return d[0] * x[1] ** 2
    return CycleDynamics(rhs, power, n_state=2, n_design=1, time_invariant=False)


def _oscillator_guess():
    t = np.linspace(0.0, PERIOD, 21)
    return CycleGuess(PERIOD, t, np.column_stack([0.01 * np.sin(OMEGA * t),
                                                  0.01 * OMEGA * np.cos(OMEGA * t)]), design=[1.0])


@pytest.fixture(scope="module")
def oscillator():
    return PeriodicCollocation(_oscillator(), 50, 3, "radau")


def _steady_amplitude_m(c):
    """X = F0 / √((k − mω²)² + ((b + c) ω)²), the steady-state amplitude of the forced oscillator."""
    return FORCE / math.hypot(STIFF - MASS * OMEGA**2, (PARASITIC + c) * OMEGA)


@pytest.mark.parametrize("scheme", ["radau", "legendre"])
def test_forced_oscillator_amplitude_and_absorbed_power(scheme):
    """Steady state x = X sin(ωt − ϕ) with X = F0/√((k − mω²)² + ((b + c)ω)²); the PTO absorbs
    (1/T)∫c ẋ² dt = c ω² X²/2. The collocated cycle (period fixed by the forcing, no phase
    condition) reproduces both to 1e-6 relative."""
    c = 4.0
    problem = PeriodicCollocation(_oscillator(), 50, 3, scheme)
    orbit = problem.solve([], _oscillator_guess(), (PERIOD, PERIOD), [c], [c])
    t = orbit.collocation_time_s
    basis = np.column_stack([np.sin(OMEGA * t), np.cos(OMEGA * t)])
    coef, *_ = np.linalg.lstsq(basis, orbit.collocation_states[:, 0], rcond=None)
    X = _steady_amplitude_m(c)
    assert np.hypot(*coef) == pytest.approx(X, rel=1e-6)
    assert orbit.mean_power_W == pytest.approx(0.5 * c * OMEGA**2 * X**2, rel=1e-6)
    assert orbit.period_s == pytest.approx(PERIOD, rel=1e-12)
    np.testing.assert_allclose(orbit.states[-1], orbit.states[0])


def test_optimal_pto_damping_of_a_forced_oscillator(oscillator):
    """P(c) = ½ c ω² F0² / ((k − mω²)² + (b + c)² ω²); dP/dc = 0 gives
    (k − mω²)² + b²ω² = c²ω², i.e. c* = √(b² + (k/ω − mω)²) (b = 0: c* = |k/ω − mω|, the
    classic impedance match), and P* = P(c*). The NLP with c free recovers both to 1e-4."""
    orbit = oscillator.solve([], _oscillator_guess(), (PERIOD, PERIOD), [0.0], [100.0])
    c_opt = math.sqrt(PARASITIC**2 + (STIFF / OMEGA - MASS * OMEGA) ** 2)
    assert orbit.design[0] == pytest.approx(c_opt, rel=1e-4)
    p_opt = 0.5 * c_opt * OMEGA**2 * _steady_amplitude_m(c_opt) ** 2
    assert orbit.mean_power_W == pytest.approx(p_opt, rel=1e-4)
    for c in (0.5 * c_opt, 2.0 * c_opt):  # and it is a maximum
        assert 0.5 * c * OMEGA**2 * _steady_amplitude_m(c) ** 2 < orbit.mean_power_W


def test_floquet_multipliers_of_a_forced_linear_oscillator(oscillator):
    """For ẋ = A x + b(t) the variational equation is Φ̇ = A Φ, so M = exp(A T) and the
    multipliers are exp(λ_i T) with λ_i = eig(A), whatever the forcing; all inside the unit
    circle (damped), so the forced cycle is stable (not autonomous: no multiplier 1)."""
    c = 4.0
    orbit = oscillator.solve([], _oscillator_guess(), (PERIOD, PERIOD), [c], [c])
    A = np.array([[0.0, 1.0], [-STIFF / MASS, -(PARASITIC + c) / MASS]])
    M = F.monodromy(oscillator, orbit, steps_per_interval=20)
    np.testing.assert_allclose(M, scipy.linalg.expm(A * PERIOD), atol=1e-9)
    expected = np.exp(np.linalg.eigvals(A) * PERIOD)
    mu = F.floquet_multipliers(M)
    np.testing.assert_allclose(np.sort_complex(mu), np.sort_complex(expected), atol=1e-9)
    assert F.is_stable_limit_cycle(mu, autonomous=False)
    assert not F.is_stable_limit_cycle(mu, autonomous=True)  # no phase multiplier at 1
    assert F.orbit_closure_error(oscillator, orbit) < 1e-7


VDP_MU = 1.0
VDP_PERIOD_S = 6.663286859323130  # van der Pol μ = 1 (e.g. Grimshaw 1990; standard reference)


@pytest.fixture(scope="module")
def van_der_pol():
    def rhs(x, u, p, d, t):
        return ca.vertcat(x[1], VDP_MU * (1 - x[0] ** 2) * x[1] - x[0])

    dyn = CycleDynamics(rhs, lambda x, u, p, d, t: 0 * x[0], n_state=2,
                        phase=lambda x, p: x[1])
    problem = PeriodicCollocation(dyn, 60, 4, "legendre")
    t = np.linspace(0.0, 2 * math.pi, 41)
    guess = CycleGuess(2 * math.pi, t, np.column_stack([2 * np.cos(t), -2 * np.sin(t)]))
    return problem, problem.solve([], guess, (3.0, 12.0))


def test_van_der_pol_limit_cycle_period_and_multipliers(van_der_pol):
    """The autonomous van der Pol cycle (μ = 1) has T = 6.6632868593…; its monodromy has the
    phase multiplier 1 (to 1e-6) and, by Liouville (det M = exp ∫ tr ∂f/∂x dt), the other
    multiplier exp(∫₀ᵀ μ (1 − x₁²) dt) < 1 (computed here by the collocation quadrature, apart
    from the RK4 Jacobian chain): a stable limit cycle."""
    problem, orbit = van_der_pol
    assert orbit.period_s == pytest.approx(VDP_PERIOD_S, rel=1e-7)
    mu = F.floquet_multipliers(F.monodromy(problem, orbit, steps_per_interval=20))
    trivial = mu[np.argmin(np.abs(mu - 1))]
    other = mu[np.argmax(np.abs(mu - 1))]
    assert abs(trivial - 1) < 1e-6
    # Gauss–Legendre nodes: the quadrature weights of the collocation points, per interval
    tau = np.asarray(ca.collocation_points(4, "legendre"))
    weights = np.asarray(ca.collocation_coeff(list(tau))[2]).ravel()
    x1 = orbit.collocation_states[:, 0].reshape(60, 5)[:, 1:]
    trace_integral = orbit.period_s / 60 * np.sum(weights * VDP_MU * (1 - x1**2))
    assert other.real == pytest.approx(math.exp(trace_integral), rel=1e-5)
    assert abs(other) < 1
    assert F.is_stable_limit_cycle(mu, tol=1e-6)
    assert F.orbit_closure_error(problem, orbit) < 1e-8


def test_a_failed_solve_is_reported_not_returned(van_der_pol):
    """IPOPT stopped by max_iter: NotConvergedError with its status, never an OrbitResult."""
    problem, _ = van_der_pol
    stopped = PeriodicCollocation(problem.dynamics, 20, 3, ipopt_options={"max_iter": 2})
    t = np.linspace(0.0, 5.0, 11)
    guess = CycleGuess(5.0, t, np.column_stack([np.cos(t), -np.sin(t)]))
    with pytest.raises(NotConvergedError, match="Maximum_Iterations_Exceeded"):
        stopped.solve([], guess, (3.0, 12.0))
    assert stopped.last_stats["return_status"] == "Maximum_Iterations_Exceeded"


def test_bad_inputs_name_the_argument(oscillator):
    dyn = _oscillator()
    with pytest.raises(ValueError, match="n_intervals"):
        PeriodicCollocation(dyn, 1)
    with pytest.raises(ValueError, match="scheme"):
        PeriodicCollocation(dyn, 10, 3, "gauss")
    with pytest.raises(ValueError, match="period_bounds_s"):
        oscillator.solve([], _oscillator_guess(), (2.0, 1.0), [1.0], [1.0])
    with pytest.raises(ValueError, match="guess.states"):
        oscillator.solve([], CycleGuess(1.0, np.arange(3.0), np.zeros((4, 2))), (1.0, 1.0))
    with pytest.raises(ValueError, match="state_scale"):
        CycleDynamics(dyn.rhs, dyn.power_W, 2, state_scale=(1.0, 0.0))
    with pytest.raises(ValueError, match="multipliers"):
        F.is_stable_limit_cycle([])
    with pytest.raises(ValueError, match="monodromy_matrix"):
        F.floquet_multipliers(np.ones((2, 3)))


# --- the benchmark station, planar model in a mirror plane of the platform ---------------------

V_WIND = 6.0


@pytest.fixture(scope="module")
def station():
    model = benchmark_station()
    alpha = P.symmetric_wind_directions_rad(model.geometry)[0]
    return model, alpha


@pytest.fixture(scope="module")
def free_windage(station):
    model, alpha = station
    problem = PeriodicOrbitProblem(model, 30, 3, planar_alpha_rad=alpha)
    return problem, problem.solve(V_WIND, alpha)


def test_station_cycle_dynamics_match_the_physics_modules(station):
    """The NLP's functions are the physics modules': rhs = planar_state_derivative and, on the
    12-state, power = powers(...).electrical_W = Σ η c L̇² (evaluated on numbers)."""
    model, alpha = station
    p = np.concatenate([[V_WIND, alpha], np.full(6, 0.001)])
    s = np.array([0.004, 0.989, 0.03, -0.01, 0.002, 0.1])
    planar = station_cycle_dynamics(model, None, alpha).functions()
    ctrl = controls_vector(0.6, 0.001)
    np.testing.assert_allclose(np.asarray(planar["rhs"](s, 0.6, p, [], 0.0)).ravel(),
                               P.planar_state_derivative(model, alpha, s, ctrl, V_WIND),
                               rtol=1e-12, atol=1e-12)
    full = station_cycle_dynamics(model).functions()
    x = P.embed_planar_state(alpha, s) + np.array([0, 0, 0, 0.01, 0, 0.02, 0, 0.03, 0, 0, 0.1, 0])
    expected = powers(model, x, ctrl, p[:2]).electrical_W
    assert float(full["power"](x, 0.6, p, [], 0.0)) == pytest.approx(expected, rel=1e-12)


def test_station_power_cycle_converges_closes_and_respects_the_drag_bound(station,
                                                                         free_windage):
    """At V = 6 m/s the free-windage cycle converges; re-simulated by RK4 from x(0) over T it
    closes (|x(T) − x(0)| ≤ 1e-3 of the swing; the residue is the under-resolved ≈ 5 Hz heave),
    its electrical power is positive, re-integrates to the NLP's within 1e-3 and stays below
    the drag-device bound (4/27) C_F,max ½ρSV³ (C_F,max the largest |(C_L, C_D)| over
    incidence: no force coefficient along the wind can exceed it)."""
    model, _ = station
    problem, orbit = free_windage
    assert orbit.converged and orbit.constraint_violation < 1e-6
    swing = np.linalg.norm(np.ptp(orbit.states, axis=0))
    assert F.orbit_closure_error(problem, orbit) < 1e-3 * swing
    assert 1.0 < orbit.period_s < 10.0
    theta = np.linspace(-1.5, 1.5, 601)
    c_lift, c_drag = model.aero.coefficients(theta)
    bound = float(drag_device_power_coefficient_max(np.max(np.hypot(c_lift, c_drag)))
                  * wind_power_W(model.air_density_kg_m3, model.sail_area_m2, V_WIND))
    assert 0.0 < orbit.mean_power_W < bound
    assert np.all(np.abs(orbit.states[:, 2]) <= math.radians(10.0) + 1e-9)
    assert np.all((orbit.controls >= model.windage_min - 1e-9) & (orbit.controls <= 1 + 1e-9))


def test_warm_start_at_a_nearby_wind_speed_needs_fewer_iterations(station, free_windage):
    """Re-solving the built NLP at V + 0.3 m/s from the V solution (primal and multipliers)
    takes fewer IPOPT iterations than the cold solve from a simulation, and finds the same
    cycle (power to 1e-8 relative)."""
    _, alpha = station
    problem, orbit = free_windage
    warm = problem.solve(V_WIND + 0.3, alpha, guess=orbit)
    cold = problem.solve(V_WIND + 0.3, alpha)
    assert warm.iterations < cold.iterations
    assert warm.mean_power_W == pytest.approx(cold.mean_power_W, rel=1e-8)
    assert warm.mean_power_W > orbit.mean_power_W  # more wind, more power
    with pytest.raises(ValueError, match="wind_direction_rad"):
        problem.solve(V_WIND, alpha + 0.1)


def test_in_phase_law_cycle_is_a_stable_limit_cycle(station, free_windage):
    """With the windage fixed by the in-phase law the station is autonomous: the collocated
    cycle is its limit cycle, so the project's own time-domain integrator (simulate_planar)
    started on x(0) returns to it after T, the monodromy has the phase multiplier ≈ 1 and
    the others inside the unit circle; the free windage does at least as well as the law."""
    model, alpha = station
    law = in_phase_windage_law(0.05)
    problem = PeriodicOrbitProblem(model, 30, 3, windage_law=law, planar_alpha_rad=alpha)
    orbit = problem.solve(V_WIND, alpha)
    n = 600
    _, traj = simulate_planar(model, alpha, orbit.states[0], orbit.period_s / n, n, V_WIND, 0.0,
                              law)
    swing = np.linalg.norm(np.ptp(orbit.states, axis=0))
    assert np.linalg.norm(traj[-1] - orbit.states[0]) < 2e-3 * swing
    mu = F.floquet_multipliers(F.monodromy(problem, orbit))
    assert F.is_stable_limit_cycle(mu, tol=2e-3)
    assert orbit.mean_power_W <= free_windage[1].mean_power_W * (1 + 1e-9)


def test_3d_cycle_equals_the_planar_cycle_in_a_mirror_plane(station, free_windage):
    """In a mirror plane of the platform the 12-state model's motion stays in the plane, so the
    3-D NLP (tilt as cos(tilt) ≥ cos β, phase from the 3-D motion, guess from the 3-D
    simulator) finds the planar cycle: same period and power (1e-7) and the same start state."""
    model, alpha = station
    planar = free_windage[1]
    orbit = PeriodicOrbitProblem(model, 30, 3).solve(V_WIND, alpha)
    assert orbit.period_s == pytest.approx(planar.period_s, rel=1e-7)
    assert orbit.mean_power_W == pytest.approx(planar.mean_power_W, rel=1e-7)
    np.testing.assert_allclose(P.project_to_plane(alpha, orbit.states[0]), planar.states[0],
                               atol=1e-7)
    np.testing.assert_allclose(orbit.controls, planar.controls, atol=1e-6)
