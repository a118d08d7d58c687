"""Study kinds. A study file's ``kind`` picks one of the classes registered in ``STUDY_KINDS``."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import Fraction, Length, Name, Positive, Strict
from .design import DesignStudyFields, ParetoConfig
from .simulate import ControllerConfig, SimulateStudyFields, SweepConfig
from .site import SiteConfig
from .station import AeroConfig, PlatformConfig, SailConfig, WorkingBodyConfig


class SizingTargets(Strict):
    """The seeds' sizing inputs (seed 000 eq. 1): rated power N, assumed efficiency η and the wind
    speeds v at which S = 2N/(ηρv³) is evaluated."""

    rated_power_W: Positive = 1000.0
    efficiency: Fraction = 0.5
    design_wind_speeds_m_s: Annotated[
        list[Annotated[float, Field(gt=0, le=60, allow_inf_nan=False)]],
        Field(min_length=1, max_length=20),
    ] = [2.5, 3.0]


class LoadCases(Strict):
    """Poses at which the platform is checked: the tilt limit β (deg) reached about the working
    body's mass centre, for ``n_wind_directions`` directions α evenly spread over 360° and
    ``n_tilts`` tilts from 0 to max(β, β_M)."""

    tilt_deg: Annotated[float, Field(gt=0, le=30, allow_inf_nan=False)] = 10.0
    n_wind_directions: Annotated[int, Field(ge=1, le=720)] = 36
    n_tilts: Annotated[int, Field(ge=1, le=50)] = 5
    fold_speed_m_s: Annotated[float, Field(gt=0, le=60, allow_inf_nan=False)] | None = 20.0
    """Also load the largest sizing (lowest design speed) unfolded at this speed, the highest
    operating wind before the sail folds (seed 001 §4: 20 m/s); null to skip."""


class StudyCommon(Strict):
    name: Name
    description: str = Field(default="", max_length=4000)


class SizingStudy(StudyCommon):
    """Sail sizing, breakdown angle, the platform at home and at the β-tilted poses for all wind
    directions, and the leg forces under the sail's loads."""

    kind: Literal["sizing"]
    site: SiteConfig = SiteConfig()
    sizing: SizingTargets = SizingTargets()
    sail: SailConfig = SailConfig()
    aero: AeroConfig = AeroConfig()
    working_body: WorkingBodyConfig = WorkingBodyConfig()
    platform: PlatformConfig = PlatformConfig()
    loads: LoadCases = LoadCases()


class SeedCase(Strict):
    """The seeds' stated data (seed 000 §3.1, seed 001 §3–4)."""

    rated_power_W: Positive = 1000.0
    efficiency: Fraction = 0.5
    wind_speed_m_s: Positive = 3.0
    min_wind_speed_m_s: Positive = 2.5
    mass_kg: Positive = 120.0
    mast_length_m: Length = 10.0
    claimed_swing_power_W: Positive = 1290.0
    claimed_omega_rad_s: Positive = 0.3
    claimed_breakdown_angle_deg: Positive = 10.0


class SeedAssumptions(Strict):
    """Data the papers need and do not give: each is a named ASSUMPTION of the reproduction.
    J_SX (kg·m²) about the axis through S normal to Q; L_s = O_1S (m); lever arms O_rO_c, O_rO_s
    (m) of lift and drag in eq. 4's moment row; c_A, c_W on S_P; the wind-pulsation period H (s)
    of seed 001 (T_1 = H/2); the stage-2 stroke h_C (m) and damping b (N·s/m) of seed 001 eq. 7;
    the number of impulse steps n of seed 001 eq. 6."""

    J_SX_kg_m2: Positive = 1000.0
    L_s_m: Length = 5.0
    lever_OrOc_m: Annotated[float, Field(ge=-100, le=100, allow_inf_nan=False)] = 0.0
    lever_OrOs_m: Annotated[float, Field(ge=-100, le=100, allow_inf_nan=False)] = 5.0
    c_A: Annotated[float, Field(ge=-5, le=5, allow_inf_nan=False)] = 1.5
    c_W: Annotated[float, Field(ge=0, le=5, allow_inf_nan=False)] = 1.24
    pulsation_period_s: Positive = 4.0
    stage2_stroke_m: Length = 0.3
    stage2_damping_N_s_m: Annotated[float, Field(ge=0, allow_inf_nan=False)] = 0.0
    stage1_steps: Annotated[int, Field(ge=2, le=100000)] = 200


class SeedReproductionStudy(StudyCommon):
    """Every seed figure or claim, sailopt's reproduction as printed, the consistent model's value
    for the same case and a verdict; plus the Fig. 4 maps printed and consistent."""

    kind: Literal["seed_reproduction"]
    site: SiteConfig = SiteConfig()
    case: SeedCase = SeedCase()
    assumptions: SeedAssumptions = SeedAssumptions()
    sail: SailConfig = SailConfig()
    platform: PlatformConfig = PlatformConfig()


class SimulateStudy(StudyCommon, SimulateStudyFields):
    """Time-domain simulation of one station with the consistent 3-D model."""

    kind: Literal["simulate"]


class ControlStudy(StudyCommon, SimulateStudyFields):
    """The closed loop: preload QP at the controller rate inside the 3-D simulation, plus a sweep
    of wind speeds from cut-in to folding."""

    kind: Literal["control"]
    controller: ControllerConfig = ControllerConfig()
    sweep: SweepConfig = SweepConfig()

    @model_validator(mode="after")
    def _control_period_whole_steps(self):
        step = self.simulation.step_s
        ratio = self.controller.period_s / step
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError(f"controller.period_s must be a whole number of simulation.step_s "
                             f"({step} s)")
        if self.sweep.wind_speeds_m_s and self.sweep.duration_s < 2 * step:
            raise ValueError("sweep.duration_s must be at least two simulation steps")
        return self


class DesignStudy(StudyCommon, DesignStudyFields):
    """The quasi-static design NLP (IPOPT) with its sensitivities and physics audit."""


class ParetoStudy(StudyCommon, DesignStudyFields):
    """ε-constraint Pareto front of the design NLP (AEP against the cost budget by default)."""

    kind: Literal["pareto"]  # type: ignore[assignment]
    pareto: ParetoConfig = ParetoConfig()


STUDY_KINDS: dict[str, type[StudyCommon]] = {
    "pareto": ParetoStudy,
    "design": DesignStudy,
    "control": ControlStudy,
    "simulate": SimulateStudy,
    "sizing": SizingStudy,
    "seed_reproduction": SeedReproductionStudy,
}
