"""``sailopt check RESULT_DIR``: an independent re-check of a result, without the graph that made
it. The design is rebuilt from result.json alone and re-evaluated with plain numpy on a denser grid
than the study used (or re-simulated), every hardware limit is checked with its margin, the
recorded figures must be reproduced within a stated tolerance, and the physics audit is re-run.
Exit 0 only if every check holds; 1 if any fails (a recorded solver status other than success
counts as a failure); 2 if the folder is not a usable result."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config.loader import parse_study_dict
from ..errors import StudyInputError
from ..physics.platform import (
    SingularPoseError,
    condition_number,
    leg_forces_N,
    leg_lengths_m,
    tilt_pose,
)
from ..physics.station import Design
from . import build
from .results import load_tables

REL_TOL = 1e-6  # recorded figures must be reproduced to this relative tolerance


@dataclass(frozen=True)
class Check:
    name: str
    value: float
    limit: float | None
    unit: str
    ok: bool
    note: str = ""


def _limit(name, value, upper=None, lower=None, unit="", note="", rel_tol=1e-6) -> Check:
    """A limit check with the solvers' relative tolerance (a binding limit is met, not broken)."""
    ok = math.isfinite(value) and (upper is None or value <= upper + rel_tol * max(1, abs(upper))
                                   ) and (lower is None
                                          or value >= lower - rel_tol * max(1, abs(lower)))
    return Check(name, float(value), upper if upper is not None else lower, unit, bool(ok), note)


def _reproduced(name, fresh, recorded, unit="", tol=REL_TOL) -> Check:
    err = abs(fresh - recorded) / max(abs(recorded), 1e-12)
    return Check(f"{name} reproduced", err, tol, "relative", bool(err <= tol),
                 f"recorded {recorded:.6g} {unit}, recomputed {fresh:.6g} {unit}")


def _check_sizing(result: dict, study) -> list[Check]:
    """Dense re-check: twice the wind directions and tilts of the study, every case's loads."""
    from .sizing import _reference_area_m2, _wrench

    geom = build.platform_geometry(study.platform)
    pf, wb = study.platform, study.working_body
    proportions = build.sail_proportions(study.sail)
    model = build.aero_model(study.aero, proportions.breakdown_angle_rad,
                             proportions.aspect_ratio, None)
    rho = build.air_density_kg_m3(study.site)
    beta = max(math.radians(study.loads.tilt_deg), proportions.breakdown_angle_rad)
    n_a, n_t = 2 * study.loads.n_wind_directions, 2 * study.loads.n_tilts
    aero_h = wb.aero_centre_height_m or wb.mast_length_m
    from ..physics import sail as sailmod

    worst_f, worst_k, lmin, lmax, singular = 0.0, 0.0, math.inf, -math.inf, 0
    for case in result["design"]["sails_by_speed"]:
        sail = sailmod.TorusSail(case["outer_diameter_m"], case["inner_diameter_m"],
                                 case["section_height_m"], crest_position=study.sail.crest_position)
        split = sailmod.SailSplit(case["n_sails"], sail, study.sail.area_kind,
                                  case["seed_area_m2"] / case["n_sails"], case["seed_area_m2"])
        area = _reference_area_m2(model.reference_area_kind, split, case["seed_area_m2"])
        for k in range(n_a):
            alpha = 2 * math.pi * k / n_a
            for j in range(n_t + 1):
                phi = beta * j / n_t
                p, R = tilt_pose(geom, alpha, phi, wb.mass_centre_height_m)
                w = _wrench(study, model, area, rho, case["wind_speed_m_s"], alpha, phi, R,
                            aero_h)[0]
                L = leg_lengths_m(geom, p, R)
                lmin, lmax = min(lmin, float(L.min())), max(lmax, float(L.max()))
                worst_k = max(worst_k, condition_number(geom, p, R))
                try:
                    worst_f = max(worst_f, float(np.abs(leg_forces_N(geom, p, R, w)).max()))
                except SingularPoseError:
                    singular += 1
    recorded = result["kpis"]["max_leg_force_N"]
    return [
        _limit(f"leg force on a {n_a}×{n_t + 1} grid", worst_f, upper=pf.leg_force_rating_N,
               unit="N", note=f"study grid recorded {recorded:.6g} N"),
        _limit("condition number", worst_k, upper=pf.condition_number_max),
        _limit("shortest leg", lmin, lower=pf.leg_length_min_m, unit="m"),
        _limit("longest leg", lmax, upper=pf.leg_length_max_m, unit="m"),
        _limit("singular poses", singular, upper=0),
        Check("dense grid not below the study's worst force", worst_f, recorded, "N",
              worst_f >= recorded * (1 - REL_TOL)),
    ]


def _check_simulation(result: dict, study, kind: str) -> list[Check]:
    """Re-simulate from the study alone and compare the recorded figures; re-check limits."""
    if kind == "control":
        from .control import run_control as runner
    else:
        from .simulate import run_simulate as runner
    from .points import Execution

    fresh = runner(study, base_dir=None, quiet=True, execution=Execution(quiet=True))
    fr = fresh.bundle.result
    checks = [_reproduced(name, fr["kpis"][name], result["kpis"][name], "W")
              for name in ("mean_electrical_power_W", "mean_aero_power_W")]
    checks.append(_reproduced("peak tilt", fr["kpis"]["peak_tilt_deg"],
                              result["kpis"]["peak_tilt_deg"], "deg"))
    for c in fr["constraints"]:
        checks.append(Check(c["name"], c["value"], c["upper"] if c["upper"] is not None
                            else c["lower"], c["unit"], c["satisfied"]))
    return checks


def _check_design(result: dict, study, tables: dict) -> list[Check]:
    """Design results: platform kinematics at the optimum on a 4× denser grid of wind
    directions and five tilts per side (numpy, physics.platform), κ by SVD, the AEP re-integrated
    from the recorded power per bin by the IEC method of bins, every bin's power below its
    drag-device bound."""
    from ..physics import platform as pf
    from ..physics import wind
    from .design import model_constants

    design = Design.from_values(result["design"], constants=model_constants(study))
    lim = study.limits
    geom = pf.PlatformGeometry.octahedral(design.upper_side_m, design.lower_side_m,
                                          design.platform_height_m)
    stability, pivot = _check_rest(result, study, design)
    n_alpha = 4 * study.n_wind_directions
    lmin, lmax, kmax = math.inf, -math.inf, 0.0
    beta = math.radians(lim.tilt_deg)
    for k in range(n_alpha):
        alpha = 2 * math.pi * k / n_alpha
        for j in range(-5, 6):
            p, R = pf.tilt_pose(geom, alpha, beta * j / 5, pivot)
            L = pf.leg_lengths_m(geom, p, R)
            lmin, lmax = min(lmin, float(L.min())), max(lmax, float(L.max()))
            kmax = max(kmax, pf.condition_number(geom, p, R))
    checks = stability + [
        _limit(f"condition number on {n_alpha}×11 poses (SVD)", kmax,
               upper=lim.condition_number_max),
        _limit(f"shortest leg on {n_alpha}×11 poses", lmin, lower=lim.leg_length_min_m, unit="m"),
        _limit(f"longest leg on {n_alpha}×11 poses", lmax, upper=lim.leg_length_max_m, unit="m"),
    ]
    if design.leg_length_closed_m is not None:
        closed, opened = design.leg_length_closed_m, design.leg_length_open_m
        checks += [
            _limit(f"shortest leg on {n_alpha}×11 poses within the cylinder's closed length",
                   lmin, lower=closed, unit="m"),
            _limit(f"longest leg on {n_alpha}×11 poses within the cylinder's open length", lmax,
                   upper=opened, unit="m"),
            _limit("cylinder stroke: 2 × closed − open length ≥ dead length",
                   2 * closed - opened, lower=lim.cylinder_dead_length_m, unit="m")]
    h, rows = tables["power_per_bin"]
    col = {name: [float(r[i]) for r in rows] for i, name in enumerate(h)}
    for v, pw, bound in zip(col["wind_speed_m_s"], col["power_W"], col["drag_bound_W"],
                            strict=True):
        checks.append(_limit(f"bin {v:g} m/s power within the drag-device bound", pw,
                             upper=bound * (1 + 1e-9), unit="W"))
    aep = float(wind.aep_method_of_bins_J(col["wind_speed_m_s"], col["power_W"],
                                          build.site_cdf(study.site)))
    checks.append(_reproduced("AEP from the power per bin", aep, result["kpis"]["aep_J"], "J"))
    if study.power_model == "periodic":
        checks += _check_orbits(result, study, design)
    return checks


def _check_rest(result: dict, study, design: Design) -> tuple[list[Check], float]:
    """The design as the 12-state model at rest (studies/design_full_model): every eigenvalue of
    M⁻¹K positive, the tilt mode's within the study's frequency limit, the wind-plane pair
    decoupled (the reduced models' premise) and the recorded pivot reproduced. Returns the
    checks and the recomputed pivot height (m), about which the poses are sampled."""
    from .design_full_model import rest_stability, rest_tilt_mode

    rest = rest_stability(design)
    mode, coupling = rest_tilt_mode(design)
    lam_min = min(rest["eigenvalues_rad2_s2"])
    floor = study.limits.rest_tilt_frequency_min_rad_s ** 2
    checks = [
        Check("6-DOF model at rest: smallest eigenvalue of M⁻¹K (stable if > 0)", lam_min, 0.0,
              "rad²/s²", bool(lam_min > 0.0)),
        _limit("6-DOF model at rest: tilt mode eigenvalue within the frequency limit",
               mode.eigenvalue_rad2_s2, lower=floor, unit="rad²/s²"),
        _limit("wind-plane pair (translation, tilt) decoupled from the other directions",
               coupling, upper=1e-9, unit="relative"),
        _reproduced("tilt pivot height", mode.pivot_height_m,
                    float(result["kpis"]["tilt_pivot_height_m"]), "m")]
    return checks, mode.pivot_height_m


def _check_orbits(result: dict, study, design: Design) -> list[Check]:
    """Every recorded orbit re-simulated, with its Floquet multipliers (studies/orbit_check)."""
    from . import orbit_check

    orbits = result.get("orbits")
    if not isinstance(orbits, list) or len(orbits) != len(study.bins.speeds()):
        return [Check("one recorded orbit per wind bin", float(len(orbits or [])),
                      float(len(study.bins.speeds())), "-", False)]
    terms = orbit_check.tilt_terms(design, study.n_wind_directions)
    rho = build.air_density_kg_m3(study.site)
    checks = [_limit("largest tilt leg rate over every wind direction within G",
                     terms.leg_rate_max_m_rad, upper=design.leg_rate_max_m_rad, unit="m/rad")]
    for orbit in orbits:
        for name, value, limit, unit, ok in orbit_check.check_orbit(
                orbit, terms, design, study.limits.spring_stroke_m, rho,
                math.radians(study.limits.tilt_deg)):
            checks.append(Check(name, value, limit, unit, ok))
    return checks


def _check_pareto(result: dict) -> list[Check]:
    """Pareto results: every point's recorded status, and the dominance labels recomputed from
    the recorded objectives."""
    from ..problems.pareto import FrontPoint, mark_front

    front = result["front"]
    pts = [FrontPoint(p["epsilon"], p["n_sails"], p["status"], p["return_status"],
                      p["aep_J"] or 0.0, p["cost"] or 0.0, p["peak_leg_force_N"] or 0.0,
                      p["iterations"], p["warm"], [], [], [], {}) for p in front]
    labels = mark_front(pts)
    checks = [Check("dominance labels recomputed", float(sum(a != p["label"] for a, p in
                                                            zip(labels, front, strict=True))),
                    0.0, "points", labels == [p["label"] for p in front])]
    for p in front:
        if p["status"] == "optimal":
            checks.append(_limit(f"point ε = {p['epsilon']:.6g}: cost within its budget",
                                 p["cost"], upper=p["epsilon"] * (1 + 1e-6)))
    checks.append(Check("no failed point", float(sum(p["status"] != "optimal" for p in front)),
                        0.0, "points", all(p["status"] == "optimal" for p in front)))
    return checks


def _audit_checks(result: dict, study) -> list[Check]:
    """Re-run the audit of every figure sailopt claims (the seeds' own figures stay flagged in the
    result and are not sailopt's claims)."""
    from ..problems.audit import audit_power

    rho = build.air_density_kg_m3(study.site)
    out = []
    for ln in result.get("audit", {}).get("lines", []):
        if ln["source"].startswith("seed"):
            continue
        drag = {} if ln["drag_coefficient"] is None else {ln["area_name"]: ln["drag_coefficient"]}
        redo = audit_power(ln["figure"], ln["source"], ln["power_W"], ln["wind_speed_m_s"], rho,
                           {ln["area_name"]: ln["area_m2"]}, drag)[0]
        bound = min(x for x in (redo.betz_limit, redo.drag_bound) if x is not None)
        out.append(Check(f"audit: {ln['figure']} on {ln['area_name']}", redo.power_coefficient,
                         bound, "-", not redo.flags))
    return out


def certify(result_dir: str | Path) -> tuple[list[Check], dict]:
    d = Path(result_dir)
    try:
        result = json.loads((d / "result.json").read_text(encoding="utf-8"))
        if not isinstance(result, dict):
            raise TypeError("result.json must hold a mapping")
        study = parse_study_dict(result["study"], str(d / "result.json"))
    except FileNotFoundError:
        raise StudyInputError("no result.json in this folder", str(d)) from None
    except (ValueError, KeyError, TypeError) as exc:
        raise StudyInputError(f"result.json is not a usable sailopt result ({exc})", str(d)) \
            from None
    try:
        checks = [Check("recorded status", 0.0, None, "-",
                        result.get("status") in ("feasible", "reproduced"),
                        f"status {result.get('status')!r}")]
        status = str(result.get("solver", {}).get("status", ""))
        checks.append(Check("solver status", 0.0, None, "-",
                            status in ("success", "Solve_Succeeded", "Solved_To_Acceptable_Level")
                            or status.startswith("not appl"),
                            status))
        checks += [Check(f"recorded constraint: {c['name']}", c["value"], c["upper"] if c["upper"]
                         is not None else c["lower"], c["unit"], bool(c["satisfied"]))
                   for c in result.get("constraints", [])]
        kind = result.get("kind")
        if kind == "sizing":
            checks += _check_sizing(result, study)
        elif kind in ("simulate", "control"):
            checks += _check_simulation(result, study, kind)
        elif kind == "design":
            checks += _check_design(result, study, load_tables(d))
        elif kind == "pareto":
            checks += _check_pareto(result)
        checks += _audit_checks(result, study)
    except (KeyError, TypeError, IndexError, AttributeError) as exc:
        raise StudyInputError(f"result.json lacks what a {result.get('kind')!r} result records "
                              f"({exc!r})", str(d)) from None
    return checks, result


def format_checks(checks: list[Check]) -> str:
    lines = [f"  {'':4} {'check':60} {'value':>12} {'limit':>12} unit"]
    for c in sorted(checks, key=lambda c: c.ok):
        lim = "" if c.limit is None else f"{c.limit:12.6g}"
        lines.append(f"  {'ok  ' if c.ok else 'FAIL'} {c.name[:60]:60} {c.value:12.6g} "
                     f"{lim:>12} {c.unit}" + (f"  ({c.note})" if c.note else ""))
    n_bad = sum(not c.ok for c in checks)
    lines.append(f"{len(checks) - n_bad} checks hold, {n_bad} fail")
    return "\n".join(lines)
