"""The seeds' planar working-body model (seed 000 eqs. 2–5, seed 001 eqs. 3–5) in consistent form:
3 DOF in the wind plane Q, for comparison with the 6-DOF model of :mod:`sailopt.physics.dynamics`.

Plane Q is the vertical plane through the base Z axis containing the downwind direction
d̂ = (−sin α, cos α, 0). Planar state s = [y, z, φ, ẏ, ż, φ̇]: y = p·d̂ and z = p_z (m) of the
upper centroid, φ (rad) the tilt (φ > 0: mast top downwind), the pose being
p = y d̂ + z ẑ, R = Rz(α) Rx(−φ) Rz(α)ᵀ (:func:`sailopt.physics.rotations.tilt_rotation`),
ω = φ̇ (ẑ × d̂). The state vector of seed 000 eq. 2 uses the mass centre (y_S, z_S); here the
reference point is the upper centroid, y_S = y + L_s sin φ, z_S = z + L_s cos φ.

Equations (Newton for the mass centre, Euler about it; 2-D vectors (y, z)):
    m (ÿ + L_s cos φ φ̈ − L_s sin φ φ̇²) = F_y,   m (z̈ − L_s sin φ φ̈ − L_s cos φ φ̇²) = F_z,
    I_s φ̈ = M_S,
with I_s the central moment about the normal to Q and M_S the moment about the mass centre in
the φ sense, ρ_z F_y − ρ_y F_z for a force F at arm ρ from S. Forces: weight (0, −m g) at S
(M_S = 0, seed 000 eq. 5's G); the six legs evaluated on the 3-D platform at the planar pose and
projected on Q (seed 000 eq. 18: R_Y, R_Z, M_R); aerodynamics in 2-D: w = (V(z_a) − ẏ_a, −ż_a),
n = (sin φ, cos φ), w⊥ = (−w_z, w_y) (w turned by +90°), θ = atan2(w·n, |n·w⊥|),
drag ½ρSu C_D |w| w and lift ½ρSu C_L |w| w⊥ sign(n·w⊥) at the aerodynamic centre, with the same
regularisations as the 3-D model (so the two agree to round-off where the motion stays in Q).

The reduction to Q is exact only when Q is a mirror plane of the platform and of the legs
(:func:`symmetric_wind_directions_rad`); otherwise the legs' out-of-plane wrench, which this model
drops, is not zero.
"""

from __future__ import annotations

import math

import numpy as np

from sailopt import backend as B
from sailopt.physics.body import GRAVITY_M_S2
from sailopt.physics.dynamics import (
    BodyMotion,
    StationModel,
    controls_vector,
    effective_windage,
    motion_from_state,
    site_wind_m_s,
    state_vector,
)
from sailopt.physics.inputs import checked_vector, common_kind
from sailopt.physics.legs import leg_force_N
from sailopt.physics.platform import jacobian
from sailopt.physics.platform_geometry import PlatformGeometry, leg_lengths_m
from sailopt.physics.rotations import downwind_unit_vector, rpy_from_rotation, tilt_rotation

PLANAR_STATE_SIZE = 6
PLANAR_STATE_NAMES = ("y_m", "z_m", "phi_rad", "vy_m_s", "vz_m_s", "phi_rate_rad_s")


def _check_alpha(alpha_rad) -> float:
    a = float(alpha_rad)
    if not math.isfinite(a):
        raise ValueError(f"alpha_rad must be a finite wind direction in rad, got {alpha_rad!r}")
    return a


def _plane_axes(alpha_rad):
    """(d̂, ẑ × d̂) as numpy vectors: downwind and the tilt axis (normal to Q)."""
    d = downwind_unit_vector(alpha_rad)
    return d, np.cross([0.0, 0.0, 1.0], d)


def planar_motion(alpha_rad: float, s) -> BodyMotion:
    """3-D pose and twist (:class:`~sailopt.physics.dynamics.BodyMotion`) of planar state ``s``.

    Parameters
    ----------
    alpha_rad : float
        Wind direction α in rad (the plane Q).
    s : array_like
        Planar state [y, z (m), φ (rad), ẏ, ż (m/s), φ̇ (rad/s)].

    Returns
    -------
    BodyMotion
        p (m), R, v_p (m/s), ω (rad/s).
    """
    alpha = _check_alpha(alpha_rad)
    s = checked_vector("s", s, PLANAR_STATE_SIZE)
    d, axis = _plane_axes(alpha)
    z_hat = np.array([0.0, 0.0, 1.0])
    p = s[0] * d + s[1] * z_hat
    R = tilt_rotation(alpha, s[2])
    return BodyMotion(p, R, s[3] * d + s[4] * z_hat, s[5] * axis)


def embed_planar_state(alpha_rad: float, s) -> np.ndarray:
    """The 12-state of :mod:`sailopt.physics.dynamics` for planar state ``s`` (numpy only).

    Parameters
    ----------
    alpha_rad : float
        Wind direction α in rad (the plane Q).
    s : array_like
        Planar state [y, z (m), φ (rad), ẏ, ż (m/s), φ̇ (rad/s)].

    Returns
    -------
    numpy.ndarray
        x (12), SI.
    """
    motion = planar_motion(alpha_rad, np.asarray(s, dtype=float))
    return np.asarray(state_vector(motion.p_m, rpy_from_rotation(motion.R), motion.v_m_s,
                                   motion.omega_rad_s))


def project_to_plane(alpha_rad: float, x) -> np.ndarray:
    """Planar state of a 12-state ``x`` (numpy).

    y = p·d̂, z = p_z, φ = atan2(n·d̂, n_z) with n = R ẑ, and their rates (ω's component along
    ẑ × d̂ for φ̇).

    Parameters
    ----------
    alpha_rad : float
        Wind direction α in rad (the plane Q).
    x : array_like
        The 12-state (SI).

    Returns
    -------
    numpy.ndarray
        s (6): y, z (m), φ (rad), ẏ, ż (m/s), φ̇ (rad/s).
    """
    alpha = _check_alpha(alpha_rad)
    motion = motion_from_state(np.asarray(x, dtype=float))
    d, axis = _plane_axes(alpha)
    n = motion.R[:, 2]
    return np.array([motion.p_m @ d, motion.p_m[2], math.atan2(n @ d, n[2]),
                     motion.v_m_s @ d, motion.v_m_s[2], motion.omega_rad_s @ axis])


def symmetric_wind_directions_rad(geom: PlatformGeometry, tolerance_m: float = 1e-9) -> list:
    """Wind directions α ∈ [0, 2π) (rad) whose plane Q is a mirror plane of the platform.

    The reflection x ↦ (I − 2 ê êᵀ) x, ê = ẑ × d̂(α), maps the lower nodes onto lower nodes, the
    home upper nodes onto upper nodes and every leg onto a leg. Candidates are the planes through a
    node or bisecting two nodes (a finite point set's mirror planes through the Z axis are
    among them).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    tolerance_m : float, optional
        Node matching tolerance in m.

    Returns
    -------
    list of float
        The directions in rad, sorted.
    """
    lower, upper = geom.lower_nodes_m, geom.upper_nodes_local_m
    nodes = np.hstack([lower, upper])
    azimuths = np.arctan2(nodes[1], nodes[0])
    candidates = {float(a) for a in azimuths}
    candidates |= {0.5 * (a + b) for a in azimuths for b in azimuths}
    found = []
    for azimuth in sorted(candidates):
        for plane_azimuth in (azimuth, azimuth + math.pi):
            alpha = (plane_azimuth - 0.5 * math.pi) % (2.0 * math.pi)
            if _is_mirror_plane(geom, alpha, tolerance_m) and not any(
                    abs(math.remainder(alpha - a, 2.0 * math.pi)) < 1e-9 for a in found):
                found.append(alpha)
    return sorted(found)


def _match(points: np.ndarray, mirrored: np.ndarray, tol: float):
    perm = []
    for j in range(mirrored.shape[1]):
        dist = np.linalg.norm(points - mirrored[:, [j]], axis=0)
        i = int(np.argmin(dist))
        if dist[i] > tol:
            return None
        perm.append(i)
    return perm if len(set(perm)) == len(perm) else None


def _is_mirror_plane(geom: PlatformGeometry, alpha: float, tol: float) -> bool:
    _, e = _plane_axes(alpha)
    mirror = np.eye(3) - 2.0 * np.outer(e, e)
    lo = _match(geom.lower_nodes_m, mirror @ geom.lower_nodes_m, tol)
    up = _match(geom.upper_nodes_local_m, mirror @ geom.upper_nodes_local_m, tol)
    if lo is None or up is None:
        return False
    return {(lo[a], up[b]) for a, b in geom.legs} == set(geom.legs)


def planar_state_derivative(model: StationModel, alpha_rad: float, s, controls,
                            wind_speed_m_s):
    """ṡ (SI) of the planar model (module docstring).

    Parameters
    ----------
    model : StationModel
        The station.
    alpha_rad : float
        Wind direction α in rad (the plane Q).
    s : array_like or SX/MX
        Planar state [y, z (m), φ (rad), ẏ, ż (m/s), φ̇ (rad/s)].
    controls : array_like or SX/MX
        [u (-); l_c (6, m)].
    wind_speed_m_s : float or SX/MX
        V in m/s at the shear reference height, blowing along d̂(α).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        ṡ (6).
    """
    alpha = _check_alpha(alpha_rad)
    s, controls, V = common_kind(checked_vector("s", s, PLANAR_STATE_SIZE),
                                 checked_vector("controls", controls, 7),
                                 checked_vector("wind_speed_m_s", wind_speed_m_s, 1))
    V = V[0]
    if not B.is_symbolic(V) and V < 0:
        raise ValueError(f"wind_speed_m_s must be >= 0 m/s, got {wind_speed_m_s!r}")
    m = model.mass.mass_kg
    Ls, ha = model.mass.com_height_m, model.aero_centre_height_m
    d, axis = _plane_axes(alpha)
    inertia = float(axis @ np.asarray(model.mass.inertia_com_kg_m2, dtype=float) @ axis)
    y, z, phi, vy, vz, phi_rate = (s[i] for i in range(6))
    sp, cp = B.sin(phi), B.cos(phi)

    fy_legs, fz_legs, moment_legs = _leg_loads_in_plane(model, alpha, s, controls[1:7])
    # arm S → leg reference point p is −L_s n: moment about S = M_p − (ρ × F) with ρ = L_s n
    moment_legs = moment_legs - Ls * (cp * fy_legs - sp * fz_legs)

    fy_aero, fz_aero = _aero_force_in_plane(model, z, phi, vy, vz, phi_rate, controls[0], V)
    moment_aero = (ha - Ls) * (cp * fy_aero - sp * fz_aero)

    fy = fy_legs + fy_aero
    fz = fz_legs + fz_aero - m * GRAVITY_M_S2
    phi_acc = (moment_legs + moment_aero) / inertia
    y_acc = fy / m - Ls * cp * phi_acc + Ls * sp * phi_rate**2
    z_acc = fz / m + Ls * sp * phi_acc + Ls * cp * phi_rate**2
    return B.vertcat(vy, vz, phi_rate, y_acc, z_acc, phi_acc)


def _leg_loads_in_plane(model: StationModel, alpha: float, s, preloads):
    """(F_y, F_z, M_p,φ) of the legs: the 3-D leg wrench at the planar pose projected on Q."""
    p, R, v, omega = planar_motion(alpha, s)
    L = leg_lengths_m(model.geometry, p, R)
    J = jacobian(model.geometry, p, R)
    rates = B.matmul(J, B.vertcat(v, omega))
    forces = B.vertcat(*[leg_force_N(leg, L[i], rates[i], preloads[i])
                         for i, leg in enumerate(model.legs)])
    wrench = B.matmul(J.T, forces)
    d, axis = _plane_axes(alpha)
    return B.dot(wrench[0:3], d), wrench[2], B.dot(wrench[3:6], axis)


def _aero_force_in_plane(model: StationModel, z, phi, vy, vz, phi_rate, windage, V):
    ha = model.aero_centre_height_m
    sp, cp = B.sin(phi), B.cos(phi)
    wy = site_wind_m_s(model, V, z + ha * cp) - (vy + ha * cp * phi_rate)
    wz = -(vz - ha * sp * phi_rate)
    eps2 = model.speed_smoothing_m_s**2
    along_axis = wy * sp + wz * cp           # w·n
    across = -wz * sp + wy * cp              # n·w⊥, = ±|w − (w·n) n|
    across_norm = B.sqrt(across * across + eps2)
    incidence = B.arctan2(along_axis, across_norm)
    c_lift, c_drag = model.aero.coefficients(incidence)
    u = effective_windage(model, windage, V)
    qs = 0.5 * model.air_density_kg_m3 * model.sail_area_m2 * u * B.sqrt(wy * wy + wz * wz
                                                                           + eps2)
    lift = c_lift * across / across_norm
    return qs * (c_drag * wy - lift * wz), qs * (c_drag * wz + lift * wy)


def planar_controls(windage, preloads_m=0.0):
    """[u; l_c (6, m)], as :func:`sailopt.physics.dynamics.controls_vector`.

    Parameters
    ----------
    windage : float or SX/MX
        u (-).
    preloads_m : float, array_like or SX/MX, optional
        Preloads l_c in m (a scalar or 6).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The controls (7).
    """
    return controls_vector(windage, preloads_m)
