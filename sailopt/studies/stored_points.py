"""The stored points of a result (``points/``) read for ``sailopt check``: every file must carry
a matching SHA-256 (:func:`.points.sealed_text`); a Pareto result's points are re-evaluated with
the current NLP model at their stored x, and the front is rebuilt from them by the code
``sailopt run`` uses (:func:`.pareto.pareto_outcome`)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..config.studies import ParetoStudy
from ..problems import design as dn
from ..problems.pareto import FrontPoint
from .design import problem_inputs
from .points import read_sealed
from .recompute import Check, tree_differences

_SERIAL = re.compile(r"pareto-n(\d+)-(\d{3})\.json")
_FIGURES = ("aep_J", "cost", "peak_leg_force_N", "design", "bins", "planform_area_m2")


def sealed_points(points_dir: Path) -> tuple[dict[str, dict], list[Check]]:
    """Every point file of ``points_dir`` whose hash matches (name → record), and a failing
    check for each one that does not, is not a regular file or is not a point file."""
    records, checks = {}, []
    for p in sorted(points_dir.iterdir()):
        if p.name == ".sailopt-result":
            continue
        rec = read_sealed(p) if p.suffix == ".json" else None
        if rec is None:
            checks.append(Check(f"points/{p.name}: not a point file with a matching SHA-256 "
                                "(edited, or written before points carried a hash)", 0.0, None,
                                "-", False))
        else:
            records[p.name] = rec
    checks.append(Check(f"points/: {len(records)} point files, each hash matches",
                        float(len(checks)), 0.0, "bad files", not checks))
    return records, checks


def _chains_from_records(study: ParetoStudy, records: dict[str, dict]):
    study_json = study.model_dump(mode="json")
    chains: dict[int, dict[int, dict]] = {}
    problems = []
    for name, rec in records.items():
        m = _SERIAL.fullmatch(name)
        if m:
            n, i = int(m.group(1)), int(m.group(2))
            if rec.get("key") != {"study": study_json, "n_sails": n}:
                problems.append(f"points/{name}: belongs to another study")
            chains.setdefault(n, {})[i] = rec.get("point")
        elif name.startswith("pareto-chain-"):
            payload, res = rec.get("payload", {}), rec.get("result", {})
            if payload.get("study") != study_json:
                problems.append(f"points/{name}: belongs to another study")
            n = int(payload.get("n_sails", -1))
            for i, pt in enumerate(res.get("points", [])):
                chains.setdefault(n, {})[i] = pt
        else:
            problems.append(f"points/{name}: not a point of a Pareto study")
    return chains, problems


def pareto_chains(study: ParetoStudy, records: dict[str, dict]):
    """(chains of re-evaluated FrontPoints by n_sails, checks): each point's figures recomputed
    at its stored x with the current model and compared with the stored ones; each converged
    point's rows within their bounds at its ε and a KKT point (a warm IPOPT re-solve from its
    x and multipliers keeps its objective to 1e-6) whose stored multipliers are multipliers of
    its x (:func:`.duals.stored_duals_certificate`); its ε and sail count are the study's."""
    raw, problems = _chains_from_records(study, records)
    eps = study.pareto.values()
    counts = sorted(set(study.n_sails))
    for n in counts:
        if sorted(raw.get(n, {})) != list(range(len(eps))):
            problems.append(f"points: the chain of {n} sails has {len(raw.get(n, {}))} of "
                            f"{len(eps)} points")
    for n in set(raw) - set(counts):
        problems.append(f"points: a chain of {n} sails, not among the study's n_sails")
    checks = [Check(p, 0.0, None, "-", False) for p in problems]
    if problems:
        return None, checks
    inputs = problem_inputs(study)
    chains: dict[int, list[FrontPoint]] = {}
    n_diff, n_kkt = 0, 0
    for n in counts:
        checker = PointChecker(study, n, inputs)
        chain = []
        for i in range(len(eps)):
            fresh, point_checks, n_point = checker.check(i, raw[n][i])
            checks += point_checks
            n_diff += n_point
            n_kkt += FrontPoint.from_dict(raw[n][i]).ok
            chain.append(fresh)
        chains[n] = chain
    checks.append(Check(f"points: every figure recomputed at the stored x ({n_kkt} converged "
                        "points re-solved, their stored multipliers certified)", float(n_diff),
                        0.0, "differences", not n_diff))
    return chains, checks


class PointChecker:
    """The certificate's checks of one stored point of a Pareto study's chain of ``n_sails``
    sails (the NLP built once per chain): used by :func:`pareto_chains`, and by the tests that
    tamper with one point at a time."""

    def __init__(self, study: ParetoStudy, n_sails: int, inputs=None):
        self.study, self.n_sails = study, n_sails
        self.inputs = inputs if inputs is not None else problem_inputs(study)
        (self.spec,) = [s for s in self.inputs.specs if s.n_sails == n_sails]
        self.nlp = dn.design_nlp(self.spec)
        self.epsilons = study.pareto.values()

    def check(self, index: int, point: dict) -> tuple[FrontPoint, list[Check], int]:
        """(the point re-evaluated at its stored x, the failing checks, the number of
        differences) of the stored point record ``point`` (a ``FrontPoint`` dict), the
        ``index``-th of the chain: its figures recomputed at its x and compared, its ε and
        sail count the study's, and (converged) its rows, multipliers and KKT re-solve."""
        stored = FrontPoint.from_dict(point)
        n, eps = self.n_sails, self.epsilons
        where = f"points: {n} sails, point {index}"
        checks, n_diff = [], 0
        if stored.epsilon != eps[index] or stored.n_sails != n:
            checks.append(Check(f"{where}: ε {stored.epsilon!r} and {stored.n_sails} sails "
                                f"recorded, the study's point is ε {eps[index]!r} with {n}",
                                0.0, None, "-", False))
            n_diff += 1
        fresh, sol = _re_evaluated(self.nlp, self.spec, self.inputs, self.study, stored)
        diffs = tree_differences({k: getattr(fresh, k) for k in _FIGURES},
                                 {k: getattr(stored, k) for k in _FIGURES}, where)
        n_diff += len(diffs)
        checks += [Check(d, 0.0, None, "-", False) for d in diffs[:6]]
        if stored.ok:
            held = _point_holds(self.nlp, self.spec, self.inputs, self.study, stored, sol, where)
            checks += held
            n_diff += len(held)
        return fresh, checks, n_diff


def trusted_prefix(study: ParetoStudy, n_sails: int, points: list[dict], say,
                   inputs=None) -> int:
    """How many leading stored points of the chain of ``n_sails`` sails ``--resume`` may reuse:
    each (a ``FrontPoint`` dict, already hash-checked) re-evaluated the way ``sailopt check``
    does (:class:`PointChecker`: its figures at its stored x, its ε and sail count, its rows,
    multipliers and a warm KKT re-solve), up to the first that fails. The hash is a checksum,
    not a signature: a point edited and re-sealed with a fresh SHA-256 passes it but not this.
    ``say(line)`` gets one line for the failing point (the chain is recomputed from it: its
    successors were warm-started from it)."""
    if not points:
        return 0
    checker = PointChecker(study, n_sails, inputs)
    for i, point in enumerate(points):
        try:
            _, checks, n_diff = checker.check(i, point)
            bad = [c.name for c in checks if not c.ok]
        except (ValueError, TypeError, KeyError, IndexError) as exc:
            n_diff, bad = 1, [f"{type(exc).__name__}: {str(exc).splitlines()[0][:80]}"]
        if n_diff or bad:
            after = len(points) - i - 1
            say(f"points/pareto-n{n_sails}-{i:03d}.json: the stored point fails its "
                f"re-evaluation ({bad[0] if bad else 'a figure differs'}); recomputed"
                + (f", with the {after} stored point(s) after it" if after else ""))
            return i
    return len(points)


def _limits(inputs, study: ParetoStudy, eps: float) -> dict:
    return dict(inputs.limits) | {study.pareto.limit: float(eps)}


def _re_evaluated(nlp, spec, inputs, study, p: FrontPoint):
    from .design_rebuild import evaluated

    x = np.asarray(p.x, dtype=float)
    if x.shape != (len(nlp.x_names),):
        raise ValueError(f"a stored point of {p.n_sails} sails has {x.size} variables, the "
                         f"model {len(nlp.x_names)}")
    sol = evaluated(spec, inputs._replace(limits=_limits(inputs, study, p.epsilon)), x,
                    status=p.status, return_status=p.return_status)
    out = sol.outputs
    fresh = FrontPoint(
        p.epsilon, p.n_sails, p.status, p.return_status, float(out["aep_J"]), float(out["cost"]),
        float(sol.value("leg_force_design_N")), p.iterations, p.warm, p.x, p.lam_x, p.lam_g,
        {n: float(sol.value(n)) for n in dn.DESIGN_NAMES},
        [[float(out["wind_at_sail_m_s"][j]), float(out["power_W"][j]),
          float(out["drag_coefficient_max"][j])] for j in range(len(out["power_W"]))],
        float(out["planform_area_m2"]))
    return fresh, sol


def _point_holds(nlp, spec, inputs, study, p: FrontPoint, sol, where: str) -> list[Check]:
    bad = [name for (name, v, lo, hi, _), sc in zip(sol.rows, nlp.row_scale, strict=True)
           if v < lo - 1e-6 * float(sc) or v > hi + 1e-6 * float(sc)]
    checks = [Check(f"{where}: row {name} outside its bounds", 0.0, None, "-", False)
              for name in bad[:3]]
    from .duals import stored_duals_certificate

    # the stored duals (the next point's warm start) recomputed as multipliers of the stored x
    checks += [c for c in stored_duals_certificate(
        spec, inputs, np.asarray(p.x, dtype=float), p.lam_x, p.lam_g,
        _limits(inputs, study, p.epsilon), where) if not c.ok]
    again = nlp.solve(inputs.site, _limits(inputs, study, p.epsilon), inputs.bounds,
                      np.asarray(p.x), np.asarray(p.lam_x), np.asarray(p.lam_g), warm=True)
    err = abs(again.objective_value - sol.objective_value) / max(abs(sol.objective_value), 1e-12)
    if not (again.ok and err <= 1e-6):
        checks.append(Check(f"{where}: not a KKT point of the current model (warm re-solve "
                            f"{again.return_status}, objective moved by {err:.3g})", err, 1e-6,
                            "relative", False))
    return checks
