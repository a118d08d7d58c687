"""The tables of a report: constraint rows (failed, binding, then by margin) with their
sensitivities, and every full table that the report folds in ``<details>``."""

from __future__ import annotations

import math

from ..problems.design.starts import basin_summary
from .front import front_groups
from .headline import HOURS_PER_YEAR, KWH_J, design_table, format_number, format_value

BINDING_REL = 1e-6
"""A satisfied row whose margin is at most this fraction of its limit (of 1 where the limit is 0)
counts as binding (active)."""


# --- constraints --------------------------------------------------------------------------------


def constraint_state(c: dict) -> tuple[str, float | None]:
    """("FAIL" | "binding" | "ok", relative margin or None). The relative margin is the margin
    over the limit; a row whose limit is 0 (g(x) ≤ 0) has none (its margin is shown in its unit).
    A satisfied row within the solver's tolerance of its limit is binding, margin 0."""
    if not c.get("satisfied", True):
        return "FAIL", None
    m = c.get("margin")
    lim = c["upper"] if c.get("upper") is not None else c.get("lower")
    if m is None or lim is None:
        return "ok", None
    scale = abs(lim) if lim != 0 else 1.0
    if m <= BINDING_REL * scale:
        return "binding", 0.0
    return "ok", (m / abs(lim) if lim != 0 else None)


def _constraint_sort_key(c: dict):
    state, rel = constraint_state(c)
    order = {"FAIL": 0, "binding": 1, "ok": 2}[state]
    m = c.get("margin")
    return (order, rel if rel is not None else math.inf,
            m if isinstance(m, (int, float)) else math.inf)


def _margin_text(c: dict) -> str:
    state, _ = constraint_state(c)
    m = c.get("margin")
    if m is None:
        return "–"
    if state == "binding":
        return "0 (at the limit)"
    if state == "FAIL":
        return f"violated by {format_number(-m)} {c.get('unit', '')}".strip()
    return f"{format_number(m)} {c.get('unit', '')}".strip()


def _constraint_rows(cons: list[dict], sens: dict[str, str]) -> list[list[str]]:
    rows = []
    for c in sorted(cons, key=_constraint_sort_key):
        state, rel = constraint_state(c)
        rows.append([state, c["name"], format_value(c["value"]), format_value(c.get("lower")),
                     format_value(c.get("upper")), c.get("unit", ""), _margin_text(c),
                     "–" if rel is None else format_number(rel, ".3g"), sens.get(c["name"], "")])
    return rows


def _sensitivity_text(s: dict) -> str:
    value, unit = s.get("d_objective_d_limit"), str(s.get("unit", ""))
    if value is None:
        return "–"
    if unit.startswith("J per "):
        return f"{format_number(value / KWH_J, '.4g')} kWh per {unit[6:]}"
    return f"{format_number(value)} {unit}"


# --- sections -----------------------------------------------------------------------------------


def _aep_bin_rows(result: dict, tables: dict) -> list[list[str]] | None:
    """Per bin of a design: wind speed, probability and hours a year the method of bins gives it,
    power, AEP share (kWh)."""
    table = tables.get("aep_per_bin")
    if not table or not table[1]:
        return None
    header, rows = table
    try:
        from ..config.loader import parse_study_dict
        from ..studies import build
        from ..studies.sizing import bin_probabilities

        study = parse_study_dict(result["study"], "result.json")
        speeds = [float(r[header.index("wind_speed_m_s")]) for r in rows]
        import numpy as np

        prob = bin_probabilities(np.asarray(speeds), build.site_cdf(study.site))
    except Exception:  # noqa: BLE001 - a report never fails on an old or foreign result
        prob = None
    out = []
    for i, r in enumerate(rows):
        p = None if prob is None else float(prob[i])
        out.append([format_number(float(r[header.index("wind_speed_m_s")])),
                    "–" if p is None else format_number(p, ".4g"),
                    "–" if p is None else format_number(p * HOURS_PER_YEAR, ",.1f"),
                    format_number(float(r[header.index("power_W")]), ".4g"),
                    format_number(float(r[header.index("aep_share_J")]) / KWH_J, ".4g")])
    return out


def aero_tables(result: dict) -> list[tuple]:
    """(title, header, rows, note) of a design's AEP under each named aerodynamic scenario and
    its sensitivity to each constant of the fitted model (none for the ring_wing model); a
    Pareto result's are its chosen design's."""
    aero = result.get("aerodynamics")
    if not isinstance(aero, dict):
        return []
    whose = ""
    if result.get("kind") == "pareto":
        chosen = result.get("design", {}).get("chosen_point", {})
        whose = f"Chosen design (point {chosen.get('value', '?')}): "
    out = []
    rows = []
    for e in aero.get("scenarios", []):
        consts = e.get("constants", {})
        aep = e.get("aep_kWh")
        rows.append([e.get("name", "?"), "–" if aep is None else format_number(aep, ",.4g"),
                     str(e.get("status", "?")),
                     format_number(e.get("static_overload_N") or 0.0, ",.4g"),
                     *(format_number(consts.get(k), ".4g") for k in (
                         "lift_slope_factor", "vortex_lift_coefficient",
                         "zero_lift_drag_coefficient", "oswald_efficiency")),
                     e.get("description", "")])
    exp, worst = aero.get("expected_aep_J"), aero.get("worst_case_aep_J")
    note = (f"{aero.get('basis', '')}; expected (equally likely) "
            f"{'–' if exp is None else format_number(exp / KWH_J, ',.4g') + ' kWh'}, worst case "
            f"{'–' if worst is None else format_number(worst / KWH_J, ',.4g') + ' kWh'} "
            f"({aero.get('worst_case_scenario', '?')}); design optimised for the "
            f"{aero.get('objective', '?')} AEP; static overload: the scenario's pose loads "
            "beyond the design's static leg-force envelope (no schedule changes them)")
    out.append((f"{whose}AEP per aerodynamic scenario (fitted model: "
                f"{aero.get('stall_model', '?')} stall model)",
                ["scenario", "AEP kWh", "status", "static overload N", "k_L", "K_v", "C_D0",
                 "e", "what"], rows, note))
    sens = result.get("aero_sensitivities") or []
    if sens:
        title = "sensitivity of the objective to each aerodynamic constant"
        periodic = result.get("study", {}).get("power_model") == "periodic"
        source = ("the least-squares multipliers of its KKT conditions (the periodic optimum "
                  "is not re-solved)" if periodic else "the NLP's multipliers")
        out.append((f"{whose}{title}" if whose else title.capitalize(),
                    ["constant", "value", "d objective / d constant", "unit", "elasticity"],
                    [[r.get("constant", "?"), format_number(r.get("value"), ".6g"),
                      format_number(r.get("d_objective_d_constant"), ".4g"), r.get("unit", ""),
                      "–" if r.get("elasticity") is None
                      else format_number(r["elasticity"], ".3g")] for r in sens],
                    f"∂L/∂c at the optimum from {source} (envelope theorem: the optimum's "
                    "change, the whole design re-optimised); elasticity (c/AEP) dAEP/dc"))
    return out


def folded_tables(result: dict, tables: dict | None = None):
    """(title, header, rows, note) of every full table, folded in the report.

    Parameters
    ----------
    result : dict
        The result (result.json).
    tables : dict, optional
        The result folder's CSV tables by name (header and rows).

    Returns
    -------
    list of tuple
        (title, header, rows, note) per table, rows as text.
    """
    tables = tables or {}
    sens = {s["constraint"]: _sensitivity_text(s) for s in result.get("sensitivities", [])
            if isinstance(s, dict) and "constraint" in s}
    out = []
    cons = result.get("constraints", [])
    if cons:
        out.append(("All constraints (failed, binding, then by margin)",
                    ["", "constraint", "value", "lower", "upper", "unit", "margin",
                     "relative margin", "sensitivity"], _constraint_rows(cons, sens), ""))
    audit = result.get("audit", {})
    if audit.get("lines"):
        out.append((f"Physics audit — sailopt's own figures: {audit.get('verdict', '–')} "
                    f"({audit.get('flagged_consistent', 0)} flagged); the seeds' figures: "
                    f"{audit.get('flagged_seed_figures', 0)} flagged",
                    ["", "figure", "source", "reference area", "area m²", "C_P", "Betz", "C_D",
                     "(4/27)·C_D", "flags"],
                    [["!!" if ln["flags"] else "", ln["figure"], ln["source"], ln["area_name"],
                      format_value(ln["area_m2"]), format_value(ln["power_coefficient"]),
                      format_value(ln["betz_limit"]), format_value(ln["drag_coefficient"]),
                      format_value(ln["drag_bound"]), "; ".join(ln["flags"])]
                     for ln in audit["lines"]],
                    "!! rows break a bound; the verdict counts sailopt's own figures only "
                    "(the seeds' are reported, flagged, not hidden)"))
    bins = _aep_bin_rows(result, tables)
    if bins:
        out.append(("AEP per wind bin (IEC 61400-12-1 method of bins)",
                    ["wind speed m/s", "probability", "hours per year h", "power W", "AEP kWh"],
                    bins, "probability: the fraction of the year the bin's power counts for"))
    out += aero_tables(result)
    from .verification_plots import TABLE_HEADER, verification_rows

    ver_rows = verification_rows(result)
    if ver_rows:
        out.append(("3-D verification runs (steady per bin, then NTM and EOG)", TABLE_HEADER,
                    ver_rows, "steady: settled runs at each bin's speed with the design's own "
                    "control; leg length: the smallest and largest over the run"))
    kpis = result.get("kpis", {})
    if kpis:
        out.append(("Key figures", ["quantity", "value"],
                    [[k, format_value(v)] for k, v in kpis.items() if not isinstance(v, dict)], ""))
    rows = design_table(result)
    if rows and result.get("kind") != "pareto":
        out.append(("Design", ["quantity", "value", "unit"], rows, ""))
    sails = result.get("design", {}).get("sails_by_speed")
    if sails:
        keys = list(sails[0])
        out.append(("Sails by case", keys, [[format_value(s[k]) for k in keys] for s in sails], ""))
    front = result.get("front")
    if front:
        out.append(("Front, one row per distinct design",
                    ["budgets ε", "points", "label", "sails", "AEP kWh", "cost", "status"],
                    [[_eps_range(front, g), str(len(g)), front[g[0]].get("label", ""),
                      format_value(front[g[0]].get("n_sails")),
                      format_number((front[g[0]].get("aep_J") or math.nan) / KWH_J, ".5g"),
                      format_number(front[g[0]].get("cost")), front[g[0]].get("status", "")]
                     for g in front_groups(front)],
                    "budgets that gave the same design (the budget does not bind there) are "
                    "one row"))
    starts = result.get("starts")
    if starts and len(starts) > 1:
        kept = next((st["objective"] for st in starts if st.get("kept")), None)

        def below_kept(value):
            # relative, so that starts that reached the same optimum read as ~1e-12
            return "" if value is None or not kept else f"{(value - kept) / abs(kept):.2e}"

        def objective(st):
            if st.get("unit") == "J" and st.get("objective") is not None:
                return format_number(st["objective"] / KWH_J, ".6g"), "kWh"
            return format_value(st.get("objective")), st.get("unit", "")

        # results written before the basins were recorded have no basin column
        basins = any("basin" in st for st in starts)
        summary = basin_summary(starts) if basins else None
        out.append(("Starts (the optimum is local: one row per start design)",
                    ["start", "IPOPT status", "objective", "unit", "relative to kept",
                     *(["basin"] if basins else []), "kept"],
                    [[str(st["start"]), st["status"], *objective(st),
                      below_kept(st["objective"]),
                      *([format_value(st.get("basin")) if st.get("basin") is not None else "failed"]
                        if basins else []), "yes" if st.get("kept") else ""]
                     for st in starts], summary.get("summary", "") if summary else ""))
    solver = result.get("solver", {})
    if solver:
        out.append(("Solver", ["item", "value"],
                    [[k, _solver_value(k, v)] for k, v in solver.items()], ""))
    return out


def _eps_range(front: list[dict], group: list[int]) -> str:
    eps = [front[i].get("epsilon") for i in group]
    if len(eps) == 1:
        return format_value(eps[0])
    return f"{format_value(eps[0])} … {format_value(eps[-1])}"


def _solver_value(key: str, value) -> str:
    if key == "stages" and isinstance(value, list):
        return "; ".join(f"{s.get('stage', '?')}: {s.get('status', '?')}, "
                         f"{s.get('iterations', '?')} iterations" for s in value
                         if isinstance(s, dict))
    return format_value(value)


def binding_table(result: dict) -> tuple[list[str], list[list[str]], str]:
    """The binding (and failed) constraint rows and every sensitivity, largest first.

    Parameters
    ----------
    result : dict
        The result (result.json).

    Returns
    -------
    header : list of str
        The column names.
    rows : list of list of str
        One row per binding or failed constraint, then the sensitivities of rows not listed.
    note : str
        What an empty table means ("" when there are rows).
    """
    sens_list = [s for s in result.get("sensitivities", []) if isinstance(s, dict)]
    sens = {s["constraint"]: _sensitivity_text(s) for s in sens_list if "constraint" in s}
    cons = {c["name"]: c for c in result.get("constraints", [])}
    rows = [r for r in _constraint_rows(list(cons.values()), sens) if r[0] in ("FAIL", "binding")]
    named = {r[1] for r in rows}
    for s in sorted(sens_list, key=lambda s: -abs(s.get("d_objective_d_limit") or 0.0)):
        if s.get("constraint") not in named:
            rows.append(["binding", s["constraint"], "", "", "", "", "0 (at the limit)", "0",
                         _sensitivity_text(s)])
    header = ["", "constraint", "value", "lower", "upper", "unit", "margin", "relative margin",
              "sensitivity d objective / d limit"]
    note = ("" if rows else "no constraint is binding") if result.get("constraints") or sens_list \
        else "this result has no constraint rows"
    return header, rows, note
