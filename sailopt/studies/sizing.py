"""Study kind ``sizing``: the seeds' sail sizing (seed 000 eq. 1), the breakdown angle of the chosen
profile (seed 001 §3), and the platform at home and at the β-tilted poses for every wind direction,
with the quasi-static leg forces under the sail's aerodynamic loads and the working body's weight
(seed 000 eq. 18; inertia is left out, as in the seeds' kinetostatics)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..config.studies import SizingStudy
from ..physics import sail as sailmod
from ..physics import wind as windmod
from ..physics.aero import SEED_CFD_TORUS_CD
from ..physics.body import GRAVITY_M_S2
from ..physics.limits import BETZ_POWER_COEFFICIENT, drag_device_power_coefficient_max
from ..physics.limits import wind_power_W as free_stream_power_W
from ..physics.platform import (
    SingularPoseError,
    condition_number,
    leg_forces_N,
    leg_lengths_m,
    tilt_pose,
)
from ..problems.audit import audit_power, audit_summary, format_audit
from . import build
from .outcome import StudyOutcome
from .results import ResultBundle, constraint, quantity, versions


def _pose_grid(study: SizingStudy, beta: float):
    """(α, φ) pairs: home (φ = 0) and n_tilts tilts up to β (rad) for each of n_wind_directions α."""
    lc = study.loads
    alphas = [2 * math.pi * k / lc.n_wind_directions for k in range(lc.n_wind_directions)]
    tilts = [beta * j / lc.n_tilts for j in range(lc.n_tilts + 1)]
    return [(a, t) for a in alphas for t in tilts]


def reference_area_m2(kind: str, split: sailmod.SailSplit, seed_area_m2: float) -> float:
    """The aerodynamic model's reference area (m²) of the sails ``split``: their planform or
    frontal area, or the seeds' stated area ``seed_area_m2``."""
    if kind == "planform":
        return split.n_sails * split.sail.planform_area_m2
    if kind == "frontal":
        return split.n_sails * split.sail.frontal_area_m2
    return seed_area_m2


def wrench(study, model, area_m2, rho, v_ref, alpha, phi, R, aero_height_m):
    """Aerodynamic force at the aerodynamic centre plus weight at the mass centre, about the upper
    centroid (N, N·m). Horizontal wind along the downwind direction of α: drag along it, lift up;
    the tilt φ toward downwind raises the upwind edge, so the incidence is +φ."""
    wb = study.working_body
    v = float(build.wind_at_height_m_s(study.site, v_ref,
                                       study.platform.height_m + aero_height_m))
    c_lift, c_drag = (float(c) for c in model.coefficients(phi))
    q = 0.5 * rho * v * v
    downwind = np.array([-math.sin(alpha), math.cos(alpha), 0.0])
    f_aero = q * area_m2 * (c_drag * downwind + c_lift * np.array([0.0, 0.0, 1.0]))
    weight = np.array([0.0, 0.0, -wb.mass_kg * GRAVITY_M_S2])
    axis = R[:, 2]
    moment = np.cross(aero_height_m * axis, f_aero) + np.cross(wb.mass_centre_height_m * axis,
                                                               weight)
    return np.concatenate([f_aero + weight, moment]), v, c_lift, c_drag


def _max_drag_coefficient(model, beta_rad: float) -> float:
    return max(float(model.coefficients(t)[1]) for t in np.linspace(0.0, beta_rad, 21))


_KWH_J = 3.6e6
_HOURS_PER_YEAR = 8760.0
POWER_CURVE_BIN_WIDTH_M_S = 0.5
"""IEC 61400-12-1 bin width (m/s) of the sizing's power curve."""
CUT_OUT_WITHOUT_FOLDING_M_S = 25.0
"""Last bin (m/s) of the power curve when ``loads.fold_speed_m_s`` is null (IEC cut-out)."""


def power_curve_bins_m_s(study: SizingStudy) -> np.ndarray:
    """Bin speeds V_i (m/s, at the shear reference height) of the sizing's power curve: every
    0.5 m/s from 0.5 m/s up to the folding speed (the last operating wind; 25 m/s if none)."""
    last = study.loads.fold_speed_m_s or CUT_OUT_WITHOUT_FOLDING_M_S
    n = int(math.floor(last / POWER_CURVE_BIN_WIDTH_M_S + 1e-9))
    return POWER_CURVE_BIN_WIDTH_M_S * np.arange(1, n + 1)


def bin_probabilities(bins_m_s: np.ndarray, cdf) -> np.ndarray:
    """The fraction of the year (-) each bin's power counts for in the IEC 61400-12-1 method of
    bins: AEP = Σ_i p_i · 8760 h · P_i. The method is linear in the power curve, so p_i is the
    AEP of a curve that is 1 W in bin i and 0 elsewhere, divided by one watt-year."""
    year_J = _HOURS_PER_YEAR * windmod.SECONDS_PER_HOUR
    out = []
    for i in range(bins_m_s.size):
        unit = np.zeros(bins_m_s.size)
        unit[i] = 1.0
        out.append(float(windmod.aep_method_of_bins_J(bins_m_s, unit, cdf)) / year_J)
    return np.asarray(out)


def _power_curves(study, rho, model, cases, beta, beta_m, aero_height):
    """Per sizing case (the unfolded load case is the same station, left out): the seeds' power
    curve P = min(η·½ρSv³, N) (seed 000 eq. 1 read as a power curve, wind at the reference height)
    and the consistent bound P = min((4/27)·C_D,max·½ρA·v_sail³, N) (a drag device's best, on the
    aero model's own reference area with its largest C_D up to min(β, β_M), wind sheared to the
    aerodynamic centre); each with its AEP and capacity factor by the method of bins."""
    bins = power_curve_bins_m_s(study)
    prob = bin_probabilities(bins, build.site_cdf(study.site))
    hours = prob * _HOURS_PER_YEAR
    rated = study.sizing.rated_power_W
    cd_max = _max_drag_coefficient(model, min(beta, beta_m))
    z_sail = study.platform.height_m + aero_height
    v_sail = np.array([float(build.wind_at_height_m_s(study.site, float(v), z_sail))
                       for v in bins])
    rows, summary = [], {}
    for label, _v, area, split in cases:
        if "unfolded" in label:
            continue
        a_ref = reference_area_m2(model.reference_area_kind, split, area)
        seed = np.minimum(study.sizing.efficiency * free_stream_power_W(rho, area, bins), rated)
        bound = np.minimum(drag_device_power_coefficient_max(cd_max)
                           * free_stream_power_W(rho, a_ref, v_sail), rated)
        for i, v in enumerate(bins):
            rows.append([label, float(v), float(v_sail[i]), float(prob[i]), float(hours[i]),
                         float(seed[i]), float(bound[i]), float(hours[i] * seed[i] / 1e3),
                         float(hours[i] * bound[i] / 1e3)])
        aep_seed = float(np.dot(hours, seed)) * windmod.SECONDS_PER_HOUR
        aep_bound = float(np.dot(hours, bound)) * windmod.SECONDS_PER_HOUR
        summary[label] = {"aep_seed_J": aep_seed, "aep_bound_J": aep_bound,
                          "cf_seed": aep_seed / (rated * _HOURS_PER_YEAR * 3600.0),
                          "cf_bound": aep_bound / (rated * _HOURS_PER_YEAR * 3600.0),
                          "area_m2": area, "a_ref_m2": a_ref, "cd_max": cd_max}
    return bins, rows, summary


def run_sizing(study: SizingStudy, base_dir: Path | None = None, quiet: bool = False, **_):
    rho = build.air_density_kg_m3(study.site)
    proportions = build.sail_proportions(study.sail)
    geom = build.platform_geometry(study.platform)
    wb, pf = study.working_body, study.platform
    aero_height = wb.aero_centre_height_m or wb.mast_length_m
    beta = math.radians(study.loads.tilt_deg)
    beta_m = proportions.breakdown_angle_rad
    model = build.aero_model(study.aero, beta_m, proportions.aspect_ratio, base_dir)
    grid = _pose_grid(study, max(beta, beta_m))

    speed_rows, pose_rows, constraints, audit_lines, cases = [], [], [], [], []
    worst = {"force": 0.0, "kappa": 0.0, "L_min": math.inf, "L_max": -math.inf, "singular": 0}
    with build.section("sizing"):
        for v in study.sizing.design_wind_speeds_m_s:
            area = float(sailmod.sail_area_seed_m2(study.sizing.rated_power_W,
                                                   study.sizing.efficiency, rho, v))
            split = sailmod.split_into_sails(area, study.sail.max_outer_diameter_m, proportions,
                                             study.sail.area_kind, study.sail.max_sails)
            cases.append((f"sized at {v:g} m/s", v, area, split))
    if study.loads.fold_speed_m_s is not None:
        _, v_low, area_low, split_low = min(cases, key=lambda c: c[1])
        cases.append((f"sized at {v_low:g} m/s, unfolded at {study.loads.fold_speed_m_s:g} m/s",
                      study.loads.fold_speed_m_s, area_low, split_low))
    bar = build.ProgressBar("poses", len(cases) * len(grid), "", quiet)
    try:
        for label, v, area, split in cases:
            s = split.sail
            a_ref = reference_area_m2(model.reference_area_kind, split, area)
            frontal = split.n_sails * s.frontal_area_m2
            planform = split.n_sails * s.planform_area_m2
            case_force, case_kappa = 0.0, 0.0
            for alpha, phi in grid:
                p, R = tilt_pose(geom, alpha, phi, wb.mass_centre_height_m)
                w, v_ac, cl, cd = wrench(study, model, a_ref, rho, v, alpha, phi, R, aero_height)
                lengths = leg_lengths_m(geom, p, R)
                kappa = condition_number(geom, p, R)
                try:
                    forces = leg_forces_N(geom, p, R, w)
                    fmax = float(np.max(np.abs(forces)))
                except SingularPoseError:
                    forces, fmax = np.full(6, np.nan), math.inf
                    worst["singular"] += 1
                case_force, case_kappa = max(case_force, fmax), max(case_kappa, kappa)
                worst["L_min"] = min(worst["L_min"], float(lengths.min()))
                worst["L_max"] = max(worst["L_max"], float(lengths.max()))
                pose_rows.append([label, v, math.degrees(alpha), math.degrees(phi), v_ac, cl, cd,
                                  *w.tolist(), *lengths.tolist(), *forces.tolist(), kappa])
                bar.update(len(pose_rows))
            worst["force"] = max(worst["force"], case_force)
            worst["kappa"] = max(worst["kappa"], case_kappa)
            p_wind = float(free_stream_power_W(rho, area, v))
            cd_max = _max_drag_coefficient(model, min(beta, beta_m))
            drag_bound_W = float(drag_device_power_coefficient_max(cd_max)
                                 * free_stream_power_W(rho, a_ref, v))
            speed_rows.append([label, v, area, split.n_sails, s.outer_diameter_m, s.inner_diameter_m,
                               s.section_height_m, frontal, planform, p_wind,
                               BETZ_POWER_COEFFICIENT * p_wind, drag_bound_W, case_force, case_kappa])
            areas = {"seed S (eq. 1)": area, "sail frontal": frontal, "sail planform": planform}
            # drag-device bound: the seeds' bluff-torus CFD value on the frontal area (generous), and
            # the study's own model at its worst incidence up to min(β, β_M) on its reference area
            drag = {"sail frontal": SEED_CFD_TORUS_CD}
            if study.sail.area_kind == "frontal":
                drag["seed S (eq. 1)"] = SEED_CFD_TORUS_CD
            model_area = _area_label(model.reference_area_kind)
            drag[model_area] = max(drag.get(model_area, 0.0), cd_max)
            if label.startswith("sized at") and "unfolded" not in label:
                audit_lines += audit_power(f"rated {study.sizing.rated_power_W:g} W at {v:g} m/s",
                                           "seed 000 eq. 1 sizing", study.sizing.rated_power_W, v,
                                           rho, areas, drag)
    finally:
        bar.close()  # the bar's line ends even when a pose fails
    bins, curve_rows, curves = _power_curves(study, rho, model, cases, beta, beta_m, aero_height)
    for label, c in curves.items():
        # the consistent bound's best C_P on its own area is (4/27)·C_D,max: audited at the first
        # bin (below rating), where it is largest relative to the wind's power
        v0 = float(build.wind_at_height_m_s(study.site, float(bins[0]),
                                            study.platform.height_m + aero_height))
        p0 = next(r[6] for r in curve_rows if r[0] == label)
        audit_lines += audit_power(f"power curve at {bins[0]:g} m/s, {label}",
                                   "sailopt consistent bound (drag device)", p0, v0, rho,
                                   {_area_label(model.reference_area_kind): c["a_ref_m2"]},
                                   {_area_label(model.reference_area_kind): c["cd_max"]})
    constraints.append(constraint("leg force, worst pose and case", worst["force"], None,
                                  pf.leg_force_rating_N, "N"))
    constraints.append(constraint("condition number, worst pose", worst["kappa"], None,
                                  pf.condition_number_max, "-"))
    constraints.append(constraint("shortest leg", worst["L_min"], pf.leg_length_min_m, None, "m"))
    constraints.append(constraint("longest leg", worst["L_max"], None, pf.leg_length_max_m, "m"))
    constraints.append(constraint("singular poses", float(worst["singular"]), None, 0.0, "-"))
    constraints.append(constraint("breakdown angle β_M within the tilt limit β",
                                  math.degrees(beta_m), None, study.loads.tilt_deg, "deg"))

    summary_audit = audit_summary(audit_lines)
    design = {
        "breakdown_angle": quantity(math.degrees(beta_m), "deg", "β_M of the profile, seed 001 §3"),
        "air_density": quantity(rho, "kg/m^3"),
        "aero_model": quantity(study.aero.model, "-",
                               f"coefficients on the {model.reference_area_kind} area"),
        "home_leg_lengths": quantity(geom.home_leg_lengths_m.tolist(), "m"),
        "home_condition_number": quantity(condition_number(geom, *geom.home_pose), "-"),
        "site_mean_wind_speed": quantity(_mean_wind_m_s(study.site.wind), "m/s",
                                         _site_text(study.site.wind)),
        "sails_by_speed": [
            {"case": r[0], "wind_speed_m_s": r[1], "seed_area_m2": r[2], "n_sails": r[3],
             "outer_diameter_m": r[4], "inner_diameter_m": r[5], "section_height_m": r[6],
             "frontal_area_total_m2": r[7], "planform_area_total_m2": r[8]}
            for r in speed_rows],
    }
    kpis = {
        "max_leg_force_N": worst["force"], "max_condition_number": worst["kappa"],
        "max_leg_force_by_case_N": {r[0]: r[12] for r in speed_rows},
        "wind_power_through_seed_area_W": {r[0]: r[9] for r in speed_rows},
        "betz_power_on_seed_area_W": {r[0]: r[10] for r in speed_rows},
        "drag_device_bound_W": {r[0]: r[11] for r in speed_rows},
        "aep_seed_formula_kWh": {k: c["aep_seed_J"] / _KWH_J for k, c in curves.items()},
        "aep_consistent_bound_kWh": {k: c["aep_bound_J"] / _KWH_J for k, c in curves.items()},
        "capacity_factor_seed_formula": {k: c["cf_seed"] for k, c in curves.items()},
        "capacity_factor_consistent_bound": {k: c["cf_bound"] for k, c in curves.items()},
        "rated_power_W": study.sizing.rated_power_W,
    }
    failures = [c["name"] for c in constraints if not c["satisfied"]]
    bundle_failures = list(failures)
    bundle = ResultBundle(result={
        "study": study.model_dump(mode="json"), "kind": study.kind, "design": design,
        "kpis": kpis, "constraints": constraints, "audit": summary_audit,
        "solver": {"status": "not applicable (closed-form sizing)"}, "versions": versions(),
        "status": "feasible" if not failures else "infeasible",
    })
    bundle.add_table("sizing_by_speed", [
        "case", "wind_speed_m_s", "seed_area_m2", "n_sails", "outer_diameter_m", "inner_diameter_m",
        "section_height_m", "frontal_area_total_m2", "planform_area_total_m2", "wind_power_W",
        "betz_power_W", "drag_device_bound_W", "max_leg_force_N", "max_condition_number"],
        speed_rows)
    bundle.add_table("power_curve", [
        "case", "wind_speed_m_s", "wind_at_sail_m_s", "probability", "hours_per_year_h",
        "power_seed_formula_W", "power_consistent_bound_W", "aep_seed_formula_kWh",
        "aep_consistent_bound_kWh"], curve_rows)
    legs = geom.leg_names
    bundle.add_table("poses", [
        "case", "wind_speed_m_s", "alpha_deg", "tilt_deg", "wind_at_sail_m_s", "c_lift", "c_drag",
        "Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm",
        *[f"L{n}_m" for n in legs], *[f"f{n}_N" for n in legs], "condition_number"], pose_rows)
    text = _summary_text(study, speed_rows, beta_m, constraints, audit_lines, curves)
    hints = [_hint(f, study, beta_m) for f in bundle_failures]
    return StudyOutcome(bundle, text, ok=not failures, failures=hints)


def _hint(failure: str, study: SizingStudy, beta_m: float) -> str:
    """A failed constraint's name with what to change, where sailopt knows it."""
    if failure.startswith("breakdown angle"):
        return (f"{failure}: β_M = {math.degrees(beta_m):.2f}° of the {study.sail.proportions} "
                f"proportions (crest_position {study.sail.crest_position:g}) is above "
                f"loads.tilt_deg = {study.loads.tilt_deg:g}°; raise loads.tilt_deg to at least "
                f"{math.ceil(math.degrees(beta_m) * 100) / 100:g} or choose other sail "
                "proportions")
    return failure


def _area_label(kind: str) -> str:
    return {"planform": "sail planform", "frontal": "sail frontal"}.get(kind, "seed S (eq. 1)")


def _mean_wind_m_s(w) -> float:
    """Mean wind speed (m/s) of the site's distribution (Weibull: A·Γ(1 + 1/k))."""
    if w.distribution == "rayleigh":
        return float(w.mean_m_s)
    return float(w.scale_m_s) * math.gamma(1.0 + 1.0 / float(w.shape))


def _site_text(w) -> str:
    if w.distribution == "rayleigh":
        return f"Rayleigh, mean {w.mean_m_s:g} m/s at the shear reference height"
    return (f"Weibull, scale A = {w.scale_m_s:g} m/s, shape k = {w.shape:g}: mean A·Γ(1 + 1/k) at "
            "the shear reference height")


def _summary_text(study, speed_rows, beta_m, constraints, audit_lines, curves) -> str:
    out = [f"sizing study '{study.name}'",
           f"  breakdown angle β_M = {math.degrees(beta_m):.2f}° (tilt limit β = "
           f"{study.loads.tilt_deg:g}°)",
           f"  {'case':44} {'S m²':>7} {'sails':>5} {'D m':>5} {'P_wind W':>9} {'Betz W':>8} "
           f"{'drag-bound W':>12} {'max |f| N':>10}"]
    for r in speed_rows:
        out.append(f"  {r[0][:44]:44} {r[2]:7.1f} {r[3]:5d} {r[4]:5.2f} {r[9]:9.0f} {r[10]:8.0f} "
                   f"{r[11]:12.0f} {r[12]:10.0f}")
    out.append("  (drag-bound W: (4/27)·C_D,max·½ρAv³ of the study's aero model on its own area)")
    out.append(f"  AEP by the IEC 61400-12-1 method of bins ({_site_text(study.site.wind)}), "
               f"rated {study.sizing.rated_power_W:g} W:")
    for label, c in curves.items():
        out.append(f"    {label}: seeds' formula {c['aep_seed_J'] / _KWH_J:,.0f} kWh "
                   f"(capacity factor {c['cf_seed']:.3f}), consistent bound "
                   f"{c['aep_bound_J'] / _KWH_J:,.0f} kWh ({c['cf_bound']:.3f})")
    out.append("  constraints:")
    for c in constraints:
        mark = "ok  " if c["satisfied"] else "FAIL"
        lim = c["upper"] if c["upper"] is not None else c["lower"]
        out.append(f"    {mark} {c['name']}: {c['value']:.4g} {c['unit']} (limit {lim:.4g})")
    out.append("  physics audit (the rated power the seeds' sizing assumes, on each area):")
    out.append("    " + format_audit(audit_lines).replace("\n", "\n    "))
    return "\n".join(out)
