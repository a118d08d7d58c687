"""Figures of a Pareto result: the front with every point visible (a design reached from several
budgets drawn once, with its count), the design variables along the front (one small panel per
variable), and the chosen design's power curve, AEP per bin and 3-D drawing."""

from __future__ import annotations

import math

import numpy as np

from .figures import new_figure, png_bytes
from .front import front_groups

KWH_J = 3.6e6
NON_DESIGN_COLUMNS = {"epsilon", "n_sails", "label", "status", "return_status", "aep_kWh", "cost",
                      "peak_leg_force_N", "iterations", "warm"}


def pareto_png(result: dict, tables: dict | None = None) -> bytes:
    """AEP (kWh) against cost; the chosen point ringed under its marker, so a point below it
    stays visible; a design that several budgets reached is one marker labelled with the count."""
    front = result["front"]
    chosen = result["design"]["chosen_point"]["value"]
    groups = front_groups(front)
    fig, ax = new_figure(6.8, 4.2)
    if chosen is not None:
        c = front[chosen]
        ax.scatter([c["cost"]], [c["aep_J"] / KWH_J], s=260, facecolors="none",
                   edgecolors="tab:orange", linewidths=2.5, label="chosen (largest AEP per cost)",
                   zorder=2)
    styles = {"pareto": ("o", "tab:blue", "Pareto point"),
              "dominated": ("x", "k", "dominated"),
              "failed": ("s", "tab:red", "failed (not converged)")}
    for label, (marker, colour, text) in styles.items():
        heads = [g for g in groups if front[g[0]]["label"] == label]
        if not heads:
            continue
        pts = [front[g[0]] for g in heads]
        if label == "failed":  # no figures for a failed point: mark its budget on the axis
            ax.scatter([p["epsilon"] for p in pts], [0.0] * len(pts), marker=marker,
                       color=colour, label=text + " (at its ε)", zorder=4, clip_on=False)
            continue
        ax.scatter([p["cost"] for p in pts], [p["aep_J"] / KWH_J for p in pts], marker=marker,
                   color=colour, label=text, zorder=4, s=36 if label == "pareto" else 50)
        for g, p in zip(heads, pts, strict=True):
            if len(g) > 1:
                eps = [front[i]["epsilon"] for i in g]
                ax.annotate(f"{len(g)} budgets ε {min(eps):.4g}…{max(eps):.4g}:\nthe same design",
                            (p["cost"], p["aep_J"] / KWH_J), textcoords="offset points",
                            xytext=(-8, -26), ha="right", fontsize=7)
    good = [front[g[0]] for g in groups if front[g[0]]["label"] == "pareto"]
    ax.plot([p["cost"] for p in good], [p["aep_J"] / KWH_J for p in good], color="tab:blue",
            lw=0.8, zorder=3)
    ax.set_xlabel("cost proxy (cost units)")
    ax.set_ylabel("annual energy production (kWh)")
    ax.set_title(f"ε-constraint front: {len(front)} budgets, {len(groups)} distinct designs",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    return png_bytes(fig)


def front_designs_png(result: dict, tables: dict) -> bytes | None:
    """One small panel per design variable of front.csv against the cost, the chosen marked."""
    table = tables.get("front")
    if not table or not table[1]:
        return None
    header, rows = table
    names = [h for h in header if h not in NON_DESIGN_COLUMNS]
    ok = [r for r in rows if r[header.index("label")] != "failed"]
    if not names or not ok:
        return None
    cost = np.array([float(r[header.index("cost")]) for r in ok])
    chosen = result["design"]["chosen_point"]["value"]
    chosen_cost = result["front"][chosen]["cost"] if chosen is not None else None
    ncols = 4
    nrows = math.ceil(len(names) / ncols)
    fig, axes = new_figure(10.0, 2.0 * nrows, nrows=nrows, ncols=ncols, squeeze=False,
                           sharex=True)
    for k, name in enumerate(names):
        ax = axes[k // ncols][k % ncols]
        y = np.array([float(r[header.index(name)]) for r in ok])
        ax.plot(cost, y, "o-", ms=3, lw=0.8)
        if chosen_cost is not None:
            ax.axvline(chosen_cost, color="tab:orange", lw=0.8, ls="--")
        ax.set_title(name, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.ticklabel_format(axis="y", useOffset=False)
    for k in range(len(names), nrows * ncols):
        axes[k // ncols][k % ncols].set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("cost proxy", fontsize=7)
    fig.suptitle("design variables along the front (SI units as named; dashed: the chosen "
                 "design)", fontsize=9)
    return png_bytes(fig)


def chosen_bins(result: dict):
    """(bin speeds at the reference height m/s, power W, drag-device bound W, AEP per bin kWh,
    hours per bin h) of the chosen design, from its audit lines (one per bin); None if they are
    not there."""
    from ..config.loader import parse_study_dict
    from ..studies import build
    from ..studies.sizing import bin_probabilities

    chosen = result["design"]["chosen_point"]["value"]
    if chosen is None:
        return None
    eps = result["front"][chosen]["epsilon"]
    prefix = f"ε {eps:.6g}: "
    lines = [ln for ln in result.get("audit", {}).get("lines", [])
             if ln["figure"].startswith(prefix) and ln["area_name"] == "sail planform"]
    study = parse_study_dict(result["study"], "result.json")
    speeds = np.asarray(study.bins.speeds(), dtype=float)
    if len(lines) != speeds.size:
        return None
    power = np.array([ln["power_W"] for ln in lines])
    bound = np.array([ln["drag_bound"] * ln["power_W"] / ln["power_coefficient"]
                      if ln["drag_bound"] is not None and ln["power_coefficient"] else np.nan
                      for ln in lines])
    hours = bin_probabilities(speeds, build.site_cdf(study.site)) * 8760.0
    return speeds, power, bound, hours * power / 1e3, hours


def chosen_power_png(result: dict) -> bytes | None:
    data = chosen_bins(result)
    if data is None:
        return None
    v, p, bound, aep, hours = data
    fig, axes = new_figure(8.0, 3.4, ncols=2)
    axes[0].plot(v, p, "o-", label="cycle-mean electrical power")
    axes[0].plot(v, bound, "--", color="tab:red", label="drag-device bound (4/27)·C_D·½ρAv³")
    axes[0].set_yscale("log")
    axes[0].set_xlabel("wind speed at reference height (m/s)")
    axes[0].set_ylabel("power (W)")
    axes[0].legend(fontsize=7, loc="lower right")
    axes[1].bar(v, aep, width=0.8 * (v[1] - v[0]) if v.size > 1 else 0.4, color="tab:green")
    ax2 = axes[1].twinx()
    ax2.plot(v, hours, color="0.3", lw=1)
    ax2.set_ylabel("hours per year in the bin (h)")
    ax2.set_ylim(bottom=0)
    ax2.spines["right"].set_visible(True)
    axes[1].set_xlabel("wind speed bin (m/s)")
    axes[1].set_ylabel("AEP per bin (kWh)")
    axes[1].set_title(f"chosen design: AEP {aep.sum():.4g} kWh (method of bins)", fontsize=9)
    return png_bytes(fig)


def chosen_3d_png(result: dict) -> bytes | None:
    from ..config.loader import parse_study_dict
    from ..physics.station import Design
    from ..studies.design import model_constants
    from .sizing_plots import station_drawing_png

    chosen = result["design"]["chosen_point"]["value"]
    values = result["design"].get("chosen")
    if chosen is None or not values:
        return None
    study = parse_study_dict(result["study"], "result.json")
    d = Design.from_values(values, n_sails=result["front"][chosen]["n_sails"],
                           constants=model_constants(study))
    pivot = float(d.tilt_terms([0.0]).pivot_height_m)  # the pivot does not depend on α
    return station_drawing_png(
        d.platform(), pivot, d.outer_diameter_m, d.inner_diameter_m, d.mast_length_m,
        math.radians(study.limits.tilt_deg),
        f"chosen: {d.n_sails} sail(s) of D = {d.outer_diameter_m:.2f} m, mast "
        f"{d.mast_length_m:.2f} m, platform a/b/H = {d.upper_side_m:.2f}/{d.lower_side_m:.2f}/"
        f"{d.platform_height_m:.2f} m")


def pareto_figures(result: dict, tables: dict) -> dict[str, bytes]:
    figs = {"fig_pareto.png": pareto_png(result, tables)}
    for name, make in (("fig_front_designs.png", lambda: front_designs_png(result, tables)),
                       ("fig_power_curve.png", lambda: chosen_power_png(result)),
                       ("fig_station_3d.png", lambda: chosen_3d_png(result))):
        data = make()
        if data is not None:
            figs[name] = data
    return figs
