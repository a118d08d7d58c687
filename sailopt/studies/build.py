"""Turn validated config sections into physics objects. A physics constructor's ValueError becomes
a :class:`StudyInputError` that names the config section, so the user sees which field to fix."""

from __future__ import annotations

import math
from contextlib import contextmanager
from pathlib import Path

from ..config.site import SiteConfig
from ..config.station import AeroConfig, PlatformConfig, SailConfig
from ..errors import StudyInputError
from ..physics import aero, sail, wind
from ..physics.platform import PlatformGeometry


@contextmanager
def section(name: str):
    """Report a physics ValueError raised while building ``name`` as a study input error."""
    try:
        yield
    except StudyInputError:
        raise
    except ValueError as exc:
        raise StudyInputError(f"{name}: {exc}") from None


def air_density_kg_m3(site: SiteConfig) -> float:
    """The site's air density from whichever route the study chose (default ISA sea level)."""
    with section("site"):
        if site.air_density_kg_m3 is not None:
            return site.air_density_kg_m3
        if site.temperature_K is not None:
            return float(wind.air_density_ideal_gas(site.pressure_Pa, site.temperature_K))
        if site.altitude_m is not None:
            return float(wind.air_density_isa(max(site.altitude_m, 0.0)))
        return 1.225


def wind_at_height_m_s(site: SiteConfig, v_ref_m_s, z_m):
    """Site wind at height z (m) from the speed at the shear reference height (m/s)."""
    sh = site.shear
    if sh.law == "power":
        return wind.shear_power_law(v_ref_m_s, z_m, sh.reference_height_m, sh.exponent)
    return wind.shear_log_law(v_ref_m_s, z_m, sh.reference_height_m, sh.roughness_m)


def site_cdf(site: SiteConfig):
    """The site's cumulative wind-speed distribution F(v) (v in m/s at the reference height)."""
    w = site.wind
    if w.distribution == "rayleigh":
        return lambda v: wind.rayleigh_cdf(v, w.mean_m_s)
    return lambda v: wind.weibull_cdf(v, w.scale_m_s, w.shape)


def sail_proportions(cfg: SailConfig) -> sail.TorusSail:
    with section("sail"):
        if cfg.proportions == "custom":
            return sail.TorusSail(cfg.outer_diameter_m, cfg.inner_diameter_m,
                                  cfg.section_height_m, crest_position=cfg.crest_position)
        ref = sail.TUNNEL_MODELS[cfg.proportions]
        return sail.TorusSail(ref.outer_diameter_m, ref.inner_diameter_m, ref.section_height_m,
                              crest_position=cfg.crest_position)


def aero_model(cfg: AeroConfig, breakdown_angle_rad: float, aspect_ratio: float,
               base_dir: Path | None):
    """The study's coefficient model; ``ring_wing`` stalls at the profile's breakdown angle."""
    with section("aero"):
        if cfg.model == "seed_constant":
            return aero.SeedConstantAero(cfg.c_A, cfg.c_W)
        if cfg.model == "ring_wing":
            return aero.RingWingAero(aspect_ratio=aspect_ratio,
                                     zero_lift_drag_coefficient=cfg.zero_drag_coefficient,
                                     oswald_efficiency=cfg.oswald_efficiency,
                                     stall_angle_rad=breakdown_angle_rad)
        path = Path(cfg.polar_file)
        if not path.is_absolute() and base_dir is not None:
            path = base_dir / path
        return aero.PolarTable.from_csv(path)


def platform_geometry(cfg: PlatformConfig) -> PlatformGeometry:
    with section("platform"):
        legs = (cfg.legs if cfg.legs != "octahedral" else None)
        kwargs = {} if legs is None else {"legs": [tuple(p) for p in legs]}
        return PlatformGeometry.octahedral(cfg.a_m, cfg.b_m, cfg.height_m,
                                           home_yaw_rad=math.radians(cfg.home_yaw_deg), **kwargs)
