"""The seeds' spring, stiffness and preload formulas (seed 000 §3.3, eqs. 17–20).

Conventions (shared with :mod:`sailopt.physics.legs` and :mod:`sailopt.physics.platform`):

* Δl_i (m) = L_i − L_home,i, the leg length change from home (seed 000 eq. 17), > 0 when the leg
  is longer. The spring's free length is the home length, so at zero preload the spring
  deformation is Δl_i and its energy ½ k Δl_i².
* Preload l_c (m) is measured in the same sense as Δl: the spring deformation is e = Δl + l_c
  (legs.py: f = −k (L − L_free + l_c), compression positive, so ∂f/∂l_c = −k).
* Tilt φ, β (rad) > 0 lean the mast top downwind in the wind plane Q (``tilt_pose``). A moment
  "in the tilt sense" (N·m) is positive when it drives φ up: about the axis −x', where
  x' = (cos α, sin α, 0) is normal to Q.

Eq. 19 calls M_s "the work of the external forces" and multiplies it by the angle β. The units
close only if M_s is a MOMENT (N·m) about the rotation axis: its work over the turn to β is M_s·β
(J). Energy balance at zero preload, springs undeformed at φ = 0:

    ½ k Σ Δl_i(β)² = M_s β   ⇒   k = 2 M_s β / Σ Δl_i²                       (eq. 19)

This energy balance means the body, released from rest at φ = 0, comes to rest at φ = β. It is
not the static balance the text also mentions ("elastic forces balance the external forces at
the end of the forward stroke"): for Δl ∝ φ the springs' restoring moment at β is k ΣΔl²/β =
2 M_s, twice the external moment; a static balance would give k = M_s β / Σ Δl² (half of eq. 19).

Eq. 20 prints Δl_1 where the sum index is i (a typo; we read Δl_i). Its right side is the energy
released by springs preloaded by l_ic and deformed by Δl_i: ½k(Δl + l_c)² − ½k l_c² =
k (Δl/2 + l_c) Δl, set equal to the work M_s φ1 of the return turn φ1 (β ≤ φ1 ≤ 2β):

    M_s φ1 = k Σ (Δl_i/2 + l_ic) Δl_i                                           (eq. 20)

With one common preload l_c this gives l_c = (M_s φ1 / k − ½ Σ Δl_i²) / Σ Δl_i. For a tilt of a
three-fold symmetric platform the legs on one side lengthen and those on the other shorten:
Σ Δl_i vanishes to first order in φ, so the common-preload equation is (nearly) singular and its
answer meaningless (metres of preload). sailopt then uses the per-leg form: the minimum-norm
l_c ∈ [0, l_c,max]⁶ that satisfies the scalar equation (:func:`per_leg_preload_m`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .. import backend as B
from .platform import tilt_pose
from .platform_geometry import PlatformGeometry, leg_length_changes_m

# Relative size |Σ Δl| / Σ |Δl| below which the common-preload form of eq. 20 counts as having
# no solution: l_c ∝ 1/ΣΔl is then dominated by second-order geometry, not by the physics.
COMMON_PRELOAD_SUM_TOL = 1e-2


def _finite(name: str, value) -> None:
    if B.is_symbolic(value):
        return
    arr = np.asarray(value, dtype=float)
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must be finite, got {value!r}")


def _nonnegative(name: str, value) -> None:
    if B.is_symbolic(value):
        return
    _finite(name, value)
    if np.any(np.asarray(value, dtype=float) < 0.0):
        raise ValueError(f"{name} must be >= 0, got {value!r}")


def _sign(name: str, value) -> int:
    if value not in (1, -1):
        raise ValueError(f"{name} must be +1 or -1 (the ± of seed 000 §3.3), got {value!r}")
    return int(value)


def _legs(name: str, dl_m):
    """Six per-leg values: numpy (6,) or a CasADi column, validated."""
    if B.is_symbolic(dl_m):
        if dl_m.numel() != 6:
            raise ValueError(f"{name} must have 6 entries (one per leg), got shape {dl_m.shape}")
        return dl_m
    arr = B.to_numpy(dl_m).ravel()
    if arr.shape != (6,) or not np.isfinite(arr).all():
        raise ValueError(f"{name} must be 6 finite values (m), got {dl_m!r}")
    return arr


def _sum(x):
    return B.sum1(x) if B.is_symbolic(x) else float(np.sum(x))


# --- eq. (N_n): the damper force --------------------------------------------------------------


def actuator_force_N(mass_kg, friction_N, accel_m_s2, gravity_along_leg_m_s2=0.0):
    """N_nM of seed 000 §3.3 (N): the actuator's own share of a damper force.

    "caused by the mass of the actuator and friction": m (a + g_∥) + F_fr, with F_fr signed in the
    sense of a.

    Parameters
    ----------
    mass_kg : float or SX/MX
        m, the moving mass of rod and plunger, in kg.
    friction_N : float or SX/MX
        F_fr, the guide/seal friction, in N.
    accel_m_s2 : float or SX/MX
        a, its acceleration along the leg, in m/s².
    gravity_along_leg_m_s2 : float or SX/MX, optional
        g_∥, the component of gravity along the leg in the same sense, in m/s².

    Returns
    -------
    float or SX/MX
        N_nM in N.
    """
    _nonnegative("mass_kg", mass_kg)
    for name, v in (("friction_N", friction_N), ("accel_m_s2", accel_m_s2),
                    ("gravity_along_leg_m_s2", gravity_along_leg_m_s2)):
        _finite(name, v)
    return mass_kg * (accel_m_s2 + gravity_along_leg_m_s2) + friction_N


def seed_damper_force_N(N_M_N, k_N_m, dl_D_m, l_c_m, sign_D=1, sign_c=1):
    """N_n = N_nM ± k Δl_nD ± k l_nc (N; seed 000 §3.3, n = 3…8).

    The seeds count the deformation as compression; in legs.py's compression-positive force
    f = −k (Δl + l_c) with Δl the extension, the spring part is this formula with
    Δl_D = Δl, sign_D = sign_c = −1.

    Parameters
    ----------
    N_M_N : float or SX/MX
        Actuator share N_M in N (:func:`actuator_force_N`).
    k_N_m : float or SX/MX
        Spring rate k in N/m.
    dl_D_m, l_c_m : float or SX/MX
        Spring deformation Δl_D and controlled preload l_c in m.
    sign_D, sign_c : int, optional
        The printed ± (+1 or −1).

    Returns
    -------
    float or SX/MX
        N_n in N.
    """
    sD, sc = _sign("sign_D", sign_D), _sign("sign_c", sign_c)
    _nonnegative("k_N_m", k_N_m)
    for name, v in (("N_M_N", N_M_N), ("dl_D_m", dl_D_m), ("l_c_m", l_c_m)):
        _finite(name, v)
    return N_M_N + sD * k_N_m * dl_D_m + sc * k_N_m * l_c_m


# --- eq. 19: stiffness from the energy balance ------------------------------------------------


def external_moment_Nm(drag_N, lift_N, pressure_arm_y_m, pressure_arm_z_m, tilt_rad=0.0,
                       weight_N=0.0, weight_arm_y_m=0.0, weight_arm_z_m=0.0):
    """Moment (N·m) of the sail forces and the weight about the axis of the turn, in the tilt sense.

    About the rotation axis through the centre of the turn (the mass centre S in seed 000 §3.3),
    at tilt φ = ``tilt_rad``. Planar model in Q (y' downwind, z up): drag acts downwind and lift
    upward at the centre of pressure, weight downward at the weight point; the arms are the
    points' (y', z') offsets from the centre at φ = 0, carried by the turn to
    (y cos φ + z sin φ, −y sin φ + z cos φ). Then M = z_p D − y_p L + y_w W. The weight's arm is
    zero when the turn is about S itself (the seeds' case); the wind direction α only orients Q.

    Parameters
    ----------
    drag_N, lift_N : float or SX/MX
        Drag (downwind) and lift (upward) at the centre of pressure, in N.
    pressure_arm_y_m, pressure_arm_z_m : float or SX/MX
        (y', z') offset of the centre of pressure from the centre of the turn at φ = 0, in m.
    tilt_rad : float or SX/MX, optional
        Tilt φ in rad.
    weight_N : float or SX/MX, optional
        Weight in N (downward).
    weight_arm_y_m, weight_arm_z_m : float or SX/MX, optional
        (y', z') offset of the weight point at φ = 0, in m.

    Returns
    -------
    float or SX/MX
        M in N·m.
    """
    for name, v in (("drag_N", drag_N), ("lift_N", lift_N), ("weight_N", weight_N),
                    ("pressure_arm_y_m", pressure_arm_y_m), ("pressure_arm_z_m", pressure_arm_z_m),
                    ("weight_arm_y_m", weight_arm_y_m), ("weight_arm_z_m", weight_arm_z_m),
                    ("tilt_rad", tilt_rad)):
        _finite(name, v)
    c, s = B.cos(tilt_rad), B.sin(tilt_rad)
    y_p = pressure_arm_y_m * c + pressure_arm_z_m * s
    z_p = -pressure_arm_y_m * s + pressure_arm_z_m * c
    y_w = weight_arm_y_m * c + weight_arm_z_m * s
    return z_p * drag_N - y_p * lift_N + y_w * weight_N


def external_work_J(drag_N, lift_N, pressure_arm_y_m, pressure_arm_z_m, beta_rad,
                    weight_N=0.0, weight_arm_y_m=0.0, weight_arm_z_m=0.0):
    """Work (J) of constant sail forces and weight over the turn 0 → β (rad).

    ∫₀^β :func:`external_moment_Nm` dφ in closed form. The seeds' M_s of eq. 19 is the mean moment
    work/β (N·m); it equals the moment itself when the arms do not turn (β → 0).

    Parameters
    ----------
    drag_N, lift_N : float or SX/MX
        Drag (downwind) and lift (upward) at the centre of pressure, in N.
    pressure_arm_y_m, pressure_arm_z_m : float or SX/MX
        (y', z') offset of the centre of pressure from the centre of the turn at φ = 0, in m.
    beta_rad : float or SX/MX
        The turn β in rad.
    weight_N : float or SX/MX, optional
        Weight in N (downward).
    weight_arm_y_m, weight_arm_z_m : float or SX/MX, optional
        (y', z') offset of the weight point at φ = 0, in m.

    Returns
    -------
    float or SX/MX
        The work in J.
    """
    _finite("beta_rad", beta_rad)
    sb, one_minus_cb = B.sin(beta_rad), 1.0 - B.cos(beta_rad)
    int_z = -pressure_arm_y_m * one_minus_cb + pressure_arm_z_m * sb
    int_y = pressure_arm_y_m * sb + pressure_arm_z_m * one_minus_cb
    int_yw = weight_arm_y_m * sb + weight_arm_z_m * one_minus_cb
    for name, v in (("drag_N", drag_N), ("lift_N", lift_N), ("weight_N", weight_N)):
        _finite(name, v)
    return drag_N * int_z - lift_N * int_y + weight_N * int_yw


def tilt_leg_changes_m(geom: PlatformGeometry, alpha_rad, tilt_rad, pivot_height_m):
    """Δl_i (6, m) when the working body turns by ``tilt_rad`` in the wind plane of α.

    About its mass centre ``pivot_height_m`` (m) above the upper centroid: the inverse kinematics
    of seed 000 eqs. 15–17 at :func:`~sailopt.physics.platform.tilt_pose`.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    alpha_rad, tilt_rad : float or SX/MX
        Wind direction α and turn in rad.
    pivot_height_m : float or SX/MX
        Height of the mass centre above the upper centroid in m.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        Δl (6) in m.
    """
    return leg_length_changes_m(geom, *tilt_pose(geom, alpha_rad, tilt_rad, pivot_height_m))


def spring_energy_J(k_N_m, dl_m, l_c_m=0.0):
    """Energy (J) the six springs release between deformation Δl + l_c and the preload l_c.

    k Σ (Δl_i/2 + l_ic) Δl_i (the right side of seed 000 eq. 20; ½ k Σ Δl_i² at l_c = 0, the
    left side of the energy balance behind eq. 19).

    Parameters
    ----------
    k_N_m : float, array_like or SX/MX
        Spring rate k in N/m (scalar or per leg).
    dl_m : array_like or SX/MX
        The six leg length changes Δl_i in m.
    l_c_m : float, array_like or SX/MX, optional
        Preload l_c in m (scalar or per leg).

    Returns
    -------
    float or SX/MX
        The energy in J.
    """
    dl = _legs("dl_m", dl_m)
    _nonnegative("k_N_m", k_N_m)
    _finite("l_c_m", l_c_m)
    return _sum(k_N_m * (0.5 * dl + l_c_m) * dl)


def seed_stiffness_N_m(M_s_Nm, beta_rad, dl_m):
    """Spring rate k = 2 M_s β / Σ Δl_i² (N/m; seed 000 eq. 19).

    From the energy balance ½ k Σ Δl_i² = M_s β. Numeric input needs M_s β > 0 and Σ Δl² > 0.

    Parameters
    ----------
    M_s_Nm : float or SX/MX
        The external MOMENT about the turn axis in the tilt sense, in N·m (the seeds' "work" only
        closes in units as a moment).
    beta_rad : float or SX/MX
        The turn β in rad.
    dl_m : array_like or SX/MX
        The six leg length changes at β in m.

    Returns
    -------
    float or SX/MX
        k in N/m.
    """
    dl = _legs("dl_m", dl_m)
    _finite("M_s_Nm", M_s_Nm)
    _finite("beta_rad", beta_rad)
    sum_sq = _sum(dl * dl)
    if not B.is_symbolic(M_s_Nm, beta_rad, dl):
        if not float(M_s_Nm) * float(beta_rad) > 0.0:
            raise ValueError(
                f"M_s_Nm·beta_rad must be > 0 (the external moment must do positive work over the "
                f"turn), got M_s_Nm={M_s_Nm!r}, beta_rad={beta_rad!r}")
        if not sum_sq > 0.0:
            raise ValueError(f"dl_m must not be all zero (Σ Δl² = 0 gives no stiffness), got {dl!r}")
    return 2.0 * M_s_Nm * beta_rad / sum_sq


# --- eq. 20: preload ----------------------------------------------------------------------------


def seed_preload_m(M_s_Nm, phi_rad, k_N_m, dl_m, sum_rel_tol=1e-6):
    """Common preload l_c (m) of all six legs from seed 000 eq. 20 (Δl_1 read as Δl_i).

    M_s φ1 = k Σ (Δl_i/2 + l_c) Δl_i  ⇒  l_c = (M_s φ1 / k − ½ Σ Δl_i²) / Σ Δl_i.
    Numeric input with |Σ Δl| ≤ ``sum_rel_tol``·Σ|Δl| raises ValueError: the equation then has no
    solution (see the module docstring; use :func:`per_leg_preload_m`).

    Parameters
    ----------
    M_s_Nm : float or SX/MX
        M_s in N·m, in the tilt sense.
    phi_rad : float or SX/MX
        φ1, the return turn, in rad.
    k_N_m : float or SX/MX
        One common rate k in N/m.
    dl_m : array_like or SX/MX
        The six leg length changes Δl_i in m.
    sum_rel_tol : float, optional
        The relative tolerance on Σ Δl (dimensionless).

    Returns
    -------
    float or SX/MX
        l_c in m.
    """
    dl = _legs("dl_m", dl_m)
    for name, v in (("M_s_Nm", M_s_Nm), ("phi_rad", phi_rad)):
        _finite(name, v)
    if not B.is_symbolic(k_N_m) and not (np.ndim(k_N_m) == 0 and float(k_N_m) > 0.0):
        raise ValueError(f"k_N_m must be one common spring rate > 0 N/m, got {k_N_m!r}")
    total = _sum(dl)
    if not B.is_symbolic(dl) and abs(total) <= sum_rel_tol * float(np.sum(np.abs(dl))):
        raise ValueError(
            f"dl_m sums to {total:.3g} m (≈ 0 against Σ|Δl| = {np.sum(np.abs(dl)):.3g} m): the "
            "common-preload form of eq. 20 has no solution; use per_leg_preload_m")
    return (M_s_Nm * phi_rad / k_N_m - 0.5 * _sum(dl * dl)) / total


class PerLegPreload(NamedTuple):
    """Result of :func:`per_leg_preload_m`.

    Parameters
    ----------
    l_c_m : numpy.ndarray
        The preloads (6) in m.
    feasible : bool
        Whether the box can meet eq. 20.
    residual_J : float
        k Σ (Δl/2 + l_c) Δl − M_s φ1 in J (0 when feasible).
    """

    l_c_m: np.ndarray
    feasible: bool
    residual_J: float


def per_leg_preload_m(M_s_Nm, phi_rad, k_N_m, dl_m, l_c_max_m) -> PerLegPreload:
    """Minimum-norm per-leg preload for seed 000 eq. 20 (numpy only; exact, finite).

        min ½ ‖l_c‖²  s.t.  Σ k_i Δl_i l_ic = M_s φ1 − ½ Σ k_i Δl_i² =: c,  0 ≤ l_c ≤ l_c,max.

    KKT: l_c = clip(λ a, 0, l_max) with a = k∘Δl; g(λ) = aᵀ clip(λ a, 0, l_max) is continuous,
    non-decreasing and piecewise linear, so λ is found exactly between its breakpoints
    λ = l_max,i / a_i. If c lies outside [g(−∞), g(+∞)] no preload in the box meets eq. 20: the
    nearest end is returned with ``feasible=False``.

    Parameters
    ----------
    M_s_Nm : float
        M_s in N·m, tilt sense.
    phi_rad : float
        φ1 in rad.
    k_N_m : float or array_like
        Spring rates in N/m (scalar or 6 per-leg values).
    dl_m : array_like
        Δl (6) in m.
    l_c_max_m : float or array_like
        Largest preload in m (scalar or 6 per-leg values).

    Returns
    -------
    PerLegPreload
        l_c (m), feasibility and residual (J).
    """
    if B.is_symbolic(M_s_Nm, phi_rad, k_N_m, dl_m, l_c_max_m):
        raise ValueError("per_leg_preload_m is numpy-only (a piecewise root); got a symbol")
    dl = _legs("dl_m", dl_m)
    k = np.broadcast_to(np.asarray(k_N_m, dtype=float), (6,)).copy()
    u = np.broadcast_to(np.asarray(l_c_max_m, dtype=float), (6,)).copy()
    _finite("M_s_Nm", M_s_Nm)
    _finite("phi_rad", phi_rad)
    if not (np.isfinite(k).all() and (k > 0).all()):
        raise ValueError(f"k_N_m must be > 0 N/m (scalar or 6 values), got {k_N_m!r}")
    if not (np.isfinite(u).all() and (u >= 0).all()):
        raise ValueError(f"l_c_max_m must be finite and >= 0 m (scalar or 6 values), got {l_c_max_m!r}")
    a = k * dl
    c = float(M_s_Nm) * float(phi_rad) - 0.5 * float(np.sum(k * dl * dl))
    lc, feasible = _min_norm_on_box(a, c, u)
    residual = float(np.sum(k * (0.5 * dl + lc) * dl)) - float(M_s_Nm) * float(phi_rad)
    return PerLegPreload(lc, feasible, residual)


def _min_norm_on_box(a: np.ndarray, c: float, u: np.ndarray) -> tuple[np.ndarray, bool]:
    def g(lam: float) -> float:
        return float(a @ np.clip(lam * a, 0.0, u))

    g_hi = float(np.sum(np.where(a > 0, a * u, 0.0)))
    g_lo = float(np.sum(np.where(a < 0, a * u, 0.0)))
    scale = max(float(np.sum(np.abs(a) * u)), abs(c), 1e-300)
    if c > g_hi + 1e-12 * scale or c < g_lo - 1e-12 * scale:
        side = 1.0 if c > g_hi else -1.0
        return np.where(side * a > 0, u, 0.0), False
    side = 1.0 if c > 0 else -1.0
    # λ = side·t, t ≥ 0: only legs with side·a_i > 0 are non-zero, kinks at t = u_i/|a_i|
    live = (side * a > 0) & (u > 0)
    if c == 0.0 or not live.any():
        return np.zeros(6), True
    knots = np.sort(np.concatenate([[0.0], u[live] / np.abs(a[live])]))
    values = np.array([side * g(side * t) for t in knots])
    idx = min(max(int(np.searchsorted(values, side * c)), 1), len(knots) - 1)
    t0, t1, g0, g1 = knots[idx - 1], knots[idx], values[idx - 1], values[idx]
    t = t1 if g1 == g0 else t0 + (side * c - g0) * (t1 - t0) / (g1 - g0)
    lam = side * t
    return np.clip(lam * a, 0.0, u), True


# --- schedule per wind bin -------------------------------------------------------------------


@dataclass(frozen=True)
class PreloadSchedule:
    """Preload per wind-speed bin and wind direction (seed 000 eq. 20).

    Parameters
    ----------
    wind_speeds_m_s : numpy.ndarray
        (n_v,) in m/s.
    alpha_rad : numpy.ndarray
        (n_a,) in rad.
    dl_m : numpy.ndarray
        (n_a, 6) leg changes at the design turn β, in m.
    moment_Nm : numpy.ndarray
        (n_v, n_a) in N·m.
    common_l_c_m : numpy.ndarray
        (n_v, n_a) in m; NaN where the common form has no solution.
    common_ok : numpy.ndarray
        (n_v, n_a); solution exists and lies in [0, l_c,max].
    per_leg_l_c_m : numpy.ndarray
        (n_v, n_a, 6) in m.
    per_leg_ok : numpy.ndarray
        (n_v, n_a).
    per_leg_residual_J : numpy.ndarray
        (n_v, n_a) in J.
    """

    wind_speeds_m_s: np.ndarray
    alpha_rad: np.ndarray
    dl_m: np.ndarray
    moment_Nm: np.ndarray
    common_l_c_m: np.ndarray
    common_ok: np.ndarray
    per_leg_l_c_m: np.ndarray
    per_leg_ok: np.ndarray
    per_leg_residual_J: np.ndarray


def preload_schedule(geom: PlatformGeometry, wind_speeds_m_s, alpha_rad, moment_Nm, k_N_m: float,
                     beta_rad: float, phi_rad, pivot_height_m: float, l_c_max_m: float,
                     sum_rel_tol: float = COMMON_PRELOAD_SUM_TOL) -> PreloadSchedule:
    """l_c per wind-speed bin and direction from eq. 20 (numpy only).

    Δl_i are taken at the design turn ``beta_rad`` in the plane of each α (eq. 20 reuses the Δl_i
    of eq. 19). The common form is flagged where |ΣΔl| ≤ ``sum_rel_tol``·Σ|Δl| or its l_c leaves
    [0, ``l_c_max_m``]; the per-leg form where no l_c in the box meets eq. 20.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    wind_speeds_m_s, alpha_rad : array_like
        The bins (n_v, m/s) and directions (n_a, rad).
    moment_Nm, phi_rad : array_like
        M_s (N·m, tilt sense) and the return turn φ1 (rad), broadcast to (n_v, n_a).
    k_N_m : float
        The common spring rate in N/m.
    beta_rad : float
        The design turn β in rad.
    pivot_height_m : float
        Height of S above the upper centroid in m.
    l_c_max_m : float
        Largest preload in m.
    sum_rel_tol : float, optional
        Relative tolerance on Σ Δl (dimensionless).

    Returns
    -------
    PreloadSchedule
        The schedule.
    """
    v = np.atleast_1d(np.asarray(wind_speeds_m_s, dtype=float))
    al = np.atleast_1d(np.asarray(alpha_rad, dtype=float))
    if v.ndim != 1 or v.size == 0 or not (np.isfinite(v).all() and (v >= 0).all()):
        raise ValueError(f"wind_speeds_m_s must be a 1-D list of speeds >= 0 m/s, got {wind_speeds_m_s!r}")
    if al.ndim != 1 or al.size == 0 or not np.isfinite(al).all():
        raise ValueError(f"alpha_rad must be a 1-D list of finite angles (rad), got {alpha_rad!r}")
    shape = (v.size, al.size)
    try:
        M = np.broadcast_to(np.asarray(moment_Nm, dtype=float), shape)
        phi = np.broadcast_to(np.asarray(phi_rad, dtype=float), shape)
    except ValueError as exc:
        raise ValueError(f"moment_Nm and phi_rad must broadcast to (n_v, n_a) = {shape}") from exc
    if not (np.isfinite(M).all() and np.isfinite(phi).all()):
        raise ValueError(f"moment_Nm and phi_rad must be finite, got {moment_Nm!r}, {phi_rad!r}")
    if not (math.isfinite(k_N_m) and k_N_m > 0):
        raise ValueError(f"k_N_m must be > 0 N/m, got {k_N_m!r}")
    if not (math.isfinite(l_c_max_m) and l_c_max_m >= 0):
        raise ValueError(f"l_c_max_m must be >= 0 m, got {l_c_max_m!r}")
    dl = np.array([tilt_leg_changes_m(geom, a, beta_rad, pivot_height_m) for a in al])
    common = np.full(shape, np.nan)
    common_ok = np.zeros(shape, dtype=bool)
    per_leg = np.zeros(shape + (6,))
    per_leg_ok = np.zeros(shape, dtype=bool)
    residual = np.zeros(shape)
    for j in range(al.size):
        degenerate = abs(dl[j].sum()) <= sum_rel_tol * np.abs(dl[j]).sum()
        for i in range(v.size):
            if not degenerate:
                lc = float(seed_preload_m(M[i, j], phi[i, j], k_N_m, dl[j], sum_rel_tol))
                common[i, j] = lc
                common_ok[i, j] = 0.0 <= lc <= l_c_max_m
            res = per_leg_preload_m(M[i, j], phi[i, j], k_N_m, dl[j], l_c_max_m)
            per_leg[i, j], per_leg_ok[i, j], residual[i, j] = res
    return PreloadSchedule(v, al, dl, np.array(M), common, common_ok, per_leg, per_leg_ok, residual)
