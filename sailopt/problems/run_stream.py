"""A station run handed over in consecutive blocks (:class:`RunStream`): kept whole or decimated,
with the same figures bit for bit (:meth:`StationSimulator.simulate_decimated
<sailopt.problems.simulation.StationSimulator.simulate_decimated>` and the closed loop).
"""

from __future__ import annotations

from dataclasses import fields
from typing import Protocol

import numpy as np

from sailopt.physics.dynamics import STATE_SIZE
from sailopt.problems.simulation_result import N_INPUT, N_WORK, DecimatedRun, SimulationResult


class _Simulator(Protocol):
    """The simulator a run stream reads: a :class:`~sailopt.problems.simulation.StationSimulator`
    (imported by none of this module, which the simulator imports)."""

    n_dynamic: int
    n_augmented: int

    def evaluate_outputs(self, *columns: np.ndarray) -> list[np.ndarray]:
        """The output function on every sample (:meth:`StationSimulator.evaluate_outputs`)."""

    def assemble_result(self, xa: np.ndarray, samples: np.ndarray,
                        step_s: float) -> SimulationResult:
        """Every sample of a trajectory (:meth:`StationSimulator.assemble_result`)."""


class _DecimatingSink:
    """What :meth:`StationSimulator.simulate_decimated` keeps of a streamed run: the rows of the
    kept samples, windage and works at every sample, and running extremes (NaN propagates as in
    ``np.max``)."""

    _PER_LEG = ("leg_lengths_m", "leg_rates_m_s", "leg_forces_N")

    def __init__(self, n_steps: int, kept: np.ndarray, step_s: float):
        self.n, self.kept, self.step_s = n_steps, kept, step_s
        self.windage = np.empty(n_steps + 1)
        self.electrical = np.empty(n_steps + 1)
        self.work = np.empty((N_WORK, n_steps + 1))
        m = kept.size
        self.rows = {f.name: np.empty((m, STATE_SIZE) if f.name == "state" else
                                      (m, 6) if f.name in (*self._PER_LEG, "preloads_m") else m)
                     for f in fields(SimulationResult) if f.name != "time_s"}
        self.extremes = {"tilt": -np.inf, "L_min": np.inf, "L_max": -np.inf, "f": -np.inf,
                         "residual": -np.inf, "l_min": np.inf, "l_max": -np.inf}
        self.mech0 = None

    def add(self, start: int, sim: _Simulator, xa: np.ndarray, samples: np.ndarray,
            lc_rate: np.ndarray) -> None:
        """Samples ``start`` … ``start + m − 1``: augmented states xa ((12 + 5) × m), their input
        rows (m × 8) and preload rates (m × 6)."""
        m = xa.shape[1]
        L, Ldot, f, tilt, windage, power, energy = sim.evaluate_outputs(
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

    def __init__(self, sim: _Simulator, n_steps: int, step_s: float):
        self.sim, self.step_s = sim, step_s
        self.xa = np.empty((sim.n_augmented, n_steps + 1))
        self.samples = np.empty((n_steps + 1, N_INPUT))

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

    def __init__(self, sim: _Simulator, n_steps: int, step_s: float,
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
