"""Study kind ``design``: the quasi-static design NLP solved with IPOPT for every allowed number of
sails, the best kept; result.json with the design and its units, KPIs, every constraint row, the
duals of the active ones as sensitivities, IPOPT's status, and the physics audit of each bin's
power. The optimum is re-checked with the numeric platform module (leg lengths, leg forces,
condition number by SVD), not only with the NLP's own expressions."""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..config.loader import parse_study_dict
from ..config.studies import DesignStudy
from ..physics import aero_scenarios, iec_wind, wind
from ..physics import platform as pf
from ..physics.station import DESIGN_UNITS, Design, ModelConstants
from ..problems import design as dn
from ..problems.audit import audit_power, audit_summary, format_audit
from ..problems.design import scenarios
from ..problems.design.starts import basin_summary
from . import build
from . import design_orbits as do
from .design_full_model import rest_check
from .outcome import StudyOutcome
from .points import Execution, run_points
from .results import ResultBundle, constraint, quantity, versions

_KWH_J = 3.6e6
_AUDIT_AREA = "sail planform"


def model_constants(study: DesignStudy) -> ModelConstants:
    m, sh = study.model, study.site.shear
    if sh.law != "power":
        raise build.StudyInputError("site.shear.law: the design model uses the power law; "
                                    f"got {sh.law!r}")
    with build.section("model"):
        return ModelConstants(
            crest_position=m.crest_position, zero_lift_drag_coefficient=m.zero_drag_coefficient,
            oswald_efficiency=m.oswald_efficiency, sail_areal_mass_kg_m2=m.sail_areal_mass_kg_m2,
            mast_linear_mass_kg_m=m.mast_linear_mass_kg_m, platform_mass_kg=m.platform_mass_kg,
            vented_windage=m.vented_windage, generator_efficiency=m.generator_efficiency,
            friction_N=m.friction_N, folded_area_fraction=m.folded_area_fraction,
            folded_drag_coefficient=m.folded_drag_coefficient, shear_exponent=sh.exponent,
            shear_reference_height_m=sh.reference_height_m,
            cost_per_area_m2=m.cost_per_area_m2, cost_per_mass_kg=m.cost_per_mass_kg,
            cost_per_leg_kJ=m.cost_per_leg_kJ, verification_margin=m.verification_margin,
            stability_margin=m.stability_margin, amplitude_probe=m.amplitude_probe,
            stall_onset_widths=m.stall_onset_widths, aero_model=study.aerodynamics.model,
            stall_model=study.aerodynamics.stall_model)


class DesignInputs(NamedTuple):
    """What the design NLP takes from a study: one spec per sail count, the site, the limits
    (by :data:`~sailopt.problems.design.LIMITS` name, SI), the variable bounds (by variable
    name, SI) and the start design (by design-value name, SI)."""

    specs: list[dn.DesignSpec]
    site: dn.Site
    limits: dict[str, float]
    bounds: dict[str, tuple[float, float]]
    start: dict[str, float]


def problem_inputs(study: DesignStudy) -> DesignInputs:
    """The NLP's inputs (:class:`DesignInputs`) from a validated design or Pareto study."""
    k = model_constants(study)
    site = study.site
    specs = [dn.DesignSpec(n_sails=n, bin_speeds_m_s=study.bins.speeds(),
                           tilt_limit_rad=study.tilt_rad, distribution=site.wind.distribution,
                           n_alpha=study.n_wind_directions, objective=study.objective,
                           constants=k, max_iterations=study.max_iterations,
                           power_model=study.power_model,
                           n_intervals=study.periodic.n_intervals, degree=study.periodic.degree,
                           node_margin=study.periodic.node_margin,
                           floquet_radius=study.periodic.floquet_radius_max,
                           aero_scenarios=study.aerodynamics.scenario_names(),
                           aero_objective=study.aerodynamics.objective,
                           worst_case_smoothing_J=study.aerodynamics.worst_case_smoothing_J)
             for n in sorted(set(study.n_sails))]
    if site.wind.distribution == "rayleigh":
        dist = (site.wind.mean_m_s, 0.0)
    else:
        dist = (site.wind.scale_m_s, site.wind.shape)
    cls = iec_wind.iec61400_2_class(site.iec_class)
    v_e50 = float(iec_wind.extreme_wind_ve50_m_s(cls, 1.0, 1.0))  # at hub height; sheared in the NLP
    nlp_site = dn.Site(build.air_density_kg_m3(site), *dist, v_e50,
                       study.limits.load_safety_factor, study.limits.windage_rate_max_per_s)
    lim = study.limits
    # the NLP samples n_wind_directions; the margin covers the leg-length peaks between samples
    # (the certificate checks the true limits on a 4× denser grid)
    limits = {"leg_length_min_m": lim.leg_length_min_m + lim.sampling_margin_m,
              "leg_length_max_m": lim.leg_length_max_m - lim.sampling_margin_m,
              "cylinder_dead_length_m": lim.cylinder_dead_length_m,
              "leg_sampling_margin_m": lim.sampling_margin_m,
              "spring_stroke_m": lim.spring_stroke_m,
              "condition_number_max": lim.condition_number_max, "cost_budget": lim.cost_budget,
              "rest_tilt_eigenvalue_min_rad2_s2": lim.rest_tilt_frequency_min_rad_s**2,
              "aep_min_J": lim.aep_min_J, "mass_max_kg": lim.mass_max_kg}
    bounds = {name: tuple(v) for name, v in study.bounds.model_dump().items()}
    bounds["leg_force_design_N"] = (0.0, lim.leg_force_rating_N)
    bounds["amplitude_rad"] = (0.0, study.tilt_rad)
    # the periodic schedule swings between the vented windage and the open one
    bounds["windage_schedule"] = (study.model.vented_windage, study.bounds.windage[1])
    # the leg rows keep the sampling margin to these lengths; the window itself is the true one
    window = (lim.leg_length_min_m, lim.leg_length_max_m)
    bounds["leg_length_closed_m"] = bounds["leg_length_open_m"] = window
    per = study.periodic
    bounds["period_s"] = (per.period_min_s, per.period_max_s)
    tilt_nodes = study.tilt_rad * (1.0 - per.node_margin)
    bounds["tilt_rad"] = (-tilt_nodes, tilt_nodes)
    bounds["tilt_rate_rad_s"] = (-per.tilt_rate_max_rad_s, per.tilt_rate_max_rad_s)
    return DesignInputs(specs, nlp_site, limits, bounds, study.start.model_dump())


def _bins(sol: dn.DesignSolution, spec: dn.DesignSpec):
    return list(zip(spec.bin_speeds_m_s, *(sol.bin_values(n) for n in (
        "amplitude_rad", "windage", "preload_m")), strict=True))


def _platform_check(design: Design, spec: dn.DesignSpec, pivot_height_m: float):
    """Poses table and worst values from physics.platform at the optimum (independent path)."""
    geom = design.platform()
    kappa = pf.condition_number(geom, *geom.home_pose)
    rows = []
    for al in spec.alphas_rad:
        for phi in (spec.tilt_limit_rad, -spec.tilt_limit_rad):
            p, R = pf.tilt_pose(geom, al, phi, pivot_height_m)
            lengths = pf.leg_lengths_m(geom, p, R)
            rows.append([math.degrees(al), math.degrees(phi), *lengths.tolist(),
                         pf.condition_number(geom, p, R)])
    return kappa, rows


def _aep_shares(study, spec, out) -> list[float]:
    """Each bin's share of the AEP (J): the method of bins is linear in the power curve, so the
    share of bin j is AEP(P with only P_j kept)."""
    cdf = build.site_cdf(study.site)
    speeds = list(spec.bin_speeds_m_s)
    shares = []
    for j in range(len(speeds)):
        unit = [0.0] * len(speeds)
        unit[j] = float(out["power_W"][j])
        shares.append(float(wind.aep_method_of_bins_J(speeds, unit, cdf)))
    return shares


def solution_kpis(sol: dn.DesignSolution, spec: dn.DesignSpec) -> dict:
    """The key figures of a design solution, named by their units: AEP (J, kWh), cost proxy
    (cost units), design leg force (N), power per bin (W), moving mass (kg), period (s; per bin
    for the periodic model), mass-centre and pivot heights (m), tilt frequency at rest (rad/s),
    total planform area (m²), breakdown angle (deg)."""
    out = sol.outputs
    return {"aep_J": out["aep_J"], "aep_kWh": out["aep_J"] / _KWH_J, "cost_proxy": out["cost"],
            "peak_leg_force_N": sol.value("leg_force_design_N"),
            "power_per_bin_W": list(out["power_W"]), "moving_mass_kg": out["mass_kg"],
            "period_s": (list(out["orbit_period_s"]) if spec.periodic else out["period_s"]),
            "power_model": spec.power_model, "mass_centre_height_m": out["mass_centre_m"],
            "tilt_pivot_height_m": out["pivot_height_m"],
            "rest_tilt_frequency_rad_s": math.sqrt(max(out["rest_tilt_eigenvalue_rad2_s2"], 0.0)),
            "planform_area_total_m2": out["planform_area_m2"],
            "breakdown_angle_deg": math.degrees(out["breakdown_angle_rad"])}


def solution_constraints(sol: dn.DesignSolution, spec: dn.DesignSpec) -> list[dict]:
    """Every constraint row family of a solution, folded to its worst row, as result.json
    records them (IPOPT meets each row to 1e-6 of its scale: that is its tolerance)."""
    row_scale = dn.design_nlp(spec).row_scale
    return [constraint(n, v, None if not math.isfinite(lo) else lo,
                       None if not math.isfinite(hi) else hi, un, tol=1e-6,
                       abs_tol=1e-6 * float(sc))
            for n, v, lo, hi, un, sc in do.folded_rows(sol.rows, row_scale)]


STATIC_LOAD_ROWS = "pose "
"""Prefix of the rows of the static leg-force envelope and leg lengths at the sampled poses: the
design's hardware against the aerodynamic loads of the operating wind, which no schedule can
change."""


def _scenario_overload(nlp: dn.DesignNLP, aero, inputs: DesignInputs, values: dict) -> float:
    """The largest excess (row units, N) of a scenario's static pose loads over the design's
    hardware (its static leg-force envelope and leg-length window at the sampled poses): the
    rows of :data:`STATIC_LOAD_ROWS` evaluated at the design values under the scenario's
    constants ``aero`` in the scenarios' NLP ``nlp``
    (:func:`~sailopt.problems.design.scenarios.scenario_nlp`), beyond their bounds by more than
    IPOPT's tolerance (1e-6 of each row's scale); 0 when the hardware carries them."""
    x = nlp.layout.with_values(np.zeros(len(nlp.layout)), values)
    g, _ = nlp.evaluate(x, inputs.site, aero)
    lo, hi = nlp.row_bounds(inputs.limits)
    excess = 0.0
    for name, v, a, b, sc in zip(nlp.row_names, g, lo * nlp.row_scale, hi * nlp.row_scale,
                                 nlp.row_scale, strict=True):
        if name.startswith(STATIC_LOAD_ROWS):
            over = max(float(a) - float(v), float(v) - float(b), 0.0)
            if over > 1e-6 * float(sc):
                excess = max(excess, over)
    return excess


def aero_scenarios_record(study: DesignStudy, spec: dn.DesignSpec, sol: dn.DesignSolution,
                          limits: dict | None = None):
    """(record, table rows) of the design under every named aerodynamic scenario of the study
    (:mod:`sailopt.problems.design.scenarios`), or (None, []) for the ring_wing model (which
    has none). Per scenario: its constants; whether the design's hardware carries its static
    pose loads (the static leg-force envelope, no schedule changes them: else
    ``hardware_overloaded`` with the excess in N); then the quasi-static schedule re-optimised
    with the hardware fixed, its IPOPT status, AEP and per-bin power. The expected AEP (the
    scenarios equally likely) and the worst case over them (null where a scenario has no
    converged AEP: the design does not work there). A function of the design values alone.
    ``limits``: the limits of the solves (default the study's; a Pareto point's with its ε)."""
    names = study.aerodynamics.scenario_names()
    if not names:
        return None, []
    inputs = problem_inputs(study)
    if limits is not None:
        inputs = inputs._replace(limits=limits)
    values = {n: sol.value(n) for n in dn.DESIGN_NAMES}
    entries, powers = [], []
    for name in names:
        nlp, aero = scenarios.scenario_nlp(spec, name)
        sc = aero_scenarios.scenario(name)
        entry = {"name": name, "description": sc.description,
                 "constants": dict(sc.constants), "static_overload_N": 0.0}
        overload = _scenario_overload(nlp, aero, inputs, values)
        if overload > 0.0:
            entry |= {"status": "hardware_overloaded", "static_overload_N": overload,
                      "aep_J": None, "aep_kWh": None}
            powers.append(None)
        else:
            end = scenarios.scenario_solution(spec, name, inputs.site, inputs.limits,
                                              inputs.bounds, sol.x)
            aep = float(end.outputs["aep_J"]) if end.ok else None
            entry |= {"status": end.status if end.ok else f"{end.status}: {end.return_status}",
                      "aep_J": aep, "aep_kWh": None if aep is None else aep / _KWH_J}
            powers.append([float(p) for p in end.outputs["power_W"]] if end.ok else None)
        entries.append(entry)
    aeps = [e["aep_J"] for e in entries]
    complete = all(a is not None for a in aeps)
    worst = (min(range(len(aeps)), key=lambda i: aeps[i]) if complete
             else next(i for i, a in enumerate(aeps) if a is None))
    record = {
        "model": study.aerodynamics.model, "stall_model": study.aerodynamics.stall_model,
        "objective": study.aerodynamics.objective,
        "basis": ("quasi-static model of the design's hardware (a periodic design's schedule "
                  "re-optimised in its quasi-static twin)" if spec.periodic else
                  "quasi-static design model, the design's hardware fixed"),
        "scenarios": entries,
        "expected_aep_J": float(np.mean(aeps)) if complete else None,
        "worst_case_aep_J": aeps[worst] if complete else None,
        "worst_case_scenario": names[worst]}
    rows = [[v, *(None if p is None else p[j] for p in powers)]
            for j, v in enumerate(spec.bin_speeds_m_s)]
    return record, rows


def add_aero_scenarios_table(bundle: ResultBundle, record: dict, rows: list) -> None:
    """``aep_per_scenario.csv``: per wind bin the power (W) under every scenario of ``record``
    (:func:`aero_scenarios_record`'s table rows)."""
    bundle.add_table("aep_per_scenario", ["wind_speed_m_s", *(
        f"power_{e['name']}_W" for e in record["scenarios"])], rows)


def aero_scenarios_line(record: dict, what: str = "AEP") -> str:
    """One line of the run's text: ``what`` per aerodynamic scenario of ``record`` (kWh or the
    scenario's status)."""
    return (f"  {what} per aerodynamic scenario (hardware fixed, schedule re-optimised): "
            + ", ".join(f"{e['name']} " + (f"{e['aep_kWh']:.4g} kWh" if e["aep_kWh"] is not None
                                           else e["status"]) for e in record["scenarios"]))


def aero_sensitivity_record(spec: dn.DesignSpec, sol: dn.DesignSolution,
                            inputs: DesignInputs) -> list[dict]:
    """d(objective)/dc for every constant c of the fitted model at the solution
    (:func:`~sailopt.problems.design.scenarios.aero_sensitivities`, ∂L/∂c), from its row
    multipliers: the quasi-static model's IPOPT multipliers ``sol.lam_g`` (empty for a solution
    without multipliers: a rebuilt one, whose sensitivities the certificate recomputes from its
    KKT re-solve); the periodic model's from the least-squares multipliers of the KKT conditions
    at ``sol.x`` (:func:`.duals.least_squares_row_multipliers`, the ones the certificate's KKT
    check computes): a function of the stored design alone, so ``sailopt check`` recomputes
    exactly what ``run`` recorded without the periodic re-solve it cannot afford. Where the
    multipliers are not unique the sensitivities still are: on the shipped periodic design the
    active rows leave 16 directions free (the windage-rate rows at the nodes where an interval
    ends and the next begins, one state by continuity), and a unit step along any of them moves
    ∂L/∂c by at most 3e-6 J per unit of a constant (the sensitivities: 1e2 to 4e9).
    ``inputs``: the NLP's site, limits and bounds (:func:`problem_inputs`; a Pareto point's
    limits with its ε). Empty for the ring_wing model and an unconverged solve."""
    if spec.constants.aero_model != "fitted" or not sol.ok:
        return []
    if spec.periodic:
        from .duals import least_squares_row_multipliers

        lam_g = least_squares_row_multipliers(spec, inputs, sol.x)
    elif not np.any(np.asarray(sol.lam_g)):
        return []
    else:
        lam_g = sol.lam_g
    return scenarios.aero_sensitivities(spec, inputs.site, sol.x, lam_g)


def design_start(payload: dict) -> dict:
    """One start design's whole solve for one sail count (a pure function of the payload, so a
    Dask worker, a resumed run and a serial run give the same solution)."""
    study = parse_study_dict(payload["study"], "design start")
    inputs = problem_inputs(study)
    (spec,) = [s for s in inputs.specs if s.n_sails == int(payload["n_sails"])]
    return dn.solve_start(spec, inputs.site, inputs.limits, inputs.bounds,
                          payload["design"]).to_dict()


class StartProgress:
    """Progress of a design study's stages on stderr (off when ``quiet``): a line per start as
    it begins ("2 sails, start 1 of 3 …"), ended when it returns with its IPOPT status, AEP,
    iterations and time, then one line per stage it went through (cold start, relaxed rating,
    warm start; the periodic homotopy's stages). Stages reported live (:meth:`stage`, the
    solver's ``on_stage``) are printed as they end, and the start's result then gets a line of
    its own. ``close`` ends an open line, also when the solve raised, so the next message
    starts on a line of its own."""

    def __init__(self, quiet: bool = False, stream=None):
        self.quiet = quiet
        self.stream = stream if stream is not None else sys.stderr
        self.open = False
        self.started = 0.0
        self.text = ""
        self.live = 0

    def _write(self, text: str) -> None:
        if not self.quiet:
            self.stream.write(text)
            self.stream.flush()

    def note(self, text: str) -> None:
        self.close()
        self._write(f"  design: {text}\n")

    def begin(self, text: str) -> None:
        self.close()
        self._write(f"  design: {text} …")
        self.open, self.started = not self.quiet, time.monotonic()
        self.text, self.live = text, 0

    def _stage_line(self, st: dict) -> None:
        self._write(f"      {st.get('stage', '?')}: {st.get('status', '?')}, "
                    f"{st.get('iterations', '?')} iterations, "
                    f"{float(st.get('wall_time_s', 0.0)):.1f} s\n")

    def stage(self, name: str, row: dict) -> None:
        """A stage of the running start has ended (``on_stage`` of the solver)."""
        self.close()
        self._stage_line(dict(row, stage=name))
        self.live += 1

    def end(self, sol: dn.DesignSolution) -> None:
        aep = sol.outputs.get("aep_J") if isinstance(sol.outputs, dict) else None
        figures = [sol.return_status]
        if aep is not None:
            figures.append(f"AEP {float(aep) / _KWH_J:.4g} kWh")
        figures.append(f"{sum(int(st.get('iterations', 0)) for st in sol.stages)} iterations")
        head = f"  design: {self.text}:" if self.live else ""
        self._write(f"{head} {', '.join(figures)} ({time.monotonic() - self.started:.1f} s)\n")
        self.open = False
        if not self.live:
            for st in sol.stages:
                self._stage_line(st)

    def close(self) -> None:
        if self.open:
            self._write("\n")
            self.open = False


def _start_mapper(study: DesignStudy, ex: Execution, progress: StartProgress,
                  inputs: DesignInputs):
    """With ``--workers`` or ``--scheduler`` and more than one start, the starts of each sail
    count run as Dask points (stored as they finish, so ``--resume`` redoes only missing ones;
    their progress is run_points' count); otherwise here, one after another, each start's
    stages reported by ``progress`` (the same solves as the solver's own serial loop)."""
    if study.n_starts == 1 or not (ex.workers or ex.scheduler):
        def serial(spec: dn.DesignSpec, designs: list[dict]) -> list[dn.DesignSolution]:
            ends = []
            try:
                for k, d in enumerate(designs):
                    progress.begin(f"{spec.n_sails} sail(s), {spec.power_model} model, start "
                                   f"{k + 1} of {len(designs)}")
                    ends.append(dn.solve_start(spec, inputs.site, inputs.limits, inputs.bounds,
                                               d, on_stage=progress.stage))
                    progress.end(ends[-1])
            finally:
                progress.close()
            return ends

        return serial
    study_json = study.model_dump(mode="json")

    def run(spec: dn.DesignSpec, designs: list[dict]) -> list[dn.DesignSolution]:
        progress.note(f"{spec.n_sails} sail(s): {len(designs)} starts on the Dask workers")
        payloads = [{"study": study_json, "n_sails": spec.n_sails,
                     "design": {k: float(v) for k, v in d.items()}} for d in designs]
        done = run_points("design-start", payloads, design_start, ex,
                          accept=_start_accepted(spec, inputs) if ex.resume else None)
        return [dn.DesignSolution.from_dict(r) for r in done.results]

    return run


START_RECHECK_REL = 1e-9
"""Relative agreement a stored start's objective and rows must have with the model at its x."""


def _start_accepted(spec: dn.DesignSpec, inputs: DesignInputs):
    """``accept(i, result)`` for ``--resume``: a stored start (its SHA-256 matches, but that is a
    checksum, not a signature) is reused only where the model evaluated at its stored x gives
    its objective and every row's value (within :data:`START_RECHECK_REL`); an edited and
    re-sealed start is computed again, with one line naming it."""
    nlp = dn.design_nlp(spec)

    def accept(i: int, result: dict) -> bool:
        try:
            sol = dn.DesignSolution.from_dict(result)
            g, outs = nlp.evaluate(np.asarray(sol.x, dtype=float), inputs.site)
            objective = dn.objective_of(spec, sol.x, outs)
            ok = (len(sol.rows) == len(g)
                  and math.isclose(objective, sol.objective_value, rel_tol=START_RECHECK_REL,
                                   abs_tol=1e-12)
                  and all(math.isclose(float(v), float(r[1]), rel_tol=START_RECHECK_REL,
                                       abs_tol=1e-9) for v, r in zip(g, sol.rows, strict=True)))
        except (KeyError, TypeError, ValueError, IndexError):
            ok = False
        if not ok:
            print(f"sailopt: stored start {i + 1} ({spec.n_sails} sail(s)) does not match the "
                  "model at its design: computed again", file=sys.stderr)
        return ok

    return accept


def run_design(study: DesignStudy, base_dir: Path | None = None, quiet: bool = False,
               execution: Execution | None = None, **_options):
    ex = execution or Execution(quiet=quiet)
    inputs = problem_inputs(study)
    specs, site, limits, bounds, start = inputs
    progress = StartProgress(ex.quiet)
    with build.section("design"):
        best, sols = dn.best_over_sail_counts(specs, site, limits, bounds, start,
                                              n_starts=study.n_starts,
                                              map_starts=_start_mapper(study, ex, progress,
                                                                         inputs),
                                              start_sampling=study.start_sampling,
                                              seed=study.start_seed)
    if best is not None and len(sols) > 1:
        progress.note(f"kept {best.n_sails} sail(s)")
    shown = best or min(sols, key=lambda s: sum(e for _, e in s.violations()))
    spec = specs[[s.n_sails for s in sols].index(shown.n_sails)]
    return design_outcome(study, spec, shown, sols)


def design_outcome(study: DesignStudy, spec: dn.DesignSpec, shown: dn.DesignSolution,
                   sols: list[dn.DesignSolution]) -> StudyOutcome:
    """The result of a design study from its kept solution ``shown`` (of ``spec``) and every
    sail count's solution ``sols``: every figure of result.json and the tables is a function of
    ``shown``'s x (``sailopt check`` calls this on a solution it rebuilt from the stored design
    values); the solver records (status, stages, iterations, history, starts, duals) are
    ``shown``'s and ``sols``'."""
    rho = build.air_density_kg_m3(study.site)
    out = shown.outputs
    constraints = solution_constraints(shown, spec)
    design_of = shown.design(model_constants(study))
    kappa, pose_rows = _platform_check(design_of, spec, out["pivot_height_m"])
    constraints.append(constraint("condition number at home (numpy SVD re-check)", kappa, None,
                                  study.limits.condition_number_max, "-"))
    constraints.append(constraint("leg force design within rating",
                                  shown.value("leg_force_design_N"), None,
                                  study.limits.leg_force_rating_N, "N", tol=1e-6))
    audit_lines = []
    for j, v in enumerate(spec.bin_speeds_m_s):
        audit_lines += audit_power(f"bin {v:g} m/s, cycle-mean electrical power",
                                   "sailopt consistent", float(out["power_W"][j]),
                                   float(out["wind_at_sail_m_s"][j]), rho,
                                   {_AUDIT_AREA: out["planform_area_m2"]},
                                   {_AUDIT_AREA: float(out["drag_coefficient_max"][j])})
    audit = audit_summary(audit_lines)
    failures = []
    if not shown.ok:
        failures.append(f"IPOPT: {shown.return_status}")
        failures += [f"violated: {n} (by {e:.4g})" for n, e in shown.violations()[:8]]
    failures += [c["name"] for c in constraints if not c["satisfied"] and shown.ok]
    if audit["verdict"] != "pass":
        failures.append("physics audit")
    status = ("feasible" if not failures else "infeasible" if shown.status == "infeasible"
              else "not_converged" if not shown.ok else "infeasible")
    # the 6-DOF model at rest (the 12-state linearization, not the NLP graph) re-checks stability
    rest, flags = rest_check(design_of)
    design = {name: quantity(value, DESIGN_UNITS[name])
              for name, value in design_of.to_values().items()}
    design["n_sails"] = quantity(shown.n_sails, "-")
    if spec.periodic:
        orbit_list = do.orbits(shown, spec)
        design["schedule"] = [{"wind_speed_m_s": o["wind_speed_m_s"], "period_s": o["period_s"],
                               "preload_m": o["preload_m"], "windage_min": min(o["windage"]),
                               "windage_max": o["windage_max"]} for o in orbit_list]
    else:
        design["schedule"] = [{"wind_speed_m_s": v, "amplitude_deg": math.degrees(beta),
                               "windage": u, "preload_m": s}
                              for v, beta, u, s in _bins(shown, spec)]
        if spec.robust:  # the robust NLP's own schedule of every other scenario
            layout = spec.layout()
            design["scenario_schedules"] = {
                name: [{"wind_speed_m_s": v, "amplitude_deg": math.degrees(float(
                    layout.bin_value(shown.x, j, "amplitude_rad", c))),
                        "windage": float(layout.bin_value(shown.x, j, "windage", c)),
                        "preload_m": float(layout.bin_value(shown.x, j, "preload_m", c))}
                       for j, v in enumerate(spec.bin_speeds_m_s)]
                for c, name in enumerate(spec.aero_scenarios) if c > 0}
    kpis = solution_kpis(shown, spec) | {
        "condition_number_home": kappa, "objective": study.objective}
    if spec.robust:  # aep_J is then the objective's AEP over the scenarios
        kpis["aep_over_scenarios"] = study.aerodynamics.objective
        kpis["aep_nominal_J"] = float(out["aep_scenario_J"][0])
        kpis["aep_nominal_kWh"] = kpis["aep_nominal_J"] / _KWH_J
    # the kept solve's status; how the search got there (every start's and every sail count's
    # end, every stage's iterations and wall time) is the search log (log/, not certified)
    solver = {"name": "ipopt (CasADi nlpsol, exact Hessian, MUMPS)", "status": shown.return_status,
              "note": "the search's record (every start, every sail count's end, every stage's "
                      "iterations and wall time, IPOPT's history) is in log/: not certified"}
    result = {
        "study": study.model_dump(mode="json"), "kind": study.kind, "design": design,
        "kpis": kpis, "constraints": constraints,
        "sensitivities": do.folded_sensitivities(shown.sensitivities)[:40],
        "audit": audit, "solver": solver, "versions": versions(), "status": status,
        "full_model_at_rest": rest, "flags": flags}
    aero_record, aero_rows = aero_scenarios_record(study, spec, shown)
    if aero_record is not None:
        result["aerodynamics"] = aero_record
        result["aero_sensitivities"] = aero_sensitivity_record(spec, shown,
                                                               problem_inputs(study))
    if spec.periodic:
        result["orbits"] = orbit_list
        bundle = ResultBundle(result=result)
        bundle.add_table("power_per_bin", *do.orbit_table(
            orbit_list, out["drag_bound_W"], out["wind_at_sail_m_s"]))
        # the homotopy's start (the quasi-static optimum of another design) is a record of the
        # search, not a figure of this design: the log, not certified
        qs = shown.quasi_static
        bundle.add_log("quasi_static_start", ["wind_speed_m_s", "power_W", "status"],
                       [] if qs is None else [[v, float(qs.outputs["power_W"][j]),
                                               qs.return_status]
                                              for j, v in enumerate(spec.bin_speeds_m_s)])
    else:
        bundle = ResultBundle(result=result)
        _quasi_static_table(bundle, shown, spec)
    _common_tables(bundle, shown, sols, study, spec, pose_rows)
    if aero_record is not None:
        add_aero_scenarios_table(bundle, aero_record, aero_rows)
    text = "\n".join([
        f"design study '{study.name}': {status} ({spec.power_model} power model, IPOPT "
        f"{shown.return_status}, {sum(st['iterations'] for st in shown.stages)} iterations, "
        f"n_sails {shown.n_sails})",
        f"  AEP {out['aep_J'] / _KWH_J:.4g} kWh, cost proxy {out['cost']:.4g}, "
        f"peak leg force {shown.value('leg_force_design_N'):.4g} N, κ {kappa:.3g}",
        *([f"  starts: {basin_summary(shown.starts)['summary']}"] if shown.starts else []),
        *([] if aero_record is None else [aero_scenarios_line(aero_record)]),
        *[f"  FAILED: {f}" for f in failures],
        *[f"  !! FLAG: {f}" for f in flags],
        "  physics audit:", "    " + format_audit(audit_lines).replace("\n", "\n    ")])
    return StudyOutcome(bundle, text, ok=not failures, failures=failures)


def _quasi_static_table(bundle: ResultBundle, shown, spec) -> None:
    out = shown.outputs
    bundle.add_table("power_per_bin", [
        "wind_speed_m_s", "wind_at_sail_m_s", "amplitude_deg", "windage", "preload_m",
        "power_W", "drag_bound_W", "work_wind_J", "work_pto_J", "work_friction_J",
        "incidence_max_deg", "stability_growth_J", "mean_sail_speed_m_s", "leg_force_swing_N",
        "spring_deflection_m"],
        [[v, out["wind_at_sail_m_s"][j], math.degrees(beta), u, s, out["power_W"][j],
          out["drag_bound_W"][j], out["work_wind_J"][j], out["work_pto_J"][j],
          out["work_friction_J"][j], math.degrees(out["incidence_max_rad"][j]),
          out["stability_growth_J"][j], out["mean_sail_speed_m_s"][j],
          out["leg_force_swing_N"][j], out["spring_deflection_m"][j]]
         for j, (v, beta, u, s) in enumerate(_bins(shown, spec))])


def _common_tables(bundle: ResultBundle, shown, sols, study, spec, pose_rows) -> None:
    out = shown.outputs
    hist = shown.history
    # the search log (log/, not certified: README "The certificate"): nothing else reads it
    bundle.add_log("convergence", ["iteration", "objective_scaled", "primal_infeasibility",
                                   "dual_infeasibility"],
                   [[i, o, p, d] for i, (o, p, d) in enumerate(zip(
                       hist.get("obj", []), hist.get("inf_pr", []), hist.get("inf_du", []),
                       strict=True))])
    bundle.add_table("aep_per_bin", ["wind_speed_m_s", "power_W", "aep_share_J"],
                     [[v, float(out["power_W"][j]), share] for j, (v, share) in
                      enumerate(zip(spec.bin_speeds_m_s, _aep_shares(study, spec, out),
                                    strict=True))])
    # legs by the platform's names, the seeds' 3–8 (as the sizing CSVs number them)
    legs = shown.design(model_constants(study)).platform().leg_names
    bundle.add_table("legs_at_poses", ["alpha_deg", "tilt_deg", *[f"L{n}_m" for n in legs],
                                       "condition_number"], pose_rows)
    bundle.add_log("solver_stats", ["n_sails", "stage", "status", "iterations", "wall_time_s"],
                   [[s.n_sails, st["stage"], st["status"], st["iterations"], st["wall_time_s"]]
                    for s in sols for st in s.stages])
    # every start's end (the spread shows how local the kept optimum is) and every sail count's
    # end: records of the search; the kept one's objective is the recomputed AEP or cost
    unit = dn.OBJECTIVE_UNITS[spec.objective]
    bundle.add_log("starts", ["n_sails", "start", "status", "objective", "unit", "basin",
                              "kept"],
                   [[s.n_sails, st["start"], st["status"], st["objective"], st["unit"],
                     st.get("basin"), bool(st["kept"]) and s is shown]
                    for s in sols for st in s.starts])
    bundle.add_log("by_n_sails", ["n_sails", "status", "objective", "unit", "kept"],
                   [[s.n_sails, s.return_status, s.objective_value, unit, s is shown]
                    for s in sols])
