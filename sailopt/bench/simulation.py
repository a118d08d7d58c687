"""Benchmark: real-time factor of the consistent 3-D simulation in IEC turbulent wind."""

from __future__ import annotations

import math
import time

import numpy as np

from ..physics import iec_wind
from ..physics.aero import RingWingAero
from ..physics.body import combine_parts, point_mass_part, torus_sail_part, tube_part
from ..physics.dynamics import StationModel
from ..physics.legs import LegModel
from ..physics.platform_geometry import PlatformGeometry
from ..physics.sail import TorusSail
from ..problems.jit import CompilationUnavailable
from ..problems.simulation import StationSimulator, in_phase_windage_law, static_equilibrium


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


def _timed_run(model, compiled, x0, step_s, n, speed):
    t0 = time.perf_counter()
    sim = StationSimulator(model, in_phase_windage_law(0.05), compiled=compiled)
    build_s = time.perf_counter() - t0
    t1 = time.perf_counter()
    res = sim.simulate(x0, step_s, n, speed, math.radians(30.0), 0.0)
    return res, build_s, time.perf_counter() - t1


def simulation_real_time_factor(duration_s: float = 600.0, mean_wind_m_s: float = 10.0,
                                step_s: float = 0.005, seed: int = 0) -> dict:
    """Simulated seconds per wall-clock second for ``duration_s`` of IEC Kaimal wind (category B)
    at ``mean_wind_m_s``, RK4 at ``step_s``, in CasADi's virtual machine and JIT-compiled (when a
    C compiler is available) on the same record; builds (and compilation) are timed apart."""
    model = benchmark_station()
    x0 = static_equilibrium(model, 0.0)
    sigma = float(iec_wind.normal_turbulence_sigma1_iec61400_1(
        mean_wind_m_s, iec_wind.turbulence_category_iref("B")))
    n = int(round(duration_s / step_s))
    _, u = iec_wind.kaimal_time_series(duration_s + step_s, step_s, mean_wind_m_s, sigma,
                                      float(iec_wind.kaimal_length_scale_m(11.0, "u")), seed)
    speed = u[: n + 1].clip(min=0.0)
    res, build_s, run_s = _timed_run(model, False, x0, step_s, n, speed)
    out = {"simulated_s": duration_s, "steps": n, "step_s": step_s,
           "target_real_time_factor": 1000.0, "peak_tilt_deg": math.degrees(res.tilt_rad.max()),
           "vm_wall_s": run_s, "vm_build_s": build_s, "vm_real_time_factor": duration_s / run_s}
    try:
        res_c, build_c, run_c = _timed_run(model, True, x0, step_s, n, speed)
    except CompilationUnavailable as exc:
        out["compiled"] = f"unavailable: {exc}"
        return out
    out.update({"compiled_wall_s": run_c, "compiled_build_s": build_c,
                "compiled_real_time_factor": duration_s / run_c,
                "compiled_vs_vm_max_state_difference": float(np.max(np.abs(res_c.state
                                                                           - res.state)))})
    return out
