"""Benchmark: latency of the preload QP's two solvers on a realistic control sequence."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..physics.legs import LegModel
from ..physics.platform import jacobian, tilt_pose
from ..physics.platform_geometry import PlatformGeometry, leg_length_changes_m
from ..problems.preload import (
    OPTIMAL,
    PreloadQPConfig,
    PreloadQPCvxpy,
    PreloadQPFast,
    build_preload_qp,
    wind_frame_rows,
    zero_preload_forces_N,
)


@dataclass
class _BenchSetup:
    geom: PlatformGeometry
    config: PreloadQPConfig
    legs: list[LegModel]
    pivot_m: float
    beta_rad: float
    omega_rad_s: float
    extra: dict = field(default_factory=dict)


def _bench_setup() -> _BenchSetup:
    geom = PlatformGeometry.octahedral(0.8, 1.6, 1.0)
    k = 4e4 * np.array([1.0, 1.01, 0.99, 1.0, 1.02, 0.98])
    legs = [LegModel(stiffness_N_m=float(k[i]), free_length_m=float(geom.home_leg_lengths_m[i])
                     + 0.02, damping_N_s_m=1500.0) for i in range(6)]
    config = PreloadQPConfig(stiffness_N_m=k, l_max_m=0.25, force_rating_N=8000.0,
                             rate_max_m_s=0.5, dt_s=0.01)
    return _BenchSetup(geom, config, legs, 2.0, math.radians(5.0), 2 * math.pi / 4.0)


def bench_sequence(n_steps: int = 10000, seed: int = 0) -> tuple[PreloadQPConfig, list]:
    """A realistic control sequence (numpy only): the working body swings φ = β sin ωt
    (β = 5°, period 4 s, Δt = 10 ms) about S 2 m above the upper centroid while the wind
    direction drifts (random walk); f0 from springs (+20 mm compression at home) and dampers;
    the schedule follows the per-leg form of eq. 20 with a slowly varying moment; M_ref tracks
    the return moment of the schedule with ±10 % modulation. Returns (config, list of the
    arguments of :func:`build_preload_qp` after config)."""
    from ..physics.springs import per_leg_preload_m

    if int(n_steps) != n_steps or n_steps < 1:
        raise ValueError(f"n_steps must be an integer >= 1, got {n_steps!r}")
    s = _bench_setup()
    rng = np.random.default_rng(seed)
    cfg, dt = s.config, s.config.dt_s
    alpha = 0.4
    steps = []
    l_home = s.geom.home_leg_lengths_m
    for n in range(int(n_steps)):
        t = n * dt
        alpha += 0.003 * rng.normal()
        phi = s.beta_rad * math.sin(s.omega_rad_s * t)
        phi_dot = s.beta_rad * s.omega_rad_s * math.cos(s.omega_rad_s * t)
        p, R = tilt_pose(s.geom, alpha, phi, s.pivot_m)
        p2, R2 = tilt_pose(s.geom, alpha, phi + 1e-6 * phi_dot, s.pivot_m)
        L = l_home + leg_length_changes_m(s.geom, p, R)
        rates = (l_home + leg_length_changes_m(s.geom, p2, R2) - L) / 1e-6
        f0 = zero_preload_forces_N(s.legs, L, rates)
        dl = leg_length_changes_m(s.geom, *tilt_pose(s.geom, alpha, s.beta_rad, s.pivot_m))
        moment = 150.0 * (1.0 + 0.3 * math.sin(0.05 * t))
        sched = per_leg_preload_m(moment, 1.5 * s.beta_rad, cfg.stiffness_N_m, dl, 0.2).l_c_m
        sched = 0.05 + 0.5 * sched
        J = jacobian(s.geom, p, R)
        w = wind_frame_rows(alpha)
        Mx = float(w[0] @ (J.T[3:] @ (f0 - cfg.stiffness_N_m * sched)))
        M_ref = Mx * (1.0 + 0.1 * math.sin(3.0 * t))
        steps.append((s.geom, p, R, f0, alpha, sched, M_ref))
    return cfg, steps


def bench_preload_qp(n_steps: int = 10000, seed: int = 0) -> dict:
    """Latency of both paths on the same :func:`bench_sequence`. Pass 1 builds each step's data
    (timed apart) with l_prev the fast path's previous answer; passes 2 and 3 time a fresh
    fast solver and the cvxpy solver over that same list of data, so neither path's timing
    disturbs the other's caches. Returns a dict: n_steps; build/fast/cvxpy median and 99th
    percentile per call (µs); max disagreement |Δl| (m) between the paths; the fraction of
    steps solved "optimal"; the max KKT residual of the fast path; whether the two paths'
    statuses agree on every step."""
    cfg, steps = bench_sequence(n_steps, seed)
    first = PreloadQPFast(cfg)
    l_prev = np.full(6, 0.05)
    t_build, datas = [], []
    for geom, p, R, f0, alpha, sched, M_ref in steps:
        t0 = time.perf_counter()
        data = build_preload_qp(cfg, geom, p, R, f0, alpha, sched, l_prev, M_ref)
        t_build.append(time.perf_counter() - t0)
        datas.append(data)
        l_prev = np.clip(first.solve(data).l_m, 0.0, cfg.l_max_m)
    timings, results = {}, {}
    for name, solver in (("fast", PreloadQPFast(cfg)), ("cvxpy", PreloadQPCvxpy(cfg))):
        ts, rs = [], []
        for data in datas:
            t0 = time.perf_counter()
            rs.append(solver.solve(data))
            ts.append(time.perf_counter() - t0)
        timings[name], results[name] = ts, rs
    timings["build"] = t_build
    pairs = list(zip(results["fast"], results["cvxpy"], strict=True))
    out = {
        "n_steps": len(steps),
        "max_disagreement_m": max(float(np.abs(a.l_m - b.l_m).max()) for a, b in pairs),
        "feasible_fraction": sum(a.status == OPTIMAL for a, _ in pairs) / len(pairs),
        "statuses_agree": all(a.status == b.status for a, b in pairs),
        "fast_max_kkt_residual": max(a.kkt.max for a, _ in pairs),
    }
    for name in ("build", "fast", "cvxpy"):
        us = 1e6 * np.asarray(timings[name])
        out[f"{name}_median_us"] = float(np.median(us))
        out[f"{name}_p99_us"] = float(np.percentile(us, 99))
    return out
