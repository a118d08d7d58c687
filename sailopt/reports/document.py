"""report.md and a self-contained report.html (figures embedded as base64) from a result.

Order of content: status and what failed; constraints with the binding ones first; the physics
audit with flagged lines marked; the design; the figures. ``sailopt report DIR`` regenerates both
from the files of a result directory."""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path

from ..studies.results import atomic_write_text, load_tables, to_json_text

FIGURE_CAPTIONS = {
    "fig_leg_forces.png": "Leg forces against wind direction, envelope over the tilts (quasi-static)",
    "fig_leg_lengths.png": "Leg lengths against wind direction with the stroke limits",
    "fig_station_3d.png": "The station at home and at the extreme tilt",
    "fig_timeseries.png": "Wind, windage, tilt, leg forces and power flows against time",
    "fig_control.png": "The controller: tilt in the wind plane, preload commands, return-moment "
                       "target",
    "fig_sweep.png": "Closed loop from cut-in to folding: peak tilt, tilt swing, mean power",
    "fig_power_curve.png": "Power curve against the drag-device bound, and AEP per wind bin",
    "fig_convergence.png": "IPOPT convergence of the final solve",
    "fig_pareto.png": "Pareto front AEP against cost, the chosen design marked",
    "fig_orbits.png": "Periodic orbits per wind bin: tilt over one cycle and the windage schedule",
    "fig_fig4_maps.png": "Seed 000 Fig. 4: reaction forces and moments against wind direction and "
                         "tilt, as printed and consistent (quasi-static)",
}


def _fmt(x) -> str:
    if x is None:
        return "–"
    if isinstance(x, float):
        return f"{x:.4g}"
    if isinstance(x, list):
        return ", ".join(_fmt(v) for v in x)
    return str(x)


def _relative_margin(c: dict) -> float:
    m = c.get("margin")
    if m is None:
        return float("inf")
    lim = c["upper"] if c["upper"] is not None else c["lower"]
    if lim is None:
        return float("inf")
    # relative to the limit, or to the value where the limit is zero (e.g. g(x) ≤ 0 rows)
    return m / max(abs(lim), abs(c["value"]), 1e-12)


def _sections(result: dict) -> list[tuple[str, list[str], list[list[str]]]]:
    """(title, header, rows) of every table in the report."""
    cons = sorted(result.get("constraints", []), key=_relative_margin)
    out = [("Constraints (binding first)", ["", "constraint", "value", "lower", "upper", "unit",
                                           "relative margin"],
            [["ok" if c["satisfied"] else "FAIL", c["name"], _fmt(c["value"]), _fmt(c["lower"]),
              _fmt(c["upper"]), c["unit"], _fmt(_relative_margin(c))] for c in cons])]
    audit = result.get("audit", {})
    out.append((f"Physics audit — verdict: {audit.get('verdict', '–')}",
                ["", "figure", "source", "reference area", "area m²", "C_P", "Betz", "C_D",
                 "(4/27)·C_D", "flags"],
                [["!!" if ln["flags"] else "", ln["figure"], ln["source"], ln["area_name"],
                  _fmt(ln["area_m2"]), _fmt(ln["power_coefficient"]), _fmt(ln["betz_limit"]),
                  _fmt(ln["drag_coefficient"]), _fmt(ln["drag_bound"]), "; ".join(ln["flags"])]
                 for ln in audit.get("lines", [])]))
    kpis = result.get("kpis", {})
    if kpis:
        out.append(("Key figures", ["quantity", "value"],
                    [[k, _fmt(v)] for k, v in kpis.items() if not isinstance(v, dict)]))
    design_rows = []
    for name, q in result.get("design", {}).items():
        if isinstance(q, dict) and "value" in q:
            design_rows.append([name, _fmt(q["value"]), q.get("unit", ""),
                                q.get("description", "")])
    out.append(("Design", ["quantity", "value", "unit", "note"], design_rows))
    sails = result.get("design", {}).get("sails_by_speed")
    if sails:
        keys = list(sails[0])
        out.append(("Sails by case", keys, [[_fmt(s[k]) for k in keys] for s in sails]))
    claims = result.get("claims")
    if claims:
        out.insert(0, ("Seed claims: as printed and consistent",
                       ["claim", "source", "paper", "as printed", "consistent", "unit", "verdict"],
                       [[c["claim"], c["source"], _fmt(c["paper"]), _fmt(c["sailopt_as_printed"]),
                         _fmt(c["consistent_model"]), c["unit"], c["verdict"]] for c in claims]))
    starts = result.get("starts")
    if starts and len(starts) > 1:
        kept = next(st["objective"] for st in starts if st["kept"])

        def below_kept(value):
            # relative, so that starts that reached the same optimum read as ~1e-12
            return "" if value is None or not kept else f"{(value - kept) / abs(kept):.2e}"

        out.append(("Starts (the optimum is local: one row per start design)",
                    ["start", "IPOPT status", "objective", "unit", "relative to kept", "kept"],
                    [[str(st["start"]), st["status"], _fmt(st["objective"]), st["unit"],
                      below_kept(st["objective"]), "yes" if st["kept"] else ""]
                     for st in starts]))
    solver = result.get("solver", {})
    out.append(("Solver", ["item", "value"], [[k, _fmt(v)] for k, v in solver.items()]))
    return out


def _md_table(header, rows) -> str:
    esc = [[str(x).replace("|", "\\|") for x in r] for r in rows]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in esc]
    return "\n".join(lines)


def _headline(result: dict) -> str:
    study = result.get("study", {})
    status = result.get("status", "unknown")
    failed = [c["name"] for c in result.get("constraints", []) if not c["satisfied"]]
    text = f"status: **{status}**"
    if failed:
        text += " — failed: " + "; ".join(failed)
    for flag in result.get("flags", []):
        text += f" — **!! FLAG: {flag}**"
    flagged = result.get("audit", {}).get("flagged_seed_figures", 0)
    if flagged:
        text += (f" — {flagged} line(s) of the seeds' figures break a physical bound and are "
                 "flagged below")
    return f"{study.get('name', '?')} ({result.get('kind', '?')})", text


def report_markdown(result: dict, figures: dict[str, bytes]) -> str:
    title, headline = _headline(result)
    parts = [f"# {title}", "", headline, "", result.get("study", {}).get("description", "")]
    for name, header, rows in _sections(result):
        parts += ["", f"## {name}", "", _md_table(header, rows)]
    if figures:
        parts += ["", "## Figures", ""]
        for fname in figures:
            parts += [f"![{FIGURE_CAPTIONS.get(fname, fname)}]({fname})", ""]
    v = result.get("versions", {})
    parts += ["", f"_sailopt {v.get('sailopt', '?')}, casadi {v.get('casadi', '?')}, "
              f"python {v.get('python', '?')}_", ""]
    return "\n".join(parts)


def report_html(result: dict, figures: dict[str, bytes]) -> str:
    title, headline = _headline(result)
    h = html.escape
    body = [f"<h1>{h(title)}</h1>",
            f"<p class='status'>{h(headline).replace('**', '')}</p>",
            f"<p>{h(result.get('study', {}).get('description', ''))}</p>"]
    for name, header, rows in _sections(result):
        body.append(f"<h2>{h(name)}</h2><table><tr>" + "".join(f"<th>{h(c)}</th>" for c in header)
                    + "</tr>")
        for r in rows:
            cls = " class='bad'" if r and r[0] in ("FAIL", "!!") else ""
            body.append(f"<tr{cls}>" + "".join(f"<td>{h(str(c))}</td>" for c in r) + "</tr>")
        body.append("</table>")
    if figures:
        body.append("<h2>Figures</h2>")
        for fname, data in figures.items():
            b64 = base64.b64encode(data).decode("ascii")
            cap = h(FIGURE_CAPTIONS.get(fname, fname))
            body.append(f"<figure><img alt='{cap}' src='data:image/png;base64,{b64}'>"
                        f"<figcaption>{cap}</figcaption></figure>")
    style = ("body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
             "table{border-collapse:collapse;font-size:13px;margin-bottom:1em}"
             "td,th{border:1px solid #ccc;padding:3px 6px;text-align:left}"
             "tr.bad td{background:#fde2e1}.status{font-size:16px}img{max-width:100%}")
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{h(title)}</title>"
            f"<style>{style}</style></head><body>{''.join(body)}</body></html>\n")


def figures_for(result: dict, tables: dict) -> dict[str, bytes]:
    """The figures of this study kind (none for kinds without figures yet)."""
    if result.get("kind") == "sizing" and "poses" in tables:
        from .sizing_plots import sizing_figures

        return sizing_figures(result, tables)
    if result.get("kind") == "design":
        from .simulate_plots import design_figures

        return design_figures(result, tables)
    if result.get("kind") == "pareto" and result.get("front"):
        from .simulate_plots import pareto_png

        return {"fig_pareto.png": pareto_png(result, tables)}
    if result.get("kind") == "control" and "control_log" in tables:
        from .simulate_plots import control_figures

        return control_figures(result, tables)
    if result.get("kind") == "simulate" and "timeseries" in tables:
        from .simulate_plots import simulate_figures

        return simulate_figures(result, tables)
    if result.get("kind") == "seed_reproduction" and "fig4_maps" in tables:
        from .seed_plots import seed_figures

        return seed_figures(result, tables)
    return {}


def report_files(result: dict, tables: dict) -> dict[str, bytes]:
    """All report files of a result, in memory (written with the rest of the bundle). The result
    goes through its JSON form first, so a report made now equals one regenerated later."""
    result = json.loads(to_json_text(result))
    figs = figures_for(result, tables)
    files = dict(figs)
    files["report.md"] = report_markdown(result, figs).encode("utf-8")
    files["report.html"] = report_html(result, figs).encode("utf-8")
    return files


def regenerate_report(result_dir: str | Path) -> list[Path]:
    """Rewrite the report files of an existing result directory (each file atomically)."""
    d = Path(result_dir)
    result = json.loads((d / "result.json").read_text(encoding="utf-8"))
    if not isinstance(result, dict):
        raise TypeError("result.json must hold a mapping")
    written = []
    for name, data in report_files(result, load_tables(d)).items():
        path = d / name
        if name.endswith(".png"):
            tmp = path.with_name(f".{name}.tmp")
            tmp.write_bytes(data)
            tmp.replace(path)
        else:
            atomic_write_text(path, data.decode("utf-8"))
        written.append(path)
    return written
