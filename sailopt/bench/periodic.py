"""Benchmark: how the periodic-orbit NLP's cost grows with the number of collocation intervals."""

from __future__ import annotations

import math
import time

import numpy as np

from ..problems.collocation.station_cycle import PeriodicOrbitProblem
from .simulation import benchmark_station


def fitted_exponent(sizes, times) -> float:
    """Least-squares slope of log(time) against log(size): time ∝ size^exponent."""
    x, y = np.log(np.asarray(sizes, float)), np.log(np.asarray(times, float))
    return float(np.polyfit(x, y, 1)[0])


def bench_periodic_growth(intervals=(50, 100, 200, 400), wind_speed_m_s: float = 6.0) -> dict:
    """Build and cold-solve the planar free-windage power cycle of the benchmark station at each
    number of collocation intervals; report build and solve times, iterations and the fitted
    growth exponent of the solve time."""
    model = benchmark_station()
    alpha = math.radians(30.0)
    rows = []
    for n in intervals:
        t0 = time.perf_counter()
        problem = PeriodicOrbitProblem(model, n_intervals=int(n), planar_alpha_rad=alpha)
        build = time.perf_counter() - t0
        t1 = time.perf_counter()
        orbit = problem.solve(wind_speed_m_s, alpha)
        rows.append({"intervals": int(n), "build_s": build, "solve_s": time.perf_counter() - t1,
                     "iterations": int(orbit.iterations), "mean_power_W": orbit.mean_power_W,
                     "period_s": orbit.period_s})
    return {"points": rows,
            "solve_time_exponent": fitted_exponent([r["intervals"] for r in rows],
                                                   [r["solve_s"] for r in rows]),
            "build_time_exponent": fitted_exponent([r["intervals"] for r in rows],
                                                   [r["build_s"] for r in rows])}
