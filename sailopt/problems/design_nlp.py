"""The quasi-static design NLP (IPOPT, exact derivatives), built once per structure and re-solved.

Structure (:class:`DesignSpec`: n_sails, wind bins, distribution kind, tilt limit β, wind
directions sampled, objective, model constants) fixes the CasADi graph; the site (ρ, the
distribution's parameters, the survival wind and load factor) enters as the parameter vector p;
limits and variable bounds enter as lbx/ubx/lbg/ubg. So a sweep re-solves the same solver object,
warm-started from x0, lam_x0, lam_g0 with IPOPT's ``warm_start_init_point``.

Variables (physical units, scaled by the nominal values of :data:`DESIGN_VARIABLES`): D, d, h,
mast length, platform a, b, H, spring k (common), PTO damping c (per leg), the leg design force
F_des (the rating used), the static leg-force envelope F_qs, the largest tilt leg rate
G ≥ |∂L_i/∂φ| (m/rad); per bin the amplitude β_j, windage u_j and preload s_j. Constraint rows
are divided by a stated unit scale and every row has a name (:attr:`DesignNLP.row_names`).
Physics: :mod:`sailopt.problems.design_model`.
"""

from __future__ import annotations

import math
import re
import time
from collections.abc import Callable
from dataclasses import dataclass, field, fields, replace
from functools import partial

import casadi as ca
import numpy as np

from sailopt import backend as bk
from sailopt.errors import NotConvergedError
from sailopt.physics import platform as pf
from sailopt.physics import platform_symmetry as symmetry
from sailopt.physics import sail as sailmod
from sailopt.physics import wind
from sailopt.physics.body import GRAVITY_M_S2
from sailopt.physics.rotations import tilt_rotation

from . import design_model as dm
from . import design_periodic as dp
from . import portable

# name, unit, nominal value (the scale of the NLP variable)
DESIGN_VARIABLES = (
    ("outer_diameter_m", "m", 5.0), ("inner_diameter_m", "m", 1.0),
    ("section_height_m", "m", 0.5), ("mast_length_m", "m", 10.0), ("upper_side_m", "m", 1.0),
    ("lower_side_m", "m", 2.0), ("platform_height_m", "m", 1.0),
    ("stiffness_N_m", "N/m", 1e5), ("damping_N_s_m", "N·s/m", 1e3),
    ("leg_force_design_N", "N", 1e5), ("leg_force_static_N", "N", 1e4),
    ("leg_rate_max_m_rad", "m/rad", 1.0),
    ("leg_length_closed_m", "m", 1.0), ("leg_length_open_m", "m", 1.0),
)
BIN_VARIABLES = (("amplitude_rad", "rad", 0.1), ("windage", "-", 1.0), ("preload_m", "m", 0.05))
PARAMETERS = ("air_density_kg_m3", "distribution_1", "distribution_2", "survival_wind_m_s",
              "load_factor", "windage_rate_max_per_s")
LIMITS = ("leg_length_min_m", "leg_length_max_m", "cylinder_dead_length_m",
          "leg_sampling_margin_m", "spring_stroke_m",
          "condition_number_max", "rest_tilt_eigenvalue_min_rad2_s2",
          "cost_budget", "aep_min_J", "mass_max_kg")
OBJECTIVES = ("aep", "cost", "peak_leg_force")
OBJECTIVE_UNITS = {"aep": "J", "cost": "cost units", "peak_leg_force": "N"}
POWER_MODELS = ("quasi_static", "periodic")
SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
AEP_SCALE_J = 1e8
COST_SCALE = 1e4
FORCE_SCALE_N = 1e5
_FORCE_ROW_N = 1e4
_WORK_ROW_J = 100.0


def status_of(return_status: str) -> str:
    """sailopt's status of an IPOPT return status: "optimal" only for success (or IPOPT's
    acceptable level); "infeasible" when IPOPT says so; "not_converged" for everything else
    (iteration limit, restoration failure, invalid numbers, ...)."""
    if return_status in SUCCESS:
        return "optimal"
    return "infeasible" if "Infeasible" in return_status else "not_converged"


@dataclass(frozen=True)
class DesignSpec:
    """What fixes the NLP's graph. ``distribution``: "rayleigh" (p: mean, unused) or "weibull"
    (p: scale m/s, shape); ``tilt_limit_rad`` the study's β (poses sampled at ±β);
    ``operating_wind_max_m_s`` the wind of the quasi-static pose loads (sail open)."""

    n_sails: int
    bin_speeds_m_s: tuple[float, ...]
    tilt_limit_rad: float
    distribution: str = "rayleigh"
    n_alpha: int = 6
    objective: str = "aep"
    operating_wind_max_m_s: float | None = None
    constants: dm.ModelConstants = dm.ModelConstants()
    hours_per_year: float = 8760.0
    max_iterations: int = 1000
    power_model: str = "quasi_static"
    n_intervals: int = 16
    degree: int = 3
    node_margin: float = 0.01
    floquet_radius: float = 0.97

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
        [π/6, π/2] by the platform's symmetry (design_model.symmetric_wind_direction_rad),
        duplicates dropped. Every leg at a folded direction stands for a leg at each of its
        images, so the rows constrain exactly what rows at all ``alphas_rad`` would."""
        return sorted({round(dm.symmetric_wind_direction_rad(a), 12) for a in self.alphas_rad})

    @property
    def periodic(self) -> bool:
        return self.power_model == "periodic"

    def bin_variables(self) -> list[tuple[str, str, float]]:
        """(name, unit, scale) of one bin's variables under the power model."""
        if self.periodic:
            return dp.bin_layout(self.n_intervals, self.degree)
        return list(BIN_VARIABLES)


@dataclass
class DesignSolution:
    """One solve. ``status``: "optimal", "infeasible" or "not_converged"; ``x`` the physical
    variables; ``rows`` (name, value, lower, upper, unit) of every constraint at ``x``."""

    status: str
    return_status: str
    iterations: int
    wall_time_s: float
    objective_value: float
    x: np.ndarray
    x_names: list[str]
    lam_x: np.ndarray
    lam_g: np.ndarray
    x_scaled: np.ndarray
    rows: list[tuple[str, float, float, float, str]]
    outputs: dict[str, np.ndarray]
    sensitivities: list[dict] = field(default_factory=list)
    stages: list[dict] = field(default_factory=list)
    n_sails: int = 1
    history: dict = field(default_factory=dict)  # IPOPT per-iteration obj, inf_pr, inf_du
    quasi_static: DesignSolution | None = None  # periodic model: the homotopy's first stage
    starts: list[dict] = field(default_factory=list)  # multi-start: every start's end

    @property
    def ok(self) -> bool:
        return self.status == "optimal"

    def value(self, name: str) -> float:
        return float(self.x[self.x_names.index(name)])

    def to_dict(self) -> dict:
        """JSON-safe and exact (:mod:`portable`): a start solved on a Dask worker or stored as
        a point file comes back as the same solution (:meth:`from_dict`)."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out["quasi_static"] = None if self.quasi_static is None else self.quasi_static.to_dict()
        return portable.encode(out)

    @classmethod
    def from_dict(cls, data: dict) -> DesignSolution:
        d = portable.decode(data)
        d["rows"] = [tuple(r) for r in d["rows"]]
        qs = d.pop("quasi_static")
        return cls(**d, quasi_static=None if qs is None else cls.from_dict(qs))

    def violations(self, tol: float = 1e-6) -> list[tuple[str, float]]:
        """(name, violation in the row's unit), largest relative first."""
        out = []
        for name, v, lo, hi, _unit in self.rows:
            scale = max(1.0, abs(lo) if math.isfinite(lo) else 0.0,
                        abs(hi) if math.isfinite(hi) else 0.0)
            excess = max(lo - v, v - hi, 0.0)
            if excess > tol * scale:
                out.append((name, excess, excess / scale))
        return [(n, e) for n, e, _ in sorted(out, key=lambda t: -t[2])]


class _Rows:
    def __init__(self):
        self.names, self.exprs, self.lower, self.upper, self.units, self.scales = ([] for _ in
                                                                                   range(6))

    def add(self, name, expr, lower, upper, unit, scale, per_node: int | None = None,
            node_word: str = "node", sides=(" (upper side)", " (lower side)")):
        """One named row family; a vector expression becomes one row per entry, named by
        side (2 entries, ``sides``), by node (``per_node`` blocks of all nodes stacked one
        side after the other; ``node_word`` names the index) or by index."""
        n = expr.numel() if hasattr(expr, "numel") else 1
        if per_node:
            m = n // per_node
            labels = sides if per_node == 2 else tuple(f" [{i}]" for i in range(per_node))
            name = [f"{name}, {node_word} {i % m}{labels[i // m]}" for i in range(n)]
        elif n == 2:
            name = [name + sides[0], name + sides[1]]
        elif n > 2:
            name = [f"{name} [{i}]" for i in range(n)]
        self.names.append(name)
        self.exprs.append(expr)
        self.lower.append(lower)
        self.upper.append(upper)
        self.units.append(unit)
        self.scales.append(float(scale))


def _variable_names(spec: DesignSpec) -> list[str]:
    names = [n for n, _, _ in DESIGN_VARIABLES]
    for j in range(spec.n_bins):
        names += [f"bin{j}_{n}" for n, _, _ in spec.bin_variables()]
    return names


def _variable_scales(spec: DesignSpec) -> np.ndarray:
    return np.array([s for _, _, s in DESIGN_VARIABLES]
                    + [s for _ in range(spec.n_bins) for _, _, s in spec.bin_variables()])


def bin_slices(spec: DesignSpec) -> list[slice]:
    """Each bin's slice of the variable vector."""
    nb, m = len(DESIGN_VARIABLES), len(spec.bin_variables())
    return [slice(nb + m * j, nb + m * (j + 1)) for j in range(spec.n_bins)]


_BIN_PREFIX = re.compile(r"^bin\d+_(?:[nk]\d+_)?")


def base_name(name: str) -> str:
    """The bounds key of a variable: the name without its bin, node or interval prefix."""
    return _BIN_PREFIX.sub("", name)


def _wrench(force, moment_arm_aero, f_aero, weight_arm, weight):
    return ca.vertcat(force, ca.cross(moment_arm_aero, f_aero) + ca.cross(weight_arm, weight))


def _quasi_static_bins(spec: DesignSpec, t: dict, xb: list, rho, rows: _Rows,
                       k: dm.ModelConstants):
    """Rows and outputs of the quasi-static cycle of every bin (design_model.cycle); ``xb[j]``
    = (β_j, u_j, s_j). Returns (power list, outputs dict of per-bin lists)."""
    powers, outs = [], {key: [] for key in (
        "power_W", "power_raw_W", "drag_bound_W", "drag_coefficient_max",
        "work_open_J", "work_vented_J", "work_friction_J", "work_pto_J", "mean_moment_Nm",
        "mean_sail_speed_m_s", "preload_target_m", "leg_force_swing_N", "spring_deflection_m")}
    for j, v in enumerate(spec.bin_speeds_m_s):
        beta, u, s = (xb[j][i] for i in range(3))
        v_sail = t["wind_at_sail"][j]
        cyc = dm.cycle(v_sail, beta, u, rho, t["area"], t["arm"], t["omega"], t["c_phi"],
                       t["friction_per_rad"], t["aspect_ratio"], t["beta_m"], k)
        powers.append(cyc.power_W)
        deflection = t["G"] * (beta + s / t["g_norm"])
        swing = t["kk"] * deflection + t["c"] * t["G"] * beta * t["omega"]
        target = t["g_norm"] * cyc.mean_moment_Nm / t["K_phi"]
        tag = f"bin {v:g} m/s"
        rows.add(f"{tag}: amplitude within breakdown angle", beta - t["beta_m"], -ca.inf, 0.0,
                 "rad", 0.01)
        rows.add(f"{tag}: PTO + friction work within wind work",
                 cyc.work_pto_J + cyc.work_friction_J - cyc.work_open_J + cyc.work_vented_J,
                 -ca.inf, 0.0, "J", _WORK_ROW_J)
        rows.add(f"{tag}: preload centres the swing", s - target, 0.0, 0.0, "m", 0.01)
        # a sinusoidal windage swing between u_min and u_j once per cycle at the actuator's rate
        rows.add(f"{tag}: period long enough to open and vent the sail",
                 math.pi * (u - k.vented_windage) / t["windage_rate"] - 2.0 * math.pi / t["omega"],
                 -ca.inf, 0.0, "s", 1.0)
        rows.add(f"{tag}: spring deflection within stroke", deflection, -ca.inf,
                 "spring_stroke_m", "m", 0.1)
        rows.add(f"{tag}: leg force (static + swing) within design force",
                 t["F_qs"] + swing - t["F_des"], -ca.inf, 0.0, "N", _FORCE_ROW_N)
        for key, val in (("power_W", cyc.power_W),
                         ("power_raw_W", cyc.power_raw_W), ("drag_bound_W", cyc.drag_bound_W),
                         ("drag_coefficient_max", cyc.drag_coefficient_max),
                         ("work_open_J", cyc.work_open_J), ("work_vented_J", cyc.work_vented_J),
                         ("work_friction_J", cyc.work_friction_J),
                         ("work_pto_J", cyc.work_pto_J), ("mean_moment_Nm", cyc.mean_moment_Nm),
                         ("mean_sail_speed_m_s", cyc.mean_sail_speed_m_s),
                         ("preload_target_m", target), ("leg_force_swing_N", swing),
                         ("spring_deflection_m", deflection)):
            outs[key].append(val)
    return powers, outs


def build_expressions(spec: DesignSpec, x, p):
    """(rows, outputs, objective parts) of the model at physical variables x and parameters p."""
    k = spec.constants
    D, d, h, Lm, a, b, H, kk, c, F_des, F_qs, G, L_closed, L_open = (
        x[i] for i in range(len(DESIGN_VARIABLES)))
    xb = [x[sl] for sl in bin_slices(spec)]
    rho, dist1, dist2, v_surv, gamma, rate = (p[i] for i in range(len(PARAMETERS)))
    n = spec.n_sails
    rows = _Rows()

    area = n * sailmod.planform_area_m2(D, d)
    ar = sailmod.aspect_ratio(D, d)
    beta_m = dm.breakdown_angle_rad(D, d, h, k.crest_position)
    m, l_cm, inertia_cm = dm.mass_properties(n, D, d, h, Lm, k)
    # the reduced models swing about the pivot of the station's lowest tilt mode at rest (the
    # 6-DOF stiffness with the loaded legs' geometric terms and gravity), not about S
    K_rest = dm.rest_stiffness_matrix(a, b, H, kk, m, l_cm, k.home_yaw_rad)
    mode = dm.lowest_tilt_mode(K_rest, m, l_cm, inertia_cm)
    pivot = mode.pivot_height_m
    inertia = mode.inertia_kg_m2
    arm = Lm - pivot
    z_sail = H + Lm
    home = ca.vertcat(0.0, 0.0, H)
    J0, L0 = dm.jacobian_and_lengths(a, b, home, np.eye(3), k.home_yaw_rad)
    sum_g2, sum_abs_g = 0.0, 0.0
    for al in spec.alphas_rad:
        g = dm.tilt_leg_rates(J0, pivot, al)
        sum_g2 = sum_g2 + ca.sumsqr(g) / spec.n_alpha
        sum_abs_g = sum_abs_g + ca.sum1(bk.smooth_abs(g, 1e-4)) / spec.n_alpha
    # g(α) = J t(α) is linear in (cos α, sin α): max over ALL directions of |g_i| is exactly
    # |(g_i(0), g_i(π/2))|, so G bounds every wind direction, not only the sampled ones
    g_0, g_90 = dm.tilt_leg_rates(J0, pivot, 0.0), dm.tilt_leg_rates(J0, pivot, 0.5 * math.pi)
    # rows that the platform's symmetry repeats exactly are kept once (physics.platform_symmetry):
    # duplicated rows add nothing to the feasible set and make the active Jacobian rank-deficient
    group = symmetry.symmetry_group(pf.PlatformGeometry.octahedral(1.0, 1.7, 1.0,
                                                                    k.home_yaw_rad))
    for i in symmetry.distinct_legs(group, [()])[0]:
        rows.add(f"tilt leg rate within G for every wind direction, leg {i + 1}",
                 g_0[i] ** 2 + g_90[i] ** 2 - G**2, -ca.inf, 0.0, "m²/rad²", 1.0)
    g_norm = ca.sqrt(sum_g2)
    K_phi = mode.stiffness_Nm_rad
    # floored so that an iterate outside the stable region evaluates (the stability row keeps
    # the solution far above the floor, where the smoothing error is below 1e-12 rad²/s²)
    omega = ca.sqrt(bk.smooth_max(mode.eigenvalue_rad2_s2, 1e-6, 1e-7))
    c_phi = c * sum_g2
    friction_per_rad = 4.0 * k.friction_N * sum_abs_g

    v_sails = [dm.wind_at_height_m_s(float(v), z_sail, k) for v in spec.bin_speeds_m_s]
    terms = {"inertia": inertia, "K_phi": K_phi, "c_phi": c_phi, "arm": arm, "area": area,
             "aspect_ratio": ar, "beta_m": beta_m, "G": G, "g_norm": g_norm, "kk": kk, "c": c,
             "F_des": F_des, "F_qs": F_qs, "omega": omega, "wind_at_sail": v_sails,
             "friction_per_rad": friction_per_rad, "friction_moment": 0.25 * friction_per_rad,
             "windage_rate": rate}
    if spec.periodic:
        powers, outs = dp.periodic_bins(spec, terms, xb, rho, rows, k)
    else:
        powers, outs = _quasi_static_bins(spec, terms, xb, rho, rows, k)
    outs["wind_at_sail_m_s"] = v_sails
    power = ca.vertcat(*powers)
    if spec.distribution == "rayleigh":
        def cdf(v):
            return wind.rayleigh_cdf(v, dist1)
    else:
        def cdf(v):
            return 0.0 * dist1 if v == 0.0 else wind.weibull_cdf(v, dist1, dist2)
    aep = wind.aep_method_of_bins_J(np.asarray(spec.bin_speeds_m_s), power, cdf,
                                    spec.hours_per_year)

    weight = ca.vertcat(0.0, 0.0, -m * GRAVITY_M_S2)
    v_op = float(spec.operating_wind_max_m_s or spec.bin_speeds_m_s[-1])
    v_op_sail = dm.wind_at_height_m_s(v_op, z_sail, k)
    # the D3 symmetry of the platform: rows at the folded directions stand for all directions
    poses = [(0.0, 0.0)] + [(al, sg * spec.tilt_limit_rad) for al in spec.row_alphas_rad
                            for sg in (1.0, -1.0)]
    def wind_vector(al):
        return np.array([-math.sin(al), math.cos(al)])

    length_legs = symmetry.distinct_legs(group, [(phi * wind_vector(al),) for al, phi in poses])
    force_legs = symmetry.distinct_legs(group, [(phi * wind_vector(al), wind_vector(al))
                                                for al, phi in poses])
    for (al, phi), legs_l, legs_f in zip(poses, length_legs, force_legs, strict=True):
        R = tilt_rotation(al, phi)
        pos = dm.tilt_position_m(H, pivot, R)
        J, L = dm.jacobian_and_lengths(a, b, pos, R, k.home_yaw_rad)
        cl, cd = dm.ring_wing_coefficients(phi, ar, beta_m, k)
        q = 0.5 * rho * v_op_sail**2 * area
        down = ca.DM([-math.sin(al), math.cos(al), 0.0])
        f_aero = q * (cd * down + cl * ca.DM([0.0, 0.0, 1.0]))
        axis = ca.DM(R[:, 2])
        w = _wrench(f_aero + weight, Lm * axis, f_aero, l_cm * axis, weight)
        f = dm.leg_forces_N(J, w)
        tag = f"pose alpha {math.degrees(al):.0f} deg, tilt {math.degrees(phi):+.1f} deg"
        for i in legs_l:
            rows.add(f"{tag}: leg {i + 1} length", L[i], "leg_length_min_m",
                     "leg_length_max_m", "m", 1.0)
            # by the margin inside: the sampled directions miss the peaks between them
            rows.add(f"{tag}: leg {i + 1} within the cylinder's closed and open lengths",
                     ca.vertcat(L[i] - L_closed, L_open - L[i]), "leg_sampling_margin_m",
                     ca.inf, "m", 1.0, sides=(" (closed side)", " (open side)"))
        for i in legs_f:
            rows.add(f"{tag}: leg {i + 1} force within static envelope",
                     ca.vertcat(f[i] - F_qs, -f[i] - F_qs), -ca.inf, 0.0, "N", _FORCE_ROW_N)
    q_surv = 0.5 * rho * dm.wind_at_height_m_s(v_surv, z_sail, k) ** 2
    f_fold = gamma * q_surv * k.folded_drag_coefficient * k.folded_area_fraction * area
    survival_legs = symmetry.distinct_legs(group, [(wind_vector(al),)
                                                   for al in spec.row_alphas_rad])
    for al, legs in zip(spec.row_alphas_rad, survival_legs, strict=True):
        down = ca.DM([-math.sin(al), math.cos(al), 0.0])
        f_s = f_fold * down
        w = _wrench(f_s + weight, Lm * ca.DM([0, 0, 1.0]), f_s, l_cm * ca.DM([0, 0, 1.0]),
                    weight)
        f = dm.leg_forces_N(J0, w)
        for i in legs:
            rows.add(f"survival, sail folded, wind from {math.degrees(al):.0f} deg: leg {i + 1} "
                     "force within design force", ca.vertcat(f[i] - F_des, -f[i] - F_des),
                     -ca.inf, 0.0, "N", _FORCE_ROW_N)

    stroke = 2.0 * G * spec.tilt_limit_rad
    cost = (k.cost_per_area_m2 * area + k.cost_per_mass_kg * m
            + k.cost_per_leg_kJ * 6.0 * F_des * stroke / 1000.0)
    kappa = dm.homogenized_condition_proxy(J0, a / math.sqrt(3.0))
    # a cylinder retracted to L_c gives a stroke of at most L_c − (its end fittings and seals)
    rows.add("leg stroke within what a cylinder of the closed length gives",
             2.0 * L_closed - L_open, "cylinder_dead_length_m", ca.inf, "m", 1.0)
    rows.add("section height within radial chord", h - 0.5 * (D - d), -ca.inf, 0.0, "m", 0.1)
    rows.add("condition number proxy at home (Frobenius, >= kappa_2)", kappa, -ca.inf,
             "condition_number_max", "-", 10.0)
    rows.add("cost proxy within budget", cost, -ca.inf, "cost_budget", "cost units", COST_SCALE)
    rows.add("AEP at least the minimum", aep, "aep_min_J", ca.inf, "J", AEP_SCALE_J)
    rows.add("moving mass within limit", m, -ca.inf, "mass_max_kg", "kg", 100.0)
    # K positive definite (stable rest pose): by the three mirror planes K splits into the
    # wind-plane pairs (translation, tilt), whose lowest eigenvalue is the tilt mode's, and the
    # vertical and yaw directions
    rows.add("rest stability: tilt mode eigenvalue at least the minimum",
             mode.eigenvalue_rad2_s2, "rest_tilt_eigenvalue_min_rad2_s2", ca.inf, "rad²/s²", 1.0)
    rows.add("rest stability: vertical stiffness positive", K_rest[2, 2], 1.0, ca.inf, "N/m",
             1e4)
    rows.add("rest stability: yaw stiffness positive", K_rest[5, 5], 1.0, ca.inf, "N·m/rad",
             1e3)

    outputs = {key: ca.vertcat(*vals) for key, vals in outs.items()}
    outputs.update({
        "aep_J": aep, "cost": cost, "mass_kg": m, "mass_centre_m": l_cm,
        "pivot_height_m": pivot, "rest_tilt_eigenvalue_rad2_s2": mode.eigenvalue_rad2_s2,
        "rest_vertical_stiffness_N_m": K_rest[2, 2], "rest_yaw_stiffness_Nm_rad": K_rest[5, 5],
        "inertia_kg_m2": inertia, "tilt_stiffness_Nm_rad": K_phi, "omega_rad_s": omega,
        "period_s": 2.0 * math.pi / omega, "planform_area_m2": area, "aspect_ratio": ar,
        "breakdown_angle_rad": beta_m, "condition_proxy": kappa, "leg_rate_norm_m_rad": g_norm,
        "home_leg_lengths_m": L0, "leg_stroke_m": stroke, "arm_m": arm,
        "tilt_damping_Nms_rad": c_phi, "tilt_friction_Nm": terms["friction_moment"],
        "survival_drag_N": f_fold})
    return rows, outputs


class DesignNLP:
    """The NLP of one :class:`DesignSpec`, built once; :meth:`solve` re-solves it."""

    def __init__(self, spec: DesignSpec, ipopt_options: dict | None = None):
        self.spec = spec
        self.x_names = _variable_names(spec)
        self.x_units = [u for _, u, _ in DESIGN_VARIABLES] + [
            u for _ in range(spec.n_bins) for _, u, _ in spec.bin_variables()]
        self.x_scale = _variable_scales(spec)
        xs = ca.SX.sym("x_scaled", len(self.x_names))
        p = ca.SX.sym("p", len(PARAMETERS))
        x = xs * ca.DM(self.x_scale)
        rows, outputs = build_expressions(spec, x, p)
        self._expand_rows(rows)
        g_phys = ca.vertcat(*rows.exprs)
        g_scaled = g_phys / ca.DM(self._row_scale)
        self.objective_scale = {"aep": -AEP_SCALE_J, "cost": COST_SCALE,
                                "peak_leg_force": FORCE_SCALE_N}[spec.objective]
        objective_phys = {"aep": outputs["aep_J"], "cost": outputs["cost"],
                          "peak_leg_force": x[DESIGN_NAMES.index("leg_force_design_N")]}
        f = objective_phys[spec.objective] / self.objective_scale
        self.nlp = {"x": xs, "p": p, "f": f, "g": g_scaled}
        names = list(outputs)
        self.output_names = names
        self.model = ca.Function("design_model", [xs, p],
                                 [g_phys, *[outputs[n] for n in names]])
        self._options = ipopt_options or {}
        self._solvers: dict[bool, ca.Function] = {}

    def _expand_rows(self, rows: _Rows) -> None:
        names, exprs, lo, hi, units, scales = [], [], [], [], [], []
        for nm, e, a, b, un, sc in zip(rows.names, rows.exprs, rows.lower, rows.upper,
                                       rows.units, rows.scales, strict=True):
            parts = [e[i] for i in range(e.numel())] if e.numel() > 1 else [e]
            labels = nm if isinstance(nm, list) else [nm]
            for label, part in zip(labels, parts, strict=True):
                names.append(label)
                exprs.append(part)
                lo.append(a)
                hi.append(b)
                units.append(un)
                scales.append(sc)
        rows.names, rows.exprs, rows.lower, rows.upper, rows.units, rows.scales = (
            names, exprs, lo, hi, units, scales)
        self.row_names, self.row_units = names, units
        self._row_lower, self._row_upper = lo, hi
        self._row_scale = np.array(scales)

    def solver(self, warm: bool) -> ca.Function:
        """IPOPT with exact Hessian; the warm one starts from the given primal-dual point. The
        periodic model has one solver (its build dominates a solve), warm-start options and a
        monotone barrier: its starts lie near a solution (the adaptive barrier update moved
        the free-design stage away to the no-swing orbits)."""
        warm = warm or self.spec.periodic
        if warm not in self._solvers:
            # the adaptive barrier without its fall-back to monotone mode: measured on the
            # shipped studies, it takes half the iterations from the cold start (README)
            ipopt = {"print_level": 0, "max_iter": self.spec.max_iterations, "tol": 1e-8,
                     "acceptable_tol": 1e-6, "mu_strategy": "adaptive",
                     "adaptive_mu_globalization": "never-monotone-mode", "sb": "yes"}
            if warm:
                ipopt.update({"warm_start_init_point": "yes", "warm_start_bound_push": 1e-9,
                              "warm_start_mult_bound_push": 1e-9, "warm_start_slack_bound_push":
                              1e-9, "mu_init": 1e-5})
            if self.spec.periodic:
                ipopt.update({"mu_strategy": "monotone", "mu_init": 1e-6})
            ipopt.update(self._options)
            self._solvers[warm] = ca.nlpsol("design", "ipopt", self.nlp,
                                            {"ipopt": ipopt, "print_time": False})
        return self._solvers[warm]

    def _row_bounds(self, limits: dict) -> tuple[np.ndarray, np.ndarray]:
        def resolve(v):
            if isinstance(v, str):
                if v not in limits:
                    raise ValueError(f"limits must give {v!r}; allowed keys: {LIMITS}")
                return float(limits[v])
            return float(v)

        lo = np.array([resolve(v) for v in self._row_lower]) / self._row_scale
        hi = np.array([resolve(v) for v in self._row_upper]) / self._row_scale
        return lo, hi

    def default_bounds(self) -> dict[str, tuple[float, float]]:
        """Bounds a caller may leave out: the cylinder lengths (the leg rows bound them), the
        periodic windage schedule [u_min (vented), 1] and the variational matrix Ψ (±1000)."""
        return {"leg_length_closed_m": (0.0, 1e3), "leg_length_open_m": (0.0, 1e3),
                "windage_schedule": (self.spec.constants.vented_windage, 1.0)} | {
                    f"monodromy_{rc}": (-1e3, 1e3) for rc in ("00", "10", "01", "11")}

    def x_bounds(self, bounds: dict[str, tuple[float, float]]) -> tuple[np.ndarray, np.ndarray]:
        """Physical bounds per variable name; bin variables by their base name for all bins (the
        cylinder's closed and open lengths default to [0, 1000] m: the leg rows bound them)."""
        bounds = self.default_bounds() | bounds
        lo, hi = [], []
        for name in self.x_names:
            base = base_name(name)
            if base not in bounds:
                raise ValueError(f"bounds must give {base!r} (lower, upper)")
            a, b = (float(v) for v in bounds[base])
            if not (math.isfinite(a) and math.isfinite(b) and a <= b):
                raise ValueError(f"bounds[{base!r}] must be finite with lower <= upper, got "
                                 f"{bounds[base]!r}")
            lo.append(a)
            hi.append(b)
        return np.array(lo), np.array(hi)

    def evaluate(self, x_phys, params) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """(constraint rows, outputs) at physical x (numeric)."""
        res = self.model(np.asarray(x_phys) / self.x_scale, np.asarray(params, dtype=float))
        outs = {}
        for n, v in zip(self.output_names, res[1:], strict=True):
            outs[n] = bk.to_float(v) if v.numel() == 1 else bk.to_numpy(v)
        return bk.to_numpy(res[0]), outs

    def solve(self, params, limits: dict, bounds: dict, x0_phys, lam_x0=None, lam_g0=None,
              warm: bool = False) -> DesignSolution:
        """One IPOPT solve from x0 (physical); status "optimal" only on Solve_Succeeded or
        Solved_To_Acceptable_Level."""
        params = np.asarray(params, dtype=float)
        if params.shape != (len(PARAMETERS),) or not np.all(np.isfinite(params)):
            raise ValueError(f"params must be {len(PARAMETERS)} finite values {PARAMETERS}, got "
                             f"{params!r}")
        lbx, ubx = self.x_bounds(bounds)
        lbg, ubg = self._row_bounds(limits)
        x0 = np.clip(np.asarray(x0_phys, dtype=float), lbx, ubx) / self.x_scale
        args = {"x0": x0, "p": params, "lbx": lbx / self.x_scale, "ubx": ubx / self.x_scale,
                "lbg": lbg, "ubg": ubg}
        use_warm = warm and lam_x0 is not None and lam_g0 is not None
        if use_warm:
            args.update(lam_x0=lam_x0, lam_g0=lam_g0)
        solver = self.solver(use_warm)
        t0 = time.perf_counter()
        sol = solver(**args)
        wall = time.perf_counter() - t0
        stats = solver.stats()
        rs = stats.get("return_status", "unknown")
        status = status_of(rs)
        xs = bk.to_numpy(sol["x"])
        result = self._solution(status, rs, int(stats.get("iter_count", -1)), wall,
                                xs, bk.to_numpy(sol["lam_x"]), bk.to_numpy(sol["lam_g"]), params,
                                limits, lbx, ubx)
        its = stats.get("iterations", {})
        result.history = {k: [float(v) for v in its.get(k, [])] for k in ("obj", "inf_pr",
                                                                          "inf_du")}
        return result

    def _solution(self, status, rs, iters, wall, xs, lam_x, lam_g, params, limits, lbx, ubx):
        x = xs * self.x_scale
        g, outs = self.evaluate(x, params)
        lo = np.array(self._row_bounds(limits)[0]) * self._row_scale
        hi = np.array(self._row_bounds(limits)[1]) * self._row_scale
        rows = [(n, float(v), float(a), float(b), un) for n, v, a, b, un in
                zip(self.row_names, g, lo, hi, self.row_units, strict=True)]
        sens = self._sensitivities(lam_x, lam_g, lbx, ubx, xs) if status == "optimal" else []
        return DesignSolution(status, rs, iters, wall, objective_of(self.spec, x, outs), x,
                              list(self.x_names), lam_x, lam_g, xs, rows, outs, sens,
                              n_sails=self.spec.n_sails)

    def _sensitivities(self, lam_x, lam_g, lbx, ubx, xs, tol=1e-8) -> list[dict]:
        """d(objective)/d(limit) = −λ·f_ref/scale in the objective's units per limit unit
        (CasADi: d f*/d bound = −λ, f = objective/f_ref, bound = limit/scale)."""
        unit = OBJECTIVE_UNITS[self.spec.objective]
        f_ref = abs(self.objective_scale)
        sign = -1.0 if self.objective_scale < 0 else 1.0  # maximising AEP: f = −AEP/ref
        out = []
        for i, lam in enumerate(lam_g):
            if abs(lam) > tol:
                out.append({"constraint": self.row_names[i],
                            "d_objective_d_limit": -sign * float(lam) * f_ref
                            / self._row_scale[i],
                            "unit": f"{unit} per {self.row_units[i]}"})
        for i, lam in enumerate(lam_x):
            if abs(lam) > tol:
                side = "upper" if lam > 0 else "lower"
                out.append({"constraint": f"bound: {self.x_names[i]} ({side})",
                            "d_objective_d_limit": -sign * float(lam) * f_ref / self.x_scale[i],
                            "unit": f"{unit} per {self.x_units[i]}"})
        return sorted(out, key=lambda r: -abs(r["d_objective_d_limit"]))


DESIGN_NAMES = [n for n, _, _ in DESIGN_VARIABLES]
_CACHE: dict[DesignSpec, DesignNLP] = {}


def design_nlp(spec: DesignSpec) -> DesignNLP:
    """The NLP of ``spec``, built on first use and kept (one build per structure)."""
    if spec not in _CACHE:
        _CACHE[spec] = DesignNLP(spec)
    return _CACHE[spec]


def initial_guess(nlp: DesignNLP, design0: dict, params, bounds, limits=None) -> np.ndarray:
    """Physical x0: the given design values (the stiffness softened to the actuator, then
    stiffened until the rest pose is stable, :func:`_stiffen_to_stability`), F_qs, G, F_des from
    the model at the start, and per
    bin either (quasi-static) β_j at half the admissible amplitude, u_j = 1 and the centring
    preload, or (periodic) :func:`design_periodic.initial_bin_block`."""
    spec = nlp.spec
    x = np.zeros(len(nlp.x_names))
    for i, name in enumerate(DESIGN_NAMES):
        x[i] = float(design0[name]) if name in design0 else float(np.mean(bounds.get(name,
                                                                                  (0.0, 0.0))))
    _soften_to_actuator(nlp, x, params, bounds)
    _stiffen_to_stability(nlp, x, params, bounds, limits)
    home = nlp.evaluate(x, params)[1]["home_leg_lengths_m"]
    for name, value in (("leg_length_closed_m", 0.9 * min(home)),
                        ("leg_length_open_m", 1.1 * max(home))):
        if name not in design0:
            x[DESIGN_NAMES.index(name)] = value
    beta_m = float(dm.breakdown_angle_rad(x[0], x[1], x[2], spec.constants.crest_position))
    slices = bin_slices(spec)
    if not spec.periodic:
        for sl in slices:
            x[sl.start] = 0.5 * min(beta_m, spec.tilt_limit_rad)
            x[sl.start + 1] = 1.0
        _, outs = nlp.evaluate(x, params)
        x[len(DESIGN_NAMES) + 2::3] = outs["preload_target_m"]
        return x
    _, outs = nlp.evaluate(x, params)
    terms = _numeric_tilt_terms(outs, beta_m) | {"rho": float(params[0])}
    for j, sl in enumerate(slices):
        x[sl] = dp.initial_bin_block(terms, float(outs["wind_at_sail_m_s"][j]),
                                     min(beta_m, spec.tilt_limit_rad), bounds["period_s"],
                                     (nlp.default_bounds() | bounds)["windage_schedule"],
                                     spec.n_intervals, spec.degree,
                                     spec.constants)
    fill_monodromy(nlp, x, params)
    return x


def _numeric_tilt_terms(outs: dict, beta_m: float) -> dict:
    return {"inertia": outs["inertia_kg_m2"], "K_phi": outs["tilt_stiffness_Nm_rad"],
            "c_phi": outs["tilt_damping_Nms_rad"], "friction_moment": outs["tilt_friction_Nm"],
            "arm": outs["arm_m"], "area": outs["planform_area_m2"],
            "aspect_ratio": outs["aspect_ratio"], "beta_m": beta_m,
            "g_norm": outs["leg_rate_norm_m_rad"]}


def fill_monodromy(nlp: DesignNLP, x: np.ndarray, params) -> None:
    """Set every bin's Ψ nodes of a periodic x (in place) to the collocated variational
    equation along its orbit (:func:`design_periodic.monodromy_nodes`)."""
    spec = nlp.spec
    N, K = spec.n_intervals, spec.degree
    _, outs = nlp.evaluate(x, params)
    terms = _numeric_tilt_terms(outs, float(outs["breakdown_angle_rad"]))
    for j, sl in enumerate(bin_slices(spec)):
        block = x[sl]
        T, _, Z, U, _ = dp.bin_parts(block, N, K)
        q = dp.tilt_parameters(terms, float(outs["wind_at_sail_m_s"][j]),
                               -float(block[1]) / terms["g_norm"], float(params[0]),
                               spec.constants)
        psi, _ = dp.monodromy_nodes(Z, U, T, q, N, K, spec.constants)
        dp.set_monodromy(block, psi, N, K)
        x[sl] = block


def periodic_start(nlp: DesignNLP, qs: DesignSolution, bounds: dict, params) -> np.ndarray:
    """Physical x0 of the periodic NLP from a quasi-static optimum: its design, and per bin the
    orbit of its cycle (:func:`design_periodic.bin_block_from_cycle`)."""
    spec = nlp.spec
    x = np.zeros(len(nlp.x_names))
    x[:len(DESIGN_NAMES)] = qs.x[:len(DESIGN_NAMES)]
    period = float(np.clip(qs.outputs["period_s"], *bounds["period_s"]))
    for sl, qsl in zip(bin_slices(spec), bin_slices(qs_spec(spec)), strict=True):
        beta, u, s = qs.x[qsl]
        x[sl] = dp.bin_block_from_cycle(period, beta, u, s,
                                        (nlp.default_bounds() | bounds)["windage_schedule"],
                                        spec.n_intervals, spec.degree)
    fill_monodromy(nlp, x, params)
    return x


def qs_spec(spec: DesignSpec) -> DesignSpec:
    """The quasi-static twin of a spec (same structure otherwise)."""
    return replace(spec, power_model="quasi_static")


def start_designs(design0: dict, n_starts: int) -> list[dict]:
    """The ``n_starts`` start designs of a multi-start: ``design0`` and n − 1 perturbed ones."""
    if isinstance(n_starts, bool) or not isinstance(n_starts, int) or n_starts < 1:
        raise ValueError(f"n_starts must be an integer >= 1, got {n_starts!r}")
    return perturbed_designs(design0, n_starts - 1)


def solve_start(spec: DesignSpec, params, limits: dict, bounds: dict, design: dict,
                relax_force: float = 10.0) -> DesignSolution:
    """One start's whole solve (:func:`_solve_one`), its stages in ``stages``."""
    stages: list = []
    end = _solve_one(spec, params, limits, bounds, design, stages, relax_force)
    end.stages = _stage_rows(stages)
    return end


def keep_best_start(spec: DesignSpec, ends: list[DesignSolution]) -> DesignSolution:
    """The best converged end of a multi-start ("aep": largest, else smallest; the first start
    when none converged), with every start listed in ``starts`` and every start's stages."""
    good = [e for e in ends if e.ok]
    sign = 1.0 if spec.objective == "aep" else -1.0
    final = max(good, key=lambda e: sign * e.objective_value) if good else ends[0]
    if len(ends) > 1:
        final.stages = [dict(row, stage=f"start {k + 1}: {row['stage']}")
                        for k, e in enumerate(ends) for row in e.stages]
    unit = OBJECTIVE_UNITS[spec.objective]
    final.starts = [{"start": k + 1, "status": e.return_status,
                     "objective": e.objective_value if e.ok else None, "unit": unit,
                     "kept": e is final} for k, e in enumerate(ends)]
    return final


def _solve_one(spec, params, limits, bounds, design0, stages, relax_force) -> DesignSolution:
    """One start: the periodic homotopy (:func:`_solve_periodic`), or the quasi-static NLP cold
    from the start and, if IPOPT fails there, with the leg-force rating relaxed ×``relax_force``
    first and then the real problem warm-started from that optimum. A converged end has its
    flat directions settled (:func:`trim_windage`, :func:`tighten_leg_rate_bound`)."""
    nlp = design_nlp(spec)
    if spec.periodic:
        final = _solve_periodic(spec, params, limits, bounds, design0, stages)
        final.quasi_static = stages[0][1]
        if final.ok:
            tighten_leg_rate_bound(nlp, final, params)
        return final
    x0 = initial_guess(nlp, design0, params, bounds, limits)
    final = nlp.solve(params, limits, bounds, x0)
    stages.append(("cold start", final))
    if not final.ok:
        lo, hi = bounds["leg_force_design_N"]
        relaxed = dict(bounds) | {"leg_force_design_N": (lo, hi * relax_force)}
        first = nlp.solve(params, limits, relaxed, x0)
        stages.append(("relaxed leg-force rating", first))
        if first.ok:
            final = nlp.solve(params, limits, bounds, first.x, first.lam_x, first.lam_g,
                              warm=True)
            stages.append(("warm start from the relaxed optimum", final))
    if final.ok:
        trim_windage(nlp, final, params)
        tighten_leg_rate_bound(nlp, final, params)
    return final


def _solve_periodic(spec, params, limits, bounds, design0, stages) -> DesignSolution:
    """The periodic model's homotopy: the quasi-static optimum; its cycles as orbits with the
    design held; then the design freed, warm-started (a cold start from the study's start is
    the fallback when the quasi-static NLP fails)."""
    nlp = design_nlp(spec)
    qs = solve_design(qs_spec(spec), params, limits, bounds, design0)
    stages.append(("quasi-static design (start of the homotopy)", qs))
    if not qs.ok:
        x0 = initial_guess(nlp, design0, params, bounds, limits)
        final = nlp.solve(params, limits, bounds, x0)
        stages.append(("cold start", final))
        return final
    x0 = periodic_start(nlp, qs, bounds, params)
    held = dict(bounds) | {n: (float(v), float(v)) for n, v in
                           zip(DESIGN_NAMES, x0[:len(DESIGN_NAMES)], strict=True)}
    orbits = nlp.solve(params, limits, held, x0)
    stages.append(("orbits at the quasi-static design", orbits))
    if not orbits.ok:
        final = nlp.solve(params, limits, bounds, x0)
        stages.append(("design free, from the quasi-static cycles", final))
        return final
    # a held variable's bound multiplier is its reduced gradient: meaningless once it is free
    lam_x = orbits.lam_x.copy()
    lam_x[:len(DESIGN_NAMES)] = 0.0
    final = nlp.solve(params, limits, bounds, orbits.x, lam_x, orbits.lam_g, warm=True)
    stages.append(("design free, warm from the orbits", final))
    return final


def _soften_to_actuator(nlp: DesignNLP, x: np.ndarray, params, bounds) -> None:
    """Lower the start's spring stiffness until its period lets the windage actuator swing the
    full range in half a cycle (×1.25): a start too stiff for the actuator can only vent, has no
    power, and IPOPT then stops at the no-swing stationary point (T ∝ k^−1/2)."""
    i = DESIGN_NAMES.index("stiffness_N_m")
    _, outs = nlp.evaluate(x, params)
    need = 1.25 * math.pi * (bounds["windage"][1] - nlp.spec.constants.vented_windage) \
        / float(params[PARAMETERS.index("windage_rate_max_per_s")])
    if outs["period_s"] < need:
        x[i] = float(np.clip(x[i] * (outs["period_s"] / need) ** 2, *bounds["stiffness_N_m"]))


def _stiffen_to_stability(nlp: DesignNLP, x: np.ndarray, params, bounds, limits) -> None:
    """Raise the start's spring stiffness (bisection in log k, within its bounds) until the tilt
    mode's eigenvalue at rest is twice the limit's: an unstable start has an imaginary tilt
    frequency, where neither power model is defined."""
    i = DESIGN_NAMES.index("stiffness_N_m")
    floor = float((limits or {}).get("rest_tilt_eigenvalue_min_rad2_s2", 0.0))
    target = max(2.0 * floor, 1e-3)

    def eigenvalue(stiffness):
        x[i] = stiffness
        return float(nlp.evaluate(x, params)[1]["rest_tilt_eigenvalue_rad2_s2"])

    lo, hi = x[i], float(bounds["stiffness_N_m"][1])
    if eigenvalue(lo) >= target or eigenvalue(hi) < target:
        x[i] = lo if eigenvalue(lo) >= target else hi
        return
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if eigenvalue(mid) < target else (lo, mid)
    x[i] = hi


def perturbed_designs(design0: dict, n_extra: int = 2, relative: float = 0.1,
                      seed: int = 20261213) -> list[dict]:
    """``design0`` and ``n_extra`` copies with every value scaled by a factor drawn uniformly
    in [1 − relative, 1 + relative] (fixed seed, so every run uses the same starts)."""
    rng = np.random.default_rng(seed)
    names = sorted(design0)
    out = [dict(design0)]
    for _ in range(n_extra):
        factors = rng.uniform(1.0 - relative, 1.0 + relative, len(names))
        out.append({n: float(design0[n]) * f for n, f in zip(names, factors, strict=True)})
    return out


def _stage_rows(stages, prefix: str = "") -> list[dict]:
    return [{"stage": prefix + name, "status": s.return_status, "iterations": s.iterations,
             "wall_time_s": s.wall_time_s} for name, s in stages]


def solve_design(spec: DesignSpec, params, limits: dict, bounds: dict, design0: dict,
                 relax_force: float = 10.0, n_starts: int = 1,
                 map_starts: Callable[[list[dict]], list[DesignSolution]] | None = None
                 ) -> DesignSolution:
    """The design NLP of ``spec`` solved from ``n_starts`` start designs (:func:`start_designs`),
    each by :func:`solve_start` (quasi-static: cold, with the relaxed-rating homotopy as
    fallback; periodic: from the quasi-static optimum), the best end kept
    (:func:`keep_best_start`). ``map_starts`` (designs → ends, in order) lets a caller solve the
    starts elsewhere, e.g. on Dask workers; by default they run here, one after another."""
    designs = start_designs(design0, n_starts)
    if map_starts is None:
        ends = [solve_start(spec, params, limits, bounds, d, relax_force) for d in designs]
    else:
        ends = map_starts(designs)
    return keep_best_start(spec, ends)


def tighten_leg_rate_bound(nlp: DesignNLP, sol: DesignSolution, params) -> None:
    """Set G (m/rad) to the largest tilt leg rate over every wind direction, the value its rows
    allow at the least. G enters the objective only through the cost (leg stroke 2Gβ) and every
    other row only as G × |·| ≤ limit, so at an optimum where G is above that rate the AEP and
    peak-force objectives are flat in G, its rows have zero multipliers, and lowering G keeps
    the point feasible and optimal: the reported G and cost no longer depend on where IPOPT
    stopped along that flat direction."""
    i = DESIGN_NAMES.index("leg_rate_max_m_rad")
    rates = [v for name, v, *_ in sol.rows if name.startswith("tilt leg rate within G")]
    G = float(sol.x[i])
    tight = math.sqrt(max(G**2 + max(rates), 0.0))
    if tight >= G:
        return
    sol.x[i] = tight
    g, sol.outputs = nlp.evaluate(sol.x, params)
    sol.rows = [(n, float(v), a, b, un) for (n, _, a, b, un), v in zip(sol.rows, g, strict=True)]
    sol.objective_value = objective_of(nlp.spec, sol.x, sol.outputs)


def objective_of(spec: DesignSpec, x_phys, outputs: dict) -> float:
    """The study's objective at physical x with the model's outputs there: AEP (J), cost proxy
    (cost units) or the design leg force (N)."""
    if spec.objective == "aep":
        return float(outputs["aep_J"])
    if spec.objective == "cost":
        return float(outputs["cost"])
    return float(x_phys[DESIGN_NAMES.index("leg_force_design_N")])


def trim_windage(nlp: DesignNLP, sol: DesignSolution, params) -> None:
    """Replace each u_j by the windage that closes its energy balance exactly (the objective does
    not depend on u_j once the balance holds as an inequality) and re-centre the preload."""
    k = nlp.spec.constants
    nb = len(DESIGN_NAMES)
    for j in range(nlp.spec.n_bins):
        res = dm.CycleResult(*(sol.outputs[key][j] for key in (
            "work_open_J", "work_vented_J", "work_friction_J", "work_pto_J", "mean_moment_Nm",
            "mean_sail_speed_m_s", "power_raw_W", "power_W", "drag_bound_W",
            "drag_coefficient_max")))
        sol.x[nb + 3 * j + 1] = dm.trimmed_windage(res, sol.x[nb + 3 * j + 1], k.vented_windage)
    _, outs = nlp.evaluate(sol.x, params)
    sol.x[nb + 2::3] = outs["preload_target_m"]
    g, sol.outputs = nlp.evaluate(sol.x, params)
    sol.rows = [(n, float(v), a, b, un) for (n, _, a, b, un), v in zip(sol.rows, g, strict=True)]


def best_over_sail_counts(specs: list[DesignSpec], params, limits, bounds, design0,
                          n_starts: int = 1, map_starts=None):
    """Solve each n_sails and keep the best converged one ("aep": largest, else smallest);
    returns (best or None, every solution). ``n_starts``: start designs per count;
    ``map_starts(spec, designs)``: where the starts run (:func:`solve_design`)."""
    sols = [solve_design(s, params, limits, bounds, design0, n_starts=n_starts,
                         map_starts=None if map_starts is None else partial(map_starts, s))
            for s in specs]
    good = [s for s in sols if s.ok]
    if not good:
        return None, sols
    maximise = specs[0].objective == "aep"
    best = max(good, key=lambda s: s.objective_value if maximise else -s.objective_value)
    return best, sols


def require_converged(sol: DesignSolution) -> DesignSolution:
    """``sol`` if it is optimal; otherwise :class:`NotConvergedError` with IPOPT's status."""
    if not sol.ok:
        worst = ", ".join(f"{n} ({e:.3g})" for n, e in sol.violations()[:5])
        raise NotConvergedError("design NLP", sol.return_status, worst)
    return sol
