"""The ``quasi_static`` power model's rows: per wind bin the seeds' energy-balance cycle
(:func:`sailopt.physics.tilt.cycle`) with its amplitude, windage and preload."""

from __future__ import annotations

import math

import casadi as ca

from sailopt.physics import tilt
from sailopt.physics.station import Design, TiltTerms

from .layout import VariableLayout
from .rows import FORCE_ROW_N, WORK_ROW_J, Rows
from .spec import DesignSpec, Site

OUTPUTS = ("power_W", "power_raw_W", "drag_bound_W", "drag_coefficient_max", "work_open_J",
           "work_vented_J", "work_friction_J", "work_pto_J", "mean_moment_Nm",
           "mean_sail_speed_m_s", "preload_target_m", "leg_force_swing_N", "spring_deflection_m")
"""The per-bin outputs of the quasi-static model."""


def quasi_static_bins(spec: DesignSpec, layout: VariableLayout, x, design: Design,
                      terms: TiltTerms, omega_rad_s, wind_at_sail_m_s: list, site: Site,
                      rows: Rows):
    """Rows and outputs of the quasi-static cycle of every bin (β_j, u_j, s_j of ``x`` by name).
    Returns (power list, outputs dict of per-bin lists)."""
    k = spec.constants
    powers, outs = [], {key: [] for key in OUTPUTS}
    g_norm = terms.leg_rate_norm_m_rad
    for j, v in enumerate(spec.bin_speeds_m_s):
        beta, u, s = (layout.bin_value(x, j, n) for n in ("amplitude_rad", "windage",
                                                           "preload_m"))
        v_sail = wind_at_sail_m_s[j]
        cyc = tilt.cycle(v_sail, beta, u, site.air_density_kg_m3, terms.area_m2, terms.arm_m,
                         omega_rad_s, terms.damping_Nms_rad, terms.friction_work_per_rad_J,
                         terms.aspect_ratio, terms.stall_angle_rad, k)
        powers.append(cyc.power_W)
        G = design.leg_rate_max_m_rad
        deflection = G * (beta + s / g_norm)
        swing = design.stiffness_N_m * deflection + design.damping_N_s_m * G * beta * omega_rad_s
        target = g_norm * cyc.mean_moment_Nm / terms.stiffness_Nm_rad
        tag = f"bin {v:g} m/s"
        rows.add(f"{tag}: amplitude within breakdown angle", beta - terms.stall_angle_rad,
                 -ca.inf, 0.0, "rad", 0.01)
        rows.add(f"{tag}: PTO + friction work within wind work",
                 cyc.work_pto_J + cyc.work_friction_J - cyc.work_open_J + cyc.work_vented_J,
                 -ca.inf, 0.0, "J", WORK_ROW_J)
        rows.add(f"{tag}: preload centres the swing", s - target, 0.0, 0.0, "m", 0.01)
        # a sinusoidal windage swing between u_min and u_j once per cycle at the actuator's rate
        rows.add(f"{tag}: period long enough to open and vent the sail",
                 math.pi * (u - k.vented_windage) / site.windage_rate_max_per_s
                 - 2.0 * math.pi / omega_rad_s, -ca.inf, 0.0, "s", 1.0)
        rows.add(f"{tag}: spring deflection within stroke", deflection, -ca.inf,
                 "spring_stroke_m", "m", 0.1)
        rows.add(f"{tag}: leg force (static + swing) within design force",
                 design.leg_force_static_N + swing - design.leg_force_design_N, -ca.inf, 0.0,
                 "N", FORCE_ROW_N)
        for key, val in (("power_W", cyc.power_W),
                         ("power_raw_W", cyc.power_raw_W), ("drag_bound_W", cyc.drag_bound_W),
                         ("drag_coefficient_max", cyc.drag_coefficient_max),
                         ("work_open_J", cyc.work_open_J), ("work_vented_J", cyc.work_vented_J),
                         ("work_friction_J", cyc.work_friction_J),
                         ("work_pto_J", cyc.work_pto_J), ("mean_moment_Nm", cyc.mean_moment_Nm),
                         ("mean_sail_speed_m_s", cyc.mean_sail_speed_m_s),
                         ("preload_target_m", target), ("leg_force_swing_N", swing),
                         ("spring_deflection_m", deflection)):
            outs[key].append(val)
    return powers, outs


def cycle_result(outputs: dict, j: int) -> tilt.CycleResult:
    """Bin ``j``'s cycle from a numeric evaluation's outputs."""
    return tilt.CycleResult(*(outputs[key][j] for key in (
        "work_open_J", "work_vented_J", "work_friction_J", "work_pto_J", "mean_moment_Nm",
        "mean_sail_speed_m_s", "power_raw_W", "power_W", "drag_bound_W",
        "drag_coefficient_max")))
