"""report.md and a self-contained report.html (figures embedded as base64) from a result.

Order of content, the answer first: the status in the first line (in words, and in colour in the
HTML: green feasible, amber flagged, red failed); the headline block (the kind's key figures with
units, the headline figure and, for a design, the design table); the other figures; the binding
constraints with their sensitivities; then every full table folded in ``<details>``.
``sailopt report DIR`` regenerates both from the files of a result directory."""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path

from ..studies.results import LOG_FOLDER, atomic_write_text, load_tables, to_json_text
from .headline import (
    HOURS_PER_YEAR,
    KWH_J,
    design_table,
    format_value,
    headline_rows,
    status_line,
    verified_aep_kWh,
)
from .tables import binding_table, constraint_state, folded_tables

__all__ = ["HOURS_PER_YEAR", "KWH_J", "caption", "constraint_state", "design_table",
           "figures_for", "headline_rows", "regenerate_report", "report_files", "report_html",
           "report_markdown", "status_line", "verified_aep_kWh"]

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
    "fig_pareto.png": "Pareto front AEP against cost, every point visible, the chosen design "
                      "ringed; repeated designs drawn once and counted",
    "fig_front_designs.png": "Design variables along the Pareto front (one panel per variable)",
    "fig_verification_power.png": "3-D verification: the steady 3-D power curve beside the design "
                                  "model's, both AEPs (method of bins), and each bin's deviation "
                                  "against the ±10 % criterion",
    "fig_verification_envelopes.png": "3-D verification envelopes of the steady, NTM and EOG "
                                      "runs (tilt, apparent incidence, leg force, stroke, leg "
                                      "length) against their limits; a red × marks a fall-over",
    "fig_orbits.png": "Periodic orbits per wind bin: tilt over one cycle and the windage schedule",
    "fig_fig4_maps.png": "Seed 000 Fig. 4: reaction forces and moments against wind direction and "
                         "tilt, as printed and consistent (quasi-static; one colour scale per "
                         "quantity)",
}
KIND_CAPTIONS = {
    ("sizing", "fig_power_curve.png"): "Power curves of the sized stations (seeds' formula and "
                                       "the consistent drag-device bound) and AEP per wind bin",
    ("pareto", "fig_power_curve.png"): "The chosen design's power curve against the drag-device "
                                       "bound, and its AEP per wind bin",
    ("pareto", "fig_station_3d.png"): "The chosen design at home and at the extreme tilt",
    ("pareto", "fig_verification_power.png"): "3-D verification of the chosen design: the steady "
                                              "3-D power curve beside the design model's, both "
                                              "AEPs, each bin's deviation against ±10 %",
    ("pareto", "fig_verification_envelopes.png"): "3-D verification envelopes of the chosen "
                                                  "design (steady, NTM and EOG runs) against "
                                                  "their limits; a red × marks a fall-over",
}
HEADLINE_FIGURE = {"design": "fig_power_curve.png", "sizing": "fig_power_curve.png",
                   "pareto": "fig_pareto.png", "simulate": "fig_timeseries.png",
                   "control": "fig_timeseries.png", "seed_reproduction": "fig_fig4_maps.png"}


def caption(kind: str | None, fname: str) -> str:
    """The caption of figure ``fname`` in a report of ``kind``."""
    return KIND_CAPTIONS.get((kind, fname), FIGURE_CAPTIONS.get(fname, fname))


# --- rendering ----------------------------------------------------------------------------------


def _md_table(header, rows) -> str:
    esc = [[str(x).replace("|", "\\|") for x in r] for r in rows]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in esc]
    return "\n".join(lines)


def _title(result: dict) -> str:
    return f"{result.get('study', {}).get('name', '?')} ({result.get('kind', '?')})"


def _split_figures(result: dict, figures: dict[str, bytes]):
    head = HEADLINE_FIGURE.get(result.get("kind"))
    if result.get("kind") == "design" and "fig_verification_power.png" in figures:
        head = "fig_verification_power.png"  # the verified power curve is the answer
    head = head if head in figures else None
    return head, [f for f in figures if f != head]


def report_markdown(result: dict, figures: dict[str, bytes], tables: dict | None = None) -> str:
    level, line = status_line(result)
    mark = {"ok": "", "flagged": "⚠ ", "failed": "✗ "}[level]
    parts = [f"**{mark}{line}**", "", f"# {_title(result)}", "",
             result.get("study", {}).get("description", "").strip()]
    head_rows = headline_rows(result)
    if head_rows:
        parts += ["", "## Headline", "", _md_table(["quantity", "value", "note"],
                                                   [list(r) for r in head_rows])]
    head_fig, other = _split_figures(result, figures)
    if head_fig:
        parts += ["", f"![{caption(result.get('kind'), head_fig)}]({head_fig})"]
    if result.get("kind") in ("design", "pareto"):
        rows = design_table(result)
        if rows:
            parts += ["", "## Design" + (" (chosen point)" if result["kind"] == "pareto" else ""),
                      "", _md_table(["quantity", "value", "unit"], rows)]
    claims = result.get("claims")
    if claims:
        parts += ["", "## Seed claims: as printed and consistent", "", _md_table(
            ["claim", "source", "paper", "as printed", "consistent", "unit", "verdict"],
            [[c["claim"], c["source"], format_value(c["paper"]),
              format_value(c["sailopt_as_printed"]), format_value(c["consistent_model"]),
              c["unit"], c["verdict"]] for c in claims])]
    if other:
        parts += ["", "## Figures", ""]
        for fname in other:
            parts += [f"![{caption(result.get('kind'), fname)}]({fname})", ""]
    header, rows, note = binding_table(result)
    parts += ["", "## Binding constraints and sensitivities", ""]
    parts += [_md_table(header, rows)] if rows else [f"_{note}_"]
    parts += ["", "## Full tables"]
    for name, header, rows, note in folded_tables(result, tables):
        parts += ["", "<details>", f"<summary>{name} ({len(rows)} rows)</summary>", ""]
        if note:
            parts += [f"_{note}_", ""]
        parts += [_md_table(header, rows), "", "</details>"]
    v = result.get("versions", {})
    parts += ["", f"_sailopt {v.get('sailopt', '?')}, casadi {v.get('casadi', '?')}, "
              f"python {v.get('python', '?')}_", ""]
    return "\n".join(parts)


def _html_table(header, rows, cls: str = "") -> str:
    h = html.escape
    out = [f"<table class='{cls}'><tr>" + "".join(f"<th>{h(c)}</th>" for c in header) + "</tr>"]
    for r in rows:
        first = str(r[0]) if r else ""
        rc = " class='bad'" if first in ("FAIL", "!!") else (
            " class='binding'" if first == "binding" else "")
        out.append(f"<tr{rc}>" + "".join(f"<td>{h(str(c))}</td>" for c in r) + "</tr>")
    out.append("</table>")
    return "".join(out)


def _img(fname: str, data: bytes, cap: str, cls: str = "") -> str:
    b64 = base64.b64encode(data).decode("ascii")
    c = html.escape(cap)
    return (f"<figure class='{cls}'><img alt='{c}' src='data:image/png;base64,{b64}'>"
            f"<figcaption>{c}</figcaption></figure>")


STYLE = (
    "body{font-family:sans-serif;max-width:1320px;margin:1em auto;padding:0 1em;color:#222}"
    "h1{font-size:22px;margin:.4em 0}h2{font-size:18px;margin:1.2em 0 .4em}"
    "table{border-collapse:collapse;font-size:13px;margin-bottom:1em}"
    "td,th{border:1px solid #ccc;padding:3px 6px;text-align:left;vertical-align:top}"
    "tr.bad td{background:#fde2e1}tr.binding td{background:#fff6d6}"
    ".status{font-size:16px;font-weight:bold;padding:8px 12px;border-radius:4px;margin:0}"
    ".status.ok{background:#e3f4e1;color:#1d5e20;border-left:6px solid #2e8b32}"
    ".status.flagged{background:#fff3cd;color:#7a5300;border-left:6px solid #e0a000}"
    ".status.failed{background:#fde2e1;color:#8b1111;border-left:6px solid #c62828}"
    ".headline{display:flex;gap:18px;align-items:flex-start}"
    ".headline .kpis{flex:0 0 430px}.headline .kpis table{width:100%}"
    ".headline figure{flex:1 1 auto;margin:0}.headline img{max-height:440px}"
    "img{max-width:100%}figure{margin:0 0 1em}figcaption{font-size:12px;color:#555}"
    "details{margin:.4em 0}summary{cursor:pointer;font-weight:bold}.note{color:#555;font-size:13px}"
    ".desc{color:#444;font-size:13px;margin:.3em 0 .6em}")


def report_html(result: dict, figures: dict[str, bytes], tables: dict | None = None) -> str:
    h = html.escape
    level, line = status_line(result)
    kind = result.get("kind")
    body = [f"<p class='status {level}' id='status'>{h(line)}</p>",
            f"<h1>{h(_title(result))}</h1>",
            f"<p class='desc'>{h(result.get('study', {}).get('description', ''))}</p>"]
    head_rows = headline_rows(result)
    head_fig, other = _split_figures(result, figures)
    kpi_html = _html_table(["quantity", "value", "note"], [list(r) for r in head_rows], "kpis") \
        if head_rows else ""
    design_rows = design_table(result) if kind in ("design", "pareto") else []
    if design_rows:
        kpi_html += (f"<table class='design'><tr><th colspan='3'>design"
                     f"{' (chosen point)' if kind == 'pareto' else ''}</th></tr>"
                     + "".join(f"<tr><td>{h(a)}</td><td>{h(b)}</td><td>{h(c)}</td></tr>"
                               for a, b, c in design_rows) + "</table>")
    fig_html = _img(head_fig, figures[head_fig], caption(kind, head_fig)) if head_fig else ""
    body.append(f"<section class='headline' id='headline'><div class='kpis'>{kpi_html}</div>"
                f"{fig_html}</section>")
    claims = result.get("claims")
    if claims:
        body.append("<h2>Seed claims: as printed and consistent</h2>" + _html_table(
            ["claim", "source", "paper", "as printed", "consistent", "unit", "verdict"],
            [[c["claim"], c["source"], format_value(c["paper"]),
              format_value(c["sailopt_as_printed"]), format_value(c["consistent_model"]),
              c["unit"], c["verdict"]] for c in claims]))
    if other:
        body.append("<h2>Figures</h2>")
        body += [_img(f, figures[f], caption(kind, f)) for f in other]
    header, rows, note = binding_table(result)
    body.append("<h2>Binding constraints and sensitivities</h2>")
    body.append(_html_table(header, rows) if rows else f"<p class='note'>{h(note)}</p>")
    body.append("<h2>Full tables</h2>")
    for name, header, rows, note in folded_tables(result, tables):
        body.append(f"<details><summary>{h(name)} ({len(rows)} rows)</summary>"
                    + (f"<p class='note'>{h(note)}</p>" if note else "")
                    + _html_table(header, rows) + "</details>")
    v = result.get("versions", {})
    body.append(f"<p class='note'>sailopt {h(str(v.get('sailopt', '?')))}, casadi "
                f"{h(str(v.get('casadi', '?')))}, python {h(str(v.get('python', '?')))}</p>")
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'>"
            f"<meta name='viewport' content='width=device-width'><title>{h(_title(result))}"
            f"</title><style>{STYLE}</style></head><body>{''.join(body)}</body></html>\n")


def figures_for(result: dict, tables: dict) -> dict[str, bytes]:
    """The figures of this study kind (none for kinds without figures yet)."""
    if result.get("kind") == "sizing" and "poses" in tables:
        from .sizing_plots import sizing_figures

        return sizing_figures(result, tables)
    if result.get("kind") == "design":
        from .simulate_plots import design_figures
        from .verification_plots import verification_figures

        return design_figures(result, tables) | verification_figures(result)
    if result.get("kind") == "pareto" and result.get("front"):
        from .pareto_plots import pareto_figures
        from .verification_plots import verification_figures

        return pareto_figures(result, tables) | verification_figures(result)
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


def with_search_log_starts(result: dict, tables: dict) -> dict:
    """``result`` with the kept sail count's starts read from the search log's
    ``log/starts`` table (``tables`` key), for the report's "starts" headline row: how many
    starts reached the best basin is the search's record, not a certified figure, and the
    report says so. Unchanged when result.json has its own record or there is no log."""
    header_rows = tables.get("log/starts")
    n_sails = (result.get("design") or {}).get("n_sails")
    n_sails = n_sails.get("value") if isinstance(n_sails, dict) else None
    if result.get("kind") != "design" or "starts" in result or not header_rows or n_sails is None:
        return result
    header, rows = header_rows
    starts = []
    for row in rows:
        rec = dict(zip(header, row, strict=True))
        if _as_int(rec.get("n_sails")) != n_sails:
            continue
        objective = rec.get("objective")
        starts.append({"start": _as_int(rec.get("start")), "status": str(rec.get("status")),
                       "objective": objective if isinstance(objective, float) else None,
                       "unit": str(rec.get("unit")), "basin": _as_int(rec.get("basin")),
                       "kept": str(rec.get("kept")) == "True"})
    return dict(result, starts=starts, starts_source="search log (log/starts.csv), not certified")


def _as_int(value):
    try:
        return int(float(value))
    except (TypeError, ValueError):
        return None


def report_files(result: dict, tables: dict) -> dict[str, bytes]:
    """All report files of a result, in memory (written with the rest of the bundle). The result
    goes through its JSON form first, so a report made now equals one regenerated later; the
    starts' basins come from the search log where result.json has none
    (:func:`with_search_log_starts`)."""
    result = with_search_log_starts(json.loads(to_json_text(result)), tables)
    figs = figures_for(result, tables)
    files = dict(figs)
    files["report.md"] = report_markdown(result, figs, tables).encode("utf-8")
    files["report.html"] = report_html(result, figs, tables).encode("utf-8")
    return files


def regenerate_report(result_dir: str | Path, out_dir: str | Path | None = None) -> list[Path]:
    """Rewrite the report files of an existing result directory (each file atomically), or,
    with ``out_dir``, write them there instead (created; the result folder is only read). An
    ``out_dir`` that holds another result's result.json is refused."""
    d = Path(result_dir)
    result = json.loads((d / "result.json").read_text(encoding="utf-8"))
    if not isinstance(result, dict):
        raise TypeError("result.json must hold a mapping")
    target = d if out_dir is None else Path(out_dir)
    if out_dir is not None and target.resolve() != d.resolve():
        if (target / "result.json").exists():
            from ..errors import StudyInputError

            raise StudyInputError("--out must not be another result folder (it holds "
                                  "result.json)", str(target))
        target.mkdir(parents=True, exist_ok=True)
    written = []
    tables = load_tables(d) | {f"log/{name}": table for name, table in
                               load_tables(d / LOG_FOLDER).items()}
    for name, data in report_files(result, tables).items():
        path = target / name
        if name.endswith(".png"):
            tmp = path.with_name(f".{name}.tmp")
            tmp.write_bytes(data)
            tmp.replace(path)
        else:
            atomic_write_text(path, data.decode("utf-8"))
        written.append(path)
    return written
