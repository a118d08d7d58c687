"""The octahedral platform's D3 symmetry, which lets the design NLP put its pose and survival rows
at the folded wind directions only (platform_symmetry.symmetric_wind_direction_rad). Checked through
the independent numpy path of physics.platform, the one the certificate uses."""

import math

import numpy as np
import pytest

from sailopt.physics import platform as pf
from sailopt.physics import platform_symmetry as symmetry
from sailopt.problems import design as dn

WEIGHT_N, MAST_M, L_CM_M = 4.0e3, 9.0, 3.0


def unsorted_legs(geom, alpha, phi, pivot):
    """Leg lengths (m) and forces (N), in leg order, at a tilt φ toward α, wind load from α."""
    p, R = pf.tilt_pose(geom, alpha, phi, pivot)
    wind = np.array([-math.sin(alpha), math.cos(alpha), 0.0]) * 1.3e3 + np.array([0, 0, 600.0])
    weight = np.array([0.0, 0.0, -WEIGHT_N])
    axis = R[:, 2]
    wrench = np.concatenate([wind + weight, np.cross(MAST_M * axis, wind)
                             + np.cross(L_CM_M * axis, weight)])
    return pf.leg_lengths_m(geom, p, R), pf.leg_forces_N(geom, p, R, wrench)


def sorted_legs(geom, alpha, phi, pivot):
    """Sorted leg lengths (m) and forces (N) at a tilt φ toward α with a wind load from α."""
    lengths, forces = unsorted_legs(geom, alpha, phi, pivot)
    return np.sort(lengths), np.sort(forces)


@pytest.mark.parametrize("a, b, H, pivot", [(1.1, 1.7, 1.3, -0.7), (2.0, 1.0, 2.0, 0.4),
                                            (0.8, 2.4, 0.9, -2.1)])
@pytest.mark.parametrize("phi", [math.radians(10.0), -math.radians(8.0)])
def test_every_direction_has_the_legs_of_its_folded_direction(a, b, H, pivot, phi):
    """Law: rotating the load by 2π/3 or mirroring it in a line at π/6 + kπ/3 permutes the legs
    of the home-yaw-π/3 octahedron, so leg lengths and forces at α are those at the fold of α."""
    geom = pf.PlatformGeometry.octahedral(a, b, H)
    for alpha in np.radians(np.arange(0.0, 360.0, 7.5)):
        rep = symmetry.symmetric_wind_direction_rad(alpha)
        assert math.pi / 6 - 1e-12 <= rep <= math.pi / 2 + 1e-12
        L, f = sorted_legs(geom, alpha, phi, pivot)
        L_rep, f_rep = sorted_legs(geom, rep, phi, pivot)
        np.testing.assert_allclose(L, L_rep, rtol=0, atol=1e-12)
        np.testing.assert_allclose(f, f_rep, rtol=1e-10, atol=1e-7)


def test_fold_is_not_a_symmetry_of_a_yawed_platform():
    """The fold relies on the mirror lines; a platform yawed off π/3 breaks them (a check that
    the test above can fail)."""
    geom = pf.PlatformGeometry.octahedral(1.1, 1.7, 1.3, home_yaw_rad=math.pi / 3 + 0.2)
    L, _ = sorted_legs(geom, math.radians(10.0), math.radians(10.0), -0.7)
    L_rep, _ = sorted_legs(geom, symmetry.symmetric_wind_direction_rad(math.radians(10.0)),
                           math.radians(10.0), -0.7)
    assert np.max(np.abs(L - L_rep)) > 1e-4


@pytest.mark.parametrize("n_alpha, expected_deg", [(6, [60.0]), (12, [30.0, 60.0, 90.0]),
                                                   (8, [30.0, 45.0, 60.0, 75.0, 90.0])])
def test_row_directions_are_the_folded_samples(n_alpha, expected_deg):
    """The rows' directions are the distinct folds of the sampled directions: 12 samples 30°
    apart fold onto 30°, 60° and 90°; 8 samples 45° apart onto five."""
    spec = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(3.0, 4.0), tilt_limit_rad=0.17,
                         n_alpha=n_alpha)
    np.testing.assert_allclose(np.degrees(spec.row_alphas_rad), expected_deg, atol=1e-9)


def test_group_orders():
    """The octahedron at home yaw π/3 has the dihedral group D3 (order 6, identity first); a
    yaw off π/3 keeps the three rotations only; a general 6-6 platform has the identity only."""
    d3 = symmetry.symmetry_group(pf.PlatformGeometry.octahedral(1.1, 1.7, 1.3))
    assert len(d3) == 6 and d3[0][1] == (0, 1, 2, 3, 4, 5)
    assert np.allclose(d3[0][0], np.eye(2))
    assert sorted(round(float(np.linalg.det(S))) for S, _ in d3) == [-1, -1, -1, 1, 1, 1]
    yawed = pf.PlatformGeometry.octahedral(1.1, 1.7, 1.3, home_yaw_rad=math.pi / 3 + 0.2)
    assert [round(float(np.linalg.det(S))) for S, _ in symmetry.symmetry_group(yawed)] == [1] * 3
    rng = np.random.default_rng(3)
    general = pf.PlatformGeometry.general(
        np.vstack([rng.uniform(-1, 1, (2, 6)), np.zeros(6)]),
        np.vstack([rng.uniform(-0.5, 0.5, (2, 6)), np.zeros(6)]),
        [(i, i) for i in range(6)], 1.2)
    assert len(symmetry.symmetry_group(general)) == 1


@pytest.mark.parametrize("a, b, H, pivot", [(1.1, 1.7, 1.3, -0.7), (0.8, 2.4, 0.9, -2.1)])
@pytest.mark.parametrize("yaw", [math.pi / 3, math.pi / 3 + 0.2])
def test_each_symmetry_permutes_the_legs(a, b, H, pivot, yaw):
    """Law (platform_symmetry docstring): for every symmetry (S, π) found,
    q_π(i)(Sτ, Sd) = q_i(τ, d) for the leg lengths and the leg forces, τ the tilt vector and d
    the wind direction, at random tilts and winds; checked through physics.platform."""
    geom = pf.PlatformGeometry.octahedral(a, b, H, home_yaw_rad=yaw)
    rng = np.random.default_rng(11)
    for S, perm in symmetry.symmetry_group(geom):
        for alpha, phi in zip(rng.uniform(0, 2 * math.pi, 5), rng.uniform(-0.2, 0.2, 5),
                              strict=True):
            d_image = S @ np.array([-math.sin(alpha), math.cos(alpha)])
            alpha_image = math.atan2(-d_image[0], d_image[1])
            L, f = unsorted_legs(geom, alpha, phi, pivot)
            L_im, f_im = unsorted_legs(geom, alpha_image, phi, pivot)
            np.testing.assert_allclose(L_im[list(perm)], L, rtol=0, atol=1e-12)
            np.testing.assert_allclose(f_im[list(perm)], f, rtol=1e-10, atol=1e-7)


def test_distinct_legs_cover_every_row_once():
    """Every (case, leg) of the shipped 12-direction pose set is the image of exactly one kept
    (case, leg) under D3 (complete: no row is lost; minimal: no kept row repeats another)."""
    group = symmetry.symmetry_group(pf.PlatformGeometry.octahedral(1.0, 1.7, 1.0))
    spec = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(3.0, 4.0), tilt_limit_rad=0.17,
                         n_alpha=12)
    poses = [(0.0, 0.0)] + [(al, sg * 0.17) for al in spec.alphas_rad for sg in (1.0, -1.0)]

    def wind(al):
        return np.array([-math.sin(al), math.cos(al)])

    for make in (lambda al, phi: (phi * wind(al),), lambda al, phi: (phi * wind(al), wind(al))):
        cases = [make(al, phi) for al, phi in poses]
        kept = symmetry.distinct_legs(group, cases)
        kept_rows = [(c, i) for c, legs in zip(cases, kept, strict=True) for i in legs]

        def images(case, leg):
            return {(symmetry.case_key([S @ v for v in case]), p[leg]) for S, p in group}

        for case in cases:
            for leg in range(6):
                hits = [r for r in kept_rows if (symmetry.case_key(r[0]), r[1]) in images(case, leg)]
                assert len(hits) == 1
    # the tilt leg-rate bound depends on no direction: one leg stands for all six
    assert symmetry.distinct_legs(group, [()]) == [[0]]


def test_design_rows_have_no_repeats():
    """The design NLP keeps each distinct row once: at a random point no two rows agree in
    value, gradient and bounds (the shipped pose set had 128 exact repeats before)."""
    import casadi as ca
    spec = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(3.0, 4.0), tilt_limit_rad=0.17,
                         n_alpha=12)
    nlp = dn.design_nlp(spec)
    x, p, g = nlp.nlp["x"], nlp.nlp["p"], nlp.nlp["g"]
    fn = ca.Function("gj", [x, p], [g, ca.jacobian(g, x)])
    rng = np.random.default_rng(5)
    x0 = rng.uniform(0.5, 1.5, x.numel())
    vals, jac = (np.array(v) for v in fn(x0, [1.2, 4.0, 2.0, 40.0, 1.35, 0.5]))
    keys = {tuple(np.round(np.concatenate([vals[i], jac[i]]), 10)) + (nlp.row_lower[i],
                                                                     nlp.row_upper[i])
            for i in range(len(nlp.row_names))}
    assert len(keys) == len(nlp.row_names)
