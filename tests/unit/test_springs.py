"""The seeds' spring, stiffness and preload formulas (seed 000 §3.3, eqs. 19–20)."""

import math

import casadi as ca
import numpy as np
import pytest

from sailopt.physics.legs import LegModel, leg_potential_J, spring_force_N
from sailopt.physics.platform_geometry import PlatformGeometry
from sailopt.physics.springs import (
    actuator_force_N,
    external_moment_Nm,
    external_work_J,
    per_leg_preload_m,
    preload_schedule,
    seed_damper_force_N,
    seed_preload_m,
    seed_stiffness_N_m,
    spring_energy_J,
    tilt_leg_changes_m,
)

GEOM = PlatformGeometry.octahedral(0.8, 1.6, 1.0)
BETA = math.radians(5.0)
PIVOT_M = 2.0
DL = tilt_leg_changes_m(GEOM, 0.4, BETA, PIVOT_M)


def test_damper_force_is_the_sum_of_its_three_parts():
    """N_n = N_nM ± kΔl_nD ± k l_nc with N_M = m (a + g_∥) + F_fr, evaluated by hand."""
    N_M = actuator_force_N(3.0, 12.0, 2.0, -9.81 * 0.8)
    assert N_M == pytest.approx(3.0 * (2.0 - 7.848) + 12.0, rel=1e-14)
    k, dl, lc = 2e4, 0.03, 0.01
    assert seed_damper_force_N(N_M, k, dl, lc) == pytest.approx(N_M + k * dl + k * lc, rel=1e-14)
    assert seed_damper_force_N(N_M, k, dl, lc, -1, 1) == pytest.approx(N_M - k * dl + k * lc)
    assert seed_damper_force_N(N_M, k, dl, lc, 1, -1) == pytest.approx(N_M + k * dl - k * lc)


@pytest.mark.parametrize("length_m, preload_m", [(0.95, 0.0), (1.04, 0.02), (1.0, -0.01)])
def test_damper_formula_with_minus_signs_is_the_leg_spring(length_m, preload_m):
    """legs.py's compression-positive spring −k (L − L_free + l_c) is the seeds' formula with
    N_M = 0, Δl_D = L − L_free and both ± taken as −."""
    leg = LegModel(stiffness_N_m=3e4, free_length_m=1.0)
    seed = seed_damper_force_N(0.0, 3e4, length_m - 1.0, preload_m, sign_D=-1, sign_c=-1)
    assert seed == pytest.approx(spring_force_N(leg, length_m, preload_m), rel=1e-14, abs=1e-9)


def test_eq19_stiffness_closes_the_energy_balance_it_comes_from():
    """½ k Σ Δl_i² = M_s β exactly (eq. 19's derivation), and the same energy is the legs'
    stored spring energy Σ V_i(L_home + Δl_i) of legs.py with L_free = L_home."""
    M_s = 180.0
    k = seed_stiffness_N_m(M_s, BETA, DL)
    assert 0.5 * k * np.sum(DL**2) == pytest.approx(M_s * BETA, rel=1e-14)
    legs = [LegModel(stiffness_N_m=k, free_length_m=float(L)) for L in GEOM.home_leg_lengths_m]
    stored = sum(float(leg_potential_J(leg, leg.free_length_m + d))
                 for leg, d in zip(legs, DL, strict=True))
    assert stored == pytest.approx(M_s * BETA, rel=1e-12)
    assert float(spring_energy_J(k, DL)) == pytest.approx(M_s * BETA, rel=1e-14)


def test_eq19_units_close_only_with_a_moment():
    """Dimensional check: k = 2 M_s β/ΣΔl² is N/m only if M_s is N·m (β in rad). Scaling the
    whole platform and pivot by λ scales every Δl by λ, so k must scale by 1/λ²; doubling M_s
    doubles k. The docstring states M_s is a moment in N·m."""
    lam = 2.5
    big = PlatformGeometry.octahedral(0.8 * lam, 1.6 * lam, 1.0 * lam)
    dl_big = tilt_leg_changes_m(big, 0.4, BETA, PIVOT_M * lam)
    np.testing.assert_allclose(dl_big, lam * DL, rtol=1e-12, atol=1e-15)
    k1 = seed_stiffness_N_m(100.0, BETA, DL)
    assert seed_stiffness_N_m(100.0, BETA, dl_big) == pytest.approx(k1 / lam**2, rel=1e-12)
    assert seed_stiffness_N_m(200.0, BETA, DL) == pytest.approx(2 * k1, rel=1e-14)
    doc = seed_stiffness_N_m.__doc__
    assert "MOMENT" in doc and "N·m" in doc


def test_static_balance_would_need_half_the_eq19_stiffness():
    """For Δl ∝ φ (small turns) the springs' restoring moment at β is k ΣΔl²/β = 2 M_s at the
    eq. 19 stiffness: energy balance (body at rest at 0 and β) is not static balance at β."""
    M_s, phi = 50.0, 1e-4
    dl = tilt_leg_changes_m(GEOM, 0.4, phi, PIVOT_M)
    k = seed_stiffness_N_m(M_s, phi, dl)
    h = 1e-7  # restoring moment = dV/dφ by central differences of the spring energy
    dV = (0.5 * k * np.sum(tilt_leg_changes_m(GEOM, 0.4, phi + h, PIVOT_M) ** 2)
          - 0.5 * k * np.sum(tilt_leg_changes_m(GEOM, 0.4, phi - h, PIVOT_M) ** 2)) / (2 * h)
    assert dV == pytest.approx(2 * M_s, rel=1e-3)


def test_external_moment_by_hand():
    """Drag D at height z above the centre drives the tilt with z D; lift L at y downwind
    opposes it with −y L; after a 90° downwind turn the arm (0, z) becomes (z, 0), so the
    same forces give −z L. Weight W at arm y gives + y W."""
    assert external_moment_Nm(100.0, 40.0, 0.0, 2.0) == pytest.approx(200.0)
    assert external_moment_Nm(100.0, 40.0, 0.5, 0.0) == pytest.approx(-20.0)
    assert external_moment_Nm(100.0, 40.0, 0.0, 2.0, math.pi / 2) == pytest.approx(-80.0)
    assert external_moment_Nm(0.0, 0.0, 0.0, 0.0, 0.0, 1000.0, 0.1, 0.0) == pytest.approx(100.0)


@pytest.mark.parametrize("beta", [0.02, 0.2, 1.0])
def test_work_is_the_integral_of_the_moment(beta):
    """dW/dβ = M(β) (CasADi derivative of the closed-form work) and W(0) = 0."""
    b = ca.SX.sym("b")
    args = (120.0, 60.0, 0.3, 2.5)
    extra = (900.0, 0.05, -0.2)
    W = external_work_J(*args, b, *extra)
    dW = ca.Function("dW", [b], [ca.gradient(W, b)])
    assert float(dW(beta)) == pytest.approx(external_moment_Nm(*args, beta, *extra), rel=1e-12)
    assert external_work_J(*args, 0.0, *extra) == pytest.approx(0.0, abs=1e-12)


def test_casadi_and_numpy_agree():
    """Every formula gives the same number on floats and on CasADi symbols."""
    x = ca.SX.sym("x", 3)
    dl = ca.SX.sym("dl", 6)
    vals = [150.0, BETA, 2e4]
    exprs = [
        seed_stiffness_N_m(x[0], x[1], dl),
        seed_preload_m(x[0], 1.5 * x[1], x[2], dl),
        spring_energy_J(x[2], dl, 0.01),
        external_moment_Nm(x[0], 0.4 * x[0], 0.2, 2.0, x[1]),
        seed_damper_force_N(x[0], x[2], dl[0], 0.01, -1, 1),
    ]
    f = ca.Function("f", [x, dl], exprs)
    got = [float(v) for v in f(vals, DL)]
    want = [
        seed_stiffness_N_m(150.0, BETA, DL),
        seed_preload_m(150.0, 1.5 * BETA, 2e4, DL),
        spring_energy_J(2e4, DL, 0.01),
        external_moment_Nm(150.0, 60.0, 0.2, 2.0, BETA),
        seed_damper_force_N(150.0, 2e4, DL[0], 0.01, -1, 1),
    ]
    np.testing.assert_allclose(got, want, rtol=1e-13)


def test_eq20_common_preload_satisfies_its_equation():
    """M_s φ1 = k Σ (Δl_i/2 + l_c) Δl_i at the returned l_c (Δl_1 of the print read as Δl_i)."""
    M_s, k = 150.0, seed_stiffness_N_m(150.0, BETA, DL)
    lc = seed_preload_m(M_s, 1.6 * BETA, k, DL)
    assert lc > 0.0  # φ1 > β needs energy beyond ½kΣΔl² = M_s β, supplied by the preload
    assert float(spring_energy_J(k, DL, lc)) == pytest.approx(M_s * 1.6 * BETA, rel=1e-12)
    assert seed_preload_m(M_s, BETA, k, DL) == pytest.approx(0.0, abs=1e-15)


def test_common_preload_has_no_solution_when_the_changes_cancel():
    """ΣΔl = 0 (legs on one side lengthen as much as the others shorten) makes eq. 20
    independent of a common l_c: refused. A tilt about the upper centroid comes close: ΣΔl is
    second order in φ while Σ|Δl| is first order, so their ratio halves when φ halves."""
    with pytest.raises(ValueError, match="dl_m"):
        seed_preload_m(100.0, 0.1, 2e4, [0.01, -0.01, 0.02, -0.02, 0.005, -0.005])

    def ratio(phi):
        dl = tilt_leg_changes_m(GEOM, 0.4, phi, 0.0)
        return abs(dl.sum()) / np.abs(dl).sum()

    assert ratio(0.02) / ratio(0.04) == pytest.approx(0.5, rel=2e-2)
    assert ratio(0.02) < 1e-2


def test_per_leg_preload_is_the_minimum_norm_solution():
    """Feasible: eq. 20 holds (residual 0), 0 ≤ l ≤ l_max, and the KKT form l = clip(λ k Δl,
    0, l_max) holds with one λ (the projection of 0 onto the equation within the box)."""
    M_s, lmax = 150.0, 0.1
    k = seed_stiffness_N_m(M_s, BETA, DL)
    res = per_leg_preload_m(M_s, 1.8 * BETA, k, DL, lmax)
    assert res.feasible
    assert res.residual_J == pytest.approx(0.0, abs=1e-9)
    assert np.all(res.l_c_m >= 0) and np.all(res.l_c_m <= lmax)
    a = k * DL
    free = (res.l_c_m > 1e-12) & (res.l_c_m < lmax - 1e-12)
    assert free.any()
    lam = res.l_c_m[free][0] / a[free][0]
    np.testing.assert_allclose(res.l_c_m, np.clip(lam * a, 0.0, lmax), atol=1e-14)


def test_per_leg_preload_flags_an_unreachable_request():
    """Asking for more return work than the full stroke can store: the box corner with every
    useful leg at l_max, feasible=False, a negative residual (work short of M_s φ1)."""
    res = per_leg_preload_m(5000.0, 2 * BETA, 2e4, DL, 0.01)
    assert not res.feasible
    np.testing.assert_allclose(res.l_c_m, np.where(DL > 0, 0.01, 0.0))
    assert res.residual_J < 0


def test_preload_schedule_flags_and_equations():
    """Per bin and direction: common l_c meets eq. 20 where flagged ok, per-leg l_c meets it
    (residual 0) where ok; a larger moment needs more preload; the tilt about the centroid of
    this symmetric platform flags the common form."""
    speeds = np.array([3.0, 6.0, 12.0])
    alphas = np.array([0.0, 0.7])
    moment = 2.0 * speeds[:, None] ** 2 * np.ones((1, 2))
    k = seed_stiffness_N_m(float(moment[0, 0]), BETA, DL)
    sched = preload_schedule(GEOM, speeds, alphas, moment, k, BETA, 1.5 * BETA, PIVOT_M, 0.05)
    assert sched.per_leg_l_c_m.shape == (3, 2, 6)
    for i in range(3):
        for j in range(2):
            dl = sched.dl_m[j]
            work = moment[i, j] * 1.5 * BETA
            if sched.common_ok[i, j]:
                lc = sched.common_l_c_m[i, j]
                assert float(spring_energy_J(k, dl, lc)) == pytest.approx(work, rel=1e-10)
            if sched.per_leg_ok[i, j]:
                assert sched.per_leg_residual_J[i, j] == pytest.approx(0.0, abs=1e-8 * work)
    assert sched.per_leg_ok[0].all() and not sched.per_leg_ok[2].any()
    assert np.all(np.linalg.norm(sched.per_leg_l_c_m[1], axis=1)
                  >= np.linalg.norm(sched.per_leg_l_c_m[0], axis=1))
    flat = preload_schedule(GEOM, speeds, alphas, moment, k, BETA, 1.5 * BETA, 0.0, 0.05)
    assert not flat.common_ok.any() and np.isnan(flat.common_l_c_m).all()


@pytest.mark.parametrize("call, word", [
    (lambda: seed_stiffness_N_m(-1.0, BETA, DL), "M_s_Nm"),
    (lambda: seed_stiffness_N_m(1.0, BETA, np.zeros(6)), "dl_m"),
    (lambda: seed_stiffness_N_m(1.0, BETA, DL[:5]), "dl_m"),
    (lambda: seed_damper_force_N(0.0, 1e4, 0.0, 0.0, sign_D=2), "sign_D"),
    (lambda: seed_damper_force_N(0.0, -1e4, 0.0, 0.0), "k_N_m"),
    (lambda: actuator_force_N(-1.0, 0.0, 0.0), "mass_kg"),
    (lambda: seed_preload_m(1.0, 0.1, np.full(6, 2e4), DL), "k_N_m"),
    (lambda: per_leg_preload_m(1.0, 0.1, 2e4, DL, -0.1), "l_c_max_m"),
    (lambda: preload_schedule(GEOM, [3.0], [0.0], np.ones(2), 2e4, BETA, BETA, 1.0, 0.1),
     "moment_Nm"),
])
def test_bad_input_names_the_argument(call, word):
    with pytest.raises(ValueError, match=word):
        call()
