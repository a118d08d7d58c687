"""Study kind ``seed_reproduction``: every figure or claim of the two seed papers, sailopt's
reproduction as printed, the consistent model's value for the same case, and a verdict; plus the
Fig. 4 maps (seed 000) computed with the printed tangent algorithm and with the consistent model."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..config.studies import SeedReproductionStudy
from ..errors import NotConvergedError
from ..physics import seed_models as sm
from ..physics.aero import SEED_CFD_TORUS_CD
from ..physics.limits import (
    BETZ_POWER_COEFFICIENT,
    drag_device_power_coefficient_max,
    wind_power_W,
)
from ..physics.sail import sail_area_seed_m2
from ..problems.audit import audit_power, audit_summary, format_audit
from . import build
from .outcome import StudyOutcome
from .results import ResultBundle, quantity, versions


def _body(study: SeedReproductionStudy, rho: float) -> sm.SeedWorkingBody:
    a, c = study.assumptions, study.case
    with build.section("assumptions"):
        return sm.SeedWorkingBody(
            mass_kg=c.mass_kg, J_SX_kg_m2=a.J_SX_kg_m2, L_s_m=a.L_s_m,
            lever_OrOc_m=a.lever_OrOc_m, lever_OrOs_m=a.lever_OrOs_m, c_A=a.c_A, c_W=a.c_W,
            mast_length_m=c.mast_length_m, air_density_kg_m3=rho,
            sail_area_m2=float(sail_area_seed_m2(c.rated_power_W, c.efficiency, rho,
                                                 c.wind_speed_m_s)))


def _row(claim, source, paper, printed, consistent, unit, verdict):
    return {"claim": claim, "source": source, "paper": paper, "sailopt_as_printed": printed,
            "consistent_model": consistent, "unit": unit, "verdict": verdict}


def _sizing_rows(study, rho):
    c = study.case
    rows = []
    for v in (c.min_wind_speed_m_s, c.wind_speed_m_s):
        s = float(sail_area_seed_m2(c.rated_power_W, c.efficiency, rho, v))
        q = 0.5 * rho * v**3
        drag_area = c.rated_power_W / (drag_device_power_coefficient_max(SEED_CFD_TORUS_CD) * q)
        rows.append(_row(f"sail area for {c.rated_power_W:g} W at {v:g} m/s", "seed 000 eq. 1",
                         "S = 2N/(ηρv³)", s, drag_area, "m^2",
                         f"η = {c.efficiency:g} exceeds the drag-device bound "
                         f"{drag_device_power_coefficient_max(SEED_CFD_TORUS_CD):.3f} (C_D 1.24); "
                         "the consistent column is the frontal area a drag device with the seeds' "
                         f"C_D needs for {c.rated_power_W:g} W at its optimum"))
    return rows


def _swing_rows(study, body, rho):
    c = study.case
    v, omega = c.wind_speed_m_s, c.claimed_omega_rad_s
    _, _, m_printed = sm.seed000_operating_point(body, v)
    m_cons = sm.consistent_reactions((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), body, v)[2]
    p_printed = float(sm.seed000_swing_power_W(m_printed, omega))
    p_cons = float(sm.seed000_swing_power_W(abs(float(m_cons)), omega))
    p_wind = float(wind_power_W(rho, body.sail_area_m2, v))
    try:
        lever = sm.lever_needed_for_claim(body, v, c.claimed_swing_power_W, omega,
                                          "lever_OrOs_m", "printed")
        lever_text = f"printed eq. 9 needs O_rO_s = {lever:.3g} m to give {c.claimed_swing_power_W:g} W"
    except ValueError as exc:
        lever_text = f"no drag lever reproduces the claim: {exc}"
    rows = [_row("swing power M_R·ω at ω = 0.3 s⁻¹", "seed 000 §3.1", c.claimed_swing_power_W,
                 p_printed, p_cons, "W",
                 f"a peak product, not a cycle average; the claim is C_P = "
                 f"{c.claimed_swing_power_W / p_wind:.3f} on the sail's own area (Betz "
                 f"{BETZ_POWER_COEFFICIENT:.3f}); {lever_text}")]
    lines = audit_power("swing power claim", "seed 000 §3.1", c.claimed_swing_power_W, v, rho,
                        {"seed S_P": body.sail_area_m2}, {"seed S_P": SEED_CFD_TORUS_CD})
    lines += audit_power("M_R·ω of consistent reactions", "seed method, consistent M_R", p_cons,
                         v, rho, {"seed S_P": body.sail_area_m2}, {"seed S_P": SEED_CFD_TORUS_CD})
    return rows, lines


def _equation_rows(study, body):
    v = study.case.wind_speed_m_s
    beta = math.radians(study.case.claimed_breakdown_angle_deg)
    ry_p, rz_p, mr_p = (float(x) for x in sm.seed000_operating_point(body, v))
    ry_c, rz_c, mr_c = (float(x) for x in sm.consistent_reactions((0.0, 0.0, 0.0),
                                                                   (0.0, 0.0, 0.0), body, v))
    d_p = np.asarray(sm.seed000_D(beta, body.c_A, body.c_W, body.lever_OrOc_m,
                                  body.lever_OrOs_m), dtype=float).ravel()
    d_c = np.asarray(sm.consistent_D(beta, body.c_A, body.c_W, body.lever_OrOc_m,
                                     body.lever_OrOs_m), dtype=float).ravel()
    norm0 = math.hypot(body.c_A, body.c_W)
    # eq. 2 at the eq. 9 reactions: the printed F(X1) has R_Z − G, so z̈ = 2g instead of 0
    x = np.zeros(6)
    zdd_printed = float(np.ravel(sm.seed000_state_derivative(x, (ry_p, rz_p, mr_p), body, v))[4])
    zdd_cons = float(np.ravel(sm.consistent_state_derivative(x, (ry_c, rz_c, mr_c), body, v))[4])
    return [
        _row("operating-point reaction R_Y0 (φ = 0)", "seed 000 eq. 9", "formula", ry_p, ry_c, "N",
             "agree at φ = 0"),
        _row("operating-point reaction R_Z0 (φ = 0)", "seed 000 eq. 9", "formula", rz_p, rz_c, "N",
             "agree at φ = 0"),
        _row("operating-point moment M_R0 (φ = 0)", "seed 000 eq. 9", "formula", mr_p, mr_c, "N·m",
             "printed moment row lets drag moment and base-force moment cancel; physically they "
             "add"),
        _row(f"|D| of the force pair at φ = {math.degrees(beta):g}°", "seed 000 eq. 4",
             "c_A sinφ + c_W cosφ; c_A cosφ + c_W sinφ", float(np.hypot(d_p[0], d_p[1])),
             float(np.hypot(d_c[0], d_c[1])), "-",
             f"a rotation keeps |D| = {norm0:.4g}; the printed '+' in both rows does not"),
        _row("vertical acceleration of eq. 2 with eq. 9's reactions", "seed 000 eqs. 2, 5, 9",
             "0 (equilibrium implied)", zdd_printed, zdd_cons, "m/s^2",
             "eq. 5 writes R_Z − G, eq. 6/9 subtract G: the printed set is not self-consistent"),
    ]


def _platform_row(study):
    b = study.platform.b_m
    return _row("upper-platform centre offset T_0^1 (x)", "seed 000 eq. 14", "b√3/2",
                b * math.sqrt(3) / 2, b * math.sqrt(3) / 6, "m",
                "the printed x offset is 3× the lower centroid's (b√3/6, b/2): typo or another "
                "labelling; sailopt uses the centroid")


def _breakdown_row(study):
    prop = build.sail_proportions(study.sail)
    beta = math.degrees(prop.breakdown_angle_rad)
    return _row("breakdown angle β_M = atan(h_P / 2(r+s))", "seed 001 §3; seed 000 §3.1",
                study.case.claimed_breakdown_angle_deg, beta, beta, "deg",
                f"consistent with β ≈ 10° for the {study.sail.proportions} torus with the crest at "
                f"{study.sail.crest_position:g} of the chord")


def _cyclogram_rows(study, body):
    a, v = study.assumptions, study.case.wind_speed_m_s
    out = []
    try:
        ec = sm.seed001_elastic_coefficient(body, v, a.pulsation_period_s, a.stage2_stroke_m,
                                            a.stage2_damping_N_s_m, a.stage1_steps, "consistent")
        c_cons, c_text = ec.c_N_m, "converged"
    except NotConvergedError as exc:
        c_cons, c_text = None, f"not converged: {exc}"
    try:
        sm.seed001_elastic_coefficient(body, v, a.pulsation_period_s, a.stage2_stroke_m,
                                       a.stage2_damping_N_s_m, a.stage1_steps, "printed")
        c_printed, p_text = "converged", ""
    except NotConvergedError:
        c_printed, p_text = None, "the printed eq. 7 never stops: no elastic coefficient exists"
    out.append(_row("elastic coefficient c for the stage-2 stroke h_C", "seed 001 eqs. 7, §4",
                    "iterate until c fits", c_printed, c_cons, "N/m",
                    f"{p_text}; consistent: {c_text}".strip("; ")))
    if c_cons is not None:
        printed = sm.seed001_cyclogram(body, v, a.pulsation_period_s, c_cons,
                                       a.stage2_damping_N_s_m, a.stage1_steps, "printed")
        cons = sm.seed001_cyclogram(body, v, a.pulsation_period_s, c_cons,
                                    a.stage2_damping_N_s_m, a.stage1_steps, "consistent")
        out.append(_row("four-stage cycle returns to the start", "seed 001 Fig. 3, eqs. 6–9",
                        "yes", printed.returned, cons.returned, "-",
                        f"printed: {printed.note}; consistent: {cons.note}"))
        out.append(_row("stage-1 displacement h", "seed 001 eq. 6", "h = a_W T_1²/2",
                        cons.stage1.h_uniform_m, cons.h_m, "m",
                        "the paper's uniform-acceleration h against the impulse-quantised "
                        "solution of eq. 6 (relative wind (v_W − ż)² as printed)"))
    return out


def _fig4_table(study, body):
    alphas, phis = sm.seed000_fig4_grid()
    keys = ("R_Y_on_Y01_N", "R_Y_on_X01_N", "R_Z_on_Z01_N", "M_R_on_X01_Nm", "M_R_on_Y01_Nm")
    rows = []
    for model in ("printed_tangent", "consistent"):
        maps = sm.seed000_fig4_maps(body, study.case.wind_speed_m_s, alphas, phis, model)
        for i in range(len(phis)):
            for j in range(len(alphas)):
                rows.append([model, math.degrees(alphas[j]), math.degrees(phis[i]),
                             *[float(maps[k][i, j]) for k in keys]])
    return ["model", "alpha_deg", "phi_deg", *keys], rows


def run_seed_reproduction(study: SeedReproductionStudy, base_dir: Path | None = None,
                          quiet: bool = False, **_):
    rho = build.air_density_kg_m3(study.site)
    body = _body(study, rho)
    rows = _sizing_rows(study, rho) + [_breakdown_row(study)]
    swing, audit_lines = _swing_rows(study, body, rho)
    rows += swing + _equation_rows(study, body) + [_platform_row(study)]
    rows += _cyclogram_rows(study, replace(body))
    header, fig4 = _fig4_table(study, body)
    summary = audit_summary(audit_lines)
    result = {
        "study": study.model_dump(mode="json"), "kind": study.kind,
        "design": {"seed_sail_area": quantity(body.sail_area_m2, "m^2", "S_P of the Fig. 4 case"),
                   "air_density": quantity(rho, "kg/m^3")},
        "claims": rows, "kpis": {"n_claims": len(rows)}, "constraints": [],
        "audit": summary, "solver": {"status": "not applicable (closed forms, brentq for c)"},
        "versions": versions(), "status": "reproduced",
    }
    bundle = ResultBundle(result=result)
    bundle.add_table("claims", list(rows[0]), [list(r.values()) for r in rows])
    bundle.add_table("fig4_maps", header, fig4)
    text = _summary_text(study, rows, audit_lines)
    return StudyOutcome(bundle, text, ok=summary["verdict"] == "pass")


def _show(x) -> str:
    if isinstance(x, float):
        return f"{x:.4g}"
    return "—" if x is None else str(x)


def _summary_text(study, rows, audit_lines) -> str:
    out = [f"seed reproduction '{study.name}': {len(rows)} claims"]
    for r in rows:
        out.append(f"  - {r['claim']} [{r['source']}]: paper {_show(r['paper'])}, as printed "
                   f"{_show(r['sailopt_as_printed'])}, consistent {_show(r['consistent_model'])} "
                   f"{r['unit']}\n      {r['verdict']}")
    out.append("  physics audit:")
    out.append("    " + format_audit(audit_lines).replace("\n", "\n    "))
    return "\n".join(out)
