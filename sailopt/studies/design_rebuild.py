"""A design result's solution rebuilt from what result.json stores of the design (for
``sailopt check``): the design values, the per-bin schedule (quasi-static) or the orbits (periodic:
period, preload, the windage law's ceiling, node states), evaluated with the study's current NLP
model. Every figure of the result is then rebuilt from this solution by the very code
``sailopt run`` uses (:func:`.design.design_outcome`).

What is not a function of the design is a record of the search: every start's end, every sail
count's end, every stage's iterations and wall time, IPOPT's history. None of it is in
result.json or the certified CSVs: it is the search log (``log/``), which the certificate reads
no number from and names as not certified. result.json keeps the kept solve's IPOPT status
(carried over and checked: a success for a feasible result, :func:`solver_records`; the
certificate's KKT re-solve shows the design is an optimum) and (periodic) the homotopy's
quasi-static first stage (carried over). The sensitivities are certified as multipliers of the
stored design by the KKT conditions, with no re-solve (:func:`.duals.kkt_certificate`)."""

from __future__ import annotations

import math

import numpy as np

from ..config.studies import DesignStudy
from ..physics.station import Design
from ..problems import design as dn
from .design import model_constants, problem_inputs

OBJECTIVE_UNIT = dn.OBJECTIVE_UNITS

SOLVER_RECORDS = ("sensitivities", "aero_sensitivities")
"""Top-level keys of a design result not compared with the rebuilt bundle: the sensitivities,
certified instead as multipliers of the stored design (:func:`.duals.kkt_certificate`; within
their non-uniqueness a change is not a tamper), and the aerodynamic constants' sensitivities,
recomputed from the multipliers of the certificate's KKT re-solve (periodic: the least-squares
KKT multipliers of the stored design, as ``run`` computed them) and compared within
:data:`AERO_SENSITIVITY_REL` (:func:`aero_sensitivity_checks`). The search's records (starts, stages,
iterations, the other sail counts' ends) are in ``log/``, not in result.json."""
SOLVER_TABLES: tuple[str, ...] = ()
"""Certified tables of a design result not compared: none (the search's tables are in
``log/``, not certified)."""


class RebuildError(ValueError):
    """result.json does not hold what the rebuild needs (named in the message)."""


def _real(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) \
        and math.isfinite(value)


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
        if spec.robust:
            x = _scenario_schedules(spec, layout, x, design)
    return spec, inputs, x


def _scenario_schedules(spec, layout, x, design: dict):
    """x with a robust NLP's scenario copies of the bins set from ``design.scenario_schedules``."""
    stored = design.get("scenario_schedules")
    names = spec.aero_scenarios[1:]
    if not isinstance(stored, dict) or sorted(stored) != sorted(names):
        raise RebuildError(f"design.scenario_schedules: the scenarios {list(names)} expected")
    for c, name in enumerate(spec.aero_scenarios):
        if c == 0:
            continue
        sched = stored[name]
        where = f"design.scenario_schedules.{name}"
        if not isinstance(sched, list) or len(sched) != spec.n_bins:
            raise RebuildError(f"{where}: {spec.n_bins} wind bins expected")
        for j, b in enumerate(sched):
            if not isinstance(b, dict):
                raise RebuildError(f"{where}[{j}] is not a mapping")
            x = layout.with_values(x, {
                layout.names[layout.bin_index(j, "amplitude_rad", c)]:
                    math.radians(_f(b.get("amplitude_deg"), f"{where}[{j}].amplitude_deg")),
                layout.names[layout.bin_index(j, "windage", c)]:
                    _f(b.get("windage"), f"{where}[{j}].windage"),
                layout.names[layout.bin_index(j, "preload_m", c)]:
                    _f(b.get("preload_m"), f"{where}[{j}].preload_m")})
    return x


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
    """(spec, inputs, the kept solution, [it]) rebuilt from result.json: the kept solution
    evaluated at the stored design, its IPOPT status carried over. The search's records (stages,
    starts, the other sail counts' ends) are not in result.json: the rebuilt solution has none,
    so the rebuilt bundle's log/ holds the log's files with no rows (the certificate compares
    only their names)."""
    spec, inputs, x = rebuilt_x(study, result)
    solver = result["solver"]
    rs = solver["status"]
    if not isinstance(rs, str):
        raise RebuildError("solver.status is not a string")
    sol = evaluated(spec, inputs, x, status=dn.status_of(rs), return_status=rs)
    return spec, inputs, sol, [sol]


def kkt_resolve(spec, inputs, sol: dn.DesignSolution) -> dn.DesignSolution:
    """IPOPT from the rebuilt design (cold multipliers): at a KKT point of the current model it
    stays put."""
    return dn.design_nlp(spec).solve(inputs.site, inputs.limits, inputs.bounds, sol.x)


def solver_records(d, result: dict, spec, sol) -> list:
    """The kept solve's IPOPT status, a record of the search carried over: a success exactly
    when the result is feasible and the design converged (the certificate's KKT re-solve shows
    the stored design is an optimum of the current model). Every other record of the search
    (starts, stages, iterations, wall times, the other sail counts' ends, IPOPT's history) is
    in ``log/``: not read here, named as not certified by the certificate."""
    from .recompute import Check

    status = result["solver"]["status"]
    bad: list[str] = []
    if (result.get("status") == "feasible") and status not in dn.SUCCESS:
        bad.append(f"solver.status {status!r} for a feasible result")
    checks = [Check(f"solver record: {b}", 0.0, None, "-", False) for b in bad]
    checks.append(Check("solver status consistent with the result's status", float(len(bad)),
                        0.0, "differences", not bad))
    return checks


AERO_SENSITIVITY_REL = 1e-3
"""Relative agreement (plus the same fraction of the largest |sensitivity| as a floor) of a
stored aerodynamic sensitivity with the one recomputed from the KKT re-solve's multipliers:
multipliers are less accurate than primal figures (as the duals' certificate)."""


def aero_sensitivity_checks(result: dict, spec, inputs, again: dn.DesignSolution | None) -> list:
    """The stored ``aero_sensitivities`` recomputed as ∂L/∂c by
    :func:`sailopt.studies.design.aero_sensitivity_record` at ``again`` and compared constant
    by constant: a quasi-static design's at the KKT re-solve's optimum with its multipliers, a
    periodic design's at the rebuilt stored design (``again``: the rebuilt solution; its
    multipliers, the least-squares ones of the KKT conditions there, are a function of the
    stored x alone); ``again`` None: a design that must store none (ring_wing model,
    unconverged). Each entry must hold exactly the writer's fields, its numbers as numbers; d
    objective / d constant within :data:`AERO_SENSITIVITY_REL`, the constant's value to 1e-9
    and the elasticity exactly (1e-5) d × value / objective of the stored d, so an elasticity
    cannot be edited within the multipliers' tolerance."""
    from .design import aero_sensitivity_record
    from .recompute import Check

    stored = result.get("aero_sensitivities", [])
    fresh = [] if again is None else aero_sensitivity_record(spec, again, inputs)
    if not isinstance(stored, list) or len(stored) != len(fresh):
        return [Check(f"aero_sensitivities: {len(fresh)} constants expected", 0.0, None, "-",
                      False)]
    if not fresh:
        return []
    floor = AERO_SENSITIVITY_REL * max(abs(r["d_objective_d_constant"]) for r in fresh)
    # the objective the elasticities divide by, at the re-solve's optimum (the stored design's
    # to 1e-6, the KKT check above; periodic: the stored design's): a stored elasticity is
    # d * value / objective of its own d
    objective = float(again.outputs["aep_J"]) if spec.objective == "aep" else None
    worst, bad = 0.0, []
    for s, f in zip(stored, fresh, strict=True):
        c = f["constant"]
        if not isinstance(s, dict) or s.get("constant") != c or s.get("unit") != f["unit"]:
            bad.append(f"aero_sensitivities: {c} expected")
            continue
        if set(s) != set(f):  # a field the writer does not write is not a figure check has
            bad += [f"aero_sensitivities: {c}.{k}: recorded, but not a figure this result has"
                    for k in sorted(set(s) - set(f))]
            bad += [f"aero_sensitivities: {c}.{k}: missing" for k in sorted(set(f) - set(s))]
            continue
        d_s, v_s, el_s, el_f = (s["d_objective_d_constant"], s["value"], s["elasticity"],
                                f["elasticity"])
        numbers = [d_s, v_s] + ([] if el_s is None else [el_s])
        if not all(_real(x) for x in numbers):
            bad.append(f"aero_sensitivities: {c} malformed (not a number)")
            continue
        err = abs(float(d_s) - f["d_objective_d_constant"])
        tol = AERO_SENSITIVITY_REL * abs(f["d_objective_d_constant"]) + floor
        worst = max(worst, err / tol if tol > 0 else 0.0)
        if err > tol:
            bad.append(f"aero_sensitivities: {c} stored {d_s!r}, recomputed "
                       f"{f['d_objective_d_constant']:.6g} {f['unit']}")
        if not math.isclose(float(v_s), f["value"], rel_tol=1e-9, abs_tol=1e-12):
            bad.append(f"aero_sensitivities: {c}.value stored {v_s!r}, the model's "
                       f"{f['value']!r}")
        if (el_s is None) != (el_f is None) or (el_f is not None and not math.isclose(
                float(el_s), float(d_s) * float(v_s) / objective, rel_tol=1e-5,
                abs_tol=1e-12)):
            bad.append(f"aero_sensitivities: {c}.elasticity stored {el_s!r}, recomputed "
                       + ("null" if el_f is None else
                          f"{float(d_s) * float(v_s) / objective:.6g} (d objective / d "
                          "constant x value / objective)"))
    checks = [Check(b, 0.0, None, "-", False) for b in bad[:8]]
    source = ("the least-squares KKT multipliers of the stored design" if spec.periodic
              else "the KKT re-solve's multipliers")
    checks.append(Check(f"aerodynamic sensitivities recomputed from {source} "
                        f"({len(fresh)} constants)", worst, 1.0,
                        "error / tolerance", not bad))
    return checks
