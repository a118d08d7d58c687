"""Rotations and homogeneous transforms, on floats/numpy and CasADi SX/MX alike.

Conventions (project-wide):

* Right-handed frames, active rotations: ``R @ v`` rotates the vector ``v``.
* Angles in rad. ``rot_x(θ)`` is a right-hand rotation by θ about +X (likewise Y, Z).
* Roll–pitch–yaw: ``R = Rz(yaw)·Ry(pitch)·Rx(roll)`` (roll applied first, about the fixed X axis).
* Homogeneous 4×4 matrices ``[[R, t], [0, 1]]`` map homogeneous points ``[x; 1]`` (robotics
  convention used by seed 000 eqs. 12–14; Craig, *Introduction to Robotics*, ch. 2).
* Wind direction α (rad) is measured about +Z from the base axis Y0 (seed 000 §3.1: the angle
  between C1Y0 and O01Y01): the downwind unit vector is ``Rz(α)·Ŷ0 = (−sin α, cos α, 0)``.
* A tilt φ > 0 leans the mast top downwind: ``R_tilt = Rz(α)·Rx(−φ)·Rz(α)ᵀ``, a rotation about
  the horizontal axis normal to the wind plane Q (seed 000 Fig. 3).
* ZYX attitude rates: ω = E(rpy)·[ṙoll, ṗitch, ẏaw] and its inverse (:func:`angular_velocity_rad_s`,
  :func:`rpy_rates_rad_s`); :func:`tilt_angle_rad` is the angle of R ẑ from the vertical.

Numeric inputs return numpy arrays (vectors 1-D, matrices 2-D); any symbolic input returns a
CasADi matrix (vectors as columns).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from sailopt.backend import arctan2, cos, dot, if_else, is_symbolic, sin, sqrt, vertcat

_ORTHONORMAL_TOL = 1e-6


def _matrix(rows, symbolic: bool):
    if symbolic:
        return ca.vertcat(*[ca.horzcat(*row) for row in rows])
    return np.array([[np.asarray(x, dtype=float).item() for x in row] for row in rows])


def _check_scalar(name: str, value) -> None:
    if is_symbolic(value):
        return
    arr = np.asarray(value, dtype=float)
    if arr.size != 1 or not np.isfinite(arr).all():
        raise ValueError(f"{name} must be a finite scalar angle in rad, got {value!r}")


def _vector3(name: str, v):
    """A 3-vector as a numpy (3,) array or a CasADi 3×1 column; ValueError otherwise."""
    if is_symbolic(v):
        if v.numel() != 3:
            raise ValueError(f"{name} must have 3 entries, got shape {v.shape}")
        return ca.reshape(v, 3, 1)
    arr = np.asarray(v.full() if isinstance(v, ca.DM) else v, dtype=float).ravel()
    if arr.shape != (3,) or not np.isfinite(arr).all():
        raise ValueError(f"{name} must be a finite 3-vector, got {v!r}")
    return arr


def check_rotation_matrix(name: str, R):
    """Validate a rotation matrix.

    Numeric ones must be 3×3, finite, orthonormal with det +1 (tolerance 1e-6); symbolic ones only
    need the shape.

    Parameters
    ----------
    name : str
        The name used in the error message.
    R : array_like or SX/MX
        The matrix.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        numpy (3, 3) or the CasADi matrix.
    """
    if is_symbolic(R):
        if R.shape != (3, 3):
            raise ValueError(f"{name} must be 3×3, got shape {R.shape}")
        return R
    arr = np.asarray(R.full() if isinstance(R, ca.DM) else R, dtype=float)
    if arr.shape != (3, 3) or not np.isfinite(arr).all():
        raise ValueError(f"{name} must be a finite 3×3 rotation matrix, got {R!r}")
    if (
        np.max(np.abs(arr.T @ arr - np.eye(3))) > _ORTHONORMAL_TOL
        or abs(np.linalg.det(arr) - 1.0) > _ORTHONORMAL_TOL
    ):
        raise ValueError(f"{name} must be orthonormal with det +1 (a rotation), got {arr!r}")
    return arr


def rot_x(theta_rad):
    """Right-hand rotation by ``theta_rad`` about +X (3×3).

    Parameters
    ----------
    theta_rad : float or SX/MX
        The angle in rad.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The rotation matrix (3×3).
    """
    _check_scalar("theta_rad", theta_rad)
    c, s = cos(theta_rad), sin(theta_rad)
    return _matrix([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]], is_symbolic(theta_rad))


def rot_y(theta_rad):
    """Right-hand rotation by ``theta_rad`` about +Y (3×3).

    Parameters
    ----------
    theta_rad : float or SX/MX
        The angle in rad.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The rotation matrix (3×3).
    """
    _check_scalar("theta_rad", theta_rad)
    c, s = cos(theta_rad), sin(theta_rad)
    return _matrix([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]], is_symbolic(theta_rad))


def rot_z(theta_rad):
    """Right-hand rotation by ``theta_rad`` about +Z (3×3).

    Parameters
    ----------
    theta_rad : float or SX/MX
        The angle in rad.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The rotation matrix (3×3).
    """
    _check_scalar("theta_rad", theta_rad)
    c, s = cos(theta_rad), sin(theta_rad)
    return _matrix([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]], is_symbolic(theta_rad))


def _mm(a, b):
    return ca.mtimes(a, b) if is_symbolic(a, b) else a @ b


def rotation_from_rpy(roll_rad, pitch_rad, yaw_rad):
    """``R = Rz(yaw)·Ry(pitch)·Rx(roll)`` (Z-Y-X Tait–Bryan, fixed-axis X-Y-Z).

    Parameters
    ----------
    roll_rad, pitch_rad, yaw_rad : float or SX/MX
        The angles in rad.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        R (3×3).
    """
    return _mm(_mm(rot_z(yaw_rad), rot_y(pitch_rad)), rot_x(roll_rad))


def rpy_from_rotation(R) -> tuple[float, float, float]:
    """Inverse of :func:`rotation_from_rpy` (numpy only).

    At gimbal lock (|cos pitch| < 1e-12) roll is set to 0 and the whole rotation about Z is
    reported as yaw.

    Parameters
    ----------
    R : array_like
        A rotation matrix (3×3).

    Returns
    -------
    roll, pitch, yaw : float
        In rad, pitch ∈ [−π/2, π/2], roll, yaw ∈ (−π, π].
    """
    if is_symbolic(R):
        raise ValueError("rpy_from_rotation is numpy-only (branching inverse); got a symbolic R")
    R = check_rotation_matrix("R", R)
    cos_pitch = float(np.hypot(R[0, 0], R[1, 0]))
    pitch = float(np.arctan2(-R[2, 0], cos_pitch))
    if cos_pitch < 1e-12:
        return 0.0, pitch, float(np.arctan2(-R[0, 1], R[1, 1]))
    return float(np.arctan2(R[2, 1], R[2, 2])), pitch, float(np.arctan2(R[1, 0], R[0, 0]))


def skew(v):
    """Cross-product matrix: ``skew(v) @ x = v × x`` (3×3, units of v).

    Parameters
    ----------
    v : array_like or SX/MX
        A 3-vector.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The 3×3 matrix.
    """
    v = _vector3("v", v)
    return _matrix([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]], is_symbolic(v))


def rotation_from_rotation_vector(rotvec_rad):
    """Rodrigues' formula ``exp(skew(θ n)) = I + sinc θ·K + (1 − cos θ)/θ²·K²``, K = skew(θ n).

    The small-angle branch keeps it finite and smooth at θ = 0.

    Parameters
    ----------
    rotvec_rad : array_like or SX/MX
        The rotation vector θ n (3) in rad.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The rotation matrix (3×3).
    """
    v = _vector3("rotvec_rad", rotvec_rad)
    theta2 = dot(v, v)
    small = 1e-8
    theta = sqrt(if_else(theta2 < small, small, theta2))
    a = if_else(theta2 < small, 1.0 - theta2 / 6.0, sin(theta) / theta)
    b = if_else(theta2 < small, 0.5 - theta2 / 24.0, (1.0 - cos(theta)) / (theta * theta))
    K = skew(v)
    eye = ca.DM.eye(3) if is_symbolic(v) else np.eye(3)
    return eye + a * K + b * _mm(K, K)


def homogeneous(R, t_m):
    """4×4 homogeneous transform ``[[R, t], [0 0 0 1]]`` mapping ``[x; 1]`` to ``[R x + t; 1]``.

    Seed 000 eqs. 12–14.

    Parameters
    ----------
    R : array_like or SX/MX
        Rotation (3×3).
    t_m : array_like or SX/MX
        Translation t (3) in m.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The 4×4 transform.
    """
    R = check_rotation_matrix("R", R)
    t = _vector3("t_m", t_m)
    if is_symbolic(R, t):
        R_ca = R if is_symbolic(R) else ca.DM(R)
        t_ca = t if is_symbolic(t) else ca.DM(t)
        return ca.vertcat(ca.horzcat(R_ca, t_ca), ca.DM([[0.0, 0.0, 0.0, 1.0]]))
    out = np.eye(4)
    out[:3, :3] = R
    out[:3, 3] = t
    return out


def translation(t_m):
    """4×4 homogeneous pure translation by ``t_m`` (m).

    Parameters
    ----------
    t_m : array_like or SX/MX
        Translation (3) in m.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The 4×4 transform.
    """
    t = _vector3("t_m", t_m)
    eye = ca.DM.eye(3) if is_symbolic(t) else np.eye(3)
    return homogeneous(eye, t)


def downwind_unit_vector(alpha_rad):
    """Downwind horizontal unit vector ``Rz(α)·Ŷ0 = (−sin α, cos α, 0)``.

    Wind direction α measured about +Z from Y0 (seed 000 §3.1).

    Parameters
    ----------
    alpha_rad : float or SX/MX
        Wind direction α in rad.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The unit vector (3).
    """
    _check_scalar("alpha_rad", alpha_rad)
    if is_symbolic(alpha_rad):
        return ca.vertcat(-sin(alpha_rad), cos(alpha_rad), 0.0)
    return np.array([-float(sin(alpha_rad)), float(cos(alpha_rad)), 0.0])


def tilt_rotation(alpha_rad, phi_rad):
    """Tilt by ``phi_rad`` in the wind plane Q, mast top downwind for φ > 0.

    ``Rz(α)·Rx(−φ)·Rz(α)ᵀ`` (rotation about the horizontal axis normal to Q, seed 000 Fig. 3).

    Parameters
    ----------
    alpha_rad, phi_rad : float or SX/MX
        Wind direction α and tilt φ in rad.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The rotation (3×3).
    """
    Rz = rot_z(alpha_rad)
    return _mm(_mm(Rz, rot_x(-phi_rad)), Rz.T)


def wrap_angle_rad(angle_rad):
    """Angle wrapped to (−π, π] (rad); symbolic-safe through atan2(sin, cos).

    Parameters
    ----------
    angle_rad : float or SX/MX
        The angle in rad.

    Returns
    -------
    float or SX/MX
        The wrapped angle in rad.
    """
    _check_scalar("angle_rad", angle_rad)
    wrapped = arctan2(sin(angle_rad), cos(angle_rad))
    if is_symbolic(wrapped):
        return wrapped
    wrapped = float(wrapped)
    return np.pi if wrapped <= -np.pi else wrapped


# --- ZYX attitude rates and the tilt of an axis ----------------------------------------------


def angular_velocity_rad_s(rpy_rad, rpy_rates_rad_s):
    """ω (base frame, rad/s) = E(rpy)·[ṙoll, ṗitch, ẏaw] for R = Rz(ψ)Ry(θ)Rx(φ).

    Parameters
    ----------
    rpy_rad, rpy_rates_rad_s : array_like or SX/MX
        Roll, pitch, yaw (rad) and their rates (rad/s).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        ω (3) in rad/s.
    """
    _, th, psi = (rpy_rad[i] for i in range(3))
    dr, dp, dy = (rpy_rates_rad_s[i] for i in range(3))
    cp, sp, ct, st = cos(psi), sin(psi), cos(th), sin(th)
    return vertcat(cp * ct * dr - sp * dp, sp * ct * dr + cp * dp, -st * dr + dy)


def rpy_rates_rad_s(rpy_rad, omega_rad_s):
    """[ṙoll, ṗitch, ẏaw] (rad/s) = E(rpy)⁻¹ ω; singular only at pitch = ±90°.

    Parameters
    ----------
    rpy_rad, omega_rad_s : array_like or SX/MX
        Roll, pitch, yaw (rad) and ω (rad/s, base frame).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The rates (3) in rad/s.
    """
    _, th, psi = (rpy_rad[i] for i in range(3))
    wx, wy, wz = (omega_rad_s[i] for i in range(3))
    cp, sp = cos(psi), sin(psi)
    horizontal = cp * wx + sp * wy
    roll_rate = horizontal / cos(th)
    return vertcat(roll_rate, -sp * wx + cp * wy, wz + sin(th) * roll_rate)


def tilt_angle_rad(R):
    """Angle between the mast axis R ẑ and the vertical (rad, ≥ 0).

    Parameters
    ----------
    R : array_like or SX/MX
        Rotation of the working body (3×3).

    Returns
    -------
    float or SX/MX
        The tilt in rad.
    """
    n = R[:, 2]
    return arctan2(sqrt(n[0] * n[0] + n[1] * n[1]), n[2])
