"""The octahedral platform's D3 symmetry, which lets the design NLP put its pose and survival rows
at the folded wind directions only (design_model.symmetric_wind_direction_rad). Checked through
the independent numpy path of physics.platform, the one the certificate uses."""

import math

import numpy as np
import pytest

from sailopt.physics import platform as pf
from sailopt.problems import design_model as dm
from sailopt.problems import design_nlp as dn

WEIGHT_N, MAST_M, L_CM_M = 4.0e3, 9.0, 3.0


def sorted_legs(geom, alpha, phi, pivot):
    """Sorted leg lengths (m) and forces (N) at a tilt φ toward α with a wind load from α."""
    p, R = pf.tilt_pose(geom, alpha, phi, pivot)
    wind = np.array([-math.sin(alpha), math.cos(alpha), 0.0]) * 1.3e3 + np.array([0, 0, 600.0])
    weight = np.array([0.0, 0.0, -WEIGHT_N])
    axis = R[:, 2]
    wrench = np.concatenate([wind + weight, np.cross(MAST_M * axis, wind)
                             + np.cross(L_CM_M * axis, weight)])
    return np.sort(pf.leg_lengths_m(geom, p, R)), np.sort(pf.leg_forces_N(geom, p, R, wrench))


@pytest.mark.parametrize("a, b, H, pivot", [(1.1, 1.7, 1.3, -0.7), (2.0, 1.0, 2.0, 0.4),
                                            (0.8, 2.4, 0.9, -2.1)])
@pytest.mark.parametrize("phi", [math.radians(10.0), -math.radians(8.0)])
def test_every_direction_has_the_legs_of_its_folded_direction(a, b, H, pivot, phi):
    """Law: rotating the load by 2π/3 or mirroring it in a line at π/6 + kπ/3 permutes the legs
    of the home-yaw-π/3 octahedron, so leg lengths and forces at α are those at the fold of α."""
    geom = pf.PlatformGeometry.octahedral(a, b, H)
    for alpha in np.radians(np.arange(0.0, 360.0, 7.5)):
        rep = dm.symmetric_wind_direction_rad(alpha)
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
    L_rep, _ = sorted_legs(geom, dm.symmetric_wind_direction_rad(math.radians(10.0)),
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
