"""``sailopt bench``: every benchmark in one run, as JSON (and a short table on the terminal).

Each benchmark measures against a baseline in the same run where one exists (a ratio), or as a rate
where none does, and the machine it ran on is recorded. Benchmarks never assert: correctness is the
test suite's job; speed is measured here."""

from __future__ import annotations

import json
import os
import platform
import time
from collections.abc import Callable

import numpy as np

BENCHMARKS: dict[str, Callable[[bool], dict]] = {}


def benchmark(name: str):
    def deco(fn):
        BENCHMARKS[name] = fn
        return fn

    return deco


@benchmark("verification_3d")
def _bench_verification(quick: bool) -> dict:
    from pathlib import Path

    from .verification import bench_verification

    shipped = Path(__file__).resolve().parents[2] / "results" / "seed_1kw_design"
    return bench_verification(shipped, workers=None if quick else 2, quick=quick,
                              bin_counts=(3, 6) if quick else (3, 6, 12, 23))


@benchmark("simulation_real_time_factor")
def _bench_simulation(quick: bool) -> dict:
    from .simulation import simulation_real_time_factor

    return simulation_real_time_factor(duration_s=60.0 if quick else 600.0)


@benchmark("preload_qp_latency")
def _bench_qp(quick: bool) -> dict:
    from .preload import bench_preload_qp

    return bench_preload_qp(n_steps=1000 if quick else 10000, seed=0)


@benchmark("periodic_orbit_growth")
def _bench_periodic(quick: bool) -> dict:
    from .periodic import bench_periodic_growth

    return bench_periodic_growth((25, 50) if quick else (50, 100, 200, 400))


def _shipped(name: str, folder: str = "studies"):
    """The study ``name`` from the repository's ``folder`` (``studies`` or an ``examples``
    sub-folder)."""
    from pathlib import Path

    from ..config.loader import load_study

    return load_study(Path(__file__).resolve().parents[2] / folder / f"{name}.yaml")


@benchmark("design_ipopt_vs_slsqp")
def _bench_design(quick: bool) -> dict:
    from ..studies.design import problem_inputs
    from .design import bench_design

    specs, params, limits, bounds, start = problem_inputs(_shipped("seed_1kw_design"))
    spec = max(specs, key=lambda s: s.n_sails)
    return bench_design(spec, params, limits, bounds, start,
                        bin_counts=(5, 10) if quick else (5, 10, 20, 40),
                        n_extra_starts=0 if quick else 6)


@benchmark("design_ipopt_vs_slsqp_exact")
def _bench_design_exact(quick: bool) -> dict:
    """The quasi-static comparison of ``design_ipopt_vs_slsqp`` from the same starts, SLSQP
    given CasADi's exact gradient and Jacobian (issue 18); no bin-count growth rows."""
    from ..studies.design import problem_inputs
    from .design import bench_design

    specs, params, limits, bounds, start = problem_inputs(_shipped("seed_1kw_design"))
    spec = max(specs, key=lambda s: s.n_sails)
    return bench_design(spec, params, limits, bounds, start, bin_counts=(),
                        n_extra_starts=0 if quick else 6, gradients="exact")


@benchmark("periodic_design_ipopt_vs_slsqp")
def _bench_periodic_design(quick: bool) -> dict:
    from ..studies.design import problem_inputs
    from .design import bench_periodic_design

    specs, params, limits, bounds, start = problem_inputs(_shipped("seed_1kw_design_periodic"))
    return bench_periodic_design(specs[0], params, limits, bounds, start,
                                 time_factor=5.0 if quick else 20.0)


@benchmark("design_global_starts")
def _bench_global_starts(quick: bool) -> dict:
    from ..studies.design import problem_inputs
    from .design import bench_global_starts

    study = _shipped("seed_1kw_design")
    specs, params, limits, bounds, start = problem_inputs(study)
    if quick:
        specs = specs[:1]
    return bench_global_starts(specs, params, limits, bounds, start,
                               n_starts=4 if quick else 32,
                               shipped_starts=2 if quick else study.n_starts,
                               seed=study.start_seed, shipped_sampling=study.start_sampling)


@benchmark("periodic_global_starts")
def _bench_periodic_global_starts(quick: bool) -> dict:
    """The global search of issue 18 on the periodic study: 32 space-filling starts against
    the study's own (perturbed) starts."""
    from ..studies.design import problem_inputs
    from .design import bench_global_starts

    study = _shipped("seed_1kw_design_periodic")
    specs, params, limits, bounds, start = problem_inputs(study)
    return bench_global_starts(specs, params, limits, bounds, start,
                               n_starts=4 if quick else 32,
                               shipped_starts=2 if quick else study.n_starts,
                               seed=study.start_seed, shipped_sampling=study.start_sampling)


@benchmark("periodic_design_wall_time")
def _bench_periodic_wall(quick: bool) -> dict:
    from ..studies.design import problem_inputs
    from .design import bench_periodic_wall_time

    study = _shipped("seed_1kw_design_periodic")
    specs, params, limits, bounds, start = problem_inputs(study)
    return bench_periodic_wall_time(specs, params, limits, bounds, start,
                                    n_starts=1 if quick else study.n_starts)


@benchmark("pareto_warm_vs_cold")
def _bench_pareto(quick: bool) -> dict:
    from ..studies.pareto import run_pareto

    study = _shipped("pareto_aep_cost")
    if quick:
        study = study.model_copy(update={"pareto": study.pareto.model_copy(
            update={"n_points": 4})})
    out = {}
    for warm in (True, False):
        s = study.model_copy(update={"pareto": study.pareto.model_copy(
            update={"warm_start": warm})})
        t0 = time.perf_counter()
        bundle = run_pareto(s, quiet=True).bundle
        res = bundle.result
        key = "warm" if warm else "cold"
        out[f"{key}_wall_s"] = time.perf_counter() - t0
        # iteration counts are the search's record (log/solves.csv), not result.json's
        header, rows = bundle.log["solves"]
        out[f"{key}_iterations"] = sum(int(r[header.index("iterations")]) for r in rows)
        out[f"{key}_failed"] = res["kpis"]["n_failed"]
    out["iteration_ratio_cold_over_warm"] = out["cold_iterations"] / max(out["warm_iterations"], 1)
    out["target_ratio"] = 2.0
    return out


@benchmark("pareto_nsga2_vs_epsilon")
def _bench_pareto_nsga2(quick: bool) -> dict:
    """NSGA-II (pymoo, population 100) against the ε-constraint front of ``pareto_aep_cost`` on
    hypervolume, given 20× (quick: 2×, a 4-point front) the front's wall time (issue 18);
    skipped without pymoo (the ``bench`` extra)."""
    from .pareto_nsga import SKIP_REASON, bench_nsga2_vs_epsilon, pymoo_available

    if not pymoo_available():  # before any model is built
        return {"status": "skipped", "reason": SKIP_REASON}
    study = _shipped("pareto_aep_cost")
    if quick:
        study = study.model_copy(update={"pareto": study.pareto.model_copy(
            update={"n_points": 4})})
    return bench_nsga2_vs_epsilon(study, time_factor=2.0 if quick else 20.0)


def machine_info() -> dict:
    import casadi

    return {"machine": platform.machine(), "processor": platform.processor() or "unknown",
            "cpu_count": os.cpu_count(), "python": platform.python_version(),
            "numpy": np.__version__, "casadi": casadi.__version__, "system": platform.system()}


def run_benchmarks(names: list[str] | None = None, quick: bool = False) -> dict:
    chosen = names or list(BENCHMARKS)
    unknown = [n for n in chosen if n not in BENCHMARKS]
    if unknown:
        from ..errors import StudyInputError

        raise StudyInputError(f"--only: unknown benchmark(s) {', '.join(unknown)}; allowed: "
                              f"{', '.join(BENCHMARKS)}")
    out = {"machine": machine_info(), "quick": quick, "results": {}}
    for name in chosen:
        t0 = time.perf_counter()
        try:
            res = BENCHMARKS[name](quick)
            res["status"] = res.get("status", "ok")
        except Exception as exc:  # a broken benchmark is reported, the others still run
            res = {"status": "error", "error": f"{type(exc).__name__}: {exc}"}
        res["bench_wall_time_s"] = round(time.perf_counter() - t0, 3)
        out["results"][name] = res
    return out


def format_benchmarks(report: dict) -> str:
    lines = [f"machine: {report['machine']['machine']}, {report['machine']['cpu_count']} CPUs, "
             f"python {report['machine']['python']}, casadi {report['machine']['casadi']}"]
    for name, res in report["results"].items():
        items = ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                          for k, v in res.items() if not isinstance(v, (dict, list)))
        lines.append(f"{name}: {items}")
    return "\n".join(lines)


def to_json(report: dict) -> str:
    return json.dumps(report, indent=2, sort_keys=True) + "\n"
