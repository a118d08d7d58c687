"""NSGA-II (pymoo, the optional ``bench`` extra) against the ε-constraint Pareto front on
hypervolume (issue 18): the same quasi-static design NLP's model functions and rows, NSGA-II
given a multiple of the ε-constraint chain's wall time.

pymoo is imported only inside :func:`bench_nsga2_vs_epsilon`; without it the benchmark is
reported as skipped (:data:`SKIP_REASON`)."""

from __future__ import annotations

import time

import casadi as ca
import numpy as np

from sailopt import backend as bk

from ..problems import design as dn

SKIP_REASON = "pymoo not installed (pip install sailopt[bench])"

#: which model output each swept limit bounds (the front's second objective; a front point
#: records the cost, so only the cost budget's front is compared)
LIMIT_OUTPUTS = {"cost_budget": "cost"}

_KWH_J = 3.6e6


def pymoo_available() -> bool:
    """Whether pymoo can be imported (the ``bench`` extra is installed)."""
    try:
        import pymoo  # noqa: F401
    except ImportError:
        return False
    return True


def hypervolume_2d(points, ref) -> float:
    """Exact hypervolume of a set of 2-D points, both objectives minimised: the area dominated
    by ``points`` and bounded by the reference point ``ref``. Points not strictly better than
    ``ref`` in both objectives (or not finite) add nothing; dominated points add nothing."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    ref = np.asarray(ref, dtype=float).reshape(2)
    pts = pts[np.all(np.isfinite(pts), axis=1) & np.all(pts < ref, axis=1)]
    hv, best = 0.0, float(ref[1])
    for f1, f2 in pts[np.lexsort((pts[:, 1], pts[:, 0]))]:  # by f1, ties by f2
        if f2 < best:
            hv += (float(ref[0]) - f1) * (best - f2)
            best = float(f2)
    return hv


def _nondominated(points: np.ndarray) -> np.ndarray:
    """The 2-D non-dominated subset (minimisation), sorted by the first objective."""
    pts = points[np.lexsort((points[:, 1], points[:, 0]))]
    keep, best = [], np.inf
    for i, (_, f2) in enumerate(pts):
        if f2 < best:
            keep.append(i)
            best = f2
    return pts[keep]


class RowsEvaluator:
    """The design NLP's scaled rows, AEP and the swept quantity at many scaled points at once
    (one CasADi call per population), and pymoo's ``G ≤ 0`` form of the rows: ``g − ub`` and
    ``lb − g`` for the inequality rows, ``|g − b| `` for the equality rows, each less ``tol``
    (a point with every scaled row within ``tol`` of its bounds is feasible); the swept row's
    bound is ``swept_max``."""

    def __init__(self, nlp: dn.DesignNLP, site, limits: dict, limit_name: str,
                 swept_max: float, tol: float):
        xs, p = nlp.nlp["x"], nlp.nlp["p"]
        outs = nlp.model(xs, p)
        names = nlp.output_names
        aep = outs[1 + names.index("aep_J")]
        swept = outs[1 + names.index(LIMIT_OUTPUTS[limit_name])]
        self.fn = ca.Function("nsga_rows", [xs, p], [nlp.nlp["g"], aep, swept])
        self.params = np.asarray(nlp.params(site)).ravel()
        lo, hi = nlp.row_bounds(dict(limits) | {limit_name: float(swept_max)})
        fin_hi, fin_lo = np.isfinite(hi), np.isfinite(lo)
        self.eq = fin_hi & fin_lo & (hi == lo)
        self.hi_in, self.lo_in = fin_hi & ~self.eq, fin_lo & ~self.eq
        self.lo, self.hi, self.tol = lo, hi, float(tol)
        self.n_constraints = int(self.eq.sum() + self.hi_in.sum() + self.lo_in.sum())

    def __call__(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(objectives [swept, −AEP kWh], G, feasible) for scaled points ``z`` (one per row)."""
        z = np.atleast_2d(z)
        g, aep, swept = (bk.to_numpy(v) for v in self.fn.map(len(z))(
            z.T, np.repeat(self.params[:, None], len(z), axis=1)))
        g = np.atleast_2d(g).reshape(len(self.lo), len(z)).T
        G = np.hstack([g[:, self.hi_in] - self.hi[self.hi_in],
                       self.lo[self.lo_in] - g[:, self.lo_in],
                       np.abs(g[:, self.eq] - self.hi[self.eq])]) - self.tol
        F = np.column_stack([np.ravel(swept), -np.ravel(aep) / _KWH_J])
        return F, G, np.all(G <= 0.0, axis=1)


class _Record:
    """What NSGA-II's evaluations saw: their count, the first feasible one's number and the
    non-dominated feasible points of each batch."""

    def __init__(self):
        self.n_evaluations, self.first_feasible = 0, None
        self.feasible: list[np.ndarray] = []

    def add(self, F: np.ndarray, feasible: np.ndarray) -> None:
        if feasible.any():
            if self.first_feasible is None:
                self.first_feasible = self.n_evaluations + int(np.argmax(feasible)) + 1
            self.feasible.append(_nondominated(F[feasible]))
        self.n_evaluations += len(F)


def _pymoo_problem(rows: RowsEvaluator, zl: np.ndarray, zu: np.ndarray, record: _Record):
    """The pymoo Problem of the scaled variables in [zl, zu], its batches evaluated by
    ``rows`` and recorded in ``record`` (pymoo imported here, never at module import)."""
    from pymoo.core.problem import Problem

    class DesignProblem(Problem):
        def __init__(self):
            super().__init__(n_var=len(zl), n_obj=2, n_ieq_constr=rows.n_constraints,
                             xl=zl, xu=zu)

        def _evaluate(self, X, out, *args, **kwargs):
            F, G, feasible = rows(X)
            record.add(F, feasible)
            out["F"], out["G"] = F, G

    return DesignProblem()


def epsilon_front(spec, site, limits, bounds, design0, epsilons, limit_name, warm, n_starts):
    """The ε-constraint chain of :func:`sailopt.problems.pareto.epsilon_chain` timed with the
    NLP's build (the cache of built NLPs cleared first): (points, wall time s)."""
    from ..problems.pareto import epsilon_chain

    dn.design_nlp.cache_clear()
    t0 = time.perf_counter()
    points = epsilon_chain(spec, site, limits, bounds, design0, list(epsilons), limit_name,
                           warm, n_starts=n_starts)
    return points, time.perf_counter() - t0


def bench_nsga2_vs_epsilon(study, time_factor: float = 20.0, pop_size: int = 100,
                           tol: float = 1e-4, seed: int = 1) -> dict:
    """For each sail count of the Pareto ``study``: its ε-constraint front (timed, build
    included), then NSGA-II (population ``pop_size``) on the same NLP's variables (scaled,
    within their bounds), objectives (the swept quantity, −AEP) and rows (:class:`RowsEvaluator`,
    the swept row bounded by the sweep's last value, feasibility tolerance ``tol`` on the
    scaled rows: IPOPT's default constr_viol_tol), for ``time_factor`` × the front's wall time.
    Its initial population holds the study's own start points (those of the chain's cold
    solve) and uniform draws in the bounds. Both fronts' hypervolume (exact, in the swept
    quantity and −AEP in kWh) with the reference point (sweep's last value, 0 kWh); NSGA-II's
    from its final population and from every feasible point it evaluated."""
    if not pymoo_available():
        return {"status": "skipped", "reason": SKIP_REASON}
    import pymoo
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.indicators.hv import HV
    from pymoo.optimize import minimize
    from pymoo.termination.max_time import TimeBasedTermination

    from ..studies.design import problem_inputs

    limit_name = study.pareto.limit
    if limit_name not in LIMIT_OUTPUTS:
        return {"status": "error", "error": f"no model output known for limit {limit_name!r}"}
    specs, site, limits, bounds, design0 = problem_inputs(study)
    epsilons = list(study.pareto.values())
    swept_max = max(epsilons)
    ref = np.array([swept_max, 0.0])
    rng = np.random.default_rng(seed)
    eps_pts, nsga_final, nsga_all, per_count = [], [], [], []
    for spec in specs:
        points, front_wall = epsilon_front(spec, site, limits, bounds, design0, epsilons,
                                           limit_name, study.pareto.warm_start, study.n_starts)
        ok = [p for p in points if p.ok]
        front = np.array([[p.cost, -p.aep_J / _KWH_J] for p in ok]).reshape(-1, 2)
        eps_pts.append(front)

        nlp = dn.design_nlp(spec)
        rows = RowsEvaluator(nlp, site, limits, limit_name, swept_max, tol)
        lbx, ubx = nlp.x_bounds(bounds)
        zl, zu = lbx / nlp.x_scale, ubx / nlp.x_scale
        starts = [np.clip(dn.initial_guess(nlp, d, site, bounds, limits), lbx, ubx) / nlp.x_scale
                  for d in dn.start_designs(design0, study.n_starts, "perturbed", bounds,
                                            spec.n_bins)]
        x0 = np.vstack([*starts, zl + rng.random((pop_size - len(starts), len(zl))) * (zu - zl)])
        record = _Record()
        budget = time_factor * front_wall
        t0 = time.perf_counter()
        res = minimize(_pymoo_problem(rows, zl, zu, record),
                       NSGA2(pop_size=pop_size, sampling=x0),
                       TimeBasedTermination(budget), seed=seed, verbose=False)
        nsga_wall = time.perf_counter() - t0
        _, G_end, feas_end = rows(res.pop.get("X"))
        final = res.pop.get("F")[feas_end]
        seen = (_nondominated(np.vstack(record.feasible)) if record.feasible
                else np.empty((0, 2)))
        nsga_final.append(final)
        nsga_all.append(seen)
        hv_eps = hypervolume_2d(front, ref)
        per_count.append({
            "n_sails": spec.n_sails, "n_variables": len(zl), "n_constraints": rows.n_constraints,
            "epsilon_points": len(points), "epsilon_points_converged": len(ok),
            "epsilon_wall_time_s": front_wall,
            "epsilon_iterations": sum(p.iterations for p in points),
            "nsga2_time_budget_s": budget, "nsga2_wall_time_s": nsga_wall,
            "nsga2_generations": int(res.algorithm.n_gen),
            "nsga2_evaluations": record.n_evaluations,
            "nsga2_feasible_in_final_population": int(feas_end.sum()),
            "nsga2_first_feasible_at_evaluation": record.first_feasible,
            # the final population's least violation: its best point's largest scaled row
            # residual beyond the bounds (at most the tolerance for a feasible point)
            "nsga2_least_max_row_violation_scaled": float(
                max(0.0, np.min(np.max(G_end, axis=1)) + tol)),
            "epsilon_best_aep_kWh": float(-front[:, 1].min()) if len(front) else None,
            "nsga2_best_aep_kWh": float(-seen[:, 1].min()) if len(seen) else None,
            "hypervolume_epsilon": hv_eps,
            "hypervolume_nsga2_final": hypervolume_2d(final, ref),
            "hypervolume_nsga2_all_evaluated": hypervolume_2d(seen, ref)})
    front = np.vstack(eps_pts)
    final, seen = np.vstack(nsga_final), np.vstack(nsga_all)
    hv_eps, hv_final, hv_seen = (hypervolume_2d(a, ref) for a in (front, final, seen))
    # NSGA-II points that no ε point weakly dominates: what the ε front misses
    beyond = (int(sum(not np.any(np.all(front <= q, axis=1)) for q in _nondominated(seen)))
              if len(seen) else 0)
    pymoo_hv = HV(ref_point=ref)
    return {
        "limit": limit_name, "objectives": [f"{LIMIT_OUTPUTS[limit_name]} (minimised)",
                                            "-AEP kWh (minimised)"],
        "reference_point": ref.tolist(), "time_factor": time_factor, "pop_size": pop_size,
        "feasibility_tolerance_scaled": tol, "seed": seed, "pymoo": pymoo.__version__,
        "per_n_sails": per_count,
        "hypervolume_epsilon": hv_eps, "hypervolume_nsga2_final": hv_final,
        "hypervolume_nsga2_all_evaluated": hv_seen,
        "hypervolume_ratio_nsga2_over_epsilon": hv_final / hv_eps if hv_eps > 0 else None,
        "hypervolume_ratio_nsga2_all_over_epsilon": hv_seen / hv_eps if hv_eps > 0 else None,
        "hypervolume_epsilon_pymoo": float(pymoo_hv(front)) if len(front) else 0.0,
        "hypervolume_nsga2_final_pymoo": float(pymoo_hv(final)) if len(final) else 0.0,
        "nsga2_points_not_dominated_by_epsilon_front": beyond,
        "epsilon_wall_time_s": sum(r["epsilon_wall_time_s"] for r in per_count),
        "nsga2_wall_time_s": sum(r["nsga2_wall_time_s"] for r in per_count),
        "nsga2_evaluations": sum(r["nsga2_evaluations"] for r in per_count)}
