"""Preload redistribution QP: both implementations solve the same strictly convex QP exactly."""

import math

import numpy as np
import pytest

from sailopt.bench.preload import bench_preload_qp
from sailopt.physics.platform import jacobian, leg_wrench_N, octahedral_singular_yaw_rad, tilt_pose
from sailopt.physics.platform_geometry import PlatformGeometry
from sailopt.physics.rotations import rot_z
from sailopt.problems.preload import (
    INFEASIBLE,
    OPTIMAL,
    SINGULAR,
    PreloadQPConfig,
    PreloadQPCvxpy,
    PreloadQPFast,
    build_preload_qp,
    kkt_residual,
    wind_frame_rows,
)

GEOM = PlatformGeometry.octahedral(0.8, 1.6, 1.0)
K = 4e4 * np.array([1.0, 1.15, 0.9, 1.05, 0.85, 1.1])
WEIGHTS = np.array([1.0, 2.0, 0.5, 1.0, 1.5, 1.0])
CFG = PreloadQPConfig(stiffness_N_m=K, l_max_m=0.2, weights=WEIGHTS)
EQUAL_CFG = PreloadQPConfig(stiffness_N_m=4e4, l_max_m=0.2)
WORK_CFG = PreloadQPConfig(stiffness_N_m=4e4, l_max_m=0.2, prescribed=("work",))
OUT_OF_PLANE = (0, 4, 5)  # F_x', M_y', M_z in the wind frame
M_X = 3


@pytest.fixture(scope="module")
def cvx():
    """One cvxpy problem per config, compiled once for the module."""
    return {"main": PreloadQPCvxpy(CFG), "equal": PreloadQPCvxpy(EQUAL_CFG),
            "work": PreloadQPCvxpy(WORK_CFG)}


def _wind_wrench(p, R, forces, alpha):
    """Legs' wrench in the wind frame [F_x', F_y', F_z, M_x', M_y', M_z], straight from
    platform.leg_wrench_N (independent of the QP's own matrices)."""
    w = leg_wrench_N(GEOM, p, R, forces)
    T = wind_frame_rows(alpha)
    return np.concatenate([T @ w[:3], T @ w[3:]])


def _balanced_f0(p, R, alpha, f_raw, k, l_star, zero=OUT_OF_PLANE):
    """f0 such that f0 − K l* has zero wind-frame components ``zero``: remove them with
    J⁻ᵀ (Jᵀ J⁻ᵀ v = v, wind rotation orthogonal)."""
    J = jacobian(GEOM, p, R)
    T = wind_frame_rows(alpha)
    w = _wind_wrench(p, R, f_raw, alpha)
    v = np.zeros(6)
    v[list(zero)] = w[list(zero)]
    base = np.concatenate([T.T @ v[:3], T.T @ v[3:]])
    return f_raw - np.linalg.solve(J.T, base) + k * l_star


def _case(rng, cfg=CFG, *, rate=math.inf, rating=False, zero_moment=False, l_max=None,
          sched="random", prev=None):
    """A feasible request by construction: l* in the box meets every equality."""
    if l_max is not None or rate < math.inf:
        cfg = PreloadQPConfig(stiffness_N_m=cfg.stiffness_N_m, l_max_m=l_max or cfg.l_max_m,
                              weights=cfg.weights, rate_max_m_s=rate, dt_s=0.01)
    alpha = rng.uniform(-math.pi, math.pi)
    p, R = tilt_pose(GEOM, alpha, rng.uniform(-0.15, 0.15), rng.uniform(0.0, 2.0))
    lmax = cfg.l_max_m
    l_prev = rng.uniform(0, lmax) if prev is None else np.broadcast_to(prev, (6,)).copy()
    r = cfg.rate_max_m_s * cfg.dt_s
    lo, hi = np.maximum(0, l_prev - r), np.minimum(lmax, l_prev + r)
    l_star = rng.uniform(lo, hi)
    zero = OUT_OF_PLANE + ((M_X,) if zero_moment else ())
    f0 = _balanced_f0(p, R, alpha, rng.normal(0, 3000, 6), cfg.stiffness_N_m, l_star, zero)
    f_star = f0 - cfg.stiffness_N_m * l_star
    if rating:
        cfg = PreloadQPConfig(stiffness_N_m=cfg.stiffness_N_m, l_max_m=cfg.l_max_m,
                              weights=cfg.weights, rate_max_m_s=cfg.rate_max_m_s, dt_s=cfg.dt_s,
                              force_rating_N=np.abs(f_star) * rng.uniform(1.0, 1.3, 6) + 1.0)
    M_ref = _wind_wrench(p, R, f_star, alpha)[M_X]
    l_sched = {"random": rng.uniform(0, lmax, 6), "zero": np.zeros(6), "star": l_star}[sched]
    data = build_preload_qp(cfg, GEOM, p, R, f0, alpha, l_sched, l_prev, M_ref)
    return data, (p, R, alpha, f0, M_ref)


def _cases(seed, n):
    rng = np.random.default_rng(seed)
    out = [_case(rng)[0] for _ in range(n)]
    out += [_case(rng, rating=True)[0] for _ in range(n // 4)]
    out += [_case(rng, rate=0.5)[0] for _ in range(n // 4)]
    out += [_case(rng, sched="zero", prev=0.0, rate=0.3)[0] for _ in range(n // 8)]
    out += [_case(rng, l_max=0.01)[0] for _ in range(n // 8)]
    out += [_case(rng, zero_moment=True)[0] for _ in range(n // 8)]
    return out


RANDOM = _cases(11, 120)


def test_equality_matrix_has_rank_4_at_regular_poses():
    """At regular tilt poses the 4×6 rows of (M_x', F_x', M_y', M_z) have rank 4: with J
    invertible and K diagonal positive, −S T Jᵀ K has the rank of the selection S."""
    for data in RANDOM[:40]:
        assert data.status == "ok"
        s = np.linalg.svd(data.A, compute_uv=False)
        assert data.A.shape == (4, 6) and s[-1] / s[0] > 1e-3


def test_kkt_residuals_of_both_paths_on_random_feasible_cases(cvx):
    """Both answers are KKT points of the normalised QP: stationarity, primal feasibility,
    dual sign and complementarity ≤ 1e-10 (fast, exact active set) and ≤ 1e-9 (interior point)."""
    fast = PreloadQPFast(CFG)
    for data in RANDOM:
        a, b = fast.solve(data), cvx["main"].solve(data)
        assert a.status == b.status == OPTIMAL
        assert a.kkt.max <= 1e-10, a.kkt
        assert b.kkt.max <= 1e-9, b.kkt
        assert kkt_residual(data, a) == a.kkt


def test_both_paths_agree_on_random_and_edge_cases(cvx):
    """≥ 200 cases (random, ratings and rate limits active, all at zero, tight l_max, zero
    return moment): |l_fast − l_cvxpy| ≤ 1e-8 m, same status, and the active bounds hold."""
    fast = PreloadQPFast(CFG)
    extra = _cases(12, 80)
    assert len(RANDOM) + len(extra) >= 200
    n_active = 0
    for data in RANDOM + extra:
        a, b = fast.solve(data), cvx["main"].solve(data)
        assert a.status == b.status
        np.testing.assert_allclose(a.l_m, b.l_m, rtol=0, atol=1e-8)
        n_active += bool(a.active_set)
        for leg, side in a.active_set:
            bound = data.lower[leg] if side == "lower" else data.upper[leg]
            assert a.l_m[leg] == pytest.approx(bound * data.length_scale_m, abs=1e-14)
    assert n_active > 100  # the edge cases really exercise the bounds


def test_answer_meets_the_wrench_requests_and_the_limits(cvx):
    """From the answer alone: f = f0 − K l, the legs' wind-frame wrench (platform.leg_wrench_N)
    has M_x' = M_ref and F_x' = M_y' = M_z = 0, |f| ≤ rating, |l − l_prev| ≤ r Δt, 0 ≤ l ≤ l_max."""
    rng = np.random.default_rng(5)
    fast = PreloadQPFast(CFG)
    for _ in range(20):
        data, (p, R, alpha, f0, M_ref) = _case(rng, rating=True, rate=0.5)
        res = fast.solve(data)
        cfg = data.config
        np.testing.assert_allclose(res.forces_N, f0 - cfg.stiffness_N_m * res.l_m, rtol=1e-14)
        w = _wind_wrench(p, R, res.forces_N, alpha)
        scale = np.abs(f0).max()
        assert w[M_X] == pytest.approx(M_ref, abs=1e-9 * scale)
        np.testing.assert_allclose(w[list(OUT_OF_PLANE)], 0.0, atol=1e-9 * scale)
        assert np.all(np.abs(res.forces_N) <= cfg.force_rating_N * (1 + 1e-12))
        assert np.all(np.abs(res.l_m - data.x_prev * data.length_scale_m)
                      <= cfg.rate_max_m_s * cfg.dt_s + 1e-14)
        assert np.all(res.l_m >= -1e-15) and np.all(res.l_m <= cfg.l_max_m + 1e-15)


def test_feasible_schedule_is_returned_exactly(cvx):
    """Hand case: equal k, symmetric home pose (yaw only), l_sched = l_prev = l* meeting the
    equalities inside the box. l* is the unconstrained minimiser (objective 0) and feasible,
    so it is THE solution; no bound is active."""
    rng = np.random.default_rng(3)
    alpha = 0.3
    p, R = GEOM.home_position_m, rot_z(0.0)
    l_star = np.array([0.05, 0.07, 0.06, 0.05, 0.08, 0.04])
    f0 = _balanced_f0(p, R, alpha, rng.normal(0, 2000, 6), 4e4, l_star)
    M_ref = _wind_wrench(p, R, f0 - 4e4 * l_star, alpha)[M_X]
    data = build_preload_qp(EQUAL_CFG, GEOM, p, R, f0, alpha, l_star, l_star, M_ref)
    for res in (PreloadQPFast(EQUAL_CFG).solve(data), cvx["equal"].solve(data)):
        assert res.status == OPTIMAL and res.feasible
        np.testing.assert_allclose(res.l_m, l_star, rtol=0, atol=1e-9)
    assert PreloadQPFast(EQUAL_CFG).solve(data).active_set == ()


def test_single_work_row_gives_the_projection_onto_the_plane(cvx):
    """Hand case, eq. 20 as the only row: with equal k and w the objective is ½ h ‖l − l_s‖²
    (l_prev = l_s), so the answer is the orthogonal projection of l_s onto
    {k Σ(Δl_i/2 + l_i)Δl_i = W}: l = l_s + (c − aᵀl_s) a/‖a‖², a = kΔl, c = W − ½kΣΔl²."""
    p, R = tilt_pose(GEOM, 0.4, math.radians(5), 2.0)
    dl = np.array([-0.09, 0.08, 0.10, -0.10, 0.04, 0.06])
    l_s = np.full(6, 0.08)
    W = 4e4 * (0.5 * dl + l_s) @ dl + 12.0
    data = build_preload_qp(WORK_CFG, GEOM, p, R, np.zeros(6), 0.4, l_s, l_s,
                            targets={"work": W}, dl_m=dl)
    a, c = 4e4 * dl, W - 0.5 * 4e4 * dl @ dl
    want = l_s + (c - a @ l_s) * a / (a @ a)
    for res in (PreloadQPFast(WORK_CFG).solve(data), cvx["work"].solve(data)):
        assert res.status == OPTIMAL
        np.testing.assert_allclose(res.l_m, want, rtol=0, atol=1e-10)
        assert 4e4 * (0.5 * dl + res.l_m) @ dl == pytest.approx(W, rel=1e-12)


def test_infeasible_request_returns_the_least_violation_answer(cvx):
    """A return moment no preload in a 5 mm stroke can give: both paths return status
    'infeasible_least_violation', feasible False, the same l (1e-8 m), a non-zero residual in
    N·m, and the fast answer is the exact minimiser of the penalised problem over the box."""
    rng = np.random.default_rng(8)
    fast = PreloadQPFast(CFG)
    tight = PreloadQPConfig(stiffness_N_m=K, l_max_m=0.005, weights=WEIGHTS)
    for _ in range(10):
        base, (p, R, alpha, f0, M_ref) = _case(rng)
        data = build_preload_qp(tight, GEOM, p, R, f0, alpha, np.zeros(6), np.zeros(6),
                                M_ref + 5e4)
        a, b = fast.solve(data), cvx["main"].solve(data)
        assert a.status == b.status == INFEASIBLE and not a.feasible and not b.feasible
        np.testing.assert_allclose(a.l_m, b.l_m, rtol=0, atol=1e-8)
        assert abs(a.equality_residual[0]) > 1.0
        assert a.kkt.max <= 1e-9

        def penalised(x, d=data):
            r = d.A @ x - d.b
            return 0.5 * x @ (d.hessian_diag * x) + d.linear @ x + 0.5 * d.mu * r @ r

        x_a = a.l_m / data.length_scale_m
        for _ in range(50):
            trial = rng.uniform(data.lower, data.upper)
            assert penalised(x_a) <= penalised(trial)


@pytest.mark.parametrize("branch", [1, -1])
def test_singular_pose_is_refused_by_status(cvx, branch):
    """At the octahedral platform's singular yaws (±90° from the central pose, Fichter 1986)
    the builder marks the data 'singular_pose' with κ in the message; both paths return that
    status, hold l_prev and never raise."""
    yaw = octahedral_singular_yaw_rad(GEOM, branch)
    p, R = GEOM.home_position_m, rot_z(yaw)
    l_prev = np.full(6, 0.03)
    data = build_preload_qp(CFG, GEOM, p, R, np.zeros(6), 0.0, l_prev, l_prev, 10.0)
    assert data.status == SINGULAR and "condition number" in data.message
    for res in (PreloadQPFast(CFG).solve(data), cvx["main"].solve(data)):
        assert res.status == SINGULAR and not res.feasible
        np.testing.assert_allclose(res.l_m, l_prev)
        assert "singular" in res.message and math.isnan(res.kkt.max)


def test_rank_deficient_rows_are_refused():
    """Prescribing F_z together with a work row whose Δl are all zero leaves a zero row:
    rank-deficient, refused by status."""
    cfg = PreloadQPConfig(stiffness_N_m=4e4, l_max_m=0.2, prescribed=("M_x'", "work"))
    p, R = GEOM.home_pose
    data = build_preload_qp(cfg, GEOM, p, R, np.zeros(6), 0.0, np.zeros(6), np.zeros(6),
                            targets={"work": 1.0}, dl_m=np.zeros(6))
    assert data.status == SINGULAR and "rank-deficient" in data.message


def test_warm_start_does_not_change_the_answer():
    """The warm start (previous working set) only saves iterations: a reset solver gives the
    same preloads to 1e-12 m on a sequence with changing active sets."""
    warm, cold = PreloadQPFast(CFG), PreloadQPFast(CFG)
    for data in RANDOM[:60]:
        cold.reset()
        np.testing.assert_allclose(warm.solve(data).l_m, cold.solve(data).l_m, atol=1e-12)


def test_moments_about_another_point_follow_the_shift_law():
    """moment_point_m = c prescribes M_c = M_p + (p − c) × F: the answer's leg wrench about c
    has the requested return moment."""
    rng = np.random.default_rng(9)
    data0, (p, R, alpha, f0, _) = _case(rng)
    S = p + np.array([0.0, 0.0, 2.0])
    data = build_preload_qp(CFG, GEOM, p, R, f0, alpha, np.full(6, 0.1), data0.x_prev * 0.2,
                            25.0, moment_point_m=S)
    res = PreloadQPFast(CFG).solve(data)
    assert res.status == OPTIMAL
    w = leg_wrench_N(GEOM, p, R, res.forces_N)
    M_S = w[3:] + np.cross(p - S, w[:3])
    assert wind_frame_rows(alpha)[0] @ M_S == pytest.approx(25.0, abs=1e-7)


@pytest.mark.parametrize("kwargs, word", [
    ({"prescribed": ("M_q",)}, "prescribed"),
    ({"stiffness_N_m": [1.0, 2.0]}, "stiffness_N_m"),
    ({"l_max_m": -0.1}, "l_max_m"),
    ({"dt_s": 0.0}, "dt_s"),
])
def test_bad_config_names_the_field(kwargs, word):
    args = {"stiffness_N_m": 4e4, "l_max_m": 0.2} | kwargs
    with pytest.raises(ValueError, match=word):
        PreloadQPConfig(**args)


def test_bad_step_input_names_the_argument():
    p, R = GEOM.home_pose
    with pytest.raises(ValueError, match="l_prev_m"):
        build_preload_qp(CFG, GEOM, p, R, np.zeros(6), 0.0, np.zeros(6), np.full(6, 0.5), 0.0)
    with pytest.raises(ValueError, match="work"):
        build_preload_qp(WORK_CFG, GEOM, p, R, np.zeros(6), 0.0, np.zeros(6), np.zeros(6))


def test_bench_runs_on_a_short_sequence():
    """The benchmark's two paths agree on its own sequence (no timing is asserted)."""
    out = bench_preload_qp(n_steps=25, seed=1)
    assert out["n_steps"] == 25 and out["statuses_agree"]
    assert out["max_disagreement_m"] <= 1e-8
    assert out["fast_max_kkt_residual"] <= 1e-9
