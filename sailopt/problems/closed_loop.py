"""The closed loop: the preload-redistribution QP in the simulation at the controller rate.

Every control period (e.g. 10 ms = 100 Hz) the controller reads the state, computes the legs'
zero-preload forces f0, the tilt φ_w of the mast in the plane of the wind (positive downwind) and
its rate, and asks the QP for preloads l that

- give the legs' return moment M_x' = M_ref (moment about x', the normal of the wind plane Q, which
  opposes a downwind tilt), while every other prescribed wrench component (by default F_x', M_y',
  M_z, and F_z when the configuration lists it) keeps the value the legs give at the schedule —
  the redistribution adds no out-of-plane wrench and, with F_z, no heave force — within the
  stroke 0 ≤ l ≤ l_max, the force ratings and the preload rate limit;
- stay as close as possible to the schedule l_sched(V) (a mid-stroke base preload, so that
  preload can be moved both ways).

M_ref is the moment the legs give at the schedule plus a *tilt guard*: an extra return moment that
is zero below a soft tilt φ_s and grows smoothly beyond it,

    M_ref = M_x'(f0 − K l_sched) + k_g·w·softplus((φ_w − φ_s)/w) + c_g·φ̇_w·σ((φ_w − φ_s)/w),

so the stroke is turned back before the tilt limit β. The preload actuator follows the command as
a linear ramp over the next control period; an infeasible request is answered with the QP's
least-violation preloads and counted, never an exception in the loop.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .. import backend as B
from ..errors import NotConvergedError
from ..physics.dynamics import STATE_SIZE, leg_state
from ..physics.rotations import downwind_unit_vector, rotation_from_rpy
from .preload import (
    OPTIMAL,
    PreloadQPConfig,
    PreloadQPFast,
    build_preload_qp,
    wind_frame_rows,
    zero_preload_forces_N,
)
from .run_stream import RunStream
from .simulation import StationSimulator
from .simulation_result import DecimatedRun, SimulationResult

N_WORK = 5
_BLOCK_STEPS = 2000
"""Steps held in memory at a time by a closed-loop run (whole control periods)."""


@dataclass(frozen=True)
class TiltGuard:
    """Gains of the tilt guard: soft tilt φ_s (rad) where the extra return moment starts,
    stiffness k_g (N·m/rad) and damping c_g (N·m·s/rad) beyond it, smoothing width w (rad)."""

    soft_tilt_rad: float
    stiffness_Nm_rad: float
    damping_Nm_s_rad: float = 0.0
    width_rad: float = 0.005

    def __post_init__(self):
        for name in ("soft_tilt_rad", "stiffness_Nm_rad", "width_rad"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"TiltGuard.{name} must be finite and > 0, got {v!r}")
        if not (math.isfinite(self.damping_Nm_s_rad) and self.damping_Nm_s_rad >= 0):
            raise ValueError(f"TiltGuard.damping_Nm_s_rad must be ≥ 0, got {self.damping_Nm_s_rad}")

    def extra_moment_Nm(self, tilt_rad: float, tilt_rate_rad_s: float) -> float:
        x = (tilt_rad - self.soft_tilt_rad) / self.width_rad
        ramp = self.width_rad * float(B.softplus(x))
        gate = float(B.sigmoid(x, 1.0))
        return self.stiffness_Nm_rad * ramp + self.damping_Nm_s_rad * tilt_rate_rad_s * gate


def wind_plane_tilt(x: np.ndarray, alpha_rad: float) -> tuple[float, float]:
    """Tilt of the mast in the wind plane (rad, positive downwind) and its rate (rad/s) from the
    12-state: φ_w = atan2(n·d̂, n·ẑ) with n the mast axis; φ̇_w = ω·(−x'), x' = (cos α, sin α, 0)."""
    R = rotation_from_rpy(x[3], x[4], x[5])
    n = R[:, 2]
    d = downwind_unit_vector(alpha_rad)
    phi = math.atan2(float(n @ d), float(n[2]))
    rate = -float(x[9:12] @ np.array([math.cos(alpha_rad), math.sin(alpha_rad), 0.0]))
    return phi, rate


@dataclass
class ControlLog:
    """One row per control step: time (s), command (6, m), status of the QP, M_ref (N·m), tilt in
    the wind plane (rad)."""

    time_s: np.ndarray
    preload_command_m: np.ndarray
    status: list[str]
    return_moment_target_Nm: np.ndarray
    wind_plane_tilt_rad: np.ndarray

    @property
    def infeasible_fraction(self) -> float:
        return float(np.mean([s != OPTIMAL for s in self.status])) if self.status else 0.0


Schedule = Callable[[float], np.ndarray]


class ClosedLoop:
    """Simulator + preload QP (fast path) + tilt guard, built once and run on any wind record."""

    def __init__(self, simulator: StationSimulator, qp_config: PreloadQPConfig, guard: TiltGuard,
                 schedule: Schedule, control_period_s: float = 0.01):
        if not (math.isfinite(control_period_s) and control_period_s > 0):
            raise ValueError(f"control_period_s must be > 0 s, got {control_period_s!r}")
        self.sim = simulator
        self.model = simulator.model
        self.config = qp_config
        self.guard = guard
        self.schedule = schedule
        self.period_s = float(control_period_s)
        self.qp = PreloadQPFast(qp_config)
        self.K = qp_config.stiffness_N_m

    def _command(self, x, speed, alpha, l_prev):
        p = x[:3]
        R = rotation_from_rpy(x[3], x[4], x[5])
        ls = leg_state(self.model, x, 0.0)
        f0 = zero_preload_forces_N(self.model.legs, B.to_numpy(ls.lengths_m),
                                   B.to_numpy(ls.rates_m_s))
        l_sched = np.clip(self.schedule(speed), 0.0, self.config.l_max_m)
        J = np.asarray(ls.jacobian)
        T = wind_frame_rows(alpha)
        w_sched = J.T @ (f0 - self.K * l_sched)
        F_w, M_w = T @ w_sched[:3], T @ w_sched[3:]
        passive = {"F_x'": F_w[0], "F_y'": F_w[1], "F_z": F_w[2],
                   "M_x'": M_w[0], "M_y'": M_w[1], "M_z": M_w[2]}
        phi, rate = wind_plane_tilt(x, alpha)
        m_ref = float(M_w[0]) + self.guard.extra_moment_Nm(phi, rate)
        # the redistribution may change only the return moment: every other prescribed
        # component keeps the value the legs give at the schedule (so with no guard action the
        # schedule itself is the answer, and yaw/heave/lateral stiffness are untouched)
        targets = {name: float(passive[name]) for name in self.config.prescribed
                   if name in passive and name != "M_x'"}
        data = build_preload_qp(self.config, self.model.geometry, p, R, f0, alpha, l_sched,
                                l_prev, M_ref_Nm=m_ref, targets=targets)
        res = self.qp.solve(data)
        return np.clip(res.l_m, 0.0, self.config.l_max_m), res.status, m_ref, phi

    def run(self, x0, step_s: float, n_steps: int, wind_speed_m_s, wind_direction_rad,
            l0_m=0.0, method: str = "rk4") -> tuple[SimulationResult, ControlLog]:
        """Closed-loop run from the 12-state ``x0``; wind samples as in
        :meth:`StationSimulator.simulate`; ``l0_m`` the preloads at the start (m). Every sample
        is kept (:meth:`run_decimated` keeps memory bounded for long runs)."""
        return self._drive(x0, step_s, n_steps, wind_speed_m_s, wind_direction_rad, l0_m,
                           method, None, None)

    def run_decimated(self, x0, step_s: float, n_steps: int, wind_speed_m_s,
                      wind_direction_rad, l0_m=0.0, method: str = "rk4", every: int = 1,
                      progress: Callable[[int, int], None] | None = None
                      ) -> tuple[DecimatedRun, ControlLog]:
        """:meth:`run`, streamed like :meth:`StationSimulator.simulate_decimated`: the samples
        are evaluated in blocks of about 2,000 steps and only every ``every``-th is kept whole
        (:class:`DecimatedRun`, the same figures bit for bit); ``progress(steps_done, n_steps)``
        after each block. The control log keeps one row per control step (80 bytes)."""
        if not (isinstance(every, int | np.integer) and every >= 1):
            raise ValueError(f"every must be an integer >= 1, got {every!r}")
        return self._drive(x0, step_s, n_steps, wind_speed_m_s, wind_direction_rad, l0_m,
                           method, int(every), progress)

    def _drive(self, x0, step_s, n_steps, wind_speed_m_s, wind_direction_rad, l0_m, method,
               every, progress):
        ratio = self.period_s / step_s
        sub = int(round(ratio))
        if sub < 1 or abs(ratio - sub) > 1e-9:
            raise ValueError(f"control_period_s = {self.period_s} must be a whole number of "
                             f"steps of {step_s} s")
        speed = np.broadcast_to(np.asarray(wind_speed_m_s, dtype=float), (n_steps + 1,))
        direction = np.broadcast_to(np.asarray(wind_direction_rad, dtype=float),
                                    (n_steps + 1,))
        l_prev = np.clip(np.broadcast_to(np.asarray(l0_m, dtype=float), (6,)), 0.0,
                         self.config.l_max_m)
        stream = RunStream(self.sim, n_steps, step_s, every)
        # one block of whole control periods (about _BLOCK_STEPS steps) is held at a time
        block = max(1, _BLOCK_STEPS // sub) * sub
        xa = np.empty((self.sim.n_augmented, block + 1))
        lc = np.empty((block + 1, 6))
        xa[:, 0] = self.sim.augmented_start(x0)
        lc[0] = l_prev
        n_ctrl = -(-n_steps // sub)
        log_t, log_m, log_phi = np.empty(n_ctrl), np.empty(n_ctrl), np.empty(n_ctrl)
        log_l = np.empty((n_ctrl, 6))
        log_s: list[str] = []
        self.qp.reset()
        k = first = j = i = 0  # step, first step of the block, step within it, control step
        while k < n_steps:
            m = min(sub, n_steps - k)
            cmd, status, m_ref, phi = self._command(xa[:STATE_SIZE, j], speed[k], direction[k],
                                                    l_prev)
            frac = np.arange(1, m + 1)[:, None] / sub
            lc[j + 1:j + m + 1] = l_prev + frac * (cmd - l_prev)
            samples = np.column_stack([speed[k:k + m + 1], direction[k:k + m + 1],
                                       lc[j:j + m + 1]])
            try:
                xa[:, j + 1:j + m + 1] = self.sim.integrate_samples(xa[:, j], samples, step_s,
                                                                    method)
            except NotConvergedError as exc:  # name the step of the run, not of the period
                raise NotConvergedError(
                    "closed-loop simulation", f"non-finite state within steps {k + 1}–{k + m} "
                    f"(t = {k * step_s:.6g}–{(k + m) * step_s:.6g} s)",
                    f"{exc.status}; the tilt was {math.degrees(phi):.3g}° in the wind plane at "
                    f"the control step before") from None
            log_t[i], log_l[i], log_m[i], log_phi[i] = k * step_s, cmd, m_ref, phi
            log_s.append(status)
            l_prev = np.clip(lc[j + m], 0.0, self.config.l_max_m)  # round-off of the QP
            k, j, i = k + m, j + m, i + 1
            if j == block or k == n_steps:
                stream.push(first, xa[:, :j + 1], np.column_stack(
                    [speed[first:k + 1], direction[first:k + 1], lc[:j + 1]]))
                xa[:, 0], lc[0] = xa[:, j], lc[j]
                first, j = k, 0
                if progress is not None:
                    progress(k, n_steps)
        log = ControlLog(log_t, log_l, log_s, log_m, log_phi)
        return stream.result(), log
