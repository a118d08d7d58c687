"""The preload QP in the loop: a no-op when nothing needs correcting, a tilt limiter when the wind
pushes too far, and energy still conserved while the preloads move."""

import dataclasses
import math

import numpy as np
import pytest

from sailopt.bench.simulation import benchmark_station
from sailopt.physics import iec_wind
from sailopt.problems.closed_loop import ClosedLoop, TiltGuard, wind_plane_tilt
from sailopt.problems.preload import DEFAULT_PRESCRIBED, PreloadQPConfig
from sailopt.problems.simulation import StationSimulator, static_equilibrium
from sailopt.problems.windage_laws import in_phase_windage_law

BASE = 0.15
BETA = math.radians(10.5)
STEP = 0.005


@pytest.fixture(scope="module")
def loop():
    model = benchmark_station()
    model = dataclasses.replace(model, legs=[dataclasses.replace(leg, free_length_m=leg.free_length_m
                                                                 + BASE) for leg in model.legs])
    sim = StationSimulator(model, in_phase_windage_law(0.05))
    qp = PreloadQPConfig(stiffness_N_m=4e4, l_max_m=0.3, force_rating_N=5e4, rate_max_m_s=0.5,
                         dt_s=0.01, prescribed=DEFAULT_PRESCRIBED + ("F_z",))
    guard = TiltGuard(math.radians(6.0), 2e5, 2e4)
    cl = ClosedLoop(sim, qp, guard, lambda v: np.full(6, BASE), 0.01)
    return cl, sim, static_equilibrium(model, BASE)


def _turbulence(mean, seconds, seed):
    n = int(round(seconds / STEP))
    sigma = float(iec_wind.normal_turbulence_sigma1_iec61400_1(mean, iec_wind.turbulence_category_iref("B")))
    _, u = iec_wind.kaimal_time_series(seconds + STEP, STEP, mean, sigma,
                                float(iec_wind.kaimal_length_scale_m(11.0, "u")), seed)
    return n, u[: n + 1].clip(min=0.0)


def test_wind_plane_tilt_of_a_known_pose():
    """Mast tilted by φ downwind in the plane of α: φ_w = φ; a rotation rate about −x' reads as
    the tilt rate."""
    from sailopt.physics.rotations import rotation_from_rpy, rpy_from_rotation, tilt_rotation

    alpha, phi = 0.7, 0.1
    rpy = rpy_from_rotation(tilt_rotation(alpha, phi))
    assert np.allclose(rotation_from_rpy(*rpy), tilt_rotation(alpha, phi))
    x = np.zeros(12)
    x[3:6] = rpy
    x[9:12] = -0.2 * np.array([math.cos(alpha), math.sin(alpha), 0.0])
    tilt, rate = wind_plane_tilt(x, alpha)
    assert tilt == pytest.approx(phi, abs=1e-12) and rate == pytest.approx(0.2, abs=1e-12)


def test_controller_is_a_no_op_below_the_guard(loop):
    """With the tilt below the guard's soft tilt the QP's best answer is the schedule itself
    (every prescribed component keeps its scheduled value), so the closed loop reproduces the
    open-loop run with constant base preload (to the guard's exponentially small tail)."""
    cl, sim, x0 = loop
    n, u = _turbulence(3.0, 8.0, 1)
    closed, log = cl.run(x0, STEP, n, u, 0.5, BASE)
    opened = sim.simulate(x0, STEP, n, u, 0.5, BASE)
    assert max(abs(p) for p in log.wind_plane_tilt_rad) < math.radians(3.0)
    np.testing.assert_allclose(closed.preloads_m, BASE, atol=1e-9)
    np.testing.assert_allclose(closed.state, opened.state, atol=1e-8)


def test_closed_loop_keeps_tilt_within_beta_in_turbulence(loop):
    """10 m/s IEC turbulence with no windage venting: the open loop (constant preload) tilts
    past β; the preload QP with the tilt guard keeps it within β, the oscillation still swings,
    and the energy balance — now with preload work — still closes."""
    cl, sim, x0 = loop
    n, u = _turbulence(10.0, 30.0, 3)
    opened = sim.simulate(x0, STEP, n, u, math.radians(30.0), BASE)
    closed, log = cl.run(x0, STEP, n, u, math.radians(30.0), BASE)
    assert opened.tilt_rad.max() > BETA
    assert closed.tilt_rad.max() < BETA
    assert np.ptp(log.wind_plane_tilt_rad[len(log.status) // 2:]) > math.radians(5.0)
    assert log.infeasible_fraction < 0.05
    assert closed.preloads_m.max() > BASE + 0.01  # the controller did act
    residual = np.max(np.abs(closed.energy_balance_residual_J))
    assert residual < 1e-4 * np.max(np.abs(closed.aero_work_J))
    assert abs(closed.preload_work_J[-1]) > 0


def test_control_period_must_be_whole_steps(loop):
    cl, _, x0 = loop
    with pytest.raises(ValueError, match="whole number of steps"):
        cl.run(x0, 0.003, 10, 5.0, 0.0, BASE)


def test_preload_schedule_by_wind_bins():
    """l_sched(V) interpolates linearly between bins and holds beyond them."""
    from sailopt.config.simulate import ControllerConfig
    from sailopt.studies.control import preload_schedule

    c = ControllerConfig(schedule_wind_speeds_m_s=[4.0, 8.0, 16.0],
                         schedule_preloads_m=[0.10, 0.20, 0.05])
    sched = preload_schedule(c)
    assert sched(6.0) == pytest.approx(np.full(6, 0.15))
    assert sched(2.0) == pytest.approx(np.full(6, 0.10))
    assert sched(30.0) == pytest.approx(np.full(6, 0.05))
    assert preload_schedule(ControllerConfig())(9.0) == pytest.approx(np.full(6, 0.15))


def test_streamed_run_gives_the_full_run_s_figures_bit_for_bit(loop):
    """run_decimated evaluates the closed loop in blocks and keeps every 7th sample: the kept
    rows, the windage, electrical power and work integrals at every sample, the extremes and
    the control log are those of the full run, exactly (same steps in the same order), so the
    energy balance residual is the same number."""
    cl, _, x0 = loop
    n, u = _turbulence(10.0, 12.0, 3)  # 2,400 steps: two blocks
    full, log = cl.run(x0, STEP, n, u, math.radians(30.0), BASE)
    part, log2 = cl.run_decimated(x0, STEP, n, u, math.radians(30.0), BASE, every=7)
    kept = full.every(7)
    for name in ("state", "preloads_m", "leg_forces_N", "tilt_rad", "electrical_power_W"):
        np.testing.assert_array_equal(getattr(part.samples, name), getattr(kept, name))
    for name in ("windage", "electrical_power_W", "aero_work_J", "pto_work_J",
                 "preload_work_J"):
        np.testing.assert_array_equal(getattr(part, name), getattr(full, name))
    assert part.tilt_max_rad == full.tilt_rad.max()
    assert part.leg_force_abs_max_N == np.abs(full.leg_forces_N).max()
    assert (part.preload_min_m, part.preload_max_m) == (full.preloads_m.min(),
                                                        full.preloads_m.max())
    assert part.energy_balance_residual_abs_max_J == np.abs(full.energy_balance_residual_J).max()
    np.testing.assert_array_equal(log2.preload_command_m, log.preload_command_m)
    assert log2.status == log.status and len(log.status) == n // 2


def test_streamed_run_memory_grows_less_than_the_full_run_s(loop, monkeypatch):
    """tracemalloc's peak of a streamed closed loop (blocks of 200 steps, every 50th sample
    kept) stays under a third of the full run's, which holds every column of every sample; what
    the streamed run holds per step is seven series and the control log."""
    import tracemalloc

    import sailopt.problems.closed_loop as closed_loop

    monkeypatch.setattr(closed_loop, "_BLOCK_STEPS", 200)
    cl, _, x0 = loop
    n, u = _turbulence(8.0, 10.0, 2)
    cl.run_decimated(x0, STEP, 400, u[:401], 0.5, BASE, every=50)  # build the functions
    peaks = []
    for run in (lambda: cl.run(x0, STEP, n, u, 0.5, BASE),
                lambda: cl.run_decimated(x0, STEP, n, u, 0.5, BASE, every=50)):
        tracemalloc.start()
        run()
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    assert peaks[1] < peaks[0] / 3, peaks
