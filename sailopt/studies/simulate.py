"""Study kind ``simulate``: one station in the time domain with the consistent 3-D model
(Newton–Euler on six spring-damper legs, apparent-wind aerodynamics, windage law in the loop),
reporting tilt, strokes, leg forces, the power flows, the energy balance and the physics audit."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..config.studies import SimulateStudy
from ..physics import body as bodymod
from ..physics import sail as sailmod
from ..physics import wind as windmod
from ..physics.dynamics import StationModel
from ..physics.legs import LegModel
from ..physics.limits import drag_device_power_coefficient_max
from ..problems.audit import audit_power, audit_summary, format_audit
from ..problems.simulation import (
    DecimatedRun,
    SimulationResult,
    StationSimulator,
    constant_windage_law,
    in_phase_windage_law,
    static_equilibrium,
)
from . import build
from .outcome import StudyOutcome
from .results import ResultBundle, constraint, quantity, versions


def mass_properties(study: SimulateStudy, sail: sailmod.TorusSail, aero_height_m: float):
    """Working-body mass properties from the study's geometry and materials (body.py parts)."""
    m, s = study.materials, study.sail
    with build.section("materials"):
        shell = m.sail_areal_density_kg_m2 * sail.wetted_area_m2 + m.sail_gas_density_kg_m3 * (
            sail.volume_m3)
        parts = [
            bodymod.torus_sail_part("sails", s.n_sails * shell, aero_height_m, sail.mean_radius_m,
                                    sail.radial_chord_m, sail.section_height_m),
            bodymod.tube_part("mast", study.working_body.mast_length_m, m.mast_outer_diameter_m,
                              m.mast_wall_m, m.mast_density_kg_m3),
            bodymod.triangular_plate_part("upper platform", m.platform_mass_kg, study.platform.a_m),
        ]
        if m.tip_mass_kg > 0:
            parts.append(bodymod.point_mass_part("mast-top fittings", m.tip_mass_kg,
                                                 study.working_body.mast_length_m))
        return bodymod.combine_parts(parts)


def station_model(study: SimulateStudy, base_dir: Path | None = None,
                  free_length_extra_m: float = 0.0):
    """The StationModel of a simulate (or control) study, with its sail. The legs' spring free
    length is the home leg length plus ``free_length_extra_m`` (a base preload of that size then
    keeps the home pose as the equilibrium)."""
    s, pf, lg = study.sail, study.platform, study.legs
    with build.section("sail"):
        sail = sailmod.TorusSail(s.outer_diameter_m, s.inner_diameter_m, s.section_height_m,
                                 crest_position=s.crest_position)
    geom = build.platform_geometry(pf)
    aero_h = study.working_body.aero_centre_height_m or study.working_body.mast_length_m
    aero = build.aero_model(study.aero, sail.breakdown_angle_rad, sail.aspect_ratio, base_dir)
    area = s.n_sails * (sail.planform_area_m2 if aero.reference_area_kind == "planform"
                        else sail.frontal_area_m2)
    mass = mass_properties(study, sail, aero_h)
    with build.section("legs"):
        legs = [LegModel(stiffness_N_m=lg.stiffness_N_m, free_length_m=float(L) + free_length_extra_m,
                         damping_N_s_m=lg.damping_N_s_m, generator_efficiency=lg.generator_efficiency,
                         friction_N=lg.friction_N, length_min_m=pf.leg_length_min_m,
                         length_max_m=pf.leg_length_max_m, stop_stiffness_N_m=lg.stop_stiffness_N_m,
                         stop_width_m=2e-3) for L in geom.home_leg_lengths_m]
    sh = study.site.shear
    with build.section("station"):
        model = StationModel(
            geometry=geom, legs=legs, mass=mass, aero=aero, sail_area_m2=area,
            aero_centre_height_m=aero_h, windage_min=study.control.windage_min,
            fold_speed_m_s=study.control.fold_speed_m_s,
            shear_reference_height_m=sh.reference_height_m,
            shear_exponent=sh.exponent if sh.law == "power" else
            float(windmod.hellman_exponent_from_roughness(sh.reference_height_m, sh.roughness_m)),
            air_density_kg_m3=build.air_density_kg_m3(study.site))
    return model, sail


def wind_record(study: SimulateStudy, n_steps: int, hub_height_m: float) -> np.ndarray:
    """Wind speed at the reference height at the n + 1 step times (m/s)."""
    w, dt = study.wind, study.simulation.step_s
    t = np.arange(n_steps + 1) * dt
    if w.kind == "steady":
        return np.full(t.shape, w.mean_m_s)
    if w.kind == "pulsating":
        return np.asarray(windmod.pulsating_wind(t, w.mean_m_s, w.amplitude_m_s, w.period_s))
    sigma = float(windmod.normal_turbulence_sigma1_iec61400_1(
        w.mean_m_s, windmod.turbulence_category_iref(w.turbulence_category)))
    if w.kind == "turbulent":
        length = float(windmod.kaimal_length_scale_m(hub_height_m, "u"))
        _, u = windmod.kaimal_time_series(t[-1] + dt, dt, w.mean_m_s, sigma, length, w.seed)
        return np.maximum(np.asarray(u)[: t.size], 0.0)
    cls = windmod.iec61400_2_class(study.site.iec_class)
    ve1 = float(windmod.extreme_wind_ve1_m_s(cls, hub_height_m, hub_height_m))
    tau = np.clip(t - w.gust_start_s, 0.0, None)
    return np.asarray(windmod.extreme_operating_gust(
        tau, w.mean_m_s, sigma, ve1, study.sail.outer_diameter_m,
        float(windmod.turbulence_scale_m(hub_height_m))), dtype=float)


def run_simulate(study: SimulateStudy, base_dir: Path | None = None, quiet: bool = False, **_):
    model, sail = station_model(study, base_dir)
    sim_cfg, ctl = study.simulation, study.control
    n = int(round(sim_cfg.duration_s / sim_cfg.step_s))
    hub = study.platform.height_m + model.aero_centre_height_m
    law = (in_phase_windage_law(ctl.law_width_m_s) if ctl.windage_law == "in_phase"
           else constant_windage_law(ctl.constant_windage))
    preload = study.legs.preload_m
    x0 = static_equilibrium(model, preload)
    speed = wind_record(study, n, hub)
    alpha = math.radians(study.wind.direction_deg)
    bar = build.ProgressBar("simulated", sim_cfg.duration_s, "s", quiet)
    # streamed: the time series is kept every output_every steps, the figures at every step
    res = StationSimulator(model, law).simulate_decimated(
        x0, sim_cfg.step_s, n, speed, alpha, preload, sim_cfg.method, every=sim_cfg.output_every,
        progress=lambda done, total: bar.update(sim_cfg.duration_s * done / total))
    bar.close()
    return simulation_outcome(study, model, sail, res, speed)


def _extremes(res: SimulationResult | DecimatedRun) -> dict[str, float]:
    """Peak tilt (rad), shortest and longest leg (m), peak |leg force| (N) and peak |energy
    balance residual| (J) over every sample, of a full or a streamed run (equal figures)."""
    if isinstance(res, DecimatedRun):
        return {"tilt": res.tilt_max_rad, "L_min": res.leg_length_min_m,
                "L_max": res.leg_length_max_m, "f": res.leg_force_abs_max_N,
                "residual": res.energy_balance_residual_abs_max_J}
    return {"tilt": float(np.max(res.tilt_rad)), "L_min": float(res.leg_lengths_m.min()),
            "L_max": float(res.leg_lengths_m.max()), "f": float(np.abs(res.leg_forces_N).max()),
            "residual": float(np.max(np.abs(res.energy_balance_residual_J)))}


def simulation_outcome(study, model, sail, res: SimulationResult | DecimatedRun, speed):
    """The result of a run: ``res`` is a full :class:`SimulationResult` (control studies) or a
    streamed :class:`DecimatedRun` (simulate studies), which give the same figures."""
    pf, sim_cfg = study.platform, study.simulation
    t = res.time_s
    half = t >= 0.5 * t[-1]  # averages over the second half: start-up transient left out
    dur = t[half][-1] - t[half][0]

    def mean(work):
        return float((work[half][-1] - work[half][0]) / dur)

    p_aero, p_pto = mean(res.aero_work_J), mean(res.pto_work_J)
    p_el, p_fric = mean(res.electrical_work_J), mean(res.friction_work_J)
    v_mean = float(np.mean(speed[half]))
    rho = model.air_density_kg_m3
    ext = _extremes(res)
    residual = ext["residual"]
    scale = max(float(np.max(np.abs(res.aero_work_J))), 1.0)
    tilt_max = math.degrees(ext["tilt"])
    n_sails = study.sail.n_sails
    areas = {"sail planform": n_sails * sail.planform_area_m2,
             "sail frontal": n_sails * sail.frontal_area_m2}
    cd_max = max(float(model.aero.coefficients(th)[1]) for th in np.linspace(0, 0.35, 36))
    drag = {"sail planform" if model.aero.reference_area_kind == "planform" else "sail frontal":
            cd_max}
    lines = []
    if v_mean > 0:
        lines = audit_power(f"mean electrical power, {study.wind.kind} {v_mean:.3g} m/s",
                            "sailopt consistent", max(p_el, 0.0), v_mean, rho, areas, drag)
        lines += audit_power(f"mean aerodynamic power, {study.wind.kind} {v_mean:.3g} m/s",
                             "sailopt consistent", max(p_aero, 0.0), v_mean, rho, areas, drag)
    cons = [
        constraint("peak tilt", tilt_max, None, sim_cfg.tilt_limit_deg, "deg"),
        constraint("shortest leg", ext["L_min"], pf.leg_length_min_m, None, "m"),
        constraint("longest leg", ext["L_max"], None, pf.leg_length_max_m, "m"),
        constraint("peak leg force", ext["f"], None, pf.leg_force_rating_N, "N"),
        constraint("energy balance residual / aero work", residual / scale, None, 1e-4, "-"),
    ]
    failures = [c["name"] for c in cons if not c["satisfied"]]
    summary = audit_summary(lines)
    if summary["verdict"] != "pass":
        failures.append("physics audit")
    kpis = {"mean_aero_power_W": p_aero, "mean_pto_power_W": p_pto,
            "mean_electrical_power_W": p_el, "mean_friction_power_W": p_fric,
            "mean_wind_m_s": v_mean, "peak_tilt_deg": tilt_max,
            "mean_windage": float(np.mean(res.windage[half])),
            "drag_device_bound_W": float(drag_device_power_coefficient_max(cd_max) * 0.5 * rho
                                         * model.sail_area_m2 * v_mean**3),
            "energy_balance_residual_J": residual}
    design = {
        "working_body_mass": quantity(model.mass.mass_kg, "kg", "from geometry and materials"),
        "mass_centre_height": quantity(model.mass.com_height_m, "m", "above the upper centroid"),
        "inertia_about_mass_centre": quantity(np.diag(model.mass.inertia_com_kg_m2).tolist(),
                                              "kg m^2", "Ixx, Iyy, Izz"),
        "sail_reference_area": quantity(model.sail_area_m2, "m^2",
                                        f"{model.aero.reference_area_kind}, all sails"),
        "breakdown_angle": quantity(math.degrees(sail.breakdown_angle_rad), "deg"),
    }
    bundle = ResultBundle(result={
        "study": study.model_dump(mode="json"), "kind": study.kind, "design": design,
        "kpis": kpis, "constraints": cons, "audit": summary, "versions": versions(),
        "solver": {"status": "success", "method": sim_cfg.method, "steps": int(t.size - 1),
                   "step_s": sim_cfg.step_s},
        "status": "feasible" if not failures else "infeasible"})
    every = sim_cfg.output_every
    if isinstance(res, DecimatedRun):
        if res.every != every:
            raise ValueError(f"the run kept every {res.every}th sample, the study asks for "
                             f"every {every}th")
        table = res.samples
    else:
        table = res.every(every)  # the same rows as every row's list, sliced
    bundle.add_table("timeseries", table.csv_header(), table.to_csv_rows())
    text = "\n".join([
        f"simulate study '{study.name}': {study.wind.kind} wind {v_mean:.3g} m/s, "
        f"{sim_cfg.duration_s:g} s",
        f"  mean power (second half): aero {p_aero:.4g} W, PTO {p_pto:.4g} W, electrical "
        f"{p_el:.4g} W, friction {p_fric:.4g} W",
        f"  peak tilt {tilt_max:.3g}°, mean windage {kpis['mean_windage']:.3g}, energy balance "
        f"residual {residual:.3g} J",
        *[f"  {'ok  ' if c['satisfied'] else 'FAIL'} {c['name']}: {c['value']:.4g} {c['unit']}"
          for c in cons],
        "  physics audit:", "    " + format_audit(lines).replace("\n", "\n    ")])
    return StudyOutcome(bundle, text, ok=not failures, failures=failures)
