"""Time-domain checks of sailopt.problems.simulation and sailopt.problems.linearize: energy
balance, mirror symmetry, free-decay frequency, aerodynamic damping, 3-D vs planar, RK4 vs
CVODES, statics."""

import dataclasses
import math

import numpy as np
import pytest

from sailopt.physics import dynamics as D
from sailopt.physics import planar as P
from sailopt.physics.aero import RingWingAero, SeedConstantAero
from sailopt.physics.body import GRAVITY_M_S2, MassProperties
from sailopt.physics.legs import LegModel
from sailopt.physics.limits import drag_device_power_coefficient_max, wind_power_W
from sailopt.physics.platform_geometry import PlatformGeometry
from sailopt.physics.rotations import tilt_rotation
from sailopt.problems import linearize as LZ
from sailopt.problems import simulation as S
from sailopt.problems import windage_laws as W

RHO = 1.225
AREA = 10.0


def make_model(aero=None, damping=400.0, friction=4.0, **changes) -> D.StationModel:
    """120 kg working body on a 10 m mast, six equal legs (so mirror symmetry holds)."""
    geom = PlatformGeometry.octahedral(1.2, 2.4, 1.0)
    legs = [LegModel(5e4, float(L) + 0.006, damping_N_s_m=damping, friction_N=friction,
                     friction_speed_m_s=0.02) for L in geom.home_leg_lengths_m]
    mass = MassProperties(120.0, 4.0, np.diag([1200.0, 1200.0, 30.0]), ())
    model = D.StationModel(geom, legs, mass, aero or RingWingAero(), AREA, 9.0)
    return dataclasses.replace(model, **changes) if changes else model


def plane_axes(alpha):
    d = np.array([-np.sin(alpha), np.cos(alpha), 0.0])
    return d, np.cross([0.0, 0.0, 1.0], d)


def test_energy_balance_closes_with_wind_damping_friction_and_ramped_preload():
    """d(T + V_g + V_legs)/dt = P_aero − P_PTO − P_friction + P_preload integrated by RK4
    (dt = 1 ms, 4 s, pulsating wind from a non-symmetric direction, in-phase windage law,
    preloads ramped differently per leg): the residual ΔE + W_PTO + W_fric − W_preload − W_aero
    stays below 1e-4 of the largest energy flow."""
    model = make_model()
    sim = S.StationSimulator(model, W.in_phase_windage_law(0.05))
    n, dt = 4000, 1e-3
    t = dt * np.arange(n + 1)
    ramp = np.clip((t - 1.0) / 2.0, 0.0, 1.0)
    preloads = np.outer(ramp, [0.004, 0.006, 0.002, 0.005, 0.003, 0.001])
    x0 = S.static_equilibrium(model, 0.0)
    x0[9:12] = [0.02, -0.03, 0.01]
    res = sim.simulate(x0, dt, n, 5.0 + 1.5 * np.sin(2 * np.pi * 0.4 * t), 0.4, preloads)
    flows = [res.aero_work_J, res.pto_work_J, res.friction_work_J, res.preload_work_J,
             res.mechanical_energy_J - res.mechanical_energy_J[0]]
    scale = max(np.max(np.abs(f)) for f in flows)
    assert min(abs(res.pto_work_J[-1]), abs(res.friction_work_J[-1]),
               abs(res.preload_work_J[-1])) > 1e-3 * scale  # every term takes part
    assert np.max(np.abs(res.energy_balance_residual_J)) < 1e-4 * scale
    np.testing.assert_allclose(res.electrical_work_J, 0.9 * res.pto_work_J, rtol=1e-12)


def test_wind_along_a_mirror_plane_gives_no_out_of_plane_motion():
    """Mirror symmetry: with the wind along a mirror plane of the octahedral platform (found by
    symmetric_wind_directions_rad), equal legs, an axisymmetric body and an in-plane start, the
    lateral displacement, the mast's lean out of the plane and the rotation about any axis but
    the plane normal stay at round-off (1e-12); a wind off the mirror planes moves the body out
    of its plane (contrast, so the check can fail)."""
    model = make_model()
    sim = S.StationSimulator(model, W.in_phase_windage_law(0.05))
    x_eq = S.static_equilibrium(model, 0.002)
    n, dt = 1500, 2e-3
    t = dt * np.arange(n + 1)
    gusty = 6.0 + 2.0 * np.sin(2 * np.pi * 0.7 * t)

    def out_of_plane(alpha):
        s0 = P.project_to_plane(alpha, x_eq)
        s0[2], s0[5] = 0.01, 0.05
        res = sim.simulate(P.embed_planar_state(alpha, s0), dt, n, gusty, alpha, 0.002)
        _, e = plane_axes(alpha)
        worst = 0.0
        for x in res.state:
            R = D.motion_from_state(x).R
            worst = max(worst, abs(x[:3] @ e), abs(R[:, 2] @ e), np.linalg.norm(R @ e - e),
                        abs(x[6:9] @ e), np.linalg.norm(np.cross(x[9:12], e)))
        return worst

    alpha = P.symmetric_wind_directions_rad(model.geometry)[1]
    assert out_of_plane(alpha) < 1e-12
    assert out_of_plane(alpha + 0.4) > 1e-6


@pytest.mark.parametrize("mode", [0, 2])
def test_free_decay_frequency_matches_linearised_eigenfrequency(mode):
    """Undamped legs, no wind: a small displacement along an eigenvector of M⁻¹K oscillates at
    √λ/(2π); the frequency counted from the zero crossings of the modal coordinate φᵀM δx(t) of an
    RK4 run agrees within 1 % (mode 0: tilt, mode 2: heave)."""
    model = make_model(damping=0.0, friction=0.0)
    x_eq = S.static_equilibrium(model, 0.001)
    lin = LZ.linearize(model, x_eq, D.controls_vector(1.0, 0.001))
    assert lin.stable
    f_lin = lin.frequencies_Hz[mode]
    shape = lin.mode_shapes[:, mode]
    x0 = LZ.perturbed_state(x_eq, 1e-4 * shape / np.max(np.abs(shape)))
    periods, per_period = 4, 100
    dt = 1.0 / (f_lin * per_period)
    res = S.StationSimulator(model).simulate(x0, dt, periods * per_period, 0.0, 0.0, 0.001)
    q = np.array([shape @ lin.mass @ LZ.twist_from_state(x_eq, x) for x in res.state])
    q -= q.mean()
    i = np.nonzero(np.sign(q[:-1]) != np.sign(q[1:]))[0]
    crossings = res.time_s[i] - q[i] * dt / (q[i + 1] - q[i])
    f_sim = (len(crossings) - 1) / (2.0 * (crossings[-1] - crossings[0]))
    assert f_sim == pytest.approx(f_lin, rel=1e-2)


def test_linearised_stiffness_equals_platform_stiffness_plus_pendulum_term():
    """K = −∂w/∂δx from CasADi equals Jᵀdiag(k)J + K_geo (platform.stiffness_matrix) plus the
    gravity term −[F_g]×[r]×, is symmetric at the equilibrium (zero net moment), and at home
    the gravity term is the inverted pendulum −m g L_s on both tilt axes. With the sail closed
    (u = 0) the damping is the legs' only: C = Jᵀ diag(c + F_c/v_ε) J (the friction slope
    d(F_c tanh(L̇/v_ε))/dL̇ at L̇ = 0)."""
    model = make_model(windage_min=0.0)
    x_eq = S.static_equilibrium(model, 0.003)
    lin = LZ.linearize(model, x_eq, D.controls_vector(0.0, 0.003))
    K_ref = LZ.platform_stiffness(model, x_eq, 0.003)
    scale = np.max(np.abs(K_ref))
    np.testing.assert_allclose(lin.stiffness, K_ref, atol=1e-10 * scale)
    np.testing.assert_allclose(lin.stiffness, lin.stiffness.T, atol=1e-10 * scale)
    K_g = LZ.gravity_stiffness(model, np.eye(3))
    mgl = model.mass.mass_kg * GRAVITY_M_S2 * model.mass.com_height_m
    np.testing.assert_allclose(np.diag(K_g), [0, 0, 0, -mgl, -mgl, 0], atol=1e-9)
    J = D.leg_state(model, x_eq).jacobian
    leg = model.legs[0]
    c_eff = leg.damping_N_s_m + leg.friction_N / leg.friction_speed_m_s
    np.testing.assert_allclose(lin.damping, c_eff * J.T @ J, rtol=1e-12,
                               atol=1e-12 * c_eff)


def test_static_equilibrium_of_the_symmetric_platform_is_a_vertical_drop():
    """Axisymmetric body on the symmetric octahedral platform, no wind: the equilibrium pose is
    p = (0, 0, z), R = I, with z solving 6 k (L_f − l_c − L)·z/L = m g, L = √(h² + z²) (h the
    legs' horizontal span); checked by bisection on that scalar equation."""
    model = make_model()
    lc = 0.002
    x = S.static_equilibrium(model, lc)
    np.testing.assert_allclose(x[[0, 1, 3, 4, 5]], 0.0, atol=1e-12)
    np.testing.assert_allclose(x[6:], 0.0)
    geom, leg = model.geometry, model.legs[0]
    h = math.sqrt(geom.home_leg_lengths_m[0] ** 2 - geom.height_m**2)
    weight = model.mass.mass_kg * GRAVITY_M_S2

    def residual(z):
        L = math.hypot(h, z)
        return 6 * leg.stiffness_N_m * (leg.free_length_m - lc - L) * z / L - weight

    lo, hi = 0.9, 1.1
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if residual(mid) < 0 else (mid, hi)  # residual falls with z
    assert x[2] == pytest.approx(0.5 * (lo + hi), abs=1e-12)


def _cycle_mean_aero_power(model, alpha, amplitude_rad, frequency_Hz, V, law=None, n=256):
    """Mean of F_aero·v_ac over one cycle of the prescribed tilt φ = φ_a sin Ωt about the upper
    centroid at home (periodic samples: the mean is spectrally accurate)."""
    omega = 2 * np.pi * frequency_Hz
    _, axis = plane_axes(alpha)
    total = 0.0
    for t in np.arange(n) / (n * frequency_Hz):
        motion = D.BodyMotion(model.geometry.home_position_m,
                              tilt_rotation(alpha, amplitude_rad * np.sin(omega * t)),
                              np.zeros(3), amplitude_rad * omega * np.cos(omega * t) * axis)
        u = 1.0 if law is None else law(model, motion, [V, alpha])
        load = D.aerodynamic_load(model, motion, u, [V, alpha])
        total += load.force_N @ load.centre_velocity_m_s
    return total / n


def test_constant_windage_in_line_oscillation_is_aerodynamically_damped():
    """physics.md: in-line oscillation with constant force coefficients loses energy over a
    cycle. Drag only: P = ½ρSC_D|w| w·v with w = (V − s) d̂, s = h φ̇, so to leading order
    ⟨P⟩ = ½ρSC_D ⟨(V − s)² s⟩ = −½ρSC_D V (h φ_a Ω)² (⟨s⟩ = ⟨s³⟩ = 0, ⟨s²⟩ = (hφ_aΩ)²/2).
    The ring wing (attached flow, small amplitude about φ = 0) is damped too."""
    V, alpha, amp, freq = 5.0, 0.3, 0.01, 0.2
    drag_only = make_model(SeedConstantAero(0.0, 1.24), shear_exponent=0.0)
    s_amp = drag_only.aero_centre_height_m * amp * 2 * np.pi * freq
    expected = -0.5 * RHO * AREA * 1.24 * V * s_amp**2
    assert _cycle_mean_aero_power(drag_only, alpha, amp, freq, V) == pytest.approx(expected,
                                                                                rel=1e-3)
    ring = make_model(RingWingAero(), shear_exponent=0.0)
    for amp_ring, freq_ring in ((0.01, 0.1), (0.02, 0.5), (0.05, 2.0)):
        assert _cycle_mean_aero_power(ring, alpha, amp_ring, freq_ring, V) < 0


@pytest.mark.parametrize("amplitude_rad", [0.01, 0.1])
def test_in_phase_windage_extracts_power_below_the_drag_device_bound(amplitude_rad):
    """Windage opened on the downwind stroke (in_phase_windage_law) turns the damping into net
    power, and a pure drag device cannot beat ½ρSC_D(V − s)²s ≤ (4/27)C_D·½ρSV³ (physics.md)."""
    V, alpha, freq = 5.0, 0.3, 0.5
    model = make_model(SeedConstantAero(0.0, 1.24), shear_exponent=0.0, windage_min=0.05)
    mean = _cycle_mean_aero_power(model, alpha, amplitude_rad, freq, V,
                                  W.in_phase_windage_law(0.01))
    bound = drag_device_power_coefficient_max(1.24) * wind_power_W(RHO, AREA, V)
    assert 0 < mean < bound


def test_3d_trajectory_equals_planar_trajectory_in_a_mirror_plane():
    """The planar model (2-D Newton–Euler about S, 2-D aerodynamics, legs projected on Q) and
    the 6-DOF model integrated by the same RK4 steps give the same y, z, φ history for a wind
    along a mirror plane (to 1e-10; both models are exact there, the difference is round-off)."""
    model = make_model()
    law = W.in_phase_windage_law(0.05)
    alpha = P.symmetric_wind_directions_rad(model.geometry)[2]
    x_eq = S.static_equilibrium(model, 0.003)
    s0 = P.project_to_plane(alpha, x_eq)
    s0[2], s0[5] = 0.03, 0.05
    n, dt = 1500, 2e-3
    wind = 5.0 + np.sin(np.arange(n + 1) * dt)
    res = S.StationSimulator(model, law).simulate(P.embed_planar_state(alpha, s0), dt, n, wind,
                                                  alpha, 0.003)
    _, planar = S.simulate_planar(model, alpha, s0, dt, n, wind, 0.003, law)
    projected = np.array([P.project_to_plane(alpha, x) for x in res.state])
    assert np.max(np.abs(planar[:, 2])) > 0.02  # it did move
    np.testing.assert_allclose(projected, planar, atol=1e-10)


def test_rk4_agrees_with_cvodes_for_smooth_inputs():
    """Fixed-step RK4 (dt = 10 ms) and adaptive CVODES (rtol 1e-10) on the same smooth wind:
    states agree to 1e-6 (RK4's global error O(dt⁴))."""
    model = make_model()
    sim = S.StationSimulator(model, W.constant_windage_law(0.8))
    n, dt = 150, 1e-2
    t = dt * np.arange(n + 1)
    x0 = S.static_equilibrium(model, 0.0)
    args = (x0, dt, n, 5.0 + np.sin(t), 0.2, 0.0)
    rk4 = sim.simulate(*args)
    bdf = sim.simulate(*args, method="cvodes")
    assert np.max(np.abs(rk4.state[:, 9:] - rk4.state[0, 9:])) > 1e-3
    np.testing.assert_allclose(rk4.state, bdf.state, atol=1e-6)
    np.testing.assert_allclose(rk4.aero_work_J, bdf.aero_work_J, atol=1e-6)


def test_result_columns_and_tilt():
    """CSV header and rows line up with the arrays; tilt = arccos(n_z) of the mast axis."""
    model = make_model()
    x0 = LZ.perturbed_state(S.static_equilibrium(model, 0.0), [0, 0, 0, 0.02, -0.01, 0.0])
    res = S.StationSimulator(model).simulate(x0, 1e-2, 20, 4.0, 1.0)
    header, rows = res.csv_header(), np.array(res.to_csv_rows())
    assert rows.shape == (21, len(header))
    np.testing.assert_allclose(rows[:, header.index("tilt_rad")], res.tilt_rad)
    np.testing.assert_allclose(rows[:, header.index("leg_forces_4_N")], res.leg_forces_N[:, 3])
    n_z = [D.motion_from_state(x).R[2, 2] for x in res.state]
    np.testing.assert_allclose(res.tilt_rad, np.arccos(n_z), rtol=1e-9)


def test_bad_simulation_inputs_raise_value_errors():
    model = make_model()
    sim = S.StationSimulator(model)
    x0 = S.static_equilibrium(model, 0.0)
    with pytest.raises(ValueError, match="n_steps"):
        sim.simulate(x0, 1e-2, 0, 4.0, 0.0)
    with pytest.raises(ValueError, match="wind_speed_m_s"):
        sim.simulate(x0, 1e-2, 5, np.ones(4), 0.0)
    with pytest.raises(ValueError, match="wind_speed_m_s"):
        sim.simulate(x0, 1e-2, 5, -1.0, 0.0)
    with pytest.raises(ValueError, match="preloads_m"):
        sim.simulate(x0, 1e-2, 5, 4.0, 0.0, np.zeros((6, 5)))
    with pytest.raises(ValueError, match="method"):
        sim.simulate(x0, 1e-2, 5, 4.0, 0.0, method="euler")
    with pytest.raises(ValueError, match="width_m_s"):
        W.in_phase_windage_law(0.0)


def test_compiled_simulator_matches_virtual_machine():
    """JIT compilation changes the speed, not the arithmetic: the same run from the compiled
    step equals the VM run to round-off; without a C compiler the request fails loudly."""
    from sailopt.bench.simulation import benchmark_station
    from sailopt.problems.jit import CompilationUnavailable

    model = benchmark_station()
    x0 = S.static_equilibrium(model, 0.0)
    vm = S.StationSimulator(model).simulate(x0, 0.005, 300, 6.0, 0.4, 0.0)
    try:
        jit = S.StationSimulator(model, compiled=True).simulate(x0, 0.005, 300, 6.0, 0.4, 0.0)
    except CompilationUnavailable as exc:
        assert "JIT compilation failed" in str(exc)
        return
    np.testing.assert_allclose(jit.state, vm.state, rtol=0, atol=1e-12)
    np.testing.assert_allclose(jit.leg_forces_N, vm.leg_forces_N, rtol=1e-12, atol=1e-9)
