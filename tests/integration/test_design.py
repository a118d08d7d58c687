"""The quasi-static design model and NLP: hand-derived limits and optimum, CasADi vs numpy, the
platform kinematics against physics.platform, warm start, infeasibility reporting, the audit."""

import dataclasses
import json
import math

import casadi as ca
import numpy as np
import pytest

from sailopt.cli import main
from sailopt.config.loader import parse_study_dict
from sailopt.errors import StudyInputError
from sailopt.physics import platform as pf
from sailopt.physics import tilt as dm
from sailopt.physics.limits import drag_device_power_coefficient_max
from sailopt.problems import design as dn
from sailopt.problems.design.quasi_static import guard_amplitude_rad

K = dm.ModelConstants()
BOUNDS = {"outer_diameter_m": (2, 8), "inner_diameter_m": (0.3, 2.5),
          "section_height_m": (0.3, 1.0), "mast_length_m": (4, 12), "upper_side_m": (0.6, 2),
          "lower_side_m": (1.0, 3.0), "platform_height_m": (0.5, 2),
          "stiffness_N_m": (1e3, 1e6), "damping_N_s_m": (1, 1e5),
          "leg_force_design_N": (0, 2e5), "leg_force_static_N": (0, 1e6),
          "leg_rate_max_m_rad": (0, 20), "amplitude_rad": (0, math.radians(10)),
          "windage": (0.1, 1.0), "preload_m": (0, 0.3)}
LIMITS = {"leg_length_min_m": 0.5, "leg_length_max_m": 3.0, "cylinder_dead_length_m": 0.2,
          "leg_sampling_margin_m": 0.0,
          "spring_stroke_m": 0.3,
          "condition_number_max": 100, "cost_budget": 5000, "aep_min_J": 0,
          "rest_tilt_eigenvalue_min_rad2_s2": 0.25,
          "mass_max_kg": 1000}
START = {"outer_diameter_m": 5, "inner_diameter_m": 1.26, "section_height_m": 0.7,
         "mast_length_m": 10, "upper_side_m": 1.2, "lower_side_m": 2.0,
         "platform_height_m": 1.0, "stiffness_N_m": 2e4, "damping_N_s_m": 500,
         "leg_force_design_N": 1e5, "leg_force_static_N": 1e4, "leg_rate_max_m_rad": 2}
# a fast windage actuator (1000 /s): its period row never binds, so these hand-checkable cases
# keep the smooth landscape; the slow actuator's row has tests of its own
PARAMS = dn.Site(air_density_kg_m3=1.225, wind_scale_m_s=3.5, wind_shape=0.0,
                 survival_wind_m_s=42.0, load_factor=1.35, windage_rate_max_per_s=1000.0)
SMALL = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(2.0, 4.0, 6.0, 8.0),
                      tilt_limit_rad=math.radians(10), n_alpha=3)


@pytest.fixture(scope="module")
def small_solution():
    return dn.solve_design(SMALL, PARAMS, LIMITS, BOUNDS, START)


def test_symbolic_platform_equals_numeric_platform():
    """The octahedral platform with its sides and height as CasADi symbols (the design NLP's)
    gives the leg lengths, Jacobian and tilt pose of the numeric platform at tilted poses, and the
    tilt leg rate g = J t equals the finite difference of the leg lengths along tilt_pose."""
    a, b, H, z = 1.1, 2.3, 1.2, 4.0
    geom = pf.PlatformGeometry.octahedral(a, b, H)
    sides = ca.SX.sym("sides", 4)
    sym = pf.PlatformGeometry.octahedral(sides[0], sides[1], sides[2])
    assert sym.symbolic and not geom.symbolic
    for alpha, phi in ((0.3, 0.12), (2.0, -0.08)):
        p, R = pf.tilt_pose(geom, alpha, phi, z)
        p_sym, R_sym = pf.tilt_pose(sym, alpha, phi, sides[3])
        J_sym, L_sym = pf.jacobian_and_lengths(sym, p_sym, R_sym)
        J, L, p_num = ca.Function("k", [sides], [J_sym, L_sym, p_sym])([a, b, H, z])
        np.testing.assert_allclose(L.full().ravel(), pf.leg_lengths_m(geom, p, R), rtol=1e-13)
        np.testing.assert_allclose(J.full(), pf.jacobian(geom, p, R), atol=1e-13)
        np.testing.assert_allclose(p_num.full().ravel(), p, atol=1e-13)
    J0 = pf.jacobian(geom, *geom.home_pose)
    h = 1e-6
    for alpha in (0.0, 1.0):
        fd = (pf.leg_lengths_m(geom, *pf.tilt_pose(geom, alpha, h, z))
              - pf.leg_lengths_m(geom, *pf.tilt_pose(geom, alpha, -h, z))) / (2 * h)
        np.testing.assert_allclose(dm.tilt_leg_rates(J0, z, alpha), fd, atol=1e-7)


def test_ring_wing_with_symbolic_aspect_ratio_and_stall_equals_numeric():
    """RingWingAero with its aspect ratio and stall angle as CasADi symbols (the NLP's, from D, d,
    h) evaluates to RingWingAero.for_sail's coefficients at the same AR and β_M."""
    from sailopt.physics.aero import RingWingAero
    from sailopt.physics.sail import TorusSail

    s = TorusSail(5.0, 1.3, 0.7)
    ref = RingWingAero.for_sail(s)
    z = ca.SX.sym("z", 3)
    model = K.ring_wing(z[0], z[1])
    assert model.symbolic
    f = ca.Function("c", [z], list(model.coefficients(z[2])))
    for t in np.linspace(-0.4, 0.4, 17):
        cl, cd = f([s.aspect_ratio, s.breakdown_angle_rad, t])
        assert float(cl) == pytest.approx(float(ref.coefficients(t)[0]), rel=1e-13, abs=1e-15)
        assert float(cd) == pytest.approx(float(ref.coefficients(t)[1]), rel=1e-13, abs=1e-15)


# I, K_φ, c_φ, F_φ, r_a (m), A (m²), AR, β_M (rad), ρ, v (m/s), φ_n, η: the tilt parameters
Q_CYCLE = [3000.0, 2.0e4, 200.0, 12.5, 5.0, 30.0, 1.3, 0.17, 1.2, 6.0, 0.0, 0.9]


GUARD_RAD = math.radians(9.75)


def _harmonic(beta, windage, omega, k=K, q=Q_CYCLE, guard=GUARD_RAD):
    return dm.harmonic_cycle(beta, windage, omega, guard, q, k)


def test_harmonic_cycle_casadi_equals_numpy():
    """Every field of the harmonic cycle evaluates to the same value on floats and through an SX
    Function, and the CasADi gradient of the wind's work matches central finite differences."""
    z = ca.SX.sym("z", 3)
    sym = _harmonic(z[0], z[1], z[2])
    f = ca.Function("c", [z], [sym.work_per_rad_J, sym.mean_moment_Nm,
                               ca.vertcat(*sym.incidence_rad), ca.vertcat(*sym.windage)])
    z0 = np.array([0.12, 0.8, 0.9])
    num = _harmonic(*z0)
    out = f(z0)
    assert float(out[0]) == pytest.approx(float(num.work_per_rad_J), rel=1e-12)
    assert float(out[1]) == pytest.approx(float(num.mean_moment_Nm), rel=1e-12)
    np.testing.assert_allclose(out[2].full().ravel(), np.array(num.incidence_rad, float),
                               rtol=1e-12)
    np.testing.assert_allclose(out[3].full().ravel(), np.array(num.windage, float), rtol=1e-12)
    grad = ca.Function("g", [z], [ca.gradient(sym.work_per_rad_J, z)])(z0).full().ravel()
    for i in range(3):
        e = np.zeros(3)
        e[i] = 1e-6 * max(1.0, abs(z0[i]))
        fd = (float(_harmonic(*(z0 + e)).work_per_rad_J)
              - float(_harmonic(*(z0 - e)).work_per_rad_J)) / (2 * e[i])
        assert grad[i] == pytest.approx(fd, rel=1e-5, abs=1e-7)


def test_harmonic_cycle_small_amplitude_limit():
    """β → 0 with ω → 0 (no apparent-wind change) and an exact phase estimate (ε → 0): the
    moment is r_a q A_p C_D(0) u(τ) with u = u_min + Δu (1 + cos τ)/2, so
    A = (2π/n) Σ M cos τ = r_a q A_p C_D(0) Δu π/2 and M̄ = r_a q A_p C_D(0) (u_min + Δu/2),
    where the smooth stall blend leaves C_D(0) = C_D0 + s0·ΔC_D,base, s0 = 2/(1 + exp(β_M/w))
    (hand-derived; Σ cos² τ_i = n/2 on the uniform nodes)."""
    k = dataclasses.replace(K, phase_smoothing_rad=1e-12)
    u = 0.8
    r = _harmonic(1e-7, u, 1e-9, k)
    q = 0.5 * Q_CYCLE[8] * Q_CYCLE[9] ** 2
    s0 = 2.0 / (1.0 + math.exp(Q_CYCLE[7] / K.stall_width_rad))
    cd0 = K.zero_lift_drag_coefficient + s0 * K.post_stall_base_drag_coefficient
    base = Q_CYCLE[4] * q * Q_CYCLE[5] * cd0
    du = u - K.vented_windage
    assert float(r.work_per_rad_J) == pytest.approx(base * du * math.pi / 2, rel=1e-6)
    assert float(r.mean_moment_Nm) == pytest.approx(base * (K.vented_windage + du / 2), rel=1e-6)


def test_phase_locked_windage_is_the_rate_bounded_sinusoid():
    """On φ = β sin ωt the law gives u_min + Δu (1 + β cos ωt/√(β² + ε²))/2 below the guard
    amplitude (its largest rate Δu ω β/(2√(β² + ε²)) ≤ Δu ω/2, the design's actuator row), and
    vents to u_min above it."""
    beta, omega, u = 0.1, 1.1, 0.9
    t = np.linspace(0.0, 2 * math.pi / omega, 401)
    phi, rate = beta * np.sin(omega * t), beta * omega * np.cos(omega * t)
    got = np.array([float(dm.phase_locked_windage(p, w, omega, u, 0.2, K))
                    for p, w in zip(phi, rate, strict=True)])
    amp = math.sqrt(beta**2 + K.phase_smoothing_rad**2)
    expect = K.vented_windage + (u - K.vented_windage) * 0.5 * (1 + beta * np.cos(omega * t) / amp)
    np.testing.assert_allclose(got, expect, rtol=1e-9)
    assert np.max(np.abs(np.diff(got) / np.diff(t))) <= (u - K.vented_windage) * omega / 2
    vented = float(dm.phase_locked_windage(0.0, 0.3 * omega, omega, u, 0.2, K))
    assert vented == pytest.approx(K.vented_windage, abs=1e-12)


def test_balanced_power_is_below_the_drag_device_bound():
    """When the PTO takes exactly the net wind work, P = η(βA − W_f)/T: a drag device cannot
    exceed (4/27) C_D,max ½ρAV³ (physics.md) with C_D,max the largest drag coefficient over the
    incidences it meets (tested over random bins with friction off)."""
    rng = np.random.default_rng(1)
    for _ in range(100):
        v, beta, omega = rng.uniform(1, 15), rng.uniform(0.01, 0.15), rng.uniform(0.1, 5)
        q = list(Q_CYCLE)
        q[9], q[4] = v, rng.uniform(1, 10)
        r = _harmonic(beta, 1.0, omega, q=q)
        p_balanced = K.generator_efficiency * max(beta * float(r.work_per_rad_J), 0.0) \
            / (2 * math.pi / omega)
        cd = max(float(K.ring_wing(q[6], q[7]).coefficients(float(i))[1])
                 for i in r.incidence_rad)
        bound = drag_device_power_coefficient_max(cd) * 0.5 * q[8] * q[5] * v**3
        assert p_balanced <= bound * (1 + 1e-9)


def test_optimal_damping_matches_closed_form():
    """Everything fixed except c, the per-bin amplitude/windage/preload and the auxiliary
    envelopes; bins 0.5 m/s (below cut-in: friction beats the wind, β = 0) and 8 m/s. With
    P = η c_φ β² ω²/2 and c_φ β² ω π ≤ W_net(β, u), P ≤ η ω W_net/(2π) is largest at u = 1 and
    the largest β (W_net increasing there), so c* = W_net(β_max, 1) / (Σg² β_max² ω π). The
    tilt mode (ω² = λ, pivot z_p, arm L_m − z_p) comes from the 12-state model's linearization
    at rest (studies.design_full_model), Σg² from physics.platform's J about that pivot: an
    independent path from the NLP's closed form."""
    from sailopt.studies.design_full_model import rest_tilt_mode

    k = dm.ModelConstants(friction_N=0.5)
    spec = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(0.5, 8.0), tilt_limit_rad=math.radians(10),
                         n_alpha=3, constants=k)
    fixed = dict(START, outer_diameter_m=6.0, inner_diameter_m=1.5, section_height_m=0.8,
                 stiffness_N_m=3.0e5)
    bounds = dict(BOUNDS) | {n: (fixed[n], fixed[n]) for n in dn.DESIGN_NAMES[:8]}
    bounds |= {"leg_force_design_N": (0, 1e7), "amplitude_rad": (0.0, 0.03)}
    # the fixed platform is not a buildable cylinder set: that row is switched off here
    limits = LIMITS | {"spring_stroke_m": 10.0, "cost_budget": 1e9,
                       "cylinder_dead_length_m": -100.0}
    sol = dn.solve_design(spec, PARAMS, limits, bounds, fixed)
    assert sol.ok, sol.violations()[:4]
    from sailopt.physics.station import Design

    mode, _ = rest_tilt_mode(Design.from_values(fixed, n_sails=1, constants=k))
    assert mode.eigenvalue_rad2_s2 > limits["rest_tilt_eigenvalue_min_rad2_s2"]
    pivot = mode.pivot_height_m
    geom = pf.PlatformGeometry.octahedral(fixed["upper_side_m"], fixed["lower_side_m"],
                                          fixed["platform_height_m"])
    J0 = pf.jacobian(geom, *geom.home_pose)
    gs = [dm.tilt_leg_rates(J0, pivot, a) for a in spec.alphas_rad]
    sum_g2 = np.mean([np.sum(g**2) for g in gs])
    sum_abs = np.mean([np.sum(np.sqrt(g**2 + 1e-8) - 1e-4) for g in gs])
    omega = math.sqrt(mode.eigenvalue_rad2_s2)
    from sailopt.physics.sail import aspect_ratio, planform_area_m2

    v = dm.wind_at_height_m_s(8.0, fixed["platform_height_m"] + fixed["mast_length_m"], k)
    beta = 0.03

    q = [0.0, 0.0, 0.0, 0.0, fixed["mast_length_m"] - pivot, planform_area_m2(6.0, 1.5),
         aspect_ratio(6.0, 1.5), dm.breakdown_angle_rad(6.0, 1.5, 0.8, 0.3),
         PARAMS.air_density_kg_m3, v, 0.0, k.generator_efficiency]
    guard = guard_amplitude_rad(spec.tilt_limit_rad, k)

    def net_work(b):
        cyc = dm.harmonic_cycle(b, 1.0, omega, guard, q, k)
        return b * cyc.work_per_rad_J - 4 * k.friction_N * sum_abs * b

    net = net_work(beta)
    assert net > 0 and net_work(0.999 * beta) < net  # the premises of the derivation
    c_star = net / (sum_g2 * beta**2 * omega * math.pi)
    assert sol.value("damping_N_s_m") == pytest.approx(c_star, rel=1e-6)
    # 0.5 m/s: no swing; the cold start cannot reach the isolated β = 0 (W_wind ∝ β² against
    # friction's ∝ β), so the retry holds the bin at rest, and says so in its stages
    assert sol.value("bin0_amplitude_rad") == 0.0
    assert any("0.5 m/s at rest" in st["stage"] for st in sol.stages)
    assert sol.outputs["power_W"][0] < 1e-4
    assert sol.value("bin1_amplitude_rad") == pytest.approx(beta, rel=1e-6)
    assert sol.value("bin1_windage") == pytest.approx(1.0, rel=1e-6)


def test_small_design_converges_and_audit_passes(small_solution):
    """The free small design is optimal, satisfies every row, respects κ by SVD, and every bin's
    power passes the audit (C_P below Betz and the drag-device bound on the planform area)."""
    from sailopt.problems.audit import audit_power
    from sailopt.studies.design import solution_constraints

    sol = small_solution
    # every row within IPOPT's tolerance, 1e-6 of its scale, as result.json records it (an
    # energy row at its bound ends up to 1e-8 of its 100 J scale over: IPOPT's bound relaxation)
    assert sol.ok and all(c["satisfied"] for c in solution_constraints(sol, SMALL))
    geom = pf.PlatformGeometry.octahedral(sol.value("upper_side_m"), sol.value("lower_side_m"),
                                          sol.value("platform_height_m"))
    kappa = pf.condition_number(geom, *geom.home_pose)
    assert kappa <= sol.outputs["condition_proxy"] <= LIMITS["condition_number_max"] + 1e-6
    for j, v in enumerate(SMALL.bin_speeds_m_s):
        lines = audit_power(f"bin {v}", "sailopt consistent", float(sol.outputs["power_W"][j]),
                            float(sol.outputs["wind_at_sail_m_s"][j]), PARAMS.air_density_kg_m3,
                            {"planform": sol.outputs["planform_area_m2"]},
                            {"planform": float(sol.outputs["drag_coefficient_max"][j])})
        assert all(ln.ok for ln in lines)
    assert sol.outputs["aep_J"] > 0


def test_leg_rate_bound_is_the_largest_leg_rate(small_solution):
    """Law: the leg rate g(α) = J t(α) of a tilt about the pivot is linear in (cos α, sin α), so
    the largest over every direction is max_i |(g_i(0), g_i(π/2))|; the reported bound G equals
    it (to 1e-9, checked on a dense α grid with physics.platform's Jacobian), and lowering G to
    it left the AEP of IPOPT's solution unchanged (G is flat for the AEP)."""
    sol = small_solution
    geom = pf.PlatformGeometry.octahedral(sol.value("upper_side_m"), sol.value("lower_side_m"),
                                          sol.value("platform_height_m"))
    J0 = pf.jacobian(geom, *geom.home_pose)
    pivot = float(sol.outputs["pivot_height_m"])
    dense = max(float(np.max(np.abs(dm.tilt_leg_rates(J0, pivot, a))))
                for a in np.linspace(0.0, 2.0 * math.pi, 3601))
    assert sol.value("leg_rate_max_m_rad") == pytest.approx(dense, rel=1e-6)
    assert sol.value("leg_rate_max_m_rad") >= dense * (1 - 1e-9)
    # at IPOPT's own end (the study keeps a better optimum: its weak bins' retry at rest)
    from sailopt.problems.design.solution import tighten_leg_rate_bound

    nlp = dn.design_nlp(SMALL)
    raw = nlp.solve(PARAMS, LIMITS, BOUNDS, dn.initial_guess(nlp, START, PARAMS, BOUNDS, LIMITS))
    tight = tighten_leg_rate_bound(nlp, raw, PARAMS)
    assert raw.ok and raw.value("leg_rate_max_m_rad") >= tight.value("leg_rate_max_m_rad")
    assert tight.objective_value == pytest.approx(raw.objective_value, rel=1e-12)


def test_warm_start_needs_fewer_iterations(small_solution):
    """Re-solving the built NLP for a site 0.1 m/s windier from the previous primal-dual point
    takes fewer IPOPT iterations than a cold start from the defaults, to the same optimum."""
    nlp = dn.design_nlp(SMALL)
    params = dataclasses.replace(PARAMS, wind_scale_m_s=3.52)
    base = nlp.solve(PARAMS, LIMITS, BOUNDS, dn.initial_guess(nlp, START, PARAMS, BOUNDS))
    # cold: IPOPT's default start from the same primal point, no multipliers (from the study's
    # start the landscape's other local optima can be reached instead)
    cold = nlp.solve(params, LIMITS, BOUNDS, base.x)
    warm = nlp.solve(params, LIMITS, BOUNDS, base.x, base.lam_x, base.lam_g, warm=True)
    assert cold.ok and warm.ok
    assert warm.iterations < cold.iterations
    assert warm.objective_value == pytest.approx(cold.objective_value, rel=1e-5)


def test_bound_dual_is_the_aep_sensitivity(small_solution):
    """The dual of an active bound on a design variable is d AEP*/d limit (envelope theorem): it
    equals the central finite difference of two warm re-solves with that bound moved."""
    sens = {s["constraint"]: s["d_objective_d_limit"] for s in small_solution.sensitivities}
    name, side = next((n[len("bound: "):].rsplit(" (", 1)[0], n.rsplit("(", 1)[1][:-1])
                      for n in sens if n.startswith("bound: ")
                      and n[len("bound: "):].rsplit(" (", 1)[0] in dn.DESIGN_NAMES)
    dual = sens[f"bound: {name} ({side})"]
    lo, hi = BOUNDS[name]
    step = 0.005 * max(abs(lo if side == "lower" else hi), 1.0)
    nlp = dn.design_nlp(SMALL)
    vals = []
    for d in (-step, step):
        moved = (lo + d, hi) if side == "lower" else (lo, hi + d)
        s = nlp.solve(PARAMS, LIMITS, BOUNDS | {name: moved}, small_solution.x,
                      small_solution.lam_x, small_solution.lam_g, warm=True)
        assert s.ok
        vals.append(s.objective_value)
    assert dual == pytest.approx((vals[1] - vals[0]) / (2 * step), rel=2e-2)


def _study(**over):
    # the solver and start mechanics are tested here; the 3-D verification in its own tests
    data = {"name": "tiny_design", "kind": "design", "n_wind_directions": 3,
            "bins": {"first_m_s": 2.0, "last_m_s": 8.0, "width_m_s": 2.0},
            "verification": "none"}
    data.update(over)
    return data


def test_infeasible_study_named_and_exit_1(tmp_path):
    """A leg-force rating of 10 N cannot carry the weight: status never 'feasible', the violated
    rows are named, and the CLI exits 1 with the result written."""
    import yaml

    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(_study(limits={"leg_force_rating_N": 10.0})))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 1
    res = json.loads((out / "result.json").read_text())
    assert res["status"] in ("infeasible", "not_converged")
    assert res["solver"]["status"] not in dn.SUCCESS
    assert any("force" in c["name"] and not c["satisfied"] for c in res["constraints"])


def test_unknown_key_rejected_with_its_name():
    with pytest.raises(StudyInputError, match="bounds.mast_height_m: unknown key"):
        parse_study_dict(_study(bounds={"mast_height_m": [1.0, 2.0]}))


def test_slow_actuator_lengthens_the_period():
    """The windage swings sinusoidally from u_min to u_j once per cycle at most at the actuator's
    rate r, so every swinging bin needs T ≥ π (u_j − u_min)/r; a stiff start is softened
    (T ∝ k^−1/2) until that holds at u = 1 (×1.25), but not below the stiffness of a stable rest
    pose, and the optimum keeps the row in every bin."""
    params = dataclasses.replace(PARAMS, windage_rate_max_per_s=0.5)
    nlp = dn.design_nlp(SMALL)
    k0 = 5.0e5
    start = START | {"stiffness_N_m": k0}
    x = nlp.layout.with_values(np.zeros(len(nlp.x_names)),
                               {n: start.get(n, 1.0) for n in dn.DESIGN_NAMES})
    t0 = nlp.evaluate(x, params)[1]["period_s"]
    need = 1.25 * math.pi * (1.0 - K.vented_windage) / 0.5
    x0 = dn.initial_guess(nlp, start, params, BOUNDS, LIMITS)
    k_start = nlp.layout.value(x0, "stiffness_N_m")
    outs = nlp.evaluate(x0, params)[1]
    floor = 2.0 * LIMITS["rest_tilt_eigenvalue_min_rad2_s2"]
    # softened, but no softer than a stable rest pose allows (then stiffened back to 2× floor)
    assert t0 < need and k_start < k0
    assert outs["rest_tilt_eigenvalue_rad2_s2"] >= floor * (1 - 1e-6)
    assert (outs["period_s"] >= need * (1 - 1e-9)
            or outs["rest_tilt_eigenvalue_rad2_s2"] == pytest.approx(floor, rel=1e-6))
    sol = dn.solve_design(SMALL, params, LIMITS, BOUNDS, START)
    assert sol.ok and sol.outputs["aep_J"] > 1e6
    for u in sol.bin_values("windage"):
        assert sol.outputs["period_s"] >= math.pi * (u - K.vented_windage) / 0.5 * (1 - 1e-6)


def test_quasi_static_multistart_keeps_the_best_and_reproduces_its_first_start(small_solution):
    """n_starts runs the quasi-static NLP from the study's start and from perturbed start designs:
    start 1 is exactly the single-start solve (same start, same solver), the kept end is the
    best converged objective of all starts (the earliest of ends tied within SAME_OPTIMUM_REL),
    and every start's stages are listed."""
    multi = dn.solve_design(SMALL, PARAMS, LIMITS, BOUNDS, START, n_starts=3)
    assert len(multi.starts) == 3 and sum(s["kept"] for s in multi.starts) == 1
    assert multi.starts[0]["objective"] == small_solution.objective_value
    best = max(s["objective"] for s in multi.starts if s["objective"] is not None)
    from sailopt.problems.design.strategy import SAME_OPTIMUM_REL

    # of the ends within SAME_OPTIMUM_REL of the best (one optimum), the earliest is kept
    tied = [k for k, s in enumerate(multi.starts) if s["objective"] is not None
            and s["objective"] >= best - SAME_OPTIMUM_REL * abs(best)]
    assert multi.objective_value == multi.starts[tied[0]]["objective"]
    assert [s["kept"] for s in multi.starts].index(True) == tied[0]
    assert {st["stage"].split(":")[0] for st in multi.stages} == {"start 1", "start 2",
                                                                  "start 3"}


def test_n_starts_moved_out_of_periodic_is_named():
    """The old place of n_starts gets an error that says where it went, not a bare unknown key."""
    with pytest.raises(StudyInputError, match="n_starts moved out of periodic"):
        parse_study_dict(_study(periodic={"n_starts": 3}))
    with pytest.raises(StudyInputError, match="n_starts"):
        parse_study_dict(_study(n_starts=9))


def test_report_lists_each_start_relative_to_the_kept_one():
    """The report's starts table gives each start's objective relative to the kept one, so a
    reader sees at a glance whether the starts agree (≈1e-12) or found other optima."""
    from sailopt.reports.document import report_markdown

    result = {"kind": "design", "status": "feasible", "starts": [
        {"start": 1, "status": "Solve_Succeeded", "objective": 2.0e8, "unit": "J", "kept": False},
        {"start": 2, "status": "Solve_Succeeded", "objective": 2.5e8, "unit": "J", "kept": True},
        {"start": 3, "status": "Maximum_Iterations_Exceeded", "objective": None, "unit": "J",
         "kept": False}]}
    text = report_markdown(result, {})
    # objectives in J are shown in kWh, the unit of the headline AEP (2e8 J = 55.5556 kWh)
    assert "| 1 | Solve_Succeeded | 55.5556 | kWh | -2.00e-01 |  |" in text
    assert "| 2 | Solve_Succeeded | 69.4444 | kWh | 0.00e+00 | yes |" in text
    assert "| 3 | Maximum_Iterations_Exceeded |" in text


def test_starts_on_dask_workers_give_the_serial_result(tmp_path):
    """Reproducibility across execution: a design study's starts solved on two Dask workers (each
    start a pure function of its payload, the solution sent back exactly) give the same
    result.json as the serial run, and their point files let a resumed run reuse every start."""
    import yaml

    path = tmp_path / "multi.yaml"
    path.write_text(yaml.safe_dump(_study(n_starts=3)))
    serial, dask = tmp_path / "serial", tmp_path / "dask"
    assert main(["run", str(path), "--out", str(serial), "--quiet"]) == 0
    assert main(["run", str(path), "--out", str(dask), "--quiet", "--workers", "2"]) == 0
    a, b = (json.loads((d / "result.json").read_text()) for d in (serial, dask))
    for r in (a, b):
        r.pop("run")
    assert a == b and "starts" not in a  # every start's end is the search log's
    assert (serial / "log" / "starts.csv").read_text() == (dask / "log" / "starts.csv").read_text()
    n_rows = len((serial / "log" / "starts.csv").read_text().splitlines()) - 1
    assert n_rows == 3 * len(set(a["study"]["n_sails"]))
    assert len(list((dask / "points").glob("design-start-*.json"))) == 3


def test_solution_round_trip_is_exact(small_solution):
    """DesignSolution.to_dict / from_dict through JSON keep every number bit for bit, the
    infinite row bounds included (portable encoding)."""
    from sailopt.studies.results import to_json_text

    back = dn.DesignSolution.from_dict(json.loads(to_json_text(small_solution.to_dict())))
    assert back.objective_value == small_solution.objective_value
    assert np.array_equal(back.x, small_solution.x) and np.array_equal(back.lam_g,
                                                                       small_solution.lam_g)
    assert back.rows == small_solution.rows
    assert any(math.isinf(r[2]) for r in back.rows)
    for k, v in small_solution.outputs.items():
        assert np.array_equal(np.asarray(back.outputs[k]), np.asarray(v)), k
