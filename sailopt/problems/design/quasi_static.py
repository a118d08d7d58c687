"""The ``quasi_static`` power model's rows: per wind bin the harmonic cycle of the planar tilt
model (:func:`sailopt.physics.tilt.harmonic_cycle`) under the design's phase-locked windage law,
with its amplitude β_j, windage ceiling u_j and preload s_j.

What makes a bin's figures hold in the consistent 3-D model (issue 15; measured against the
planar tilt model and the 12-state model in ``sailopt verify``):

- the wind's work is the apparent-wind moment integrated over the phase of the swing, so the
  sail's own speed, the incidence it sees and any stall enter at every phase;
- the windage follows the law the 3-D runs apply (:func:`~sailopt.physics.tilt.phase_locked_windage`),
  whose rate stays within the actuator's;
- the amplitude stays 4m below the tilt limit (room for the swing's excursions in turbulence;
  the law's tilt guard at 3.5m vents a swing that a gust pushes further), the apparent incidence
  m below the stall angle,
  and the incidence stays below the stall blend's onset (n stall widths below the stall angle);
- the cycle is stable to amplitude perturbations with a margin: between ρβ and β the energy
  balance's deficit grows by at least μ of the PTO's own growth, so that the amplitude is
  insensitive to small model errors and a perturbed swing returns (larger excursions are
  vented by the law's tilt guard);
- the preload centres the swing with the springs' own moment k|g|s (the legs' stiffness, not
  the tilt mode's, carries a preload pattern).
"""

from __future__ import annotations

import math

import casadi as ca

from sailopt import backend as bk
from sailopt.physics import tilt
from sailopt.physics.limits import drag_device_power_coefficient_max
from sailopt.physics.station import Design, TiltTerms

from .layout import VariableLayout
from .rows import FORCE_ROW_N, WORK_ROW_J, Rows
from .spec import DesignSpec, Site

OUTPUTS = ("power_W", "power_raw_W", "drag_bound_W", "drag_coefficient_max", "work_wind_J",
           "work_friction_J", "work_pto_J", "mean_moment_Nm", "mean_sail_speed_m_s",
           "incidence_max_rad", "stability_growth_J", "preload_target_m", "leg_force_swing_N",
           "spring_deflection_m")
"""The per-bin outputs of the quasi-static model."""
ENERGY_ROW = "PTO + friction work within wind work"
"""The name (after the bin's tag) of a bin's energy balance."""
STABILITY_ROW = "cycle stable to amplitude perturbations (deficit grows with it)"
"""The name (after the bin's tag) of a bin's stability row."""


def amplitude_cap_rad(tilt_limit_rad: float, k: tilt.ModelConstants) -> float:
    """The design's largest amplitude (rad): (1 − 4m) of the tilt limit, below the guard and
    far enough below the limit for the swing's excursions in turbulence (measured in IEC NTM
    runs at 12 m/s: peaks 1.7–1.9° above the steady amplitude)."""
    return (1.0 - 4.0 * k.verification_margin) * tilt_limit_rad


def guard_amplitude_rad(tilt_limit_rad: float, k: tilt.ModelConstants) -> float:
    """A_g (rad) of the windage law's tilt guard: (1 − 3.5m) of the tilt limit, just above the
    design's largest amplitude (:func:`amplitude_cap_rad`; 8.7 guard widths at the shipped
    limit, so a steady cycle loses < 2e-4 of its windage swing, and the 3-D cycle, whose
    amplitude estimate varies a little over the cycle, not much more: at 4.4 widths a Pareto
    design at the cap lost 10 % of its power in 3-D): a swing pushed past it by a gust is
    vented (measured: with the guard at (1 − 3m) that design peaked at 9.97° in an NTM run at
    12 m/s, 1.47° above the guard)."""
    return (1.0 - 3.5 * k.verification_margin) * tilt_limit_rad


def incidence_limit_rad(stall_angle_rad, k: tilt.ModelConstants):
    """The largest apparent incidence (rad) a design cycle may meet: the smooth minimum of
    (1 − m) β_M and β_M less ``stall_onset_widths`` stall widths (below the stall blend's
    onset, the aerodynamic model's stall width), ``stall_angle_rad`` the model's stall angle
    (float or CasADi)."""
    m = k.verification_margin
    return bk.smooth_min((1.0 - m) * stall_angle_rad,
                         stall_angle_rad - k.stall_onset_widths * k.aero_stall_width_rad, 1e-4)


def quasi_static_bins(spec: DesignSpec, layout: VariableLayout, x, design: Design,
                      terms: TiltTerms, omega_rad_s, wind_at_sail_m_s: list, site: Site,
                      rows: Rows):
    """Rows and outputs of the harmonic cycle of every bin (β_j, u_j, s_j of ``x`` by name).
    Returns (power list, outputs dict of per-bin lists)."""
    k = spec.constants
    mu, probe = k.stability_margin, k.amplitude_probe
    guard = guard_amplitude_rad(spec.tilt_limit_rad, k)
    powers, outs = [], {key: [] for key in OUTPUTS}
    g_norm = terms.leg_rate_norm_m_rad
    c_phi, friction = terms.damping_Nms_rad, terms.friction_work_per_rad_J
    stall = terms.stall_angle_rad
    inc_limit = incidence_limit_rad(stall, k)
    cd_limit = k.ring_wing(terms.aspect_ratio, stall).coefficients(inc_limit)[1]
    for j, v in enumerate(spec.bin_speeds_m_s):
        beta, u, s = (layout.bin_value(x, j, n) for n in ("amplitude_rad", "windage",
                                                           "preload_m"))
        v_sail = wind_at_sail_m_s[j]
        q = terms.parameters(v_sail, 0.0, site.air_density_kg_m3, k.generator_efficiency)
        cyc = tilt.harmonic_cycle(beta, u, omega_rad_s, guard, q, k)
        w_wind = beta * cyc.work_per_rad_J
        w_fric = friction * beta
        w_pto = c_phi * beta**2 * omega_rad_s * math.pi
        p_raw = k.generator_efficiency * 0.5 * c_phi * beta**2 * omega_rad_s**2
        bound = (drag_device_power_coefficient_max(cd_limit) * 0.5 * site.air_density_kg_m3
                 * terms.area_m2 * v_sail**3)
        power = bk.smooth_min(p_raw, bound, 1e-3 * bound)
        powers.append(power)
        # the deficit (PTO + friction − wind, J/rad) at β and at the probe amplitude ρβ < β
        small = tilt.harmonic_cycle(probe * beta, u, omega_rad_s, guard, q, k, n_nodes=12)
        deficit = c_phi * beta * omega_rad_s * math.pi + friction - cyc.work_per_rad_J
        growth = deficit - (c_phi * probe * beta * omega_rad_s * math.pi + friction
                            - small.work_per_rad_J)
        G = design.leg_rate_max_m_rad
        deflection = G * (beta + s / g_norm)
        swing = design.stiffness_N_m * deflection + design.damping_N_s_m * G * beta * omega_rad_s
        target = cyc.mean_moment_Nm / (design.stiffness_N_m * g_norm)
        inc = ca.vertcat(*cyc.incidence_rad)
        tag = f"bin {v:g} m/s"
        rows.add(f"{tag}: amplitude within the tilt limit less the 3-D and turbulence margin",
                 beta - amplitude_cap_rad(spec.tilt_limit_rad, k), -ca.inf, 0.0, "rad", 0.01)
        rows.add(f"{tag}: apparent incidence below the stall onset less the 3-D margin",
                 ca.vertcat(inc - inc_limit, -inc - inc_limit), -ca.inf, 0.0, "rad", 0.01)
        rows.add(f"{tag}: {ENERGY_ROW}", w_pto + w_fric - w_wind,
                 -ca.inf, 0.0, "J", WORK_ROW_J)
        rows.add(f"{tag}: {STABILITY_ROW}",
                 beta * (mu * (1.0 - probe) * beta * c_phi * omega_rad_s * math.pi - growth),
                 -ca.inf, 0.0, "J", WORK_ROW_J)
        rows.add(f"{tag}: preload centres the swing", s - target, 0.0, 0.0, "m", 0.01)
        # the windage sinusoid between u_min and u_j once per cycle at the actuator's rate
        rows.add(f"{tag}: period long enough to open and vent the sail",
                 math.pi * (u - k.vented_windage) / site.windage_rate_max_per_s
                 - 2.0 * math.pi / omega_rad_s, -ca.inf, 0.0, "s", 1.0)
        rows.add(f"{tag}: spring deflection within stroke", deflection, -ca.inf,
                 "spring_stroke_m", "m", 0.1)
        rows.add(f"{tag}: leg force (static + swing) within design force",
                 design.leg_force_static_N + swing - design.leg_force_design_N, -ca.inf, 0.0,
                 "N", FORCE_ROW_N)
        inc_max = inc[0]
        for i in range(1, inc.numel()):
            inc_max = bk.smooth_max(inc_max, bk.smooth_abs(inc[i], 1e-6), 1e-6)
        for key, val in (("power_W", power), ("power_raw_W", p_raw), ("drag_bound_W", bound),
                         ("drag_coefficient_max", cd_limit), ("work_wind_J", w_wind),
                         ("work_friction_J", w_fric), ("work_pto_J", w_pto),
                         ("mean_moment_Nm", cyc.mean_moment_Nm),
                         ("mean_sail_speed_m_s", terms.arm_m * 2.0 * beta * omega_rad_s / math.pi),
                         ("incidence_max_rad", inc_max), ("stability_growth_J", beta * growth),
                         ("preload_target_m", target), ("leg_force_swing_N", swing),
                         ("spring_deflection_m", deflection)):
            outs[key].append(val)
    return powers, outs


def trimmed_windage(windage, windage_vented_work_J, outputs: dict, j: int,
                    vented_windage: float) -> float:
    """Windage u* ≤ u_j of bin ``j`` that closes its energy balance W_pto + W_f = W_wind(u*)
    exactly, numbers only: W_wind is affine in the ceiling u (the aerodynamic moment is linear
    in the windage and the law affine in u), so with W_v = W_wind(u_min) from a second
    evaluation u* = u_min + (u_j − u_min)(W_pto + W_f − W_v)/(W_wind(u_j) − W_v), clipped to
    [u_min, u_j]."""
    w_open = float(outputs["work_wind_J"][j])
    need = float(outputs["work_pto_J"][j]) + float(outputs["work_friction_J"][j])
    span = w_open - float(windage_vented_work_J)
    if span <= 0.0:
        return float(windage)
    frac = (need - float(windage_vented_work_J)) / span
    return float(vented_windage + (float(windage) - vented_windage) * min(max(frac, 0.0), 1.0))
