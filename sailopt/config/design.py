"""Fields of the ``design`` study kind: bounds and start of every design variable, wind bins,
objective, limits and the model's constants (the class itself is built in config/studies.py)."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, model_validator

from ..physics.aero_scenarios import NOMINAL_SCENARIO, SCENARIO_NAMES
from .base import Fraction, Length, NonNegative, Positive, Strict
from .site import SiteConfig

Bound = Annotated[list[Annotated[float, Field(ge=0, allow_inf_nan=False)]],
                  Field(min_length=2, max_length=2)]


class DesignBounds(Strict):
    """[lower, upper] of every decision variable (SI: m, N/m, N·s/m, N, m/rad, rad, -)."""

    outer_diameter_m: Bound = [2.0, 8.0]
    inner_diameter_m: Bound = [0.3, 2.5]
    section_height_m: Bound = [0.3, 1.0]
    mast_length_m: Bound = [4.0, 12.0]
    upper_side_m: Bound = [0.6, 2.0]
    lower_side_m: Bound = [1.0, 3.0]
    platform_height_m: Bound = [0.5, 2.0]
    stiffness_N_m: Bound = [1.0e3, 1.0e6]
    damping_N_s_m: Bound = [1.0, 1.0e5]
    leg_force_static_N: Bound = [0.0, 1.0e6]
    leg_rate_max_m_rad: Bound = [0.0, 20.0]
    windage: Bound = [0.1, 1.0]
    preload_m: Bound = [0.0, 0.3]

    @model_validator(mode="after")
    def _ordered(self):
        for name in type(self).model_fields:
            lo, hi = getattr(self, name)
            if lo > hi:
                raise ValueError(f"{name}: lower {lo} exceeds upper {hi}")
        if self.windage[1] > 1.0:
            raise ValueError(f"windage: upper {self.windage[1]} exceeds 1")
        return self


class DesignStart(Strict):
    """Initial guess of the design variables (SI); bin variables start from the model."""

    outer_diameter_m: Length = 5.0
    inner_diameter_m: Length = 1.26
    section_height_m: Length = 0.7
    mast_length_m: Length = 10.0
    upper_side_m: Length = 1.2
    lower_side_m: Length = 2.0
    platform_height_m: Length = 1.0
    stiffness_N_m: Positive = 2.0e4
    damping_N_s_m: Positive = 500.0
    leg_force_design_N: Positive = 1.0e5
    leg_force_static_N: Positive = 1.0e4
    leg_rate_max_m_rad: Positive = 2.0

    @model_validator(mode="after")
    def _a_torus(self):
        # the torus model (sail area, aspect ratio, breakdown angle) needs d < D
        if self.inner_diameter_m >= self.outer_diameter_m:
            raise ValueError(f"inner_diameter_m ({self.inner_diameter_m:g} m) must be below "
                             f"outer_diameter_m ({self.outer_diameter_m:g} m)")
        return self


class DesignLimits(Strict):
    """Limits: leg length window (m), the cylinder's dead length (m), leg force rating (N),
    spring stroke (m), condition number, cost budget (cost units), minimum AEP (J), moving mass
    (kg), tilt limit β (deg), the IEC 61400-2 load safety factor on the survival load, the
    windage actuator's rate (1/s);
    ``sampling_margin_m`` (m) tightens the leg-length window inside the NLP, which samples only
    ``n_wind_directions`` directions, so the limits also hold between the samples."""

    leg_length_min_m: Length = 0.5
    leg_length_max_m: Length = 3.0
    cylinder_dead_length_m: Length = 0.2
    """Closed length of a leg cylinder that gives no stroke (end fittings, seals, generator
    housing): a cylinder retracted to L_c extends to at most 2 L_c − this (m)."""
    leg_force_rating_N: Positive = 2.0e5
    spring_stroke_m: Length = 0.3
    condition_number_max: Annotated[float, Field(gt=1, allow_inf_nan=False)] = 100.0
    cost_budget: Positive = 5000.0
    aep_min_J: NonNegative = 0.0
    mass_max_kg: Positive = 1000.0
    tilt_deg: Annotated[float, Field(gt=0, le=30, allow_inf_nan=False)] = 10.0
    load_safety_factor: Annotated[float, Field(ge=1, le=5, allow_inf_nan=False)] = 1.35
    sampling_margin_m: Annotated[float, Field(ge=0, le=0.5, allow_inf_nan=False)] = 0.01
    windage_rate_max_per_s: Positive = 0.5
    """Fastest windage change of the inflate/vent actuator (windage fraction per s)."""
    rest_tilt_frequency_min_rad_s: Positive = 0.5
    """Lowest admissible natural frequency of the station's lowest tilt mode at rest (rad/s):
    the 6-DOF stiffness (legs, their geometric terms, gravity) must exceed the tilt inertia
    times its square, a margin against tipping over (ASSUMPTION: 0.5 rad/s, a 12.6 s period)."""

    @model_validator(mode="after")
    def _window(self):
        if self.leg_length_min_m >= self.leg_length_max_m:
            raise ValueError("leg_length_min_m must be below leg_length_max_m")
        return self


class WindBins(Strict):
    """IEC 61400-12-1 bins: centres from ``first_m_s`` to ``last_m_s`` every ``width_m_s``, at
    the shear reference height; the last bin is also the wind of the quasi-static pose loads."""

    first_m_s: Positive = 1.0
    last_m_s: Annotated[float, Field(gt=0, le=40, allow_inf_nan=False)] = 12.0
    width_m_s: Positive = 0.5

    @model_validator(mode="after")
    def _count(self):
        n = (self.last_m_s - self.first_m_s) / self.width_m_s
        if n < 1 or n > 200 or abs(n - round(n)) > 1e-9:
            raise ValueError("last_m_s - first_m_s must be 1 to 200 whole bin widths")
        return self

    def speeds(self) -> tuple[float, ...]:
        n = round((self.last_m_s - self.first_m_s) / self.width_m_s)
        return tuple(self.first_m_s + self.width_m_s * i for i in range(n + 1))


class DesignModelConfig(Strict):
    """Model constants (ModelConstants of problems/design_model.py)."""

    crest_position: Annotated[float, Field(gt=0, lt=1, allow_inf_nan=False)] = 0.3
    zero_drag_coefficient: NonNegative = 0.05
    """C_D0 (-) of ``aerodynamics.model: ring_wing`` only (the fitted model's is fitted)."""
    oswald_efficiency: Fraction = 0.8
    """e (-) of ``aerodynamics.model: ring_wing`` only (the fitted model's is fitted)."""
    sail_areal_mass_kg_m2: Positive = 1.5
    mast_linear_mass_kg_m: Positive = 8.0
    platform_mass_kg: Positive = 40.0
    vented_windage: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)] = 0.1
    generator_efficiency: Fraction = 0.9
    friction_N: NonNegative = 5.0
    folded_area_fraction: Fraction = 0.1
    folded_drag_coefficient: Positive = 1.2
    cost_per_area_m2: NonNegative = 20.0
    cost_per_mass_kg: NonNegative = 5.0
    cost_per_leg_kJ: NonNegative = 1.0
    verification_margin: Annotated[float, Field(ge=0, lt=0.5, allow_inf_nan=False)] = 0.05
    """m (-): the design's amplitude and apparent incidence stay within (1 − m) of the tilt
    limit and the stall angle, so that the 3-D model's small differences keep them inside."""
    stability_margin: Annotated[float, Field(ge=0, lt=1, allow_inf_nan=False)] = 0.5
    """μ (-): between ``amplitude_probe`` × the amplitude and the amplitude the cycle's energy
    deficit grows by at least μ of the PTO's own growth (the cycle is stable to amplitude
    perturbations and insensitive to small model errors)."""
    stall_onset_widths: Annotated[float, Field(ge=0, le=10, allow_inf_nan=False)] = 1.0
    """n (-): the apparent incidence stays n stall widths below the stall angle (the stall
    blend's onset), where the cycle is insensitive to small model errors."""
    amplitude_probe: Annotated[float, Field(gt=0, lt=1, allow_inf_nan=False)] = 0.95
    """ρ (-): the lower amplitude ratio of the stability margin's secant."""


class AeroModelChoice(Strict):
    """The sail's aerodynamic model, the same in the design model, the certificate and the 3-D
    verification: ``model`` "fitted" (:class:`~sailopt.physics.aero.FittedRingWingAero`, fitted
    to published disc- and ring-wing measurements, ``docs/aero_fit.md``) or "ring_wing" (the
    seeds' placeholder ring-wing model of the results before issue 19: stall at β_M, the
    constants ``model.zero_drag_coefficient`` and ``model.oswald_efficiency``); ``stall_model``
    "data" (the fitted model's stall onset beyond the data, 45°) or "seed" (the seeds' geometric
    flow-breakdown angle β_M = atan(h/(2(r + s))), seed 001 §3; the ring_wing model's only
    one)."""

    model: Literal["fitted", "ring_wing"] = "fitted"
    stall_model: Literal["data", "seed"] = "data"

    @model_validator(mode="after")
    def _ring_wing_stalls_at_beta_m(self):
        if self.model == "ring_wing" and self.stall_model != "seed":
            raise ValueError("stall_model: the ring_wing model stalls at the seeds' β_M: give "
                             "stall_model: seed (the 'data' stall model is the fitted model's)")
        return self


class DesignAeroConfig(AeroModelChoice):
    """The sail's aerodynamics of a design study (:class:`AeroModelChoice`) and its named
    scenarios (:mod:`sailopt.physics.aero_scenarios`: the spread between the data sets and the
    disc-wing fit's confidence band; fitted model only). ``scenarios``: the scenarios every
    result reports its AEP under (the design's hardware fixed, each scenario's schedule
    re-optimised); null: all of them with the fitted model, none with ring_wing; it must hold
    ``disc_wing``, the fitted model's nominal constants, which the design's own schedule and
    the 3-D verification use. ``objective``: "nominal" optimises the design for the nominal
    constants; "expected" for the mean AEP over ``scenarios`` (equally likely) and
    "worst_case" for the least (smooth minima of width ``worst_case_smoothing_J``), in one
    NLP with a copy of each bin's cycle per scenario and the hardware shared (quasi-static
    power model only)."""

    scenarios: Annotated[list[Literal[SCENARIO_NAMES]], Field(min_length=1, max_length=8)] \
        | None = None
    objective: Literal["nominal", "expected", "worst_case"] = "nominal"
    worst_case_smoothing_J: Annotated[float, Field(gt=0, le=1e9, allow_inf_nan=False)] = 1e4
    """τ (J) of the smooth minima of the worst-case objective (a chain of
    min(a, b) − τ ln(1 + e^{−|a − b|/τ})): at most (n − 1) τ ln 2 below the least scenario AEP
    (1e4 J = 2.8e-3 kWh)."""

    @model_validator(mode="after")
    def _scenarios(self):
        if self.model == "ring_wing":
            if self.scenarios:
                raise ValueError("scenarios: the named scenarios are sets of the fitted model's "
                                 "constants: give model: fitted, or leave scenarios out")
            if self.objective != "nominal":
                raise ValueError(f"objective: {self.objective} optimises over the fitted "
                                 "model's scenarios: give model: fitted")
            return self
        if self.scenarios is not None:
            if len(set(self.scenarios)) != len(self.scenarios):
                raise ValueError("scenarios: each scenario at most once")
            if NOMINAL_SCENARIO not in self.scenarios:
                raise ValueError(f"scenarios must include {NOMINAL_SCENARIO!r}, the nominal "
                                 "constants the design's schedule and its 3-D verification use")
        return self

    def scenario_names(self) -> tuple[str, ...]:
        """The scenarios reported (the nominal one first), as the study gives them."""
        if self.model == "ring_wing":
            return ()
        names = SCENARIO_NAMES if self.scenarios is None else tuple(self.scenarios)
        return (NOMINAL_SCENARIO, *(n for n in names if n != NOMINAL_SCENARIO))


class PeriodicModelConfig(Strict):
    """Collocation of the ``periodic`` power model: ``n_intervals`` per cycle, polynomial
    ``degree`` (Radau IIA), the free period's bounds (s), a bound on the tilt rate (rad/s) and
    ``node_margin``: the fraction by which the tilt, spring and leg-force limits are tightened
    at the collocation nodes, so that they also hold between them (``sailopt check`` samples
    the re-simulated orbit densely); ``floquet_radius_max``: every orbit a stable cycle."""

    n_intervals: Annotated[int, Field(ge=4, le=200)] = 16
    degree: Annotated[int, Field(ge=1, le=6)] = 3
    period_min_s: Positive = 1.0
    period_max_s: Positive = 12.0
    tilt_rate_max_rad_s: Positive = 20.0
    node_margin: Annotated[float, Field(ge=0, le=0.2, allow_inf_nan=False)] = 0.01
    floquet_radius_max: Annotated[float, Field(gt=0, lt=1, allow_inf_nan=False)] = 0.97
    """Bound on the nontrivial Floquet multiplier of every orbit of the controlled station in
    the NLP (Liouville's formula on the collocated orbit: the other multiplier is 1); below the
    certificate's 1 − 1e-3 by a margin for the discretisation error."""

    @model_validator(mode="before")
    @classmethod
    def _moved(cls, data):
        if isinstance(data, dict) and "n_starts" in data:
            raise ValueError("n_starts moved out of periodic: set the study's top-level n_starts "
                             "(1 to 8 perturbed starts), which now applies to both power models")
        return data

    @model_validator(mode="after")
    def _period(self):
        if self.period_min_s > self.period_max_s:
            raise ValueError("period_min_s must not exceed period_max_s")
        return self


class DesignStudyFields(Strict):
    """Quasi-static design NLP: maximise AEP (or minimise the cost proxy or the peak leg force)
    over sail, mast, platform, springs, PTO and the per-bin schedule."""

    kind: Literal["design"]
    site: SiteConfig = SiteConfig()
    objective: Literal["aep", "cost", "peak_leg_force"] = "aep"
    n_sails: Annotated[list[Annotated[int, Field(ge=1, le=8)]],
                       Field(min_length=1, max_length=8)] = [1]
    n_wind_directions: Annotated[int, Field(ge=3, le=36)] = 6
    max_iterations: Annotated[int, Field(ge=1, le=100000)] = 1000
    """IPOPT's iteration limit; a solve stopped there is reported as not converged."""
    power_model: Literal["quasi_static", "periodic"] = "quasi_static"
    """"quasi_static": the seeds' energy-balance cycle; "periodic": each bin's orbit of the
    tilt dynamics by collocation, started from the quasi-static optimum."""
    periodic: PeriodicModelConfig = PeriodicModelConfig()
    verification: Literal["full", "steady", "none"] = "full"
    """The design's run in the consistent 3-D model after the solve (a Pareto study's chosen
    design): "full" a settled steady run per bin and the IEC NTM and EOG runs; "steady" the
    steady runs only; "none" not run — the result then says it is not verified in 3-D and
    ``sailopt check`` fails it. A design holds only where it holds in 3-D."""
    n_starts: Annotated[int, Field(ge=1, le=64)] = 1
    """Start designs per NLP: the study's start and ``n_starts − 1`` others drawn as
    ``start_sampling`` says (at most 8 perturbed ones, 64 space-filling ones). From each the
    whole solve runs (quasi-static: the NLP with its relaxed-rating fallback; periodic: the
    homotopy); the best converged optimum is kept and every start's end reported with its basin
    (the NLPs are non-convex: their optima are local). In a ``pareto`` study it applies to the
    cold solves (the chain's first point, failed warm ones)."""
    start_sampling: Literal["perturbed", "space_filling"] = "perturbed"
    """How the extra starts are drawn: "perturbed" every value of ``start`` scaled by a factor
    in [0.9, 1.1]; "space_filling" a scrambled Sobol sample over the whole ``bounds`` box of
    the design values (uniform in log for forces, stiffness, damping), each drawn a torus
    (d ≤ 0.8 D, h ≤ 0.9 of the radial chord), and of each bin's start amplitude (0.1 to 0.9 of
    the admissible one) and windage (quasi-static model). Both use ``start_seed``: the same
    starts on every run and machine. A ``pareto`` study uses "perturbed"."""
    start_seed: Annotated[int, Field(ge=0, le=2**32 - 1)] = 20261213
    """Seed of the extra starts' draw (``start_sampling``)."""
    bins: WindBins = WindBins()
    bounds: DesignBounds = DesignBounds()
    start: DesignStart = DesignStart()
    limits: DesignLimits = DesignLimits()
    model: DesignModelConfig = DesignModelConfig()
    aerodynamics: DesignAeroConfig = DesignAeroConfig()
    """The sail's aerodynamic model (default: fitted to measurements, data stall model), its
    named scenarios and whether the design is optimised for the nominal, expected or
    worst-case AEP over them."""

    @model_validator(mode="after")
    def _aero(self):
        aero = self.aerodynamics
        if aero.objective != "nominal" and self.power_model == "periodic":
            raise ValueError(f"aerodynamics.objective: {aero.objective} needs a copy of every "
                             "bin's cycle per scenario, which the periodic power model cannot "
                             "solve in a study's time: use power_model: quasi_static or "
                             "objective: nominal")
        return self

    @model_validator(mode="after")
    def _sampling(self):
        if self.start_sampling == "perturbed" and self.n_starts > 8:
            raise ValueError(f"n_starts ({self.n_starts}): at most 8 perturbed starts; "
                             "start_sampling: space_filling allows up to 64")
        if self.start_sampling != "perturbed" and self.kind != "design":
            raise ValueError(f"start_sampling: {self.start_sampling} applies to design studies; "
                             f"a {self.kind} study's cold solves use perturbed starts")
        return self

    @model_validator(mode="after")
    def _starts_are_tori(self):
        # the extra starts scale every value by a factor in [0.9, 1.1]: d·1.1 < D·0.9 keeps
        # every one of them a torus (space-filling starts are drawn tori)
        s = self.start
        if (self.n_starts > 1 and self.start_sampling == "perturbed"
                and s.inner_diameter_m * 1.1 >= s.outer_diameter_m * 0.9):
            raise ValueError(
                f"start.inner_diameter_m ({s.inner_diameter_m:g} m) must be below 0.818 × "
                f"start.outer_diameter_m ({s.outer_diameter_m:g} m) when n_starts > 1: the "
                "extra starts scale each value by up to ±10 %")
        return self

    @property
    def tilt_rad(self) -> float:
        return math.radians(self.limits.tilt_deg)


class ParetoConfig(Strict):
    """ε-constraint sweep: maximise AEP with ``limit`` (a limit of ``limits``) set to each of
    ``n_points`` values evenly spread from ``from_value`` to ``to_value`` (in that limit's unit);
    each point warm-started from its neighbour unless ``warm_start`` is false."""

    limit: Literal["cost_budget", "mass_max_kg"] = "cost_budget"
    from_value: Positive = 1500.0
    to_value: Positive = 8000.0
    n_points: Annotated[int, Field(ge=2, le=200)] = 16
    warm_start: bool = True

    def values(self) -> list[float]:
        step = (self.to_value - self.from_value) / (self.n_points - 1)
        return [self.from_value + i * step for i in range(self.n_points)]
