"""Benchmark: real-time factor of the consistent 3-D simulation in IEC turbulent wind."""

from __future__ import annotations

import math
import time

from ..physics import wind as windmod
from ..physics.aero import RingWingAero
from ..physics.body import combine_parts, point_mass_part, torus_sail_part, tube_part
from ..physics.dynamics import StationModel
from ..physics.legs import LegModel
from ..physics.platform import PlatformGeometry
from ..physics.sail import TorusSail
from .simulation import StationSimulator, in_phase_windage_law, static_equilibrium


def benchmark_station() -> StationModel:
    """The benchmark station: a 6 m torus sail on a 10 m mast, octahedral platform 1.2/2.0/1.0 m."""
    sail = TorusSail(6.0, 1.5, 0.84)
    geom = PlatformGeometry.octahedral(1.2, 2.0, 1.0)
    mass = combine_parts([
        torus_sail_part("sail", 25.0, 10.0, sail.mean_radius_m, sail.radial_chord_m,
                        sail.section_height_m),
        tube_part("mast", 10.0, 0.16, 0.005, 2700.0), point_mass_part("platform", 40.0, 0.0)])
    legs = [LegModel(4e4, float(L), 800.0, 0.85, 10.0, 1e-3, 0.9, 2.0, 5e6, 2e-3)
            for L in geom.home_leg_lengths_m]
    return StationModel(geometry=geom, legs=legs, mass=mass,
                        aero=RingWingAero(aspect_ratio=sail.aspect_ratio,
                                          stall_angle_rad=sail.breakdown_angle_rad),
                        sail_area_m2=sail.planform_area_m2, aero_centre_height_m=10.0)


def simulation_real_time_factor(duration_s: float = 600.0, mean_wind_m_s: float = 10.0,
                                step_s: float = 0.005, seed: int = 0) -> dict:
    """Simulated seconds per wall-clock second for ``duration_s`` of IEC Kaimal wind (category B)
    at ``mean_wind_m_s``, RK4 at ``step_s``; the CasADi build is timed separately."""
    model = benchmark_station()
    t0 = time.perf_counter()
    sim = StationSimulator(model, in_phase_windage_law(0.05))
    x0 = static_equilibrium(model, 0.0)
    build_s = time.perf_counter() - t0
    sigma = float(windmod.normal_turbulence_sigma1_iec61400_1(
        mean_wind_m_s, windmod.turbulence_category_iref("B")))
    n = int(round(duration_s / step_s))
    _, u = windmod.kaimal_time_series(duration_s + step_s, step_s, mean_wind_m_s, sigma,
                                      float(windmod.kaimal_length_scale_m(11.0, "u")), seed)
    speed = u[: n + 1].clip(min=0.0)
    t1 = time.perf_counter()
    res = sim.simulate(x0, step_s, n, speed, math.radians(30.0), 0.0)
    run_s = time.perf_counter() - t1
    return {"simulated_s": duration_s, "wall_s": run_s, "build_s": build_s,
            "real_time_factor": duration_s / run_s, "steps": n, "step_s": step_s,
            "target_real_time_factor": 1000.0, "peak_tilt_deg": math.degrees(res.tilt_rad.max())}
