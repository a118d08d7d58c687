"""Quasi-static power and load model of the station, smooth in every design variable (the seeds'
cycle method made consistent), for the design NLP of :mod:`sailopt.problems.design_nlp`.

**Cycle.** In a wind bin V_j (at the sail's height) the working body swings in the wind plane
between −β_j and +β_j about the pivot P of its lowest tilt mode at rest (the seeds swing it about
the mass centre S, seed 000 §3.2, where the legs' compliance lets it fall over:
:func:`lowest_tilt_mode`). Forward stroke (−β → +β, downwind)
with the sail open at windage u_j ≤ 1, return stroke vented at u_min. The aerodynamic moment about
P is M(φ) = r_a q n A_p u (C_D(φ) cos φ − C_L(φ) sin φ) (drag at vertical arm r_a cos φ, lift at
horizontal arm r_a sin φ; r_a = mast length − z_p), C_L, C_D the smooth ring-wing coefficients on
the planform area A_p (:mod:`sailopt.physics.aero`) at incidence φ, and q = ½ρ(V ∓ v̄)² with the
APPARENT wind: v̄ = r_a·2β_jω/π is the mean sail speed of a sinusoidal swing, subtracted on the
forward stroke (q signed, ½ρ(V − v̄)|V − v̄|, smoothed) and added on the return.

**Period.** The 6×6 stiffness at rest K (:func:`rest_stiffness_matrix`: legs k JᵀJ, the
geometric stiffness of the leg forces that carry the weight, gravity) and the rigid body's mass
matrix give the lowest mode of the wind-plane pair (translation along d̂, tilt about e): its
eigenvalue λ = ω² and its pivot P, z_p above the upper centroid (:func:`lowest_tilt_mode`). A
tilt about P moves the legs by g_i = ∂L_i/∂φ = (J t)_i with the unit tilt twist
t = [e × (−z_p ẑ); e], e = −(cos α, sin α, 0); I_P = I_S + m (L_cm − z_p)², K_φ = λ I_P (which
is k Σ g_i² − m g (L_cm − z_p) plus the geometric terms), T = 2π/ω. The design NLP requires
λ ≥ ω_min² (the rest pose is stable with a margin) and positive vertical and yaw stiffness.

**Work and power.** Cycle work of the wind W_a = ∫M_open dφ − ∫M_vent dφ (6-point Gauss–Legendre
in φ/β); friction F_c per leg dissipates W_f = 4 β F_c Σ|g_i|; the PTO (damping c per leg, c_φ =
c Σ g_i²) takes c_φ ⟨φ̇²⟩T = c_φ β² ω π. A steady cycle needs c_φ β²ωπ ≤ W_a − W_f (the surplus is
trimmed by the windage, which enters W_a linearly: :func:`trimmed_windage`), and delivers
P_j = η_gen c_φ β² ω²/2 ≤ η_gen (W_a − W_f)/T. Because the forward stroke's mean force is
≤ C_D ½ρ nA_p (V − v̄)², P_j ≤ ½·C_D ½ρ nA_p (V − v̄)² v̄ ≤ ½·(4/27) C_D ½ρ nA_p V³ — half the
drag-device bound (physics.md) by construction; P_j is still capped by a smooth minimum with that
bound so no figure can break it.

**Preload.** Per bin a preload pattern l_c,i = s_j g_i/|g| shifts the springs' neutral tilt to
−s_j/|g|; the NLP sets s_j = |g| M̄_j/K_φ so the swing is centred at φ = 0 against the mean moment
M̄_j = ¼ Σ w_k (M_open + M_vent)(φ_k). Spring deflection ≤ |g_i|(β_j + s_j/|g|), leg force
swing k|g_i|(β_j + s_j/|g|) + c|g_i| β_j ω.

ASSUMPTION (also stated in the README's design section): the springs take the tilt only —
the swing and the mean wind moment, through the centring preload. The weight and the mean
thrust through S are carried by a constant-force support in each leg (a gas strut or weight
compensation), so they count in the leg force (F_qs) but not against the spring stroke. Without
that support a spring of stiffness k would be compressed by F/k before any swing: at the
shipped optimum (k = 1000 N/m, ≈ 400 kg moving) the weight alone takes ≈ 0.7 m. Charging the
static envelope to the springs instead makes them stiff enough that the period falls below what
the windage actuator can follow, and the optimiser finds no swing at all (measured: zero AEP for
spring strokes of 0.3, 1 and 2 m).

Platform kinematics here take the octahedral platform's sides a, b (m) as numbers OR symbols
(:mod:`sailopt.physics.platform` needs numeric node arrays); they mirror
``platform.leg_lengths_m``/``jacobian``/``tilt_pose`` exactly (checked in the tests).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from sailopt import backend as bk
from sailopt.physics import sail as sailmod
from sailopt.physics.aero import FLAT_PLATE_NORMAL_DRAG, helmbold_lift_slope_per_rad
from sailopt.physics.body import GRAVITY_M_S2
from sailopt.physics.limits import drag_device_power_coefficient_max
from sailopt.physics.platform import DEFAULT_HOME_YAW_RAD, DEFAULT_LEGS
from sailopt.physics.rotations import rot_z, skew

GAUSS_NODES, GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(6)
_SPEED_EPS_M_S = 1e-3  # smoothing of |V − v̄| (m/s): the signed dynamic pressure stays C^∞
_LOWER_UNIT = np.vstack([np.cos(np.radians([120.0, 0.0, 240.0])),
                         np.sin(np.radians([120.0, 0.0, 240.0])), np.zeros(3)]) / math.sqrt(3.0)
_UPPER_UNIT = np.vstack([np.cos(np.radians([240.0, 0.0, 120.0])),
                         np.sin(np.radians([240.0, 0.0, 120.0])), np.zeros(3)]) / math.sqrt(3.0)


@dataclass(frozen=True)
class ModelConstants:
    """Numbers of the model that are not design variables (SI). Aerodynamics as
    :class:`~sailopt.physics.aero.RingWingAero` (its aspect ratio and stall angle come from the
    design's D, d, h); masses: sail shell kg per m² of wetted area, mast kg per m, upper platform
    kg; ``vented_windage`` u_min of the return stroke; ``friction_N`` per leg; survival: the folded
    sail keeps ``folded_area_fraction`` of the planform with drag coefficient
    ``folded_drag_coefficient``; shear power law (exponent, reference height m); cost weights per
    m² of planform, per kg of moving mass and per kJ of leg rating × stroke (cost units)."""

    crest_position: float = 0.3
    zero_lift_drag_coefficient: float = 0.05
    oswald_efficiency: float = 0.8
    stall_width_rad: float = 0.02
    post_stall_lift_fraction: float = 0.4
    post_stall_base_drag_coefficient: float = 0.1
    normal_drag_coefficient: float = FLAT_PLATE_NORMAL_DRAG
    sail_areal_mass_kg_m2: float = 1.5
    mast_linear_mass_kg_m: float = 8.0
    platform_mass_kg: float = 40.0
    vented_windage: float = 0.1
    generator_efficiency: float = 0.9
    friction_N: float = 5.0
    folded_area_fraction: float = 0.1
    folded_drag_coefficient: float = 1.2
    shear_exponent: float = 1.0 / 7.0
    shear_reference_height_m: float = 10.0
    home_yaw_rad: float = DEFAULT_HOME_YAW_RAD
    cost_per_area_m2: float = 20.0
    cost_per_mass_kg: float = 5.0
    cost_per_leg_kJ: float = 1.0

    def __post_init__(self):
        for name, value in self.__dict__.items():
            if not (isinstance(value, int | float) and math.isfinite(value)):
                raise ValueError(f"ModelConstants.{name} must be a finite number, got {value!r}")
            if name != "home_yaw_rad" and value < 0:
                raise ValueError(f"ModelConstants.{name} must be >= 0, got {value!r}")
        if not 0.0 <= self.vented_windage <= 1.0:
            raise ValueError(f"vented_windage must lie in [0, 1], got {self.vented_windage!r}")
        if not 0.0 < self.crest_position < 1.0:
            raise ValueError(f"crest_position must lie in (0, 1), got {self.crest_position!r}")


# --- sail -----------------------------------------------------------------------------------


def breakdown_angle_rad(D_m, d_m, h_m, crest_position):
    """β_M of the torus profile (seed 001 §3) from D, d, h (m); see sail.breakdown_angle_rad."""
    return sailmod.breakdown_angle_rad(h_m, 0.5 * d_m,
                                       sailmod.crest_offset_m(D_m, d_m, crest_position))


def ring_wing_coefficients(theta_rad, aspect_ratio, stall_angle_rad, k: ModelConstants):
    """(C_L, C_D) of :class:`~sailopt.physics.aero.RingWingAero` on the planform area, with the
    aspect ratio and stall angle allowed to be CasADi symbols (the dataclass needs numbers)."""
    slope = helmbold_lift_slope_per_rad(aspect_ratio)
    s = (bk.sigmoid(theta_rad - stall_angle_rad, k.stall_width_rad)
         + bk.sigmoid(-theta_rad - stall_angle_rad, k.stall_width_rad))
    lift_a = slope * theta_rad
    drag_a = k.zero_lift_drag_coefficient + lift_a**2 / (math.pi * k.oswald_efficiency
                                                         * aspect_ratio)
    peak = k.post_stall_lift_fraction * slope * stall_angle_rad / bk.sin(2.0 * stall_angle_rad)
    lift_s = peak * bk.sin(2.0 * theta_rad)
    drag_s = (k.zero_lift_drag_coefficient + k.post_stall_base_drag_coefficient
              + k.normal_drag_coefficient * bk.sin(theta_rad) ** 2)
    return (1.0 - s) * lift_a + s * lift_s, (1.0 - s) * drag_a + s * drag_s


def mass_properties(n_sails, D_m, d_m, h_m, mast_length_m, k: ModelConstants):
    """(moving mass kg, mass-centre height L_cm m above the upper centroid, inertia I_S kg·m²
    about the horizontal axis through the mass centre). Sails (thin shells, own I = m R_c²/2 about
    a diameter) stacked at the mast top, mast a uniform rod, upper platform a point at 0."""
    m_sail = k.sail_areal_mass_kg_m2 * sailmod.wetted_area_m2(D_m, d_m, h_m)
    r_c = sailmod.mean_radius_m(D_m, d_m)
    m_mast = k.mast_linear_mass_kg_m * mast_length_m
    m = n_sails * m_sail + m_mast + k.platform_mass_kg
    l_cm = (n_sails * m_sail * mast_length_m + 0.5 * m_mast * mast_length_m) / m
    inertia = (n_sails * m_sail * ((mast_length_m - l_cm) ** 2 + 0.5 * r_c**2)
               + m_mast * (mast_length_m**2 / 12.0 + (0.5 * mast_length_m - l_cm) ** 2)
               + k.platform_mass_kg * l_cm**2)
    return m, l_cm, inertia


# --- platform with symbolic sides -------------------------------------------------------------


def _as_column(v):
    return ca.reshape(v, 3, 1) if bk.is_symbolic(v) else ca.DM(np.asarray(v, dtype=float))


def leg_vectors_m(a_m, b_m, p_m, R, home_yaw_rad=DEFAULT_HOME_YAW_RAD):
    """(r, d): node offsets R·p_i^U and leg vectors P_i − B_i (3×6, m) of the octahedral platform
    with upper side a, lower side b (numbers or symbols), same nodes and legs as
    ``PlatformGeometry.octahedral`` (seed 000 eqs. 12–15)."""
    up = [leg[1] for leg in DEFAULT_LEGS]
    lo = [leg[0] for leg in DEFAULT_LEGS]
    upper = (rot_z(home_yaw_rad) @ _UPPER_UNIT)[:, up]
    lower = _LOWER_UNIT[:, lo]
    if bk.is_symbolic(a_m, b_m, p_m, R):
        Rm = R if bk.is_symbolic(R) else ca.DM(np.asarray(R, dtype=float))
        r = a_m * ca.mtimes(Rm, ca.DM(upper))
        return r, r + ca.repmat(_as_column(p_m), 1, 6) - b_m * ca.DM(lower)
    r = float(a_m) * (np.asarray(R) @ upper)
    return r, r + np.asarray(p_m, dtype=float)[:, None] - float(b_m) * lower


def jacobian_and_lengths(a_m, b_m, p_m, R, home_yaw_rad=DEFAULT_HOME_YAW_RAD):
    """(J 6×6, L (6) m): rows [u_iᵀ, (r_i × u_i)ᵀ] as ``platform.jacobian`` (seed 000 eq. 18)."""
    r, d = leg_vectors_m(a_m, b_m, p_m, R, home_yaw_rad)
    if bk.is_symbolic(r, d):
        L = ca.sqrt(ca.sum1(d * d)).T
        u = d / ca.repmat(L.T, 3, 1)
        return ca.vertcat(u, ca.cross(r, u)).T, L
    L = np.linalg.norm(d, axis=0)
    u = d / L[None, :]
    return np.vstack([u, np.cross(r, u, axis=0)]).T, L


def tilt_position_m(height_m, pivot_height_m, R):
    """Upper-centroid position after a tilt R about the pivot S = (0, 0, H + z_S):
    p = S − z_S R ẑ (m), as ``platform.tilt_pose``."""
    R = np.asarray(R, dtype=float)
    if bk.is_symbolic(height_m, pivot_height_m):
        return ca.vertcat(0.0, 0.0, height_m + pivot_height_m) - pivot_height_m * ca.DM(R[:, 2])
    return np.array([0.0, 0.0, height_m + pivot_height_m]) - pivot_height_m * R[:, 2]


def tilt_axis(alpha_rad: float) -> np.ndarray:
    """Unit axis e of a downwind tilt in the wind plane of α: −(cos α, sin α, 0)."""
    return -np.array([math.cos(alpha_rad), math.sin(alpha_rad), 0.0])


def symmetric_wind_direction_rad(alpha_rad: float) -> float:
    """The wind direction in [π/6, π/2] that the octahedral platform's symmetry (home yaw π/3:
    rotations by 2π/3 and mirror lines at π/6 + kπ/3, the dihedral group D3) maps α (rad) to.
    A tilt of ±φ toward α with the wind from α then gives the same six leg lengths and forces,
    permuted among the legs, as at the returned direction: a constraint on every leg at α holds
    if and only if it holds at the representative."""
    a = math.fmod(float(alpha_rad), 2.0 * math.pi / 3.0)
    if a < 0.0:
        a += 2.0 * math.pi / 3.0
    if a < math.pi / 6.0:
        a = math.pi / 3.0 - a
    elif a > math.pi / 2.0:
        a = math.pi - a
    return a


def tilt_leg_rates(J, pivot_height_m, alpha_rad: float):
    """g = ∂L/∂φ (6, m/rad) at the pose of J for a tilt about S z_S above the upper centroid:
    J·[e × (−z_S ẑ); e]."""
    e = tilt_axis(alpha_rad)
    v = np.cross(e, [0.0, 0.0, -1.0])
    if bk.is_symbolic(J, pivot_height_m):
        twist = ca.vertcat(pivot_height_m * ca.DM(v), ca.DM(e))
        return ca.mtimes(J, twist)
    return np.asarray(J) @ np.concatenate([pivot_height_m * v, e])


def homogenized_condition_proxy(J, characteristic_length_m):
    """κ_F = ‖J_h‖_F ‖J_h⁻¹‖_F of J_h = [J_v, J_ω/L_c] (-): smooth and ≥ κ₂ = σ_max/σ_min, so
    κ_F ≤ κ_max guarantees κ₂ ≤ κ_max (Gosselin & Angeles 1991 for J_h)."""
    if bk.is_symbolic(J, characteristic_length_m):
        Jh = ca.horzcat(J[:, :3], J[:, 3:] / characteristic_length_m)
        inv = ca.inv(Jh)
        return ca.sqrt(ca.sumsqr(Jh) * ca.sumsqr(inv))
    Jh = np.hstack([J[:, :3], J[:, 3:] / characteristic_length_m])
    return float(np.linalg.norm(Jh) * np.linalg.norm(np.linalg.inv(Jh)))


def leg_forces_N(J, wrench):
    """Compression-positive leg forces solving Jᵀ f = −w (seed 000 eq. 18), symbolic or numeric."""
    if bk.is_symbolic(J, wrench):
        return ca.solve(J.T if bk.is_symbolic(J) else ca.DM(J).T, -wrench)
    return np.linalg.solve(np.asarray(J).T, -np.asarray(wrench, dtype=float))


def wind_at_height_m_s(v_ref_m_s, z_m, k: ModelConstants):
    """Hellman power law v(z) = v_ref (z/z_ref)^a (m/s)."""
    return v_ref_m_s * (z_m / k.shear_reference_height_m) ** k.shear_exponent


# --- the cycle --------------------------------------------------------------------------------


def moment_shape(phi_rad, aspect_ratio, stall_angle_rad, k: ModelConstants):
    """C_D cos φ − C_L sin φ (-) at incidence φ: the tilt moment per r_a q A."""
    c_lift, c_drag = ring_wing_coefficients(phi_rad, aspect_ratio, stall_angle_rad, k)
    return c_drag * bk.cos(phi_rad) - c_lift * bk.sin(phi_rad)


def stroke_moment_Nm(phi_rad, q_Pa, area_m2, arm_m, aspect_ratio, stall_angle_rad,
                     k: ModelConstants):
    """Aerodynamic moment about S in the tilt sense at tilt φ (N·m):
    r_a q A (C_D cos φ − C_L sin φ) at incidence φ; ``area_m2`` already includes the windage."""
    return arm_m * q_Pa * area_m2 * moment_shape(phi_rad, aspect_ratio, stall_angle_rad, k)


@dataclass(frozen=True)
class CycleResult:
    """One bin's cycle: works (J per cycle), mean moment (N·m), mean sail speed (m/s), raw and
    capped electrical power (W), the drag-device bound (W) and the drag coefficient it uses."""

    work_open_J: object
    work_vented_J: object
    work_friction_J: object
    work_pto_J: object
    mean_moment_Nm: object
    mean_sail_speed_m_s: object
    power_raw_W: object
    power_W: object
    drag_bound_W: object
    drag_coefficient_max: object


def cycle(v_sail_m_s, beta_rad, windage, rho_kg_m3, area_m2, arm_m, omega_rad_s, c_phi_Nms_rad,
          friction_per_rad_N_m, aspect_ratio, stall_angle_rad, k: ModelConstants) -> CycleResult:
    """The quasi-static cycle of one wind bin (module docstring): wind at the sail v (m/s),
    amplitude β (rad), windage u, density ρ, total planform area nA_p (m²), arm r_a (m),
    ω (rad/s), PTO tilt damping c_φ (N·m·s/rad), friction work per radian of amplitude
    4 F_c Σ|g_i| (N·m... J/rad)."""
    vbar = arm_m * 2.0 * beta_rad * omega_rad_s / math.pi
    # signed: a sail outrunning the wind meets a head wind that pushes it back
    relative = v_sail_m_s - vbar
    q_open = 0.5 * rho_kg_m3 * relative * bk.sqrt(relative**2 + _SPEED_EPS_M_S**2)
    q_vent = 0.5 * rho_kg_m3 * (v_sail_m_s + vbar) ** 2
    # both strokes sweep the same incidences φ = β x_k: the moment shape is common to them,
    # so its Gauss–Legendre sum is formed once
    shape = 0.0
    for x, w in zip(GAUSS_NODES, GAUSS_WEIGHTS, strict=True):
        shape = shape + float(w) * moment_shape(beta_rad * float(x), aspect_ratio,
                                                stall_angle_rad, k)
    mo = arm_m * q_open * windage * area_m2 * shape
    mv = arm_m * q_vent * k.vented_windage * area_m2 * shape
    m_sum = mo + mv
    w_open, w_vent = beta_rad * mo, beta_rad * mv
    w_fric = friction_per_rad_N_m * beta_rad
    w_pto = c_phi_Nms_rad * beta_rad**2 * omega_rad_s * math.pi
    p_raw = k.generator_efficiency * 0.5 * c_phi_Nms_rad * beta_rad**2 * omega_rad_s**2
    cd_max = ring_wing_coefficients(beta_rad, aspect_ratio, stall_angle_rad, k)[1]
    bound = drag_device_power_coefficient_max(cd_max) * 0.5 * rho_kg_m3 * area_m2 * v_sail_m_s**3
    power = bk.smooth_min(p_raw, bound, 1e-3 * bound)
    return CycleResult(w_open, w_vent, w_fric, w_pto, 0.25 * m_sum, vbar, p_raw, power, bound,
                       cd_max)


def trimmed_windage(result: CycleResult, windage, vented_windage) -> float:
    """Windage u* ≤ u that closes the energy balance W_pto = W_open(u*) − W_vent − W_f exactly
    (W_open is linear in u); numpy only. u_min where the bin does not swing."""
    w_open = float(result.work_open_J)
    if w_open <= 0.0:
        return float(vented_windage)
    need = float(result.work_pto_J) + float(result.work_vented_J) + float(result.work_friction_J)
    return float(np.clip(float(windage) * need / w_open, vented_windage, windage))


# --- the station at rest: 6×6 stiffness and its lowest tilt mode ------------------------------

def rest_stiffness_matrix(a_m, b_m, height_m, k_N_m, mass_kg, mass_centre_m,
                          home_yaw_rad=DEFAULT_HOME_YAW_RAD):
    """K (6×6; N/m, N/rad, N·m/rad) of the station at rest in still air about its home pose, for
    twists (upper-centroid translation m, rotation vector rad): the legs' k JᵀJ, the geometric
    stiffness of the leg forces f that carry the weight (Griffis & Duffy 1993, as
    :func:`sailopt.physics.platform.stiffness_matrix`; with Q_i = (I − u_i u_iᵀ)/L_i,
    K_geo = −Σ f [[Q_i, −Q_i[r_i]×], [[r_i]×Q_i, [u_i]×[r_i]× − [r_i]×Q_i[r_i]×]]) and gravity's
    −m g L_cm on the two tilts. The home legs of the octahedral platform are congruent, so each
    carries f = m g L₀/(6H) (compression; the constant-force supports of the design models, or
    springs pre-compressed by f/k: the same K). K positive definite ⇔ the rest pose is stable
    (Lagrange–Dirichlet). Floats or CasADi symbols; the 12-state model's linearization is the
    test oracle."""
    if abs(float(home_yaw_rad) - DEFAULT_HOME_YAW_RAD) > 1e-12:
        raise ValueError(f"home_yaw_rad must be π/3, the octahedral platform with three mirror "
                         f"planes and congruent legs, got {home_yaw_rad!r}")
    sym = bk.is_symbolic(a_m, b_m, height_m, k_N_m, mass_kg, mass_centre_m)
    cast = (lambda v: v) if sym else float
    a, b, H, kk, m, l_cm = (cast(v) for v in (a_m, b_m, height_m, k_N_m, mass_kg,
                                               mass_centre_m))
    home = ca.vertcat(0.0, 0.0, H) if bk.is_symbolic(H) else [0.0, 0.0, float(H)]
    r, d = leg_vectors_m(a, b, home, np.eye(3), home_yaw_rad)
    r, d = (v if bk.is_symbolic(v) else ca.DM(np.asarray(v, dtype=float)) for v in (r, d))
    L = ca.sqrt(ca.sum1(d * d))
    f = m * GRAVITY_M_S2 * L[0] / (6.0 * H)
    K = 0.0
    eye = ca.DM.eye(3)
    for i in range(6):
        u = d[:, i] / L[i]
        ri = r[:, i]
        row = ca.vertcat(u, ca.cross(ri, u))
        Q = (eye - ca.mtimes(u, u.T)) / L[i]
        Sr, Su = (m if bk.is_symbolic(m) else ca.DM(m) for m in (skew(ri), skew(u)))
        geo = ca.vertcat(ca.horzcat(Q, -ca.mtimes(Q, Sr)),
                         ca.horzcat(ca.mtimes(Sr, Q),
                                    ca.mtimes(Su, Sr) - ca.mtimes(ca.mtimes(Sr, Q), Sr)))
        K = K + kk * ca.mtimes(row, row.T) - f * geo
    tilt = m * GRAVITY_M_S2 * l_cm
    K[3, 3] = K[3, 3] - tilt
    K[4, 4] = K[4, 4] - tilt
    return K if sym else np.asarray(K)


@dataclass(frozen=True)
class TiltMode:
    """The lowest mode of the wind-plane pair (translation along d̂, tilt about e) at rest:
    eigenvalue λ = ω² (rad²/s², < 0 unstable), pivot height z_p (m above the upper centroid:
    the point of the mast at rest in the mode), inertia about the pivot I_p (kg·m²), tilt
    stiffness K_φ = λ I_p (N·m/rad), and the 2×2 stiffness K_yy (N/m) of pure translation."""

    eigenvalue_rad2_s2: object
    pivot_height_m: object
    inertia_kg_m2: object
    stiffness_Nm_rad: object
    translation_stiffness_N_m: object


def lowest_tilt_mode(K, mass_kg, mass_centre_m, inertia_kg_m2) -> TiltMode:
    """Lowest generalized eigenpair of (K₂, M₂) for the wind plane of α = 0 (d̂ = ŷ, e = −x̂):
    K₂ = PᵀKP, M₂ = [[m, m L_cm], [m L_cm, I_S + m L_cm²]] (the mass centre moves (ẏ + L_cm φ̇) d̂).
    On a platform with three mirror planes the pair is decoupled from the rest of K for every α
    (tested), so this is an exact mode of the 6-DOF linearization. Mode [y, φ] = [−z_p, 1]:
    z_p = (K₁₂ − λ M₁₂)/(K₁₁ − λ M₁₁); λ by the cancellation-free root 2c/(b + √(b² − 4ac))."""
    k11, k12, k22 = K[1, 1], -K[1, 3], K[3, 3]
    m11, m12 = mass_kg, mass_kg * mass_centre_m
    m22 = inertia_kg_m2 + mass_kg * mass_centre_m**2
    a = m11 * m22 - m12**2
    b = k11 * m22 + k22 * m11 - 2.0 * k12 * m12
    c = k11 * k22 - k12**2
    lam = 2.0 * c / (b + bk.sqrt(b * b - 4.0 * a * c))
    z_p = (k12 - lam * m12) / (k11 - lam * m11)
    inertia = inertia_kg_m2 + mass_kg * (mass_centre_m - z_p) ** 2
    return TiltMode(lam, z_p, inertia, lam * inertia, k11)
