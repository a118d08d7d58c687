"""What fixes the design NLP's graph (:class:`DesignSpec`), the site that enters it as its
parameter (:class:`Site`), and the names, units and scales of its variables and limits."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import astuple, dataclass, fields, replace

import casadi as ca
import numpy as np

from sailopt.physics.platform_symmetry import symmetric_wind_direction_rad
from sailopt.physics.station import DESIGN_UNITS, TiltTerms
from sailopt.physics.tilt import ModelConstants

from .layout import VariableLayout, periodic_bin_variables

_NOMINAL = {"outer_diameter_m": 5.0, "inner_diameter_m": 1.0, "section_height_m": 0.5,
            "mast_length_m": 10.0, "upper_side_m": 1.0, "lower_side_m": 2.0,
            "platform_height_m": 1.0, "stiffness_N_m": 1e5, "damping_N_s_m": 1e3,
            "leg_force_design_N": 1e5, "leg_force_static_N": 1e4, "leg_rate_max_m_rad": 1.0,
            "leg_length_closed_m": 1.0, "leg_length_open_m": 1.0}
DESIGN_VARIABLES = tuple((name, unit, _NOMINAL[name]) for name, unit in DESIGN_UNITS.items())
"""(name, unit, nominal value: the scale of the NLP variable) of the design values, in
:class:`~sailopt.physics.station.Design` field order."""
DESIGN_NAMES = [n for n, _, _ in DESIGN_VARIABLES]
BIN_VARIABLES = (("amplitude_rad", "rad", 0.1), ("windage", "-", 1.0), ("preload_m", "m", 0.05))
"""One wind bin's variables of the quasi-static model: amplitude β_j, windage u_j, preload s_j."""
LIMITS = ("leg_length_min_m", "leg_length_max_m", "cylinder_dead_length_m",
          "leg_sampling_margin_m", "spring_stroke_m",
          "condition_number_max", "rest_tilt_eigenvalue_min_rad2_s2",
          "cost_budget", "aep_min_J", "mass_max_kg")
OBJECTIVES = ("aep", "cost", "peak_leg_force")
OBJECTIVE_UNITS = {"aep": "J", "cost": "cost units", "peak_leg_force": "N"}
POWER_MODELS = ("quasi_static", "periodic")
AERO_OBJECTIVES = ("nominal", "expected", "worst_case")
"""Over what the AEP objective is taken: the nominal aerodynamics, the mean over the
aerodynamic scenarios (``aero_scenarios``, equally likely) or their smooth minimum."""
SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
AEP_SCALE_J = 1e8
COST_SCALE = 1e4
FORCE_SCALE_N = 1e5


def status_of(return_status: str) -> str:
    """sailopt's status of an IPOPT return status: "optimal" only for success (or IPOPT's
    acceptable level); "infeasible" when IPOPT says so; "not_converged" for everything else
    (iteration limit, restoration failure, invalid numbers, ...)."""
    if return_status in SUCCESS:
        return "optimal"
    return "infeasible" if "Infeasible" in return_status else "not_converged"


@dataclass(frozen=True)
class Site:
    """The site as the design NLP's parameter (numbers, or CasADi symbols inside the NLP).

    Parameters
    ----------
    air_density_kg_m3 : float
        ρ (kg/m³).
    wind_scale_m_s : float
        The wind distribution's first parameter (m/s): the mean (Rayleigh) or the scale
        (Weibull), at the shear's reference height.
    wind_shape : float
        The Weibull shape k (-); unused (0) for Rayleigh.
    survival_wind_m_s : float
        The survival wind V_e50 at the reference height (m/s), the folded sail's load case.
    load_factor : float
        Safety factor γ on the survival load (-).
    windage_rate_max_per_s : float
        The windage actuator's largest rate (1/s).
    """

    air_density_kg_m3: object
    wind_scale_m_s: object
    wind_shape: object
    survival_wind_m_s: object
    load_factor: object
    windage_rate_max_per_s: object

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The entries of :meth:`vector`, in order."""
        return tuple(f.name for f in fields(cls))

    def vector(self) -> np.ndarray:
        """The parameter vector p of the NLP (floats, :meth:`names` order)."""
        values = np.array([float(v) for v in astuple(self)], dtype=float)
        if not np.all(np.isfinite(values)):
            raise ValueError(f"site values must be finite, got {self!r}")
        return values

    @classmethod
    def from_vector(cls, p) -> Site:
        """A site from its vector (numbers or a CasADi vector's entries)."""
        return cls(*(p[i] for i in range(len(fields(cls)))))

    @classmethod
    def symbols(cls) -> tuple[Site, ca.SX]:
        """(site of CasADi symbols, the symbol vector p) for building the NLP."""
        p = ca.SX.sym("p", len(fields(cls)))
        return cls.from_vector(p), p

    @classmethod
    def of(cls, value: Site | Sequence[float]) -> Site:
        """``value`` if it is a Site, else the site of a parameter vector (:meth:`names` order)."""
        if isinstance(value, Site):
            return value
        arr = np.asarray(value, dtype=float)
        if arr.shape != (len(fields(cls)),) or not np.all(np.isfinite(arr)):
            raise ValueError(f"params must be {len(fields(cls))} finite values "
                             f"{cls.names()}, got {value!r}")
        return cls.from_vector([float(v) for v in arr])


PARAMETERS = Site.names()


@dataclass(frozen=True)
class DesignSpec:
    """What fixes the NLP's graph. ``distribution``: "rayleigh" (p: mean, unused) or "weibull"
    (p: scale m/s, shape); ``tilt_limit_rad`` the study's β (poses sampled at ±β);
    ``operating_wind_max_m_s`` the wind of the quasi-static pose loads (sail open);
    ``aero_scenarios`` the named aerodynamic scenarios (:mod:`sailopt.physics.aero_scenarios`,
    the nominal one first) over which ``aero_objective`` takes the AEP ("expected": their
    mean, "worst_case": their smooth minimum of width ``worst_case_smoothing_J``, J)."""

    n_sails: int
    bin_speeds_m_s: tuple[float, ...]
    tilt_limit_rad: float
    distribution: str = "rayleigh"
    n_alpha: int = 6
    objective: str = "aep"
    operating_wind_max_m_s: float | None = None
    constants: ModelConstants = ModelConstants()
    hours_per_year: float = 8760.0
    max_iterations: int = 1000
    power_model: str = "quasi_static"
    n_intervals: int = 16
    degree: int = 3
    node_margin: float = 0.01
    floquet_radius: float = 0.97
    aero_scenarios: tuple[str, ...] = ()
    aero_objective: str = "nominal"
    worst_case_smoothing_J: float = 1e4

    def __post_init__(self):
        if isinstance(self.n_sails, bool) or not isinstance(self.n_sails, int) or self.n_sails < 1:
            raise ValueError(f"n_sails must be an integer >= 1, got {self.n_sails!r}")
        v = np.asarray(self.bin_speeds_m_s, dtype=float)
        if v.size < 2 or not np.all(np.isfinite(v)) or v[0] <= 0 or np.any(np.diff(v) <= 0):
            raise ValueError(f"bin_speeds_m_s must be >= 2 increasing speeds > 0 m/s, got {v}")
        if not 0.0 < self.tilt_limit_rad < 0.5 * math.pi:
            raise ValueError(f"tilt_limit_rad must lie in (0, π/2), got {self.tilt_limit_rad!r}")
        if self.distribution not in ("rayleigh", "weibull"):
            raise ValueError(f"distribution must be 'rayleigh' or 'weibull', got "
                             f"{self.distribution!r}")
        if self.objective not in OBJECTIVES:
            raise ValueError(f"objective must be one of {OBJECTIVES}, got {self.objective!r}")
        if isinstance(self.n_alpha, bool) or not isinstance(self.n_alpha, int) or self.n_alpha < 3:
            raise ValueError(f"n_alpha must be an integer >= 3, got {self.n_alpha!r}")
        if self.power_model not in POWER_MODELS:
            raise ValueError(f"power_model must be one of {POWER_MODELS}, got "
                             f"{self.power_model!r}")
        if not 0.0 < self.floquet_radius < 1.0:
            raise ValueError(f"floquet_radius must lie in (0, 1), got {self.floquet_radius!r}")
        if not 0.0 <= self.node_margin < 0.5:
            raise ValueError(f"node_margin must lie in [0, 0.5), got {self.node_margin!r}")
        if self.aero_objective not in AERO_OBJECTIVES:
            raise ValueError(f"aero_objective must be one of {AERO_OBJECTIVES}, got "
                             f"{self.aero_objective!r}")
        if self.robust and (self.periodic or len(self.aero_scenarios) < 1
                            or self.constants.aero_model != "fitted"):
            raise ValueError("aero_objective expected/worst_case needs the quasi-static power "
                             "model, the fitted aerodynamic model and its scenarios")
        if not (math.isfinite(self.worst_case_smoothing_J) and self.worst_case_smoothing_J > 0):
            raise ValueError(f"worst_case_smoothing_J must be > 0 J, got "
                             f"{self.worst_case_smoothing_J!r}")
        for name, low in (("n_intervals", 4), ("degree", 1)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")

    @property
    def n_bins(self) -> int:
        return len(self.bin_speeds_m_s)

    @property
    def alphas_rad(self) -> list[float]:
        return [2.0 * math.pi * i / self.n_alpha for i in range(self.n_alpha)]

    @property
    def row_alphas_rad(self) -> list[float]:
        """The sampled directions that the pose and survival rows need: each α folded into
        [π/6, π/2] by the platform's symmetry (platform_symmetry.symmetric_wind_direction_rad),
        duplicates dropped. Every leg at a folded direction stands for a leg at each of its
        images, so the rows constrain exactly what rows at all ``alphas_rad`` would."""
        return sorted({round(symmetric_wind_direction_rad(a), 12) for a in self.alphas_rad})

    @property
    def periodic(self) -> bool:
        return self.power_model == "periodic"

    def bin_variables(self) -> list[tuple[str, str, float]]:
        """(name, unit, scale) of one bin's variables under the power model."""
        if self.periodic:
            return periodic_bin_variables(self.n_intervals, self.degree)
        return list(BIN_VARIABLES)

    @property
    def robust(self) -> bool:
        """True when the objective is over several aerodynamic scenarios (``aero_objective``
        "expected" or "worst_case"): the NLP then holds a copy of every bin's cycle per extra
        scenario (:mod:`.robust`)."""
        return self.aero_objective != "nominal"

    def layout(self) -> VariableLayout:
        """The named layout of the decision vector: the design values, then each bin's block
        (one copy of the bins per aerodynamic scenario of a robust NLP)."""
        copies = len(self.aero_scenarios) if self.robust else 1
        return VariableLayout(DESIGN_VARIABLES, self.bin_variables(), self.n_bins, copies)


def qs_spec(spec: DesignSpec) -> DesignSpec:
    """The quasi-static twin of a spec (same structure otherwise)."""
    return replace(spec, power_model="quasi_static")


def tilt_terms_of(outputs: dict, stall_angle_rad: float | None = None) -> TiltTerms:
    """The numeric tilt terms of a model evaluation (:meth:`DesignNLP.evaluate`'s outputs);
    ``stall_angle_rad`` overrides the evaluated stall angle (the aerodynamic model's: β_M under
    the seeds' stall model)."""
    beta_m = outputs["stall_angle_rad"] if stall_angle_rad is None else stall_angle_rad
    return TiltTerms(
        inertia_kg_m2=outputs["inertia_kg_m2"], stiffness_Nm_rad=outputs["tilt_stiffness_Nm_rad"],
        damping_Nms_rad=outputs["tilt_damping_Nms_rad"],
        friction_work_per_rad_J=4.0 * outputs["tilt_friction_Nm"],
        friction_moment_Nm=outputs["tilt_friction_Nm"], arm_m=outputs["arm_m"],
        area_m2=outputs["planform_area_m2"], aspect_ratio=outputs["aspect_ratio"],
        stall_angle_rad=beta_m, leg_rate_norm_m_rad=outputs["leg_rate_norm_m_rad"])
