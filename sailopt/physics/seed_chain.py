"""The seeds' transform chain (seed 000 eqs. 12–14): the upper platform's pose built as the
papers build it, a product of 4×4 homogeneous matrices, next to :mod:`sailopt.physics.platform`'s
direct pose (the tests check that the two routes agree)."""

from __future__ import annotations

import casadi as ca
import numpy as np

from sailopt.backend import is_symbolic
from sailopt.physics.platform_geometry import PlatformGeometry
from sailopt.physics.rotations import homogeneous, rot_x, rot_z, translation


def _mm(a, b):
    return ca.mtimes(a, b) if is_symbolic(a, b) else a @ b


def seed_chain_transform(geom: PlatformGeometry, alpha_rad, dy_S_m, dz_S_m, dphi_rad, L_s_m):
    """4×4 product T_0^1 · (A_1^01)⁻¹ · A_T · A_R · A_L · A_1^01 (seed 000 eqs. 12–14).

    It maps home local node coordinates [p_i^U; 1] to base-frame coordinates.
    Interpretation: A_1^01 = passive rotation of the frame by α about Z (matrix Rz(α)ᵀ): it
    re-expresses vectors in the wind frame O01X1Y1Z1 with Y1 downwind (eq. 12). In that frame
    A_L = translation (0, 0, −L_s) (to the mass centre S, L_s above the centroid),
    A_R = rotation by Δφ about the X1 axis through S with Δφ > 0 a downwind tilt, i.e. the
    matrix Rx(−Δφ), A_T = translation (0, Δy_S, Δz_S + L_s) (S back, displaced by Δy_S downwind
    and Δz_S up) — eq. 13's T_1^11 = A_T·A_R·A_L. The seeds apply T_0^1 directly after eq. 13;
    we first map back to base axes with (A_1^01)⁻¹ = Rz(α). T_0^1 = translation (0, 0, H) from
    the lower centroid: the printed (b√3/2, b/2, H) is, in the seeds' C1-origin frame, the point
    above node B1, not above the lower centroid (b√3/6, b/2) — a typo or another labelling.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform (its home height H).
    alpha_rad : float or SX/MX
        Wind direction α in rad.
    dy_S_m, dz_S_m : float or SX/MX
        Displacement of the mass centre S downwind and up, in m.
    dphi_rad : float or SX/MX
        Tilt Δφ in rad (> 0 downwind).
    L_s_m : float or SX/MX
        Height L_s of S above the upper centroid in m.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The 4×4 homogeneous transform (translation in m).
    """
    A1 = homogeneous(rot_z(alpha_rad).T, [0.0, 0.0, 0.0])
    A1_inv = homogeneous(rot_z(alpha_rad), [0.0, 0.0, 0.0])
    zero = 0.0 * L_s_m
    A_T = translation(_vec3(zero, dy_S_m, dz_S_m + L_s_m))
    A_R = homogeneous(rot_x(-dphi_rad), [0.0, 0.0, 0.0])
    A_L = translation(_vec3(zero, zero, -L_s_m))
    T01 = translation([0.0, 0.0, geom.height_m])
    chain = (T01, A1_inv, A_T, A_R, A_L, A1)
    out = chain[0]
    for M in chain[1:]:
        out = _mm(out, M)
    return out


def _vec3(x, y, z):
    if is_symbolic(x, y, z):
        return ca.vertcat(x, y, z)
    return np.array([float(x), float(y), float(z)])


def pose_from_seed_chain(geom: PlatformGeometry, alpha_rad, dy_S_m, dz_S_m, dphi_rad, L_s_m):
    """(p_m, R) read off :func:`seed_chain_transform`.

    p its translation column (the image of the upper centroid O1, seed 000 eq. 14's r_O1^0), R its
    rotation block.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform (its home height H).
    alpha_rad : float or SX/MX
        Wind direction α in rad.
    dy_S_m, dz_S_m : float or SX/MX
        Displacement of the mass centre S downwind and up, in m.
    dphi_rad : float or SX/MX
        Tilt Δφ in rad (> 0 downwind).
    L_s_m : float or SX/MX
        Height L_s of S above the upper centroid in m.

    Returns
    -------
    p_m : numpy.ndarray or casadi.SX/MX
        Upper centroid (3) in m.
    R : numpy.ndarray or casadi.SX/MX
        Rotation (3×3).
    """
    T = seed_chain_transform(geom, alpha_rad, dy_S_m, dz_S_m, dphi_rad, L_s_m)
    if is_symbolic(T):
        return T[:3, 3], T[:3, :3]
    return T[:3, 3].copy(), T[:3, :3].copy()


def upper_nodes_seed_chain(geom: PlatformGeometry, alpha_rad, dy_S_m, dz_S_m, dphi_rad, L_s_m):
    """Upper nodes in the base frame (3×m, m) by the literal product of seed 000 eqs. 12–14.

    Applied to the homogeneous home local coordinates [p_i^U; 1].

    Parameters
    ----------
    geom : PlatformGeometry
        The platform (its home height H).
    alpha_rad : float or SX/MX
        Wind direction α in rad.
    dy_S_m, dz_S_m : float or SX/MX
        Displacement of the mass centre S downwind and up, in m.
    dphi_rad : float or SX/MX
        Tilt Δφ in rad (> 0 downwind).
    L_s_m : float or SX/MX
        Height L_s of S above the upper centroid in m.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The nodes (3×m) in m.
    """
    T = seed_chain_transform(geom, alpha_rad, dy_S_m, dz_S_m, dphi_rad, L_s_m)
    m = geom.upper_nodes_local_m.shape[1]
    nodes_h = np.vstack([geom.upper_nodes_local_m, np.ones((1, m))])
    if is_symbolic(T):
        return ca.mtimes(T, ca.DM(nodes_h))[:3, :]
    return (T @ nodes_h)[:3, :]
