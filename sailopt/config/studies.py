"""Study kinds. A study file's ``kind`` picks one of the classes registered in ``STUDY_KINDS``."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from .base import Fraction, Name, Positive, Strict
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


STUDY_KINDS: dict[str, type[StudyCommon]] = {
    "sizing": SizingStudy,
}
