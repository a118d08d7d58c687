"""Six-leg parallel manipulator (SHOLKOR) carrying the mast: Jacobian, statics, conditioning.

Seed 000 §3.3 (eq. 18) and the project's manipulator reference: the Jacobian J with rows
[u_iᵀ, ((R p_i^U) × u_i)ᵀ], the leg forces of Jᵀ f + w = 0 (compression positive), the Cartesian
stiffness, the condition numbers, the octahedral platform's singular yaw, the tilt poses and the
workspace sampler. The frames, nodes, poses and legs are those of
:mod:`sailopt.physics.platform_geometry` (geometry and inverse kinematics), whose most used names
are imported here too, so that callers can read them as ``platform.<name>``.

Every function works on floats/numpy and on CasADi SX/MX except the SVD-based conditioning
measures, the workspace sampler and the singular-pose check, which are numpy-only by nature.
Vectors come back 1-D (numpy) or as columns (CasADi); per-leg quantities are ordered like
``geom.legs``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import casadi as ca
import numpy as np

from sailopt.backend import is_symbolic
from sailopt.physics.inputs import (
    as_casadi,
    finite_vector,
    per_leg_values,
    positive_number,
    require_numeric,
)
from sailopt.physics.platform_geometry import (  # noqa: F401 (three re-exported names)
    DEFAULT_HOME_YAW_RAD,  # re-exported: physics/tilt reads it here
    DEFAULT_LEGS,
    PlatformGeometry,
    SingularPoseError,
    leg_geometry,
    leg_lengths_m,
    node_offsets_and_leg_vectors,  # re-exported: physics/tilt reads it here
    unit_vectors_and_lengths,
    upper_nodes_world,  # re-exported: reports/sizing_plots reads it here
)
from sailopt.physics.rotations import skew, tilt_rotation, wrap_angle_rad

# κ of the homogenised Jacobian above this counts as singular: beyond it a double-precision
# solve has lost ~10 of its ~16 digits and leg forces are dominated by round-off.
SINGULAR_CONDITION_LIMIT = 1e10
# σ_min below this fraction of σ_max is reported as κ = inf (a few ulps of σ_max).
_RANK_TOL = 64 * np.finfo(float).eps


# --- Jacobian, statics, stiffness -----------------------------------------------------------


def _jacobian_parts(geom: PlatformGeometry, p_m, R):
    r, d, sym = leg_geometry(geom, p_m, R)
    u, L = unit_vectors_and_lengths(d, sym)
    c = ca.cross(r, u) if sym else np.cross(r, u, axis=0)
    J = ca.vertcat(u, c).T if sym else np.vstack([u, c]).T
    return J, r, u, L, sym


def jacobian_and_lengths(geom: PlatformGeometry, p_m, R):
    """:func:`jacobian` and :func:`leg_lengths_m` from one leg geometry.

    One expression graph when symbolic.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).

    Returns
    -------
    J : numpy.ndarray or casadi.SX/MX
        The Jacobian (6×6; columns 0–2 dimensionless, 3–5 in m).
    L : numpy.ndarray or casadi.SX/MX
        Leg lengths (6) in m.
    """
    J, _, _, L, _ = _jacobian_parts(geom, p_m, R)
    return J, L


def jacobian(geom: PlatformGeometry, p_m, R):
    """Inverse-kinematics Jacobian (6×6) with L̇ = J·[v_p; ω].

    Row i = [u_iᵀ, ((R p_i^U) × u_i)ᵀ]. Its transpose maps compressive leg forces to the wrench
    on the upper platform (seed 000 eq. 18).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        J (6×6); columns 0–2 dimensionless, 3–5 in m.
    """
    return _jacobian_parts(geom, p_m, R)[0]


def leg_wrench_N(geom: PlatformGeometry, p_m, R, leg_forces_N):
    """Wrench that compressive leg forces exert on the upper platform: Jᵀ f.

    Seed 000 eq. 18 without the external terms.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).
    leg_forces_N : float, array_like or SX/MX
        Compression-positive leg forces f in N (a scalar or 6).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        [F (N); M (N·m)] (6), M about the upper centroid.
    """
    J = jacobian(geom, p_m, R)
    f = per_leg_values("leg_forces_N", leg_forces_N)
    if is_symbolic(J, f):
        return ca.mtimes(as_casadi(J).T, as_casadi(f))
    return J.T @ f


def homogenized_jacobian(J, characteristic_length_m):
    """J_h = [J_v, J_ω / L_c] (dimensionless; Gosselin & Angeles 1991).

    The rotational columns (m) divided by the characteristic length L_c (m) so singular values
    share one unit.

    Parameters
    ----------
    J : numpy.ndarray or casadi.SX/MX
        The Jacobian (6×6).
    characteristic_length_m : float or SX/MX
        L_c in m.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        J_h (6×6), dimensionless.
    """
    Lc = (characteristic_length_m if is_symbolic(characteristic_length_m)
          else positive_number("characteristic_length_m", characteristic_length_m))
    if is_symbolic(J, Lc):
        if J.shape != (6, 6):
            raise ValueError(f"J must be 6×6, got shape {J.shape}")
        return ca.horzcat(J[:, :3], J[:, 3:] / Lc)
    J = np.asarray(J.full() if isinstance(J, ca.DM) else J, dtype=float)
    if J.shape != (6, 6) or not np.isfinite(J).all():
        raise ValueError(f"J must be a finite 6×6 matrix, got shape {J.shape}")
    return np.hstack([J[:, :3], J[:, 3:] / Lc])


def _condition(M: np.ndarray) -> float:
    s = np.linalg.svd(M, compute_uv=False)
    return math.inf if s[-1] <= _RANK_TOL * s[0] else float(s[0] / s[-1])


def condition_number(geom: PlatformGeometry, p_m, R, characteristic_length_m=None) -> float:
    """κ = σ_max/σ_min of the homogenised Jacobian (numpy SVD; Gosselin & Angeles 1991).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).
    characteristic_length_m : float, optional
        L_c in m (default: the upper circumradius).

    Returns
    -------
    float
        κ (dimensionless); inf when σ_min ≤ 64 ε σ_max.
    """
    require_numeric("condition_number", p_m, R)
    Lc = geom.upper_circumradius_m if characteristic_length_m is None else characteristic_length_m
    return _condition(homogenized_jacobian(jacobian(geom, p_m, R), Lc))


def translational_and_rotational_condition(geom: PlatformGeometry, p_m, R) -> tuple[float, float]:
    """(κ_t, κ_r): condition numbers of the translational and rotational rows of J⁻¹.

    The translational rows (3×6, m/s per m/s) and rotational rows (3×6, rad/s per m/s) of J⁻¹,
    the map from leg rates to [v_p; ω]. Each block is unit-consistent, so neither depends on a
    characteristic length (Merlet 2006, J. Mech. Des. 128(1)).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).

    Returns
    -------
    kappa_t, kappa_r : float
        The two condition numbers (dimensionless); (inf, inf) at a singular pose.
    """
    require_numeric("translational_and_rotational_condition", p_m, R)
    J = jacobian(geom, p_m, R)
    if condition_number(geom, p_m, R) > SINGULAR_CONDITION_LIMIT:
        return math.inf, math.inf
    Jinv = np.linalg.inv(J)
    return _condition(Jinv[:3, :]), _condition(Jinv[3:, :])


def leg_forces_N(geom: PlatformGeometry, p_m, R, wrench):
    """Compression-positive leg forces balancing an external wrench: Jᵀ f = −w.

    Seed 000 eq. 18. Numeric: raises :class:`SingularPoseError` when κ of the homogenised J
    exceeds ``SINGULAR_CONDITION_LIMIT`` (1e10); symbolic: ``casadi.solve``.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).
    wrench : array_like or SX/MX
        w = [F (N); M (N·m)] on the upper platform, M about the upper centroid.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        f (6) in N.
    """
    J = jacobian(geom, p_m, R)
    if is_symbolic(J, wrench):
        return leg_forces_from_jacobian_N(J, wrench)
    w = finite_vector("wrench", wrench, 6)
    kappa = condition_number(geom, p_m, R)
    if kappa > SINGULAR_CONDITION_LIMIT:
        raise SingularPoseError(
            kappa,
            f"pose is singular: condition number {kappa:.3g} of the homogenised Jacobian exceeds "
            f"{SINGULAR_CONDITION_LIMIT:.0e}; leg forces are not unique",
        )
    return np.linalg.solve(J.T, -w)


def leg_forces_from_jacobian_N(J, wrench):
    """Compression-positive leg forces (6, N) solving Jᵀ f = −w for a Jacobian already at hand.

    :func:`jacobian`, symbolic (``casadi.solve``) or numeric (no singularity check: use
    :func:`leg_forces_N` for that).

    Parameters
    ----------
    J : numpy.ndarray or casadi.SX/MX
        The Jacobian (6×6).
    wrench : array_like or SX/MX
        w = [F (N); M (N·m)].

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        f (6) in N.
    """
    if is_symbolic(J, wrench):
        w = wrench if is_symbolic(wrench) else ca.DM(finite_vector("wrench", wrench, 6))
        if w.numel() != 6:
            raise ValueError(f"wrench must have 6 entries [F; M], got shape {w.shape}")
        return ca.solve(as_casadi(J).T, -(w if w.shape == (6, 1) else ca.reshape(w, 6, 1)))
    return np.linalg.solve(np.asarray(J).T, -finite_vector("wrench", wrench, 6))


def frobenius_condition_number(J, characteristic_length_m):
    """κ_F = ‖J_h‖_F ‖J_h⁻¹‖_F of the homogenised Jacobian (-, :func:`homogenized_jacobian`).

    Smooth and ≥ κ₂ = σ_max/σ_min, so κ_F ≤ κ_max guarantees κ₂ ≤ κ_max (Gosselin & Angeles
    1991 for J_h); symbolic or numeric, the design NLP's conditioning row.

    Parameters
    ----------
    J : numpy.ndarray or casadi.SX/MX
        The Jacobian (6×6).
    characteristic_length_m : float or SX/MX
        L_c in m.

    Returns
    -------
    float or SX/MX
        κ_F (dimensionless).
    """
    Jh = homogenized_jacobian(J, characteristic_length_m)
    if is_symbolic(Jh):
        return ca.sqrt(ca.sumsqr(Jh) * ca.sumsqr(ca.inv(Jh)))
    return float(np.linalg.norm(Jh) * np.linalg.norm(np.linalg.inv(Jh)))


def _mm(a, b):
    return ca.mtimes(a, b) if is_symbolic(a, b) else a @ b


def _outer(a, b):
    return ca.mtimes(a, b.T) if is_symbolic(a, b) else np.outer(a, b)


def stiffness_matrix(geom: PlatformGeometry, p_m, R, k_N_m, leg_forces_N):
    """Cartesian stiffness K = Jᵀ diag(k) J + K_geo (6×6; N/m, N/rad, N·m/m, N·m/rad blocks).

    The derivative of the RESTORING wrench, K = −∂(Jᵀ f)/∂x, for twists δx = [δp; δθ] and legs
    that are linear springs f_i = f_i0 − k_i (L_i − L_i0) (compression positive).

    The geometric term holds f fixed and differentiates the leg lines (Griffis & Duffy 1993,
    MMT 28(2); Gosselin 1990, IEEE TRA 6(3)). With r_i = R p_i^U, Q_i = (I − u_i u_iᵀ)/L_i,
    δu_i = Q_i (δp − [r_i]× δθ) and δr_i = δθ × r_i:

        K_geo = −Σ f_i [[Q_i,       −Q_i [r_i]×                         ],
                         [[r_i]× Q_i, [u_i]× [r_i]× − [r_i]× Q_i [r_i]×]].

    Compressive preload (f > 0) softens the lateral directions, tension stiffens them.
    K is not symmetric in general: K − Kᵀ = [[0, 0], [0, skew(Σ f_i r_i × u_i)]], i.e. K is
    symmetric exactly when the legs' moment about the centroid vanishes (no external moment).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).
    k_N_m : float, array_like or SX/MX
        Leg stiffness k in N/m (a scalar or 6 per-leg values, ≥ 0).
    leg_forces_N : float, array_like or SX/MX
        Leg forces f in N (a scalar or 6 per-leg values).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        K (6×6).
    """
    J, r, u, L, sym_pose = _jacobian_parts(geom, p_m, R)
    k = per_leg_values("k_N_m", k_N_m)
    f = per_leg_values("leg_forces_N", leg_forces_N)
    if not is_symbolic(k) and np.any(k < 0.0):
        raise ValueError(f"k_N_m must be >= 0 N/m, got {k_N_m!r}")
    eye = ca.DM.eye(3) if sym_pose else np.eye(3)
    line_derivatives = []  # ∂[u_i; r_i × u_i]/∂x per leg, in the pose's backend
    for i in range(6):
        ri, ui = r[:, i], u[:, i]
        Q = (eye - _outer(ui, ui)) / L[i]
        Sr, Su = skew(ri), skew(ui)
        top = _hcat(Q, -_mm(Q, Sr), sym_pose)
        bottom = _hcat(_mm(Sr, Q), _mm(Su, Sr) - _mm(_mm(Sr, Q), Sr), sym_pose)
        line_derivatives.append(ca.vertcat(top, bottom) if sym_pose else np.vstack([top, bottom]))
    if is_symbolic(J, k, f):
        J, k, f = as_casadi(J), as_casadi(k), as_casadi(f)
        K = ca.mtimes(J.T, ca.mtimes(ca.diag(k), J))
        for i, G in enumerate(line_derivatives):
            K = K - f[i] * as_casadi(G)
        return K
    K = J.T @ (k[:, None] * J)
    for i, G in enumerate(line_derivatives):
        K = K - f[i] * G
    return K


def _hcat(a, b, sym: bool):
    return ca.horzcat(a, b) if sym else np.hstack([a, b])


# --- singularity of the octahedral platform -------------------------------------------------


def octahedral_singular_yaw_rad(geom: PlatformGeometry, branch: int = 1) -> float:
    """Yaw at which det J = 0 for an octahedral platform (Fichter 1986, IJRR 5(2)).

    The yaw (about Z from the home pose, at home height) with the default incidence.
    Derivation: let θ_c be the upper triangle's rotation from the central pose (each upper node
    midway between its two lower nodes), θ_c = ψ0 + yaw − π/3. At a pure yaw every leg has
    d_z = H and (r × d)_z = r_L r_U sin Δ with Δ = θ_c ± π/3 the azimuth from its lower to its
    upper node, so the three-fold-symmetric twist [0, 0, v_z, 0, 0, ω_z] gives
    L̇_i = (H v_z + r_L r_U sin Δ_i ω_z)/L_i for the two leg classes Δ = θ_c ± π/3. A non-zero
    twist with L̇ = 0 exists iff sin(θ_c + π/3) = sin(θ_c − π/3), i.e. cos θ_c = 0:
    θ_c = ±π/2 for ANY a, b, H (for a = b the classical ±90°). The null twist there is a screw
    about the vertical, v_z = ∓(a b / (6 H)) ω_z. The other (non-symmetric) twist modes stay
    regular (checked numerically over θ_c ∈ (−π, π] for a/b from 1/3 to 3).

    Parameters
    ----------
    geom : PlatformGeometry
        An octahedral platform with the default legs.
    branch : int, optional
        +1 gives θ_c = +π/2, −1 gives θ_c = −π/2 (the mirror image).

    Returns
    -------
    float
        The yaw in rad, wrapped to (−π, π].
    """
    if geom.home_yaw_rad is None or geom.legs != DEFAULT_LEGS:
        raise ValueError(
            "geom must come from PlatformGeometry.octahedral with the default legs "
            f"{DEFAULT_LEGS}; got legs={geom.legs!r}, home_yaw_rad={geom.home_yaw_rad!r}"
        )
    if branch not in (1, -1):
        raise ValueError(f"branch must be +1 or -1, got {branch!r}")
    return float(wrap_angle_rad(math.pi / 3 - geom.home_yaw_rad + branch * math.pi / 2))


# --- workspace ------------------------------------------------------------------------------


def global_conditioning_index(
    geom: PlatformGeometry, poses: Iterable[tuple], characteristic_length_m=None
) -> float:
    """GCI = mean of 1/κ over the sampled poses (Gosselin & Angeles 1991, J. Mech. Des. 113(3)).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    poses : iterable of (p_m, R)
        The sampled poses (p in m).
    characteristic_length_m : float, optional
        L_c in m (default: the upper circumradius).

    Returns
    -------
    float
        GCI in [0, 1] (dimensionless), 0 only if every pose is singular.
    """
    inv = [1.0 / condition_number(geom, p, R, characteristic_length_m) for p, R in poses]
    if not inv:
        raise ValueError("poses must contain at least one (p_m, R) pose, got none")
    return float(np.mean(inv))


def tilt_pose(geom: PlatformGeometry, alpha_rad, phi_rad, pivot_height_m):
    """The pose after tilting the working body by φ in the wind plane of direction α.

    Downwind for φ > 0, about its mass centre S = (0, 0, H + pivot_height_m): R = R_tilt(α, φ) and
    p = S + R·(p_home − S) = S − pivot_height_m·R ẑ (seed 000 §3.2, S on the mast axis).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    alpha_rad, phi_rad : float or SX/MX
        Wind direction α and tilt φ in rad.
    pivot_height_m : float or SX/MX
        Height of S above the upper centroid at home, in m.

    Returns
    -------
    p_m : numpy.ndarray or casadi.SX/MX
        Upper centroid (3) in m.
    R : numpy.ndarray or casadi.SX/MX
        Rotation (3×3).
    """
    R = tilt_rotation(alpha_rad, phi_rad)
    if is_symbolic(pivot_height_m):
        h = pivot_height_m
    else:
        h = float(pivot_height_m)
        if not math.isfinite(h):
            raise ValueError(f"pivot_height_m must be finite, got {pivot_height_m!r}")
    S_z = geom.height_m + h
    if is_symbolic(R, h):
        return ca.vertcat(0.0, 0.0, S_z) - h * as_casadi(R)[:, 2], R
    return np.array([0.0, 0.0, S_z]) - h * R[:, 2], R


def sample_tilt_workspace(
    geom: PlatformGeometry, tilt_max_rad: float, n_alpha: int, n_tilt: int, pivot_height_m: float
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Poses (p_m, R) on a grid of tilt directions and tilt angles about S.

    The grid α_k = 2πk/n_alpha (k = 0…n_alpha−1) × φ_j = j·φ_max/n_tilt (j = 1…n_tilt) of
    :func:`tilt_pose`; like the seeds' Fig. 4 grid (α = kπ/18, φ = iπ/180) it omits φ = 0, where
    every α gives the home pose. α-major order.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    tilt_max_rad : float
        φ_max in rad, in (0, π/2).
    n_alpha, n_tilt : int
        Grid sizes (≥ 1).
    pivot_height_m : float
        Height of S above the upper centroid in m.

    Returns
    -------
    list of (numpy.ndarray, numpy.ndarray)
        The poses (p in m, R).
    """
    tmax = positive_number("tilt_max_rad", tilt_max_rad)
    if tmax >= math.pi / 2:
        raise ValueError(f"tilt_max_rad must be in (0, π/2), got {tilt_max_rad!r}")
    for name, n in (("n_alpha", n_alpha), ("n_tilt", n_tilt)):
        if int(n) != n or n < 1:
            raise ValueError(f"{name} must be an integer >= 1, got {n!r}")
    return [
        tilt_pose(geom, 2 * math.pi * k / n_alpha, tmax * j / n_tilt, pivot_height_m)
        for k in range(int(n_alpha))
        for j in range(1, int(n_tilt) + 1)
    ]


def check_leg_limits(lengths_m, min_length_m, max_length_m):
    """Margins (m) of leg lengths to a stroke window: (L − L_min, L_max − L).

    Both ≥ 0 means every leg is within [L_min, L_max] (usable as NLP constraints g ≥ 0).

    Parameters
    ----------
    lengths_m : float, array_like or SX/MX
        Leg lengths L in m (a scalar or 6).
    min_length_m, max_length_m : float or SX/MX
        L_min < L_max in m.

    Returns
    -------
    lower_margin_m, upper_margin_m : numpy.ndarray or casadi.SX/MX
        The two margins, each (6,) or 6×1, in m.
    """
    for name, v in (("min_length_m", min_length_m), ("max_length_m", max_length_m)):
        if not is_symbolic(v):
            positive_number(name, v)
    if not is_symbolic(min_length_m, max_length_m) and float(min_length_m) >= float(max_length_m):
        raise ValueError(
            f"min_length_m must be < max_length_m, got {min_length_m!r} >= {max_length_m!r}"
        )
    L = per_leg_values("lengths_m", lengths_m)
    return L - min_length_m, max_length_m - L
