"""A design result's solution rebuilt from what result.json stores of the design (for
``sailopt check``): the design values, the per-bin schedule (quasi-static) or the orbits (periodic:
period, preload, the windage law's ceiling, node states), evaluated with the study's current NLP
model. Every figure of the result is then rebuilt from this solution by the very code
``sailopt run`` uses (:func:`.design.design_outcome`).

What is not a function of the design is a solver record: IPOPT's status and stages, the
starts, the other sail counts' ends and (periodic) the homotopy's quasi-static first stage; they
are carried over and checked against each other and the recomputed objective
(:func:`solver_records`). The iteration history and the wall times are the search log
(``log/``), which the certificate names as not certified. The sensitivities are certified as multipliers
of the stored design by the KKT conditions, with no re-solve (:func:`.duals.kkt_certificate`)."""

from __future__ import annotations

import math

import numpy as np

from ..config.studies import DesignStudy
from ..physics.station import Design
from ..problems import design as dn
from ..problems.design.strategy import SAME_OPTIMUM_REL
from .design import model_constants, problem_inputs

OBJECTIVE_UNIT = dn.OBJECTIVE_UNITS

SOLVER_RECORDS = ("solver", "starts", "sensitivities")
"""Top-level keys of a design result that are solver records (not recomputed; see README)."""
SOLVER_TABLES: tuple[str, ...] = ()
"""Tables of a design result that are solver records: none since the iteration history and
the stage wall times moved to the search log (``log/``, not certified)."""


class RebuildError(ValueError):
    """result.json does not hold what the rebuild needs (named in the message)."""


def _f(value, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise RebuildError(f"{where} is not a finite number")
    return float(value)


def _spec(study: DesignStudy, n_sails: int):
    inputs = problem_inputs(study)
    found = [s for s in inputs.specs if s.n_sails == n_sails]
    if not found:
        raise RebuildError(f"design.n_sails = {n_sails} is not among the study's n_sails")
    return found[0], inputs


def rebuilt_x(study: DesignStudy, result: dict):
    """(spec, inputs, physical x) of the stored design."""
    design = result["design"]
    n_sails = design["n_sails"]["value"]
    if not isinstance(n_sails, int) or isinstance(n_sails, bool):
        raise RebuildError("design.n_sails is not an integer")
    spec, inputs = _spec(study, n_sails)
    nlp = dn.design_nlp(spec)
    layout = nlp.layout
    values = Design.from_values(design, constants=model_constants(study)).to_values()
    missing = [n for n in dn.DESIGN_NAMES if n not in values]
    if missing:
        raise RebuildError(f"design.{missing[0]} is missing")
    x = layout.with_values(np.zeros(len(layout)), {n: _f(values[n], f"design.{n}")
                                                   for n in dn.DESIGN_NAMES})
    speeds = list(spec.bin_speeds_m_s)
    if spec.periodic:
        orbits = result["orbits"]
        if not isinstance(orbits, list) or len(orbits) != len(speeds):
            raise RebuildError(f"orbits: {len(speeds)} wind bins expected")
        N, K = spec.n_intervals, spec.degree
        n_nodes = N * (K + 1)
        for j, o in enumerate(orbits):
            tilt, rate = (np.array([_f(v, f"orbits[{j}].{k}") for v in o[k]])
                          for k in ("tilt_rad", "tilt_rate_rad_s"))
            if len(tilt) != n_nodes or len(rate) != n_nodes:
                raise RebuildError(f"orbits[{j}]: {n_nodes} nodes expected")
            block = np.concatenate([[_f(o["period_s"], f"orbits[{j}].period_s"),
                                     _f(o["preload_m"], f"orbits[{j}].preload_m"),
                                     _f(o["windage_max"], f"orbits[{j}].windage_max")],
                                    np.column_stack([tilt, rate]).ravel()])
            x = layout.with_bin_block(x, j, block)
    else:
        schedule = design["schedule"]
        if not isinstance(schedule, list) or len(schedule) != len(speeds):
            raise RebuildError(f"design.schedule: {len(speeds)} wind bins expected")
        beta = [math.radians(_f(b["amplitude_deg"], f"design.schedule[{j}].amplitude_deg"))
                for j, b in enumerate(schedule)]
        for name, vals in (("amplitude_rad", beta),
                           ("windage", [_f(b["windage"], f"design.schedule[{j}].windage")
                                        for j, b in enumerate(schedule)]),
                           ("preload_m", [_f(b["preload_m"], f"design.schedule[{j}].preload_m")
                                          for j, b in enumerate(schedule)])):
            x = layout.with_bin_values(x, name, vals)
    return spec, inputs, x


def evaluated(spec, inputs, x, *, status: str, return_status: str) -> dn.DesignSolution:
    """The model at x as a solution (rows with their bounds, outputs, objective)."""
    nlp = dn.design_nlp(spec)
    g, outs = nlp.evaluate(x, inputs.site)
    lo, hi = nlp.row_bounds(inputs.limits)
    rows = [(n, float(v), float(a), float(b), un) for n, v, a, b, un in zip(
        nlp.row_names, g, lo * nlp.row_scale, hi * nlp.row_scale, nlp.row_units, strict=True)]
    zeros_x, zeros_g = np.zeros(len(x)), np.zeros(len(g))
    return dn.DesignSolution(status, return_status, 0, 0.0, dn.objective_of(spec, x, outs),
                             np.asarray(x, dtype=float), list(nlp.x_names), zeros_x, zeros_g,
                             np.asarray(x) / nlp.x_scale, rows, outs, n_sails=spec.n_sails)


def rebuilt_solution(study: DesignStudy, result: dict):
    """(spec, the kept solution, every sail count's solution) rebuilt from result.json: the
    kept one evaluated at the stored design, the solver records carried over."""
    spec, inputs, x = rebuilt_x(study, result)
    solver = result["solver"]
    rs = str(solver["status"])
    sol = evaluated(spec, inputs, x, status=dn.status_of(rs), return_status=rs)
    stages = [dict(st) | {"wall_time_s": 0.0} for st in solver["stages"]]
    sol = sol.with_changes(stages=stages, starts=list(result.get("starts", [])),
                           iterations=int(solver["iterations"]))
    if spec.periodic:
        qs = result["quasi_static"]
        sol = sol.with_changes(quasi_static=sol.with_changes(
            return_status=qs["status"], outputs={"aep_J": _f(qs["aep_J"], "quasi_static.aep_J"),
                                                 "power_W": np.array(qs["power_per_bin_W"])}))
    sols = []
    for n, rec in sorted(result["kpis"]["by_n_sails"].items(), key=lambda t: int(t[0])):
        if int(n) == spec.n_sails:
            sols.append(sol)
        else:
            sols.append(sol.with_changes(n_sails=int(n), return_status=rec["status"],
                                         objective_value=rec["objective"], stages=[]))
    return spec, inputs, sol, sols


def kkt_resolve(spec, inputs, sol: dn.DesignSolution) -> dn.DesignSolution:
    """IPOPT from the rebuilt design (cold multipliers): at a KKT point of the current model it
    stays put."""
    return dn.design_nlp(spec).solve(inputs.site, inputs.limits, inputs.bounds, sol.x)


def _stage_start(stage: str) -> int | None:
    """The start a stage row belongs to ("start k: …"), None for a single-start solve."""
    head = stage.split(":", 1)[0]
    return int(head[6:]) if head.startswith("start ") and head[6:].isdigit() else None


def solver_records(d, result: dict, spec, sol) -> list:
    """The solver records of a design result (records of the search, not figures of the
    design: they cannot be recomputed without re-running it, README "Reproducibility") checked
    against each other and against what the certificate recomputes: the iteration total is the
    sum over the stages; ``solver.status`` is the kept start's last stage's, and success for a
    feasible result; every start's status is its last stage's, with an objective exactly when
    it succeeded; the kept start is the one the multi-start rule keeps and its objective is the
    recomputed objective; the kept sail count is the best converged one. ``log/`` (the
    iteration history and the stage wall times) is the search log: not read here, named as not
    certified by the certificate."""
    from .recompute import REL_TOL, Check, _close

    solver, starts = result["solver"], result.get("starts", [])
    stages = solver["stages"]
    bad: list[str] = []
    its = sum(int(st["iterations"]) for st in stages)
    if solver["iterations"] != its:
        bad.append(f"solver.iterations {solver['iterations']} is not the sum over its stages "
                   f"({its})")
    feasible = result.get("status") == "feasible"
    if feasible and solver["status"] not in dn.SUCCESS:
        bad.append(f"solver.status {solver['status']!r} for a feasible result")
    kept = [s for s in starts if s.get("kept") is True]
    if len(kept) != 1:
        bad.append(f"starts: {len(kept)} kept starts")
    last: dict[int | None, dict] = {}
    for st in stages:
        last[_stage_start(str(st["stage"]))] = st
    multi = len(starts) > 1
    for s in starts:
        end = last.get(s["start"] if multi else None)
        if end is None:
            bad.append(f"starts: start {s['start']} has no stage in solver.stages")
            continue
        if s["status"] != end["status"]:
            bad.append(f"starts: start {s['start']} status {s['status']!r}, its last stage "
                       f"{end['status']!r}")
        if (s["status"] in dn.SUCCESS) != (s["objective"] is not None):
            bad.append(f"starts: start {s['start']} objective {s['objective']!r} with status "
                       f"{s['status']!r}")
    good = [s for s in starts if s["status"] in dn.SUCCESS and s["objective"] is not None]
    if kept and good:
        sign = 1.0 if spec.objective == "aep" else -1.0
        top = max(sign * s["objective"] for s in good)
        rule = next(s for s in good if sign * s["objective"] >= top - SAME_OPTIMUM_REL * abs(top))
        if rule["start"] != kept[0]["start"]:
            bad.append(f"starts: start {kept[0]['start']} kept, the multi-start rule keeps "
                       f"start {rule['start']}")
        if not _close(float(kept[0]["objective"]), sol.objective_value):
            bad.append(f"starts: kept objective {kept[0]['objective']!r}, recomputed "
                       f"{sol.objective_value!r}")
        end = last.get(kept[0]["start"] if multi else None)
        if end is not None and end["status"] != solver["status"]:
            bad.append(f"solver.status {solver['status']!r}, the kept start's last stage "
                       f"{end['status']!r}")
    by_n = result["kpis"]["by_n_sails"]
    conv = [(v["objective"], int(n)) for n, v in by_n.items() if v["status"] in dn.SUCCESS]
    if conv and sol.ok:
        best = (max if spec.objective == "aep" else min)(conv)[1]
        if best != spec.n_sails:
            bad.append(f"kpis.by_n_sails: {best} sails is better than the kept {spec.n_sails}")
    checks = [Check(f"solver record: {b}", 0.0, None, "-", False) for b in bad[:12]]
    checks.append(Check("solver records consistent with each other and with the recomputed "
                        "objective", float(len(bad)), 0.0, "differences", not bad,
                        f"relative tolerance {REL_TOL:g}"))
    return checks

