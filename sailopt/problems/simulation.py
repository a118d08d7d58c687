"""Time-domain simulation of the working body (:mod:`sailopt.physics.dynamics`) and its static
equilibrium.

:class:`StationSimulator` builds the CasADi functions once per model and windage law (SX): the
right-hand side, a fixed-step RK4 step and, per run length N, its ``mapaccum`` over N steps, so a
long run is one CasADi call. Inputs are sampled on the step grid t_k = k·dt and taken piecewise
linear in time inside each step: the wind [V (m/s), α (rad)] and the six preloads l_c (m), whose
rate l̇_c is then constant per step (so the preload actuator's work is integrated exactly).
The energy flows ∫P_aero, ∫P_PTO, ∫P_elec, ∫P_friction, ∫P_preload are integrated as extra states
by the same RK4 stages, which makes the energy balance close to the integrator's order.
``method="cvodes"`` replaces the RK4 step by CasADi's ``integrator('cvodes')`` on each step (the
same linear input interpolation), for a check of the fixed-step result against an adaptive BDF.

The windage is a control law: a CasADi-compatible function ``law(model, motion, wind)`` of the
body motion (:class:`~sailopt.physics.dynamics.BodyMotion`) and the wind, e.g.
:func:`in_phase_windage_law`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields

import casadi as ca
import numpy as np

from sailopt import backend as B
from sailopt.errors import NotConvergedError
from sailopt.physics.body import GRAVITY_M_S2
from sailopt.physics.dynamics import (
    STATE_NAMES,
    STATE_SIZE,
    BodyMotion,
    StationModel,
    aero_centre_arm_m,
    aerodynamic_load,
    body_loads,
    controls_vector,
    effective_windage,
    leg_state,
    motion_from_state,
    state_derivative,
)
from sailopt.physics.energy import energies, powers
from sailopt.physics.planar import PLANAR_STATE_SIZE, planar_motion, planar_state_derivative
from sailopt.physics.rotations import downwind_unit_vector, rotation_from_rpy, tilt_angle_rad
from sailopt.problems.jit import compiled as jit_compiled

WindageLaw = Callable[[StationModel, BodyMotion, object], object]
_N_WORK = 5  # aero, PTO, electrical, friction, preload
_N_INPUT = 8  # wind [V, α] and six preloads
_CHUNK = 2000  # steps per mapaccum call: building one for 10⁵ steps costs more than running it


def constant_windage_law(windage: float) -> WindageLaw:
    """u(t) = ``windage`` (-), checked against the model's [u_min, 1] when used.

    Parameters
    ----------
    windage : float
        The windage u (-).

    Returns
    -------
    callable
        The law ``law(model, motion, wind) → u``.
    """
    value = float(windage)

    def law(model: StationModel, motion: BodyMotion, wind):
        effective_windage(model, value, 0.0)  # range check only
        return value
    return law


def downwind_speed_m_s(model: StationModel, motion: BodyMotion, wind):
    """v_dw = v_ac · d̂(α) (m/s): downwind speed of the aerodynamic centre.

    Parameters
    ----------
    model : StationModel
        The station.
    motion : BodyMotion
        Pose and twist.
    wind : array_like or SX/MX
        [V (m/s), α (rad)].

    Returns
    -------
    float or SX/MX
        v_dw in m/s.
    """
    v_ac = motion.v_m_s + B.cross(motion.omega_rad_s, aero_centre_arm_m(model, motion.R))
    return B.dot(v_ac, downwind_unit_vector(wind[1]))


def windage_ceiling(wind_speed_m_s, rated_speed_m_s: float | None):
    """The windage schedule's upper value u_max(V) (-).

    1 up to the rated speed V_r, then ≈ (V_r/V)² so that the aerodynamic load stops growing with
    V² (the sail is vented, seed 000 §1); smooth in V: u_max = V_r² / (V_r² + smooth_max(V² − V_r²,
    0)).

    Parameters
    ----------
    wind_speed_m_s : float or SX/MX
        V in m/s.
    rated_speed_m_s : float or None
        V_r in m/s; None gives 1.

    Returns
    -------
    float or SX/MX
        u_max (-).
    """
    if rated_speed_m_s is None:
        return 1.0
    vr2 = rated_speed_m_s * rated_speed_m_s
    return vr2 / (vr2 + B.smooth_max(wind_speed_m_s * wind_speed_m_s - vr2, 0.0, 0.05 * vr2))


def windage_actuator_rate(u_command, u_applied, rate_max_per_s: float,
                          time_constant_s: float = 0.05):
    """Rate of the windage actuator u̇_a = r tanh((u_cmd − u_a)/(r τ)) (1/s).

    It follows the command with time constant τ where the rate allows and never faster than r,
    the design's ``windage_rate_max_per_s`` (numbers or CasADi SX).

    Parameters
    ----------
    u_command, u_applied : float or SX
        Commanded and applied windage (-).
    rate_max_per_s : float
        r in 1/s.
    time_constant_s : float, optional
        τ in s.

    Returns
    -------
    float or SX
        u̇_a in 1/s.
    """
    r = float(rate_max_per_s)
    return r * B.tanh((u_command - u_applied) / (r * float(time_constant_s)))


def in_phase_windage_law(width_m_s: float = 0.05,
                         rated_speed_m_s: float | None = None) -> WindageLaw:
    """u = u_min + (u_max(V) − u_min)·σ(v_dw/ε): open downwind, closed to u_min upwind.

    Sail open while the aerodynamic centre moves downwind, closed to u_min on the upwind stroke;
    the force then works with the motion (physics.md: net power needs the force modulated in
    phase with the motion).

    Parameters
    ----------
    width_m_s : float, optional
        ε in m/s.
    rated_speed_m_s : float, optional
        V_r of :func:`windage_ceiling` in m/s (u_max = 1 when None).

    Returns
    -------
    callable
        The law ``law(model, motion, wind) → u``.
    """
    if not (math.isfinite(width_m_s) and width_m_s > 0):
        raise ValueError(f"width_m_s must be finite and > 0 m/s, got {width_m_s!r}")
    if rated_speed_m_s is not None and not (math.isfinite(rated_speed_m_s)
                                            and rated_speed_m_s > 0):
        raise ValueError(f"rated_speed_m_s must be finite and > 0 m/s, got {rated_speed_m_s!r}")

    def law(model: StationModel, motion: BodyMotion, wind):
        u_min = model.windage_min
        u_max = B.smooth_max(windage_ceiling(wind[0], rated_speed_m_s), u_min, 0.01) \
            if rated_speed_m_s is not None else 1.0
        return u_min + (u_max - u_min) * B.sigmoid(downwind_speed_m_s(model, motion, wind),
                                                   width_m_s)
    return law


@dataclass(frozen=True)
class SimulationResult:
    """Sampled trajectory on t_k = k·dt (arrays with N + 1 rows; per-leg arrays N + 1 × 6).

    Powers and energies as in :mod:`sailopt.physics.energy`; ``*_work_J`` are the running
    integrals of the powers from the integrator (RK4 stages or CVODES), the preload power uses
    the forward preload rate of each step (the last sample repeats the last step's rate).

    Parameters
    ----------
    time_s : numpy.ndarray
        t_k in s.
    state : numpy.ndarray
        The 12-state of :mod:`sailopt.physics.dynamics` (SI).
    wind_speed_m_s, wind_direction_rad : numpy.ndarray
        Wind in m/s and rad.
    windage : numpy.ndarray
        The exposed fraction after the control law and the high-wind fold (-).
    preloads_m, leg_lengths_m, leg_rates_m_s, leg_forces_N : numpy.ndarray
        Per leg: preloads (m), lengths (m), rates (m/s), forces (N).
    tilt_rad : numpy.ndarray
        The angle between the mast axis and the vertical (rad).
    aero_power_W, pto_power_W, electrical_power_W, friction_power_W, preload_power_W : numpy.ndarray
        Powers in W.
    kinetic_energy_J, gravity_energy_J, leg_potential_energy_J : numpy.ndarray
        Energies in J.
    aero_work_J, pto_work_J, electrical_work_J, friction_work_J, preload_work_J : numpy.ndarray
        Works in J.
    """

    time_s: np.ndarray
    state: np.ndarray
    wind_speed_m_s: np.ndarray
    wind_direction_rad: np.ndarray
    windage: np.ndarray
    preloads_m: np.ndarray
    leg_lengths_m: np.ndarray
    leg_rates_m_s: np.ndarray
    leg_forces_N: np.ndarray
    tilt_rad: np.ndarray
    aero_power_W: np.ndarray
    pto_power_W: np.ndarray
    electrical_power_W: np.ndarray
    friction_power_W: np.ndarray
    preload_power_W: np.ndarray
    kinetic_energy_J: np.ndarray
    gravity_energy_J: np.ndarray
    leg_potential_energy_J: np.ndarray
    aero_work_J: np.ndarray
    pto_work_J: np.ndarray
    electrical_work_J: np.ndarray
    friction_work_J: np.ndarray
    preload_work_J: np.ndarray

    @property
    def mechanical_energy_J(self) -> np.ndarray:
        """Kinetic + gravity + leg potential energy (J)."""
        return self.kinetic_energy_J + self.gravity_energy_J + self.leg_potential_energy_J

    @property
    def energy_balance_residual_J(self) -> np.ndarray:
        """ΔE_mech + W_PTO + W_friction − W_preload − W_aero (J): zero for an exact integration."""
        return (self.mechanical_energy_J - self.mechanical_energy_J[0] + self.pto_work_J
                + self.friction_work_J - self.preload_work_J - self.aero_work_J)

    def csv_header(self) -> list[str]:
        """Column names (with units) of :meth:`to_csv_rows`; per-leg columns numbered 1–6.

        Returns
        -------
        list of str
            The names.
        """
        header = []
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "state":
                header += [f"state_{name}" for name in STATE_NAMES]
            elif value.ndim == 2:
                header += [_leg_column(f.name, i) for i in range(value.shape[1])]
            else:
                header.append(f.name)
        return header

    def to_csv_rows(self) -> list[list[float]]:
        """One row per sample, columns as :meth:`csv_header` (for ``ResultBundle.add_table``).

        Returns
        -------
        list of list of float
            The rows (SI).
        """
        columns = [getattr(self, f.name) for f in fields(self)]
        table = np.column_stack([c if c.ndim == 2 else c[:, None] for c in columns])
        return table.tolist()

    def every(self, every: int) -> SimulationResult:
        """Samples 0, every, 2·every, … of this result (the same values, fewer rows).

        Parameters
        ----------
        every : int
            The stride (≥ 1).

        Returns
        -------
        SimulationResult
            The decimated result.
        """
        if not (isinstance(every, int | np.integer) and every >= 1):
            raise ValueError(f"every must be an integer >= 1, got {every!r}")
        return SimulationResult(**{f.name: getattr(self, f.name)[::every] for f in fields(self)})


@dataclass(frozen=True)
class DecimatedRun:
    """A run of N steps whose samples were kept only every ``every`` steps.

    With the figures a study needs at full resolution, so that its memory grows with N by 56 bytes
    a step (seven series), not by the ~430 of every column
    (:meth:`StationSimulator.simulate_decimated`). Every figure equals, bit for bit, the same
    figure of :meth:`StationSimulator.simulate`'s full result.

    Parameters
    ----------
    samples : SimulationResult
        The rows at steps 0, every, 2·every, … (their own times).
    every : int
        The stride.
    step_s : float
        Step in s.
    n_steps : int
        N.
    windage : numpy.ndarray
        (-) at all N + 1 samples.
    aero_work_J, pto_work_J, electrical_work_J, friction_work_J, preload_work_J : numpy.ndarray
        (J, as in :class:`SimulationResult`) at all N + 1 samples.
    tilt_max_rad : float
        Largest tilt in rad over all samples.
    leg_length_min_m, leg_length_max_m : float
        Extreme leg lengths in m.
    leg_force_abs_max_N : float
        Largest |leg force| in N.
    energy_balance_residual_abs_max_J : float
        The largest |ΔE_mech + W_PTO + W_friction − W_preload − W_aero| in J.
    electrical_power_W : numpy.ndarray
        (W) at all N + 1 samples.
    preload_min_m, preload_max_m : float
        Extreme preloads in m.
    """

    samples: SimulationResult
    every: int
    step_s: float
    n_steps: int
    windage: np.ndarray
    aero_work_J: np.ndarray
    pto_work_J: np.ndarray
    electrical_work_J: np.ndarray
    friction_work_J: np.ndarray
    preload_work_J: np.ndarray
    tilt_max_rad: float
    leg_length_min_m: float
    leg_length_max_m: float
    leg_force_abs_max_N: float
    energy_balance_residual_abs_max_J: float
    electrical_power_W: np.ndarray
    preload_min_m: float
    preload_max_m: float

    @property
    def time_s(self) -> np.ndarray:
        """Times of all N + 1 samples (s)."""
        return self.step_s * np.arange(self.n_steps + 1)


def _leg_column(name: str, leg: int) -> str:
    for unit in ("_m_s", "_m", "_N"):
        if name.endswith(unit):
            return f"{name[: -len(unit)]}_{leg + 1}{unit}"
    return f"{name}_{leg + 1}"


def _series(name: str, value, n_samples: int, width: int | None = None,
            copy: bool = True) -> np.ndarray:
    """``value`` checked and shaped to one row per sample; ``copy=False`` leaves a scalar or a
    ``width``-vector as a read-only broadcast view (no memory per sample)."""
    arr = np.asarray(value, dtype=float)
    target = (n_samples,) if width is None else (n_samples, width)
    if width is not None and arr.ndim == 1 and arr.size == width:
        arr = np.broadcast_to(arr, target)
    elif arr.ndim == 0:
        arr = np.full(target, float(arr)) if copy else np.broadcast_to(arr, target)
    if arr.shape != target or not np.all(np.isfinite(arr)):
        single = "a scalar" if width is None else f"a scalar or {width} values"
        raise ValueError(f"{name} must be finite: {single} or an array of shape {target} (one row "
                         f"per sample), got shape {np.shape(value)}")
    return np.array(arr) if copy else arr


class StationSimulator:
    """CasADi model of one station and windage law, built once and reused for every run.

    Parameters
    ----------
    model : StationModel
        The station.
    windage_law : callable, optional
        ``law(model, motion, wind) → u`` (default the constant windage 1).
    compiled : bool, optional
        JIT-compile the RK4 step and the output function with the system's C compiler (several
        times faster; raises :class:`CompilationUnavailable` if there is no working compiler). The
        arithmetic is the same as the virtual machine's.
    windage_rate_max_per_s : float, optional
        The windage actuator's rate limit r in 1/s. With it the exposed windage u_a is a state that
        follows the law's command through :func:`windage_actuator_rate` (|u̇_a| ≤ r), starting at
        the model's u_min; None (default): the command acts at once.
    actuator_time_constant_s : float, optional
        The actuator's time constant in s.
    """

    def __init__(self, model: StationModel, windage_law: WindageLaw | None = None,
                 compiled: bool = False, windage_rate_max_per_s: float | None = None,
                 actuator_time_constant_s: float = 0.05):
        """Build the CasADi functions (the class docstring names the parameters)."""
        if not isinstance(model, StationModel):
            raise ValueError(f"model must be a StationModel, got {model!r}")
        if windage_rate_max_per_s is not None and not (
                math.isfinite(windage_rate_max_per_s) and windage_rate_max_per_s > 0):
            raise ValueError("windage_rate_max_per_s must be finite and > 0 (1/s) or None, got "
                             f"{windage_rate_max_per_s!r}")
        if not (math.isfinite(actuator_time_constant_s) and actuator_time_constant_s > 0):
            raise ValueError(f"actuator_time_constant_s must be > 0 s, got "
                             f"{actuator_time_constant_s!r}")
        self.model = model
        self.windage_law = windage_law or constant_windage_law(1.0)
        self.windage_rate_max_per_s = windage_rate_max_per_s
        self.n_dynamic = STATE_SIZE + (windage_rate_max_per_s is not None)
        """Rows of the augmented state before the five work integrals: the 12-state, plus the
        actuator's windage u_a when the actuator is modelled."""
        self.n_augmented = self.n_dynamic + _N_WORK
        x = ca.SX.sym("x", self.n_dynamic)
        lc = ca.SX.sym("lc", 6)
        lc_rate = ca.SX.sym("lc_rate", 6)
        wind = ca.SX.sym("wind", 2)
        if windage_rate_max_per_s is None:
            u = self.windage_law(model, motion_from_state(x), wind)
        else:
            body, u = x[:STATE_SIZE], x[STATE_SIZE]
            u_cmd = self.windage_law(model, motion_from_state(body), wind)
            u_rate = windage_actuator_rate(u_cmd, u, windage_rate_max_per_s,
                                           actuator_time_constant_s)
        controls = ca.vertcat(u, lc)
        if windage_rate_max_per_s is None:
            xdot = state_derivative(model, x, controls, wind)
            pw = powers(model, x, controls, wind, lc_rate)
        else:
            xdot = ca.vertcat(state_derivative(model, body, controls, wind), u_rate)
            pw = powers(model, body, controls, wind, lc_rate)
        work_rate = ca.vertcat(*pw)
        # cse: the power terms repeat the leg and aero sub-expressions of ẋ; merging identical
        # nodes nearly halves the instruction count without changing any result
        self.ode = ca.Function("ode", [x, lc, lc_rate, wind], [xdot, work_rate],
                               ["x", "lc", "lc_rate", "wind"], ["xdot", "work_rate"],
                               {"cse": True})
        body = x[:STATE_SIZE] if windage_rate_max_per_s is not None else x
        legs = leg_state(model, body, lc)
        en = energies(model, body, controls)
        R = rotation_from_rpy(x[3], x[4], x[5])
        aero = aerodynamic_load(model, motion_from_state(body), u, wind)
        self.outputs = ca.Function(
            "outputs", [x, lc, lc_rate, wind],
            [legs.lengths_m, legs.rates_m_s, legs.forces_N, tilt_angle_rad(R), aero.windage,
             work_rate, ca.vertcat(*en)], {"cse": True})
        self._rk4 = rk4_step_function(self._rhs, self.n_augmented, _N_INPUT)
        self.compiled = bool(compiled)
        if self.compiled:
            self._rk4 = jit_compiled(self._rk4)
            self.outputs = jit_compiled(self.outputs)
        self._cvodes = None
        self._accumulated: dict[tuple[str, int], ca.Function] = {}

    def _rhs(self, xa, inputs, input_rates):
        """Augmented right-hand side [ẋ; work rates] for inputs [wind (2); l_c (6)]."""
        xdot, work_rate = self.ode(xa[:self.n_dynamic], inputs[2:8], input_rates[2:8],
                                   inputs[0:2])
        return ca.vertcat(xdot, work_rate)

    def _integrate(self, method: str, xa0, inputs: np.ndarray, step_s: float) -> np.ndarray:
        """States after each step, (12 + 5) × N, in chunks of at most ``_CHUNK`` steps so that
        one built ``mapaccum`` serves runs of any length. Arguments and results pass through
        CasADi function buffers (no DM conversion)."""
        n = inputs.shape[0]
        out = np.empty((xa0.size, n), order="F")
        ins = np.asfortranarray(inputs.T)
        dts = np.full((1, n), float(step_s), order="F")
        x = np.array(xa0, dtype=float)
        for start in range(0, n, _CHUNK):
            stop = min(n, start + _CHUNK)
            _call_buffered(self._accumulator(method, stop - start),
                           [x, ins[:, start:stop], dts[:, start:stop]], [out[:, start:stop]])
            x = out[:, stop - 1].copy()
        return out

    def _evaluate_outputs(self, *columns: np.ndarray) -> list[np.ndarray]:
        """The output function on every sample, in chunks served by cached maps."""
        n = columns[0].shape[1]
        cols = [np.asfortranarray(c, dtype=float) for c in columns]
        outs = [np.empty((self.outputs.size1_out(i), n), order="F")
                for i in range(self.outputs.n_out())]
        for start in range(0, n, _CHUNK):
            stop = min(n, start + _CHUNK)
            key = ("outputs", stop - start)
            if key not in self._accumulated:
                self._accumulated[key] = self.outputs.map(stop - start)
            _call_buffered(self._accumulated[key], [c[:, start:stop] for c in cols],
                           [o[:, start:stop] for o in outs])
        return outs

    def _accumulator(self, method: str, n_steps: int) -> ca.Function:
        key = (method, n_steps)
        if key not in self._accumulated:
            if method == "rk4":
                step = self._rk4
            else:
                if self._cvodes is None:
                    self._cvodes = cvodes_step_function(self._rhs, self.n_augmented, _N_INPUT)
                step = self._cvodes
            self._accumulated[key] = step.mapaccum("simulate", n_steps)
        return self._accumulated[key]

    def simulate(self, x0, step_s: float, n_steps: int, wind_speed_m_s, wind_direction_rad,
                 preloads_m=0.0, method: str = "rk4") -> SimulationResult:
        """Integrate from state ``x0`` (12) over ``n_steps`` steps of ``step_s`` (s).

        Parameters
        ----------
        x0 : array_like
            The start 12-state (SI).
        step_s : float
            Step in s.
        n_steps : int
            N ≥ 1.
        wind_speed_m_s, wind_direction_rad : float or array_like
            Wind speed (at the shear reference height, m/s) and direction (rad): scalars or N + 1
            samples, piecewise linear in time.
        preloads_m : float or array_like, optional
            A scalar, 6 values or (N + 1) × 6 samples (m), piecewise linear in time.
        method : str, optional
            "rk4" (fixed step) or "cvodes".

        Returns
        -------
        SimulationResult
            Every sample.
        """
        if method not in ("rk4", "cvodes"):
            raise ValueError(f"method must be 'rk4' or 'cvodes', got {method!r}")
        n = _check_run(step_s, n_steps)
        x0 = np.asarray(x0, dtype=float).ravel()
        if x0.shape != (STATE_SIZE,) or not np.all(np.isfinite(x0)):
            raise ValueError(f"x0 must be a finite 12-state, got {x0!r}")
        speed = _speed_series(wind_speed_m_s, n)
        direction = _series("wind_direction_rad", wind_direction_rad, n + 1)
        lc = _series("preloads_m", preloads_m, n + 1, 6)
        samples = np.column_stack([speed, direction, lc])  # (N + 1) × 8
        xa0 = self.augmented_start(x0)
        traj = self.integrate_samples(xa0, samples, step_s, method)
        return self.assemble_result(np.hstack([xa0[:, None], traj]), samples, step_s)

    def simulate_decimated(self, x0, step_s: float, n_steps: int, wind_speed_m_s,
                           wind_direction_rad, preloads_m=0.0, method: str = "rk4",
                           every: int = 1,
                           progress: Callable[[int, int], None] | None = None) -> DecimatedRun:
        """:meth:`simulate`, streamed, keeping every ``every``-th sample whole.

        The run is integrated and evaluated ``_CHUNK`` steps at a time and only every ``every``-th
        sample is kept whole (:class:`DecimatedRun`), so memory stays bounded at any run length. The
        figures are those of :meth:`simulate` bit for bit (same steps, same order).

        Parameters
        ----------
        x0 : array_like
            The start 12-state (SI).
        step_s : float
            Step in s.
        n_steps : int
            N ≥ 1.
        wind_speed_m_s, wind_direction_rad : float or array_like
            Wind speed (at the shear reference height, m/s) and direction (rad): scalars or N + 1
            samples, piecewise linear in time.
        preloads_m : float or array_like, optional
            A scalar, 6 values or (N + 1) × 6 samples (m), piecewise linear in time.
        method : str, optional
            "rk4" (fixed step) or "cvodes".
        every : int, optional
            The stride of the kept samples.
        progress : callable, optional
            ``progress(steps_done, n_steps)`` is called after each chunk.

        Returns
        -------
        DecimatedRun
            The decimated run.
        """
        if method not in ("rk4", "cvodes"):
            raise ValueError(f"method must be 'rk4' or 'cvodes', got {method!r}")
        if not (isinstance(every, int | np.integer) and every >= 1):
            raise ValueError(f"every must be an integer >= 1, got {every!r}")
        n = _check_run(step_s, n_steps)
        x0 = np.asarray(x0, dtype=float).ravel()
        if x0.shape != (STATE_SIZE,) or not np.all(np.isfinite(x0)):
            raise ValueError(f"x0 must be a finite 12-state, got {x0!r}")
        speed = _speed_series(wind_speed_m_s, n)
        direction = _series("wind_direction_rad", wind_direction_rad, n + 1, copy=False)
        lc = _series("preloads_m", preloads_m, n + 1, 6, copy=False)
        stream = RunStream(self, n, step_s, every)
        x = self.augmented_start(x0)
        for start in range(0, n, _CHUNK):
            stop = min(n, start + _CHUNK)
            chunk = np.column_stack([speed[start:stop + 1], direction[start:stop + 1],
                                     lc[start:stop + 1]])  # samples start … stop
            inputs = np.hstack([chunk[:-1], chunk[1:]])
            out = self._integrate(method, x, inputs, step_s)
            if not np.all(np.isfinite(out)):
                first = start + int(np.argmax(~np.all(np.isfinite(out), axis=0)))
                raise NotConvergedError("simulation", f"non-finite state at step {first + 1}",
                                        f"step_s = {step_s} may be too large for the stiffest "
                                        "mode")
            stream.push(start, np.hstack([x[:, None], out]), chunk)
            x = out[:, -1].copy()
            if progress is not None:
                progress(stop, n)
        return stream.result()

    def augmented_start(self, x0) -> np.ndarray:
        """The augmented start of a run from the 12-state ``x0``.

        [x0; u_a = u_min (with the windage actuator); five zero work integrals (J)].

        Parameters
        ----------
        x0 : array_like
            The 12-state (SI).

        Returns
        -------
        numpy.ndarray
            The augmented state.
        """
        act = [self.model.windage_min] if self.n_dynamic > STATE_SIZE else []
        return np.concatenate([np.asarray(x0, dtype=float), act, np.zeros(_N_WORK)])

    def integrate_samples(self, xa0, samples: np.ndarray, step_s: float,
                          method: str = "rk4") -> np.ndarray:
        """Advance the augmented state xa0 over the N steps spanned by ``samples``.

        xa0: 12 states, the actuator's windage where modelled, 5 accumulated works (J);
        :meth:`augmented_start`. Raises NotConvergedError on a non-finite state.

        Parameters
        ----------
        xa0 : array_like
            The augmented start.
        samples : numpy.ndarray
            (N + 1) × 8 inputs: wind speed m/s, direction rad, six preloads m, piecewise linear in
            time.
        step_s : float
            Step in s.
        method : str, optional
            "rk4" or "cvodes".

        Returns
        -------
        numpy.ndarray
            The augmented states after each step (rows × N).
        """
        inputs = np.hstack([samples[:-1], samples[1:]])
        traj = self._integrate(method, np.asarray(xa0, dtype=float), inputs, step_s)
        if not np.all(np.isfinite(traj)):
            first = int(np.argmax(~np.all(np.isfinite(traj), axis=0)))
            raise NotConvergedError("simulation", f"non-finite state at step {first + 1}",
                                    f"step_s = {step_s} may be too large for the stiffest mode")
        return traj

    def assemble_result(self, xa: np.ndarray, samples: np.ndarray,
                        step_s: float) -> SimulationResult:
        """The SimulationResult of an augmented trajectory driven by ``samples``.

        Parameters
        ----------
        xa : numpy.ndarray
            ((12 + 5) × (N + 1)), first column the start.
        samples : numpy.ndarray
            (N + 1) × 8 inputs: wind speed m/s, direction rad, six preloads m, piecewise linear in
            time.
        step_s : float
            Step in s.

        Returns
        -------
        SimulationResult
            Every sample.
        """
        n = xa.shape[1] - 1
        speed, direction, lc = samples[:, 0], samples[:, 1], samples[:, 2:8]
        lc_rate = np.diff(lc, axis=0) / step_s
        lc_rate = np.vstack([lc_rate, lc_rate[-1:]]) if n else np.zeros_like(lc)
        L, Ldot, f, tilt, windage, power, energy = self._evaluate_outputs(
            xa[:self.n_dynamic], lc.T, lc_rate.T, samples[:, :2].T)
        work = xa[self.n_dynamic:]
        return SimulationResult(
            time_s=step_s * np.arange(n + 1), state=xa[:STATE_SIZE].T, wind_speed_m_s=speed,
            wind_direction_rad=direction, windage=windage.ravel(), preloads_m=lc,
            leg_lengths_m=L.T, leg_rates_m_s=Ldot.T, leg_forces_N=f.T, tilt_rad=tilt.ravel(),
            aero_power_W=power[0], pto_power_W=power[1], electrical_power_W=power[2],
            friction_power_W=power[3], preload_power_W=power[4], kinetic_energy_J=energy[0],
            gravity_energy_J=energy[1], leg_potential_energy_J=energy[2], aero_work_J=work[0],
            pto_work_J=work[1], electrical_work_J=work[2], friction_work_J=work[3],
            preload_work_J=work[4])


class _DecimatingSink:
    """What :meth:`StationSimulator.simulate_decimated` keeps of a streamed run: the rows of the
    kept samples, windage and works at every sample, and running extremes (NaN propagates as in
    ``np.max``)."""

    _PER_LEG = ("leg_lengths_m", "leg_rates_m_s", "leg_forces_N")

    def __init__(self, n_steps: int, kept: np.ndarray, step_s: float):
        self.n, self.kept, self.step_s = n_steps, kept, step_s
        self.windage = np.empty(n_steps + 1)
        self.electrical = np.empty(n_steps + 1)
        self.work = np.empty((_N_WORK, n_steps + 1))
        m = kept.size
        self.rows = {f.name: np.empty((m, STATE_SIZE) if f.name == "state" else
                                      (m, 6) if f.name in (*self._PER_LEG, "preloads_m") else m)
                     for f in fields(SimulationResult) if f.name != "time_s"}
        self.extremes = {"tilt": -np.inf, "L_min": np.inf, "L_max": -np.inf, "f": -np.inf,
                         "residual": -np.inf, "l_min": np.inf, "l_max": -np.inf}
        self.mech0 = None

    def add(self, start: int, sim: StationSimulator, xa: np.ndarray, samples: np.ndarray,
            lc_rate: np.ndarray) -> None:
        """Samples ``start`` … ``start + m − 1``: augmented states xa ((12 + 5) × m), their input
        rows (m × 8) and preload rates (m × 6)."""
        m = xa.shape[1]
        L, Ldot, f, tilt, windage, power, energy = sim._evaluate_outputs(
            xa[:sim.n_dynamic], samples[:, 2:8].T, lc_rate.T, samples[:, :2].T)
        work = xa[sim.n_dynamic:]
        self.windage[start:start + m] = windage.ravel()
        self.electrical[start:start + m] = power[2]
        self.work[:, start:start + m] = work
        mech = energy[0] + energy[1] + energy[2]
        if self.mech0 is None:
            self.mech0 = mech[0]
        residual = mech - self.mech0 + work[1] + work[3] - work[4] - work[0]
        ext = self.extremes
        ext["tilt"] = np.maximum(ext["tilt"], np.max(tilt))
        ext["L_min"] = np.minimum(ext["L_min"], L.min())
        ext["L_max"] = np.maximum(ext["L_max"], L.max())
        ext["f"] = np.maximum(ext["f"], np.abs(f).max())
        ext["residual"] = np.maximum(ext["residual"], np.max(np.abs(residual)))
        ext["l_min"] = np.minimum(ext["l_min"], samples[:, 2:8].min())
        ext["l_max"] = np.maximum(ext["l_max"], samples[:, 2:8].max())
        lo, hi = np.searchsorted(self.kept, [start, start + m])
        local = self.kept[lo:hi] - start
        if local.size == 0:
            return
        r = self.rows
        r["state"][lo:hi] = xa[:STATE_SIZE, local].T
        r["wind_speed_m_s"][lo:hi] = samples[local, 0]
        r["wind_direction_rad"][lo:hi] = samples[local, 1]
        r["windage"][lo:hi] = windage[0, local]
        r["preloads_m"][lo:hi] = samples[local, 2:8]
        for name, arr in zip(self._PER_LEG, (L, Ldot, f), strict=True):
            r[name][lo:hi] = arr[:, local].T
        r["tilt_rad"][lo:hi] = tilt[0, local]
        for i, name in enumerate(("aero_power_W", "pto_power_W", "electrical_power_W",
                                  "friction_power_W", "preload_power_W")):
            r[name][lo:hi] = power[i, local]
        for i, name in enumerate(("kinetic_energy_J", "gravity_energy_J",
                                  "leg_potential_energy_J")):
            r[name][lo:hi] = energy[i, local]
        for i, name in enumerate(("aero_work_J", "pto_work_J", "electrical_work_J",
                                  "friction_work_J", "preload_work_J")):
            r[name][lo:hi] = work[i, local]

    def result(self, every: int) -> DecimatedRun:
        samples = SimulationResult(time_s=self.step_s * self.kept, **self.rows)
        ext = self.extremes
        return DecimatedRun(
            samples=samples, every=int(every), step_s=self.step_s, n_steps=self.n,
            windage=self.windage, aero_work_J=self.work[0], pto_work_J=self.work[1],
            electrical_work_J=self.work[2], friction_work_J=self.work[3],
            preload_work_J=self.work[4], tilt_max_rad=float(ext["tilt"]),
            leg_length_min_m=float(ext["L_min"]), leg_length_max_m=float(ext["L_max"]),
            leg_force_abs_max_N=float(ext["f"]),
            energy_balance_residual_abs_max_J=float(ext["residual"]),
            electrical_power_W=self.electrical, preload_min_m=float(ext["l_min"]),
            preload_max_m=float(ext["l_max"]))


class _FullSink:
    """Every sample of a run, assembled into one :class:`SimulationResult` at the end."""

    def __init__(self, sim: StationSimulator, n_steps: int, step_s: float):
        self.sim, self.step_s = sim, step_s
        self.xa = np.empty((sim.n_augmented, n_steps + 1))
        self.samples = np.empty((n_steps + 1, _N_INPUT))

    def add(self, start, sim, xa, samples, lc_rate) -> None:
        m = xa.shape[1]
        self.xa[:, start:start + m] = xa
        self.samples[start:start + m] = samples

    def result(self, every=None) -> SimulationResult:
        return self.sim.assemble_result(self.xa, self.samples, self.step_s)


class RunStream:
    """A run of ``n_steps`` steps handed over in consecutive blocks (:meth:`push`).

    Kept whole (``every`` None: :meth:`result` is the :class:`SimulationResult` of
    :meth:`StationSimulator.assemble_result`) or decimated (``every`` = n: a :class:`DecimatedRun`,
    memory bounded at any run length). Both give the same figures bit for bit: each sample is
    evaluated once, by the same output function, with the forward preload rate of its step (the
    last sample repeats the last step's rate).

    Parameters
    ----------
    sim : StationSimulator
        The simulator whose output function evaluates the samples.
    n_steps : int
        N.
    step_s : float
        Step in s.
    every : int, optional
        The stride of kept samples; None keeps all.
    """

    def __init__(self, sim: StationSimulator, n_steps: int, step_s: float,
                 every: int | None = None):
        self.sim, self.n, self.step_s, self.every = sim, int(n_steps), float(step_s), every
        self.sink = (_FullSink(sim, self.n, self.step_s) if every is None else
                     _DecimatingSink(self.n, np.arange(0, self.n + 1, every), self.step_s))

    def push(self, start: int, xa: np.ndarray, samples: np.ndarray) -> None:
        """Samples ``start`` … ``stop`` = start + m of the run.

        The block's last sample is evaluated with the next block (or here, when stop is the end).

        Parameters
        ----------
        start : int
            Index of the block's first sample.
        xa : numpy.ndarray
            Augmented states (rows × (m + 1)).
        samples : numpy.ndarray
            Their input rows ((m + 1) × 8: wind speed m/s, direction rad, six preloads m).
        """
        last = start + xa.shape[1] - 1 == self.n
        upto = xa.shape[1] if last else xa.shape[1] - 1
        lc_rate = np.diff(samples[:, 2:8], axis=0) / self.step_s
        if last:
            lc_rate = np.vstack([lc_rate, lc_rate[-1:]])
        self.sink.add(start, self.sim, xa[:, :upto], samples[:upto], lc_rate[:upto])

    def result(self) -> SimulationResult | DecimatedRun:
        """The run, once every block is pushed.

        Returns
        -------
        SimulationResult or DecimatedRun
            Whole (``every`` None) or decimated.
        """
        return self.sink.result(self.every)


def _call_buffered(fn: ca.Function, args: list[np.ndarray], results: list[np.ndarray]) -> None:
    """Evaluate ``fn`` reading ``args`` and writing ``results`` in place (column-major numpy
    views), through a CasADi FunctionBuffer: no DM is built or converted."""
    flat_args = [np.ravel(a, order="F") for a in args]
    flat_res = [np.ravel(r, order="F") for r in results]
    for r, f in zip(results, flat_res, strict=True):
        if not np.shares_memory(r, f):
            raise RuntimeError("result views must be column-major contiguous")
    buf, evaluate = fn.buffer()
    for i, a in enumerate(flat_args):
        buf.set_arg(i, memoryview(a))
    for i, r in enumerate(flat_res):
        buf.set_res(i, memoryview(r))
    evaluate()


def rk4_step_function(rhs, n_state: int, n_input: int) -> ca.Function:
    """CasADi Function (x, [in_k; in_k+1], dt) → x_k+1: one classical RK4 step.

    Of ẋ = rhs(x, in(t), in') with the inputs linear in time over the step (in' their constant
    rate).

    Parameters
    ----------
    rhs : callable
        ``rhs(x, inputs, input_rates)`` building SX expressions.
    n_state, n_input : int
        Sizes of x and of the inputs.

    Returns
    -------
    casadi.Function
        The step (dt in s).
    """
    x = ca.SX.sym("x", n_state)
    ends = ca.SX.sym("inputs", 2 * n_input)
    dt = ca.SX.sym("dt")
    start, end = ends[:n_input], ends[n_input:]
    rate = (end - start) / dt

    def f(state, fraction):
        return rhs(state, (1.0 - fraction) * start + fraction * end, rate)

    k1 = f(x, 0.0)
    k2 = f(x + 0.5 * dt * k1, 0.5)
    k3 = f(x + 0.5 * dt * k2, 0.5)
    k4 = f(x + dt * k3, 1.0)
    return ca.Function("rk4_step", [x, ends, dt], [x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)],
                       {"cse": True})


def cvodes_step_function(rhs, n_state: int, n_input: int, reltol: float = 1e-10,
                         abstol: float = 1e-12) -> ca.Function:
    """As :func:`rk4_step_function`, integrated by CasADi's ``integrator('cvodes')``.

    BDF, adaptive, in the normalised step time τ = (t − t_k)/dt ∈ [0, 1].

    Parameters
    ----------
    rhs : callable
        ``rhs(x, inputs, input_rates)`` building SX expressions.
    n_state, n_input : int
        Sizes of x and of the inputs.
    reltol, abstol : float, optional
        CVODES tolerances.

    Returns
    -------
    casadi.Function
        The step (dt in s).
    """
    x = ca.SX.sym("x", n_state)
    par = ca.SX.sym("par", 2 * n_input + 1)
    tau = ca.SX.sym("tau")
    start, end, dt = par[:n_input], par[n_input:2 * n_input], par[2 * n_input]
    ode = dt * rhs(x, (1.0 - tau) * start + tau * end, (end - start) / dt)
    integ = ca.integrator("cvodes_step", "cvodes", {"x": x, "p": par, "t": tau, "ode": ode},
                          0.0, 1.0, {"abstol": abstol, "reltol": reltol})
    x_mx = ca.MX.sym("x", n_state)
    ends_mx = ca.MX.sym("inputs", 2 * n_input)
    dt_mx = ca.MX.sym("dt")
    xf = integ(x0=x_mx, p=ca.vertcat(ends_mx, dt_mx))["xf"]
    return ca.Function("cvodes_step", [x_mx, ends_mx, dt_mx], [xf])


def simulate_planar(model: StationModel, alpha_rad: float, s0, step_s: float, n_steps: int,
                    wind_speed_m_s, preloads_m=0.0, windage_law: WindageLaw | None = None):
    """RK4 run of the planar model (:mod:`sailopt.physics.planar`) in the plane of α.

    Inputs as in :meth:`StationSimulator.simulate`.

    Parameters
    ----------
    model : StationModel
        The station.
    alpha_rad : float
        Wind direction in rad.
    s0 : array_like
        Planar start state (6, SI).
    step_s : float
        Step in s.
    n_steps : int
        N.
    wind_speed_m_s : float or array_like
        V in m/s (scalar or N + 1 samples).
    preloads_m : float or array_like, optional
        Preloads in m.
    windage_law : callable, optional
        The windage law (default constant 1).

    Returns
    -------
    time_s : numpy.ndarray
        (N + 1) in s.
    states : numpy.ndarray
        (N + 1) × 6, SI.
    """
    law = windage_law or constant_windage_law(1.0)
    n = _check_run(step_s, n_steps)
    s0 = np.asarray(s0, dtype=float).ravel()
    if s0.shape != (PLANAR_STATE_SIZE,) or not np.all(np.isfinite(s0)):
        raise ValueError(f"s0 must be a finite planar state of 6 entries, got {s0!r}")
    speed = _speed_series(wind_speed_m_s, n)
    lc = _series("preloads_m", preloads_m, n + 1, 6)

    def rhs(s, inputs, _rates):
        wind = ca.vertcat(inputs[0], alpha_rad)
        u = law(model, planar_motion(alpha_rad, s), wind)
        return planar_state_derivative(model, alpha_rad, s, ca.vertcat(u, inputs[1:7]),
                                       inputs[0])

    step = rk4_step_function(rhs, PLANAR_STATE_SIZE, 7).mapaccum("simulate_planar", n)
    samples = np.column_stack([speed, lc])
    traj = step(s0, np.hstack([samples[:-1], samples[1:]]).T, ca.DM.ones(1, n) * step_s)
    return step_s * np.arange(n + 1), np.hstack([s0[:, None], np.asarray(traj)]).T


def _check_run(step_s, n_steps) -> int:
    if not (isinstance(n_steps, int | np.integer) and n_steps >= 1):
        raise ValueError(f"n_steps must be an integer >= 1, got {n_steps!r}")
    if not (math.isfinite(step_s) and step_s > 0):
        raise ValueError(f"step_s must be finite and > 0 s, got {step_s!r}")
    return int(n_steps)


def _speed_series(wind_speed_m_s, n: int) -> np.ndarray:
    speed = _series("wind_speed_m_s", wind_speed_m_s, n + 1)
    if np.any(speed < 0):
        raise ValueError(f"wind_speed_m_s must be >= 0 m/s, got minimum {speed.min()!r}")
    return speed


def static_equilibrium(model: StationModel, preloads_m=0.0, wind_speed_m_s: float = 0.0,
                       wind_direction_rad: float = 0.0, windage: float = 1.0, guess=None,
                       tolerance_N: float | None = None) -> np.ndarray:
    """State at rest (12; zero velocities) where gravity, the legs and the steady aero force balance.

    The six statics equations Σ wrench = 0 (seed 000 eq. 18 with the weight and the wind load),
    solved for [p; rpy] by CasADi's Newton rootfinder from ``guess``. Raises NotConvergedError if
    the residual stays above ``tolerance_N``.

    Parameters
    ----------
    model : StationModel
        The station.
    preloads_m : float or array_like, optional
        Preloads l_c in m.
    wind_speed_m_s : float, optional
        V in m/s.
    wind_direction_rad : float, optional
        α in rad.
    windage : float, optional
        u (-).
    guess : array_like, optional
        12-state or pose 6 (default the home pose).
    tolerance_N : float, optional
        Residual tolerance in N and N·m (default 1e-9 × weight).

    Returns
    -------
    numpy.ndarray
        The 12-state (SI).
    """
    if not isinstance(model, StationModel):
        raise ValueError(f"model must be a StationModel, got {model!r}")
    if not (math.isfinite(wind_speed_m_s) and wind_speed_m_s >= 0):
        raise ValueError(f"wind_speed_m_s must be finite and >= 0 m/s, got {wind_speed_m_s!r}")
    controls = controls_vector(windage, preloads_m)
    effective_windage(model, windage, wind_speed_m_s)
    weight = model.mass.mass_kg * GRAVITY_M_S2
    tol = 1e-9 * weight if tolerance_N is None else float(tolerance_N)
    if guess is None:
        q0 = np.concatenate([model.geometry.home_position_m, np.zeros(3)])
    else:
        q0 = np.asarray(guess, dtype=float).ravel()[:6]
        if q0.shape != (6,) or not np.all(np.isfinite(q0)):
            raise ValueError(f"guess must be a finite pose [p; rpy] or 12-state, got {guess!r}")
    q = ca.SX.sym("q", 6)
    zero = ca.SX.zeros(3)
    motion = BodyMotion(q[0:3], rotation_from_rpy(q[3], q[4], q[5]), zero, zero)
    wind = np.array([wind_speed_m_s, wind_direction_rad])
    residual = body_loads(model, motion, controls, wind).total
    G = ca.Function("statics", [q], [residual])
    solver = ca.rootfinder("statics_newton", "newton", G,
                           {"abstol": tol, "max_iter": 100, "error_on_fail": False})
    q_sol = np.asarray(solver(q0)).ravel()
    res = float(np.max(np.abs(np.asarray(G(q_sol)))))
    if not (np.all(np.isfinite(q_sol)) and res <= tol):
        raise NotConvergedError("static equilibrium", f"residual {res:.3g} > {tol:.3g}",
                                f"pose {q_sol!r}")
    return np.concatenate([q_sol, np.zeros(6)])
