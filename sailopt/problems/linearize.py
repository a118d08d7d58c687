"""Small motions about an equilibrium of the 6-DOF working body: mass, stiffness, damping and the
natural frequencies.

Coordinates are twists δx = [δp (m); δθ (rad)] with the pose (p₀ + δp, exp([δθ]×) R₀), the
convention of :func:`sailopt.physics.platform.stiffness_matrix`; their rates are the velocities
[v_p; ω] of the 12-state, so the mass matrix is :func:`sailopt.physics.dynamics.mass_matrix`.
At an equilibrium (total wrench w = 0, zero velocity) the linearised equations are
M δẍ + C δẋ + K δx = 0 with K = −∂w/∂δx and C = −∂w/∂[v_p; ω], both from CasADi's exact
Jacobian of :func:`sailopt.physics.dynamics.body_loads`.

For linear-spring legs with inactive end stops, K equals the platform's
Jᵀ diag(k) J + K_geo (Gosselin 1990; Griffis & Duffy 1993) plus the gravity (inverted
pendulum) term K_g = [[0, 0], [0, −[F_g]× [r]×]] with F_g = −m g ẑ and r the arm to the mass
centre (at home K_g,θθ = −m g L_s diag(1, 1, 0)), plus the aerodynamic stiffness if the wind
blows.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.linalg

from sailopt.physics.body import GRAVITY_M_S2
from sailopt.physics.dynamics import (
    STATE_SIZE,
    BodyMotion,
    StationModel,
    body_loads,
    leg_state,
    mass_centre_arm_m,
    mass_matrix,
    motion_from_state,
)
from sailopt.physics.inputs import checked_vector
from sailopt.physics.platform import stiffness_matrix
from sailopt.physics.rotations import rotation_from_rotation_vector, rpy_from_rotation, skew


@dataclass(frozen=True)
class Linearization:
    """Mass, stiffness and damping in twist coordinates, with the modes of M⁻¹K.

    Parameters
    ----------
    mass : numpy.ndarray
        M (6×6; kg, kg·m, kg·m²).
    stiffness : numpy.ndarray
        K (6×6; N/m, N/rad, N·m/m, N·m/rad).
    damping : numpy.ndarray
        C (6×6; N·s/m …).
    eigenvalues_rad2_s2 : numpy.ndarray
        Eigenvalues λ of M⁻¹K in rad²/s², ascending by real part.
    frequencies_Hz : numpy.ndarray
        Natural frequencies √λ/(2π) in Hz; NaN where λ < 0, an unstable direction.
    mode_shapes : numpy.ndarray
        The mode shapes (columns).
    """

    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    eigenvalues_rad2_s2: np.ndarray
    frequencies_Hz: np.ndarray
    mode_shapes: np.ndarray

    @property
    def stable(self) -> bool:
        """True when every eigenvalue λ of M⁻¹K is > 0."""
        return bool(np.all(self.eigenvalues_rad2_s2 > 0))


def natural_frequencies(mass, stiffness):
    """(λ ascending, f = √λ/(2π) in Hz with NaN for λ < 0, modes) of M⁻¹K.

    Uses the symmetric generalised eigenproblem when K is symmetric to 1e-9 relative, else the
    general one (real parts).

    Parameters
    ----------
    mass : array_like
        M (6×6; kg, kg·m, kg·m²).
    stiffness : array_like
        K (6×6; N/m, N/rad, N·m/m, N·m/rad).

    Returns
    -------
    eigenvalues_rad2_s2 : numpy.ndarray
        λ (6) in rad²/s².
    frequencies_Hz : numpy.ndarray
        f (6) in Hz.
    mode_shapes : numpy.ndarray
        Modes (6×6, columns).
    """
    M = np.asarray(mass, dtype=float)
    K = np.asarray(stiffness, dtype=float)
    if M.shape != (6, 6) or K.shape != (6, 6):
        raise ValueError(f"mass and stiffness must be 6×6, got {M.shape} and {K.shape}")
    if np.max(np.abs(K - K.T)) <= 1e-9 * np.max(np.abs(K)):
        lam, modes = scipy.linalg.eigh(0.5 * (K + K.T), 0.5 * (M + M.T))
    else:
        lam, modes = np.linalg.eig(np.linalg.solve(M, K))
        order = np.argsort(lam.real)
        lam, modes = lam.real[order], modes.real[:, order]
    with np.errstate(invalid="ignore"):
        freq = np.where(lam >= 0, np.sqrt(np.maximum(lam, 0.0)) / (2 * np.pi), np.nan)
    return lam, freq, modes


def perturbed_state(x, delta_twist, velocity=(0.0,) * 6) -> np.ndarray:
    """12-state with the pose of ``x`` moved by the twist δx = [δp; δθ] (R = exp([δθ]×) R₀).

    Parameters
    ----------
    x : array_like
        The 12-state (SI).
    delta_twist : array_like
        [δp (m); δθ (rad)].
    velocity : array_like, optional
        The velocities [v_p (m/s); ω (rad/s)] of the new state.

    Returns
    -------
    numpy.ndarray
        The 12-state (SI).
    """
    x = checked_vector("x", x, STATE_SIZE)
    dx = checked_vector("delta_twist", delta_twist, 6)
    vel = checked_vector("velocity", velocity, 6)
    R = rotation_from_rotation_vector(dx[3:]) @ motion_from_state(x).R
    return np.concatenate([x[:3] + dx[:3], rpy_from_rotation(R), vel])


def twist_from_state(x_reference, x) -> np.ndarray:
    """[δp; δθ] of ``x`` relative to ``x_reference`` (numpy).

    δθ from the skew part of R R₀ᵀ, exact to second order in the rotation.

    Parameters
    ----------
    x_reference, x : array_like
        The two 12-states (SI).

    Returns
    -------
    numpy.ndarray
        [δp (m); δθ (rad)] (6).
    """
    R0 = motion_from_state(x_reference).R
    R = motion_from_state(x).R
    A = R @ R0.T
    dtheta = 0.5 * np.array([A[2, 1] - A[1, 2], A[0, 2] - A[2, 0], A[1, 0] - A[0, 1]])
    return np.concatenate([np.asarray(x)[:3] - np.asarray(x_reference)[:3], dtheta])


def linearize(model: StationModel, x_eq, controls, wind=(0.0, 0.0)) -> Linearization:
    """Mass, stiffness and damping at the state ``x_eq`` about rest.

    Its velocities are ignored: the expansion is about rest.

    Parameters
    ----------
    model : StationModel
        The station.
    x_eq : array_like
        The 12-state (SI) of the equilibrium.
    controls : array_like
        [u (-); l_c (6, m)].
    wind : array_like, optional
        [V (m/s), α (rad)] (default still air).

    Returns
    -------
    Linearization
        M, K, C and the modes.
    """
    x_eq = checked_vector("x_eq", x_eq, STATE_SIZE)
    controls = checked_vector("controls", controls, 7)
    wind = checked_vector("wind", wind, 2)
    R0 = motion_from_state(x_eq).R
    dx = ca.SX.sym("dx", 6)
    vel = ca.SX.sym("vel", 6)
    R = ca.mtimes(rotation_from_rotation_vector(dx[3:]), ca.DM(R0))
    motion = BodyMotion(ca.DM(x_eq[:3]) + dx[:3], R, vel[:3], vel[3:])
    total = body_loads(model, motion, ca.DM(controls), ca.DM(wind)).total
    jac = ca.Function("wrench_jacobians", [dx, vel],
                      [-ca.jacobian(total, dx), -ca.jacobian(total, vel)])
    K, C = (np.asarray(a) for a in jac(np.zeros(6), np.zeros(6)))
    M = mass_matrix(model, R0)
    lam, freq, modes = natural_frequencies(M, K)
    return Linearization(M, K, C, lam, freq, modes)


def gravity_stiffness(model: StationModel, R) -> np.ndarray:
    """K_g = −∂(gravity wrench)/∂δx = [[0, 0], [0, −[F_g]× [r]×]] (N·m/rad), F_g = −m g ẑ.

    Parameters
    ----------
    model : StationModel
        The station (mass and mass-centre height).
    R : array_like
        Rotation of the working body (3×3).

    Returns
    -------
    numpy.ndarray
        K_g (6×6).
    """
    F_g = np.array([0.0, 0.0, -model.mass.mass_kg * GRAVITY_M_S2])
    K = np.zeros((6, 6))
    K[3:, 3:] = -skew(F_g) @ skew(mass_centre_arm_m(model, np.asarray(R, dtype=float)))
    return K


def platform_stiffness(model: StationModel, x_eq, preloads_m=0.0) -> np.ndarray:
    """Jᵀ diag(k) J + K_geo with the static leg forces at ``x_eq``, plus :func:`gravity_stiffness`.

    (:func:`sailopt.physics.platform.stiffness_matrix`); equals the CasADi K of :func:`linearize`
    without wind when the end stops are inactive.

    Parameters
    ----------
    model : StationModel
        The station.
    x_eq : array_like
        The 12-state (SI).
    preloads_m : float or array_like, optional
        Preloads l_c in m (a scalar or 6).

    Returns
    -------
    numpy.ndarray
        K (6×6; N/m, N/rad, N·m/m, N·m/rad).
    """
    x_eq = checked_vector("x_eq", x_eq, STATE_SIZE)
    at_rest = np.concatenate([x_eq[:6], np.zeros(6)])
    motion = motion_from_state(at_rest)
    forces = leg_state(model, at_rest, preloads_m).forces_N
    k = np.array([leg.stiffness_N_m for leg in model.legs])
    return (stiffness_matrix(model.geometry, motion.p_m, motion.R, k, forces)
            + gravity_stiffness(model, motion.R))
