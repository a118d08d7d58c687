"""Study kind ``simulate``: one station in the time domain with the consistent 3-D model
(Newton–Euler on six spring-damper legs, apparent-wind aerodynamics, windage law in the loop),
reporting tilt, strokes, leg forces, the power flows, the energy balance and the physics audit."""

from __future__ import annotations

import dataclasses
import hashlib
import math
import re
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np
from pydantic import ValidationError

from ..config.simulate import DesignStationConfig
from ..config.studies import SimulateStudy
from ..errors import StudyInputError
from ..physics import body as bodymod
from ..physics import iec_wind
from ..physics import sail as sailmod
from ..physics import wind as windmod
from ..physics.dynamics import StationModel
from ..physics.legs import LegModel
from ..physics.limits import drag_device_power_coefficient_max
from ..physics.station import Design
from ..problems.audit import audit_power, audit_summary, format_audit
from ..problems.simulation import StationSimulator, static_equilibrium
from ..problems.simulation_result import DecimatedRun, SimulationResult
from ..problems.verification import DesignControl, design_windage_law
from ..problems.windage_laws import constant_windage_law, in_phase_windage_law
from . import build
from .outcome import StudyOutcome
from .results import ResultBundle, constraint, quantity, versions


def mass_properties(study: SimulateStudy, sail: sailmod.TorusSail, aero_height_m: float):
    """Working-body mass properties from the study's geometry and materials (body.py parts)."""
    m, s = study.materials, study.sail
    with build.section("materials"):
        shell = m.sail_areal_density_kg_m2 * sail.wetted_area_m2 + m.sail_gas_density_kg_m3 * (
            sail.volume_m3)
        parts = [
            bodymod.torus_sail_part("sails", s.n_sails * shell, aero_height_m, sail.mean_radius_m,
                                    sail.radial_chord_m, sail.section_height_m),
            bodymod.tube_part("mast", study.working_body.mast_length_m, m.mast_outer_diameter_m,
                              m.mast_wall_m, m.mast_density_kg_m3),
            bodymod.triangular_plate_part("upper platform", m.platform_mass_kg, study.platform.a_m),
        ]
        if m.tip_mass_kg > 0:
            parts.append(bodymod.point_mass_part("mast-top fittings", m.tip_mass_kg,
                                                 study.working_body.mast_length_m))
        return bodymod.combine_parts(parts)


@dataclass(frozen=True)
class Station:
    """What a simulate or control study runs (SI): the 12-state ``model``, its ``sail`` (one
    torus) and ``n_sails``, the leg-length window (m) and leg force rating (N) its run is checked
    against, the platform's home height (m); for a design's station (``station`` section) also
    the :class:`Design` and the design's own control (:class:`DesignControl`: per-bin windage
    upper value and preload, the windage actuator's rate limit)."""

    model: StationModel
    sail: sailmod.TorusSail
    n_sails: int
    leg_length_min_m: float
    leg_length_max_m: float
    leg_force_rating_N: float
    platform_height_m: float
    design: Design | None = None
    control: DesignControl | None = None

    @property
    def hub_height_m(self) -> float:
        """Height of the aerodynamic centre above the lower platform at home (m)."""
        return self.platform_height_m + self.model.aero_centre_height_m

    def simulator(self, study: SimulateStudy, rated_speed_m_s: float | None = None
                  ) -> StationSimulator:
        """The simulator with the study's windage law: a design's station runs the design's
        law (:func:`design_windage_law`) through its windage actuator; otherwise the study's
        ``control`` law (``rated_speed_m_s``: the control study's ceiling min(1, (V_r/V)²))."""
        ctl = study.control
        if self.control is not None:
            c = self.control
            return StationSimulator(self.model, design_windage_law(c),
                                    windage_rate_max_per_s=c.windage_rate_max_per_s,
                                    actuator_time_constant_s=c.actuator_time_constant_s)
        law = (in_phase_windage_law(ctl.law_width_m_s, rated_speed_m_s)
               if ctl.windage_law == "in_phase" else constant_windage_law(ctl.constant_windage))
        return StationSimulator(self.model, law)

    def leg_preloads_m(self, study: SimulateStudy, wind_speed_m_s: float):
        """The preloads of a simulate run (m): a design's per-bin preload at the mean wind speed
        (m/s), spread over the legs for the study's wind direction; else the study's scalar."""
        if self.control is None:
            return study.legs.preload_m
        return self.control.leg_preloads_m(self.model, wind_speed_m_s,
                                           math.radians(study.wind.direction_deg))


def station_from_design(cfg: DesignStationConfig, base_dir: Path | None):
    """(the station of ``cfg.from_design`` as an explicit :class:`DesignStationConfig`, the
    design study's site) — the result folder (relative to ``base_dir``, the study file's folder)
    read by :func:`~sailopt.studies.verification.design_station` with the certificate's strict
    readers. Raises :class:`StudyInputError` naming ``station.from_design`` for a folder that
    is not a sailopt design or Pareto result, or is malformed."""
    from .verification import design_station

    field = "station.from_design"
    path = Path(cfg.from_design)
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    try:
        st = design_station(path, cfg.point, strict=True)
    except StudyInputError as exc:
        why = str(exc).replace(" (sailopt check takes a result folder)", "")
        raise StudyInputError(f"{field}: {why}") from None
    except (KeyError, IndexError, TypeError, ValueError) as exc:
        raise StudyInputError(f"{field}: the result is malformed ({type(exc).__name__}: "
                              f"{str(exc)[:60]})") from None
    if cfg.point is not None and not st.source.startswith("Pareto"):
        raise StudyInputError(f"station.point: {cfg.from_design!r} is a design result, not a "
                              "Pareto front")
    d, c, study = st.design, st.control, st.study
    digest = hashlib.sha256((path / "result.json").read_bytes()).hexdigest()
    values = d.to_values() | {"n_sails": int(d.n_sails)}
    schedule = {"wind_speeds_m_s": list(c.wind_speeds_m_s), "windage_max": list(c.windage_max),
                "preload_m": list(c.preload_m), "swing_frequency_rad_s": c.omega_rad_s,
                "guard_amplitude_rad": c.guard_amplitude_rad}
    which = "chosen design" if cfg.point is None else f"point {cfg.point}"
    data = {"source": f"{cfg.from_design} ({st.source.replace('chosen', which)}; result.json "
                      f"SHA-256 {digest[:16]})"[:400],
            "design": values, "model": study.model.model_dump(mode="json"),
            "aerodynamics": {"model": study.aerodynamics.model,
                             "stall_model": study.aerodynamics.stall_model},
            "schedule": schedule, "windage_rate_max_per_s": c.windage_rate_max_per_s,
            "actuator_time_constant_s": c.actuator_time_constant_s,
            "leg_force_rating_N": float(study.limits.leg_force_rating_N)}
    try:
        return DesignStationConfig.model_validate(data), study.site
    except ValidationError as exc:
        err = exc.errors()[0]
        where = ".".join(str(p) for p in err["loc"])
        raise StudyInputError(f"{field}: the design's station is not valid ({where}: "
                              f"{err['msg'][:80]})") from None


def resolved_study(study: SimulateStudy, base_dir: Path | None = None) -> SimulateStudy:
    """The study with ``station.from_design`` read (:func:`station_from_design`) and replaced by
    the station it holds; its ``site`` becomes the design study's unless the study gives one.
    A study without ``from_design`` is returned as it is."""
    cfg = study.station
    if cfg is None or cfg.from_design is None:
        return study
    station, site = station_from_design(cfg, base_dir)
    update = {"station": station}
    if "site" not in study.model_fields_set:
        update["site"] = site
    return study.model_copy(update=update)


def _design_station(study: SimulateStudy, free_length_extra_m: float) -> Station:
    cfg = study.station
    if cfg.from_design is not None:
        raise StudyInputError("station.from_design: not read yet (resolved_study reads it)")
    from .design import model_constants

    with build.section("station"):
        constants = model_constants(SimpleNamespace(model=cfg.model, site=study.site,
                                                    aerodynamics=cfg.aerodynamics))
        values = cfg.design.model_dump()
        design = Design.from_values({k: v for k, v in values.items() if v is not None},
                                    constants=constants)
        model = design.station_model(build.air_density_kg_m3(study.site))
        legs = [dataclasses.replace(leg, free_length_m=leg.free_length_m + free_length_extra_m)
                for leg in model.legs]
        model = dataclasses.replace(model, legs=legs,
                                    fold_speed_m_s=study.control.fold_speed_m_s)
        pivot = float(design.tilt_terms([0.0]).pivot_height_m)
        sch = cfg.schedule
        control = DesignControl(tuple(sch.wind_speeds_m_s), tuple(sch.windage_max),
                                tuple(sch.preload_m), pivot,
                                omega_rad_s=sch.swing_frequency_rad_s,
                                guard_amplitude_rad=sch.guard_amplitude_rad,
                                constants=design.constants,
                                windage_rate_max_per_s=cfg.windage_rate_max_per_s,
                                actuator_time_constant_s=cfg.actuator_time_constant_s)
        sail = sailmod.TorusSail(float(design.outer_diameter_m), float(design.inner_diameter_m),
                                 float(design.section_height_m),
                                 crest_position=cfg.model.crest_position)
    closed = design.leg_length_closed_m
    opened = design.leg_length_open_m
    pf = study.platform  # its defaults stand for a design without cylinder lengths
    return Station(model, sail, int(design.n_sails),
                   float(closed) if closed is not None else pf.leg_length_min_m,
                   float(opened) if opened is not None else pf.leg_length_max_m,
                   float(cfg.leg_force_rating_N or design.leg_force_design_N),
                   float(design.platform_height_m), design, control)


def study_station(study: SimulateStudy, base_dir: Path | None = None,
                  free_length_extra_m: float = 0.0) -> Station:
    """The :class:`Station` of a simulate (or control) study: a design's (``station``, already
    :func:`resolved_study`) or one built from the study's sail, aero, materials, platform and
    legs. The legs' spring free length is the home leg length (plus the constant-force support's
    offset for a design) plus ``free_length_extra_m`` (a base preload of that size then keeps
    the home pose as the equilibrium)."""
    if study.station is not None:
        return _design_station(study, free_length_extra_m)
    model, sail = station_model(study, base_dir, free_length_extra_m)
    pf = study.platform
    return Station(model, sail, study.sail.n_sails, pf.leg_length_min_m, pf.leg_length_max_m,
                   pf.leg_force_rating_N, pf.height_m)


def station_model(study: SimulateStudy, base_dir: Path | None = None,
                  free_length_extra_m: float = 0.0):
    """The StationModel of a simulate (or control) study built from its sail, aero, materials,
    platform and legs sections, with its sail. The legs' spring free length is the home leg
    length plus ``free_length_extra_m`` (a base preload of that size then keeps the home pose
    as the equilibrium)."""
    if study.station is not None:
        st = study_station(study, base_dir, free_length_extra_m)
        return st.model, st.sail
    s, pf, lg = study.sail, study.platform, study.legs
    with build.section("sail"):
        sail = sailmod.TorusSail(s.outer_diameter_m, s.inner_diameter_m, s.section_height_m,
                                 crest_position=s.crest_position)
    geom = build.platform_geometry(pf)
    aero_h = study.working_body.aero_centre_height_m or study.working_body.mast_length_m
    aero = build.aero_model(study.aero, sail.breakdown_angle_rad, sail.aspect_ratio, base_dir)
    area = s.n_sails * (sail.planform_area_m2 if aero.reference_area_kind == "planform"
                        else sail.frontal_area_m2)
    mass = mass_properties(study, sail, aero_h)
    with build.section("legs"):
        legs = [LegModel(stiffness_N_m=lg.stiffness_N_m, free_length_m=float(L) + free_length_extra_m,
                         damping_N_s_m=lg.damping_N_s_m, generator_efficiency=lg.generator_efficiency,
                         friction_N=lg.friction_N, length_min_m=pf.leg_length_min_m,
                         length_max_m=pf.leg_length_max_m, stop_stiffness_N_m=lg.stop_stiffness_N_m,
                         stop_width_m=2e-3) for L in geom.home_leg_lengths_m]
    sh = study.site.shear
    with build.section("station"):
        model = StationModel(
            geometry=geom, legs=legs, mass=mass, aero=aero, sail_area_m2=area,
            aero_centre_height_m=aero_h, windage_min=study.control.windage_min,
            fold_speed_m_s=study.control.fold_speed_m_s,
            shear_reference_height_m=sh.reference_height_m,
            shear_exponent=sh.exponent if sh.law == "power" else
            float(windmod.hellman_exponent_from_roughness(sh.reference_height_m, sh.roughness_m)),
            air_density_kg_m3=build.air_density_kg_m3(study.site))
    return model, sail


def wind_record(study: SimulateStudy, n_steps: int, hub_height_m: float,
                rotor_diameter_m: float | None = None) -> np.ndarray:
    """Wind speed at the reference height at the n + 1 step times (m/s); the gust's rotor
    diameter is ``rotor_diameter_m`` (m; default the study's sail outer diameter)."""
    w, dt = study.wind, study.simulation.step_s
    t = np.arange(n_steps + 1) * dt
    if w.kind == "steady":
        return np.full(t.shape, w.mean_m_s)
    if w.kind == "pulsating":
        return np.asarray(iec_wind.pulsating_wind(t, w.mean_m_s, w.amplitude_m_s, w.period_s))
    sigma = float(iec_wind.normal_turbulence_sigma1_iec61400_1(
        w.mean_m_s, iec_wind.turbulence_category_iref(w.turbulence_category)))
    if w.kind == "turbulent":
        length = float(iec_wind.kaimal_length_scale_m(hub_height_m, "u"))
        _, u = iec_wind.kaimal_time_series(t[-1] + dt, dt, w.mean_m_s, sigma, length, w.seed)
        return np.maximum(np.asarray(u)[: t.size], 0.0)
    cls = iec_wind.iec61400_2_class(study.site.iec_class)
    ve1 = float(iec_wind.extreme_wind_ve1_m_s(cls, hub_height_m, hub_height_m))
    tau = np.clip(t - w.gust_start_s, 0.0, None)
    return np.asarray(iec_wind.extreme_operating_gust(
        tau, w.mean_m_s, sigma, ve1,
        study.sail.outer_diameter_m if rotor_diameter_m is None else rotor_diameter_m,
        float(iec_wind.turbulence_scale_m(hub_height_m))), dtype=float)


def run_simulate(study: SimulateStudy, base_dir: Path | None = None, quiet: bool = False, **_):
    study = resolved_study(study, base_dir)
    station = study_station(study, base_dir)
    model = station.model
    sim_cfg = study.simulation
    n = int(round(sim_cfg.duration_s / sim_cfg.step_s))
    speed = wind_record(study, n, station.hub_height_m, float(station.sail.outer_diameter_m))
    preload = station.leg_preloads_m(study, float(np.mean(speed)))
    x0 = static_equilibrium(model, preload)
    alpha = math.radians(study.wind.direction_deg)
    bar = build.ProgressBar("simulated", sim_cfg.duration_s, "s", quiet)
    # streamed: the time series is kept every output_every steps, the figures at every step
    res = station.simulator(study).simulate_decimated(
        x0, sim_cfg.step_s, n, speed, alpha, preload, sim_cfg.method, every=sim_cfg.output_every,
        progress=lambda done, total: bar.update(sim_cfg.duration_s * done / total))
    bar.close()
    return simulation_outcome(study, station, res, speed)


def _extremes(res: SimulationResult | DecimatedRun) -> dict[str, float]:
    """Peak tilt (rad), shortest and longest leg (m), peak |leg force| (N) and peak |energy
    balance residual| (J) over every sample, of a full or a streamed run (equal figures)."""
    if isinstance(res, DecimatedRun):
        return {"tilt": res.tilt_max_rad, "L_min": res.leg_length_min_m,
                "L_max": res.leg_length_max_m, "f": res.leg_force_abs_max_N,
                "residual": res.energy_balance_residual_abs_max_J}
    return {"tilt": float(np.max(res.tilt_rad)), "L_min": float(res.leg_lengths_m.min()),
            "L_max": float(res.leg_lengths_m.max()), "f": float(np.abs(res.leg_forces_N).max()),
            "residual": float(np.max(np.abs(res.energy_balance_residual_J)))}


def simulation_outcome(study, station: Station, res: SimulationResult | DecimatedRun, speed):
    """The result of a run of ``station``: ``res`` is a full :class:`SimulationResult` or a
    streamed :class:`DecimatedRun` (simulate and control studies), which give the same
    figures."""
    model, sail, sim_cfg = station.model, station.sail, study.simulation
    t = res.time_s
    half = t >= 0.5 * t[-1]  # averages over the second half: start-up transient left out
    dur = t[half][-1] - t[half][0]

    def mean(work):
        return float((work[half][-1] - work[half][0]) / dur)

    p_aero, p_pto = mean(res.aero_work_J), mean(res.pto_work_J)
    p_el, p_fric = mean(res.electrical_work_J), mean(res.friction_work_J)
    v_mean = float(np.mean(speed[half]))
    rho = model.air_density_kg_m3
    ext = _extremes(res)
    residual = ext["residual"]
    scale = max(float(np.max(np.abs(res.aero_work_J))), 1.0)
    tilt_max = math.degrees(ext["tilt"])
    n_sails = station.n_sails
    areas = {"sail planform": n_sails * sail.planform_area_m2,
             "sail frontal": n_sails * sail.frontal_area_m2}
    cd_max = max(float(model.aero.coefficients(th)[1]) for th in np.linspace(0, 0.35, 36))
    drag = {"sail planform" if model.aero.reference_area_kind == "planform" else "sail frontal":
            cd_max}
    lines = []
    if v_mean > 0:
        lines = audit_power(f"mean electrical power, {study.wind.kind} {v_mean:.3g} m/s",
                            "sailopt consistent", max(p_el, 0.0), v_mean, rho, areas, drag)
        lines += audit_power(f"mean aerodynamic power, {study.wind.kind} {v_mean:.3g} m/s",
                             "sailopt consistent", max(p_aero, 0.0), v_mean, rho, areas, drag)
    cons = [
        constraint("peak tilt", tilt_max, None, sim_cfg.tilt_limit_deg, "deg"),
        constraint("shortest leg", ext["L_min"], station.leg_length_min_m, None, "m"),
        constraint("longest leg", ext["L_max"], None, station.leg_length_max_m, "m"),
        constraint("peak leg force", ext["f"], None, station.leg_force_rating_N, "N"),
        constraint("energy balance residual / aero work", residual / scale, None, 1e-4, "-"),
    ]
    failures = [c["name"] for c in cons if not c["satisfied"]]
    summary = audit_summary(lines)
    if summary["verdict"] != "pass":
        failures.append("physics audit")
    kpis = {"mean_aero_power_W": p_aero, "mean_pto_power_W": p_pto,
            "mean_electrical_power_W": p_el, "mean_friction_power_W": p_fric,
            "mean_wind_m_s": v_mean, "peak_tilt_deg": tilt_max,
            "mean_windage": float(np.mean(res.windage[half])),
            "drag_device_bound_W": float(drag_device_power_coefficient_max(cd_max) * 0.5 * rho
                                         * model.sail_area_m2 * v_mean**3),
            "energy_balance_residual_J": residual}
    design = {
        "working_body_mass": quantity(model.mass.mass_kg, "kg", "from geometry and materials"),
        "mass_centre_height": quantity(model.mass.com_height_m, "m", "above the upper centroid"),
        "inertia_about_mass_centre": quantity(np.diag(model.mass.inertia_com_kg_m2).tolist(),
                                              "kg m^2", "Ixx, Iyy, Izz"),
        "sail_reference_area": quantity(model.sail_area_m2, "m^2",
                                        f"{model.aero.reference_area_kind}, all sails"),
        "breakdown_angle": quantity(math.degrees(sail.breakdown_angle_rad), "deg"),
    }
    if station.control is not None:
        c = station.control
        design |= {
            "station_source": study.station.source or "station section",
            "tilt_pivot_height": quantity(c.pivot_height_m, "m",
                                          "rest tilt mode's pivot above the upper centroid"),
            "windage_rate_max": quantity(c.windage_rate_max_per_s or 0.0, "1/s",
                                         "windage actuator (0: none, the law acts at once)")}
    bundle = ResultBundle(result={
        "study": study.model_dump(mode="json"), "kind": study.kind, "design": design,
        "kpis": kpis, "constraints": cons, "audit": summary, "versions": versions(),
        "solver": {"status": "success", "method": sim_cfg.method, "steps": int(t.size - 1),
                   "step_s": sim_cfg.step_s},
        "status": "feasible" if not failures else "infeasible"})
    every = sim_cfg.output_every
    if isinstance(res, DecimatedRun):
        if res.every != every:
            raise ValueError(f"the run kept every {res.every}th sample, the study asks for "
                             f"every {every}th")
        table = res.samples
    else:
        table = res.every(every)  # the same rows as every row's list, sliced
    bundle.add_table("timeseries", seeds_leg_columns(table.csv_header(),
                                                     model.geometry.leg_names),
                     table.to_csv_rows())
    text = "\n".join([
        f"simulate study '{study.name}': {study.wind.kind} wind {v_mean:.3g} m/s, "
        f"{sim_cfg.duration_s:g} s",
        f"  mean power (second half): aero {p_aero:.4g} W, PTO {p_pto:.4g} W, electrical "
        f"{p_el:.4g} W, friction {p_fric:.4g} W",
        f"  peak tilt {tilt_max:.3g}°, mean windage {kpis['mean_windage']:.3g}, energy balance "
        f"residual {residual:.3g} J",
        *[f"  {'ok  ' if c['satisfied'] else 'FAIL'} {c['name']}: {c['value']:.4g} {c['unit']}"
          for c in cons],
        "  physics audit:", "    " + format_audit(lines).replace("\n", "\n    ")])
    return StudyOutcome(bundle, text, ok=not failures, failures=failures)


_PER_LEG_COLUMN = re.compile(r"^(preloads|leg_lengths|leg_rates|leg_forces)_([1-6])(_m_s|_m|_N)$")


def seeds_leg_columns(header: list[str], leg_names) -> list[str]:
    """The per-leg columns of a time series named by the platform's leg names (the seeds'
    numbering 3–8 by default, as in the sizing and design CSVs: ``leg_forces_3_N`` is leg 3),
    not by their position 1–6; every other column as it is."""
    names = [str(n) for n in leg_names]

    def renamed(col: str) -> str:
        m = _PER_LEG_COLUMN.match(col)
        return col if m is None else f"{m[1]}_{names[int(m[2]) - 1]}{m[3]}"

    return [renamed(c) for c in header]
