"""The 3-D verification of a design or Pareto result as figures and a table (issue 15, item 2):
the 3-D power curve beside the design model's with both AEPs, and the envelopes of the steady,
turbulent (NTM) and gust (EOG) runs — tilt, apparent incidence, leg force, stroke, leg length —
against their limits, with every fall-over marked.

Everything is read from result.json's ``verification`` block (written by
:func:`sailopt.studies.verification.verification_record`; a fallen run's NaN is null there) and
the study's limits; the criteria themselves are :func:`sailopt.problems.verification.judge`'s.
"""

from __future__ import annotations

import math
import re

import numpy as np

from .figures import new_figure, png_bytes

KWH_J = 3.6e6
POWER_FLOOR = 0.05
"""Bins whose design power is below this fraction of the largest are not judged on power (the
criterion of issue 15, item 3), drawn grey in the deviation panel."""
POWER_TOLERANCE = 0.10
"""The steady 3-D power must lie within this fraction of the design power in the judged bins."""

_SPEED = re.compile(r"(\d+(?:\.\d+)?) m/s")


def verification_block(result: dict) -> dict | None:
    """result.json's ``verification`` block where it has per-bin runs, else None."""
    ver = result.get("verification")
    if isinstance(ver, dict) and isinstance(ver.get("bins"), list) and ver["bins"]:
        return ver
    return None


def _f(x) -> float:
    return float(x) if isinstance(x, (int, float)) and not isinstance(x, bool) else math.nan


def verification_limits(result: dict) -> dict[str, float]:
    """The limits the verification judges against, in display units: tilt (deg), stall angle
    (deg: the design's breakdown angle), leg-force rating (N), spring stroke (m), leg length
    window (m: the design's closed and open lengths, else the study's window). NaN where the
    result does not say."""
    lim = result.get("study", {}).get("limits", {}) or {}
    out = {"tilt_deg": _f(lim.get("tilt_deg")),
           "stall_deg": _f(result.get("kpis", {}).get("breakdown_angle_deg")),
           "leg_force_N": _f(lim.get("leg_force_rating_N")),
           "stroke_m": _f(lim.get("spring_stroke_m")),
           "leg_length_min_m": _f(lim.get("leg_length_min_m")),
           "leg_length_max_m": _f(lim.get("leg_length_max_m"))}
    try:  # the design's own breakdown angle and cylinder window, as the verification uses them
        from ..config.loader import parse_study_dict
        from ..physics.station import Design
        from ..studies.design import model_constants

        study = parse_study_dict(result["study"], "result.json")
        if result.get("kind") == "pareto":
            k = int(result["design"]["chosen_point"]["value"])
            design = Design.from_values(result["design"]["chosen"],
                                        n_sails=int(result["front"][k]["n_sails"]),
                                        constants=model_constants(study))
        else:
            design = Design.from_values(result["design"], constants=model_constants(study))
        out["stall_deg"] = math.degrees(float(design.breakdown_angle_rad()))
        if design.leg_length_closed_m:
            out["leg_length_min_m"] = float(design.leg_length_closed_m)
        if design.leg_length_open_m:
            out["leg_length_max_m"] = float(design.leg_length_open_m)
    except Exception:  # noqa: BLE001 - a report never fails on an old or foreign result
        pass
    return out


def worst_bin(ver: dict) -> tuple[float, float] | None:
    """(wind speed m/s, relative deviation of the steady 3-D power from the design's) of the
    judged bin (design power ≥ 5 % of the largest) that deviates most; None without such a bin."""
    bins = ver["bins"]
    pd = np.array([_f(b.get("design_power_W")) for b in bins])
    if not np.isfinite(pd).any() or np.nanmax(pd) <= 0:
        return None
    worst = None
    for b, p in zip(bins, pd, strict=True):
        if p >= POWER_FLOOR * np.nanmax(pd):
            p3 = _f(b.get("electrical_power_W"))
            dev = (p3 - p) / p if math.isfinite(p3) else -1.0
            if worst is None or abs(dev) > abs(worst[1]):
                worst = (_f(b.get("wind_speed_m_s")), dev)
    return worst


def fallen_runs(ver: dict) -> list[str]:
    """The runs that fell over (steady bins by speed, NTM/EOG by label), with the reason."""
    out = []
    for b in ver["bins"]:
        env = b.get("envelope") or {}
        if env.get("fell_over"):
            out.append(f"steady {_f(b.get('wind_speed_m_s')):g} m/s"
                       + (f" ({env['failure']})" if env.get("failure") else ""))
    for r in ver.get("records", []) or []:
        if r.get("fell_over"):
            out.append(str(r.get("run", "?")) + (f" ({r['failure']})" if r.get("failure") else ""))
    return out


def status_text(ver: dict) -> str:
    """One phrase: holds or not, what was run, fall-overs, the worst judged bin."""
    recs = ver.get("records", []) or []
    n_ntm = sum(str(r.get("run", "")).startswith("NTM") for r in recs)
    n_eog = sum(str(r.get("run", "")).startswith("EOG") for r in recs)
    runs = f"{len(ver['bins'])} steady bins" + (f", {n_ntm} NTM and {n_eog} EOG runs" if recs
                                                 else " (steady runs only)")
    fallen = fallen_runs(ver)
    worst = worst_bin(ver)
    parts = [runs, f"{len(fallen)} fell over" if fallen else "no fall-over"]
    if worst is not None:
        parts.append(f"worst bin {100 * worst[1]:+.1f} % at {worst[0]:g} m/s")
    return ("holds" if ver.get("holds") else "does NOT hold") + ": " + ", ".join(parts)


# --- figures ------------------------------------------------------------------------------------


def verification_power_png(result: dict) -> bytes | None:
    """The 3-D power curve beside the design model's (AEP both ways), and each bin's deviation
    with the ±10 % band of the criterion."""
    ver = verification_block(result)
    if ver is None:
        return None
    bins = ver["bins"]
    v = np.array([_f(b.get("wind_speed_m_s")) for b in bins])
    pd = np.array([_f(b.get("design_power_W")) for b in bins])
    p3 = np.array([_f(b.get("electrical_power_W")) for b in bins])
    fell = np.array([bool((b.get("envelope") or {}).get("fell_over")) for b in bins])
    fig, axes = new_figure(9.0, 3.5, ncols=2)
    ax = axes[0]
    ax.plot(v, pd, "o-", color="tab:blue", ms=3.5,
            label=f"design model, AEP {_f(ver.get('aep_design_kWh')):.4g} kWh")
    ax.plot(v, p3, "s--", color="tab:orange", ms=3.5,
            label=f"3-D model (steady, settled), AEP {_f(ver.get('aep_3d_kWh')):.4g} kWh")
    if fell.any():
        top = np.nanmax(np.concatenate([pd, p3]))
        ax.plot(v[fell], np.full(fell.sum(), top), "x", color="tab:red", ms=9, mew=2,
                label="falls over")
    ax.set_xlabel("wind speed at reference height (m/s)")
    ax.set_ylabel("electrical power (W)")
    ax.set_title("Power curve: design model and 3-D verification", fontsize=9)
    ax.legend(fontsize=7, loc="center right")
    ax = axes[1]
    judged = pd >= POWER_FLOOR * np.nanmax(pd) if np.isfinite(pd).any() else np.zeros_like(fell)
    with np.errstate(divide="ignore", invalid="ignore"):
        dev = 100.0 * (p3 - pd) / pd
    ax.axhspan(-100 * POWER_TOLERANCE, 100 * POWER_TOLERANCE, color="tab:green", alpha=0.12,
               label=f"criterion ±{100 * POWER_TOLERANCE:g} %")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.plot(v[judged], dev[judged], "o", color="tab:orange", ms=4, label="judged bin")
    if (~judged).any():
        ax.plot(v[~judged], np.clip(dev[~judged], -30, 30), "o", color="tab:gray", ms=3,
                mfc="none", label=f"below {100 * POWER_FLOOR:g} % of the largest power "
                "(not judged)")
    ax.set_ylim(-30, 30)
    ax.set_xlabel("wind speed at reference height (m/s)")
    ax.set_ylabel("3-D power − design power (%)")
    ax.set_title(f"AEP 3-D / design {_ratio(ver):.3f} — {'holds' if ver.get('holds') else 'does NOT hold'}",
                 fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    return png_bytes(fig)


def _ratio(ver: dict) -> float:
    d = _f(ver.get("aep_design_kWh"))
    return _f(ver.get("aep_3d_kWh")) / d if d else math.nan


_PANELS = (  # (title, unit, steady/record value from an envelope, limit key(s), scale)
    ("peak tilt", "deg", "tilt_max_rad", ("tilt_deg",), 180.0 / math.pi),
    ("peak apparent incidence, open sail", "deg", "incidence_open_max_rad", ("stall_deg",),
     180.0 / math.pi),
    ("peak leg force", "kN", "leg_force_max_N", ("leg_force_N",), 1e-3),
    ("peak spring stroke", "m", "stroke_max_m", ("stroke_m",), 1.0),
    ("leg length range", "m", ("leg_length_min_m", "leg_length_max_m"),
     ("leg_length_min_m", "leg_length_max_m"), 1.0),
)
_LIMIT_NAMES = {"tilt_deg": "tilt limit β", "stall_deg": "stall (breakdown) angle",
                "leg_force_N": "leg-force rating", "stroke_m": "spring stroke limit",
                "leg_length_min_m": "closed length", "leg_length_max_m": "open length"}


def _record_speed(label: str) -> float:
    m = _SPEED.search(label)
    return float(m.group(1)) if m else math.nan


def verification_envelopes_png(result: dict) -> bytes | None:
    """Per run the envelopes against their limits: steady runs per bin (line), NTM (triangles)
    and EOG (squares) at their mean speed; a fallen run as a red cross; the last panel says
    what was run, whether it holds and which runs fell over."""
    ver = verification_block(result)
    if ver is None:
        return None
    limits = verification_limits(result)
    bins = ver["bins"]
    v = np.array([_f(b.get("wind_speed_m_s")) for b in bins])
    envs = [b.get("envelope") or {} for b in bins]
    recs = [r for r in ver.get("records", []) or [] if isinstance(r, dict)]
    fig, axes = new_figure(10.5, 6.0, nrows=2, ncols=3)
    flat = axes.ravel()
    for ax, (title, unit, key, lim_keys, scale) in zip(flat, _PANELS, strict=False):
        keys = key if isinstance(key, tuple) else (key,)
        peak = []
        for kk, style in zip(keys, ("o-", "o-"), strict=False):
            y = np.array([_f(e.get(kk)) for e in envs]) * scale
            ax.plot(v, y, style, ms=3, color="tab:blue",
                    label="steady, per bin" if kk == keys[0] else None)
            peak.append(y)
            for tag, marker, shift in (("NTM", "^", -0.12), ("EOG", "s", 0.12)):
                rs = [r for r in recs if str(r.get("run", "")).startswith(tag)]
                if rs:
                    ax.plot([_record_speed(str(r["run"])) + shift for r in rs],
                            [_f(r.get(kk)) * scale for r in rs], marker, ms=4, mfc="none",
                            color="tab:purple" if tag == "NTM" else "tab:brown",
                            label=(f"{tag} runs" if kk == keys[0] else None))
                    peak.append(np.array([_f(r.get(kk)) * scale for r in rs]))
        values = np.concatenate(peak) if peak else np.array([])
        finite = values[np.isfinite(values)]
        lo_data = float(finite.min()) if finite.size else 0.0
        hi_data = float(finite.max()) if finite.size else 1.0
        notes = []
        for lk in lim_keys:
            limit = limits.get(lk, math.nan) * (1e-3 if lk == "leg_force_N" else 1.0)
            if not math.isfinite(limit):
                continue
            span = max(hi_data - lo_data, 0.25 * abs(hi_data), 1e-12)
            if lo_data - 3.0 * span <= limit <= hi_data + 3.0 * span:
                ax.axhline(limit, color="tab:red", ls="--", lw=1.0,
                           label=f"{_LIMIT_NAMES[lk]} {limit:.4g} {unit}")
            else:
                notes.append(f"{_LIMIT_NAMES[lk]} {limit:.4g} {unit}, off the scale")
        for x, e in zip(v, envs, strict=True):
            if e.get("fell_over"):
                ax.plot([x], [hi_data], "x", color="tab:red", ms=9, mew=2)
        for r in recs:
            if r.get("fell_over"):
                ax.plot([_record_speed(str(r.get("run", "")))], [hi_data], "x", color="tab:red",
                        ms=9, mew=2)
        ax.set_title(title + (f"\n({'; '.join(notes)})" if notes else ""), fontsize=8.5)
        ax.set_ylabel(unit)
        ax.set_xlabel("wind speed (m/s)")
        ax.legend(fontsize=6.5, loc="best")
    text_ax = flat[len(_PANELS)]
    text_ax.axis("off")
    fallen = fallen_runs(ver)
    lines = ["3-D verification " + status_text(ver), ""]
    lines += [f"✗ {r}" for r in (ver.get("reasons") or [])][:8]
    lines += (["falls over:"] + [f"  {f}" for f in fallen][:8]) if fallen else \
        ["no run fell over (red × marks a fall-over)"]
    lines += ["", f"windage rate limit {'applied' if ver.get('rate_limited') else 'NOT applied'}"]
    lines += [f"note: {n}" for n in (ver.get("notes") or [])][:3]
    text_ax.text(0.0, 1.0, "\n".join(_wrap(line, 52) for line in lines), va="top", ha="left",
                 fontsize=7.5, color="tab:red" if not ver.get("holds") else "black",
                 transform=text_ax.transAxes)
    return png_bytes(fig)


def _wrap(text: str, width: int) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width, subsequent_indent="  ")) or text


def verification_figures(result: dict) -> dict[str, bytes]:
    """fig_verification_power.png and fig_verification_envelopes.png (none without a
    verification block)."""
    figs = {}
    for name, make in (("fig_verification_power.png", verification_power_png),
                       ("fig_verification_envelopes.png", verification_envelopes_png)):
        data = make(result)
        if data is not None:
            figs[name] = data
    return figs


# --- table --------------------------------------------------------------------------------------


TABLE_HEADER = ["run", "wind m/s", "design W", "3-D W", "3-D − design %", "tilt deg",
                "incidence deg", "leg force kN", "stroke m", "leg length m", "settled",
                "falls over"]


def verification_rows(result: dict) -> list[list[str]] | None:
    """One row per steady bin and per NTM/EOG run: power both ways, the envelopes, fall-over."""
    ver = verification_block(result)
    if ver is None:
        return None

    def g(x, spec=".4g"):
        x = _f(x)
        return "–" if not math.isfinite(x) else format(x, spec)

    def env_cells(e):
        return [g(_f(e.get("tilt_max_rad")) * 180 / math.pi, ".3g"),
                g(_f(e.get("incidence_open_max_rad")) * 180 / math.pi, ".3g"),
                g(_f(e.get("leg_force_max_N")) / 1e3, ".4g"), g(e.get("stroke_max_m"), ".3g"),
                f"{g(e.get('leg_length_min_m'), '.4g')} – {g(e.get('leg_length_max_m'), '.4g')}"]

    rows = []
    for b in ver["bins"]:
        e = b.get("envelope") or {}
        pd, p3 = _f(b.get("design_power_W")), _f(b.get("electrical_power_W"))
        dev = 100 * (p3 - pd) / pd if pd and math.isfinite(p3) else math.nan
        rows.append(["steady", g(b.get("wind_speed_m_s")), g(pd), g(p3), g(dev, "+.1f"),
                     *env_cells(e), "yes" if b.get("settled") else "no",
                     f"YES ({e.get('failure', '')})" if e.get("fell_over") else "no"])
    for r in ver.get("records", []) or []:
        rows.append([str(r.get("run", "?")), g(_record_speed(str(r.get("run", "")))), "", "", "",
                     *env_cells(r), "",
                     f"YES ({r.get('failure', '')})" if r.get("fell_over") else "no"])
    return rows
