"""The records of a station run (:class:`~sailopt.problems.simulation.StationSimulator`): every
sample whole (:class:`SimulationResult`) or a long run kept every n-th sample with its figures at
full resolution (:class:`DecimatedRun`).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from sailopt.physics.dynamics import STATE_NAMES

N_WORK = 5
"""Work integrals a run carries as extra states: aero, PTO, electrical, friction, preload (J)."""
N_INPUT = 8
"""Input columns of a run's samples: wind [V (m/s), α (rad)] and six preloads (m)."""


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
