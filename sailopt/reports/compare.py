"""``sailopt compare``: key figures, design values and power curves of several results side by
side, as a terminal table and a self-contained HTML page with the power curves overlaid. Works
across kinds where the fields exist: a design, a Pareto result's chosen point, a sizing result's
sized stations (the seeds' formula and the consistent bound), a simulation's mean power."""

from __future__ import annotations

import base64
import html
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import StudyInputError
from ..studies.results import atomic_write_text, load_tables
from .figures import new_figure, png_bytes
from .headline import HOURS_PER_YEAR, KWH_J, status_line

DESIGN_ROWS = ("n_sails", "outer_diameter_m", "inner_diameter_m", "section_height_m",
               "mast_length_m", "upper_side_m", "lower_side_m", "platform_height_m",
               "stiffness_N_m", "damping_N_s_m", "leg_force_design_N")


@dataclass
class Entry:
    """One column of the comparison: a result (or one sized station of a sizing result)."""

    label: str
    kind: str
    status: str
    values: dict[str, tuple[float | str | None, str]] = field(default_factory=dict)
    curves: list[tuple[str, np.ndarray, np.ndarray]] = field(default_factory=list)
    """(label, wind speed at the reference height m/s, power W)."""


def _read(path: Path) -> tuple[dict, dict]:
    if not (path / "result.json").is_file():
        raise StudyInputError("no result.json in this folder (not a result of 'sailopt run')",
                              str(path))
    try:
        result = json.loads((path / "result.json").read_text(encoding="utf-8"))
        if not isinstance(result, dict):
            raise ValueError("result.json does not hold a mapping")
        return result, load_tables(path)
    except (OSError, ValueError) as exc:
        raise StudyInputError(f"result.json is not a usable sailopt result ({exc})",
                              str(path)) from None


def _cf(aep_J, rated_W):
    if aep_J is None or not rated_W:
        return None
    return aep_J / (rated_W * HOURS_PER_YEAR * 3600.0)


def _design_values(values: dict) -> dict[str, tuple]:
    from ..physics.station import DESIGN_UNITS

    out = {}
    for name in DESIGN_ROWS:
        if name in values:
            v = values[name]
            v = v["value"] if isinstance(v, dict) else v
            out[name] = (v, DESIGN_UNITS.get(name, "-"))
    return out


def entries_of(path: Path) -> list[Entry]:
    """The comparison columns of one result folder."""
    result, tables = _read(path)
    name = str(result.get("study", {}).get("name", path.name))
    kind = str(result.get("kind", "?"))
    status = status_line(result)[1].split(" — ")[0]
    k = result.get("kpis", {})
    if kind == "design":
        e = Entry(name, kind, status)
        power = k.get("power_per_bin_W") or []
        rated = max(power) if power else None
        e.values |= {"AEP": (k.get("aep_kWh"), "kWh"), "rated power": (rated, "W"),
                     "capacity factor": (_cf(k.get("aep_J"), rated), "-"),
                     "cost proxy": (k.get("cost_proxy"), "cost units"),
                     "moving mass": (k.get("moving_mass_kg"), "kg"),
                     "power model": (k.get("power_model"), "")}
        e.values |= _design_values(result.get("design", {}))
        table = tables.get("aep_per_bin")
        if table and table[1]:
            h, rows = table
            v = np.array([float(r[h.index("wind_speed_m_s")]) for r in rows])
            p = np.array([float(r[h.index("power_W")]) for r in rows])
            e.curves.append((name, v, p))
        return [e]
    if kind == "pareto":
        from .pareto_plots import chosen_bins

        e = Entry(f"{name} (chosen point)", kind, status)
        data = chosen_bins(result)
        rated = float(np.max(data[1])) if data is not None else None
        e.values |= {"AEP": (k.get("chosen_aep_kWh"), "kWh"), "rated power": (rated, "W"),
                     "capacity factor": (_cf((k.get("chosen_aep_kWh") or 0) * KWH_J, rated), "-"),
                     "cost proxy": (k.get("chosen_cost"), "cost units")}
        chosen = result.get("design", {}).get("chosen_point", {}).get("value")
        values = dict(result.get("design", {}).get("chosen") or {})
        if chosen is not None:
            values["n_sails"] = result["front"][chosen].get("n_sails")
        e.values |= _design_values(values)
        if data is not None:
            e.curves.append((e.label, data[0], data[1]))
        return [e]
    if kind == "sizing":
        out = []
        sails = {s["case"]: s for s in result.get("design", {}).get("sails_by_speed", [])}
        table = tables.get("power_curve")
        for case in k.get("aep_seed_formula_kWh") or {}:
            for model, key, cf_key, column in (
                    ("seeds' formula", "aep_seed_formula_kWh", "capacity_factor_seed_formula",
                     "power_seed_formula_W"),
                    ("consistent bound", "aep_consistent_bound_kWh",
                     "capacity_factor_consistent_bound", "power_consistent_bound_W")):
                e = Entry(f"{name} [{case}, {model}]", kind, status)
                e.values |= {"AEP": (k[key][case], "kWh"),
                             "rated power": (k.get("rated_power_W"), "W"),
                             "capacity factor": (k[cf_key][case], "-")}
                s = sails.get(case)
                if s:
                    e.values |= {"n_sails": (s["n_sails"], "-"),
                                 "outer_diameter_m": (s["outer_diameter_m"], "m"),
                                 "inner_diameter_m": (s["inner_diameter_m"], "m"),
                                 "section_height_m": (s["section_height_m"], "m")}
                if table and table[1]:
                    h, rows = table
                    sel = [r for r in rows if r[h.index("case")] == case]
                    e.curves.append((e.label,
                                     np.array([float(r[h.index("wind_speed_m_s")]) for r in sel]),
                                     np.array([float(r[h.index(column)]) for r in sel])))
                out.append(e)
        return out or [Entry(name, kind, status)]
    e = Entry(name, kind, status)
    if "mean_electrical_power_W" in k:
        e.values |= {"mean electrical power": (k["mean_electrical_power_W"], "W"),
                     "mean wind": (k.get("mean_wind_m_s"), "m/s"),
                     "peak tilt": (k.get("peak_tilt_deg"), "deg")}
        sweep = tables.get("sweep")
        if sweep and sweep[1]:
            h, rows = sweep
            e.curves.append((f"{name} (closed-loop sweep)",
                             np.array([float(r[h.index("wind_speed_m_s")]) for r in rows]),
                             np.array([float(r[h.index("mean_electrical_power_W")])
                                       for r in rows])))
        elif k.get("mean_wind_m_s") is not None:
            e.curves.append((f"{name} (one run)", np.array([k["mean_wind_m_s"]]),
                             np.array([k["mean_electrical_power_W"]])))
    return [e]


def _cell(value) -> str:
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return str(value)
        text = f"{value:,.4g}" if abs(value) >= 1e4 else f"{value:.4g}"
        return text[1:] if text.startswith("-") and float(value) == 0 else text
    return str(value)


def comparison_rows(entries: list[Entry]) -> tuple[list[str], list[list[str]]]:
    """(header, rows): one row per quantity any entry has, one column per entry."""
    names: dict[str, str] = {}
    for e in entries:
        for q, (_v, unit) in e.values.items():
            names.setdefault(q, unit)
    header = ["quantity", "unit", *[e.label for e in entries]]
    rows = [["kind", "", *[e.kind for e in entries]],
            ["status", "", *[e.status for e in entries]]]
    for q, unit in names.items():
        rows.append([q, unit, *[_cell(e.values.get(q, (None, ""))[0]) for e in entries]])
    return header, rows


def terminal_table(entries: list[Entry], width: int = 24) -> str:
    """The comparison as fixed-width text; columns whose label is longer than ``width`` are
    numbered, with the labels listed above the table."""
    header, rows = comparison_rows(entries)
    legend = []
    if any(len(e.label) > width for e in entries):
        legend = [f"[{i}] {e.label}" for i, e in enumerate(entries, 1)] + [""]
        header = header[:2] + [f"[{i}]" for i in range(1, len(entries) + 1)]
    cols = [[h] + [r[i] for r in rows] for i, h in enumerate(header)]
    widths = [min(max(len(c) for c in col), 26 if i == 0 else width) for i, col in
              enumerate(cols)]
    widths = [max(w, 1) for w in widths]

    def line(cells):
        return "  ".join(str(c)[:w].ljust(w) for c, w in zip(cells, widths, strict=True))

    out = [*legend, line(header), "  ".join("-" * w for w in widths)]
    out += [line(r) for r in rows]
    return "\n".join(out)


def power_curves_png(entries: list[Entry]) -> bytes | None:
    curves = [c for e in entries for c in e.curves if c[1].size]
    if not curves:
        return None
    fig, ax = new_figure(8.5, 4.6)
    for label, v, p in curves:
        style = "o" if v.size == 1 else ("--" if "consistent bound" in label else "-")
        ax.plot(v, np.maximum(p, 1e-3), style, marker="o" if v.size < 40 else None, ms=3,
                label=label)
    ax.set_yscale("log")
    ax.set_xlabel("wind speed at reference height (m/s)")
    ax.set_ylabel("power (W, log scale)")
    ax.set_title("power curves overlaid", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return png_bytes(fig)


def compare_html(entries: list[Entry], sources: list[str]) -> str:
    """The self-contained comparison page (the figure embedded as base64)."""
    h = html.escape
    header, rows = comparison_rows(entries)
    table = ("<table><tr>" + "".join(f"<th>{h(c)}</th>" for c in header) + "</tr>"
             + "".join("<tr>" + "".join(f"<td>{h(str(c))}</td>" for c in r) + "</tr>"
                       for r in rows) + "</table>")
    fig = power_curves_png(entries)
    img = "" if fig is None else (
        f"<figure><img alt='power curves overlaid' src='data:image/png;base64,"
        f"{base64.b64encode(fig).decode('ascii')}'><figcaption>Power curves overlaid (design: "
        "cycle-mean electrical power per bin; Pareto: the chosen point; sizing: seeds' formula "
        "solid, consistent drag-device bound dashed; simulation: mean power)</figcaption>"
        "</figure>")
    style = ("body{font-family:sans-serif;max-width:1320px;margin:1em auto;padding:0 1em;"
             "color:#222}table{border-collapse:collapse;font-size:13px;margin-bottom:1em}"
             "td,th{border:1px solid #ccc;padding:3px 6px;text-align:left}img{max-width:100%}"
             "figcaption{font-size:12px;color:#555}")
    src = "".join(f"<li>{h(s)}</li>" for s in sources)
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>sailopt compare</title>"
            f"<style>{style}</style></head><body><h1>Comparison of {len(sources)} results</h1>"
            f"<ul>{src}</ul>{table}{img}</body></html>\n")


def compare(paths: list[str | Path], html_path: str | Path | None) -> tuple[str, Path | None]:
    """Compare result folders.

    Parameters
    ----------
    paths : list of path
        Result folders written by ``sailopt run``.
    html_path : path or None
        Where to write the HTML page (None: no page).

    Returns
    -------
    (str, Path or None)
        The terminal table and the page written.
    """
    entries = [e for p in paths for e in entries_of(Path(p))]
    text = terminal_table(entries)
    written = None
    if html_path is not None:
        written = Path(html_path)
        if written.is_dir():
            raise StudyInputError("is a folder; give a file name such as compare.html", "--html")
        atomic_write_text(written, compare_html(entries, [str(p) for p in paths]))
    return text, written
