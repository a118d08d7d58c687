"""How the design NLP is solved: start heuristics (:func:`initial_guess`), the periodic model's
homotopy from the quasi-static optimum, the relaxed-rating fallback, multi-start and the best
over sail counts. Every helper returns a new array or solution; none edits one in place."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from functools import partial

import numpy as np

from sailopt.physics.station import DESIGN_UNITS
from sailopt.physics.tilt import breakdown_angle_rad

from . import periodic as dp
from .layout import bin_name
from .nlp import ACTIVE_TOL, POLISH_TOL, DesignNLP, design_nlp, tilt_terms_of
from .orbits import StageRecord, best_orbits
from .quasi_static import STABILITY_ROW, amplitude_cap_rad
from .rows import WORK_ROW_J
from .solution import DesignSolution, settle_flat_directions, trim_windage
from .spec import DESIGN_NAMES, OBJECTIVE_UNITS, DesignSpec, Site, qs_spec
from .starts import (
    DEFAULT_SEED,
    START_SAMPLINGS,
    basins_of,
    perturbed_designs,
    space_filling_designs,
    start_schedule,
)

__all__ = ["SAME_OPTIMUM_REL", "best_over_sail_counts", "initial_guess",
           "keep_best_start", "periodic_start", "perturbed_designs", "solve_design",
           "solve_start", "start_designs"]


def _soften_to_actuator(nlp: DesignNLP, x: np.ndarray, site: Site, bounds,
                        aero=None) -> np.ndarray:
    """The start with its spring stiffness lowered until its period lets the windage actuator
    swing the full range in half a cycle (×1.25): a start too stiff for the actuator can only
    vent, has no power, and IPOPT then stops at the no-swing stationary point (T ∝ k^−1/2)."""
    i = nlp.layout.index("stiffness_N_m")
    _, outs = nlp.evaluate(x, site, aero)
    need = 1.25 * math.pi * (bounds["windage"][1] - nlp.spec.constants.vented_windage) \
        / float(site.windage_rate_max_per_s)
    x = np.array(x, dtype=float)
    if outs["period_s"] < need:
        x[i] = float(np.clip(x[i] * (outs["period_s"] / need) ** 2, *bounds["stiffness_N_m"]))
    return x


def _stiffen_to_stability(nlp: DesignNLP, x: np.ndarray, site: Site, bounds,
                          limits, aero=None) -> np.ndarray:
    """The start with its spring stiffness raised (bisection in log k, within its bounds) until
    the tilt mode's eigenvalue at rest is twice the limit's: an unstable start has an imaginary
    tilt frequency, where neither power model is defined."""
    i = nlp.layout.index("stiffness_N_m")
    floor = float((limits or {}).get("rest_tilt_eigenvalue_min_rad2_s2", 0.0))
    target = max(2.0 * floor, 1e-3)
    x = np.array(x, dtype=float)

    def eigenvalue(stiffness):
        x[i] = stiffness
        return float(nlp.evaluate(x, site, aero)[1]["rest_tilt_eigenvalue_rad2_s2"])

    lo, hi = x[i], float(bounds["stiffness_N_m"][1])
    if eigenvalue(lo) >= target or eigenvalue(hi) < target:
        x[i] = lo if eigenvalue(lo) >= target else hi
        return x
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if eigenvalue(mid) < target else (lo, mid)
    x[i] = hi
    return x


def initial_guess(nlp: DesignNLP, design0: dict, site, bounds, limits=None,
                  aero=None) -> np.ndarray:
    """Physical x0: the given design values (the stiffness softened to the actuator, then
    stiffened until the rest pose is stable, :func:`_stiffen_to_stability`), F_qs, G, F_des from
    the model at the start, and per bin either (quasi-static) β_j at half the admissible
    amplitude, u_j = 1 and the centring preload, or (periodic)
    :func:`~.periodic.initial_bin_block`. ``design0``: start values by design name (config);
    a space-filling start (:func:`~.starts.space_filling_designs`) also gives each bin's
    amplitude as a fraction of the admissible one and its windage, which the quasi-static
    start then takes instead of ½ and 1. ``aero``: the fitted model's constants the model is
    evaluated with (:meth:`~.nlp.DesignNLP.params`; the spec's own when None)."""
    spec, layout = nlp.spec, nlp.layout
    site = Site.of(site)
    x = np.zeros(len(layout))
    x = layout.with_values(x, {
        name: float(design0[name]) if name in design0 else float(np.mean(bounds.get(
            name, (0.0, 0.0)))) for name in DESIGN_NAMES})
    x = _soften_to_actuator(nlp, x, site, bounds, aero)
    x = _stiffen_to_stability(nlp, x, site, bounds, limits, aero)
    home = nlp.evaluate(x, site, aero)[1]["home_leg_lengths_m"]
    x = layout.with_values(x, {name: value for name, value in (
        ("leg_length_closed_m", 0.9 * min(home)), ("leg_length_open_m", 1.1 * max(home)))
        if name not in design0})
    # the aerodynamic model's stall angle (β_M under the seeds' stall model)
    beta_m = float(spec.constants.stall_angle_rad(breakdown_angle_rad(*(
        layout.value(x, n) for n in ("outer_diameter_m", "inner_diameter_m",
                                     "section_height_m")), spec.constants.crest_position)))
    if not spec.periodic:
        fractions, windage = start_schedule(design0, spec.n_bins)
        x = layout.with_bin_values(x, "amplitude_rad", [
            f * min(beta_m, spec.tilt_limit_rad) for f in fractions or [0.5] * spec.n_bins])
        x = layout.with_bin_values(x, "windage", windage or [1.0] * spec.n_bins)
        _, outs = nlp.evaluate(x, site, aero)
        # a robust NLP's scenario copies of the bins start from the nominal schedule
        return layout.with_copies_of_bins(
            layout.with_bin_values(x, "preload_m", outs["preload_target_m"]))
    _, outs = nlp.evaluate(x, site, aero)
    terms = tilt_terms_of(outs, beta_m)
    for j in range(spec.n_bins):
        x = layout.with_bin_block(x, j, dp.initial_bin_block(
            terms, layout.value(x, "stiffness_N_m"), float(site.air_density_kg_m3),
            float(outs["wind_at_sail_m_s"][j]), min(beta_m, spec.tilt_limit_rad),
            bounds["period_s"], (spec.constants.vented_windage, bounds["windage"][1]),
            spec.n_intervals, spec.degree, spec.constants))
    return x


def periodic_start(nlp: DesignNLP, qs: DesignSolution, bounds: dict, site) -> np.ndarray:
    """Physical x0 of the periodic NLP from a quasi-static optimum: its design, and per bin the
    orbit of its cycle (:func:`~.periodic.bin_block_from_cycle`). The legs' design force starts
    at its upper bound: the quasi-static optimum settles it to the least its own rows allow,
    which leaves the orbits no headroom for swing forces the quasi-static cycle does not have
    (measured: from the settled value the shipped study's best start ends at 79.43 kWh, from
    the unsettled ≈ 198.6 kN at 88.21 kWh); the design-free stage lowers it where the cost asks."""
    spec, layout = nlp.spec, nlp.layout
    values = {n: qs.value(n) for n in DESIGN_NAMES} | {
        "leg_force_design_N": float(bounds["leg_force_design_N"][1])}
    x = layout.with_values(np.zeros(len(layout)), values)
    period = float(np.clip(qs.outputs["period_s"], *bounds["period_s"]))
    beta, u, s = (qs.bin_values(n) for n in ("amplitude_rad", "windage", "preload_m"))
    for j in range(spec.n_bins):
        x = layout.with_bin_block(x, j, dp.bin_block_from_cycle(
            period, beta[j], u[j], s[j], spec.n_intervals, spec.degree))
    return x


def start_designs(design0: dict, n_starts: int, sampling: str = "perturbed",
                  bounds: dict | None = None, n_bins: int = 0,
                  seed: int = DEFAULT_SEED) -> list[dict]:
    """The ``n_starts`` start designs of a multi-start: ``design0`` and n − 1 others, either
    ``"perturbed"`` (every value scaled by ±10 %, :func:`~.starts.perturbed_designs`) or
    ``"space_filling"`` (a Sobol sample of the ``bounds`` box and of the ``n_bins`` bins'
    schedule, :func:`~.starts.space_filling_designs`), both drawn with ``seed``."""
    if isinstance(n_starts, bool) or not isinstance(n_starts, int) or n_starts < 1:
        raise ValueError(f"n_starts must be an integer >= 1, got {n_starts!r}")
    if sampling not in START_SAMPLINGS:
        raise ValueError(f"sampling must be one of {START_SAMPLINGS}, got {sampling!r}")
    if sampling == "perturbed":
        return perturbed_designs(design0, n_starts - 1, seed=seed)
    if bounds is None:
        raise ValueError("space-filling starts need the bounds")
    return space_filling_designs(design0, bounds, n_starts, n_bins, DESIGN_UNITS, seed)


def _stage_row(name: str, s) -> dict:
    return {"stage": name, "status": s.return_status, "iterations": s.iterations,
            "wall_time_s": s.wall_time_s}


class _StageLog(list):
    """A start's stages as (name, record) pairs; each one appended is also passed, as its row
    (stage, status, iterations, wall_time_s), to ``on_stage(name, row)`` where one is given."""

    def __init__(self, on_stage: Callable[[str, dict], None] | None = None):
        super().__init__()
        self.on_stage = on_stage

    def append(self, item) -> None:
        super().append(item)
        if self.on_stage is not None:
            self.on_stage(item[0], _stage_row(*item))


def solve_start(spec: DesignSpec, site, limits: dict, bounds: dict, design: dict,
                relax_force: float = 10.0,
                on_stage: Callable[[str, dict], None] | None = None) -> DesignSolution:
    """One start's whole solve (:func:`_solve_one`), its stages in ``stages``; ``on_stage``,
    if given, is called as each stage ends with its name and its row (stage, status,
    iterations, wall_time_s), e.g. to print progress while a start runs."""
    stages = _StageLog(on_stage)
    end = _solve_one(spec, Site.of(site), limits, bounds, design, stages, relax_force)
    return end.with_changes(stages=[_stage_row(name, s) for name, s in stages])


SAME_OPTIMUM_REL = 1e-7
"""Ends whose objectives differ by less than this (relative) count as one optimum."""


def keep_best_start(spec: DesignSpec, ends: list[DesignSolution],
                    bounds: dict | None = None) -> DesignSolution:
    """The best converged end of a multi-start ("aep": largest, else smallest; of the ends
    within :data:`SAME_OPTIMUM_REL` of the best, the earliest; the first start when none
    converged), with every start listed in ``starts`` (with its basin,
    :func:`~.starts.basins_of`: design distances relative to the ``bounds`` box, else to each
    value's nominal scale) and every start's stages."""
    good = [e for e in ends if e.ok]
    sign = 1.0 if spec.objective == "aep" else -1.0
    final = ends[0]
    if good:
        # ends of one optimum differ in the last digits between CPUs: within the tolerance
        # the earliest start is kept, so the kept design does not depend on rounding
        top = max(sign * e.objective_value for e in good)
        final = next(e for e in good
                     if sign * e.objective_value >= top - SAME_OPTIMUM_REL * abs(top))
    stages = final.stages
    if len(ends) > 1:
        stages = [dict(row, stage=f"start {k + 1}: {row['stage']}")
                  for k, e in enumerate(ends) for row in e.stages]
    unit = OBJECTIVE_UNITS[spec.objective]
    basins = basins_of([e.objective_value if e.ok else None for e in ends],
                       [np.asarray(e.x[:len(DESIGN_NAMES)]) if e.ok else None for e in ends],
                       _design_spans(spec, bounds), spec.objective == "aep")
    starts = [{"start": k + 1, "status": e.return_status,
               "objective": e.objective_value if e.ok else None, "unit": unit,
               "kept": e is final, "basin": b}
              for k, (e, b) in enumerate(zip(ends, basins, strict=True))]
    return final.with_changes(stages=stages, starts=starts)


def _design_spans(spec: DesignSpec, bounds: dict | None) -> list[float]:
    """Each design value's bound range (its nominal scale where bounds give none or a point)."""
    scales = spec.layout().scales[:len(DESIGN_NAMES)]
    out = []
    for name, scale in zip(DESIGN_NAMES, scales, strict=True):
        lo, hi = (bounds or {}).get(name, (0.0, 0.0))
        out.append(float(hi) - float(lo) if float(hi) > float(lo) else float(scale))
    return out


def _solve_one(spec, site, limits, bounds, design0, stages, relax_force) -> DesignSolution:
    """One start: the periodic homotopy (:func:`_solve_periodic`), or the quasi-static NLP cold
    from the start and, if IPOPT fails there, with the leg-force rating relaxed ×``relax_force``
    first and then the real problem warm-started from that optimum. A converged end has its
    flat directions settled (:func:`~.solution.trim_windage`,
    :func:`~.solution.settle_flat_directions`)."""
    nlp = design_nlp(spec)
    if spec.periodic:
        final = _solve_periodic(spec, site, limits, bounds, design0, stages)
        final = final.with_changes(quasi_static=stages[0][1])
        if final.ok:
            final = settle_flat_directions(nlp, final, site)
        return final
    x0 = initial_guess(nlp, design0, site, bounds, limits)
    final = nlp.solve(site, limits, bounds, x0)
    stages.append(("cold start", final))
    dead = _dead_bins(nlp, final) if not final.ok else []
    if dead:
        bounds = dict(bounds) | {bin_name(j, "amplitude_rad"): (0.0, 0.0)
                                 for j in dead}
        x0 = nlp.layout.with_bin_values(x0, "amplitude_rad", [
            0.0 if j in dead else v for j, v in enumerate(nlp.layout.bin_values(
                x0, "amplitude_rad"))])
        final = nlp.solve(site, limits, bounds, x0)
        speeds = ", ".join(f"{spec.bin_speeds_m_s[j]:g}" for j in dead)
        stages.append((f"bins {speeds} m/s at rest (the wind's work below friction's)", final))
    if not final.ok:
        lo, hi = bounds["leg_force_design_N"]
        relaxed = dict(bounds) | {"leg_force_design_N": (lo, hi * relax_force)}
        first = nlp.solve(site, limits, relaxed, x0)
        stages.append(("relaxed leg-force rating", first))
        if first.ok:
            final = nlp.solve(site, limits, bounds, first.x, first.lam_x, first.lam_g,
                              warm=True)
            stages.append(("warm start from the relaxed optimum", final))
    if final.ok:
        final = _rest_where_hard_excited(nlp, site, limits, bounds, final, stages)
        final = settle_flat_directions(nlp, trim_windage(nlp, final, site), site)
    return final


REST_PROBE = 1e-3
"""The vanishing amplitude, as a fraction of the amplitude cap, at which a bin's rest is
tested: its energy deficit there (J/rad) is that of the rest's smallest perturbation."""


def _hard_excited_bins(nlp: DesignNLP, sol: DesignSolution, site) -> list[int]:
    """The bins of ``sol`` whose cycle is held only by the design: the cycle's stability row
    binds (within the certificate's active tolerance) while the bin's rest is stable too — at a
    vanishing amplitude δ the PTO and friction take more than the wind gives (deficit > 0), so
    the bin has two states, rest and a hard-excited swing kept at its stability margin."""
    spec, layout = nlp.spec, nlp.layout
    binding = {name for (name, v, _lo, hi, _u), scale in zip(sol.rows, nlp.row_scale,
                                                              strict=True)
               if name.endswith(STABILITY_ROW) and abs(hi - v) / scale <= ACTIVE_TOL}
    delta = REST_PROBE * amplitude_cap_rad(spec.tilt_limit_rad, spec.constants)
    probe = layout.with_bin_values(sol.x, "amplitude_rad", [delta] * spec.n_bins)
    _, outs = nlp.evaluate(probe, site)
    deficit = (np.asarray(outs["work_pto_J"]) + np.asarray(outs["work_friction_J"])
               - np.asarray(outs["work_wind_J"])) / delta
    return [j for j, v in enumerate(spec.bin_speeds_m_s)
            if f"bin {v:g} m/s: {STABILITY_ROW}" in binding and deficit[j] > 0.0
            and layout.bin_value(sol.x, j, "amplitude_rad") > 0.0]


def _rest_where_hard_excited(nlp: DesignNLP, site, limits, bounds, sol: DesignSolution,
                             stages) -> DesignSolution:
    """``sol``, or the better converged optimum with its hard-excited bins
    (:func:`_hard_excited_bins`) at rest. Both are states such a bin can be in, but the NLP
    cannot pass from one to the other: its rows β·deficit ≤ 0 and β²·(stability margin) ≤ 0
    admit the rest β = 0 and the stable cycles, not the unstable ones between them, so an
    optimum that keeps a weak bin swinging at its stability margin is held there by that bin
    (measured: the fitted-aerodynamics seed design kept the 1 m/s bin swinging at 0.24°,
    33 mW, and gave 87.54 kWh; with that bin at rest, 105.8 kWh). Repeated while the new
    optimum has more such bins and improves."""
    sign = 1.0 if nlp.spec.objective == "aep" else -1.0
    rest: set[int] = set()
    for _ in range(nlp.spec.n_bins):
        new = [j for j in _hard_excited_bins(nlp, sol, site) if j not in rest]
        if not new:
            break
        rest |= set(new)
        held = dict(bounds) | {bin_name(j, "amplitude_rad"): (0.0, 0.0) for j in rest}
        x0 = nlp.layout.with_bin_values(sol.x, "amplitude_rad", [
            0.0 if j in rest else v
            for j, v in enumerate(nlp.layout.bin_values(sol.x, "amplitude_rad"))])
        trial = nlp.solve(site, limits, held, x0)
        speeds = ", ".join(f"{nlp.spec.bin_speeds_m_s[j]:g}" for j in sorted(rest))
        stages.append((f"bins {speeds} m/s at rest (their swing was hard-excited)", trial))
        if not (trial.ok and sign * trial.objective_value > sign * sol.objective_value):
            break
        sol = trial
    return sol


def _dead_bins(nlp: DesignNLP, failed: DesignSolution) -> list[int]:
    """The bins whose energy balance IPOPT left violated at a failed end: a bin the wind cannot
    swing against the legs' friction has only β = 0, an isolated feasible point that an
    interior-point method approaches without reaching (W_wind ∝ β² against W_f ∝ β near
    rest), so the study's retry holds those bins at rest."""
    tags = [f"bin {v:g} m/s: PTO + friction work within wind work"
            for v in nlp.spec.bin_speeds_m_s]
    tol = WORK_ROW_J * 1e-6
    return [j for j, tag in enumerate(tags)
            if any(name == tag and value > float(hi) + tol
                   for name, value, _lo, hi, *_ in failed.rows)]


FREE_STAGE_BOXES = (0.1, None, 0.4)
"""The periodic design-free stage's tries (:func:`_free_design`), in order: a trust box of
this fraction of each design value's bound range around the orbits' design, then the design
wholly free from the box's optimum; ``None``: wholly free at once, from the orbits."""


def trust_box(bounds: dict, design: dict[str, float], fraction: float) -> dict:
    """``bounds`` with every design value's bounds narrowed to ``design`` ± ``fraction`` of its
    range (within its own bounds); a value without bounds stays as it is."""
    out = dict(bounds)
    for name, v in design.items():
        if name in bounds:
            lo, hi = (float(b) for b in bounds[name])
            out[name] = (max(lo, v - fraction * (hi - lo)), min(hi, v + fraction * (hi - lo)))
    return out


def _free_design(nlp: DesignNLP, site, limits, bounds, orbits: DesignSolution, lam_x,
                 stages) -> DesignSolution:
    """The periodic design-free stage from the converged orbits at the quasi-static design:
    the tries of :data:`FREE_STAGE_BOXES` in order, each from the same orbits, the first that
    converges kept (else the last failed solve).

    Why a trust box first: the stage starts at a feasible point, so an "infeasible" end is
    IPOPT's restoration phase failing, not the problem, and a box keeps the first steps near
    the orbits. Measured on the shipped periodic study's three starts: wholly free at once took
    104, 36 and 61 iterations (16.5, 5.6 and 10.1 s), the third ending
    Infeasible_Problem_Detected; the ±10 % box and then the whole bounds took 31 + 13, 41 + 13
    and 30 + 14 iterations (6.9, 8.1 and 6.8 s), all three at the same optimum within 3e-11.
    The ±20 % box was infeasible on the second start: more than one try is kept."""
    values = dict(zip(DESIGN_NAMES, nlp.layout.design_part(orbits.x), strict=True))
    last = None
    for fraction in FREE_STAGE_BOXES:
        if fraction is None:
            last = nlp.solve(site, limits, bounds, orbits.x, lam_x, orbits.lam_g, warm=True)
            stages.append(("design free, warm from the orbits", last))
            if last.ok:
                return last
            continue
        boxed = nlp.solve(site, limits, trust_box(bounds, values, fraction), orbits.x, lam_x,
                          orbits.lam_g, warm=True)
        stages.append((f"design free within ±{fraction:.0%} of its range", boxed))
        last = boxed
        if not boxed.ok:
            continue
        # a box edge's multiplier means nothing once the box is gone
        freed = boxed.lam_x.copy()
        freed[:nlp.layout.n_design] = 0.0
        last = nlp.solve(site, limits, bounds, boxed.x, freed, boxed.lam_g, warm=True)
        stages.append(("design free, warm from the box's optimum", last))
        if last.ok:
            return last
    return last


def _solve_periodic(spec, site, limits, bounds, design0, stages) -> DesignSolution:
    """The periodic model's homotopy: the quasi-static optimum; its cycles as orbits with the
    design held, first bin by bin from several start orbits (:func:`~.orbits.best_orbits`),
    then all bins together; then the design freed, warm-started, within a trust box first
    (:func:`_free_design`); a cold start from the study's start is the fallback when the
    quasi-static NLP fails."""
    nlp = design_nlp(spec)
    qs = solve_design(qs_spec(spec), site, limits, bounds, design0)
    stages.append(("quasi-static design (start of the homotopy)", qs))
    if not qs.ok:
        x0 = initial_guess(nlp, design0, site, bounds, limits)
        final = nlp.solve(site, limits, bounds, x0)
        stages.append(("cold start", final))
        return final
    x0 = periodic_start(nlp, qs, bounds, site)
    t0 = time.perf_counter()
    x0, ends = best_orbits(nlp, x0, site, limits, bounds)
    stages.append(("orbits bin by bin, best of the start orbits", StageRecord(
        "Solve_Succeeded" if all(any(e.ok for e in bin_ends) for bin_ends in ends)
        else "Some_Bins_Not_Converged", sum(e.iterations for b in ends for e in b),
        time.perf_counter() - t0)))
    held = dict(bounds) | {n: (float(v), float(v)) for n, v in
                           zip(DESIGN_NAMES, nlp.layout.design_part(x0), strict=True)}
    orbits = nlp.solve(site, limits, held, x0)
    stages.append(("orbits at the quasi-static design", orbits))
    if not orbits.ok:
        final = nlp.solve(site, limits, bounds, x0)
        stages.append(("design free, from the quasi-static cycles", final))
        return final
    # a held variable's bound multiplier is its reduced gradient: meaningless once it is free
    lam_x = orbits.lam_x.copy()
    lam_x[:nlp.layout.n_design] = 0.0
    final = _free_design(nlp, site, limits, bounds, orbits, lam_x, stages)
    if final.ok:
        polished = nlp.solve(site, limits, bounds, final.x, final.lam_x, final.lam_g,
                             warm=True, polish=True)
        stages.append((f"polished to IPOPT tol {POLISH_TOL:g}", polished))
        # an end that does not polish is kept as IPOPT left it (its stage says so)
        final = polished if polished.ok else final
    return final


def solve_design(spec: DesignSpec, site, limits: dict, bounds: dict, design0: dict,
                 relax_force: float = 10.0, n_starts: int = 1,
                 map_starts: Callable[[list[dict]], list[DesignSolution]] | None = None,
                 start_sampling: str = "perturbed", seed: int = DEFAULT_SEED
                 ) -> DesignSolution:
    """The design NLP of ``spec`` solved from ``n_starts`` start designs (:func:`start_designs`
    with ``start_sampling`` and ``seed``), each by :func:`solve_start` (quasi-static: cold, with
    the relaxed-rating homotopy as fallback; periodic: from the quasi-static optimum), the best
    end kept (:func:`keep_best_start`). ``map_starts`` (designs → ends, in order) lets a caller
    solve the starts elsewhere, e.g. on Dask workers; by default they run here, one after
    another."""
    designs = start_designs(design0, n_starts, start_sampling, bounds, spec.n_bins, seed)
    if map_starts is None:
        ends = [solve_start(spec, site, limits, bounds, d, relax_force) for d in designs]
    else:
        ends = map_starts(designs)
    return keep_best_start(spec, ends, bounds)


def best_over_sail_counts(specs: list[DesignSpec], site, limits, bounds, design0,
                          n_starts: int = 1, map_starts=None, start_sampling: str = "perturbed",
                          seed: int = DEFAULT_SEED):
    """Solve each n_sails and keep the best converged one ("aep": largest, else smallest);
    returns (best or None, every solution). ``n_starts``, ``start_sampling`` and ``seed``:
    the start designs per count (:func:`start_designs`); ``map_starts(spec, designs)``: where
    the starts run (:func:`solve_design`)."""
    sols = [solve_design(s, site, limits, bounds, design0, n_starts=n_starts,
                         map_starts=None if map_starts is None else partial(map_starts, s),
                         start_sampling=start_sampling, seed=seed)
            for s in specs]
    good = [s for s in sols if s.ok]
    if not good:
        return None, sols
    maximise = specs[0].objective == "aep"
    best = max(good, key=lambda s: s.objective_value if maximise else -s.objective_value)
    return best, sols
