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
The steps are built in :mod:`sailopt.problems.step_functions`; a run's record is a
:class:`~sailopt.problems.simulation_result.SimulationResult` or, streamed through a
:class:`~sailopt.problems.run_stream.RunStream`, a
:class:`~sailopt.problems.simulation_result.DecimatedRun`.

The windage is a control law: a CasADi-compatible function ``law(model, motion, wind)`` of the
body motion (:class:`~sailopt.physics.dynamics.BodyMotion`) and the wind, e.g.
:func:`~sailopt.problems.windage_laws.in_phase_windage_law` (the laws are in
:mod:`sailopt.problems.windage_laws`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import casadi as ca
import numpy as np

from sailopt.errors import NotConvergedError
from sailopt.physics.body import GRAVITY_M_S2
from sailopt.physics.dynamics import (
    STATE_SIZE,
    BodyMotion,
    StationModel,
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
from sailopt.physics.rotations import rotation_from_rpy, tilt_angle_rad
from sailopt.problems.jit import compiled as jit_compiled
from sailopt.problems.run_stream import RunStream
from sailopt.problems.simulation_result import N_INPUT, N_WORK, DecimatedRun, SimulationResult
from sailopt.problems.step_functions import call_buffered, cvodes_step_function, rk4_step_function
from sailopt.problems.windage_laws import (  # noqa: F401 (one re-exported name)
    WindageLaw,
    constant_windage_law,
    in_phase_windage_law,  # re-exported: bench/simulation reads it here
    windage_actuator_rate,
)

_CHUNK = 2000  # steps per mapaccum call: building one for 10⁵ steps costs more than running it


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
        self.n_augmented = self.n_dynamic + N_WORK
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
        self._rk4 = rk4_step_function(self._rhs, self.n_augmented, N_INPUT)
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
            call_buffered(self._accumulator(method, stop - start),
                           [x, ins[:, start:stop], dts[:, start:stop]], [out[:, start:stop]])
            x = out[:, stop - 1].copy()
        return out

    def evaluate_outputs(self, *columns: np.ndarray) -> list[np.ndarray]:
        """The output function on every sample, in chunks served by cached maps.

        Parameters
        ----------
        *columns : numpy.ndarray
            The output function's inputs, one column per sample: the dynamic states (12, or 13
            with the windage actuator), the preloads l_c (6, m), their rates (6, m/s) and the
            wind [V (m/s), α (rad)].

        Returns
        -------
        list of numpy.ndarray
            Per sample: leg lengths (6, m), rates (6, m/s), forces (6, N), tilt (rad), windage
            (-), the five power flows (W) and the three energies (J).
        """
        n = columns[0].shape[1]
        cols = [np.asfortranarray(c, dtype=float) for c in columns]
        outs = [np.empty((self.outputs.size1_out(i), n), order="F")
                for i in range(self.outputs.n_out())]
        for start in range(0, n, _CHUNK):
            stop = min(n, start + _CHUNK)
            key = ("outputs", stop - start)
            if key not in self._accumulated:
                self._accumulated[key] = self.outputs.map(stop - start)
            call_buffered(self._accumulated[key], [c[:, start:stop] for c in cols],
                           [o[:, start:stop] for o in outs])
        return outs

    def _accumulator(self, method: str, n_steps: int) -> ca.Function:
        key = (method, n_steps)
        if key not in self._accumulated:
            if method == "rk4":
                step = self._rk4
            else:
                if self._cvodes is None:
                    self._cvodes = cvodes_step_function(self._rhs, self.n_augmented, N_INPUT)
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
        return np.concatenate([np.asarray(x0, dtype=float), act, np.zeros(N_WORK)])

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
        L, Ldot, f, tilt, windage, power, energy = self.evaluate_outputs(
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
