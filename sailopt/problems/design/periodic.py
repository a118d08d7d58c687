"""The ``periodic`` power model of the design NLP: per wind bin, the working body's periodic orbit
by direct collocation (free period,
:func:`sailopt.problems.collocation.periodic.collocation_residuals`), with the design variables
inside the dynamics.

**Model: the consistent model reduced to its tilt mode.** The body swings in the wind plane about
the pivot P of its lowest tilt mode at rest (:func:`sailopt.physics.tilt.lowest_tilt_mode`: the
6-DOF stiffness with the loaded legs' geometric terms and gravity, the rigid body's mass matrix; P is
z_p above the upper centroid), tilt φ (rad, > 0 downwind), state x = [φ, φ̇]:

    I_P φ̈ = M_a(φ, φ̇, u) − K_φ (φ − φ_n) − c_φ φ̇ − F_φ tanh(φ̇/ω_ε)

* M_a: the aerodynamic moment about P of :func:`sailopt.physics.dynamics.aerodynamic_load`
  restricted to the plane: sail centre at r_a (sin φ, cos φ) from P (r_a = L_m − z_p), apparent wind
  w = (v − r_a φ̇ cos φ, r_a φ̇ sin φ) (downwind, up), torus axis n = (sin φ, cos φ), incidence
  θ = atan2(w·n, |w_t|), F = ½ρ A u |w| (C_D w + (C_L/|w_t|)(|w|² n − (w·n) w)),
  M_a = r_a (cos φ F_x − sin φ F_z); C_L, C_D the ring-wing coefficients of
  :meth:`~sailopt.physics.tilt.ModelConstants.ring_wing` on the planform area A with the
  profile's β_M as stall angle; u the windage, set by the design's law
  (:func:`sailopt.physics.tilt.phase_locked_windage`) from the state: a sinusoid between the
  vented u_min and the bin's ceiling u_j locked to the swing's phase, estimated at the rest
  frequency ω₀ = √(K_φ/I_P), with the tilt guard. The 3-D runs apply the same law, so the orbit
  is one of the controlled station and its Floquet multipliers are the closed loop's.
* Legs (linearised about home, :mod:`sailopt.physics.tilt`): leg i stretches g_i (φ − φ_n) with
  g = ∂L/∂φ about P; K_φ = λ I_P (λ the mode's eigenvalue: legs, geometric stiffness and
  gravity's −m g (L_cm − z_p)), c_φ = c Σ g_i², F_φ = F_c Σ|g_i| (friction of each leg, smoothed over
  ω_ε = 0.01 rad/s). By the platform's three-fold symmetry Σ g_i² is the same for every wind
  direction (tested); Σ|g_i| is averaged over the sampled directions. The bin's preload s (m) in
  the pattern l_c,i = s g_i/|g| adds the springs' moment k|g|s (the legs' own stiffness k, as in
  the 3-D runs), so the neutral tilt is φ_n = −k|g|s/K_φ (:func:`neutral_tilt_rad`).
* The mode is the exact lowest eigenpair of the 6-DOF linearization at rest (the wind-plane
  pair is decoupled from the other directions by the platform's mirror planes; tested against
  the 12-state model); the second, stiffer wind-plane mode is truncated. As in the quasi-static
  model, the springs take the tilt only; the weight and the mean thrust
  are carried by a constant-force support per leg (ASSUMPTION, see :mod:`sailopt.physics.tilt`).
* The wind is taken at the fixed height H + L_m (the tilt's height change is second order) and
  the sail is open (the bins lie below the fold speed; the 3-D model's fold schedule is not
  applied).
* Electrical power η_gen c_φ φ̇² (the legs' PTO); its cycle average is the bin's power.

Energy balance of the orbit: ∮ M_a φ̇ dt = ∮ (c_φ φ̇² + F_φ φ̇ tanh(φ̇/ω_ε)) dt (tested).

Per bin j the NLP has the period T_j, the preload s_j, the law's ceiling u_j and the node
states Z_j; rows: collocation, continuity with periodicity, the closed loop's nontrivial
Floquet multiplier (the other is 1: the system is autonomous) within ``floquet_radius`` by
Liouville's formula (:func:`log_multiplier`), the phase φ̇(0) = 0 (the cycle starts
at a turning point), and at every node (tightened by ``node_margin``): tilt within the quasi-static
model's amplitude cap (1 − 4m) of the tilt limit, apparent incidence below the stall onset less
the margin (:func:`~.quasi_static.incidence_limit_rad`), spring deflection G|φ + s/|g|| within
the spring stroke, leg force G|k(φ + s/|g|) + c φ̇| + F_qs within the design force, the law's
command rate |du/dt| = |∇u · f| within the actuator's rate; the cycle-mean power within the
drag-device bound (C_D at the incidence limit).
These are the quasi-static model's rows (:mod:`.quasi_static`) on the orbit instead of the
harmonic cycle, so both power models' designs meet the same 3-D verification.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from sailopt.physics.limits import drag_device_power_coefficient_max
from sailopt.physics.station import Design, TiltTerms
from sailopt.physics.tilt import (
    TILT_PARAMETERS,
    TILT_STATE_SCALE,
    ModelConstants,
    aero_moment_Nm,
    closed_loop_tilt_rhs,
    closed_loop_windage,
    electrical_power_W,
    incidence_rad,
)

from ..collocation.periodic import collocation_residuals
from .layout import VariableLayout, bin_parts
from .quasi_static import amplitude_cap_rad, guard_amplitude_rad, incidence_limit_rad
from .rows import Rows
from .spec import DesignSpec, Site


def orbit_functions(k: ModelConstants, guard_amplitude_rad: float,
                    constants=None) -> dict[str, ca.Function]:
    """The closed-loop tilt model (:func:`~sailopt.physics.tilt.closed_loop_tilt_rhs`) as
    :func:`collocation_residuals` wants it: the control u is the windage law's ceiling u_j (the
    same in every interval), and the "power" is the pair [η c_φ φ̇² (W), div f (1/s)], so the
    quadrature gives the cycle-mean power and the mean divergence ∂φ̈/∂φ̇ whose integral is
    the log of the nontrivial Floquet multiplier (:func:`log_multiplier`). ``constants``: the
    SX column of symbols that ``k``'s fitted aerodynamic constants are (the parametric
    sensitivities, :mod:`.scenarios`), the functions' "design" input d; None: d is empty."""
    x, u = ca.SX.sym("x", 2), ca.SX.sym("u", 1)
    q, t = ca.SX.sym("q", len(TILT_PARAMETERS)), ca.SX.sym("t")
    d = ca.SX.sym("d", 0) if constants is None else constants
    f = closed_loop_tilt_rhs(x, u[0], guard_amplitude_rad, q, k)
    divergence = ca.jacobian(f[1], x[1])
    return {"rhs": ca.Function("rhs", [x, u, q, d, t], [f]),
            "power": ca.Function("power", [x, u, q, d, t],
                                 [ca.vertcat(electrical_power_W(x, q), divergence)])}


def log_multiplier(period_s, mean_divergence_per_s):
    """ln μ₂ = ∮ div f dt = T · mean(div f) (-) of an orbit of the autonomous (closed-loop)
    planar system: one Floquet multiplier is exactly 1 (the flow's direction along the orbit),
    the other μ₂ = det Φ(T) = exp(∮ div f dt) (Liouville's formula), so the orbit is stable
    when ln μ₂ < 0, and no variational equation is needed."""
    return period_s * mean_divergence_per_s


def windage_rate_function(k: ModelConstants, guard_amplitude_rad: float,
                          constants=None) -> ca.Function:
    """(x, u_j, q) ↦ du/dt (1/s): the rate of the windage law's command along the closed-loop
    flow, ∇_x u(x) · f(x) (:func:`~sailopt.physics.tilt.closed_loop_windage`); with
    ``constants`` (as :func:`orbit_functions`) (x, u_j, q, c) ↦ du/dt."""
    x, u = ca.SX.sym("x", 2), ca.SX.sym("u")
    q = ca.SX.sym("q", len(TILT_PARAMETERS))
    command = closed_loop_windage(x, u, guard_amplitude_rad, q, k)
    flow = closed_loop_tilt_rhs(x, u, guard_amplitude_rad, q, k)
    extra = [] if constants is None else [constants]
    return ca.Function("windage_rate", [x, u, q, *extra],
                       [ca.mtimes(ca.jacobian(command, x), flow)])


def node_times_s(period_s, n_intervals: int, degree: int, scheme: str = "radau"):
    """Times (s) of the node columns: (k + τ_r)/N · T, τ_0 = 0."""
    tau = np.concatenate([[0.0], np.asarray(ca.collocation_points(degree, scheme))])
    k = np.repeat(np.arange(n_intervals), degree + 1)
    return period_s * (k + np.tile(tau, n_intervals)) / n_intervals


def neutral_tilt_rad(preload_m, design: Design, terms: TiltTerms):
    """φ_n = −k|g|s/K_φ (rad): the springs' neutral tilt under the preload pattern
    l_c,i = s g_i/|g| of amplitude s (m), whose moment k|g|s is carried by the legs' springs
    alone (k the leg stiffness), the same moment the 3-D runs apply."""
    return -design.stiffness_N_m * terms.leg_rate_norm_m_rad * preload_m / terms.stiffness_Nm_rad


ORBIT_OUTPUTS = ("power_W", "drag_bound_W", "drag_coefficient_max", "orbit_period_s",
                 "neutral_tilt_rad", "floquet_radius", "incidence_max_rad")
"""The per-bin outputs of the periodic model."""


BIN_INPUTS = TILT_PARAMETERS + ("leg_rate_max_m_rad", "stiffness_N_m", "damping_N_s_m",
                                 "leg_rate_norm_m_rad", "leg_force_headroom_N",
                                 "windage_rate_max_per_s")
"""What one bin's rows read of the design and the site (SI units as named): the tilt model's
parameters (:data:`~sailopt.physics.tilt.TILT_PARAMETERS`, the neutral tilt entry unused: the
bin's preload sets it) and the leg and actuator values of its hardware rows."""


def bin_inputs(design: Design, terms: TiltTerms, wind_at_sail_m_s, site: Site,
               k: ModelConstants) -> list:
    """The values of :data:`BIN_INPUTS` of one bin (floats or CasADi expressions)."""
    q = terms.parameters(wind_at_sail_m_s, 0.0, site.air_density_kg_m3, k.generator_efficiency)
    return q + [design.leg_rate_max_m_rad, design.stiffness_N_m, design.damping_N_s_m,
                terms.leg_rate_norm_m_rad,
                design.leg_force_design_N - design.leg_force_static_N,
                site.windage_rate_max_per_s]


def periodic_bins(spec: DesignSpec, layout: VariableLayout, x, design: Design,
                  terms: TiltTerms, wind_at_sail_m_s: list, site: Site, rows: Rows,
                  constants=None):
    """Rows and outputs of every bin's periodic orbit (each bin's block of ``x``: the layout of
    :func:`~.layout.periodic_bin_variables`). Returns (power list, outputs dict of per-bin
    lists). ``constants``: as :class:`OrbitModel`'s."""
    model = OrbitModel(spec, constants)
    powers, outs = [], {key: [] for key in ORBIT_OUTPUTS}
    for j, v in enumerate(spec.bin_speeds_m_s):
        inputs = bin_inputs(design, terms, wind_at_sail_m_s[j], site, spec.constants)
        power, bin_outs = model.bin_rows(layout.bin_block(x, j), inputs, rows, f"bin {v:g} m/s")
        powers.append(power)
        for key in ORBIT_OUTPUTS:
            outs[key].append(bin_outs[key])
    return powers, outs


class OrbitModel:
    """One bin's periodic orbit, its rows and outputs, from the bin's block and its
    :data:`BIN_INPUTS`: the same for every bin, so the NLP can build it once as a CasADi
    Function (:meth:`function`) and map it over the bins. ``constants``: the SX column of
    symbols that ``spec``'s fitted aerodynamic constants are, an input of the orbit's functions
    (:func:`orbit_functions`; the parametric sensitivities), or None (numeric constants)."""

    def __init__(self, spec: DesignSpec, constants=None):
        self.spec = spec
        k = spec.constants
        self.guard = guard_amplitude_rad(spec.tilt_limit_rad, k)
        self.constants = constants
        self.fn = orbit_functions(k, self.guard, constants)
        self.law_rate = windage_rate_function(k, self.guard, constants)
        self.tau = np.asarray(ca.collocation_points(spec.degree, "radau"))

    def bin_rows(self, block, inputs, rows: Rows, tag: str):
        """Add one bin's rows (named with ``tag``) to ``rows``; returns (mean power W, outputs
        of :data:`ORBIT_OUTPUTS`)."""
        spec, k = self.spec, self.spec.constants
        n_q = len(TILT_PARAMETERS)
        G, kk, c, g_norm, headroom, rate_max = (inputs[n_q + i] for i in range(6))
        K_phi, area, ar, stall = inputs[1], inputs[5], inputs[6], inputs[7]
        rho, v_sail = inputs[8], inputs[9]
        T, s, u, Z = bin_parts(block, spec.n_intervals, spec.degree)
        neutral = -kk * g_norm * s / K_phi  # neutral_tilt_rad
        q = ca.vertcat(*[inputs[i] for i in range(10)], neutral, inputs[11])
        aero = [] if self.constants is None else [self.constants]
        colloc, continuity, means = collocation_residuals(
            self.fn, T, Z, ca.repmat(u, 1, spec.n_intervals), q,
            aero[0] if aero else type(Z)(0, 1), self.tau, TILT_STATE_SCALE)
        mean_power, log_mu = means[0], log_multiplier(T, means[1])
        rows.add(f"{tag}: collocation", ca.vec(colloc), 0.0, 0.0, "-", 1.0)
        rows.add(f"{tag}: continuity and periodicity", ca.vec(continuity), 0.0, 0.0, "-", 1.0)
        rows.add(f"{tag}: closed-loop Floquet multiplier within {spec.floquet_radius:g} "
                 "(Liouville: ln μ₂ = ∮ div f dt)", log_mu - math.log(spec.floquet_radius),
                 -ca.inf, 0.0, "-", 1.0)
        rows.add(f"{tag}: phase, tilt rate zero at cycle start", Z[1, 0], 0.0, 0.0, "rad/s",
                 0.1)
        phi, rate = Z[0, :].T, Z[1, :].T
        # the springs' geometric deflection per |g_i| (rad): tilt plus the preload pattern
        rel = phi + s / g_norm
        force = G * (kk * rel + c * rate)
        incidence = ca.vertcat(*[incidence_rad(Z[0, i], Z[1, i], q) for i in range(Z.shape[1])])
        # node values tightened by the margin: the orbit peaks between the nodes
        widen = 1.0 / (1.0 - spec.node_margin)
        inc_limit = incidence_limit_rad(stall, k)
        rows.add(f"{tag}: tilt within the tilt limit less the 3-D and turbulence margin",
                 widen * ca.vertcat(phi, -phi) - amplitude_cap_rad(spec.tilt_limit_rad, k),
                 -ca.inf, 0.0, "rad", 0.01, per_node=2)
        rows.add(f"{tag}: apparent incidence below the stall onset less the 3-D margin",
                 widen * ca.vertcat(incidence, -incidence) - inc_limit, -ca.inf, 0.0, "rad",
                 0.01, per_node=2)
        rows.add(f"{tag}: spring deflection within stroke",
                 widen * ca.vertcat(G * rel, -G * rel), -ca.inf, "spring_stroke_m", "m", 0.1,
                 per_node=2)
        rows.add(f"{tag}: leg force (static + swing) within design force",
                 widen * ca.vertcat(force, -force) - headroom, -ca.inf, 0.0, "N", 1e4,
                 per_node=2)
        # the law's command u(x) changes at du/dt = ∇u · f along the orbit: the actuator's rate
        rate_u = ca.vertcat(*[self.law_rate(Z[:, i], u, q, *aero) for i in range(Z.shape[1])])
        rows.add(f"{tag}: windage command within the actuator's rate",
                 widen * ca.vertcat(rate_u, -rate_u) - rate_max, -ca.inf, 0.0, "1/s", 0.1,
                 per_node=2)
        cd_limit = k.ring_wing(ar, stall).coefficients(inc_limit)[1]
        bound = drag_device_power_coefficient_max(cd_limit) * 0.5 * rho * area * v_sail**3
        rows.add(f"{tag}: cycle power within drag-device bound", mean_power - bound, -ca.inf,
                 0.0, "W", 10.0)
        outs = {"power_W": mean_power, "drag_bound_W": bound, "floquet_radius": ca.exp(log_mu),
                "drag_coefficient_max": cd_limit, "orbit_period_s": T,
                "neutral_tilt_rad": neutral, "incidence_max_rad": ca.mmax(ca.fabs(incidence))}
        return mean_power, outs

    def function(self, n_block: int) -> tuple[ca.Function, Rows]:
        """(F, rows): F(block, inputs) ↦ (every row of one bin in the order of ``rows``, an
        expanded :class:`Rows` whose names carry the tag "bin", and the mean power W), SX."""
        block = ca.SX.sym("block", n_block)
        inputs = ca.SX.sym("inputs", len(BIN_INPUTS))
        rows = Rows()
        power, _ = self.bin_rows(block, [inputs[i] for i in range(len(BIN_INPUTS))], rows,
                                 "bin")
        rows = rows.expanded()
        return ca.Function("orbit_bin", [block, inputs], [ca.vertcat(*rows.exprs), power]), rows


def bin_block_from_cycle(period_s: float, amplitude_rad: float, windage: float,
                         preload_m: float, n_intervals: int, degree: int):
    """A start for one bin from a quasi-static cycle (period T, amplitude β, windage ceiling u,
    preload s): φ = −β cos(2πt/T) about 0 (the cycle starts at the upwind turning point),
    φ̇ its derivative; the windage law of the cycle is the orbit's."""
    om = 2.0 * math.pi / period_s
    t = node_times_s(period_s, n_intervals, degree)
    Z = np.column_stack([-amplitude_rad * np.cos(om * t), amplitude_rad * om * np.sin(om * t)])
    return np.concatenate([[period_s, preload_m, windage], Z.ravel()])


def initial_bin_block(terms: TiltTerms, stiffness_N_m: float, air_density_kg_m3: float,
                      v_sail: float, tilt_cap_rad: float, T_bounds, windage_bounds,
                      n_intervals: int, degree: int, k: ModelConstants):
    """A start for one bin from the design start's numeric tilt terms: T = 2π√(I/K_φ) (clipped
    to the bounds), φ = −A cos(2πt/T) with A = ½ of the admissible tilt, the preload centring
    the mean moment at half windage with the springs' moment k|g|s, the windage ceiling at its
    upper bound."""
    inertia, stiff = float(terms.inertia_kg_m2), float(terms.stiffness_Nm_rad)
    T = float(np.clip(2.0 * math.pi * math.sqrt(inertia / stiff), *T_bounds))
    u_lo, u_hi = (float(b) for b in windage_bounds)
    q0 = terms.parameters(v_sail, 0.0, air_density_kg_m3, k.generator_efficiency)
    mean = float(aero_moment_Nm(0.0, 0.0, 0.5 * (u_lo + u_hi), q0, k))
    s = mean / (stiffness_N_m * float(terms.leg_rate_norm_m_rad))
    return bin_block_from_cycle(T, 0.5 * tilt_cap_rad, u_hi, s, n_intervals, degree)
