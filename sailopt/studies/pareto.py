"""Study kind ``pareto``: ε-constraint front of the design NLP — the largest AEP for each value of
a limit (the cost budget by default) — one warm-started chain per allowed number of sails, the
best count kept per point, failed and dominated points marked, never dropped. The chosen design
(the largest AEP per cost among the Pareto points) is reported under the named aerodynamic
scenarios with its aerodynamic sensitivities, as a design study reports its design
(:func:`chosen_aerodynamics`).

Storage and resume: every solved point is stored atomically as it finishes (serial runs); a
resumed chain continues after its last stored point, warm-starting from it. With ``--workers`` or
``--scheduler`` each sail count's chain is one Dask task, stored when it returns; the chains are the
same computations wherever they run, so the front is identical to the serial one."""

from __future__ import annotations

import math
import sys
from functools import partial
from pathlib import Path

import numpy as np

from ..config.loader import parse_study_dict
from ..config.studies import ParetoStudy
from ..physics.station import Design
from ..problems.audit import audit_power, audit_summary
from ..problems.pareto import FrontPoint, epsilon_chain, mark_front
from . import build
from .design import (
    add_aero_scenarios_table,
    aero_scenarios_line,
    aero_scenarios_record,
    aero_sensitivity_record,
    model_constants,
    problem_inputs,
)
from .design_full_model import rest_check
from .outcome import StudyOutcome
from .points import Execution, read_sealed, run_points, sealed_text
from .results import ResultBundle, atomic_write_text, points_store, quantity, versions

_KWH_J = 3.6e6


def _point_file(store: Path, n_sails: int, index: int) -> Path:
    return store / f"pareto-n{n_sails}-{index:03d}.json"


def _say(line: str) -> None:
    """A line about a stored point that ``--resume`` does not reuse (on stderr, also with
    ``--quiet``: it is a warning, not progress)."""
    sys.stderr.write(f"  pareto --resume: {line}\n")
    sys.stderr.flush()


def _stored_points(folders: list[Path], n_sails: int, key: dict, say=_say) -> list[FrontPoint]:
    """The leading run of stored points of this chain that belong to this very study (from the
    running study's hidden folder, else the previous result's points/); a point whose hash does
    not match ends the run, said in one line."""
    out = []
    for i in range(10_000):
        path = next((f / _point_file(f, n_sails, i).name for f in folders
                     if _point_file(f, n_sails, i).is_file()), None)
        if path is None:
            break
        data = read_sealed(path)  # unreadable or its hash does not match: recomputed from here
        if data is None or data.get("key") != key or not isinstance(data.get("point"), dict):
            say(f"points/{path.name}: " + ("not a point file with a matching SHA-256"
                                           if data is None else "a point of another study")
                + "; recomputed with the points after it")
            break
        try:
            out.append(FrontPoint.from_dict(data["point"]))
        except TypeError:
            say(f"points/{path.name}: not a point record; recomputed with the points after it")
            break
    return out


def _trusted(study: ParetoStudy, n_sails: int, points: list[FrontPoint], inputs,
             say=_say) -> list[FrontPoint]:
    """The leading stored points that pass the certificate's re-evaluation
    (:func:`.stored_points.trusted_prefix`): a point edited and re-sealed is recomputed."""
    from .stored_points import trusted_prefix

    return points[:trusted_prefix(study, n_sails, [p.to_dict() for p in points], say, inputs)]


def _chain_accepted(study: ParetoStudy, counts: list[int], inputs, say=_say):
    """For ``run_points``: whether a stored chain result (distributed runs store a sail count's
    whole chain as one point) may be reused: all its points re-evaluated like ``check`` does;
    a chain with a failing point is recomputed whole (one Dask task)."""
    n_eps = len(study.pareto.values())

    def accept(i: int, res: dict) -> bool:
        n = counts[i]
        pts = res.get("points") if isinstance(res, dict) else None
        if not isinstance(pts, list) or len(pts) != n_eps \
                or not all(isinstance(p, dict) for p in pts):
            say(f"the stored chain of {n} sails is not a whole chain; recomputed")
            return False
        lines: list[str] = []
        from .stored_points import trusted_prefix

        if trusted_prefix(study, n, pts, lines.append, inputs) == n_eps:
            return True
        say(f"{lines[0].split(';')[0]}; the chain of {n} sails recomputed")
        return False

    return accept


def pareto_chain(payload: dict, base_dir: Path | None = None, store: Path | None = None,
                 progress=None) -> dict:
    """All ε points of one sail count (a pure function of the payload and the stored points);
    ``progress(n_done)`` is called as each point is kept (reused ones included)."""
    study = parse_study_dict(payload["study"], "pareto chain")
    n = int(payload["n_sails"])
    specs, site, limits, bounds, start = problem_inputs(study)
    (spec,) = [s for s in specs if s.n_sails == n]
    key = {"study": payload["study"], "n_sails": n}
    done = [FrontPoint.from_dict(d) for d in payload.get("done", [])]

    def keep(point: FrontPoint) -> None:
        if store is not None:
            i = len(done_and_new)
            atomic_write_text(_point_file(store, n, i),
                              sealed_text({"key": key, "point": point.to_dict()}))
        done_and_new.append(point)
        if progress is not None:
            progress(len(done_and_new))

    done_and_new = []
    for point in done:  # reused points go into the new store too: the result keeps every point
        keep(point)
    epsilon_chain(spec, site, limits, bounds, start, study.pareto.values(),
                  study.pareto.limit, study.pareto.warm_start, done, keep, study.n_starts)
    return {"points": [p.to_dict() for p in done_and_new]}


def front_of(chains: dict[int, list[FrontPoint]], epsilons: list[float]):
    """For each ε the best converged point over the sail counts (or the first failed one)."""
    front = []
    for i, _eps in enumerate(epsilons):
        candidates = [pts[i] for pts in chains.values() if i < len(pts)]
        good = [p for p in candidates if p.ok]
        front.append(max(good, key=lambda p: p.aep_J) if good else candidates[0])
    return front


def run_pareto(study: ParetoStudy, base_dir: Path | None = None, quiet: bool = False,
               execution: Execution | None = None, **_):
    ex = execution or Execution(quiet=quiet)
    study_json = study.model_dump(mode="json")
    counts = sorted(set(study.n_sails))
    distributed = bool(ex.workers or ex.scheduler)
    store = points_store(ex.out_dir) if ex.out_dir is not None else None
    chains: dict[int, list[FrontPoint]] = {}
    reused = 0
    inputs = problem_inputs(study) if ex.resume else None
    if distributed:
        payloads = [{"study": study_json, "n_sails": n} for n in counts]
        run = run_points("pareto-chain", payloads, partial(pareto_chain, base_dir=base_dir), ex,
                         accept=_chain_accepted(study, counts, inputs) if ex.resume else None)
        for n, res in zip(counts, run.results, strict=True):
            chains[n] = [FrontPoint.from_dict(d) for d in res["points"]]
    else:
        for n in counts:
            key = {"study": study_json, "n_sails": n}
            folders = [store, ex.out_dir / "points"] if store is not None else []
            # hash-checked, then re-evaluated as check does (a re-sealed edit is recomputed)
            done = _trusted(study, n, _stored_points(folders, n, key), inputs) \
                if ex.resume else []
            reused += len(done)
            bar = build.ProgressBar(f"budgets solved, {n} sail(s)", len(study.pareto.values()),
                                    quiet=ex.quiet)
            try:
                res = pareto_chain({"study": study_json, "n_sails": n,
                                    "done": [p.to_dict() for p in done]}, base_dir, store,
                                   progress=bar.update)
            finally:
                bar.close()
            chains[n] = [FrontPoint.from_dict(d) for d in res["points"]]
    return pareto_outcome(study, chains, reused)


def pareto_outcome(study: ParetoStudy, chains: dict[int, list[FrontPoint]],
                   reused: int = 0) -> StudyOutcome:
    """The result of a Pareto study from its chains' points: every figure of result.json and
    the tables is a function of the points (``sailopt check`` calls this on the points it
    re-evaluated)."""
    study_json = study.model_dump(mode="json")
    eps = study.pareto.values()
    front = front_of(chains, eps)
    labels = mark_front(front)
    iterations = sum(p.iterations for pts in chains.values() for p in pts)
    chosen = _choose(front, labels)
    rows = [[p.epsilon, p.n_sails, lab, p.status, p.return_status, p.aep_J / _KWH_J, p.cost,
             p.peak_leg_force_N, *[p.design[k] for k in sorted(p.design)]]
            for p, lab in zip(front, labels, strict=True)]
    all_rows = [[p.epsilon, n, p.status, p.return_status, p.aep_J / _KWH_J, p.cost]
                for n, pts in chains.items() for p in pts]
    n_failed = labels.count("failed")
    n_pareto = labels.count("pareto")
    failures = []
    if n_pareto == 0:
        failures.append("no converged point on the front")
    if n_failed:
        failures.append(f"{n_failed} point(s) did not converge (kept on the front, marked "
                        "'failed')")
    audit_lines = []
    for p in front:
        if p.ok:
            for v_sail, power, cd in p.bins:
                audit_lines += audit_power(f"ε {p.epsilon:.6g}: {v_sail:.3g} m/s at the sail",
                                           "sailopt consistent", power, v_sail,
                                           float(result_density(study)),
                                           {"sail planform": p.planform_area_m2},
                                           {"sail planform": cd})
    audit = audit_summary(audit_lines)
    if audit["verdict"] != "pass":
        failures.append("physics audit")
    status = ("feasible" if not failures else "not_converged" if n_failed else "infeasible")
    rest, flags = (None, []) if chosen is None else rest_check(Design.from_values(
        front[chosen].design, n_sails=front[chosen].n_sails, constants=model_constants(study)))
    aero, aero_rows, aero_sens = (None, [], []) if chosen is None else chosen_aerodynamics(
        study, front[chosen])
    result = {
        "study": study_json, "kind": study.kind, "status": status,
        "design": {"chosen_point": quantity(chosen, "-", "index of the chosen design on the front "
                                            "(largest AEP per cost among the Pareto points)"),
                   "chosen": front[chosen].design if chosen is not None else None},
        "kpis": {"n_points": len(front), "n_pareto": n_pareto,
                 "n_dominated": labels.count("dominated"), "n_failed": n_failed,
                 "chosen_aep_kWh": front[chosen].aep_J / _KWH_J if chosen is not None else None,
                 "chosen_cost": front[chosen].cost if chosen is not None else None},
        # a failed point keeps its place on the front but no figures: its iterate is not a result
        "front": [{"epsilon": p.epsilon, "n_sails": p.n_sails, "label": lab, "status": p.status,
                   "return_status": p.return_status,
                   "aep_J": p.aep_J if p.ok else None, "cost": p.cost if p.ok else None,
                   "peak_leg_force_N": p.peak_leg_force_N if p.ok else None}
                  for p, lab in zip(front, labels, strict=True)],
        "constraints": [], "audit": audit,
        "solver": {"status": "success" if not n_failed else "not converged at some points",
                   "name": "ipopt, ε-constraint chain", "warm_start": study.pareto.warm_start,
                   "note": "every solve's iterations and whether its warm start held are in "
                           "log/solves.csv (the search log, not certified)"},
        "versions": versions(), "full_model_at_rest": rest, "flags": flags}
    if aero is not None:  # the chosen design's, as a design study records its own
        result["aerodynamics"], result["aero_sensitivities"] = aero, aero_sens
    b_header = ["epsilon", "n_sails", "label", "status", "return_status", "aep_kWh", "cost",
                "peak_leg_force_N", *sorted(front[0].design)]
    bundle = ResultBundle(result=result)
    bundle.add_table("front", b_header, rows)
    bundle.add_table("all_solves", ["epsilon", "n_sails", "status", "return_status", "aep_kWh",
                                    "cost"], all_rows)
    # the search log (log/, not certified: README "The certificate"): how each point was
    # reached, which no check can recompute without re-running the chain
    bundle.add_log("solves", ["epsilon", "n_sails", "status", "iterations", "warm"],
                   [[p.epsilon, n, p.status, p.iterations, p.warm]
                    for n, pts in chains.items() for p in pts])
    if aero is not None:
        add_aero_scenarios_table(bundle, aero, aero_rows)
    text = "\n".join([
        f"pareto study '{study.name}': {len(front)} points ({n_pareto} Pareto, "
        f"{labels.count('dominated')} dominated, {n_failed} failed), {iterations} IPOPT "
        f"iterations in all",
        *[f"  {lab:9} {study.pareto.limit} ≤ {p.epsilon:9.4g}: AEP {p.aep_J / _KWH_J:8.4g} kWh, "
          f"cost {p.cost:8.4g}, n_sails {p.n_sails} ({p.return_status})"
          for p, lab in zip(front, labels, strict=True)],
        f"  chosen: point {chosen}" if chosen is not None else "  no design chosen",
        *([] if aero is None else [aero_scenarios_line(aero, "chosen design's AEP")]),
        *[f"  !! FLAG (chosen design): {f}" for f in flags]])
    return StudyOutcome(bundle, text, ok=not failures, failures=failures,
                        run_notes={"pareto_points_reused": reused})


def chosen_aerodynamics(study: ParetoStudy, point: FrontPoint):
    """(scenario record, its per-bin table rows, sensitivities) of the front's chosen design
    ``point`` by the design study's own functions at the point's ε
    (:func:`.design.aero_scenarios_record`: the AEP per named scenario with the hardware fixed
    and the schedule re-optimised; :func:`.design.aero_sensitivity_record`: ∂L/∂c from the
    point's stored row multipliers, IPOPT's, which ``check`` certifies as multipliers of its x);
    (None, [], []) for the ring_wing model. A function of the stored point alone (x, its
    multipliers, ε), so ``check`` recomputes it from the re-evaluated point. Only the chosen
    point: five hardware-fixed re-solves of the quasi-static model (measured at the shipped
    front's chosen point: 39 s in a fresh process with the scenario NLPs' builds, 8 s without)."""
    from .design_rebuild import evaluated

    inputs = problem_inputs(study)
    (spec,) = [s for s in inputs.specs if s.n_sails == point.n_sails]
    inputs = inputs._replace(limits=dict(inputs.limits) | {study.pareto.limit: point.epsilon})
    sol = evaluated(spec, inputs, np.asarray(point.x, dtype=float), status=point.status,
                    return_status=point.return_status).with_changes(
        lam_x=np.asarray(point.lam_x, dtype=float), lam_g=np.asarray(point.lam_g, dtype=float))
    record, rows = aero_scenarios_record(study, spec, sol, inputs.limits)
    if record is None:
        return None, [], []
    return record, rows, aero_sensitivity_record(spec, sol, inputs)


def result_density(study) -> float:
    return build.air_density_kg_m3(study.site)


def _choose(front: list[FrontPoint], labels: list[str]) -> int | None:
    best, best_ratio = None, -math.inf
    for i, (p, lab) in enumerate(zip(front, labels, strict=True)):
        if lab == "pareto" and p.cost > 0 and p.aep_J / p.cost > best_ratio:
            best, best_ratio = i, p.aep_J / p.cost
    return best
