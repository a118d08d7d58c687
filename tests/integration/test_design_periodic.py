"""The periodic power model of the design NLP: the tilt model against the quasi-static moment
and the platform's symmetry, CasADi derivatives against finite differences, the energy balance of
an optimised orbit, and the certificate's re-simulation (closing, power, Floquet) passing on a
genuine result and failing on a tampered one."""

import json
import math

import casadi as ca
import numpy as np
import pytest
import yaml

from sailopt.cli import main
from sailopt.physics import platform as pf
from sailopt.physics import tilt as dm
from sailopt.physics.station import Design
from sailopt.problems.design import periodic as dp
from sailopt.problems.design.quasi_static import guard_amplitude_rad
from sailopt.studies import orbit_check

K = dm.ModelConstants()
# I, K_φ, c_φ, F_φ, r_a, A, AR, β_M, ρ, v, φ_n, η
Q = [3000.0, 2.0e4, 300.0, 50.0, 3.0, 40.0, 5.0, math.radians(8), 1.225, 7.0, -0.02, 0.9]


def test_aero_moment_at_rest_equals_quasi_static_stroke_moment():
    """With φ̇ = 0 the apparent wind is the site wind, so the planar moment must equal the
    quasi-static model's r_a q A (C_D cos φ − C_L sin φ) at incidence φ."""
    q_pa = 0.5 * Q[8] * Q[9] ** 2
    for phi in (-0.15, -0.03, 0.0, 0.05, 0.14):
        for u in (0.1, 0.6, 1.0):
            expect = dm.stroke_moment_Nm(phi, q_pa, u * Q[5], Q[4], Q[6], Q[7], K)
            got = dm.aero_moment_Nm(phi, 0.0, u, Q, K)
            assert got == pytest.approx(expect, rel=1e-6, abs=1e-9)


def test_downwind_motion_reduces_the_drag_moment():
    """A sail moving downwind meets a slower apparent wind (the drag-device principle), one
    moving upwind a faster one: at φ = 0 the moment falls with φ̇ and is zero at r_a φ̇ = v."""
    m = [dm.aero_moment_Nm(0.0, w, 1.0, Q, K) for w in (-0.5, 0.0, 0.5, Q[9] / Q[4])]
    assert m[0] > m[1] > m[2] > 0
    assert abs(m[3]) < 1e-6 * m[1]


def test_tilt_stiffness_is_isotropic_on_the_octahedral_platform():
    """Three-fold symmetry makes the 2×2 tilt stiffness tensor isotropic: Σ g_i² (the tilt
    stiffness per unit leg stiffness) must not depend on the wind direction."""
    geom = pf.PlatformGeometry.octahedral(1.1, 2.3, 1.2)
    J = pf.jacobian(geom, *geom.home_pose)
    sums = [float(np.sum(dm.tilt_leg_rates(J, 7.5, a) ** 2))
            for a in np.linspace(0, 2 * math.pi, 37)]
    assert np.ptp(sums) < 1e-12 * np.mean(sums)


def test_linear_spring_and_damper_terms():
    """Without wind (A = 0) and friction the model is the linear oscillator
    I φ̈ = −K_φ (φ − φ_n) − c_φ φ̇."""
    q = list(Q)
    q[5], q[3] = 0.0, 0.0
    for x in ([0.05, 0.0], [-0.02, 0.3], [0.1, -0.2]):
        acc = dm.tilt_rhs(np.array(x), 0.5, q, K)[1]
        assert acc == pytest.approx((-q[1] * (x[0] - q[10]) - q[2] * x[1]) / q[0], rel=1e-12)


def test_casadi_jacobian_matches_finite_differences():
    """AD of the SX rhs against central differences of the numpy rhs (same function)."""
    x, u = ca.SX.sym("x", 2), ca.SX.sym("u")
    p = ca.SX.sym("p", len(dm.TILT_PARAMETERS))
    f = ca.Function("f", [x, u, p], [dm.tilt_rhs(x, u, p, K)])
    jac = ca.Function("j", [x, u, p], [ca.jacobian(dm.tilt_rhs(x, u, p, K), x)])
    x0, u0 = np.array([0.04, 0.2]), 0.7
    np.testing.assert_allclose(np.asarray(f(x0, u0, Q)).ravel(), dm.tilt_rhs(x0, u0, Q, K),
                               rtol=1e-12)
    fd = np.column_stack([(dm.tilt_rhs(x0 + h, u0, Q, K) - dm.tilt_rhs(x0 - h, u0, Q, K))
                          / (2e-7) for h in (np.array([1e-7, 0]), np.array([0, 1e-7]))])
    np.testing.assert_allclose(np.asarray(jac(x0, u0, Q)), fd, rtol=1e-6, atol=1e-6)


SMALL_STUDY = {
    "name": "periodic_small", "kind": "design", "power_model": "periodic",
    "n_sails": [2], "n_wind_directions": 6,
    "periodic": {"n_intervals": 16, "degree": 3, "period_min_s": 1.0, "period_max_s": 12.0},
    "bins": {"first_m_s": 6.0, "last_m_s": 10.0, "width_m_s": 2.0},
    "site": {"wind": {"distribution": "rayleigh", "mean_m_s": 6.0}},
    "limits": {"cost_budget": 5000.0, "sampling_margin_m": 0.02},
    # these tests check the periodic solver and its certificate; the 3-D run is the shipped
    # study's (its run and check)
    "verification": "none",
}


@pytest.fixture(scope="module")
def periodic_result(tmp_path_factory):
    base = tmp_path_factory.mktemp("periodic")
    path = base / "study.yaml"
    path.write_text(yaml.safe_dump(SMALL_STUDY))
    assert main(["run", str(path), "--out", str(base / "out"), "--quiet"]) == 0
    return base / "out"


def test_periodic_design_orbits_carry_power(periodic_result):
    """The optimum swings in every bin, each orbit's power is below the drag-device bound, and
    the homotopy's quasi-static start is kept in the search log."""
    r = json.loads((periodic_result / "result.json").read_text())
    assert r["status"] == "feasible" and r["kpis"]["power_model"] == "periodic"
    assert len(r["orbits"]) == 3 and "quasi_static" not in r
    # the homotopy's quasi-static start is the search's record: log/, not certified
    start = (periodic_result / "log" / "quasi_static_start.csv").read_text().splitlines()
    assert start[0] == "wind_speed_m_s,power_W,status" and len(start) == 4
    for o in r["orbits"]:
        assert o["mean_power_W"] > 0.1
        assert np.ptp(o["tilt_rad"]) > math.radians(1)
    assert r["audit"]["verdict"] == "pass"
    for o, bound in zip(r["orbits"], [row for row in r["audit"]["lines"]], strict=True):
        assert not bound["flags"], o["wind_speed_m_s"]


def test_orbit_energy_balance(periodic_result):
    """Over a closed orbit the aerodynamic work equals the PTO plus friction work (the springs
    and the inertia return what they store): ∮ M_a φ̇ dt = ∮ (c_φ φ̇² + F_φ φ̇ tanh) dt."""
    from scipy.integrate import solve_ivp

    from sailopt.config.loader import load_study
    from sailopt.studies.design import model_constants

    r = json.loads((periodic_result / "result.json").read_text())
    # the study's own model (its aerodynamics section, the fitted model by default)
    k = model_constants(load_study(periodic_result.parent / "study.yaml"))
    design = Design.from_values(r["design"], n_sails=2, constants=k)
    terms = orbit_check.tilt_terms(design, 6)
    o = r["orbits"][1]
    v_sail = float(dm.wind_at_height_m_s(o["wind_speed_m_s"], terms.sail_height_m, k))
    q = terms.parameters(v_sail, o["neutral_tilt_rad"], 1.225, k.generator_efficiency)
    T = o["period_s"]
    guard = guard_amplitude_rad(math.radians(10.0), k)
    x = [o["tilt_rad"][0], o["tilt_rate_rad_s"][0], 0.0, 0.0]

    def rhs(_t, y):
        u = dm.closed_loop_windage(y[:2], o["windage_max"], guard, q, k)
        dx = dm.tilt_rhs(y[:2], u, q, k)
        aero = dm.aero_moment_Nm(y[0], y[1], u, q, k) * y[1]
        loss = q[2] * y[1] ** 2 + q[3] * y[1] * math.tanh(y[1] / dm.FRICTION_RATE_RAD_S)
        return [dx[0], dx[1], aero, loss]
    x = solve_ivp(rhs, (0.0, T), x, method="DOP853", rtol=1e-11, atol=1e-13).y[:, -1]
    assert x[2] > 0
    stored_change = (0.5 * q[0] * (x[1] ** 2 - o["tilt_rate_rad_s"][0] ** 2)
                     + 0.5 * q[1] * ((x[0] - q[10]) ** 2 - (o["tilt_rad"][0] - q[10]) ** 2))
    assert x[2] - x[3] == pytest.approx(stored_change, abs=1e-6 * x[2])
    assert abs(x[2] - x[3]) < 1e-3 * x[2]


def test_certificate_passes_on_the_genuine_result_but_for_its_3d_verification(
        periodic_result, capsys):
    """Every figure of the periodic result is recomputed and holds (orbits re-simulated, the
    Floquet multipliers); the one failure is that it was not run in the 3-D model
    (``verification: none``): a design not verified in 3-D is never certified."""
    assert main(["check", str(periodic_result)]) == 1
    out = capsys.readouterr().out
    assert "closes after one period" in out and "Floquet" in out
    failed = [ln for ln in out.splitlines() if ln.lstrip().startswith("FAIL")]
    assert len(failed) == 1 and "not verified in the 3-D model" in failed[0], failed


def _tampered(periodic_result, tmp_path, edit):
    import shutil

    dst = tmp_path / "tampered"
    shutil.copytree(periodic_result, dst)
    r = json.loads((dst / "result.json").read_text())
    edit(r)
    (dst / "result.json").write_text(json.dumps(r))
    return dst


def test_certificate_fails_on_an_orbit_that_does_not_close(periodic_result, tmp_path, capsys):
    """A 5 % longer period leaves the re-simulated state away from x(0)."""
    def edit(r):
        r["orbits"][1]["period_s"] *= 1.05
    assert main(["check", str(_tampered(periodic_result, tmp_path, edit))]) == 1
    out = capsys.readouterr().out
    assert "FAIL" in out and "closes after one period" in out


def test_certificate_fails_on_a_wrong_orbit_power(periodic_result, tmp_path, capsys):
    """A recorded power 20 % above what the orbit delivers is caught by the re-simulation."""
    def edit(r):
        r["orbits"][0]["mean_power_W"] *= 1.2
    assert main(["check", str(_tampered(periodic_result, tmp_path, edit))]) == 1
    assert "cycle power matches the NLP" in capsys.readouterr().out


def test_certificate_fails_on_a_leg_force_above_its_design_force(periodic_result, tmp_path,
                                                                 capsys):
    """A design force lowered to the static envelope leaves nothing for the orbit's springs and
    dampers: caught on the dense re-simulated samples."""
    def edit(r):
        d = r["design"]
        d["leg_force_design_N"]["value"] = d["leg_force_static_N"]["value"]
    assert main(["check", str(_tampered(periodic_result, tmp_path, edit))]) == 1
    out = capsys.readouterr().out
    assert any(line.startswith("  FAIL orbit") and "leg force" in line
               for line in out.splitlines())


def test_periodic_aero_sensitivities_are_the_envelope_theorem(periodic_result):
    """The periodic design's sensitivities to the fitted model's constants (∂L/∂c from the
    least-squares multipliers of its KKT conditions at the stored design, issue 19) obey the
    envelope theorem: a central finite difference of the re-optimised periodic AEP (design and
    orbits re-solved by IPOPT, warm from the optimum) in C_D0 and in k_L matches them within
    1e-3 (measured: 2e-9 and 7e-7). IPOPT's own multipliers of a warm re-solve give the same
    sensitivities (measured within 6e-8; 1e-5 asserted, plus 1e-6 of the largest for the stall
    constants' near-zero ones, which IPOPT's multipliers of rows near their bounds move)."""
    from sailopt.config.loader import load_study
    from sailopt.problems import design as dn
    from sailopt.problems.design import scenarios as sc
    from sailopt.studies.design_rebuild import rebuilt_solution
    from tests.aero_small import optimum_central_difference

    r = json.loads((periodic_result / "result.json").read_text())
    study = load_study(periodic_result.parent / "study.yaml")
    spec, inputs, sol, _ = rebuilt_solution(study, r)
    stored = {e["constant"]: e["d_objective_d_constant"] for e in r["aero_sensitivities"]}
    assert len(stored) == 7 and stored["zero_lift_drag_coefficient"] > 0  # a drag machine
    largest = max(abs(v) for v in stored.values())
    site, limits, bounds = inputs.site, inputs.limits, inputs.bounds
    again = dn.design_nlp(spec).solve(site, limits, bounds, sol.x, warm=True)
    assert again.ok and again.objective_value == pytest.approx(sol.objective_value, rel=1e-6)
    for e in sc.aero_sensitivities(spec, site, again.x, again.lam_g):
        assert stored[e["constant"]] == pytest.approx(e["d_objective_d_constant"], rel=1e-5,
                                                      abs=1e-6 * largest), e["constant"]
    for name in ("zero_lift_drag_coefficient", "lift_slope_factor"):
        fd = optimum_central_difference(spec, site, limits, bounds, again, name, 1e-3)
        assert stored[name] == pytest.approx(fd, rel=1e-3), name


def test_certificate_fails_on_an_edited_periodic_aero_sensitivity(periodic_result, tmp_path,
                                                                  capsys):
    """check recomputes the periodic design's aerodynamic sensitivities at the stored design
    (the least-squares KKT multipliers there, no re-solve): C_D0's edited by 1 % fails, named."""
    def edit(r):
        (e,) = [e for e in r["aero_sensitivities"]
                if e["constant"] == "zero_lift_drag_coefficient"]
        e["d_objective_d_constant"] *= 1.01
    assert main(["check", str(_tampered(periodic_result, tmp_path, edit))]) == 1
    assert any(line.startswith("  FAIL aero_sensitivities: zero_lift_drag_coefficient stored")
               for line in capsys.readouterr().out.splitlines())


def test_slsqp_time_limit_is_reported_not_hidden():
    """The benchmark's SLSQP stopped by its time limit says so and returns the point reached."""
    from sailopt.bench import design as db
    from sailopt.problems import design as dn

    spec = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(4.0, 8.0), tilt_limit_rad=math.radians(10),
                         n_alpha=3)
    bounds = {"outer_diameter_m": (2, 8), "inner_diameter_m": (0.3, 2.5),
              "section_height_m": (0.3, 1.0), "mast_length_m": (4, 12),
              "upper_side_m": (0.6, 2), "lower_side_m": (1.0, 3.0),
              "platform_height_m": (0.5, 2), "stiffness_N_m": (1e3, 1e6),
              "damping_N_s_m": (1, 1e5), "leg_force_design_N": (0, 2e5),
              "leg_force_static_N": (0, 1e6), "leg_rate_max_m_rad": (0, 20),
              "amplitude_rad": (0, math.radians(10)), "windage": (0.1, 1.0),
              "preload_m": (0, 0.3)}
    limits = {"leg_length_min_m": 0.5, "leg_length_max_m": 3.0, "cylinder_dead_length_m": 0.2,
              "leg_sampling_margin_m": 0.0,
              "spring_stroke_m": 0.3,
              "condition_number_max": 100, "cost_budget": 5000, "aep_min_J": 0,
              "mass_max_kg": 1000, "rest_tilt_eigenvalue_min_rad2_s2": 0.25}
    params = [1.225, 3.5, 0.0, 42.0, 1.35, 0.5]
    nlp = dn.design_nlp(spec)
    x0 = dn.initial_guess(nlp, {}, params, bounds)
    out = db.slsqp(nlp, params, limits, bounds, x0, time_limit_s=1e-9)
    assert out["stopped_at_time_limit"] and not out["success"]
    assert out["iterations"] == 0
    assert out["objective"] == pytest.approx(nlp.evaluate(np.clip(x0, *nlp.x_bounds(bounds)),
                                                          params)[1]["aep_J"], rel=1e-12)


def test_benchmark_starts_are_reproducible_and_within_their_spread():
    """The perturbed start designs (benchmark, periodic multi-start): the first is the study's,
    the others scale every
    value by a factor within ±10 %, and the same seed gives the same starts on every run."""
    from sailopt.problems import design as dn

    design = {"outer_diameter_m": 6.0, "stiffness_N_m": 2e5, "platform_height_m": 1.2}
    a, b = dn.perturbed_designs(design, 3), dn.perturbed_designs(design, 3)
    assert a == b and a[0] == design and len(a) == 4
    for d in a[1:]:
        ratios = np.array([d[n] / design[n] for n in design])
        assert np.all(np.abs(ratios - 1.0) <= 0.1) and np.any(np.abs(ratios - 1.0) > 1e-3)


@pytest.mark.parametrize("phi,rate", [(0.05, 0.0), (0.08, 0.3), (-0.06, -0.4), (0.12, 0.9)])
def test_tilt_aerodynamics_is_the_3d_model_restricted_to_the_wind_plane(phi, rate):
    """For a pure tilt about the mass centre in the plane of the wind, the 3-D model's
    aerodynamic force (physics.dynamics.aerodynamic_load, apparent wind from the body's motion)
    gives about the mass centre, along the tilt axis, the tilt model's moment M_a(φ, φ̇, u)."""
    from dataclasses import replace

    from sailopt.bench.simulation import benchmark_station
    from sailopt.physics.dynamics import (
        aerodynamic_load,
        mass_centre_arm_m,
        motion_from_state,
        state_vector,
    )

    model = replace(benchmark_station(), shear_exponent=0.0)  # the tilt model's uniform wind
    V, u = 7.0, 0.8
    # wind direction α = 0 blows along +y; a downwind tilt φ is a roll of −φ about x
    p0 = np.array([0.0, 0.0, 1.0])
    R = motion_from_state(state_vector(p0, [-phi, 0.0, 0.0])).R
    assert R[1, 2] == pytest.approx(math.sin(phi))  # the mast leans downwind
    omega = np.array([-rate, 0.0, 0.0])
    r_c = mass_centre_arm_m(model, R)
    x = state_vector(p0, [-phi, 0.0, 0.0], -np.cross(omega, r_c), omega)  # S at rest
    load = aerodynamic_load(model, motion_from_state(x), u, [V, 0.0])
    moment_3d = -np.cross(load.arm_m - r_c, load.force_N)[0]
    aero = model.aero
    k = dm.ModelConstants(zero_lift_drag_coefficient=aero.zero_lift_drag_coefficient,
                          oswald_efficiency=aero.oswald_efficiency,
                          stall_width_rad=aero.stall_width_rad)
    arm = model.aero_centre_height_m - model.mass.com_height_m
    q = [1.0, 0.0, 0.0, 0.0, arm, model.sail_area_m2, aero.aspect_ratio, aero.stall_angle_rad,
         model.air_density_kg_m3, V, 0.0, 0.9]
    assert dm.aero_moment_Nm(phi, rate, u, q, k) == pytest.approx(moment_3d, rel=1e-9)


def test_rest_stability_of_the_6dof_model():
    """The 6-DOF station at rest is an inverted pendulum on springs: with stiff legs
    (k = 1e6 N/m) every eigenvalue of M⁻¹K is positive; with soft ones (k = 1e3 N/m) the
    weight 9 m above a 0.6/1.0 m platform wins and the two tilt directions, equal by the
    platform's three-fold symmetry, become unstable. The springs carry the weight at home."""
    from sailopt.studies.design_full_model import rest_stability

    d = {"outer_diameter_m": 7.4, "inner_diameter_m": 0.3, "section_height_m": 0.55,
         "mast_length_m": 12.0, "upper_side_m": 0.6, "lower_side_m": 1.0,
         "platform_height_m": 1.95, "damping_N_s_m": 40.0, "leg_force_design_N": 0.0,
         "leg_force_static_N": 0.0, "leg_rate_max_m_rad": 0.0}
    stiff = rest_stability(Design.from_values(d | {"stiffness_N_m": 1e6}, n_sails=2, constants=K))
    soft = rest_stability(Design.from_values(d | {"stiffness_N_m": 1e3}, n_sails=2, constants=K))
    assert stiff["stable"] and min(stiff["eigenvalues_rad2_s2"]) > 0
    assert abs(stiff["sag_m"]) < 1e-9 and abs(soft["sag_m"]) < 1e-9
    lam = sorted(soft["eigenvalues_rad2_s2"])
    assert not soft["stable"] and lam[0] < 0
    assert lam[0] == pytest.approx(lam[1], rel=1e-9)
    assert soft["growth_rate_per_s"] == pytest.approx(math.sqrt(-lam[0]), rel=1e-12)


def test_liouville_multiplier_of_the_collocated_orbit():
    """For an autonomous planar system one Floquet multiplier of a periodic orbit is 1 and the
    other is det Φ(T) = exp(∮ div f dt) (Liouville). On the damped linear oscillator
    φ̈ = −ω²φ − 2ζωφ̇ (div f = −2ζω), scipy's expm gives det Φ(T) = exp(−2ζωT), and
    log_multiplier of the quadrature's mean divergence gives its log."""
    from scipy.linalg import expm

    for omega, zeta, T in ((1.0, 0.05, 6.0), (2.5, 0.3, 1.7), (0.7, 0.0, 9.0)):
        M = expm(np.array([[0.0, 1.0], [-omega**2, -2 * zeta * omega]]) * T)
        assert float(dp.log_multiplier(T, -2 * zeta * omega)) == pytest.approx(
            math.log(np.linalg.det(M)), abs=1e-10)


def test_orbit_divergence_is_the_closed_loop_rate_derivative():
    """orbit_functions' second "power" entry is div f = ∂φ̈/∂φ̇ of the closed-loop rhs (the
    windage law's feedback included): against central differences of closed_loop_tilt_rhs at
    random states, 1e-6 relative."""
    k = dm.ModelConstants()
    q = [5e4, 6e4, 3e3, 20.0, 12.0, 60.0, 3.0, 0.17, 1.225, 8.0, -0.02, 0.9]
    guard = 0.15
    fn = dp.orbit_functions(k, guard)
    rng = np.random.default_rng(3)
    for _ in range(20):
        x = np.array([rng.uniform(-0.12, 0.12), rng.uniform(-0.3, 0.3)])
        div = float(fn["power"](x, 0.8, q, ca.DM(0, 1), 0.0)[1])
        h = 1e-6
        fd = (dm.closed_loop_tilt_rhs(x + [0, h], 0.8, guard, q, k)[1]
              - dm.closed_loop_tilt_rhs(x - [0, h], 0.8, guard, q, k)[1]) / (2 * h)
        assert div == pytest.approx(fd, rel=1e-6, abs=1e-9)


def test_multistart_keeps_the_best_converged_end_and_reports_every_start(monkeypatch):
    """The periodic multi-start: every start's homotopy runs (from the study's start first, then
    from the perturbed designs), the best converged AEP is kept, a failed start is listed with no
    objective, and every stage of every start counts in the stages (stubbed homotopy)."""
    from sailopt.problems import design as dn
    from sailopt.problems.design import strategy

    ends = {0: ("optimal", 5.0), 1: ("not_converged", 9.0), 2: ("optimal", 7.0)}
    seen = []

    def fake(spec, params, limits, bounds, design0, stages):
        k = len(seen)
        seen.append(design0)
        status, value = ends[k]
        sol = dn.DesignSolution(status, "Solve_Succeeded" if status == "optimal" else
                                "Maximum_Iterations_Exceeded", 10 + k, 0.1, value, np.zeros(1),
                                ["x"], np.zeros(1), np.zeros(0), np.zeros(1), [], {})
        stages.append(("quasi-static design (start of the homotopy)", sol))
        stages.append(("design free, warm from the orbits", sol))
        return sol

    monkeypatch.setattr(strategy, "_solve_periodic", fake)
    monkeypatch.setattr(strategy, "settle_flat_directions", lambda nlp, sol, site: sol)
    monkeypatch.setattr(strategy, "design_nlp", lambda spec: None)
    spec = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(4.0, 8.0), tilt_limit_rad=0.17,
                         power_model="periodic")
    design0 = {"outer_diameter_m": 6.0, "stiffness_N_m": 2e5}
    final = dn.solve_design(spec, [1.2] * 6, {}, {}, design0, n_starts=3)
    assert seen[0] == design0 and seen[1:] == dn.perturbed_designs(design0, 2)[1:]
    assert final.objective_value == 7.0
    assert [s["objective"] for s in final.starts] == [5.0, None, 7.0]
    assert [s["kept"] for s in final.starts] == [False, False, True]
    assert len(final.stages) == 6 and final.stages[0]["stage"].startswith("start 1: ")
    with pytest.raises(ValueError, match="n_starts"):
        dn.solve_design(spec, [1.2] * 6, {}, {}, design0, n_starts=0)


def test_multistart_keeps_the_earliest_of_ends_at_one_optimum(monkeypatch):
    """Ends within SAME_OPTIMUM_REL of the best are one optimum reached twice: the earliest start
    is kept, so a last-digit difference between them (another CPU) does not pick another
    start's design; a clearly better later end still wins."""
    from sailopt.problems import design as dn
    from sailopt.problems.design import strategy

    def keep(values):
        ends = [dn.DesignSolution("optimal", "Solve_Succeeded", 1, 0.1, v, np.zeros(1), ["x"],
                                  np.zeros(1), np.zeros(0), np.zeros(1), [], {})
                for v in values]
        spec = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(4.0, 8.0), tilt_limit_rad=0.17)
        return [s["kept"] for s in strategy.keep_best_start(spec, ends).starts]

    tiny = 0.5 * strategy.SAME_OPTIMUM_REL
    assert keep([1.0, 1.0 + tiny, 0.5]) == [True, False, False]
    assert keep([1.0 - tiny, 1.0, 0.5]) == [True, False, False]
    assert keep([1.0, 1.0 + 4 * strategy.SAME_OPTIMUM_REL]) == [False, True]
