"""The station reduced to its tilt mode: the quasi-static cycle, the 6×6 stiffness at rest and its
lowest tilt mode, and the planar tilt dynamics of the periodic model; smooth in every design
variable (the seeds' cycle method made consistent), on floats and CasADi symbols alike, for the
design NLP of :mod:`sailopt.problems.design` and the certificate's re-checks.

**Cycle** (:func:`harmonic_cycle`, the ``quasi_static`` power model). In a wind bin V_j (at the
sail's height) the working body swings φ = β_j sin ωt about the pivot P of its lowest tilt mode
at rest (the seeds swing it about the mass centre S, seed 000 §3.2, where the legs' compliance
lets it fall over: :func:`lowest_tilt_mode`), centred by the preload. The windage follows the
design's law (:func:`phase_locked_windage`): a sinusoid between u_min and the bin's ceiling u_j,
fully open mid-way down the downwind stroke, locked to the swing's phase, its rate
(u_j − u_min) ω/2 within the actuator's. The aerodynamic moment is the planar apparent-wind
moment :func:`aero_moment_Nm` at the instantaneous tilt, rate and windage — the sail's own speed,
the incidence it meets and any stall at every phase — integrated over 16 phase nodes (the first
harmonic of the describing-function method). Measured against the planar tilt model driven by
the same law (time integration to a settled cycle): amplitude within 1 %, power within 3 %.
(The seeds' method, and sailopt's previous cycle, took the incidence equal to the tilt, the mean
sail speed for the apparent wind and a square-wave windage; rebuilt in 3-D its designs swung
twice as far as designed.)

**Period.** The 6×6 stiffness at rest K (:func:`rest_stiffness_matrix`: legs k JᵀJ, the
geometric stiffness of the leg forces that carry the weight, gravity) and the rigid body's mass
matrix give the lowest mode of the wind-plane pair (translation along d̂, tilt about e): its
eigenvalue λ = ω² and its pivot P, z_p above the upper centroid (:func:`lowest_tilt_mode`). A
tilt about P moves the legs by g_i = ∂L_i/∂φ = (J t)_i with the unit tilt twist
t = [e × (−z_p ẑ); e], e = −(cos α, sin α, 0); I_P = I_S + m (L_cm − z_p)², K_φ = λ I_P (which
is k Σ g_i² − m g (L_cm − z_p) plus the geometric terms), T = 2π/ω. The design NLP requires
λ ≥ ω_min² (the rest pose is stable with a margin) and positive vertical and yaw stiffness.

**Work and power.** Per cycle the wind does W_a = β A(β, u_j, ω) (:class:`HarmonicCycle`),
friction F_c per leg dissipates W_f = 4 β F_c Σ|g_i|, the PTO (damping c per leg, c_φ = c Σ g_i²)
takes c_φ ⟨φ̇²⟩T = c_φ β² ω π. A steady cycle needs c_φ β²ωπ + W_f ≤ W_a (the surplus is trimmed
by the windage, which enters W_a affinely) and delivers P_j = η_gen c_φ β² ω²/2; P_j is capped
by a smooth minimum with the drag-device bound (4/27) C_D,max ½ρ nA_p V³ (physics.md) so no
figure can break it. The cycle is stable to amplitude perturbations when the deficit
c_φ βωπ + W_f/β − A grows with β; the design requires it to grow between ρβ
(``amplitude_probe``) and β by at least μ (``stability_margin``) of the PTO's own growth, so
that the amplitude is insensitive to small model errors and a perturbed swing returns
(measured: a design on the edge of the stall blend, where the wind's work grows with the
amplitude, lost 11 % of its power in 3-D); larger excursions are vented by the law's tilt
guard.

**Preload.** Per bin a preload pattern l_c,i = s_j g_i/|g| acts on the tilt mode with the
springs' own moment k Σ g_i l_c,i = k|g| s_j (the leg springs carry it, not the tilt mode's
stiffness K_φ, which gravity and the loaded legs soften); the NLP sets s_j = M̄_j/(k|g|) so the
swing is centred at φ = 0 against the mean moment M̄_j. Spring deflection ≤ |g_i|(β_j + s_j/|g|),
leg force swing k|g_i|(β_j + s_j/|g|) + c|g_i| β_j ω.

ASSUMPTION (also stated in the README's design section): the springs take the tilt only —
the swing and the mean wind moment, through the centring preload. The weight and the mean
thrust through S are carried by a constant-force support in each leg (a gas strut or weight
compensation), so they count in the leg force (F_qs) but not against the spring stroke. Without
that support a spring of stiffness k would be compressed by F/k before any swing: at the
shipped optimum (k = 1000 N/m, ≈ 400 kg moving) the weight alone takes ≈ 0.7 m. Charging the
static envelope to the springs instead makes them stiff enough that the period falls below what
the windage actuator can follow, and the optimiser finds no swing at all (measured: zero AEP for
spring strokes of 0.3, 1 and 2 m).

**Tilt dynamics (periodic model).** x = [φ, φ̇]: I_P φ̈ = M_a(φ, φ̇, u) − K_φ (φ − φ_n) − c_φ φ̇
− F_φ tanh(φ̇/ω_ε) with the apparent-wind moment M_a of :func:`aero_moment_Nm`
(:mod:`sailopt.problems.design.periodic` states the model and its assumptions).

Platform kinematics come from :mod:`sailopt.physics.platform`, whose octahedral platform takes
symbolic sides; the station's design and its tilt terms from :mod:`sailopt.physics.station`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from sailopt import backend as bk
from sailopt.physics import sail as sailmod
from sailopt.physics.aero import (
    FLAT_PLATE_NORMAL_DRAG,
    STALL_MODELS,
    FittedAeroConstants,
    FittedRingWingAero,
    RingWingAero,
)
from sailopt.physics.body import GRAVITY_M_S2
from sailopt.physics.platform import (
    DEFAULT_HOME_YAW_RAD,
    PlatformGeometry,
    node_offsets_and_leg_vectors,
)
from sailopt.physics.rotations import skew

_SPEED_EPS_M_S = 1e-3  # smoothing of |V − v̄| (m/s): the signed dynamic pressure stays C^∞


@dataclass(frozen=True)
class ModelConstants:
    """Numbers of the model that are not design variables (SI). Aerodynamics as
    :class:`~sailopt.physics.aero.RingWingAero` (its aspect ratio and stall angle come from the
    design's D, d, h); masses: sail shell kg per m² of wetted area, mast kg per m, upper platform
    kg; ``vented_windage`` u_min of the return stroke; ``friction_N`` per leg; survival: the folded
    sail keeps ``folded_area_fraction`` of the planform with drag coefficient
    ``folded_drag_coefficient``; shear power law (exponent, reference height m); cost weights per
    m² of planform, per kg of moving mass and per kJ of leg rating × stroke (cost units).

    What keeps a design true in the 3-D model (:func:`harmonic_cycle`): ``verification_margin``
    m (-), the design's amplitude and apparent incidence stay within (1 − m) of the tilt limit
    and the stall angle, and the incidence ``stall_onset_widths`` n (-) stall widths below the
    stall angle (the stall blend's onset, stall fraction ≤ σ(−n); inside the blend the drag
    rises steeply with incidence and the cycle's amplitude becomes sensitive to small model
    errors: measured −11 % of power in 3-D at 0.95 β_M); ``stability_margin`` μ (-) and
    ``amplitude_probe`` ρ (-): between ρβ
    and β the cycle's energy deficit grows by at least μ of the PTO's extra work (the cycle is
    stable to amplitude perturbations and its amplitude insensitive to small model errors);
    ``guard_width_rad`` w (rad) of the windage's tilt guard and ``phase_smoothing_rad`` ε (rad)
    of the swing's phase estimate (:func:`phase_locked_windage`)."""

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
    verification_margin: float = 0.05
    stability_margin: float = 0.5
    amplitude_probe: float = 0.95
    guard_width_rad: float = 0.0005
    stall_onset_widths: float = 1.0
    phase_smoothing_rad: float = 0.0035
    aero_model: str = "ring_wing"
    stall_model: str = "seed"
    fitted_aero: FittedAeroConstants = FittedAeroConstants()

    def __post_init__(self):
        if self.aero_model not in AERO_MODELS:
            raise ValueError(f"ModelConstants.aero_model must be one of {AERO_MODELS}, got "
                             f"{self.aero_model!r}")
        if self.stall_model not in STALL_MODELS:
            raise ValueError(f"ModelConstants.stall_model must be one of {STALL_MODELS}, got "
                             f"{self.stall_model!r}")
        if self.aero_model == "ring_wing" and self.stall_model != "seed":
            raise ValueError("ModelConstants.stall_model: the ring_wing model stalls at the "
                             "seeds' β_M ('seed'); the 'data' stall model is the fitted model's")
        if not isinstance(self.fitted_aero, FittedAeroConstants):
            raise ValueError(f"ModelConstants.fitted_aero must be FittedAeroConstants, got "
                             f"{self.fitted_aero!r}")
        for name, value in self.__dict__.items():
            if name in _NON_NUMERIC:
                continue
            if not (isinstance(value, int | float) and math.isfinite(value)):
                raise ValueError(f"ModelConstants.{name} must be a finite number, got {value!r}")
            if name != "home_yaw_rad" and value < 0:
                raise ValueError(f"ModelConstants.{name} must be >= 0, got {value!r}")
        if not 0.0 <= self.vented_windage <= 1.0:
            raise ValueError(f"vented_windage must lie in [0, 1], got {self.vented_windage!r}")
        if not 0.0 <= self.verification_margin < 0.5:
            raise ValueError(f"verification_margin must lie in [0, 0.5), got "
                             f"{self.verification_margin!r}")
        if not 0.0 <= self.stability_margin < 1.0:
            raise ValueError(f"stability_margin must lie in [0, 1), got {self.stability_margin!r}")
        if not 0.0 < self.amplitude_probe < 1.0:
            raise ValueError(f"amplitude_probe must lie in (0, 1), got {self.amplitude_probe!r}")
        if not 0.0 < self.crest_position < 1.0:
            raise ValueError(f"crest_position must lie in (0, 1), got {self.crest_position!r}")

    def ring_wing(self, aspect_ratio, stall_angle_rad) -> RingWingAero | FittedRingWingAero:
        """The sail's aerodynamic model at an aspect ratio (-) and stall angle (rad) that may be
        CasADi symbols: the one hook every design model, the certificate and the 3-D
        verification call. ``aero_model`` "ring_wing": :class:`RingWingAero` with these
        constants (the seeds' placeholders); "fitted": :class:`FittedRingWingAero` with the
        constants of :attr:`fitted_aero` (fitted to published measurements, issue 19). The
        stall angle passed is :meth:`stall_angle_rad` of the design's β_M."""
        if self.aero_model == "fitted":
            return self.fitted_aero.model(aspect_ratio, stall_angle_rad)
        return RingWingAero(aspect_ratio=aspect_ratio,
                            zero_lift_drag_coefficient=self.zero_lift_drag_coefficient,
                            oswald_efficiency=self.oswald_efficiency,
                            stall_angle_rad=stall_angle_rad, stall_width_rad=self.stall_width_rad,
                            post_stall_lift_fraction=self.post_stall_lift_fraction,
                            post_stall_base_drag_coefficient=self.post_stall_base_drag_coefficient,
                            normal_drag_coefficient=self.normal_drag_coefficient)

    def stall_angle_rad(self, breakdown_angle_rad):
        """The stall angle (rad) of the aerodynamic model for a profile of flow-breakdown angle
        β_M (rad, float or CasADi): β_M itself under the seeds' stall model ("seed"), the data
        stall model's onset :attr:`FittedAeroConstants.data_stall_angle_rad` under "data"."""
        if self.stall_model == "data":
            return self.fitted_aero.data_stall_angle_rad
        return breakdown_angle_rad

    @property
    def aero_stall_width_rad(self):
        """The stall blend's width w (rad) of the aerodynamic model in use."""
        if self.aero_model == "fitted":
            return self.fitted_aero.stall_width_rad
        return self.stall_width_rad


AERO_MODELS = ("ring_wing", "fitted")
"""Aerodynamic models of :class:`ModelConstants`: "ring_wing" (:class:`RingWingAero`, stall at
the seeds' β_M, placeholder constants; the model of the results before issue 19) and "fitted"
(:class:`FittedRingWingAero`, fitted to published measurements)."""
_NON_NUMERIC = ("aero_model", "stall_model", "fitted_aero")


# --- sail, wind and the tilt's leg rates --------------------------------------------------


def breakdown_angle_rad(D_m, d_m, h_m, crest_position):
    """β_M of the torus profile (seed 001 §3) from D, d, h (m); see sail.breakdown_angle_rad."""
    return sailmod.breakdown_angle_rad(h_m, 0.5 * d_m,
                                       sailmod.crest_offset_m(D_m, d_m, crest_position))


def tilt_axis(alpha_rad: float) -> np.ndarray:
    """Unit axis e of a downwind tilt in the wind plane of α: −(cos α, sin α, 0)."""
    return -np.array([math.cos(alpha_rad), math.sin(alpha_rad), 0.0])


def tilt_leg_rates(J, pivot_height_m, alpha_rad: float):
    """g = ∂L/∂φ (6, m/rad) at the pose of J for a tilt about S z_S above the upper centroid:
    J·[e × (−z_S ẑ); e]."""
    e = tilt_axis(alpha_rad)
    v = np.cross(e, [0.0, 0.0, -1.0])
    if bk.is_symbolic(J, pivot_height_m):
        twist = ca.vertcat(pivot_height_m * ca.DM(v), ca.DM(e))
        return ca.mtimes(J, twist)
    return np.asarray(J) @ np.concatenate([pivot_height_m * v, e])


def wind_at_height_m_s(v_ref_m_s, z_m, k: ModelConstants):
    """Hellman power law v(z) = v_ref (z/z_ref)^a (m/s)."""
    return v_ref_m_s * (z_m / k.shear_reference_height_m) ** k.shear_exponent


# --- the cycle --------------------------------------------------------------------------------


def moment_shape(phi_rad, aspect_ratio, stall_angle_rad, k: ModelConstants):
    """C_D cos φ − C_L sin φ (-) at incidence φ: the tilt moment per r_a q A."""
    c_lift, c_drag = k.ring_wing(aspect_ratio, stall_angle_rad).coefficients(phi_rad)
    return c_drag * bk.cos(phi_rad) - c_lift * bk.sin(phi_rad)


def stroke_moment_Nm(phi_rad, q_Pa, area_m2, arm_m, aspect_ratio, stall_angle_rad,
                     k: ModelConstants):
    """Aerodynamic moment about S in the tilt sense at tilt φ (N·m):
    r_a q A (C_D cos φ − C_L sin φ) at incidence φ; ``area_m2`` already includes the windage."""
    return arm_m * q_Pa * area_m2 * moment_shape(phi_rad, aspect_ratio, stall_angle_rad, k)


# --- the station at rest: 6×6 stiffness and its lowest tilt mode ------------------------------

def rest_stiffness_matrix(geometry: PlatformGeometry, k_N_m, mass_kg, mass_centre_m):
    """K (6×6; N/m, N/rad, N·m/rad) of the station at rest in still air about its home pose, for
    twists (upper-centroid translation m, rotation vector rad): the legs' k JᵀJ, the geometric
    stiffness of the leg forces f that carry the weight (Griffis & Duffy 1993, as
    :func:`sailopt.physics.platform.stiffness_matrix`; with Q_i = (I − u_i u_iᵀ)/L_i,
    K_geo = −Σ f [[Q_i, −Q_i[r_i]×], [[r_i]×Q_i, [u_i]×[r_i]× − [r_i]×Q_i[r_i]×]]) and gravity's
    −m g L_cm on the two tilts. The home legs of the octahedral platform are congruent, so each
    carries f = m g L₀/(6H) (compression; the constant-force supports of the design models, or
    springs pre-compressed by f/k: the same K). K positive definite ⇔ the rest pose is stable
    (Lagrange–Dirichlet). ``geometry`` an octahedral platform at home yaw π/3 (sides and height
    numbers or CasADi symbols), spring stiffness k (N/m), moving mass (kg), mass-centre height
    above the upper centroid (m); floats or CasADi symbols; the 12-state model's linearization
    is the test oracle."""
    home_yaw_rad = geometry.home_yaw_rad
    if home_yaw_rad is None or abs(float(home_yaw_rad) - DEFAULT_HOME_YAW_RAD) > 1e-12:
        raise ValueError(f"home_yaw_rad must be π/3, the octahedral platform with three mirror "
                         f"planes and congruent legs, got {home_yaw_rad!r}")
    H = geometry.height_m
    sym = bk.is_symbolic(H, geometry.upper_side_m, geometry.lower_side_m, k_N_m, mass_kg,
                         mass_centre_m)
    cast = (lambda v: v) if sym else float
    kk, m, l_cm = (cast(v) for v in (k_N_m, mass_kg, mass_centre_m))
    r, d = node_offsets_and_leg_vectors(geometry, geometry.home_position_m, np.eye(3))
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


# --- planar tilt dynamics (the periodic model) ----------------------------------------------

TILT_PARAMETERS = ("inertia_kg_m2", "tilt_stiffness_Nm_rad", "tilt_damping_Nms_rad",
                   "tilt_friction_Nm", "arm_m", "area_m2", "aspect_ratio", "stall_angle_rad",
                   "air_density_kg_m3", "wind_at_sail_m_s", "neutral_tilt_rad",
                   "generator_efficiency")
"""Entries of the tilt model's parameter vector (SI units as named)."""
TILT_STATE_NAMES = ("tilt_rad", "tilt_rate_rad_s")
TILT_STATE_SCALE = (0.1, 0.3)
FRICTION_RATE_RAD_S = 0.01
"""ω_ε (rad/s) of the smoothed Coulomb friction tanh(φ̇/ω_ε)."""


def _apparent_wind(phi_rad, rate_rad_s, q):
    arm, v = q[4], q[9]
    s, c = bk.sin(phi_rad), bk.cos(phi_rad)
    wx = v - arm * rate_rad_s * c
    wz = arm * rate_rad_s * s
    w_n = wx * s + wz * c
    tx, tz = wx - w_n * s, wz - w_n * c
    w_t = bk.sqrt(tx * tx + tz * tz + _SPEED_EPS_M_S**2)
    return s, c, wx, wz, w_n, w_t


def incidence_rad(phi_rad, rate_rad_s, q):
    """Incidence θ = atan2(w·n, |w_t|) (rad) of the apparent wind on the torus at (φ, φ̇)."""
    _, _, _, _, w_n, w_t = _apparent_wind(phi_rad, rate_rad_s, q)
    return bk.arctan2(w_n, w_t)


def aero_moment_Nm(phi_rad, rate_rad_s, windage, q, k: ModelConstants):
    """M_a (N·m, tilt sense) of the planar apparent-wind model (module docstring); ``q`` the
    parameter vector of :data:`TILT_PARAMETERS` (any indexable, floats or CasADi)."""
    arm, area, ar, stall, rho = (q[i] for i in range(4, 9))
    s, c, wx, wz, w_n, w_t = _apparent_wind(phi_rad, rate_rad_s, q)
    eps2 = _SPEED_EPS_M_S**2
    w2 = wx * wx + wz * wz
    incidence = bk.arctan2(w_n, w_t)
    c_lift, c_drag = k.ring_wing(ar, stall).coefficients(incidence)
    scale = 0.5 * rho * area * windage * bk.sqrt(w2 + eps2)
    fx = scale * (c_drag * wx + c_lift / w_t * (w2 * s - w_n * wx))
    fz = scale * (c_drag * wz + c_lift / w_t * (w2 * c - w_n * wz))
    return arm * (c * fx - s * fz)


def tilt_rhs(x, windage, q, k: ModelConstants):
    """[φ̇, φ̈] (rad/s, rad/s²) of the tilt model at x = [φ, φ̇]."""
    phi, rate = x[0], x[1]
    inertia, stiff, damp, fric = q[0], q[1], q[2], q[3]
    moment = (aero_moment_Nm(phi, rate, windage, q, k) - stiff * (phi - q[10]) - damp * rate
              - fric * bk.tanh(rate / FRICTION_RATE_RAD_S))
    if bk.is_symbolic(x, windage, q):
        return ca.vertcat(rate, moment / inertia)
    return np.array([float(rate), float(moment / inertia)])


def electrical_power_W(x, q):
    """η_gen c_φ φ̇² (W)."""
    return q[11] * q[2] * x[1] ** 2


# --- the design's windage law and the harmonic cycle (the quasi-static model) -----------------

HARMONIC_NODES = 16
"""Phase nodes of :func:`harmonic_cycle` (the trapezoidal rule, spectrally accurate on a
periodic integrand: against 96 nodes, the work is within 2e-4 and the peak incidence within
0.4 % up to the stall blend)."""


def swing_phase(tilt_rad, rate_rad_s, omega_rad_s, k: ModelConstants):
    """(cos θ, A) of the swing's phase θ and amplitude A (rad) estimated from the tilt φ (rad,
    about the swing's centre) and its rate φ̇ (rad/s) at the cycle's frequency ω (rad/s):
    A = √(φ² + (φ̇/ω)² + ε²), cos θ = (φ̇/ω)/A (θ = 0 mid-way down the downwind stroke). For
    φ = β sin ωt exactly A = √(β² + ε²) and cos θ = β cos ωt / A; ε (``phase_smoothing_rad``)
    keeps the estimate smooth at rest."""
    scaled_rate = rate_rad_s / omega_rad_s
    amplitude = bk.sqrt(tilt_rad * tilt_rad + scaled_rate * scaled_rate
                        + k.phase_smoothing_rad**2)
    return scaled_rate / amplitude, amplitude


def phase_locked_windage(tilt_rad, rate_rad_s, omega_rad_s, windage_max, guard_amplitude_rad,
                         k: ModelConstants, lead_rad: float = 0.0):
    """The design's windage command u (-): u_min + (u_max − u_min) g(A) (1 + cos(θ + δ))/2, a
    sinusoid locked to the swing's phase (:func:`swing_phase`), fully open mid-way down the
    downwind stroke and vented mid-way up the return, whose rate (u_max − u_min) ω/2 the
    design keeps within the actuator's; g(A) = σ((A_g − A)/w) vents the sail when the
    amplitude estimate passes the guard amplitude A_g (rad). ``lead_rad`` δ (rad) advances the
    command by the windage actuator's phase lag atan(ωτ) so that the exposed windage follows
    the sinusoid of the design (the harmonic cycle models the exposed windage, δ = 0). The
    same function drives the 3-D verification runs (:mod:`sailopt.problems.verification`) and
    the harmonic cycle, floats or CasADi symbols."""
    cos_phase, amplitude = swing_phase(tilt_rad, rate_rad_s, omega_rad_s, k)
    if lead_rad:
        cos_phase = (cos_phase * math.cos(lead_rad)
                     - tilt_rad / amplitude * math.sin(lead_rad))
    guard = bk.sigmoid(guard_amplitude_rad - amplitude, k.guard_width_rad)
    return k.vented_windage + (windage_max - k.vented_windage) * guard * 0.5 * (1.0 + cos_phase)


def rest_frequency_rad_s(q):
    """ω₀ = √(K_φ/I_P) (rad/s) of the tilt mode at rest from the parameter vector ``q``
    (:data:`TILT_PARAMETERS`): the frequency at which the design's windage law estimates the
    swing's phase, in the design models and in the 3-D runs alike."""
    return bk.sqrt(q[1] / q[0])


def closed_loop_windage(x, windage_max, guard_amplitude_rad, q, k: ModelConstants):
    """The windage (-) that :func:`phase_locked_windage` commands at the state x = [φ, φ̇]
    (rad, rad/s), its phase estimated at :func:`rest_frequency_rad_s`."""
    return phase_locked_windage(x[0], x[1], rest_frequency_rad_s(q), windage_max,
                                guard_amplitude_rad, k)


def closed_loop_tilt_rhs(x, windage_max, guard_amplitude_rad, q, k: ModelConstants):
    """[φ̇, φ̈] (rad/s, rad/s²) of the tilt model under the design's windage law
    (:func:`closed_loop_windage`, ceiling u_j ``windage_max``, tilt guard A_g
    ``guard_amplitude_rad`` in rad): the windage is a function of the state, so an orbit of
    this system is an orbit of the controlled station and its Floquet multipliers are the
    closed loop's."""
    return tilt_rhs(x, closed_loop_windage(x, windage_max, guard_amplitude_rad, q, k), q, k)


@dataclass(frozen=True)
class HarmonicCycle:
    """One bin's cycle φ = β sin τ under :func:`phase_locked_windage`: the wind's work per
    radian of amplitude A = ∮ M_a φ̇ dt / β (J/rad), the mean aerodynamic moment M̄ (N·m), the
    apparent incidence (rad) at the nodes τ ∈ (0, π/2] (its magnitude over the downwind stroke,
    where the sail is open and the incidence peaks: θ is odd in φ), and the windage at every
    node (-)."""

    work_per_rad_J: object
    mean_moment_Nm: object
    incidence_rad: tuple
    windage: tuple


def harmonic_cycle(beta_rad, windage_max, omega_rad_s, guard_amplitude_rad, q,
                   k: ModelConstants, n_nodes: int = HARMONIC_NODES) -> HarmonicCycle:
    """The first-harmonic (describing-function) cycle of the planar tilt model :func:`tilt_rhs`
    at amplitude β (rad) and frequency ω (rad/s) about a centred swing, with the design's
    windage law of ceiling ``windage_max`` and guard amplitude A_g (rad); ``q`` the tilt
    parameters (:data:`TILT_PARAMETERS`; the neutral tilt is not used: the preload centres the
    swing). The aerodynamic moment is the apparent-wind moment :func:`aero_moment_Nm` at the
    instantaneous tilt, rate and windage, so incidence, stall and the sail's own speed enter
    at every phase τ_i = 2πi/n: A = (2π/n) Σ M_i cos τ_i (from dt = dτ/ω, φ̇ = βω cos τ),
    M̄ = Σ M_i / n. The steady cycle closes c_φ β ω π + W_f/β = A (energy per cycle over β);
    it is stable to amplitude perturbations when that balance's deficit grows with β.
    Floats or CasADi symbols."""
    work, mean, incidence, windage = 0.0, 0.0, [], []
    for i in range(n_nodes):
        tau = 2.0 * math.pi * i / n_nodes
        s, c = math.sin(tau), math.cos(tau)
        phi, rate = beta_rad * s, beta_rad * omega_rad_s * c
        u = phase_locked_windage(phi, rate, omega_rad_s, windage_max, guard_amplitude_rad, k)
        moment = aero_moment_Nm(phi, rate, u, q, k)
        work = work + moment * (2.0 * math.pi * c / n_nodes)
        mean = mean + moment / n_nodes
        windage.append(u)
        # the incidence is odd in φ at a given rate (the apparent wind's normal component is,
        # its tangential magnitude is even), so over the downwind stroke |θ| is reached on
        # τ ∈ (0, π/2]: those nodes only (τ = 0 has θ = 0)
        if s > 1e-12 and c >= -1e-12:
            incidence.append(incidence_rad(phi, rate, q))
    return HarmonicCycle(work, mean, tuple(incidence), tuple(windage))
