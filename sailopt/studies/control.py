"""Study kind ``control``: the preload-redistribution QP in the loop of the 3-D simulation at the
controller rate, on the study's wind record, plus a sweep of wind speeds from cut-in to folding
that shows whether the oscillation is sustained and the tilt stays within the limit."""

from __future__ import annotations

import dataclasses
import math
from functools import partial
from pathlib import Path

import numpy as np

from ..config.studies import ControlStudy
from ..problems.closed_loop import ClosedLoop, TiltGuard
from ..problems.preload import DEFAULT_PRESCRIBED, PreloadQPConfig
from ..problems.simulation import static_equilibrium
from . import build
from .outcome import StudyOutcome
from .points import Execution, run_points
from .results import constraint
from .simulate import Station, resolved_study, simulation_outcome, study_station, wind_record


def preload_schedule(c, station: Station | None = None, alpha_rad: float = 0.0):
    """l_sched(V) (6, m) from the controller config: per wind bin, linear between bins. For a
    design's station: the base preload plus the design's per-bin preload s(V) spread over the
    legs as s(V) g_i(α)/|g| for the wind direction α (rad)."""
    if station is not None and station.control is not None:
        ctl = station.control
        unit = dataclasses.replace(ctl, preload_m=(1.0,) * len(ctl.preload_m)).leg_preloads_m(
            station.model, ctl.wind_speeds_m_s[0], alpha_rad)  # g_i(α)/|g|
        base = c.base_preload_m
        return lambda v: base + ctl.preload_scalar_m(v) * unit
    if not c.schedule_wind_speeds_m_s:
        base = np.full(6, c.base_preload_m)
        return lambda v: base
    speeds = np.asarray(c.schedule_wind_speeds_m_s)
    preloads = np.asarray(c.schedule_preloads_m)
    return lambda v: np.full(6, float(np.interp(v, speeds, preloads)))


def closed_loop_for(study: ControlStudy, base_dir: Path | None = None):
    """(ClosedLoop, station, x0) of a control study (``station.from_design`` already read:
    :func:`~.simulate.resolved_study`), built once for all its runs; x0 is the start state at
    the base preload (None for a design's station: each run starts at its own schedule)."""
    c = study.controller
    station = study_station(study, base_dir, free_length_extra_m=c.base_preload_m)
    model = station.model
    prescribed = DEFAULT_PRESCRIBED + (("F_z",) if c.hold_heave else ())
    alpha = math.radians(study.wind.direction_deg)
    schedule = preload_schedule(c, station, alpha)
    with build.section("controller"):
        qp = PreloadQPConfig(stiffness_N_m=float(model.legs[0].stiffness_N_m),
                             l_max_m=c.preload_max_m, force_rating_N=station.leg_force_rating_N,
                             rate_max_m_s=c.rate_max_m_s, dt_s=c.period_s, prescribed=prescribed)
        guard = TiltGuard(math.radians(c.soft_tilt_deg), c.guard_stiffness_Nm_rad,
                          c.guard_damping_Nm_s_rad)
        loop = ClosedLoop(station.simulator(study, c.rated_speed_m_s), qp, guard, schedule,
                          c.period_s)
    x0 = static_equilibrium(model, c.base_preload_m) if station.control is None else None
    return loop, station, x0


def _start(loop: ClosedLoop, c, station: Station, x0, speed):
    """(start state, start preloads (6, m)) of a run: the base preload and the equilibrium of
    :func:`closed_loop_for`, or for a design's station its schedule at the first wind sample and
    the still-air equilibrium with it."""
    if station.control is None:
        return x0, c.base_preload_m
    l0 = np.clip(loop.schedule(float(speed[0])), 0.0, c.preload_max_m)
    return static_equilibrium(station.model, l0), l0


def _swing_deg(log) -> float:
    half = log.wind_plane_tilt_rad[len(log.wind_plane_tilt_rad) // 2:]
    return math.degrees(float(np.ptp(half))) if half.size else 0.0


SWEEP_COLUMNS = ["wind_speed_m_s", "peak_tilt_deg", "tilt_swing_deg", "mean_electrical_power_W",
                 "mean_windage", "qp_infeasible_fraction", "preload_min_m", "preload_max_m"]


def control_sweep_point(payload: dict, base_dir: Path | None = None) -> dict:
    """One sweep point: the closed loop at ``payload['wind_speed_m_s']`` with the study's wind kind
    (a pure function of the payload, so serial, resumed and Dask runs agree)."""
    from ..config.loader import parse_study_dict

    study = parse_study_dict(payload["study"], "sweep point")
    v = float(payload["wind_speed_m_s"])
    loop, station, x0 = closed_loop_for(study, base_dir)
    step, c = study.simulation.step_s, study.controller
    n = int(round(study.sweep.duration_s / step))
    w_study = study.model_copy(update={"wind": study.wind.model_copy(update={"mean_m_s": v})})
    rec = wind_record(w_study, n, station.hub_height_m, float(station.sail.outer_diameter_m))
    x0, l0 = _start(loop, c, station, x0, rec)
    r, lg = loop.run_decimated(x0, step, n, rec, math.radians(study.wind.direction_deg), l0,
                               study.simulation.method, every=study.simulation.output_every)
    half = r.time_s >= 0.5 * r.time_s[-1]
    row = [v, math.degrees(r.tilt_max_rad), _swing_deg(lg),
           float(np.mean(r.electrical_power_W[half])), float(np.mean(r.windage[half])),
           lg.infeasible_fraction, r.preload_min_m, r.preload_max_m]
    # every sweep run gets the simulate study's own checks and physics audit
    checked = simulation_outcome(w_study, station, r, rec).bundle.result
    failed = [x["name"] for x in checked["constraints"] if not x["satisfied"]]
    if checked["audit"]["verdict"] != "pass":
        failed.append("physics audit")
    return dict(zip(SWEEP_COLUMNS, row, strict=True)) | {"failed_checks": failed,
                                                         "audit": checked["audit"]["lines"]}


def run_control(study: ControlStudy, base_dir: Path | None = None, quiet: bool = False,
                execution: Execution | None = None, **_):
    ex = execution or Execution(quiet=quiet)
    study = resolved_study(study, base_dir)
    loop, station, x0 = closed_loop_for(study, base_dir)
    sim_cfg, c = study.simulation, study.controller
    step = sim_cfg.step_s
    alpha = math.radians(study.wind.direction_deg)
    n = int(round(sim_cfg.duration_s / step))
    speed = wind_record(study, n, station.hub_height_m, float(station.sail.outer_diameter_m))
    x0, l0 = _start(loop, c, station, x0, speed)
    bar = build.ProgressBar("simulated", sim_cfg.duration_s, "s", quiet)
    # streamed: the time series kept every output_every steps, the figures at every step
    res, log = loop.run_decimated(
        x0, step, n, speed, alpha, l0, sim_cfg.method, every=sim_cfg.output_every,
        progress=lambda done, total: bar.update(sim_cfg.duration_s * done / total))
    bar.close()
    outcome = simulation_outcome(study, station, res, speed)

    study_json = study.model_dump(mode="json")
    payloads = [{"study": study_json, "wind_speed_m_s": v} for v in study.sweep.wind_speeds_m_s]
    swept = run_points("sweep", payloads, partial(control_sweep_point, base_dir=base_dir), ex)
    sweep_rows = [[p[k] for k in SWEEP_COLUMNS] for p in swept.results]

    result = outcome.bundle.result
    cons = result["constraints"]
    below_fold = [r for r in sweep_rows if r[0] < study.control.fold_speed_m_s]
    if sweep_rows:
        cons.append(constraint("peak tilt over the wind-speed sweep",
                               max(r[1] for r in sweep_rows), None, sim_cfg.tilt_limit_deg, "deg"))
    cons.append(constraint("QP least-violation or refused steps, main run",
                           log.infeasible_fraction, None, c.max_infeasible_fraction, "-"))
    if swept.results:
        cons.append(constraint("QP least-violation or refused steps, worst sweep run",
                               max(p["qp_infeasible_fraction"] for p in swept.results), None,
                               c.max_infeasible_fraction, "-"))
        bad = [f"{p['wind_speed_m_s']:g} m/s: {', '.join(p['failed_checks'])}"
               for p in swept.results if p["failed_checks"]]
        cons.append(constraint("sweep runs failing their simulate checks or audit",
                               float(len(bad)), None, 0.0, "-"))
        result["sweep_failed_checks"] = bad
        result["audit"]["lines"] += [ln for p in swept.results for ln in p["audit"]]
    if below_fold:
        cons.append(constraint("smallest tilt swing below the fold speed (oscillation sustained)",
                               min(r[2] for r in below_fold), study.sweep.min_tilt_swing_deg,
                               None, "deg"))
    failures = [x["name"] for x in cons if not x["satisfied"]]
    if result["audit"]["verdict"] != "pass":
        failures.append("physics audit")
    result["status"] = "feasible" if not failures else "infeasible"
    result["kpis"].update({
        "qp_infeasible_fraction": log.infeasible_fraction,
        "tilt_swing_deg": _swing_deg(log),
        "preload_min_m": res.preload_min_m, "preload_max_m": res.preload_max_m,
        "control_steps": len(log.status)})
    result["solver"]["controller"] = (f"preload QP (fast active-set path) every {c.period_s:g} s, "
                                      f"{len(log.status)} solves")
    b = outcome.bundle
    every = max(1, sim_cfg.output_every // max(1, int(round(c.period_s / step))))
    # legs by the platform's names, the seeds' 3–8 (as the time series and sizing CSVs)
    legs = loop.model.geometry.leg_names
    b.add_table("control_log", ["time_s", *[f"preload_cmd_{n}_m" for n in legs],
                                "status", "return_moment_target_Nm", "wind_plane_tilt_rad"],
                [[t, *cmd.tolist(), st, m, ph] for t, cmd, st, m, ph in
                 zip(log.time_s[::every], log.preload_command_m[::every], log.status[::every],
                     log.return_moment_target_Nm[::every], log.wind_plane_tilt_rad[::every],
                     strict=True)])
    b.add_table("sweep", SWEEP_COLUMNS, sweep_rows)
    run_notes = {"sweep_points_computed": swept.computed, "sweep_points_reused": swept.reused}
    lines = [outcome.summary.replace("simulate study", "control study", 1),
             f"  QP: {len(log.status)} solves, infeasible fraction {log.infeasible_fraction:.4f}",
             "  sweep (wind m/s: peak tilt deg, tilt swing deg, mean electrical W):"]
    lines += [f"    {r[0]:5.1f}: {r[1]:6.2f} {r[2]:6.2f} {r[3]:9.3g}" for r in sweep_rows]
    lines += [f"  {'ok  ' if x['satisfied'] else 'FAIL'} {x['name']}: {x['value']:.4g} {x['unit']}"
              for x in cons[-2:]]
    return StudyOutcome(b, "\n".join(lines), ok=not failures, failures=failures,
                        run_notes=run_notes)
