"""Turn validated config sections into physics objects. A physics constructor's ValueError becomes
a :class:`StudyInputError` that names the config section, so the user sees which field to fix."""

from __future__ import annotations

import math
import sys
import time
from contextlib import contextmanager
from pathlib import Path

from ..config.polar import PolarFileProblem, load_polar, polar_input_error
from ..config.site import SiteConfig
from ..config.station import AeroConfig, PlatformConfig, SailConfig
from ..errors import StudyInputError
from ..physics import aero, sail, wind
from ..physics.platform_geometry import PlatformGeometry


@contextmanager
def section(name: str):
    """Report a physics ValueError raised while building ``name`` as a study input error."""
    try:
        yield
    except StudyInputError:
        raise
    except ValueError as exc:
        raise StudyInputError(f"{name}: {exc}") from None


class ProgressBar:
    """A one-line progress bar on stderr for a long loop of a study (off when ``quiet``). It
    appears only once the loop has run for ``after_s`` seconds, so short runs print nothing, and
    redraws only when a whole percent more is done. ``total`` and ``unit``: what is counted
    (e.g. 7200, "s" of simulated time)."""

    def __init__(self, label: str, total: float, unit: str = "", quiet: bool = False,
                 after_s: float = 1.0, stream=None):
        self.label, self.total, self.unit, self.quiet = label, float(total), unit, quiet
        self.after_s = after_s
        self.stream = stream if stream is not None else sys.stderr
        self.started = time.monotonic()
        self.shown = False
        self._percent = -1

    def update(self, done: float) -> None:
        if self.quiet or self.total <= 0:
            return
        if not self.shown and time.monotonic() - self.started < self.after_s:
            return
        percent = int(100 * min(max(done / self.total, 0.0), 1.0))
        if percent == self._percent:
            return
        self._percent, self.shown = percent, True
        filled = percent * 30 // 100
        unit = f" {self.unit}" if self.unit else ""
        self.stream.write(f"\r  [{'#' * filled}{'.' * (30 - filled)}] {done:,.0f}/"
                          f"{self.total:,.0f}{unit} {self.label} ({percent} %)")
        self.stream.flush()

    def close(self) -> None:
        """End the line (if the bar was shown)."""
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()
            self.shown = False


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
    """The study's coefficient model; ``ring_wing`` stalls at the profile's breakdown angle; a
    ``polar`` table is read by the parser that validated it (:func:`sailopt.config.polar.load_polar`,
    relative to ``base_dir``, the study file's folder), its errors naming ``aero.polar_file``."""
    with section("aero"):
        if cfg.model == "seed_constant":
            return aero.SeedConstantAero(cfg.c_A, cfg.c_W)
        if cfg.model == "ring_wing":
            return aero.RingWingAero(aspect_ratio=aspect_ratio,
                                     zero_lift_drag_coefficient=cfg.zero_drag_coefficient,
                                     oswald_efficiency=cfg.oswald_efficiency,
                                     stall_angle_rad=breakdown_angle_rad)
        try:
            return load_polar(cfg.polar_file, base_dir)
        except PolarFileProblem as exc:
            raise polar_input_error(exc, cfg.polar_file) from None


def platform_geometry(cfg: PlatformConfig) -> PlatformGeometry:
    with section("platform"):
        legs = (cfg.legs if cfg.legs != "octahedral" else None)
        kwargs = {} if legs is None else {"legs": [tuple(p) for p in legs]}
        return PlatformGeometry.octahedral(cfg.a_m, cfg.b_m, cfg.height_m,
                                           home_yaw_rad=math.radians(cfg.home_yaw_deg), **kwargs)
