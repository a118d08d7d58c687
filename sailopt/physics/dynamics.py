"""Consistent 6-DOF dynamics of the working body on the six-leg platform (issue "Working-body
dynamics", part 2), written once for floats/numpy and CasADi SX/MX.

Frames and signs follow :mod:`sailopt.physics.platform`: base frame at the lower centroid, Z up;
pose (p, R) with p the upper centroid and R = Rz(yaw)·Ry(pitch)·Rx(roll); wind direction α gives
the downwind unit vector d̂ = (−sin α, cos α, 0); leg forces are compression positive.

* **State** x (12): p (m), roll, pitch, yaw (rad), v_p = ṗ (m/s, base frame), ω (rad/s, base
  frame). **Controls** (7): windage u ∈ [u_min, 1] (fraction of the sail area exposed) and six
  preloads l_c (m, :mod:`sailopt.physics.legs`). **Wind** (2): speed V at the shear reference
  height (m/s) and direction α (rad).
* **Newton–Euler about the moving reference point p.** With r = R·[0, 0, L_s] the arm from p to
  the mass centre c, a_c = a_p + ω̇ × r + ω × (ω × r). Newton m a_c = F gives
  m a_p − m[r]× ω̇ = F − m ω × (ω × r). Euler about c, I_c ω̇ + ω × (I_c ω) = M_p − r × F
  (I_c = R I_c,body Rᵀ), with r × F = m r × a_c and r × (ω̇ × r) = [r]×ᵀ[r]× ω̇, gives
  m[r]× a_p + I_p ω̇ = M_p − ω × (I_p ω) with I_p = I_c + m[r]×ᵀ[r]× (the Jacobi identity turns
  m r × (ω × (ω × r)) into m ω × ([r]×ᵀ[r]× ω)). So
  [[m I, −m[r]×], [m[r]×, I_p]]·[a_p; ω̇] = [F − m ω × (ω × r); M_p − ω × (I_p ω)]
  (:func:`mass_matrix`). It is solved by block elimination: adding r × (row 1) to row 2 leaves
  I_c ω̇ = M' − r × F' (Euler about the mass centre), then a_p = F'/m + r × ω̇.
* **Attitude kinematics** (ZYX): ω = E(rpy)·[ṙoll, ṗitch, ẏaw] with
  E = [[cψ cθ, −sψ, 0], [sψ cθ, cψ, 0], [−sθ, 0, 1]] (ψ yaw, θ pitch); E is singular only at
  pitch = ±90°, far outside the working range (tilts of ≈ ±10°, seed 000 §3.1)
  (:func:`sailopt.physics.rotations.rpy_rates_rad_s`).
* **Aerodynamics** (consistent model, replacing seed 000 eq. 4 and seed 001 eqs. 3–5): site wind
  V(z) = V (z/z_ref)^a (Hellman) at the aerodynamic centre's height above ground, apparent wind
  w = V(z) d̂ − (v_p + ω × r_a), r_a = R·[0, 0, h_a]; torus axis n = R ẑ; incidence
  θ = asin(ŵ·n) = atan2(w·n, |w − (w·n) n|) (> 0 when the upwind edge is raised: a downwind lean
  φ > 0 in still air gives θ = φ); drag q S u C_D along ŵ, lift q S u C_L along the unit part of
  n normal to ŵ, q = ½ρ|w|²; u the effective windage (:func:`effective_windage`). The force acts
  at the aerodynamic centre (no pitching moment). |w| and |w − (w·n)n| are regularised as
  √(|·|² + ε²) (ε = ``speed_smoothing_m_s``) so the model is smooth in still air and where n ∥ w.

Powers and energies (:func:`sailopt.physics.energy.powers`,
:func:`sailopt.physics.energy.energies`) close the balance
d(T + V_g + V_legs)/dt = P_aero − P_PTO − P_friction + P_preload, P_preload = Σ k e l̇_c with
e = L − L_free + l_c (the work of the preload actuator).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import casadi as ca
import numpy as np

from sailopt import backend as B
from sailopt.physics.aero import AeroModel
from sailopt.physics.body import GRAVITY_M_S2, MassProperties
from sailopt.physics.inputs import checked_vector, common_kind
from sailopt.physics.legs import LegModel, leg_force_N
from sailopt.physics.platform import jacobian
from sailopt.physics.platform_geometry import PlatformGeometry, leg_lengths_m
from sailopt.physics.rotations import (
    downwind_unit_vector,
    rotation_from_rpy,
    rpy_rates_rad_s,
    skew,
)
from sailopt.physics.wind import shear_power_law

STATE_SIZE = 12
CONTROL_SIZE = 7
WIND_SIZE = 2
STATE_NAMES = ("x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad",
               "vx_m_s", "vy_m_s", "vz_m_s", "wx_rad_s", "wy_rad_s", "wz_rad_s")


def _finite(name: str, value, low=-math.inf, high=math.inf, allowed: str = "finite") -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number ({allowed}), got {value!r}") from None
    if not (math.isfinite(v) and low <= v <= high):
        raise ValueError(f"{name} must be {allowed}, got {value!r}")
    return v


@dataclass(frozen=True, eq=False)
class StationModel:
    """Everything the dynamics needs, SI units.

    Parameters
    ----------
    geometry : PlatformGeometry
        The platform.
    legs : sequence of LegModel
        Six legs ordered like ``geometry.legs``.
    mass : MassProperties
        The working body (mass centre ``com_height_m`` = L_s above the upper centroid).
    aero : AeroModel
        A model with ``coefficients(incidence_rad) → (c_lift, c_drag)`` on the area
        ``sail_area_m2``.
    sail_area_m2 : float
        The area those coefficients refer to, in m².
    aero_centre_height_m : float
        h_a in m above the upper centroid, on the mast.
    windage_min : float, optional
        u_min of the windage bounds u_min … 1 (dimensionless).
    fold_speed_m_s, folded_windage, fold_width_m_s : float, optional
        Above ``fold_speed_m_s`` (seed 001 §4: 20 m/s) the windage goes to ``folded_windage`` (-)
        over ``fold_width_m_s`` (m/s).
    shear_reference_height_m, shear_exponent : float, optional
        Shear reference height z_ref (m above ground) and Hellman exponent a (-).
    base_height_m : float, optional
        Height of the base-frame origin above ground in m.
    air_density_kg_m3 : float, optional
        ρ in kg/m³.
    speed_smoothing_m_s : float, optional
        ε of the aerodynamic regularisation in m/s.
    """

    geometry: PlatformGeometry
    legs: Sequence[LegModel]
    mass: MassProperties
    aero: AeroModel
    sail_area_m2: float
    aero_centre_height_m: float
    windage_min: float = 0.1
    fold_speed_m_s: float = 20.0
    folded_windage: float = 0.0
    fold_width_m_s: float = 0.5
    shear_reference_height_m: float = 10.0
    shear_exponent: float = 1.0 / 7.0
    base_height_m: float = 0.0
    air_density_kg_m3: float = 1.225
    speed_smoothing_m_s: float = 1e-3

    def __post_init__(self):
        if not isinstance(self.geometry, PlatformGeometry):
            raise ValueError(f"geometry must be a PlatformGeometry, got {self.geometry!r}")
        legs = tuple(self.legs)
        if len(legs) != 6 or not all(isinstance(leg, LegModel) for leg in legs):
            raise ValueError(f"legs must be 6 LegModel instances, got {self.legs!r}")
        object.__setattr__(self, "legs", legs)
        if not isinstance(self.mass, MassProperties):
            raise ValueError(f"mass must be MassProperties, got {self.mass!r}")
        _finite("mass.mass_kg", self.mass.mass_kg, 1e-300, math.inf, "finite and > 0 kg")
        inertia = np.asarray(self.mass.inertia_com_kg_m2, dtype=float)
        if inertia.shape != (3, 3) or not np.all(np.isfinite(inertia)) or np.min(
                np.linalg.eigvalsh(0.5 * (inertia + inertia.T))) <= 0.0:
            raise ValueError("mass.inertia_com_kg_m2 must be a finite symmetric positive definite "
                             f"3×3 matrix (kg·m²), got {self.mass.inertia_com_kg_m2!r}")
        if not callable(getattr(self.aero, "coefficients", None)):
            raise ValueError(f"aero must have coefficients(incidence_rad), got {self.aero!r}")
        _finite("sail_area_m2", self.sail_area_m2, 1e-300, math.inf, "finite and > 0 m²")
        _finite("aero_centre_height_m", self.aero_centre_height_m)
        _finite("windage_min", self.windage_min, 0.0, 1.0, "in [0, 1]")
        _finite("folded_windage", self.folded_windage, 0.0, 1.0, "in [0, 1]")
        for name in ("fold_speed_m_s", "fold_width_m_s", "shear_reference_height_m",
                     "air_density_kg_m3", "speed_smoothing_m_s"):
            _finite(name, getattr(self, name), 1e-300, math.inf, "finite and > 0")
        _finite("shear_exponent", self.shear_exponent, 0.0, 1.0, "in [0, 1]")
        _finite("base_height_m", self.base_height_m, 0.0, math.inf, "finite and >= 0 m")

    @property
    def inertia_inverse_body_per_kg_m2(self) -> np.ndarray:
        """I_c,body⁻¹ (1/(kg·m²)), body axes."""
        return np.linalg.inv(np.asarray(self.mass.inertia_com_kg_m2, dtype=float))


class BodyMotion(NamedTuple):
    """Pose and twist of the working body.

    Parameters
    ----------
    p_m : numpy.ndarray or casadi.SX/MX
        Upper centroid (3) in m.
    R : numpy.ndarray or casadi.SX/MX
        Rotation (3×3).
    v_m_s : numpy.ndarray or casadi.SX/MX
        Velocity of the upper centroid (3) in m/s.
    omega_rad_s : numpy.ndarray or casadi.SX/MX
        Angular velocity (3) in rad/s, base frame.
    """

    p_m: object
    R: object
    v_m_s: object
    omega_rad_s: object


class AeroLoad(NamedTuple):
    """Aerodynamic force on the working body and the flow it sees.

    Parameters
    ----------
    force_N : numpy.ndarray or casadi.SX/MX
        Force (3) in N, base frame.
    arm_m : numpy.ndarray or casadi.SX/MX
        Its point of application from p (3) in m.
    centre_velocity_m_s, apparent_wind_m_s : numpy.ndarray or casadi.SX/MX
        Velocity of the aerodynamic centre and the apparent wind (3 each) in m/s.
    incidence_rad : float or SX/MX
        Incidence in rad.
    windage : float or SX/MX
        Effective windage (-).
    """

    force_N: object
    arm_m: object
    centre_velocity_m_s: object
    apparent_wind_m_s: object
    incidence_rad: object
    windage: object


class LegState(NamedTuple):
    """Per-leg state at a pose and twist.

    Parameters
    ----------
    lengths_m, rates_m_s, forces_N : numpy.ndarray or casadi.SX/MX
        Lengths (m), rates (m/s) and compression-positive forces (N), 6 each.
    jacobian : numpy.ndarray or casadi.SX/MX
        J, the 6×6 Jacobian.
    """

    lengths_m: object
    rates_m_s: object
    forces_N: object
    jacobian: object


class Loads(NamedTuple):
    """Wrenches [F (N); M about p (N·m)] on the working body, base frame.

    Parameters
    ----------
    gravity, legs, aero, total : numpy.ndarray or casadi.SX/MX
        Gravity's, the legs', the aerodynamic wrench and their sum (6 each).
    """

    gravity: object
    legs: object
    aero: AeroModel
    total: object


# --- input handling ---------------------------------------------------------------------------


def _check_windage(model: StationModel, windage) -> None:
    if not B.is_symbolic(windage):
        _finite("windage", windage, model.windage_min, 1.0, f"in [u_min = {model.windage_min}, 1]")


def _check_wind(wind) -> None:
    if not B.is_symbolic(wind):
        _finite("wind speed V (wind[0], m/s)", wind[0], 0.0, math.inf, "finite and >= 0 m/s")


def state_vector(p_m, rpy_rad, v_m_s=(0.0, 0.0, 0.0), omega_rad_s=(0.0, 0.0, 0.0)):
    """x = [p (m); roll, pitch, yaw (rad); v_p (m/s); ω (rad/s)] (12).

    Parameters
    ----------
    p_m : array_like or SX/MX
        Upper centroid (3) in m.
    rpy_rad : array_like or SX/MX
        Roll, pitch, yaw in rad.
    v_m_s, omega_rad_s : array_like or SX/MX, optional
        Velocity (m/s) and angular velocity (rad/s), default zero.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        x (12).
    """
    return B.vertcat(checked_vector("p_m", p_m, 3), checked_vector("rpy_rad", rpy_rad, 3),
                     checked_vector("v_m_s", v_m_s, 3), checked_vector("omega_rad_s", omega_rad_s, 3))


def controls_vector(windage, preloads_m=0.0):
    """[u; l_c (6, m)]; a scalar preload applies to every leg.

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
    if not B.is_symbolic(preloads_m):
        lc = np.asarray(preloads_m, dtype=float).ravel()
        preloads_m = np.full(6, lc[0]) if lc.size == 1 else lc
    return B.vertcat(windage, checked_vector("preloads_m", preloads_m, 6))


def motion_from_state(x) -> BodyMotion:
    """(p, R, v_p, ω) of the 12-state ``x``.

    Parameters
    ----------
    x : array_like or SX/MX
        The 12-state [p (m); roll, pitch, yaw (rad); v_p (m/s); ω (rad/s)].

    Returns
    -------
    BodyMotion
        The pose and twist.
    """
    x = checked_vector("x", x, STATE_SIZE)
    return BodyMotion(x[0:3], rotation_from_rpy(x[3], x[4], x[5]), x[6:9], x[9:12])


# --- kinematics -------------------------------------------------------------------------------


def point_velocity_m_s(motion: BodyMotion, arm):
    """Velocity v_p + ω × r (m/s, base frame) of the body point at arm r from p.

    Parameters
    ----------
    motion : BodyMotion
        The body's pose and velocities.
    arm : array_like or SX/MX
        r (3) in m, base frame.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The point's velocity (3) in m/s.
    """
    return motion.v_m_s + B.cross(motion.omega_rad_s, arm)


def mass_centre_arm_m(model: StationModel, R):
    """r = R·[0, 0, L_s] (m): from the upper centroid to the mass centre.

    Parameters
    ----------
    model : StationModel
        The station.
    R : array_like or SX/MX
        Rotation of the working body (3×3).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        r (3) in m.
    """
    return model.mass.com_height_m * R[:, 2]


def aero_centre_arm_m(model: StationModel, R):
    """r_a = R·[0, 0, h_a] (m): from the upper centroid to the aerodynamic centre.

    Parameters
    ----------
    model : StationModel
        The station.
    R : array_like or SX/MX
        Rotation of the working body (3×3).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        r_a (3) in m.
    """
    return model.aero_centre_height_m * R[:, 2]


# --- aerodynamics -----------------------------------------------------------------------------


def site_wind_m_s(model: StationModel, wind_speed_m_s, height_m):
    """Wind speed (m/s) at a height by the Hellman law V (z/z_ref)^a, z above ground.

    z = base_height_m + height_m.

    Parameters
    ----------
    model : StationModel
        The station (shear and base height).
    wind_speed_m_s : float or SX/MX
        V at the shear reference height in m/s.
    height_m : float or SX/MX
        Height in the base frame in m.

    Returns
    -------
    float or SX/MX
        The speed in m/s.
    """
    return shear_power_law(wind_speed_m_s, model.base_height_m + height_m,
                           model.shear_reference_height_m, model.shear_exponent)


def effective_windage(model: StationModel, windage, wind_speed_m_s):
    """Exposed fraction of the sail area (-): u_f + (u − u_f)·(1 − σ((V − V_fold)/w)).

    The commanded u folded smoothly to u_f above V_fold (seed 001 §4), V at the reference height.

    Parameters
    ----------
    model : StationModel
        The station (fold speed, width, folded windage).
    windage : float or SX/MX
        Commanded u (-).
    wind_speed_m_s : float or SX/MX
        V in m/s.

    Returns
    -------
    float or SX/MX
        u_eff (-).
    """
    _check_windage(model, windage)
    open_fraction = 1.0 - B.sigmoid(wind_speed_m_s - model.fold_speed_m_s, model.fold_width_m_s)
    return model.folded_windage + (windage - model.folded_windage) * open_fraction


def aerodynamic_load(model: StationModel, motion: BodyMotion, windage, wind) -> AeroLoad:
    """Aerodynamic force of the consistent model (module docstring).

    F = ½ρ S u_eff |w| (C_D w + C_L l/|w_t|) with l = |w|² n − (w·n) w (= |w|² times the lift
    direction's unregularised length) and w_t = w − (w·n) n.

    Parameters
    ----------
    model : StationModel
        The station.
    motion : BodyMotion
        Pose and twist.
    windage : float or SX/MX
        u (-).
    wind : array_like or SX/MX
        [V (m/s) at the shear reference height, α (rad)].

    Returns
    -------
    AeroLoad
        Force (N), arm (m), velocities (m/s), incidence (rad) and effective windage.
    """
    wind = checked_vector("wind", wind, WIND_SIZE)
    _check_wind(wind)
    p, R, v, omega = motion
    d = downwind_unit_vector(wind[1])
    n = R[:, 2]
    arm = aero_centre_arm_m(model, R)
    centre_velocity = point_velocity_m_s(motion, arm)
    w = site_wind_m_s(model, wind[0], p[2] + arm[2]) * d - centre_velocity
    eps2 = model.speed_smoothing_m_s**2
    w_n = B.dot(w, n)
    w_t = w - w_n * n
    w_norm = B.sqrt(B.dot(w, w) + eps2)
    w_t_norm = B.sqrt(B.dot(w_t, w_t) + eps2)
    incidence = B.arctan2(w_n, w_t_norm)
    c_lift, c_drag = model.aero.coefficients(incidence)
    u = effective_windage(model, windage, wind[0])
    lift_vector = B.dot(w, w) * n - w_n * w
    force = (0.5 * model.air_density_kg_m3 * model.sail_area_m2 * u * w_norm
             * (c_drag * w + (c_lift / w_t_norm) * lift_vector))
    return AeroLoad(force, arm, centre_velocity, w, incidence, u)


# --- legs, loads, accelerations ---------------------------------------------------------------


def leg_state_from_motion(model: StationModel, motion: BodyMotion, preloads) -> LegState:
    """:func:`leg_state` from a :class:`BodyMotion`, without the argument checks.

    Parameters
    ----------
    model : StationModel
        The station.
    motion : BodyMotion
        The body's pose and velocities.
    preloads : array_like or SX/MX
        The six preloads l_c in m.

    Returns
    -------
    LegState
        Lengths (m), rates (m/s), forces (N) and the Jacobian.
    """
    p, R, v, omega = motion
    L = leg_lengths_m(model.geometry, p, R)
    J = jacobian(model.geometry, p, R)
    rates = B.matmul(J, B.vertcat(v, omega))
    forces = B.vertcat(*[leg_force_N(leg, L[i], rates[i], preloads[i])
                         for i, leg in enumerate(model.legs)])
    return LegState(L, rates, forces, J)


def leg_state(model: StationModel, x, preloads_m=0.0) -> LegState:
    """Leg lengths L (m), rates L̇ = J [v_p; ω] (m/s) and forces (N) at a state.

    Forces compression positive (:func:`sailopt.physics.legs.leg_force_N`).

    Parameters
    ----------
    model : StationModel
        The station.
    x : array_like or SX/MX
        The 12-state [p (m); roll, pitch, yaw (rad); v_p (m/s); ω (rad/s)].
    preloads_m : float, array_like or SX/MX, optional
        Preloads l_c in m (a scalar or 6).

    Returns
    -------
    LegState
        Lengths, rates, forces and J.
    """
    x = checked_vector("x", x, STATE_SIZE)
    lc = controls_vector(1.0, preloads_m)[1:]
    x, lc = common_kind(x, lc)
    return leg_state_from_motion(model, motion_from_state(x), lc)


def body_loads(model: StationModel, motion: BodyMotion, controls, wind) -> Loads:
    """Gravity, leg and aerodynamic wrenches and their sum.

    Gravity at the mass centre, legs Jᵀ f (seed 000 eq. 18), each [F (N); M about p (N·m)] in the
    base frame.

    Parameters
    ----------
    model : StationModel
        The station.
    motion : BodyMotion
        Pose and twist.
    controls : array_like or SX/MX
        [u (-); l_c (6, m)]: windage and preloads.
    wind : array_like or SX/MX
        [V (m/s) at the shear reference height, α (rad)].

    Returns
    -------
    Loads
        The wrenches.
    """
    controls = checked_vector("controls", controls, CONTROL_SIZE)
    weight = model.mass.mass_kg * GRAVITY_M_S2
    r = mass_centre_arm_m(model, motion.R)
    gravity_force = np.array([0.0, 0.0, -weight]) + 0.0 * r  # 0·r: same kind as r (np/CasADi)
    gravity = B.vertcat(gravity_force, B.cross(r, gravity_force))
    legs = leg_state_from_motion(model, motion, controls[1:7])
    leg_wrench = B.matmul(legs.jacobian.T, legs.forces_N)
    aero = aerodynamic_load(model, motion, controls[0], wind)
    aero_wrench = B.vertcat(aero.force_N, B.cross(aero.arm_m, aero.force_N))
    return Loads(gravity, leg_wrench, aero_wrench, gravity + leg_wrench + aero_wrench)


def world_inertia_kg_m2(model: StationModel, R):
    """I_c = R I_c,body Rᵀ (kg·m²): the inertia about the mass centre in base axes.

    Parameters
    ----------
    model : StationModel
        The station.
    R : array_like or SX/MX
        Rotation of the working body (3×3).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        I_c (3×3) in kg·m².
    """
    return B.matmul(B.matmul(R, np.asarray(model.mass.inertia_com_kg_m2, dtype=float)), R.T)


def mass_matrix(model: StationModel, R):
    """Generalised mass (6×6) for the velocities [v_p; ω]: [[m I, −m[r]×], [m[r]×, I_p]].

    I_p = I_c + m [r]×ᵀ[r]× (kg, kg·m, kg·m²); symmetric positive definite.

    Parameters
    ----------
    model : StationModel
        The station.
    R : array_like or SX/MX
        Rotation of the working body (3×3).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The mass matrix (6×6).
    """
    m = model.mass.mass_kg
    S = skew(mass_centre_arm_m(model, R))
    Ip = world_inertia_kg_m2(model, R) + m * B.matmul(S.T, S)
    if B.is_symbolic(S, Ip):
        return ca.vertcat(ca.horzcat(m * ca.DM.eye(3), -m * S), ca.horzcat(m * S, Ip))
    return np.block([[m * np.eye(3), -m * S], [m * S, Ip]])


def accelerations(model: StationModel, motion: BodyMotion, wrench):
    """(a_p (m/s²), ω̇ (rad/s²)) under the total external wrench [F; M_p] (module docstring).

    Parameters
    ----------
    model : StationModel
        The station.
    motion : BodyMotion
        Pose and twist.
    wrench : array_like or SX/MX
        [F (N); M about p (N·m)] (6), base frame.

    Returns
    -------
    a_p : numpy.ndarray or casadi.SX/MX
        Acceleration of the upper centroid (3) in m/s².
    omega_dot : numpy.ndarray or casadi.SX/MX
        Angular acceleration (3) in rad/s².
    """
    m = model.mass.mass_kg
    R, omega = motion.R, motion.omega_rad_s
    r = mass_centre_arm_m(model, R)
    Ic = world_inertia_kg_m2(model, R)
    Ip_omega = B.matmul(Ic, omega) + m * B.cross(r, B.cross(omega, r))
    force = wrench[0:3] - m * B.cross(omega, B.cross(omega, r))
    moment = wrench[3:6] - B.cross(omega, Ip_omega)
    Ic_inv = B.matmul(B.matmul(R, model.inertia_inverse_body_per_kg_m2), R.T)
    omega_dot = B.matmul(Ic_inv, moment - B.cross(r, force))
    return force / m + B.cross(r, omega_dot), omega_dot


def state_derivative(model: StationModel, x, controls, wind):
    """ẋ = [v_p; E⁻¹ω; a_p; ω̇] (SI) for the controls and the wind.

    Parameters
    ----------
    model : StationModel
        The station.
    x : array_like or SX/MX
        The 12-state [p (m); roll, pitch, yaw (rad); v_p (m/s); ω (rad/s)].
    controls : array_like or SX/MX
        [u (-); l_c (6, m)]: windage and preloads.
    wind : array_like or SX/MX
        [V (m/s) at the shear reference height, α (rad)].

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        ẋ (12).
    """
    x, controls, wind = common_kind(checked_vector("x", x, STATE_SIZE),
                              checked_vector("controls", controls, CONTROL_SIZE),
                              checked_vector("wind", wind, WIND_SIZE))
    motion = motion_from_state(x)
    loads = body_loads(model, motion, controls, wind)
    a_p, omega_dot = accelerations(model, motion, loads.total)
    return B.vertcat(x[6:9], rpy_rates_rad_s(x[3:6], x[9:12]), a_p, omega_dot)
