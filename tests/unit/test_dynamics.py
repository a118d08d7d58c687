"""Physics checks of the 6-DOF working-body model (sailopt.physics.dynamics) and of the planar
model (sailopt.physics.planar) at single states: no time integration here."""

import dataclasses
import math

import casadi as ca
import numpy as np
import pytest

from sailopt.physics import dynamics as D
from sailopt.physics import planar as P
from sailopt.physics.aero import RingWingAero, SeedConstantAero
from sailopt.physics.body import GRAVITY_M_S2, MassProperties
from sailopt.physics.energy import energies, powers
from sailopt.physics.legs import LegModel
from sailopt.physics.platform_geometry import PlatformGeometry
from sailopt.physics.rotations import (
    angular_velocity_rad_s,
    rotation_from_rpy,
    rpy_rates_rad_s,
    skew,
    tilt_rotation,
)

RHO = 1.225


def make_model(aero=None, home_yaw_rad=math.pi / 3, inertia=(1200.0, 1200.0, 30.0),
               damping_step=20.0, **changes) -> D.StationModel:
    """Station of 120 kg on a 10 m mast; ``damping_step`` (N·s/m) makes the legs unequal."""
    geom = PlatformGeometry.octahedral(1.2, 2.4, 1.0, home_yaw_rad)
    legs = [LegModel(5e4, float(L) + 0.006, damping_N_s_m=400.0 + damping_step * i,
                     friction_N=4.0, friction_speed_m_s=0.02)
            for i, L in enumerate(geom.home_leg_lengths_m)]
    mass = MassProperties(120.0, 4.0, np.diag(inertia), ())
    model = D.StationModel(geom, legs, mass, aero or RingWingAero(), 10.0, 9.0)
    return dataclasses.replace(model, **changes) if changes else model


def random_inputs(seed: int):
    rng = np.random.default_rng(seed)
    x = np.concatenate([[0.01, -0.02, 1.01], rng.normal(size=3) * 0.05,
                        rng.normal(size=3) * 0.2, rng.normal(size=3) * 0.1])
    u = np.concatenate([[rng.uniform(0.2, 1.0)], rng.normal(size=6) * 0.005])
    wind = np.array([rng.uniform(2.0, 8.0), rng.uniform(-np.pi, np.pi)])
    return x, u, wind


@pytest.mark.parametrize("symbol", [ca.SX, ca.MX])
def test_numpy_and_casadi_agree(symbol):
    """state_derivative, energies and powers written once: the CasADi graph evaluated at a random
    state equals the numpy evaluation to round-off."""
    model = make_model()
    X, U, W = symbol.sym("x", 12), symbol.sym("u", 7), symbol.sym("w", 2)
    rates = np.array([0.01, -0.02, 0.0, 0.03, 0.0, 0.005])
    f = ca.Function("f", [X, U, W], [D.state_derivative(model, X, U, W),
                                     ca.vertcat(*energies(model, X, U)),
                                     ca.vertcat(*powers(model, X, U, W, rates))])
    for seed in range(3):
        x, u, w = random_inputs(seed)
        xdot, e, p = (np.asarray(v).ravel() for v in f(x, u, w))
        np.testing.assert_allclose(xdot, D.state_derivative(model, x, u, w), rtol=1e-12,
                                   atol=1e-11)
        np.testing.assert_allclose(e, list(energies(model, x, u)), rtol=1e-12)
        np.testing.assert_allclose(p, list(powers(model, x, u, w, rates)), rtol=1e-12,
                                   atol=1e-12)


def test_casadi_jacobian_matches_central_differences():
    """∂ẋ/∂(x, u, wind) from CasADi's AD equals central differences (step 1e-6, error O(h²))."""
    model = make_model()
    z = ca.SX.sym("z", 21)
    f = ca.Function("f", [z], [D.state_derivative(model, z[:12], z[12:19], z[19:21])])
    jac = ca.Function("j", [z], [ca.jacobian(f(z), z)])
    x, u, w = random_inputs(7)
    z0 = np.concatenate([x, u, w])
    J = np.asarray(jac(z0))
    h = 1e-6
    fd = np.column_stack([(np.asarray(f(z0 + h * e)) - np.asarray(f(z0 - h * e))).ravel()
                          / (2 * h) for e in np.eye(21)])
    np.testing.assert_allclose(J, fd, rtol=1e-5, atol=1e-5 * np.max(np.abs(J)))


def test_accelerations_solve_the_newton_euler_system():
    """The block elimination solves [[mI, −m[r]×], [m[r]×, I_p]]·[a_p; ω̇] =
    [F − mω×(ω×r); M_p − ω×(I_p ω)], I_p = I_c + m[r]×ᵀ[r]× (built here from scratch)."""
    model = make_model()
    x, u, w = random_inputs(3)
    motion = D.motion_from_state(x)
    m = model.mass.mass_kg
    R, omega = motion.R, motion.omega_rad_s
    r = R @ np.array([0.0, 0.0, model.mass.com_height_m])
    Ic = R @ model.mass.inertia_com_kg_m2 @ R.T
    Ip = Ic + m * (r @ r * np.eye(3) - np.outer(r, r))
    wrench = D.body_loads(model, motion, u, w).total
    rhs = np.concatenate([wrench[:3] - m * np.cross(omega, np.cross(omega, r)),
                          wrench[3:] - np.cross(omega, Ip @ omega)])
    M = np.block([[m * np.eye(3), -m * skew(r)], [m * skew(r), Ip]])
    np.testing.assert_allclose(D.mass_matrix(model, R), M, rtol=1e-14, atol=1e-10)
    acc = np.concatenate(D.accelerations(model, motion, wrench))
    np.testing.assert_allclose(M @ acc, rhs, rtol=1e-10, atol=1e-9 * np.max(np.abs(rhs)))
    assert np.min(np.linalg.eigvalsh(M)) > 0


def test_free_body_conserves_angular_momentum_and_falls_at_g():
    """With massless-spring legs (k = c = F_c = 0) and no aerodynamic force the only load is the
    weight at the mass centre: dH_c/dt = d(I_c ω)/dt = ω × (I_c ω) + I_c ω̇ = 0 and
    a_c = a_p + ω̇ × r + ω × (ω × r) = −g ẑ."""
    model = make_model(SeedConstantAero(0.0, 0.0), inertia=(1200.0, 1100.0, 30.0))
    model = dataclasses.replace(model, legs=[LegModel(0.0, 1.0)] * 6)
    x, u, w = random_inputs(11)
    x[9:12] = [0.4, -0.3, 2.0]  # a fast spin about a tilted axis: gyroscopic terms matter
    xdot = D.state_derivative(model, x, u, w)
    R = D.motion_from_state(x).R
    omega, omega_dot = x[9:12], xdot[9:12]
    Ic = R @ model.mass.inertia_com_kg_m2 @ R.T
    np.testing.assert_allclose(np.cross(omega, Ic @ omega) + Ic @ omega_dot, 0.0, atol=1e-10)
    r = R[:, 2] * model.mass.com_height_m
    a_c = xdot[6:9] + np.cross(omega_dot, r) + np.cross(omega, np.cross(omega, r))
    np.testing.assert_allclose(a_c, [0.0, 0.0, -GRAVITY_M_S2], atol=1e-12)


def test_energy_rate_equals_power_balance():
    """dE/dt = ∂E/∂x·ẋ + ∂E/∂l_c·l̇_c (CasADi AD) equals P_aero − P_PTO − P_friction + P_preload
    at a random state: the powers are the exact energy flows of the equations of motion."""
    model = make_model()
    X, U, W, Lr = ca.SX.sym("x", 12), ca.SX.sym("u", 7), ca.SX.sym("w", 2), ca.SX.sym("lr", 6)
    E = energies(model, X, U).total_J
    dE = ca.jtimes(E, ca.vertcat(X, U), ca.vertcat(D.state_derivative(model, X, U, W),
                                                    0.0, Lr))
    pw = powers(model, X, U, W, Lr)
    f = ca.Function("f", [X, U, W, Lr], [dE, pw.aero_W - pw.pto_W - pw.friction_W + pw.preload_W,
                                          pw.pto_W])
    for seed in range(3):
        x, u, w = random_inputs(seed)
        lr = np.random.default_rng(seed).normal(size=6) * 0.01
        lhs, rhs, pto = (float(v) for v in f(x, u, w, lr))
        assert pto > 0
        assert lhs == pytest.approx(rhs, rel=1e-10, abs=1e-9)


def test_attitude_kinematics_inverse_and_finite_difference():
    """ω = E(rpy)·rpẏ is the angular velocity of R(t): [ω]× = Ṙ Rᵀ (central difference), and
    rpy_rates_rad_s inverts it."""
    rpy = np.array([0.2, -0.3, 1.1])
    rates = np.array([0.5, -0.2, 0.7])
    omega = angular_velocity_rad_s(rpy, rates)
    np.testing.assert_allclose(rpy_rates_rad_s(rpy, omega), rates, rtol=1e-13)
    h = 1e-6
    Rdot = (rotation_from_rpy(*(rpy + h * rates)) - rotation_from_rpy(*(rpy - h * rates))) / (2 * h)
    np.testing.assert_allclose(Rdot @ rotation_from_rpy(*rpy).T, skew(omega), atol=1e-9)


def test_still_air_lean_gives_positive_incidence_upward_lift():
    """At rest, no shear, mast leaning downwind by φ (tilt convention of rotations.tilt_rotation):
    the apparent wind is V d̂, θ = asin(d̂·n) = φ, drag ½ρSuC_D V² along d̂, lift ½ρSuC_L V² up;
    leaning upwind mirrors the incidence and the lift. Tolerances: the speed regularisation
    √(|w|² + ε²), ε = 1e-3 m/s, changes the result by ≈ ε²/V² ≈ 3e-8."""
    aero = RingWingAero()
    model = make_model(aero, shear_exponent=0.0)
    alpha, V, u = 0.7, 6.0, 0.8
    d = np.array([-np.sin(alpha), np.cos(alpha), 0.0])
    for phi in (0.08, -0.08):
        motion = D.BodyMotion(np.array([0, 0, 1.0]), tilt_rotation(alpha, phi), np.zeros(3),
                              np.zeros(3))
        load = D.aerodynamic_load(model, motion, u, [V, alpha])
        assert load.incidence_rad == pytest.approx(phi, rel=1e-7)
        c_lift, c_drag = aero.coefficients(phi)
        q = 0.5 * RHO * 10.0 * u * V**2
        expected = q * (c_drag * d + c_lift * np.array([0.0, 0.0, 1.0]))
        np.testing.assert_allclose(load.force_N, expected, rtol=1e-6, atol=1e-9)
    assert np.sign(c_lift) == -1  # the last case leaned upwind


def test_shear_and_relative_wind_enter_the_drag():
    """Drag-only constant C_D, mast upright, centroid moving downwind at v: the force is
    ½ρSuC_D (V(z) − v)² d̂ with V(z) = V ((base + z_ac)/z_ref)^a (Hellman), to the
    regularisation's ε²/V² ≈ 1e-7."""
    model = make_model(SeedConstantAero(0.0, 1.24), shear_exponent=0.2,
                       shear_reference_height_m=10.0, base_height_m=0.5)
    alpha, V, v = 0.3, 5.0, 0.7
    d = np.array([-np.sin(alpha), np.cos(alpha), 0.0])
    motion = D.BodyMotion(np.array([0, 0, 1.0]), np.eye(3), v * d, np.zeros(3))
    load = D.aerodynamic_load(model, motion, 0.6, [V, alpha])
    v_site = V * ((0.5 + 1.0 + 9.0) / 10.0) ** 0.2
    np.testing.assert_allclose(load.force_N, 0.5 * RHO * 10 * 0.6 * 1.24 * (v_site - v) ** 2 * d,
                               rtol=1e-7, atol=1e-12)


def test_fold_reduces_windage_above_fold_speed():
    """u_eff = u_f + (u − u_f)(1 − σ((V − V_fold)/w)): ≈ u well below V_fold, ≈ u_f above, the
    midpoint at V_fold."""
    model = make_model(folded_windage=0.05)
    assert D.effective_windage(model, 0.8, 5.0) == pytest.approx(0.8, abs=1e-12)
    assert D.effective_windage(model, 0.8, 30.0) == pytest.approx(0.05, abs=1e-8)
    assert D.effective_windage(model, 0.8, 20.0) == pytest.approx(0.425, rel=1e-12)


def test_planar_model_equals_3d_model_in_a_symmetry_plane():
    """Wind along a mirror plane of the platform, state in that plane: the 3-D accelerations lie
    in the plane (no lateral, roll-about-wind or yaw acceleration) and equal the planar model's
    ÿ, z̈, φ̈ (different formulations: 2-D Newton–Euler about S, 2-D aerodynamics). Needs equal
    legs: unequal dampers would break the mirror symmetry."""
    model = make_model(damping_step=0.0)
    alpha = P.symmetric_wind_directions_rad(model.geometry)[0]
    s = np.array([0.004, 1.003, 0.05, 0.03, -0.01, 0.08])
    u = D.controls_vector(0.7, 0.003)
    x = P.embed_planar_state(alpha, s)
    np.testing.assert_allclose(P.project_to_plane(alpha, x), s, atol=1e-15)
    xdot = D.state_derivative(model, x, u, [5.0, alpha])
    d = np.array([-np.sin(alpha), np.cos(alpha), 0.0])
    axis = np.cross([0, 0, 1.0], d)
    sdot = P.planar_state_derivative(model, alpha, s, u, 5.0)
    np.testing.assert_allclose([xdot[6:9] @ d, xdot[8], xdot[9:12] @ axis], sdot[3:], rtol=1e-11)
    assert abs(xdot[6:9] @ axis) < 1e-12 and np.linalg.norm(np.cross(xdot[9:12], axis)) < 1e-12


def test_symmetric_wind_directions_of_the_octahedral_platform():
    """Default octahedral (home yaw π/3): lower nodes at 0°, 120°, 240°, upper at 60°, 180°,
    300°, each lower node joined to its two neighbours: mirror planes every 60°, i.e. downwind
    azimuths 0°, 60°, … and α = azimuth − 90° = 30° + k·60°. A skewed home yaw has none."""
    alphas = P.symmetric_wind_directions_rad(make_model().geometry)
    np.testing.assert_allclose(np.degrees(alphas), 30.0 + 60.0 * np.arange(6), atol=1e-9)
    assert P.symmetric_wind_directions_rad(make_model(home_yaw_rad=0.9).geometry) == []


def test_bad_inputs_raise_value_errors():
    model = make_model()
    x, u, w = random_inputs(0)
    with pytest.raises(ValueError, match="windage"):
        D.state_derivative(model, x, np.concatenate([[1.5], u[1:]]), w)
    with pytest.raises(ValueError, match="x must be"):
        D.state_derivative(model, x[:11], u, w)
    with pytest.raises(ValueError, match="wind speed"):
        D.state_derivative(model, x, u, [-1.0, 0.0])
    with pytest.raises(ValueError, match="sail_area_m2"):
        dataclasses.replace(model, sail_area_m2=0.0)
    with pytest.raises(ValueError, match="legs"):
        dataclasses.replace(model, legs=model.legs[:5])
    with pytest.raises(ValueError, match="inertia"):
        dataclasses.replace(model, mass=MassProperties(1.0, 1.0, np.zeros((3, 3)), ()))
