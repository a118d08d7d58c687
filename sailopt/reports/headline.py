"""The words of a report: numbers without "-0", the status line (level and sentence), the
headline rows of each study kind (the answer first: for a design the AEP verified in the
consistent 3-D model with the design model's figure beside it) and the design table."""

from __future__ import annotations

import math
import re

from ..problems.design.starts import basin_summary
from .front import front_groups

KWH_J = 3.6e6
HOURS_PER_YEAR = 8760.0
GOOD_STATUS = {"feasible", "reproduced", "optimal", "success", "converged"}


# --- numbers ------------------------------------------------------------------------------------


_NEG_ZERO = re.compile(r"^-(0(\.0*)?(e[+-]?\d+)?)$")


def format_number(x: float, spec: str = ".4g") -> str:
    """``x`` formatted with ``spec``; a value that rounds to zero never shows as "-0".

    None shows as "–", a bool as "yes"/"no", an int as itself (with thousands separators from
    10 000 on), a non-finite float as ``str(x)``.

    Parameters
    ----------
    x : float, int, bool or None
        The number, in whatever unit the caller labels it with.
    spec : str, optional
        The format specification for a finite float.

    Returns
    -------
    str
        The text.
    """
    if x is None:
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return f"{x:,}" if abs(x) >= 10000 else str(x)
    if not math.isfinite(x):
        return str(x)
    text = format(x, spec)
    m = _NEG_ZERO.match(text)
    return m.group(1) if m else text


def format_value(x) -> str:
    """A result value as report text: numbers by :func:`format_number`, lists and dicts joined.

    Parameters
    ----------
    x : object
        A number, None, a list (of values, or of dicts as "k v, …; …"), a dict ("k: v; …") or
        anything else (``str``).

    Returns
    -------
    str
        The text.
    """
    if x is None:
        return "–"
    if isinstance(x, (bool, int, float)):
        return format_number(x)
    if isinstance(x, list):
        if x and all(isinstance(v, dict) for v in x):
            return "; ".join(", ".join(f"{k} {format_value(v)}" for k, v in d.items()) for d in x)
        return ", ".join(format_value(v) for v in x)
    if isinstance(x, dict):
        return "; ".join(f"{k}: {format_value(v)}" for k, v in x.items())
    return str(x)


def _energy(value_J: float | None) -> str:
    return "–" if value_J is None else f"{format_number(value_J / KWH_J, ',.4g')} kWh"


# --- status -------------------------------------------------------------------------------------


def verified_aep_kWh(result: dict) -> float | None:
    """The AEP of the design verified in the consistent 3-D model, where result.json carries it:
    ``verification.aep_3d_kWh`` (the form of ``sailopt verify``'s report) or
    ``kpis.aep_verified_kWh``; None where the design has not been verified."""
    ver = result.get("verification")
    if isinstance(ver, dict) and isinstance(ver.get("aep_3d_kWh"), (int, float)):
        return float(ver["aep_3d_kWh"])
    value = result.get("kpis", {}).get("aep_verified_kWh")
    return float(value) if isinstance(value, (int, float)) else None


def status_line(result: dict) -> tuple[str, str]:
    """(level, sentence): level "ok", "flagged" or "failed"; the sentence starts with the status
    in capitals and says what failed or what is flagged."""
    status = str(result.get("status", "unknown"))
    failed = [c["name"] for c in result.get("constraints", []) if not c.get("satisfied", True)]
    audit = result.get("audit", {})
    problems, flags = [], []
    if failed:
        problems.append(f"{len(failed)} constraint(s) violated: " + "; ".join(failed[:5])
                        + (" …" if len(failed) > 5 else ""))
    if audit.get("verdict") == "fail":
        problems.append(f"{audit.get('flagged_consistent', '?')} of sailopt's own power figures "
                        "break Betz or the drag-device bound")
    for flag in result.get("flags", []):
        problems.append(f"FLAG: {flag}")
    for check in result.get("sweep_failed_checks", []) or []:
        problems.append(f"sweep: {check}")
    ver = result.get("verification")
    if isinstance(ver, dict) and ver.get("holds") is False:
        problems.append("the 3-D verification does not hold: "
                        + "; ".join(map(str, ver.get("reasons", []))))
    verified = []
    if result.get("kind") in ("design", "pareto") and status.lower() in GOOD_STATUS:
        if isinstance(ver, dict) and ver.get("holds") is True:
            verified.append("holds in the consistent 3-D model")
        elif not isinstance(ver, dict) and verified_aep_kWh(result) is None:
            flags.append("not verified in the consistent 3-D model")
    seed_flags = audit.get("flagged_seed_figures", 0)
    if seed_flags:
        flags.append(f"{seed_flags} of the seeds' figures break a physical bound (Betz or the "
                     "drag-device bound): flagged in the audit, not used by sailopt")
    bad_status = status.lower() not in GOOD_STATUS
    level = "failed" if (problems or bad_status) else ("flagged" if flags else "ok")
    word = {"ok": status.upper(), "flagged": f"{status.upper()}, WITH FLAGS",
            "failed": f"{status.upper()} — FAILED" if not bad_status else status.upper()}[level]
    if level == "failed" and bad_status and not problems:
        problems.append("the result is not a feasible, converged solution")
    return level, " — ".join([word, *problems, *flags, *(verified if level != "failed" else [])])


# --- headline -------------------------------------------------------------------------------------


def _q(result: dict, *path, default=None):
    node = result
    for key in path:
        if not isinstance(node, dict) or key not in node:
            return default
        node = node[key]
    return node


def _verification_rows(result: dict, design_aep_kWh: float | None,
                       verified_name: str = "AEP, verified in 3-D") -> list[tuple[str, str, str]]:
    """The verified (3-D) AEP with the design model's beside it, and the verification status."""
    from .verification_plots import status_text, verification_block

    ver = verified_aep_kWh(result)
    block = verification_block(result)
    if ver is None:
        mode = _q(result, "study", "verification")
        why = ("the study sets verification: none" if mode == "none"
               else "sailopt verify RESULT runs it")
        return [(verified_name, "not verified in 3-D yet", why),
                ("3-D verification", "not run", "a design is certified only once it holds "
                 "in the consistent 3-D model")]
    beside = ""
    if design_aep_kWh:
        beside = (f"design model {format_number(design_aep_kWh, ',.4g')} kWh "
                  f"({format_number(100 * (ver - design_aep_kWh) / design_aep_kWh, '+.1f')} %) · ")
    rows = [(verified_name, f"{format_number(ver, ',.4g')} kWh",
             beside + "steady runs in the consistent 3-D model, method of bins")]
    if block is not None:
        rows.append(("3-D verification", "holds" if block.get("holds") else "does NOT hold",
                     status_text(block).split(": ", 1)[1]))
    return rows


def _verified_power(result: dict) -> list[float]:
    block = result.get("verification")
    bins = block.get("bins") if isinstance(block, dict) else None
    return [float(b["electrical_power_W"]) for b in bins or []
            if isinstance(b, dict) and isinstance(b.get("electrical_power_W"), (int, float))]


def _design_headline(result: dict) -> list[tuple[str, str, str]]:
    k = result.get("kpis", {})
    aep = k.get("aep_J")
    power = k.get("power_per_bin_W") or []
    rated = max(power) if power else None
    aep_kWh = None if aep is None else aep / KWH_J
    rows = _verification_rows(result, aep_kWh)
    rows.insert(1, ("AEP, design model", _energy(aep),
                    f"{k.get('power_model', '?')} model, IEC 61400-12-1 method of bins"))
    if "aep_quasi_static_kWh" in k:
        rows.append(("AEP, quasi-static start",
                     f"{format_number(k['aep_quasi_static_kWh'], ',.4g')} kWh",
                     "the periodic homotopy's start"))
    ver, p3 = verified_aep_kWh(result), _verified_power(result)
    if rated and aep is not None:
        if ver is not None and p3 and max(p3) > 0:
            rows.append(("rated power", f"{format_number(max(p3), ',.4g')} W in 3-D",
                         f"design model {format_number(rated, ',.4g')} W; largest bin power"))
            rows.append(("capacity factor",
                         f"{format_number(ver / (max(p3) * HOURS_PER_YEAR / 1e3), '.3f')} in 3-D",
                         "design model "
                         f"{format_number(aep / (rated * HOURS_PER_YEAR * 3600.0), '.3f')}; "
                         "AEP / (rated power · 8760 h)"))
        else:
            rows.append(("rated power", f"{format_number(rated, ',.4g')} W", "largest bin power"))
            rows.append(("capacity factor",
                         format_number(aep / (rated * HOURS_PER_YEAR * 3600.0), ".3f"),
                         "AEP / (rated power · 8760 h)"))
    rows += _basin_rows(result)
    aero = result.get("aerodynamics")
    if isinstance(aero, dict):
        if "aep_over_scenarios" in k:
            rows.insert(2, ("AEP, nominal aerodynamics",
                            _energy(k.get("aep_nominal_J")),
                            f"the design model's AEP above is the {k['aep_over_scenarios']} "
                            "one over the aerodynamic scenarios"))
        rows.append(_worst_scenario_row(aero, "AEP, worst aerodynamic scenario"))
    rows += [("cost proxy", format_number(k.get("cost_proxy")), "cost units"),
             ("sails", format_value(_q(result, "design", "n_sails", "value")), ""),
             ("peak leg force", f"{format_number(k.get('peak_leg_force_N'), ',.4g')} N",
              "design force"),
             ("moving mass", f"{format_number(k.get('moving_mass_kg'), ',.4g')} kg", "")]
    return rows


def _worst_scenario_row(aero: dict, label: str) -> tuple[str, str, str]:
    """The worst aerodynamic scenario's AEP (or its status where it has none) of a scenario
    record (result.json ``aerodynamics``)."""
    worst = aero.get("worst_case_aep_J")
    return (label, _energy(worst) if worst is not None else str(next(
                (e.get("status") for e in aero.get("scenarios", [])
                 if e.get("name") == aero.get("worst_case_scenario")), "–")),
            f"{aero.get('worst_case_scenario', '?')}; hardware fixed, schedule re-optimised "
            "(table below)")


def _basin_rows(result: dict) -> list[tuple[str, str, str]]:
    """How confident the multi-start's answer is: how many starts reached the best basin, the
    best and second-best basins' objectives and how many failed (none without a record)."""
    starts = result.get("starts")
    if not isinstance(starts, list) or len(starts) < 2 or not all(
            isinstance(st, dict) and "basin" in st for st in starts):
        return []  # one start, or a result written before the basins were recorded
    b = basin_summary(starts)
    if not b["best"]:
        return []

    def objective(rec):
        value = rec.get("objective")
        if rec.get("unit") == "J" and isinstance(value, (int, float)):
            return f"{format_number(value / KWH_J, ',.6g')} kWh"
        return f"{format_value(value)} {rec.get('unit', '')}".strip()

    best, second = b["best"], b.get("second_best")
    detail = [f"best basin {objective(best)}"]
    if second:
        detail.append(f"second {objective(second)} ({second.get('n_starts', '?')} starts)")
    failed = b.get("failed") or []
    if failed:
        statuses = sorted({str(f.get("status")) for f in failed})
        detail.append(f"{len(failed)} failed ({', '.join(statuses)})")
    if result.get("starts_source"):
        detail.append(str(result["starts_source"]))
    return [("starts", f"{best.get('n_starts', '?')} of {b.get('n_starts', '?')} reached the "
             "best basin", "; ".join(detail))]


def _pareto_headline(result: dict) -> list[tuple[str, str, str]]:
    k = result.get("kpis", {})
    groups = front_groups(result.get("front", []))
    rows = _verification_rows(result, k.get("chosen_aep_kWh"),
                              "chosen design's AEP, verified in 3-D")
    rows[1:1] = [("chosen design's AEP, design model",
                  f"{format_number(k.get('chosen_aep_kWh'), ',.4g')} kWh",
                  "largest AEP per cost among the Pareto points")]
    aero = result.get("aerodynamics")
    if isinstance(aero, dict):
        rows.append(_worst_scenario_row(aero, "chosen design's AEP, worst aerodynamic scenario"))
    rows += [("chosen design's cost", format_number(k.get("chosen_cost")), "cost units"),
             ("points on the front", f"{k.get('n_points', '?')} budgets, {len(groups)} distinct "
              "designs", f"{k.get('n_dominated', 0)} dominated, {k.get('n_failed', 0)} failed")]
    return rows


def _sizing_headline(result: dict) -> list[tuple[str, str, str]]:
    k = result.get("kpis", {})
    rows = [("rated power", f"{format_number(k.get('rated_power_W'), ',.4g')} W",
             "N of seed 000 eq. 1")]
    for case, aep in (k.get("aep_seed_formula_kWh") or {}).items():
        bound = k.get("aep_consistent_bound_kWh", {}).get(case)
        rows.append((f"AEP, {case}",
                     f"{format_number(aep, ',.4g')} kWh seeds' formula (flagged) · "
                     f"{format_number(bound, ',.4g')} kWh consistent bound",
                     "capacity factor "
                     f"{format_number(k['capacity_factor_seed_formula'][case], '.3f')} · "
                     f"{format_number(k['capacity_factor_consistent_bound'][case], '.3f')}"))
    site = _q(result, "design", "site_mean_wind_speed")
    if isinstance(site, dict):
        rows.append(("site", f"{format_number(site['value'], '.3g')} m/s mean",
                     site.get("description", "")))
    for s in _q(result, "design", "sails_by_speed", default=[]) or []:
        rows.append((f"sails, {s['case']}",
                     f"{s['n_sails']} × D {format_number(s['outer_diameter_m'], '.3g')}"
                     f" m", f"seed area {format_number(s['seed_area_m2'], '.4g')} m²"))
    rows.append(("largest leg force", f"{format_number(k.get('max_leg_force_N'), ',.4g')} N",
                 "worst pose and case"))
    return rows


def _simulate_headline(result: dict) -> list[tuple[str, str, str]]:
    k = result.get("kpis", {})
    rows = [("mean electrical power", f"{format_number(k.get('mean_electrical_power_W'), '.4g')} W",
             f"at a mean wind of {format_number(k.get('mean_wind_m_s'), '.3g')} m/s (second half)"),
            ("drag-device bound", f"{format_number(k.get('drag_device_bound_W'), '.4g')} W",
             "(4/27)·C_D·½ρAv³ at the mean wind"),
            ("peak tilt", f"{format_number(k.get('peak_tilt_deg'), '.3g')} deg", ""),
            ("energy balance residual",
             f"{format_number(k.get('energy_balance_residual_J'), '.2g')} J",
             "wind work − PTO − friction − Δ energy")]
    if "qp_infeasible_fraction" in k:
        rows.append(("preload QP infeasible", format_number(k["qp_infeasible_fraction"], ".3g"),
                     f"of {k.get('control_steps', '?')} controller steps"))
    return rows


def _seed_headline(result: dict) -> list[tuple[str, str, str]]:
    claims = result.get("claims", [])
    flagged = result.get("audit", {}).get("flagged_seed_figures", 0)
    return [("seed claims reproduced", str(len(claims)), "each as printed and consistent"),
            ("seed figures breaking a bound", str(flagged), "Betz or the drag-device bound")]


HEADLINES = {"design": _design_headline, "pareto": _pareto_headline, "sizing": _sizing_headline,
             "simulate": _simulate_headline, "control": _simulate_headline,
             "seed_reproduction": _seed_headline}


def headline_rows(result: dict) -> list[tuple[str, str, str]]:
    """(quantity, value with unit, note) of the kind's key figures."""
    fn = HEADLINES.get(result.get("kind"))
    try:
        return fn(result) if fn else []
    except (KeyError, TypeError, ValueError):
        return []


def design_table(result: dict) -> list[list[str]]:
    """(quantity, value, unit) of a design's values, or of a Pareto result's chosen design."""
    from ..physics.station import DESIGN_UNITS

    design = result.get("design", {})
    if result.get("kind") == "pareto":
        chosen = design.get("chosen") or {}
        return [[n, format_number(v), DESIGN_UNITS.get(n, "")] for n, v in chosen.items()
                if isinstance(v, (int, float))]
    return [[n, format_value(q["value"]), q.get("unit", "")] for n, q in design.items()
            if isinstance(q, dict) and "value" in q]
