"""Six-leg platform: inverse kinematics, Jacobian, statics, stiffness, conditioning, seed chain."""

import casadi as ca
import numpy as np
import pytest

from sailopt.physics.platform import (
    check_leg_limits,
    condition_number,
    global_conditioning_index,
    jacobian,
    leg_forces_N,
    leg_wrench_N,
    octahedral_singular_yaw_rad,
    sample_tilt_workspace,
    stiffness_matrix,
    tilt_pose,
    translational_and_rotational_condition,
)
from sailopt.physics.platform_geometry import (
    DEFAULT_LEGS,
    PlatformGeometry,
    SingularPoseError,
    direction_cosine_angles_rad,
    leg_length_changes_m,
    leg_lengths_m,
    leg_unit_vectors,
    upper_nodes_world,
)
from sailopt.physics.rotations import (
    downwind_unit_vector,
    rot_z,
    rotation_from_rotation_vector,
    rotation_from_rpy,
    skew,
    tilt_rotation,
)
from sailopt.physics.seed_chain import pose_from_seed_chain, upper_nodes_seed_chain

RNG = np.random.default_rng(7)
A_REG = 1.3
REGULAR = PlatformGeometry.octahedral(A_REG, A_REG, A_REG * np.sqrt(2 / 3))
UNEQUAL = PlatformGeometry.octahedral(0.8, 1.7, 0.9)


def _stewart_6_6() -> PlatformGeometry:
    """A general 6-6 platform: hexagonal node pairs, each leg to the next upper node."""
    ang_lo = np.radians([-10, 10, 110, 130, 230, 250])
    ang_up = np.radians([-50, 50, 70, 170, 190, 290])
    lower = 1.1 * np.vstack([np.cos(ang_lo), np.sin(ang_lo), np.zeros(6)])
    upper = 0.6 * np.vstack([np.cos(ang_up), np.sin(ang_up), 0.05 * np.ones(6)])
    legs = [(0, 0), (1, 1), (2, 2), (3, 3), (4, 4), (5, 5)]
    return PlatformGeometry.general(lower, upper, legs, 0.95)


STEWART = _stewart_6_6()
GEOMS = [REGULAR, UNEQUAL, STEWART]


def _random_pose(geom, scale=0.08):
    p = geom.home_position_m + scale * RNG.normal(size=3)
    return p, rotation_from_rpy(*(scale * RNG.normal(size=3)))


def _twisted(p, R, dx):
    """Pose after the small twist dx = [δp; δθ]: (p + δp, exp(skew δθ)·R)."""
    return p + dx[:3], rotation_from_rotation_vector(dx[3:]) @ R


def _fd_columns(fun, p, R, h=1e-6):
    """Central differences of fun(p, R) along the six twist directions, as columns."""
    cols = []
    for j in range(6):
        e = h * np.eye(6)[j]
        cols.append((fun(*_twisted(p, R, e)) - fun(*_twisted(p, R, -e))) / (2 * h))
    return np.column_stack(cols)


# --- geometry -------------------------------------------------------------------------------


def test_seed_labelling_and_octahedral_incidence():
    """Seed 000 eq. 12 nodes at home yaw 0 (B2 = (a√3/3, 0, 0)); the lower edge C1A1 runs along
    +Y0 with length b; every lower node is joined to its two nearest upper nodes (60° apart)."""
    a, b = 0.8, 1.7
    g0 = PlatformGeometry.octahedral(a, b, 0.9, home_yaw_rad=0.0)
    np.testing.assert_allclose(g0.upper_nodes_local_m[:, 1], [a * np.sqrt(3) / 3, 0, 0])
    np.testing.assert_allclose(g0.upper_nodes_local_m[:, 0], [-a * np.sqrt(3) / 6, -a / 2, 0])
    A1, _, C1 = UNEQUAL.lower_nodes_m.T
    np.testing.assert_allclose(A1 - C1, [0, b, 0], atol=1e-15)
    np.testing.assert_allclose(C1, [-b * np.sqrt(3) / 6, -b / 2, 0], atol=1e-15)
    assert UNEQUAL.leg_labels == ("B1–B2", "A1–B2", "A1–C2", "C1–C2", "C1–A2", "B1–A2")
    for lo, up in UNEQUAL.legs:
        az_lo = np.arctan2(*UNEQUAL.lower_nodes_m[1::-1, lo])
        az_up = np.arctan2(*UNEQUAL.upper_nodes_local_m[1::-1, up])
        assert abs(np.angle(np.exp(1j * (az_up - az_lo)))) == pytest.approx(np.pi / 3)


def test_regular_octahedron_legs_equal_side():
    """a = b, H = a√(2/3): each leg spans a horizontal chord a/√3 and height H, so L = a; its
    angle with Z0 is γ = arccos(H/L) and the three direction cosines satisfy Σ cos² = 1."""
    p, R = REGULAR.home_pose
    np.testing.assert_allclose(leg_lengths_m(REGULAR, p, R), A_REG, rtol=1e-14)
    ang = direction_cosine_angles_rad(REGULAR, p, R)
    np.testing.assert_allclose(ang[2], np.arccos(np.sqrt(2 / 3)), rtol=1e-12)
    np.testing.assert_allclose(np.sum(np.cos(ang) ** 2, axis=0), 1.0, rtol=1e-14)


def test_leg_length_change_under_vertical_lift():
    """Lifting by δ: L = √(a²/3 + (H + δ)²), so Δl = √(a²/3 + (H + δ)²) − a (eq. 17)."""
    H = REGULAR.height_m
    for d in (-0.2, 0.0, 0.31):
        dl = leg_length_changes_m(REGULAR, [0, 0, H + d], np.eye(3))
        np.testing.assert_allclose(dl, np.sqrt(A_REG**2 / 3 + (H + d) ** 2) - A_REG, atol=1e-14)


def test_general_equals_octahedral_for_the_same_nodes():
    g = PlatformGeometry.general(
        UNEQUAL.lower_nodes_m, UNEQUAL.upper_nodes_local_m, DEFAULT_LEGS, UNEQUAL.height_m
    )
    p, R = _random_pose(UNEQUAL)
    np.testing.assert_allclose(leg_lengths_m(g, p, R), leg_lengths_m(UNEQUAL, p, R), rtol=1e-15)


# --- Jacobian and statics -------------------------------------------------------------------


@pytest.mark.parametrize("geom", GEOMS, ids=["regular", "unequal", "stewart"])
def test_jacobian_matches_finite_differences_of_leg_lengths(geom):
    """L̇ = J·[v; ω]: central differences of L(p + δp, exp(skew δθ) R) reproduce J's columns."""
    p, R = _random_pose(geom)
    fd = _fd_columns(lambda q, S: leg_lengths_m(geom, q, S), p, R)
    np.testing.assert_allclose(fd, jacobian(geom, p, R), atol=1e-8)


@pytest.mark.parametrize("geom", GEOMS, ids=["regular", "unequal", "stewart"])
def test_leg_forces_satisfy_virtual_work(geom):
    """Virtual work of the balanced system vanishes: fᵀ δL + wᵀ δx = 0 for any small twist δx,
    with δL from actual leg-length differences (not from J)."""
    p, R = _random_pose(geom)
    w = RNG.normal(size=6) * [300, 300, 2000, 150, 150, 80]
    f = leg_forces_N(geom, p, R, w)
    for _ in range(3):
        dx = 1e-6 * RNG.normal(size=6)
        dL = (leg_lengths_m(geom, *_twisted(p, R, dx)) - leg_lengths_m(geom, *_twisted(p, R, -dx)))
        assert f @ dL / 2 == pytest.approx(-w @ dx, rel=1e-6, abs=1e-12 * np.abs(f).sum())


def test_vertical_load_splits_equally():
    """Pure weight W at the centroid of the symmetric pose: six equal compressions with
    6 f cos γ = W, cos γ = H/L (seed 000 eq. 18, z-row), whatever a ≠ b."""
    W = 1177.0
    for g in (REGULAR, UNEQUAL):
        p, R = g.home_pose
        cos_g = g.height_m / g.home_leg_lengths_m[0]
        f = leg_forces_N(g, p, R, [0, 0, -W, 0, 0, 0])
        np.testing.assert_allclose(f, W / (6 * cos_g), rtol=1e-12)


def test_vertical_torque_gives_alternating_forces():
    """Pure M_z at the central pose: legs of one lower node are mirror images, (r × u)_z =
    ±r_L r_U sin 60°/L = ±ab/(2√3 L), so f_i = −M_z/(6 (r_i × u_i)_z) alternates in sign, sums to
    zero and leaves no net force: |f| = M_z L/(√3 a b)."""
    g, Mz = UNEQUAL, 250.0
    p, R = g.home_pose
    f = leg_forces_N(g, p, R, [0, 0, 0, 0, 0, Mz])
    c_z = jacobian(g, p, R)[:, 5]
    L = g.home_leg_lengths_m[0]
    np.testing.assert_allclose(np.abs(c_z), 0.8 * 1.7 / (2 * np.sqrt(3) * L), rtol=1e-12)
    np.testing.assert_allclose(f, -Mz / (6 * c_z), rtol=1e-12)
    np.testing.assert_allclose(f[::2], -f[1::2], rtol=1e-12)
    np.testing.assert_allclose(np.abs(f), Mz * L / (np.sqrt(3) * 0.8 * 1.7), rtol=1e-12)


def test_horizontal_load_symmetry_and_sums():
    """Horizontal F at the central pose: vertical balance with equal u_z gives Σ f = 0; the
    mirror y → −y maps legs 3↔8, 4↔7, 5↔6 so F ∥ X loads them equally; turning F by 120° about Z
    shifts the forces two legs on (3→5→7→3); the leg resultant is −F with no moment."""
    g = UNEQUAL
    p, R = g.home_pose
    F = np.array([420.0, 0, 0])
    f = leg_forces_N(g, p, R, np.r_[F, 0, 0, 0])
    assert np.sum(f) == pytest.approx(0.0, abs=1e-10 * np.abs(f).sum())
    np.testing.assert_allclose(f, f[::-1], rtol=1e-12, atol=1e-9)
    f_rot = leg_forces_N(g, p, R, np.r_[rot_z(2 * np.pi / 3) @ F, 0, 0, 0])
    np.testing.assert_allclose(f_rot, np.roll(f, 2), rtol=1e-12, atol=1e-9)
    u = leg_unit_vectors(g, p, R)
    np.testing.assert_allclose(u @ f, -F, atol=1e-10)
    np.testing.assert_allclose(leg_wrench_N(g, p, R, f)[3:], 0.0, atol=1e-10)


# --- stiffness --------------------------------------------------------------------------------


def _spring_wrench(geom, f0, k, L0):
    """Leg wrench of preloaded linear springs, compression f = f0 − k (L − L0)."""
    return lambda q, S: leg_wrench_N(geom, q, S, f0 - k * (leg_lengths_m(geom, q, S) - L0))


@pytest.mark.parametrize("geom", [UNEQUAL, STEWART], ids=["unequal", "stewart"])
def test_stiffness_matches_finite_differences_of_spring_wrench(geom):
    """K = −∂w_legs/∂x for preloaded springs; Jᵀ k J alone misses the preload term K_geo."""
    p, R = _random_pose(geom)
    k = RNG.uniform(2e4, 4e4, 6)
    f0 = RNG.uniform(5e3, 1.5e4, 6)
    L0 = leg_lengths_m(geom, p, R)
    K_fd = -_fd_columns(_spring_wrench(geom, f0, k, L0), p, R, h=1e-5)
    K = stiffness_matrix(geom, p, R, k, f0)
    scale = np.abs(K_fd).max()
    np.testing.assert_allclose(K, K_fd, atol=1e-6 * scale)
    J = jacobian(geom, p, R)
    assert np.abs(J.T @ (k[:, None] * J) - K_fd).max() > 0.05 * scale


def test_stiffness_asymmetry_is_the_leg_moment():
    """K − Kᵀ = [[0, 0], [0, skew(Σ f_i r_i × u_i)]]: symmetric when the wrench carries no
    moment about the centroid (any force), asymmetric under a moment."""
    g = UNEQUAL
    p, R = _random_pose(g)
    k = 3e4
    f_force = leg_forces_N(g, p, R, [200.0, -150.0, -3000.0, 0, 0, 0])
    K = stiffness_matrix(g, p, R, k, f_force)
    np.testing.assert_allclose(K, K.T, atol=1e-9 * np.abs(K).max())
    M = np.array([40.0, -90.0, 25.0])
    f_moment = leg_forces_N(g, p, R, np.r_[0.0, 0.0, -3000.0, M])
    K = stiffness_matrix(g, p, R, k, f_moment)
    expected = np.zeros((6, 6))
    expected[3:, 3:] = skew(leg_wrench_N(g, p, R, f_moment)[3:])
    np.testing.assert_allclose(K - K.T, expected, atol=1e-9 * np.abs(K).max())
    np.testing.assert_allclose(expected[3:, 3:], -skew(M), atol=1e-9)


# --- CasADi ------------------------------------------------------------------------------------


def test_casadi_sx_and_mx_equal_numpy():
    """Lengths, J, forces, stiffness and nodes built on SX/MX evaluate to the numpy values."""
    g = UNEQUAL
    x0 = np.r_[0.03, -0.05, g.height_m + 0.04, 0.05, -0.08, 0.3]
    w = np.array([100.0, -50.0, -2000.0, 30.0, 10.0, -5.0])
    p0, R0 = x0[:3], rotation_from_rpy(*x0[3:])
    f0 = leg_forces_N(g, p0, R0, w)
    want = [
        leg_lengths_m(g, p0, R0),
        jacobian(g, p0, R0),
        f0,
        stiffness_matrix(g, p0, R0, 2e4, f0),
        upper_nodes_world(g, p0, R0),
        direction_cosine_angles_rad(g, p0, R0),
    ]
    for sym in (ca.SX, ca.MX):
        x = sym.sym("x", 6)
        p, R = x[:3], rotation_from_rpy(x[3], x[4], x[5])
        f = leg_forces_N(g, p, R, w)
        outs = [
            leg_lengths_m(g, p, R),
            jacobian(g, p, R),
            f,
            stiffness_matrix(g, p, R, 2e4, f),
            upper_nodes_world(g, p, R),
            direction_cosine_angles_rad(g, p, R),
        ]
        got = ca.Function("f", [x], outs)(x0)
        for a, b in zip(got, want, strict=True):
            np.testing.assert_allclose(np.squeeze(a.full()), b, rtol=1e-10, atol=1e-10)


def test_casadi_derivative_of_lengths_is_the_jacobian():
    """∂L/∂[δp; δθ] by CasADi AD through exp(skew δθ)·R at δx = 0 equals J."""
    g = STEWART
    p, R = _random_pose(g)
    dx = ca.SX.sym("dx", 6)
    L = leg_lengths_m(g, p + dx[:3], ca.mtimes(rotation_from_rotation_vector(dx[3:]), R))
    dLdx = ca.Function("j", [dx], [ca.jacobian(L, dx)])(np.zeros(6)).full()
    np.testing.assert_allclose(dLdx, jacobian(g, p, R), atol=1e-13)


# --- conditioning and singularity -------------------------------------------------------------


def test_condition_number_invariant_under_platform_symmetries():
    """Rotating the whole platform by 120° about Z maps it onto itself with legs relabelled
    i → i + 2, and the mirror y → −y with legs i → 5 − i: the pose (Rz p, Rz R Rzᵀ), resp.
    (S p, S R S), has permuted leg lengths and the same κ (singular values ignore row
    permutations and the orthogonal change of base axes)."""
    g = UNEQUAL
    p, R = _random_pose(g, scale=0.15)
    L, kappa = leg_lengths_m(g, p, R), condition_number(g, p, R)
    Rz = rot_z(2 * np.pi / 3)
    np.testing.assert_allclose(leg_lengths_m(g, Rz @ p, Rz @ R @ Rz.T), np.roll(L, 2), rtol=1e-13)
    assert condition_number(g, Rz @ p, Rz @ R @ Rz.T) == pytest.approx(kappa, rel=1e-10)
    S = np.diag([1.0, -1.0, 1.0])
    np.testing.assert_allclose(leg_lengths_m(g, S @ p, S @ R @ S), L[::-1], rtol=1e-13)
    assert condition_number(g, S @ p, S @ R @ S) == pytest.approx(kappa, rel=1e-10)
    assert translational_and_rotational_condition(g, S @ p, S @ R @ S) == pytest.approx(
        translational_and_rotational_condition(g, p, R), rel=1e-10
    )


def test_homogenised_condition_number_is_scale_invariant():
    """Scaling a, b, H by s scales J's rotational columns by s and L_c by s, so κ(J_h) (and the
    unit-consistent κ_t, κ_r) are unchanged, while κ of the raw J changes."""
    p, R = _random_pose(UNEQUAL)
    s = 3.7
    big = PlatformGeometry.octahedral(0.8 * s, 1.7 * s, 0.9 * s)
    assert condition_number(big, s * p, R) == pytest.approx(condition_number(UNEQUAL, p, R))
    assert translational_and_rotational_condition(big, s * p, R) == pytest.approx(
        translational_and_rotational_condition(UNEQUAL, p, R)
    )
    assert np.linalg.cond(jacobian(big, s * p, R)) != pytest.approx(
        np.linalg.cond(jacobian(UNEQUAL, p, R)), rel=1e-3
    )


@pytest.mark.parametrize("a_m,b_m,height_m,home_yaw_rad", [
    (1.0, 1.0, np.sqrt(2 / 3), np.pi / 3),
    (0.8, 1.7, 0.9, np.pi / 3),
    (2.0, 1.0, 0.4, 0.7),
])
@pytest.mark.parametrize("branch", [1, -1])
def test_octahedral_singular_yaw(a_m, b_m, height_m, home_yaw_rad, branch):
    """det J = 0 at θ_c = ±π/2 from the central pose for any a, b, H: the screw twist
    [0, 0, ∓ab/(6H), 0, 0, 1] (θ_c = ±π/2) leaves every leg length unchanged there; κ grows like 1/δ next to
    it, det J changes sign across it, and leg_forces_N refuses the pose."""
    g = PlatformGeometry.octahedral(a_m, b_m, height_m, home_yaw_rad)
    ys = octahedral_singular_yaw_rad(g, branch)
    p = g.home_position_m
    null_twist = np.array([0, 0, -branch * a_m * b_m / (6 * height_m), 0, 0, 1.0])
    np.testing.assert_allclose(jacobian(g, p, rot_z(ys)) @ null_twist, 0.0, atol=1e-14)
    k3, k4 = (condition_number(g, p, rot_z(ys + d)) for d in (1e-3, 1e-4))
    assert 9.0 < k4 / k3 < 11.0 and k4 > 1e3
    dets = [np.linalg.det(jacobian(g, p, rot_z(ys + d))) for d in (-1e-3, 1e-3)]
    assert dets[0] * dets[1] < 0
    with pytest.raises(SingularPoseError, match="condition number") as info:
        leg_forces_N(g, p, rot_z(ys), [0, 0, -1000.0, 0, 0, 0])
    assert info.value.condition_number > 1e10
    assert isinstance(info.value, ValueError)


def test_no_other_yaw_singularity():
    """On a yaw scan at home height det J changes sign only at the two predicted yaws."""
    g = UNEQUAL
    yaws = np.linspace(-np.pi, np.pi, 721)[:-1] + 1e-3
    dets = np.array([np.linalg.det(jacobian(g, g.home_position_m, rot_z(y))) for y in yaws])
    crossings = yaws[np.nonzero(np.sign(dets) != np.sign(np.roll(dets, -1)))[0]]
    expected = sorted(octahedral_singular_yaw_rad(g, b) for b in (1, -1))
    np.testing.assert_allclose(np.sort(crossings), expected, atol=np.radians(0.5) + 1e-3)


def test_gci_and_tilt_workspace():
    """Every sampled pose turns the body about S = (0, 0, H + h) (S is fixed: p + R·(0,0,h) = S),
    with the seeds' tilt R_tilt(α, φ); the GCI is a mean of 1/κ, in (0, 1], equal to 1/κ for a
    single pose."""
    g, h = UNEQUAL, 2.5
    poses = sample_tilt_workspace(g, np.radians(10), 6, 4, h)
    assert len(poses) == 24
    S = np.array([0, 0, g.height_m + h])
    for p, R in poses:
        np.testing.assert_allclose(p + R @ [0, 0, h], S, atol=1e-14)
    np.testing.assert_allclose(poses[5][1], tilt_rotation(2 * np.pi / 6, np.radians(10) / 4 * 2))
    gci = global_conditioning_index(g, poses)
    assert 0.0 < gci <= 1.0
    p, R = poses[0]
    assert global_conditioning_index(g, [(p, R)]) == pytest.approx(1 / condition_number(g, p, R))


# --- the seeds' transform chain ------------------------------------------------------------


def test_seed_chain_equals_pose_route():
    """T_0^1 (A_1^01)⁻¹ A_T A_R A_L A_1^01 [p_i^U; 1] = p + R p_i^U with R = R_tilt(α, Δφ) and
    p = (0, 0, H) + Δy ŵ + Δz ẑ + L_s (ẑ − R ẑ): S moves by (Δy downwind, Δz up) and the body
    tilts about S."""
    g = UNEQUAL
    for alpha, dy, dz, dphi, ls in zip(
        RNG.uniform(-np.pi, np.pi, 5), RNG.normal(0, 0.2, 5), RNG.normal(0, 0.1, 5),
        RNG.uniform(-0.3, 0.3, 5), RNG.uniform(0.5, 10, 5), strict=True,
    ):
        R = tilt_rotation(alpha, dphi)
        p = g.home_position_m + dy * downwind_unit_vector(alpha) + [0, 0, dz] + ls * (
            np.array([0, 0, 1.0]) - R[:, 2]
        )
        np.testing.assert_allclose(
            upper_nodes_seed_chain(g, alpha, dy, dz, dphi, ls), upper_nodes_world(g, p, R),
            atol=1e-13,
        )
        p_chain, R_chain = pose_from_seed_chain(g, alpha, dy, dz, dphi, ls)
        np.testing.assert_allclose(p_chain, p, atol=1e-13)
        np.testing.assert_allclose(R_chain, R, atol=1e-14)
        p_t, R_t = tilt_pose(g, alpha, dphi, ls)
        p_0, _ = pose_from_seed_chain(g, alpha, 0.0, 0.0, dphi, ls)
        np.testing.assert_allclose(p_0, p_t, atol=1e-13)


def test_seed_chain_symbolic_equals_numeric():
    q = np.array([0.4, 0.1, -0.03, 0.12, 3.0])
    s = ca.SX.sym("s", 5)
    fun = ca.Function("n", [s], [upper_nodes_seed_chain(UNEQUAL, *ca.vertsplit(s))])
    np.testing.assert_allclose(fun(q).full(), upper_nodes_seed_chain(UNEQUAL, *q), atol=1e-14)


# --- limits and validation ----------------------------------------------------------------------


def test_leg_limit_margins():
    lo, hi = check_leg_limits([1.0, 1.2, 0.9, 1.5, 1.1, 1.0], 0.95, 1.4)
    np.testing.assert_allclose(lo, [0.05, 0.25, -0.05, 0.55, 0.15, 0.05])
    np.testing.assert_allclose(hi, [0.4, 0.2, 0.5, -0.1, 0.3, 0.4])


@pytest.mark.parametrize("kwargs,match", [
    (dict(a_m=0.0, b_m=1.0, height_m=1.0), "a_m"),
    (dict(a_m=1.0, b_m=1.0, height_m=-1.0), "height_m"),
    (dict(a_m=1.0, b_m=1.0, height_m=1.0, legs=[(0, 0)] * 6), "distinct"),
    (dict(a_m=1.0, b_m=1.0, height_m=1.0, legs=[(0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (3, 2)]),
     "out of range"),
    (dict(a_m=1.0, b_m=1.0, height_m=1.0, legs=[(0, 0)]), "exactly 6"),
])
def test_bad_geometry_raises(kwargs, match):
    with pytest.raises(ValueError, match=match):
        PlatformGeometry.octahedral(**kwargs)


def test_bad_inputs_raise():
    p, R = UNEQUAL.home_pose
    with pytest.raises(ValueError, match="upper_nodes_local_m"):
        PlatformGeometry.general(np.ones((3, 3)), np.full((3, 3), np.nan), DEFAULT_LEGS, 1.0)
    with pytest.raises(ValueError, match="wrench"):
        leg_forces_N(UNEQUAL, p, R, [0.0, 1.0])
    with pytest.raises(ValueError, match="R must"):
        leg_lengths_m(UNEQUAL, p, 2 * R)
    with pytest.raises(ValueError, match="min_length_m"):
        check_leg_limits(np.ones(6), 1.5, 1.0)
    with pytest.raises(ValueError, match="default legs"):
        octahedral_singular_yaw_rad(STEWART)
