"""Figures of a simulate result: wind and windage, tilt, leg forces and power flows against time."""

from __future__ import annotations

import re

import numpy as np

from .figures import new_figure, plt, png_bytes


def per_leg_columns(header: list[str], name: str, unit: str) -> list[tuple[str, str]]:
    """(seeds' leg number, column) of the per-leg columns ``{name}_{n}{unit}`` in header order.
    The writers name them by the seeds' legs 3–8; a result written before that numbered them
    by position 1–6, which is leg n + 2."""
    found = [(m[1], col) for col in header
             if (m := re.fullmatch(re.escape(name) + r"_(\w+?)" + re.escape(unit), col))]
    if sorted(n for n, _ in found) == [str(i) for i in range(1, 7)]:
        return [(str(int(n) + 2), col) for n, col in found]
    return found


def timeseries_png(result: dict, tables: dict) -> bytes:
    header, rows = tables["timeseries"]
    data = np.asarray(rows, dtype=float)
    col = {h: data[:, i] for i, h in enumerate(header)}
    t = col["time_s"]
    limit = result["study"]["simulation"]["tilt_limit_deg"]
    fig, axes = new_figure(8.0, 8.0, nrows=4, sharex=True)
    ax = axes[0]
    ax.plot(t, col["wind_speed_m_s"], label="wind at reference height (m/s)")
    ax2 = ax.twinx()
    ax2.plot(t, col["windage"], color="tab:green", lw=0.8, label="windage u (–)")
    ax2.set_ylim(0, 1.05)
    ax2.set_ylabel("windage u (–)")
    ax.set_ylabel("wind (m/s)")
    # one legend above the panel, clear of the wind trace
    handles = ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
    ax.legend(handles, [h.get_label() for h in handles], loc="lower left",
              bbox_to_anchor=(0.0, 1.0), ncols=2, fontsize=7)
    axes[1].plot(t, np.degrees(col["tilt_rad"]), color="k")
    axes[1].axhline(limit, color="tab:red", ls="--", lw=0.8)
    axes[1].text(t[0], limit, " tilt limit", va="bottom", fontsize=7, color="tab:red")
    axes[1].set_ylabel("tilt (deg)")
    for leg, name in per_leg_columns(header, "leg_forces", "_N"):
        axes[2].plot(t, col[name] / 1e3, lw=0.8, label=f"leg {leg}")
    axes[2].set_ylabel("leg force (kN)\n+ compression")
    axes[2].legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    for key, label in (("aero_power_W", "aerodynamic"), ("pto_power_W", "PTO"),
                       ("electrical_power_W", "electrical")):
        axes[3].plot(t, col[key], lw=0.8, label=label)
    axes[3].set_ylabel("power (W)")
    axes[3].set_xlabel("time (s)")
    axes[3].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    k = result["kpis"]
    fig.suptitle(f"mean electrical power {k['mean_electrical_power_W']:.3g} W at "
                 f"{k['mean_wind_m_s']:.3g} m/s (second half)", fontsize=9)
    return png_bytes(fig)


def simulate_figures(result: dict, tables: dict) -> dict[str, bytes]:
    return {"fig_timeseries.png": timeseries_png(result, tables)}


def control_log_png(result: dict, tables: dict) -> bytes:
    header, rows = tables["control_log"]
    col = {h: [r[i] for r in rows] for i, h in enumerate(header)}
    t = np.asarray(col["time_s"], dtype=float)
    limit = result["study"]["simulation"]["tilt_limit_deg"]
    soft = result["study"]["controller"]["soft_tilt_deg"]
    fig, axes = new_figure(8.0, 6.0, nrows=3, sharex=True)
    axes[0].plot(t, np.degrees(np.asarray(col["wind_plane_tilt_rad"], dtype=float)), color="k")
    for y, name, colour in ((limit, "tilt limit β", "tab:red"), (soft, "guard starts", "tab:orange")):
        axes[0].axhline(y, color=colour, ls="--", lw=0.8)
        axes[0].text(t[0], y, f" {name}", va="bottom", fontsize=7, color=colour)
    axes[0].set_ylabel("tilt in wind plane (deg)\n+ downwind")
    for leg, name in per_leg_columns(header, "preload_cmd", "_m"):
        axes[1].plot(t, np.asarray(col[name], dtype=float) * 1e3, lw=0.8, label=f"leg {leg}")
    axes[1].set_ylabel("preload command (mm)")
    axes[1].legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    axes[2].plot(t, np.asarray(col["return_moment_target_Nm"], dtype=float) / 1e3, color="tab:purple")
    axes[2].set_ylabel("return moment\ntarget M_x' (kN·m)")
    axes[2].set_xlabel("time (s)")
    bad = [tt for tt, s in zip(t, col["status"], strict=True) if s != "optimal"]
    axes[0].set_title(f"preload QP every {result['study']['controller']['period_s']:g} s; "
                      f"{len(bad)} of {len(t)} logged solves not optimal", fontsize=9)
    return png_bytes(fig)


def sweep_png(result: dict, tables: dict) -> bytes:
    header, rows = tables["sweep"]
    data = np.asarray(rows, dtype=float)
    col = {h: data[:, i] for i, h in enumerate(header)}
    v = col["wind_speed_m_s"]
    limit = result["study"]["simulation"]["tilt_limit_deg"]
    fig, axes = new_figure(8.0, 3.2, ncols=2)
    axes[0].plot(v, col["peak_tilt_deg"], "o-", label="peak tilt")
    axes[0].plot(v, col["tilt_swing_deg"], "s-", label="tilt swing, peak to peak (second half)")
    axes[0].axhline(limit, color="tab:red", ls="--", lw=0.8)
    axes[0].text(v[0], limit, " tilt limit", va="bottom", fontsize=7, color="tab:red")
    axes[0].set_xlabel("wind speed at reference height (m/s)")
    axes[0].set_ylabel("tilt (deg)")
    axes[0].legend(fontsize=7, loc="lower center")
    axes[1].plot(v, col["mean_electrical_power_W"], "o-", color="tab:green")
    axes[1].set_xlabel("wind speed at reference height (m/s)")
    axes[1].set_ylabel("mean electrical power (W)")
    return png_bytes(fig)


def control_figures(result: dict, tables: dict) -> dict[str, bytes]:
    figs = simulate_figures(result, tables)
    figs["fig_control.png"] = control_log_png(result, tables)
    if tables.get("sweep") and tables["sweep"][1]:
        figs["fig_sweep.png"] = sweep_png(result, tables)
    return figs


def pareto_png(result: dict, tables: dict) -> bytes:
    """The Pareto front (kept here for callers of the old place; see :mod:`.pareto_plots`)."""
    from .pareto_plots import pareto_png as front_png

    return front_png(result, tables)


def design_power_png(result: dict, tables: dict) -> bytes:
    header, rows = tables["aep_per_bin"]
    data = np.asarray(rows, dtype=float)
    v, p, share = data[:, 0], data[:, 1], data[:, 2] / 3.6e6
    fig, axes = new_figure(8.0, 3.4, ncols=2)
    axes[0].plot(v, p, "o-", label="cycle-mean electrical power")
    if "power_per_bin" in tables:
        h2, r2 = tables["power_per_bin"]
        d2 = np.asarray([[float(x) for x in r] for r in r2])
        bound = d2[:, h2.index("drag_bound_W")]
        axes[0].plot(d2[:, h2.index("wind_speed_m_s")], bound, "--", color="tab:red",
                     label="drag-device bound (4/27)·C_D·½ρAv³")
        if "power_quasi_static_W" in h2:
            axes[0].plot(d2[:, h2.index("wind_speed_m_s")],
                         d2[:, h2.index("power_quasi_static_W")], "s:", color="tab:gray",
                         label="quasi-static model (homotopy start)")
        axes[0].set_yscale("log")
    axes[0].set_xlabel("wind speed at reference height (m/s)")
    axes[0].set_ylabel("power (W)")
    axes[0].legend(fontsize=7, loc="lower right")
    axes[1].bar(v, share, width=0.8 * (v[1] - v[0]) if v.size > 1 else 0.4, color="tab:green")
    axes[1].set_xlabel("wind speed bin (m/s)")
    axes[1].set_ylabel("AEP per bin (kWh)")
    axes[1].set_title(f"AEP {share.sum():.3g} kWh (IEC 61400-12-1 method of bins)", fontsize=9)
    return png_bytes(fig)


def orbits_png(result: dict) -> bytes:
    """Each bin's periodic orbit: tilt over one cycle (time / period) and its windage schedule."""
    orbits = result["orbits"]
    fig, axes = new_figure(8.0, 3.6, ncols=2)
    cmap = plt.get_cmap("viridis")
    for i, o in enumerate(orbits):
        colour = cmap(i / max(len(orbits) - 1, 1))
        t = np.asarray(o["node_time_s"]) / o["period_s"]
        label = f"{o['wind_speed_m_s']:g} m/s, T {o['period_s']:.2g} s"
        axes[0].plot(t, np.degrees(o["tilt_rad"]), color=colour, lw=1, label=label)
        w = np.asarray(o["windage"])
        edges = np.arange(w.size + 1) / w.size
        axes[1].step(edges, np.append(w, w[-1]), where="post", color=colour, lw=1)
    axes[0].set_xlabel("time / period")
    axes[0].set_ylabel("tilt φ (deg)")
    axes[0].legend(fontsize=6, ncol=2, loc="lower right")
    axes[1].set_xlabel("time / period")
    axes[1].set_ylabel("windage u (-)")
    axes[0].set_title("periodic orbits (collocation nodes)", fontsize=9)
    axes[1].set_title("windage schedule per interval", fontsize=9)
    return png_bytes(fig)


def convergence_png(result: dict, tables: dict) -> bytes:
    header, rows = tables["convergence"]
    data = np.asarray(rows, dtype=float)
    fig, ax = new_figure(6.5, 3.4)
    ax.semilogy(data[:, 0], np.abs(data[:, 2]) + 1e-20, label="primal infeasibility")
    ax.semilogy(data[:, 0], np.abs(data[:, 3]) + 1e-20, label="dual infeasibility")
    ax.set_xlabel("IPOPT iteration (final solve)")
    ax.set_ylabel("infeasibility (scaled)")
    ax.set_title(f"IPOPT: {result['solver']['status']}", fontsize=9)
    ax.legend(fontsize=7)
    return png_bytes(fig)


def design_figures(result: dict, tables: dict) -> dict[str, bytes]:
    from .sizing_plots import design_3d_png

    figs = {"fig_station_3d.png": design_3d_png(result)}
    if tables.get("aep_per_bin") and tables["aep_per_bin"][1]:
        figs["fig_power_curve.png"] = design_power_png(result, tables)
    if tables.get("convergence") and tables["convergence"][1]:
        figs["fig_convergence.png"] = convergence_png(result, tables)
    if result.get("orbits"):
        figs["fig_orbits.png"] = orbits_png(result)
    return figs
