"""Config of the ``simulate`` study: one station design, its materials, legs, control law and a
wind record, integrated in time with the consistent 3-D model."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_serializer, model_validator

from .base import Finite, Fraction, Length, NonNegative, Positive, Strict
from .design import AeroModelChoice, DesignModelConfig
from .site import SiteConfig
from .station import AeroConfig, PlatformConfig


class SimSailConfig(Strict):
    """The torus sail(s), all of one size and lumped at the aerodynamic centre (m)."""

    outer_diameter_m: Length = 6.0
    inner_diameter_m: Annotated[float, Field(ge=0, allow_inf_nan=False)] = 1.5
    section_height_m: Length = 0.84
    crest_position: Annotated[float, Field(gt=0, lt=1, allow_inf_nan=False)] = 0.3
    n_sails: Annotated[int, Field(ge=1, le=64)] = 1


class MaterialsConfig(Strict):
    """Masses from geometry: sail shell (areal density × wetted area, plus the inflation gas),
    a circular mast tube, the upper platform and any mass concentrated at the mast top."""

    sail_areal_density_kg_m2: Positive = 0.4
    sail_gas_density_kg_m3: NonNegative = 1.225
    mast_outer_diameter_m: Length = 0.16
    mast_wall_m: Length = 0.005
    mast_density_kg_m3: Positive = 2700.0
    platform_mass_kg: Positive = 40.0
    tip_mass_kg: NonNegative = 5.0


class SimWorkingBodyConfig(Strict):
    mast_length_m: Length = 10.0
    aero_centre_height_m: Length | None = None  # default: the mast top


class LegsConfig(Strict):
    """All six legs alike: spring k, PTO damping c, friction F_c, generator efficiency, end-stop
    stiffness beyond the platform's leg-length limits, constant preload l_c (m). The spring's free
    length is the home leg length."""

    stiffness_N_m: Positive = 4.0e4
    damping_N_s_m: NonNegative = 800.0
    friction_N: NonNegative = 10.0
    generator_efficiency: Fraction = 0.85
    stop_stiffness_N_m: NonNegative = 5.0e6
    preload_m: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)] = 0.0


class ControlConfig(Strict):
    """Windage law: ``in_phase`` opens the sail (u = 1) while it moves downwind and vents it to
    u_min on the return, smoothly over ``law_width_m_s``; ``constant`` holds ``constant_windage``.
    Above ``fold_speed_m_s`` the sail folds (seed 001 §4)."""

    windage_law: Literal["in_phase", "constant"] = "in_phase"
    windage_min: Annotated[float, Field(ge=0, lt=1, allow_inf_nan=False)] = 0.1
    constant_windage: Fraction = 1.0
    law_width_m_s: Positive = 0.05
    fold_speed_m_s: Positive = 20.0


class WindInputConfig(Strict):
    """Wind at the shear reference height. ``steady``: mean; ``pulsating``: mean + amplitude·
    sin(2πt/period) (the seeds' pulsating load); ``turbulent``: IEC Kaimal longitudinal record
    with σ from IEC 61400-1 category ``turbulence_category``, seeded; ``gust``: IEC extreme
    operating gust starting at ``gust_start_s``."""

    kind: Literal["steady", "pulsating", "turbulent", "gust"] = "steady"
    mean_m_s: Annotated[float, Field(ge=0, le=60, allow_inf_nan=False)] = 5.0
    direction_deg: Finite = 30.0
    amplitude_m_s: NonNegative = 1.0
    period_s: Positive = 4.0
    turbulence_category: Literal["A+", "A", "B", "C"] = "B"
    seed: Annotated[int, Field(ge=0, le=2**32 - 1)] = 0
    gust_start_s: NonNegative = 5.0

    @model_validator(mode="after")
    def _pulsation_below_mean(self):
        if self.kind == "pulsating" and self.amplitude_m_s > self.mean_m_s:
            raise ValueError("amplitude_m_s must not exceed mean_m_s (the wind cannot reverse)")
        return self


MAX_STEPS = 2_000_000
"""Most integration steps of one run (duration_s / step_s)."""
MAX_STORED_INTERVALS = 200_000
"""Most output intervals of a run's stored time series: it keeps steps // output_every + 1 rows
(at most 200,001; the largest allowed run, 2,000,000 steps, keeps every 10th step or fewer)."""


class SimulationConfig(Strict):
    """Run length ``duration_s`` (s, at most 7200) in steps of ``step_s`` (s), at most
    2,000,000 steps; ``output_every``: the stored time series keeps every n-th step, at most
    200,001 rows (the run's figures use every step)."""

    duration_s: Annotated[float, Field(gt=0, le=7200, allow_inf_nan=False)] = 60.0
    step_s: Annotated[float, Field(gt=0, le=0.1, allow_inf_nan=False)] = 0.005
    method: Literal["rk4", "cvodes"] = "rk4"
    output_every: Annotated[int, Field(ge=1, le=10000)] = 10
    tilt_limit_deg: Annotated[float, Field(gt=0, le=30, allow_inf_nan=False)] = 10.5

    @model_validator(mode="after")
    def _steps_bounded(self):
        if self.duration_s / self.step_s > MAX_STEPS:
            raise ValueError("duration_s / step_s must be at most 2,000,000 steps")
        if self.duration_s < 2 * self.step_s:
            raise ValueError("duration_s must be at least two steps (2·step_s)")
        steps = int(round(self.duration_s / self.step_s))
        if steps // self.output_every > MAX_STORED_INTERVALS:
            least = -(-steps // MAX_STORED_INTERVALS)
            raise ValueError(f"output_every {self.output_every} would store "
                             f"{steps // self.output_every + 1:,} rows of the {steps:,}-step "
                             f"time series; at most {MAX_STORED_INTERVALS + 1:,} are stored: "
                             f"give output_every >= {least}")
        return self


class StationDesignValues(Strict):
    """The design values of a station (:class:`sailopt.physics.station.Design`, SI): torus
    outer/inner diameter and section height (m), mast length (m), the octahedral platform's
    upper and lower sides and home height (m), every leg's spring stiffness (N/m) and PTO damping
    (N·s/m), the legs' design force and static force envelope (N), the largest tilt leg rate
    (m/rad), the cylinder's closed and open lengths (m, optional), the number of sails."""

    outer_diameter_m: Length
    inner_diameter_m: Annotated[float, Field(ge=0, le=1000, allow_inf_nan=False)]
    section_height_m: Length
    mast_length_m: Length
    upper_side_m: Length
    lower_side_m: Length
    platform_height_m: Length
    stiffness_N_m: Positive
    damping_N_s_m: NonNegative
    leg_force_design_N: Positive
    leg_force_static_N: NonNegative
    leg_rate_max_m_rad: NonNegative
    leg_length_closed_m: Length | None = None
    leg_length_open_m: Length | None = None
    n_sails: Annotated[int, Field(ge=1, le=64)] = 1

    @model_validator(mode="after")
    def _torus(self):
        if self.inner_diameter_m >= self.outer_diameter_m:
            raise ValueError("inner_diameter_m must be below outer_diameter_m")
        return self


BinList = Annotated[list[Annotated[float, Field(ge=-10, le=60, allow_inf_nan=False)]],
                    Field(min_length=1, max_length=200)]


class StationScheduleConfig(Strict):
    """The design's control per wind bin: the bins (m/s at the shear reference height,
    increasing), the windage law's upper value u_j (-) and the tilt-centring preload s_j (m) of
    each bin, spread over the legs as l_c,i = s_j g_i(α)/|g| (the tilt leg rates about the rest
    tilt mode's pivot in the wind plane of α: per leg, as in the design); both are interpolated
    linearly in the wind speed and held beyond the bins. The windage follows the design's
    phase-locked law (:func:`sailopt.physics.tilt.phase_locked_windage`, locked at
    ``swing_frequency_rad_s``, guarded at ``guard_amplitude_rad``, ceiling u_j), the law both
    design models (quasi-static cycle and periodic orbit) are solved with."""

    wind_speeds_m_s: BinList
    windage_max: Annotated[list[Annotated[float, Field(gt=0, le=1 + 1e-6, allow_inf_nan=False)]],
                           Field(min_length=1, max_length=200)]
    """u_j in (0, 1] (an optimiser's bound tolerance, 1e-6, is let through)."""
    preload_m: Annotated[list[Annotated[float, Field(ge=-1, le=1, allow_inf_nan=False)]],
                         Field(min_length=1, max_length=200)]
    swing_frequency_rad_s: Positive
    """ω (rad/s) at which the design's phase-locked windage law estimates the swing's phase."""
    guard_amplitude_rad: Positive
    """A_g (rad): the law's tilt guard vents the sail above this estimated amplitude."""

    @model_validator(mode="after")
    def _per_bin(self):
        v = self.wind_speeds_m_s
        if any(x <= 0 for x in v):
            raise ValueError("wind_speeds_m_s must be > 0 m/s")
        if any(b <= a for a, b in zip(v, v[1:], strict=False)):
            raise ValueError("wind_speeds_m_s must increase")
        for name in ("windage_max", "preload_m"):
            if len(getattr(self, name)) != len(v):
                raise ValueError(f"{name} needs one value per wind bin ({len(v)})")
        return self


class DesignStationConfig(Strict):
    """The station of a design (issue 15, item 1): everything a design result holds that a
    simulation needs, in place of ``sail``, ``aero``, ``working_body``, ``materials``,
    ``platform`` and ``legs``.

    Either ``from_design`` — a design or Pareto result folder (relative to the study file's
    folder), with ``point`` the index of a Pareto point (default: the chosen design) — or the
    station itself: ``design`` (:class:`StationDesignValues`), ``model`` (the design study's
    model constants: ring-wing aerodynamics, sail areal mass, the mast's mass per metre,
    platform mass, vented windage u_min, generator efficiency, friction per leg), ``schedule``
    (per-bin windage and preload), ``windage_rate_max_per_s`` (the windage actuator's rate
    limit, 1/s; null: no actuator) with its ``actuator_time_constant_s`` (s), and
    ``leg_force_rating_N`` (N; default the design force). The weight is carried by a
    constant-force support per leg (the design models' assumption). ``sailopt run`` reads
    ``from_design`` strictly (the certificate's readers) and stores the station it read, with
    ``source`` naming it, so that the result re-runs without the design folder."""

    from_design: str | None = Field(default=None, min_length=1, max_length=4096)
    point: Annotated[int, Field(ge=0, le=10000)] | None = None
    source: str = Field(default="", max_length=400)
    design: StationDesignValues | None = None
    model: DesignModelConfig = DesignModelConfig()
    aerodynamics: AeroModelChoice = AeroModelChoice()
    """The sail's aerodynamic model (the design study's ``aerodynamics.model`` and
    ``stall_model``)."""
    schedule: StationScheduleConfig | None = None
    windage_rate_max_per_s: Positive | None = None
    actuator_time_constant_s: Annotated[float, Field(gt=0, le=10, allow_inf_nan=False)] = 0.05
    leg_force_rating_N: Positive | None = None

    @model_validator(mode="after")
    def _one_source(self):
        given = [n for n in ("design", "schedule", "windage_rate_max_per_s",
                             "leg_force_rating_N") if getattr(self, n) is not None]
        if self.model != DesignModelConfig():
            given.append("model")
        if self.aerodynamics != AeroModelChoice():
            given.append("aerodynamics")
        if self.from_design is not None:
            if given:
                raise ValueError(f"from_design reads the whole station: leave out {given[0]}")
            return self
        if self.point is not None:
            raise ValueError("point is a Pareto point of from_design: give from_design")
        missing = [n for n in ("design", "schedule") if getattr(self, n) is None]
        if missing:
            raise ValueError(f"give from_design or the station's {missing[0]}")
        return self


STATION_REPLACES = ("sail", "aero", "working_body", "materials", "platform", "legs")
"""The sections a ``station`` replaces: they must be left at their defaults."""


class SimulateStudyFields(Strict):
    """The sections of a simulate (and control) study; ``station`` (optional) is a design's
    station (:class:`DesignStationConfig`) in place of the sections in :data:`STATION_REPLACES`,
    with the design's windage law (the in-phase law with its per-bin upper value) and preload."""

    station: DesignStationConfig | None = None
    site: SiteConfig = SiteConfig()
    sail: SimSailConfig = SimSailConfig()
    aero: AeroConfig = AeroConfig()
    working_body: SimWorkingBodyConfig = SimWorkingBodyConfig()
    materials: MaterialsConfig = MaterialsConfig()
    platform: PlatformConfig = PlatformConfig()
    legs: LegsConfig = LegsConfig()
    control: ControlConfig = ControlConfig()
    wind: WindInputConfig = WindInputConfig()
    simulation: SimulationConfig = SimulationConfig()

    @model_serializer(mode="wrap")
    def _without_absent_station(self, handler):
        """A study without a station dumps as before the field existed (results stay equal)."""
        data = handler(self)
        if self.station is None and isinstance(data, dict):
            data.pop("station", None)
        return data

    @model_validator(mode="after")
    def _station_replaces(self):
        if self.station is None:
            return self
        for name in STATION_REPLACES:
            if getattr(self, name) != type(self).model_fields[name].default:
                raise ValueError(f"station replaces {name}: leave {name} out (the station "
                                 "carries it)")
        c = self.control
        if c.windage_law != "in_phase":
            raise ValueError("control.windage_law: a design station runs the design's in-phase "
                             "law; leave windage_law out")
        if c.windage_min != ControlConfig().windage_min:
            raise ValueError("control.windage_min: a design station's vented windage is its "
                             "model.vented_windage; leave windage_min out")
        ctl = getattr(self, "controller", None)  # a control study's
        if ctl is not None:
            for name in ("rated_speed_m_s", "schedule_wind_speeds_m_s", "schedule_preloads_m"):
                if getattr(ctl, name) != ControllerConfig.model_fields[name].default:
                    raise ValueError(f"controller.{name}: a design station's windage and "
                                     f"preload schedule are the design's; leave {name} out")
        return self


class ControllerConfig(Strict):
    """The preload controller (issue: control layer). ``period_s``: control period (100 Hz by
    default); ``base_preload_m``: the schedule's mid-stroke preload l_sched (the legs' free length
    is lengthened by it so that the home pose stays the equilibrium); ``preload_max_m``: preload
    stroke l_max; ``rate_max_m_s``: actuator rate limit; ``soft_tilt_deg``, ``guard_stiffness_Nm_rad``,
    ``guard_damping_Nm_s_rad``: the tilt guard; ``hold_heave``: also keep the legs' vertical force
    at its scheduled value (5 equalities instead of 4); ``rated_speed_m_s``: windage schedule
    u_max = min(1, (V_r/V)²) above it (null: always 1). The preload schedule l_sched(V) by wind
    bins: ``schedule_wind_speeds_m_s`` / ``schedule_preloads_m`` (linear between bins, held beyond
    them); empty: ``base_preload_m`` at every speed."""

    period_s: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)] = 0.01
    base_preload_m: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)] = 0.15
    preload_max_m: Annotated[float, Field(gt=0, le=2, allow_inf_nan=False)] = 0.3
    rate_max_m_s: Positive = 0.5
    soft_tilt_deg: Annotated[float, Field(gt=0, le=30, allow_inf_nan=False)] = 6.0
    guard_stiffness_Nm_rad: Positive = 2.0e5
    guard_damping_Nm_s_rad: NonNegative = 2.0e4
    hold_heave: bool = True
    rated_speed_m_s: Positive | None = 8.0
    max_infeasible_fraction: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)] = 0.01
    """Largest share of control steps whose QP may return a least-violation (or refused) answer."""
    schedule_wind_speeds_m_s: Annotated[
        list[Annotated[float, Field(ge=0, le=60, allow_inf_nan=False)]], Field(max_length=60)
    ] = []
    schedule_preloads_m: Annotated[
        list[Annotated[float, Field(ge=0, le=2, allow_inf_nan=False)]], Field(max_length=60)
    ] = []

    @model_validator(mode="after")
    def _base_within_stroke(self):
        if self.base_preload_m > self.preload_max_m:
            raise ValueError("base_preload_m must not exceed preload_max_m")
        v, lp = self.schedule_wind_speeds_m_s, self.schedule_preloads_m
        if len(v) != len(lp):
            raise ValueError("schedule_wind_speeds_m_s and schedule_preloads_m need equal lengths")
        if any(b <= a for a, b in zip(v, v[1:], strict=False)):
            raise ValueError("schedule_wind_speeds_m_s must increase")
        if any(x > self.preload_max_m for x in lp):
            raise ValueError("schedule_preloads_m must not exceed preload_max_m")
        return self


class SweepConfig(Strict):
    """Wind speeds (m/s, at the reference height) at which the closed loop is also run with the
    study's wind kind, to show the oscillation sustained from cut-in up to folding; a run counts as
    oscillating when the peak-to-peak tilt in the wind plane over its second half is at least
    ``min_tilt_swing_deg``."""

    wind_speeds_m_s: Annotated[list[Annotated[float, Field(gt=0, le=60, allow_inf_nan=False)]],
                               Field(max_length=30)] = [3.0, 5.0, 8.0, 12.0, 16.0, 20.0]
    duration_s: Annotated[float, Field(gt=0, le=3600, allow_inf_nan=False)] = 20.0
    min_tilt_swing_deg: NonNegative = 0.25
