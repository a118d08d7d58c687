"""Verification runs of a design in the consistent 3-D model (issue 15, items 2–3): the station as
a :class:`~sailopt.physics.dynamics.StationModel` driven by the design's own control, in steady
wind until its cycle has settled, and on turbulent and gust records; the envelopes of every run
and the criteria a design must meet.

**The design's control** (:class:`DesignControl`). The phase-locked windage law of
:func:`sailopt.physics.tilt.phase_locked_windage` — a sinusoid between u_min and the ceiling,
fully open mid-way down the downwind stroke, its phase estimated from the mast's tilt in the wind
plane and its rate at the design's frequency, vented by the tilt guard when the estimated
amplitude passes A_g: the same law the quasi-static design model integrates over the cycle —
with its ceiling u_max(V) interpolated linearly in the design's per-bin windage table (held
beyond the first and last bin), *through the windage actuator*: the exposed fraction u_a is a
state, u̇_a = r tanh((u_cmd − u_a)/(r τ)), so |u̇_a| ≤ r (the design's
``windage_rate_max_per_s``) and u_a follows the command with time
constant τ (s) where the rate allows. The preload: per bin the design's scalar s_j (m) spread
over the legs as l_c,i = s_j g_i(α)/|g| (:mod:`sailopt.physics.tilt`: g_i = ∂L_i/∂φ of the tilt
about the rest tilt mode's pivot in the wind plane of α), which moves the springs' neutral tilt
upwind by s_j/|g| against the mean wind moment; a run holds the preload of its mean wind speed.

**The simulator** (:class:`DesignSimulator`). The augmented state [x (12); u_a; ∫P_aero, ∫P_PTO,
∫P_elec, ∫P_friction, ∫P_preload (J)] advanced by the classical RK4 step of
:func:`sailopt.problems.simulation.rk4_step_function` (wind linear in time inside a step), in
chunks of a CasADi ``mapaccum``, JIT-compiled with the C compiler where one exists. Per sample it
evaluates the tilt (rad, mast axis from the vertical), the signed tilt in the wind plane (rad,
> 0 downwind), the sail's apparent incidence (rad), the exposed windage, the leg lengths (m) and
compression-positive forces (N), the springs' stroke L_i − L_home,i + l_c,i (m: the spring's
own deflection, without the constant-force support's share) and the mechanical energy (J), so
that the energy balance ΔE + W_PTO + W_friction − W_preload − W_aero is checked on every run.

**Settled** (:func:`steady_run`). A steady run advances in windows of a few design periods; the
cycle's amplitude is half the peak-to-peak wind-plane tilt of a window; the run is settled when
two successive windows' amplitudes agree within ``settle_relative`` (plus 0.005°), and gives up
(``settled`` False) at ``max_duration_s``. The mean electrical power is ΔW_elec/Δt between the
first and last upward crossing of the mean tilt in the last two windows (whole cycles).

**Fall-over**: a tilt beyond ``fall_over_deg`` (45°) or a non-finite state stops a run.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from sailopt import backend as B
from sailopt.errors import NotConvergedError
from sailopt.physics import iec_wind
from sailopt.physics import platform as pf
from sailopt.physics.dynamics import (
    STATE_SIZE,
    StationModel,
    aerodynamic_load,
    leg_state,
    motion_from_state,
    state_derivative,
)
from sailopt.physics.energy import energies, powers
from sailopt.physics.rotations import downwind_unit_vector, rotation_from_rpy, tilt_angle_rad
from sailopt.physics.tilt import ModelConstants, phase_locked_windage, tilt_axis, tilt_leg_rates
from sailopt.problems.jit import CompilationUnavailable
from sailopt.problems.jit import compiled as jit_compiled
from sailopt.problems.simulation import static_equilibrium
from sailopt.problems.step_functions import rk4_step_function

__all__ = ["DesignControl", "DesignSimulator", "RunEnvelope", "SteadyRun", "Verdict",
           "VerificationLimits", "design_windage_law", "gust_record", "judge", "record_run",
           "scheduled_ceiling", "steady_run", "turbulent_record"]

_N_WORK = 5
_N_AUG = STATE_SIZE + 1 + _N_WORK  # x, u_a, works
_CHUNK = 2000
FALL_OVER_DEG = 45.0


def _piecewise_linear(v, speeds: Sequence[float], values: Sequence[float]):
    """Linear interpolation of ``values`` over increasing ``speeds``, held beyond both ends
    (numbers or CasADi SX)."""
    s, w = list(map(float, speeds)), list(map(float, values))
    if len(s) == 1:
        return w[0] + 0.0 * v
    out = w[0] + 0.0 * v
    sym = B.is_symbolic(v)
    for k in range(len(s) - 1):
        lo, hi = s[k], s[k + 1]
        clipped = ca.fmin(ca.fmax(v, lo), hi) if sym else np.clip(v, lo, hi)
        out = out + (w[k + 1] - w[k]) / (hi - lo) * (clipped - lo)
    return out


def scheduled_ceiling(wind_speed_m_s, speeds_m_s: Sequence[float], windages: Sequence[float]):
    """The windage law's upper value u_max(V) (-): the design's per-bin windage interpolated
    linearly in the wind speed V (m/s, at the shear reference height), held beyond the bins."""
    return _piecewise_linear(wind_speed_m_s, speeds_m_s, windages)


@dataclass(frozen=True)
class DesignControl:
    """The design's own control (module docstring). ``wind_speeds_m_s`` the bins (m/s, at the
    shear reference height), ``windage_max`` u_j (-) and ``preload_m`` s_j (m) per bin;
    ``omega_rad_s`` ω (rad/s) of the design's swing, at which the law estimates its phase;
    ``guard_amplitude_rad`` A_g (rad) of the tilt guard; ``constants`` the design's model
    constants (u_min, the guard's width, the phase estimate's smoothing);
    ``windage_rate_max_per_s`` r (1/s) of the windage actuator (None: no actuator, the law's
    command is applied at once), its time constant τ ``actuator_time_constant_s`` (s);
    ``pivot_height_m`` z_p of the rest tilt mode (m above the upper centroid) about which the
    preload pattern g_i is taken."""

    wind_speeds_m_s: tuple[float, ...]
    windage_max: tuple[float, ...]
    preload_m: tuple[float, ...]
    pivot_height_m: float
    omega_rad_s: float
    guard_amplitude_rad: float
    constants: ModelConstants
    windage_rate_max_per_s: float | None = None
    actuator_time_constant_s: float = 0.05

    def __post_init__(self):
        n = len(self.wind_speeds_m_s)
        if n < 1 or len(self.windage_max) != n or len(self.preload_m) != n:
            raise ValueError("wind_speeds_m_s, windage_max and preload_m need one entry per bin")
        if any(b <= a for a, b in zip(self.wind_speeds_m_s, self.wind_speeds_m_s[1:],
                                      strict=False)):
            raise ValueError("wind_speeds_m_s must increase")
        if self.windage_rate_max_per_s is not None and not self.windage_rate_max_per_s > 0:
            raise ValueError("windage_rate_max_per_s must be > 0 (1/s) or None")
        if not self.actuator_time_constant_s > 0:
            raise ValueError("actuator_time_constant_s must be > 0 (s)")
        if not (self.omega_rad_s > 0 and self.guard_amplitude_rad > 0):
            raise ValueError("omega_rad_s (rad/s) and guard_amplitude_rad (rad) must be > 0")

    def preload_scalar_m(self, wind_speed_m_s: float) -> float:
        """s(V) (m): the design's per-bin preload interpolated in the wind speed (m/s)."""
        return float(_piecewise_linear(float(wind_speed_m_s), self.wind_speeds_m_s,
                                       self.preload_m))

    def leg_preloads_m(self, model: StationModel, wind_speed_m_s: float,
                       alpha_rad: float) -> np.ndarray:
        """l_c,i = s(V) g_i(α)/|g| (6, m) for the wind direction α (rad)."""
        geom = model.geometry
        J0, _ = pf.jacobian_and_lengths(geom, geom.home_position_m, np.eye(3))
        g = np.asarray(tilt_leg_rates(J0, self.pivot_height_m, alpha_rad), dtype=float)
        return self.preload_scalar_m(wind_speed_m_s) * g / float(np.linalg.norm(g))


def design_windage_law(control: DesignControl):
    """The design's law (:func:`sailopt.physics.tilt.phase_locked_windage`, the one the design
    model integrates over the cycle) on the mast's signed tilt in the wind plane and its rate,
    with the scheduled ceiling u_max(V) of the wind at the hub (-), its command advanced by the
    actuator's phase lag atan(ωτ) where an actuator is modelled."""
    k = control.constants
    lead = (math.atan(control.omega_rad_s * control.actuator_time_constant_s)
            if control.windage_rate_max_per_s is not None else 0.0)

    def law(model: StationModel, motion, wind):
        u_max = B.smooth_max(scheduled_ceiling(wind[0], control.wind_speeds_m_s,
                                               control.windage_max), model.windage_min, 1e-4)
        phi, rate = wind_plane_tilt_and_rate(motion, wind[1])
        return phase_locked_windage(phi, rate, control.omega_rad_s, u_max,
                                    control.guard_amplitude_rad, k, lead)
    return law


def wind_plane_tilt_and_rate(motion, alpha_rad):
    """(φ_w (rad), φ̇_w (rad/s)) of the mast in the wind plane of α: φ_w = atan2(n·d̂, n_z) of
    the mast axis n (> 0 leaning downwind) and its rate from ṅ = ω × n (ω in the base frame)."""
    n = motion.R[:, 2]
    d = downwind_unit_vector(alpha_rad)
    n_dot = B.cross(motion.omega_rad_s, n)
    a, b = B.dot(n, d), n[2]
    return B.arctan2(a, b), (b * B.dot(n_dot, d) - a * n_dot[2]) / (a * a + b * b)


def wind_plane_tilt_rad(R, alpha_rad):
    """Signed tilt of the mast in the wind plane of α (rad, > 0 leaning downwind)."""
    n = R[:, 2]
    return B.arctan2(B.dot(n, downwind_unit_vector(alpha_rad)), n[2])


class DesignSimulator:
    """The 3-D model with the design's control and windage actuator, built once (SX), run many
    times (module docstring). ``compiled``: JIT with the C compiler (falls back to CasADi's
    virtual machine where none works; ``self.compiled`` says which ran)."""

    def __init__(self, model: StationModel, control: DesignControl, compiled: bool = True):
        self.model, self.control = model, control
        law = design_windage_law(control)
        z = ca.SX.sym("z", _N_AUG)
        x, ua = z[:STATE_SIZE], z[STATE_SIZE]
        inp = ca.SX.sym("inp", 8)  # V, α, l_c (6)
        rates = ca.SX.sym("rates", 8)
        self.step = rk4_step_function(self._rhs_builder(law), _N_AUG, 8)
        wind, lc = inp[0:2], inp[2:8]
        motion = motion_from_state(x)
        u_applied = ua if control.windage_rate_max_per_s is not None else law(model, motion, wind)
        controls = ca.vertcat(u_applied, lc)
        legs = leg_state(model, x, lc)
        aero = aerodynamic_load(model, motion, u_applied, wind)
        R = rotation_from_rpy(x[3], x[4], x[5])
        home = np.asarray(model.geometry.home_leg_lengths_m, dtype=float)
        en = energies(model, x, controls)
        self.outputs = ca.Function(
            "verification_outputs", [z, inp],
            [ca.vertcat(tilt_angle_rad(R), wind_plane_tilt_rad(R, inp[1]), aero.incidence_rad,
                        aero.windage, en.total_J),
             legs.lengths_m, legs.forces_N, legs.lengths_m - home + lc], {"cse": True})
        del rates
        self.compiled = False
        if compiled:
            try:
                self.step = jit_compiled(self.step)
                self.outputs = jit_compiled(self.outputs)
                self.compiled = True
            except CompilationUnavailable:
                pass
        self._maps: dict[tuple[str, int], ca.Function] = {}

    def _rhs_builder(self, law):
        model, control = self.model, self.control

        def rhs(z, inputs, input_rates):
            x, ua = z[:STATE_SIZE], z[STATE_SIZE]
            wind, lc = inputs[0:2], inputs[2:8]
            u_cmd = law(model, motion_from_state(x), wind)
            r = control.windage_rate_max_per_s
            if r is None:
                u, ua_dot = u_cmd, 0.0 * ua
            else:
                u = ua
                ua_dot = r * ca.tanh((u_cmd - ua) / (r * control.actuator_time_constant_s))
            controls = ca.vertcat(u, lc)
            xdot = state_derivative(model, x, controls, wind)
            pw = powers(model, x, controls, wind, input_rates[2:8])
            return ca.vertcat(xdot, ua_dot, *pw)
        return rhs

    def _map(self, kind: str, n: int) -> ca.Function:
        key = (kind, n)
        if key not in self._maps:
            self._maps[key] = (self.step.mapaccum("verify", n) if kind == "step"
                               else self.outputs.map(n))
        return self._maps[key]

    def initial_state(self, wind_speed_m_s: float, alpha_rad: float, preloads_m,
                      tilt_rate_rad_s: float = 0.0) -> np.ndarray:
        """The augmented start: the static equilibrium in the wind with the sail half open,
        given a tilt rate (rad/s) about the rest tilt mode's pivot, the actuator at u_min."""
        m = self.model
        u_mid = 0.5 * (m.windage_min + 1.0)
        x = static_equilibrium(m, preloads_m, wind_speed_m_s, alpha_rad, windage=u_mid)
        e = tilt_axis(alpha_rad)
        omega = tilt_rate_rad_s * e
        x[9:12] = omega
        x[6:9] = np.cross(omega, [0.0, 0.0, -self.control.pivot_height_m])
        return np.concatenate([x, [m.windage_min], np.zeros(_N_WORK)])

    def advance(self, z0: np.ndarray, speeds: np.ndarray, alpha_rad: float, preloads_m,
                step_s: float):
        """Integrate from z0 over len(speeds) − 1 steps (wind speeds m/s at the step times);
        returns (Z (18 × (n + 1)), outputs at every sample: scalars 5 × (n + 1) [tilt, plane
        tilt, incidence rad, windage, energy J], leg lengths, forces, strokes (6 × (n + 1)))."""
        n = speeds.size - 1
        lc = np.asarray(preloads_m, dtype=float)
        samples = np.column_stack([speeds, np.full(n + 1, alpha_rad), np.tile(lc, (n + 1, 1))])
        ins = np.hstack([samples[:-1], samples[1:]]).T
        Z = np.asarray(self._map("step", n)(z0, ins, ca.DM.ones(1, n) * step_s))
        Z = np.hstack([np.asarray(z0, dtype=float)[:, None], Z])
        if not np.all(np.isfinite(Z)):
            return Z, None
        outs = [np.asarray(o) for o in self._map("out", n + 1)(Z, samples.T)]
        return Z, outs


@dataclass
class RunEnvelope:
    """The extremes of one run (SI): tilt (rad), apparent incidence while the sail is more than
    half open (rad), fraction of open-sail time past the stall angle, leg length min/max (m),
    |leg force| max (N), |spring stroke| max (m), the energy balance's largest |residual| relative
    to the aerodynamic work (-), the duration simulated (s), fall-over and its cause."""

    tilt_max_rad: float = 0.0
    incidence_open_max_rad: float = 0.0
    stalled_fraction: float = 0.0
    leg_length_min_m: float = math.inf
    leg_length_max_m: float = -math.inf
    leg_force_max_N: float = 0.0
    stroke_max_m: float = 0.0
    energy_residual_relative: float = 0.0
    duration_s: float = 0.0
    fell_over: bool = False
    failure: str = ""

    def to_dict(self) -> dict:
        return dict(self.__dict__)


class _Tracker:
    """Running extremes over the chunks of one run (samples after ``skip_s`` count for the
    stall fraction and the incidence)."""

    def __init__(self, model: StationModel, stall_rad: float):
        self.env = RunEnvelope()
        self.model, self.stall = model, stall_rad
        self.e0 = None
        self.open_n = self.stalled_n = 0
        self.work_scale = 1.0

    def add(self, Z, outs, step_s: float, count_incidence: bool = True) -> None:
        sc, L, f, stroke = outs
        env = self.env
        energy = sc[4]
        if self.e0 is None:
            self.e0 = float(energy[0])
        works = Z[STATE_SIZE + 1:]
        residual = energy - self.e0 + works[1] + works[3] - works[4] - works[0]
        self.work_scale = max(self.work_scale, float(np.max(np.abs(works[0]))))
        env.energy_residual_relative = max(env.energy_residual_relative,
                                           float(np.max(np.abs(residual))) / self.work_scale)
        env.tilt_max_rad = max(env.tilt_max_rad, float(np.max(sc[0])))
        env.leg_length_min_m = min(env.leg_length_min_m, float(L.min()))
        env.leg_length_max_m = max(env.leg_length_max_m, float(L.max()))
        env.leg_force_max_N = max(env.leg_force_max_N, float(np.abs(f).max()))
        env.stroke_max_m = max(env.stroke_max_m, float(np.abs(stroke).max()))
        if count_incidence:
            u_half = 0.5 * (self.model.windage_min + float(np.max(sc[3])))
            open_ = sc[3] > u_half
            inc = np.abs(sc[2][open_])
            if inc.size:
                env.incidence_open_max_rad = max(env.incidence_open_max_rad, float(inc.max()))
            self.open_n += int(open_.sum())
            self.stalled_n += int((inc > self.stall).sum())
            env.stalled_fraction = self.stalled_n / self.open_n if self.open_n else 0.0
        env.duration_s += step_s * (Z.shape[1] - 1)

    def fall(self, why: str) -> None:
        self.env.fell_over, self.env.failure = True, why


def _check_fall(tracker: _Tracker, outs, fall_rad: float) -> bool:
    if outs is None:
        tracker.fall("non-finite state")
        return True
    if float(np.max(outs[0][0])) > fall_rad:
        tracker.fall(f"tilt beyond {math.degrees(fall_rad):g}°")
        return True
    return False


@dataclass
class SteadyRun:
    """A settled steady run (SI): wind speed (m/s), direction (rad), whether it settled, the
    amplitude history per window (rad), the final amplitude (rad), the mean tilt in the wind
    plane (rad), the measured period (s; NaN without two crossings), the mean electrical and
    aerodynamic power over whole cycles (W), and the run's envelope."""

    wind_speed_m_s: float
    direction_rad: float
    settled: bool
    amplitudes_rad: list[float]
    amplitude_rad: float
    mean_tilt_rad: float
    period_s: float
    electrical_power_W: float
    aero_power_W: float
    envelope: RunEnvelope = field(default_factory=RunEnvelope)

    def to_dict(self) -> dict:
        d = dict(self.__dict__)
        d["envelope"] = self.envelope.to_dict()
        return d


def steady_run(sim: DesignSimulator, wind_speed_m_s: float, alpha_rad: float, *,
               design_period_s: float, design_amplitude_rad: float = 0.0, step_s: float = 0.005,
               window_periods: float = 4.0, min_windows: int = 3, max_duration_s: float = 400.0,
               settle_relative: float = 0.01, fall_over_deg: float = FALL_OVER_DEG) -> SteadyRun:
    """A steady run at V (m/s, reference height) and α (rad) until its cycle has settled
    (module docstring); starts at the static equilibrium with the design's amplitude as a tilt
    rate (β ω) so that a cycle near the design's is reached quickly."""
    model, ctl = sim.model, sim.control
    lc = ctl.leg_preloads_m(model, wind_speed_m_s, alpha_rad)
    omega = 2.0 * math.pi / design_period_s
    try:
        z = sim.initial_state(wind_speed_m_s, alpha_rad, lc, design_amplitude_rad * omega)
    except NotConvergedError:
        env = RunEnvelope(fell_over=True, failure="no static equilibrium in this wind")
        return SteadyRun(wind_speed_m_s, alpha_rad, False, [], math.nan, math.nan, math.nan,
                         math.nan, math.nan, env)
    n_win = max(int(round(window_periods * design_period_s / step_s)), 10)
    tracker = _Tracker(model, float(model.aero.stall_angle_rad)
                       if hasattr(model.aero, "stall_angle_rad") else math.inf)
    fall = math.radians(fall_over_deg)
    amps, tilt_windows, el_windows, aero_windows = [], [], [], []
    settled = False
    t = 0.0
    while t < max_duration_s:
        Z, outs = sim.advance(z, np.full(n_win + 1, wind_speed_m_s), alpha_rad, lc, step_s)
        if _check_fall(tracker, outs, fall):
            tracker.env.duration_s = t
            break
        tracker.add(Z, outs, step_s, count_incidence=len(amps) >= 1)
        z = Z[:, -1].copy()
        t += n_win * step_s
        plane = outs[0][1]
        amps.append(0.5 * float(np.ptp(plane)))
        tilt_windows.append(plane)
        el_windows.append(Z[STATE_SIZE + 1 + 2])
        aero_windows.append(Z[STATE_SIZE + 1 + 0])
        if len(amps) >= min_windows and abs(amps[-1] - amps[-2]) <= (
                settle_relative * amps[-1] + math.radians(0.005)):
            settled = True
            break
    env = tracker.env
    if env.fell_over or not tilt_windows:
        return SteadyRun(wind_speed_m_s, alpha_rad, False, amps, math.nan, math.nan, math.nan,
                         math.nan, math.nan, env)
    k = min(2, len(tilt_windows))
    plane = np.concatenate([w[:-1] for w in tilt_windows[-k:]] + [tilt_windows[-1][-1:]])
    el = np.concatenate([w[:-1] for w in el_windows[-k:]] + [el_windows[-1][-1:]])
    aero = np.concatenate([w[:-1] for w in aero_windows[-k:]] + [aero_windows[-1][-1:]])
    mean = float(np.mean(plane))
    s = plane - mean
    up = np.flatnonzero((s[:-1] < 0.0) & (s[1:] >= 0.0))
    if up.size >= 2:
        a, b = int(up[0]), int(up[-1])
        period = (b - a) * step_s / (up.size - 1)
    else:
        a, b, period = 0, plane.size - 1, math.nan
    dt = (b - a) * step_s
    return SteadyRun(wind_speed_m_s, alpha_rad, settled, amps, amps[-1], mean, period,
                     float((el[b] - el[a]) / dt), float((aero[b] - aero[a]) / dt), env)


def record_run(sim: DesignSimulator, speeds_m_s: np.ndarray, alpha_rad: float, *,
               mean_speed_m_s: float, design_period_s: float, design_amplitude_rad: float = 0.0,
               step_s: float = 0.005, fall_over_deg: float = FALL_OVER_DEG) -> RunEnvelope:
    """A run on a wind record (m/s at every step time), the preload of its mean speed held; the
    envelope, stopped at a fall-over."""
    model, ctl = sim.model, sim.control
    lc = ctl.leg_preloads_m(model, mean_speed_m_s, alpha_rad)
    omega = 2.0 * math.pi / design_period_s
    tracker = _Tracker(model, float(getattr(model.aero, "stall_angle_rad", math.inf)))
    try:
        z = sim.initial_state(float(speeds_m_s[0]), alpha_rad, lc, design_amplitude_rad * omega)
    except NotConvergedError:
        tracker.fall("no static equilibrium in this wind")
        return tracker.env
    fall = math.radians(fall_over_deg)
    n = speeds_m_s.size - 1
    for start in range(0, n, _CHUNK):
        stop = min(n, start + _CHUNK)
        Z, outs = sim.advance(z, speeds_m_s[start:stop + 1], alpha_rad, lc, step_s)
        if _check_fall(tracker, outs, fall):
            break
        tracker.add(Z, outs, step_s)
        z = Z[:, -1].copy()
    return tracker.env


def turbulent_record(duration_s: float, step_s: float, mean_m_s: float, hub_height_m: float,
                     category: str, seed: int) -> np.ndarray:
    """IEC 61400-1 NTM longitudinal wind (m/s) at every step time of a ``duration_s`` (s) run: the
    Kaimal spectrum at the hub height (m) with σ_1 of the turbulence category, seeded; floored
    at 0 m/s."""
    sigma = float(iec_wind.normal_turbulence_sigma1_iec61400_1(
        mean_m_s, iec_wind.turbulence_category_iref(category)))
    length = float(iec_wind.kaimal_length_scale_m(hub_height_m, "u"))
    n = int(round(duration_s / step_s))
    _, u = iec_wind.kaimal_time_series((n + 1) * step_s, step_s, mean_m_s, sigma, length, seed)
    return np.maximum(np.asarray(u)[: n + 1], 0.0)


def gust_record(duration_s: float, step_s: float, mean_m_s: float, hub_height_m: float,
                category: str, iec_class: str, sail_diameter_m: float,
                gust_start_s: float) -> np.ndarray:
    """The IEC 61400-1 extreme operating gust (m/s) at every step time, starting at
    ``gust_start_s`` (s), with V_e1 of the IEC 61400-2 class at the hub height (m) and the sail's
    outer diameter (m) as the rotor diameter."""
    sigma = float(iec_wind.normal_turbulence_sigma1_iec61400_1(
        mean_m_s, iec_wind.turbulence_category_iref(category)))
    cls = iec_wind.iec61400_2_class(iec_class)
    ve1 = float(iec_wind.extreme_wind_ve1_m_s(cls, hub_height_m, hub_height_m))
    n = int(round(duration_s / step_s))
    tau = np.clip(np.arange(n + 1) * step_s - gust_start_s, 0.0, None)
    return np.asarray(iec_wind.extreme_operating_gust(
        tau, mean_m_s, sigma, ve1, sail_diameter_m,
        float(iec_wind.turbulence_scale_m(hub_height_m))), dtype=float)


# --- the criteria -----------------------------------------------------------------------------


@dataclass(frozen=True)
class VerificationLimits:
    """What a design must meet in the 3-D model (SI): tilt limit β (rad), stall angle β_M (rad),
    leg force rating (N), spring stroke (m), leg-length window (m), the relative power tolerance
    per bin (-, 0.10) on bins above ``power_floor_fraction`` (-, 0.05) of the largest design
    power."""

    tilt_max_rad: float
    stall_angle_rad: float
    leg_force_rating_N: float
    spring_stroke_m: float
    leg_length_min_m: float
    leg_length_max_m: float
    power_tolerance: float = 0.10
    power_floor_fraction: float = 0.05
    energy_residual_max: float = 1e-4


@dataclass(frozen=True)
class Verdict:
    """Whether the design holds in the 3-D model, with one reason per failed criterion."""

    holds: bool
    reasons: tuple[str, ...]


def _envelope_reasons(tag: str, env: RunEnvelope, lim: VerificationLimits,
                      tilt: bool = True) -> list[str]:
    out = []
    if env.fell_over:
        out.append(f"{tag}: falls over ({env.failure} after {env.duration_s:.4g} s)")
        return out
    if tilt and env.tilt_max_rad > lim.tilt_max_rad:
        out.append(f"{tag}: tilt {math.degrees(env.tilt_max_rad):.3g}° above β = "
                   f"{math.degrees(lim.tilt_max_rad):.3g}°")
    if env.leg_force_max_N > lim.leg_force_rating_N:
        out.append(f"{tag}: leg force {env.leg_force_max_N:.4g} N above the rating "
                   f"{lim.leg_force_rating_N:.4g} N")
    if env.stroke_max_m > lim.spring_stroke_m:
        out.append(f"{tag}: spring stroke {env.stroke_max_m:.3g} m above the limit "
                   f"{lim.spring_stroke_m:.3g} m")
    if env.leg_length_min_m < lim.leg_length_min_m or env.leg_length_max_m > lim.leg_length_max_m:
        out.append(f"{tag}: leg length {env.leg_length_min_m:.4g}–{env.leg_length_max_m:.4g} m "
                   f"outside {lim.leg_length_min_m:.4g}–{lim.leg_length_max_m:.4g} m")
    if env.energy_residual_relative > lim.energy_residual_max:
        out.append(f"{tag}: energy balance residual {env.energy_residual_relative:.2g} of the "
                   f"aerodynamic work above {lim.energy_residual_max:.2g}")
    return out


def judge(design_power_W: Sequence[float], steady: Sequence[SteadyRun],
          records: Sequence[tuple[str, RunEnvelope]], lim: VerificationLimits) -> Verdict:
    """The criteria (issue 15, item 3): per steady bin the 3-D power within the tolerance of the
    design's (bins above the floor), tilt ≤ β, open-sail incidence ≤ β_M, settled, no fall-over
    or limit breach; every record run (``(label, envelope)``: turbulent, gust) without fall-over,
    non-finite state or limit breach."""
    reasons: list[str] = []
    p_max = max((float(p) for p in design_power_W), default=0.0)
    for p_design, run in zip(design_power_W, steady, strict=True):
        tag = f"steady {run.wind_speed_m_s:g} m/s"
        env = run.envelope
        reasons += _envelope_reasons(tag, env, lim)
        if env.fell_over:
            continue
        if p_design > lim.power_floor_fraction * p_max:
            if not run.settled:
                reasons.append(f"{tag}: cycle not settled within {env.duration_s:.4g} s")
            err = run.electrical_power_W / p_design - 1.0
            if not abs(err) <= lim.power_tolerance:
                reasons.append(f"{tag}: 3-D power {run.electrical_power_W:.4g} W differs "
                               f"{100 * err:+.1f} % from the design's {p_design:.4g} W "
                               f"(tolerance {100 * lim.power_tolerance:g} %)")
        if env.incidence_open_max_rad > lim.stall_angle_rad:
            inc = math.degrees(env.incidence_open_max_rad)
            reasons.append(f"{tag}: apparent incidence {inc:.3g}° above the stall angle "
                           f"{math.degrees(lim.stall_angle_rad):.3g}° (stalled "
                           f"{100 * env.stalled_fraction:.0f} % of the open stroke)")
    for label, env in records:
        reasons += _envelope_reasons(label, env, lim)
    return Verdict(not reasons, tuple(reasons))
