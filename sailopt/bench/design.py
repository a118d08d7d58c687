"""Benchmarks of the design NLP: IPOPT with exact derivatives against SciPy's SLSQP, given
finite-difference gradients or CasADi's exact gradient and Jacobian, on the same CasADi model
functions, from the same start with the same constraints; the growth of the quasi-static NLP's
time with the number of wind bins."""

from __future__ import annotations

import time
from dataclasses import replace

import casadi as ca
import numpy as np

from sailopt import backend as bk

from ..problems import design as dn

GRADIENTS = ("finite_differences", "exact")


class _TimeUp(Exception):
    """Raised inside SLSQP's constraint function once its time limit has passed."""


def slsqp(nlp: dn.DesignNLP, params, limits, bounds, x0_phys, time_limit_s: float | None = None,
          max_iterations: int = 500, gradients: str = "finite_differences") -> dict:
    """SLSQP on the NLP's own scaled f and g from x0; stopped after ``time_limit_s`` (s) if
    given (reported as such, with the point reached). ``gradients``: ``"finite_differences"``
    (SciPy's forward differences, one model evaluation per point) or ``"exact"`` (CasADi's
    objective gradient and constraint Jacobian of the same scaled f and g, built once here)."""
    from scipy.optimize import minimize

    if gradients not in GRADIENTS:
        raise ValueError(f"gradients must be one of {GRADIENTS}, got {gradients!r}")
    exact = gradients == "exact"
    p_vec = nlp.params(params)  # the site (a Site or its vector), the spec's aero constants
    xs, p, f_expr, g_expr = (nlp.nlp[k] for k in ("x", "p", "f", "g"))
    fg_fn = ca.Function("fg", [xs, p], [f_expr, g_expr])
    # the derivatives of the very expressions IPOPT is given (scaled as the NLP is)
    grad_fn = (ca.Function("fg_grad", [xs, p], [f_expr, g_expr, ca.gradient(f_expr, xs),
                                                  ca.jacobian(g_expr, xs)])
               if exact else None)
    lbx, ubx = nlp.x_bounds(bounds)
    lbg, ubg = nlp.row_bounds(limits)
    start = time.perf_counter()
    last = {"z": np.clip(x0_phys, lbx, ubx) / nlp.x_scale, "iterations": 0}
    cache: dict[bytes, tuple] = {}

    def fg(z) -> tuple:
        # SciPy differences f, the equality and the inequality rows separately at the same
        # points: one model evaluation per point keeps the baseline from paying 3x for that;
        # with exact gradients one evaluation gives f, g, grad f and the Jacobian
        key = np.asarray(z, dtype=float).tobytes()
        if key not in cache:
            if time_limit_s is not None and time.perf_counter() - start > time_limit_s:
                raise _TimeUp
            if len(cache) > 4 * len(lbx):
                cache.clear()
            if exact:
                f_val, g_val, df, jg = grad_fn(z, p_vec)
                cache[key] = (float(f_val), bk.to_numpy(g_val).ravel(),
                              bk.to_numpy(df).ravel(), np.array(ca.densify(jg)))
            else:
                f_val, g_val = fg_fn(z, p_vec)
                cache[key] = (float(f_val), bk.to_numpy(g_val).ravel())
        return cache[key]

    def g(z):
        return fg(z)[1]

    fin_hi, fin_lo = np.isfinite(ubg), np.isfinite(lbg)
    eq = fin_hi & fin_lo & (ubg == lbg)
    hi_in, lo_in = fin_hi & ~eq, fin_lo & ~eq
    cons = [{"type": "eq", "fun": lambda z: g(z)[eq] - ubg[eq]},
            {"type": "ineq", "fun": lambda z: np.concatenate(
                [(ubg - g(z))[hi_in], (g(z) - lbg)[lo_in]])}]
    if exact:
        cons[0]["jac"] = lambda z: fg(z)[3][eq]
        cons[1]["jac"] = lambda z: np.vstack([-fg(z)[3][hi_in], fg(z)[3][lo_in]])

    def keep(z):
        last["z"], last["iterations"] = np.array(z), last["iterations"] + 1

    timed_out, message, success = False, "", False
    try:
        res = minimize(lambda z: fg(z)[0], last["z"], method="SLSQP",
                       jac=(lambda z: fg(z)[2]) if exact else None,
                       constraints=cons, callback=keep,
                       bounds=list(zip(lbx / nlp.x_scale, ubx / nlp.x_scale, strict=True)),
                       options={"maxiter": max_iterations, "ftol": 1e-10})
        z, message, success = res.x, str(res.message), bool(res.success)
        iterations = int(res.nit)
    except _TimeUp:
        z, timed_out, iterations = last["z"], True, last["iterations"]
        message = f"stopped at the time limit {time_limit_s:.3g} s"
    wall = time.perf_counter() - start
    x = z * nlp.x_scale
    g_end = bk.to_numpy(fg_fn(z, p_vec)[1]).ravel()
    viol = float(np.max(np.concatenate([[0.0], (g_end - ubg)[fin_hi], (lbg - g_end)[fin_lo]])))
    return {"gradients": gradients, "success": success, "message": message,
            "iterations": iterations,
            "stopped_at_time_limit": timed_out, "wall_time_s": wall,
            "objective": dn.objective_of(nlp.spec, x, nlp.evaluate(x, params)[1]),
            "max_constraint_violation_scaled": viol}


def _comparison(nlp, ipopt: dn.DesignSolution, other: dict) -> dict:
    return {"ipopt": {"status": ipopt.return_status, "iterations": ipopt.iterations,
                      "wall_time_s": ipopt.wall_time_s, "objective": ipopt.objective_value,
                      "n_variables": len(nlp.x_names), "n_rows": len(nlp.row_names)},
            "slsqp": other,
            "wall_time_ratio_slsqp_over_ipopt": other["wall_time_s"] / max(ipopt.wall_time_s,
                                                                            1e-12),
            "objective_difference": other["objective"] - ipopt.objective_value,
            "objective_unit": dn.OBJECTIVE_UNITS[nlp.spec.objective]}


def bench_design(spec: dn.DesignSpec, params, limits, bounds, design0,
                 bin_counts=(5, 10, 20, 40), n_extra_starts: int = 2,
                 gradients: str = "finite_differences") -> dict:
    """The quasi-static NLP: IPOPT against SLSQP (its ``gradients``, :func:`slsqp`) from the
    same start (module docstring), from
    the study's start and from ``n_extra_starts`` perturbed start designs
    (:func:`design.perturbed_designs` through :func:`design.initial_guess`: SLSQP's
    iteration count is sensitive to its path, so one start is one sample); the ratio
    reported is the median over the starts where both converged to the same optimum (objectives
    within 1e-4 relative). Plus the wall time at ``bin_counts`` wind bins and the
    least-squares exponent of time vs bins (none when ``bin_counts`` is empty)."""
    nlp = dn.design_nlp(spec)
    runs = []
    for i, design in enumerate(dn.perturbed_designs(design0, n_extra_starts)):
        start = dn.initial_guess(nlp, design, params, bounds, limits)
        c = _comparison(nlp, nlp.solve(params, limits, bounds, start),
                        slsqp(nlp, params, limits, bounds, start, gradients=gradients))
        c["start"] = "study" if i == 0 else f"perturbed {i}"
        c["same_optimum"] = bool(
            c["ipopt"]["status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
            and c["slsqp"]["success"]
            and abs(c["objective_difference"]) <= 1e-4 * abs(c["ipopt"]["objective"]))
        runs.append(c)
    agreed = [c["wall_time_ratio_slsqp_over_ipopt"] for c in runs if c["same_optimum"]]
    sign = 1.0 if spec.objective == "aep" else -1.0  # > 0: SLSQP's end is the better one
    better = [sign * c["objective_difference"] / abs(c["ipopt"]["objective"]) for c in runs
              if c["ipopt"]["status"] in dn.SUCCESS and c["slsqp"]["success"]]
    pick = max if spec.objective == "aep" else min
    out = {"starts": runs, "n_same_optimum": len(agreed),
           # where the two end in different basins: which one is better, and what a multi-start
           # of each over the same starts keeps (its best end) in what total time
           "n_slsqp_better": sum(b > 1e-4 for b in better),
           "n_ipopt_better": sum(b < -1e-4 for b in better),
           "best_objective_ipopt": pick((c["ipopt"]["objective"] for c in runs
                                         if c["ipopt"]["status"] in dn.SUCCESS), default=None),
           "best_objective_slsqp": pick((c["slsqp"]["objective"] for c in runs
                                         if c["slsqp"]["success"]), default=None),
           "total_wall_time_s_ipopt": sum(c["ipopt"]["wall_time_s"] for c in runs),
           "total_wall_time_s_slsqp": sum(c["slsqp"]["wall_time_s"] for c in runs),
           "median_s_per_iteration_ipopt": float(np.median(
               [c["ipopt"]["wall_time_s"] / max(c["ipopt"]["iterations"], 1) for c in runs])),
           "median_s_per_iteration_slsqp": float(np.median(
               [c["slsqp"]["wall_time_s"] / max(c["slsqp"]["iterations"], 1) for c in runs])),
           "median_wall_time_ratio_slsqp_over_ipopt": float(np.median(agreed)) if agreed
           else None,
           "min_wall_time_ratio_slsqp_over_ipopt": float(min(agreed)) if agreed else None,
           "slsqp_gradients": gradients,
           # issue 18's target is for the finite-difference baseline; the exact one is a reference
           "target_ratio": 20.0 if gradients == "finite_differences" else None}
    if not bin_counts:
        return out
    growth = []
    for nbins in bin_counts:
        speeds = tuple(np.linspace(spec.bin_speeds_m_s[0], spec.bin_speeds_m_s[-1], nbins))
        t_build = time.perf_counter()
        sub = dn.design_nlp(replace(spec, bin_speeds_m_s=speeds))
        build_s = time.perf_counter() - t_build
        s = sub.solve(params, limits, bounds, dn.initial_guess(sub, design0, params, bounds, limits))
        growth.append({"n_bins": nbins, "build_s": build_s, "wall_time_s": s.wall_time_s,
                       "iterations": s.iterations, "status": s.return_status})
    logs = np.log([[r["n_bins"], r["wall_time_s"]] for r in growth])
    out.update(growth=growth, growth_exponent=float(np.polyfit(logs[:, 0], logs[:, 1], 1)[0]))
    return out


def bench_periodic_design(spec: dn.DesignSpec, params, limits, bounds, design0,
                          time_factor: float = 20.0) -> dict:
    """The periodic NLP's last homotopy stage (design freed) from the orbits at the quasi-static
    design: IPOPT (cold multipliers) against SLSQP from that same point, SLSQP stopped at
    ``time_factor`` × IPOPT's wall time (then the ratio is a lower bound)."""
    nlp = dn.design_nlp(spec)
    qs = dn.solve_design(dn.qs_spec(spec), params, limits, bounds, design0)
    x0 = dn.periodic_start(nlp, qs, bounds, params)
    held = dict(bounds) | {n: (float(v), float(v)) for n, v in
                           zip(dn.DESIGN_NAMES, nlp.layout.design_part(x0), strict=True)}
    start = nlp.solve(params, limits, held, x0)
    if not start.ok:
        return {"error": f"orbits at the quasi-static design: {start.return_status}"}
    ipopt = nlp.solve(params, limits, bounds, start.x)
    other = slsqp(nlp, params, limits, bounds, start.x,
                  time_limit_s=time_factor * max(ipopt.wall_time_s, 1e-3))
    out = _comparison(nlp, ipopt, other)
    out["ratio_is_lower_bound"] = other["stopped_at_time_limit"]
    return out


def bench_global_starts(specs, params, limits, bounds, design0, n_starts: int = 32,
                        shipped_starts: int = 4, seed: int = 20261213,
                        shipped_sampling: str = "perturbed") -> dict:
    """The multi-start of each sail count (issue 18): ``n_starts`` space-filling starts
    (:func:`design.strategy.start_designs`), with the fraction of failed starts (target ≤ 5 %),
    the best-basin hit rate (starts that reached the best basin's objective and design), the
    best and second-best basins; and the study's own answer (``shipped_starts`` starts drawn
    as ``shipped_sampling`` says, the study's) against the best of the space-filling search
    (target: within 0.1 %). Wall times are of this machine and its load."""
    from ..problems.design.starts import basin_summary

    per_count = []
    for spec in specs:
        t0 = time.perf_counter()
        sol = dn.solve_design(spec, params, limits, bounds, design0, n_starts=n_starts,
                              start_sampling="space_filling", seed=seed)
        wall = time.perf_counter() - t0
        summary = basin_summary(sol.starts)
        t1 = time.perf_counter()
        shipped = dn.solve_design(spec, params, limits, bounds, design0, n_starts=shipped_starts,
                                  start_sampling=shipped_sampling, seed=seed)
        shipped_wall = time.perf_counter() - t1
        best = summary["best"]["objective"] if summary["best"] else None
        gap = (None if best is None or not shipped.ok
               else (best - shipped.objective_value) / abs(best)
               * (1.0 if spec.objective == "aep" else -1.0))
        per_count.append({
            "n_sails": spec.n_sails, "n_starts": n_starts, "wall_time_s": wall,
            "failed_fraction": summary["n_failed"] / n_starts,
            "failed": summary["failed"],
            "best_basin_hit_rate": (summary["best"]["n_starts"] / n_starts if summary["best"]
                                    else 0.0),
            "best_objective": best,
            "second_best_objective": (summary["second_best"]["objective"]
                                      if summary["second_best"] else None),
            "n_basins": summary["n_basins"], "summary": summary["summary"],
            "objective_unit": dn.OBJECTIVE_UNITS[spec.objective],
            "shipped_starts": shipped_starts, "shipped_sampling": shipped_sampling,
            "shipped_status": shipped.return_status,
            "shipped_objective": shipped.objective_value if shipped.ok else None,
            "shipped_wall_time_s": shipped_wall,
            "shipped_shortfall_relative_to_best": gap})
    worst_fail = max(r["failed_fraction"] for r in per_count)
    gaps = [r["shipped_shortfall_relative_to_best"] for r in per_count
            if r["shipped_shortfall_relative_to_best"] is not None]
    return {"per_n_sails": per_count, "failed_fraction_max": worst_fail,
            "target_failed_fraction": 0.05,
            "best_basin_hit_rate_min": min(r["best_basin_hit_rate"] for r in per_count),
            "shipped_shortfall_max": max(gaps) if gaps else None,
            "target_shipped_shortfall": 1e-3}


def bench_periodic_wall_time(specs, params, limits, bounds, design0, n_starts: int) -> dict:
    """The periodic design study's solve (every start's homotopy, the NLPs' build included, no
    3-D verification) timed end to end, with each stage's wall time (target ≤ 90 s)."""
    t0 = time.perf_counter()
    best, sols = dn.best_over_sail_counts(specs, params, limits, bounds, design0,
                                          n_starts=n_starts)
    wall = time.perf_counter() - t0
    stages = [{"n_sails": s.n_sails, "stage": st["stage"], "status": st["status"],
               "wall_time_s": st["wall_time_s"]} for s in sols for st in s.stages]
    return {"wall_time_s": wall, "target_wall_time_s": 90.0, "n_starts": n_starts,
            "status": "ok" if best is not None else "no converged sail count",
            "objective": None if best is None else best.objective_value,
            "objective_unit": dn.OBJECTIVE_UNITS[specs[0].objective],
            "stage_wall_time_s_total": sum(st["wall_time_s"] for st in stages),
            "stages": stages}
