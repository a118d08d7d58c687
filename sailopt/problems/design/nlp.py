"""The design NLP (IPOPT, exact derivatives), built once per structure and re-solved.

Structure (:class:`~.spec.DesignSpec`: n_sails, wind bins, distribution kind, tilt limit β, wind
directions sampled, objective, model constants) fixes the CasADi graph; the site
(:class:`~.spec.Site`: ρ, the distribution's parameters, the survival wind and load factor, the
actuator's rate) enters as the parameter vector p, followed, for a quasi-static single-scenario
NLP on the fitted aerodynamics, by the fitted model's constants
(:data:`~sailopt.physics.aero.FITTED_AERO_CONSTANTS`: an aerodynamic scenario re-solves the
design's own NLP, :attr:`DesignNLP.aero_names`); limits and variable bounds enter as
lbx/ubx/lbg/ubg. So a sweep re-solves the same solver object, warm-started from x0, lam_x0,
lam_g0 with IPOPT's ``warm_start_init_point``.

Variables (physical units, scaled by the nominal values of :data:`~.spec.DESIGN_VARIABLES`, read
by name through :class:`~.layout.VariableLayout`): D, d, h, mast length, platform a, b, H,
spring k (common), PTO damping c (per leg), the leg design force F_des (the rating used), the
static leg-force envelope F_qs, the largest tilt leg rate G ≥ |∂L_i/∂φ| (m/rad), the cylinder's
closed and open lengths; per bin the power model's block (:mod:`.quasi_static`,
:mod:`.periodic`). The model is built from a :class:`~sailopt.physics.station.Design` of the
variables, the physics the certificate re-checks with numbers. Constraint rows are divided by a
stated unit scale (:attr:`DesignNLP.row_scale`) and every row has a name
(:attr:`DesignNLP.row_names`).
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from functools import lru_cache

import casadi as ca
import numpy as np

from sailopt import backend as bk
from sailopt.physics import platform as pf
from sailopt.physics import platform_symmetry as symmetry
from sailopt.physics import wind
from sailopt.physics.aero import FITTED_AERO_CONSTANTS, FittedAeroConstants
from sailopt.physics.body import GRAVITY_M_S2
from sailopt.physics.station import Design
from sailopt.physics.tilt import wind_at_height_m_s

from .layout import base_name
from .periodic import periodic_bins
from .quasi_static import quasi_static_bins
from .robust import scenario_copies
from .rows import FORCE_ROW_N, Rows, resolve_bounds
from .solution import DesignSolution, objective_of
from .spec import (
    AEP_SCALE_J,
    COST_SCALE,
    FORCE_SCALE_N,
    OBJECTIVE_UNITS,
    DesignSpec,
    Site,
    status_of,
    tilt_terms_of,  # noqa: F401  (the design package and its strategy read it here)
)

_CACHE_SIZE = 8
POLISH_TOL = 1e-11
"""IPOPT's tolerance of a polishing re-solve of a converged periodic end: at the default 1e-8
a nearly flat direction (a weak bin's preload) was left 2.4e-5 (relative) apart between two
CPUs' libm kernels, the objective the same to 1e-11."""
ACTIVE_TOL = 1e-3
"""Rows and bounds within this (scaled, relative above 1) of a bound may carry a multiplier: a
solve's sensitivities and the certificate's KKT re-check (``sailopt.studies.duals``) use the
same set."""


def takes_aero_parameters(spec: DesignSpec) -> bool:
    """Whether ``spec``'s NLP takes the fitted model's constants as parameters: a quasi-static,
    single-scenario NLP on the fitted aerodynamics (the periodic model's bin Functions and a
    robust NLP's scenario copies have them built in)."""
    return spec.constants.aero_model == "fitted" and not spec.periodic and not spec.robust


def _near(v, b, tol: float = ACTIVE_TOL):
    """Mask of the scaled values ``v`` within ``tol`` (relative above 1) of the bounds ``b``."""
    b = np.asarray(b, dtype=float)
    return np.isfinite(b) & (np.abs(np.asarray(v) - b) <= tol * np.maximum(1.0, np.abs(b)))


def _wrench(force, moment_arm_aero, f_aero, weight_arm, weight):
    return ca.vertcat(force, ca.cross(moment_arm_aero, f_aero) + ca.cross(weight_arm, weight))


def build_expressions(spec: DesignSpec, x, site: Site, bins=None):
    """(rows, outputs) of the model at physical variables ``x`` (CasADi) and the site.
    ``bins``: what builds the bins' rows and outputs, with the arguments of
    :func:`~.periodic.periodic_bins` (default: the power model's own)."""
    k = spec.constants
    layout = spec.layout()
    design = Design.from_vector(layout.design_part(x), spec.n_sails, k)
    rho = site.air_density_kg_m3
    rows = Rows()
    terms = design.tilt_terms(spec.alphas_rad)
    mass, mode, K_rest, J0 = terms.mass, terms.mode, terms.rest_stiffness, terms.home_jacobian
    pivot, G, Lm = mode.pivot_height_m, design.leg_rate_max_m_rad, design.mast_length_m
    g_0, g_90 = terms.leg_rates_0_m_rad, terms.leg_rates_90_m_rad
    # g(α) = J t(α) is linear in (cos α, sin α): max over ALL directions of |g_i| is exactly
    # |(g_i(0), g_i(π/2))|, so G bounds every wind direction, not only the sampled ones
    # rows that the platform's symmetry repeats exactly are kept once (physics.platform_symmetry):
    # duplicated rows add nothing to the feasible set and make the active Jacobian rank-deficient
    group = symmetry.symmetry_group(pf.PlatformGeometry.octahedral(1.0, 1.7, 1.0,
                                                                    k.home_yaw_rad))
    for i in symmetry.distinct_legs(group, [()])[0]:
        rows.add(f"tilt leg rate within G for every wind direction, leg {i + 1}",
                 g_0[i] ** 2 + g_90[i] ** 2 - G**2, -ca.inf, 0.0, "m²/rad²", 1.0)
    # floored so that an iterate outside the stable region evaluates (the stability row keeps
    # the solution far above the floor, where the smoothing error is below 1e-12 rad²/s²)
    omega = ca.sqrt(bk.smooth_max(mode.eigenvalue_rad2_s2, 1e-6, 1e-7))
    z_sail = terms.sail_height_m
    v_sails = [wind_at_height_m_s(float(v), z_sail, k) for v in spec.bin_speeds_m_s]
    if bins is not None:
        powers, outs = bins(spec, layout, x, design, terms, v_sails, site, rows)
    elif spec.periodic:
        powers, outs = periodic_bins(spec, layout, x, design, terms, v_sails, site, rows)
    else:
        powers, outs = quasi_static_bins(spec, layout, x, design, terms, omega, v_sails, site,
                                         rows)
    outs["wind_at_sail_m_s"] = v_sails
    power = ca.vertcat(*powers)
    dist1, dist2 = site.wind_scale_m_s, site.wind_shape
    if spec.distribution == "rayleigh":
        def cdf(v):
            return wind.rayleigh_cdf(v, dist1)
    else:
        def cdf(v):
            return 0.0 * dist1 if v == 0.0 else wind.weibull_cdf(v, dist1, dist2)
    aep = wind.aep_method_of_bins_J(np.asarray(spec.bin_speeds_m_s), power, cdf,
                                    spec.hours_per_year)

    m, l_cm = mass.mass_kg, mass.mass_centre_m
    weight = ca.vertcat(0.0, 0.0, -m * GRAVITY_M_S2)
    v_op = float(spec.operating_wind_max_m_s or spec.bin_speeds_m_s[-1])
    v_op_sail = wind_at_height_m_s(v_op, z_sail, k)
    geom = design.platform()
    aero = design.constants.ring_wing(terms.aspect_ratio, terms.stall_angle_rad)
    area = terms.area_m2
    # the D3 symmetry of the platform: rows at the folded directions stand for all directions
    poses = [(0.0, 0.0)] + [(al, sg * spec.tilt_limit_rad) for al in spec.row_alphas_rad
                            for sg in (1.0, -1.0)]
    def wind_vector(al):
        return np.array([-math.sin(al), math.cos(al)])

    length_legs = symmetry.distinct_legs(group, [(phi * wind_vector(al),) for al, phi in poses])
    force_legs = symmetry.distinct_legs(group, [(phi * wind_vector(al), wind_vector(al))
                                                for al, phi in poses])
    for (al, phi), legs_l, legs_f in zip(poses, length_legs, force_legs, strict=True):
        pos, R = pf.tilt_pose(geom, al, phi, pivot)
        J, L = pf.jacobian_and_lengths(geom, pos, R)
        cl, cd = aero.coefficients(phi)
        q = 0.5 * rho * v_op_sail**2 * area
        down = ca.DM([-math.sin(al), math.cos(al), 0.0])
        f_aero = q * (cd * down + cl * ca.DM([0.0, 0.0, 1.0]))
        axis = ca.DM(R[:, 2])
        w = _wrench(f_aero + weight, Lm * axis, f_aero, l_cm * axis, weight)
        f = pf.leg_forces_from_jacobian_N(J, w)
        tag = f"pose alpha {math.degrees(al):.0f} deg, tilt {math.degrees(phi):+.1f} deg"
        for i in legs_l:
            rows.add(f"{tag}: leg {i + 1} length", L[i], "leg_length_min_m",
                     "leg_length_max_m", "m", 1.0)
            # by the margin inside: the sampled directions miss the peaks between them
            rows.add(f"{tag}: leg {i + 1} within the cylinder's closed and open lengths",
                     ca.vertcat(L[i] - design.leg_length_closed_m,
                                design.leg_length_open_m - L[i]), "leg_sampling_margin_m",
                     ca.inf, "m", 1.0, sides=(" (closed side)", " (open side)"))
        for i in legs_f:
            rows.add(f"{tag}: leg {i + 1} force within static envelope",
                     ca.vertcat(f[i] - design.leg_force_static_N,
                                -f[i] - design.leg_force_static_N), -ca.inf, 0.0, "N",
                     FORCE_ROW_N)
    if spec.robust:  # issue 19: the other aerodynamic scenarios' cycles and loads (robust.py)
        aep, outs["aep_scenario_J"] = scenario_copies(
            spec, layout, x, design, terms, omega, v_sails, site, rows, aep, cdf, poses,
            force_legs, (pivot, Lm, l_cm, weight, v_op_sail, area))
    q_surv = 0.5 * rho * wind_at_height_m_s(site.survival_wind_m_s, z_sail, k) ** 2
    f_fold = site.load_factor * q_surv * k.folded_drag_coefficient * k.folded_area_fraction * area
    survival_legs = symmetry.distinct_legs(group, [(wind_vector(al),)
                                                   for al in spec.row_alphas_rad])
    F_des = design.leg_force_design_N
    for al, legs in zip(spec.row_alphas_rad, survival_legs, strict=True):
        down = ca.DM([-math.sin(al), math.cos(al), 0.0])
        f_s = f_fold * down
        w = _wrench(f_s + weight, Lm * ca.DM([0, 0, 1.0]), f_s, l_cm * ca.DM([0, 0, 1.0]),
                    weight)
        f = pf.leg_forces_from_jacobian_N(J0, w)
        for i in legs:
            rows.add(f"survival, sail folded, wind from {math.degrees(al):.0f} deg: leg {i + 1} "
                     "force within design force", ca.vertcat(f[i] - F_des, -f[i] - F_des),
                     -ca.inf, 0.0, "N", FORCE_ROW_N)

    stroke = 2.0 * G * spec.tilt_limit_rad
    cost = (k.cost_per_area_m2 * area + k.cost_per_mass_kg * m
            + k.cost_per_leg_kJ * 6.0 * F_des * stroke / 1000.0)
    kappa = pf.frobenius_condition_number(J0, design.upper_side_m / math.sqrt(3.0))
    L_closed, L_open = design.leg_length_closed_m, design.leg_length_open_m
    # a cylinder retracted to L_c gives a stroke of at most L_c − (its end fittings and seals)
    rows.add("leg stroke within what a cylinder of the closed length gives",
             2.0 * L_closed - L_open, "cylinder_dead_length_m", ca.inf, "m", 1.0)
    rows.add("section height within radial chord",
             design.section_height_m - 0.5 * (design.outer_diameter_m - design.inner_diameter_m),
             -ca.inf, 0.0, "m", 0.1)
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
        "inertia_kg_m2": terms.inertia_kg_m2, "tilt_stiffness_Nm_rad": terms.stiffness_Nm_rad,
        "omega_rad_s": omega, "period_s": 2.0 * math.pi / omega, "planform_area_m2": area,
        "aspect_ratio": terms.aspect_ratio, "breakdown_angle_rad": design.breakdown_angle_rad(),
        "stall_angle_rad": terms.stall_angle_rad,
        "condition_proxy": kappa, "leg_rate_norm_m_rad": terms.leg_rate_norm_m_rad,
        "home_leg_lengths_m": terms.home_leg_lengths_m, "leg_stroke_m": stroke,
        "arm_m": terms.arm_m, "tilt_damping_Nms_rad": terms.damping_Nms_rad,
        "tilt_friction_Nm": terms.friction_moment_Nm, "survival_drag_N": f_fold})
    return rows, outputs


class DesignNLP:
    """The NLP of one :class:`~.spec.DesignSpec`, built once; :meth:`solve` re-solves it.

    Attributes
    ----------
    layout : VariableLayout
        Names, units and scales of the decision vector.
    x_names, x_units : list of str
        The variables' names and units (the layout's).
    x_scale : numpy.ndarray
        What each variable is divided by in the NLP (its unit's nominal value).
    row_names, row_units : list of str
        Every scalar constraint row's name and unit.
    row_lower, row_upper : list
        Every row's bounds as built: numbers or the names of limits (:meth:`row_bounds` looks
        them up).
    row_scale : numpy.ndarray
        What each row is divided by in the NLP (in the row's unit): IPOPT's tolerance on the
        scaled row is this many units.
    aero_names : tuple of str
        The fitted model's constants that follow the site in p (:func:`takes_aero_parameters`;
        empty otherwise): :meth:`solve` and :meth:`evaluate` take their values as ``aero``.
    """

    def __init__(self, spec: DesignSpec, ipopt_options: dict | None = None):
        self.spec = spec
        self.layout = spec.layout()
        self.x_names = list(self.layout.names)
        self.x_units = list(self.layout.units)
        self.x_scale = self.layout.scales
        xs = ca.SX.sym("x_scaled", len(self.x_names))
        site, p = Site.symbols()
        x = xs * ca.DM(self.x_scale)
        built = spec
        self.aero_names: tuple[str, ...] = ()
        if takes_aero_parameters(spec):
            c = ca.SX.sym("aero", len(FITTED_AERO_CONSTANTS))
            fitted = FittedAeroConstants(**{n: c[i] for i, n in enumerate(FITTED_AERO_CONSTANTS)})
            built = replace(spec, constants=replace(spec.constants, fitted_aero=fitted))
            p = ca.vertcat(p, c)
            self.aero_names = FITTED_AERO_CONSTANTS
        rows, outputs = build_expressions(built, x, site)
        rows = rows.expanded()
        self.row_names, self.row_units = rows.names, rows.units
        self.row_lower, self.row_upper = rows.lower, rows.upper
        self.row_scale = np.array(rows.scales)
        g_phys = ca.vertcat(*rows.exprs)
        g_scaled = g_phys / ca.DM(self.row_scale)
        self.objective_scale = {"aep": -AEP_SCALE_J, "cost": COST_SCALE,
                                "peak_leg_force": FORCE_SCALE_N}[spec.objective]
        f = self.objective(outputs, x)
        self.nlp = {"x": xs, "p": p, "f": f, "g": g_scaled}
        names = list(outputs)
        self.output_names = names
        self.model = ca.Function("design_model", [xs, p],
                                 [g_phys, *[outputs[n] for n in names]])
        self._options = ipopt_options or {}
        self._solvers: dict = {}  # IPOPT by (warm, polish); "kkt", "derivatives": Functions

    def objective(self, outputs: dict, x):
        """The NLP's objective (scaled by :attr:`objective_scale`) from the model's outputs at
        physical ``x``."""
        phys = {"aep": outputs["aep_J"], "cost": outputs["cost"],
                "peak_leg_force": self.layout.value(x, "leg_force_design_N")}
        return phys[self.spec.objective] / self.objective_scale

    def ipopt_options(self, warm: bool) -> dict:
        """IPOPT's options: exact Hessian, the adaptive barrier without its fall-back to
        monotone mode (measured on the shipped studies, it takes half the iterations from the
        cold start, README); the warm one starts from the given primal-dual point. The periodic
        model always uses warm-start options and a monotone barrier: its starts lie near a
        solution (the adaptive barrier update moved the free-design stage away to the
        no-swing orbits)."""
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
        return ipopt

    def solver(self, warm: bool, polish: bool = False) -> ca.Function:
        """The IPOPT solver (:meth:`ipopt_options`); the periodic model has one (its build
        dominates a solve) and a polishing one (:data:`POLISH_TOL`) on the same derivative
        Functions."""
        warm = warm or self.spec.periodic
        key = (warm, polish)
        if key not in self._solvers:
            ipopt = self.ipopt_options(warm)
            if polish:
                # from a converged end: a barrier near its own complementarity, so IPOPT does
                # not first re-centre away from the active bounds (μ_init 1e-6 took 51
                # iterations on one end, 3 on others)
                ipopt |= {"tol": POLISH_TOL, "acceptable_tol": 100.0 * POLISH_TOL,
                          "mu_init": 0.1 * POLISH_TOL}
            options = {"ipopt": ipopt, "print_time": False}
            if self.spec.periodic:
                options |= self._periodic_derivatives()
            self._solvers[key] = ca.nlpsol("design", "ipopt", self.nlp, options)
        return self._solvers[key]

    def _periodic_derivatives(self) -> dict:
        """IPOPT's Jacobian and Hessian Functions of the periodic NLP: one bin's derivatives,
        mapped by the chain rule (CasADi's of the inlined graph took 58 s to build: module
        docstring of :mod:`.bin_derivatives`), built once."""
        if "derivatives" not in self._solvers:
            from .bin_derivatives import periodic_derivatives

            self._solvers["derivatives"] = periodic_derivatives(
                self.spec, build_expressions, self.objective, self.x_scale, self.row_scale,
                self.layout.bin_slice)
        return self._solvers["derivatives"]

    def params(self, site, aero: FittedAeroConstants | None = None) -> np.ndarray:
        """The parameter vector p: the site's (a :class:`~.spec.Site` or its vector), then the
        fitted model's constants (:attr:`aero_names`) of ``aero``, the spec's own when None.
        ValueError for ``aero`` given to an NLP whose constants are built in."""
        p = Site.of(site).vector()
        if not self.aero_names:
            if aero is not None:
                raise ValueError("this design NLP has its aerodynamic constants built in (a "
                                 "periodic, robust or ring_wing NLP): aero must be None")
            return p
        values = (self.spec.constants.fitted_aero if aero is None else aero).values()
        return np.concatenate([p, [float(values[n]) for n in self.aero_names]])

    def row_bounds(self, limits: dict) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of every row, scaled (divided by :attr:`row_scale`), limit names
        looked up in ``limits``."""
        lo = resolve_bounds(self.row_lower, limits) / self.row_scale
        hi = resolve_bounds(self.row_upper, limits) / self.row_scale
        return lo, hi

    def default_bounds(self) -> dict[str, tuple[float, float]]:
        """Bounds a caller may leave out: the cylinder lengths (the leg rows bound them)."""
        return {"leg_length_closed_m": (0.0, 1e3), "leg_length_open_m": (0.0, 1e3)}

    def x_bounds(self, bounds: dict[str, tuple[float, float]]) -> tuple[np.ndarray, np.ndarray]:
        """Physical bounds per variable name; bin variables by their base name for all bins, or
        one bin's by its full name (``bin0_amplitude_rad``; the cylinder's closed and open
        lengths default to [0, 1000] m: the leg rows bound them)."""
        bounds = self.default_bounds() | bounds
        lo, hi = [], []
        for name in self.x_names:
            base = name if name in bounds else base_name(name)
            if base not in bounds:
                raise ValueError(f"bounds must give {base!r} (lower, upper)")
            a, b = (float(v) for v in bounds[base])
            if not (math.isfinite(a) and math.isfinite(b) and a <= b):
                raise ValueError(f"bounds[{base!r}] must be finite with lower <= upper, got "
                                 f"{bounds[base]!r}")
            lo.append(a)
            hi.append(b)
        return np.array(lo), np.array(hi)

    def evaluate(self, x_phys, site, aero: FittedAeroConstants | None = None
                 ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """(constraint rows, outputs) at physical x (numeric), the site (a :class:`Site`
        or its vector) and the aerodynamic constants ``aero`` (:meth:`params`)."""
        return self._evaluate_p(x_phys, self.params(site, aero))

    def _evaluate_p(self, x_phys, params) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        res = self.model(np.asarray(x_phys) / self.x_scale, params)
        outs = {}
        for n, v in zip(self.output_names, res[1:], strict=True):
            outs[n] = bk.to_float(v) if v.numel() == 1 else bk.to_numpy(v)
        return bk.to_numpy(res[0]), outs

    def solve(self, site, limits: dict, bounds: dict, x0_phys, lam_x0=None, lam_g0=None,
              warm: bool = False, polish: bool = False,
              aero: FittedAeroConstants | None = None) -> DesignSolution:
        """One IPOPT solve from x0 (physical); status "optimal" only on Solve_Succeeded or
        Solved_To_Acceptable_Level. ``site`` a :class:`Site` (or its vector). ``polish``: to
        :data:`POLISH_TOL` (a converged end's nearly flat directions pinned). ``aero``: the
        fitted model's constants (:meth:`params`; the spec's own when None)."""
        params = self.params(site, aero)
        lbx, ubx = self.x_bounds(bounds)
        lbg, ubg = self.row_bounds(limits)
        x0 = np.clip(np.asarray(x0_phys, dtype=float), lbx, ubx) / self.x_scale
        args = {"x0": x0, "p": params, "lbx": lbx / self.x_scale, "ubx": ubx / self.x_scale,
                "lbg": lbg, "ubg": ubg}
        use_warm = warm and lam_x0 is not None and lam_g0 is not None
        if use_warm:
            args.update(lam_x0=lam_x0, lam_g0=lam_g0)
        solver = self.solver(use_warm, polish)
        t0 = time.perf_counter()
        sol = solver(**args)
        wall = time.perf_counter() - t0
        stats = solver.stats()
        rs = stats.get("return_status", "unknown")
        its = stats.get("iterations", {})
        history = {k: [float(v) for v in its.get(k, [])] for k in ("obj", "inf_pr", "inf_du")}
        return self._solution(status_of(rs), rs, int(stats.get("iter_count", -1)), wall,
                              bk.to_numpy(sol["x"]), bk.to_numpy(sol["lam_x"]),
                              bk.to_numpy(sol["lam_g"]), params, limits, lbx, ubx, history)

    def _solution(self, status, rs, iters, wall, xs, lam_x, lam_g, params, limits, lbx, ubx,
                  history):
        x = xs * self.x_scale
        g, outs = self._evaluate_p(x, params)
        lo = np.array(self.row_bounds(limits)[0]) * self.row_scale
        hi = np.array(self.row_bounds(limits)[1]) * self.row_scale
        rows = [(n, float(v), float(a), float(b), un) for n, v, a, b, un in
                zip(self.row_names, g, lo, hi, self.row_units, strict=True)]
        if status == "optimal":
            # an interior-point end leaves μ/slack on rows that do not bind: only rows and
            # bounds within ACTIVE_TOL of a bound carry a sensitivity (the certificate's set)
            lbg_s, ubg_s = self.row_bounds(limits)
            active_g = _near(g / self.row_scale, lbg_s) | _near(g / self.row_scale, ubg_s)
            active_x = (_near(xs, np.asarray(lbx) / self.x_scale)
                        | _near(xs, np.asarray(ubx) / self.x_scale))
            sens = self._sensitivities(np.where(active_x, lam_x, 0.0),
                                       np.where(active_g, lam_g, 0.0), lbx, ubx, xs)
        else:
            sens = []
        return DesignSolution(status, rs, iters, wall, objective_of(self.spec, x, outs), x,
                              list(self.x_names), lam_x, lam_g, xs, rows, outs, sens,
                              n_sails=self.spec.n_sails, history=history)

    def sensitivities(self, lam_x, lam_g, tol=1e-8) -> list[dict]:
        """The sensitivities of a solve's multipliers (λ_x, λ_g, CasADi's signs), as
        :meth:`solve` reports them: d(objective)/d(limit) per row or bound whose |λ| > ``tol``,
        largest magnitude first."""
        return self._sensitivities(lam_x, lam_g, None, None, None, tol)

    def _kkt_function(self):
        """(∇f and g as one function, the Jacobian of g by coloured AD: CasADi's symbolic
        jacobian of the periodic rows took 29 s, :class:`~.kkt.ColoredJacobian` about 1 s)."""
        if "kkt" not in self._solvers:
            from .kkt import ColoredJacobian

            xs, p = self.nlp["x"], self.nlp["p"]
            f, g = self.nlp["f"], self.nlp["g"]
            self._solvers["kkt"] = (ca.Function("design_kkt", [xs, p], [ca.gradient(f, xs), g]),
                                    ColoredJacobian(g, xs, p))
        return self._solvers["kkt"]

    def kkt_terms(self, x_phys, site, limits: dict, bounds: dict,
                  active_tol: float = 1e-6) -> dict:
        """What the KKT conditions ∇f + Jᵀλ_g + λ_x = 0 (scaled NLP, CasADi's signs: λ ≥ 0 at
        an upper bound, ≤ 0 at a lower one, 0 off the active set) need at ``x_phys``, with no
        solve: ``grad`` (∇f), ``jac`` (J, scipy CSC), ``g`` and ``x`` (scaled), and the active
        sets as masks, ``g_lower``/``g_upper``/``x_lower``/``x_upper``: rows and bounds within
        ``active_tol`` (scaled, relative above 1) of the bound (both for an equality or a fixed
        variable)."""
        xs = np.asarray(x_phys, dtype=float) / self.x_scale
        params = self.params(site)
        terms, jacobian = self._kkt_function()
        grad, g = terms(xs, params)
        grad, g = bk.to_numpy(grad).ravel(), bk.to_numpy(g).ravel()
        J = jacobian(xs, params)
        lbg, ubg = self.row_bounds(limits)
        lbx, ubx = (b / self.x_scale for b in self.x_bounds(bounds))

        def near(v, b):
            return _near(v, b, active_tol)

        return {"grad": grad, "jac": J, "g": g, "x": xs, "g_lower": near(g, lbg),
                "g_upper": near(g, ubg), "x_lower": near(xs, lbx), "x_upper": near(xs, ubx)}

    def sensitivity_factors(self) -> tuple[np.ndarray, np.ndarray]:
        """(per row, per variable) the factor that turns a multiplier into its sensitivity
        (:meth:`sensitivities`: d objective / d limit = factor × λ)."""
        f_ref = abs(self.objective_scale)
        sign = -1.0 if self.objective_scale < 0 else 1.0
        return -sign * f_ref / self.row_scale, -sign * f_ref / self.x_scale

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
                            / self.row_scale[i],
                            "unit": f"{unit} per {self.row_units[i]}"})
        for i, lam in enumerate(lam_x):
            if abs(lam) > tol:
                side = "upper" if lam > 0 else "lower"
                out.append({"constraint": f"bound: {self.x_names[i]} ({side})",
                            "d_objective_d_limit": -sign * float(lam) * f_ref / self.x_scale[i],
                            "unit": f"{unit} per {self.x_units[i]}"})
        return sorted(out, key=lambda r: -abs(r["d_objective_d_limit"]))


@lru_cache(maxsize=_CACHE_SIZE)
def design_nlp(spec: DesignSpec) -> DesignNLP:
    """The NLP of ``spec``, built on first use and kept (the last few structures: a build of
    the periodic NLP takes seconds, a sweep re-solves one structure)."""
    return DesignNLP(spec)
