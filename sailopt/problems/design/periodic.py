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
  profile's β_M as stall angle; u ∈ [u_min, 1] the windage, a control per collocation interval.
* Legs (linearised about home, :mod:`sailopt.physics.tilt`): leg i stretches g_i (φ − φ_n) with
  g = ∂L/∂φ about P; K_φ = λ I_P (λ the mode's eigenvalue: legs, geometric stiffness and
  gravity's −m g (L_cm − z_p)), c_φ = c Σ g_i², F_φ = F_c Σ|g_i| (friction of each leg, smoothed over
  ω_ε = 0.01 rad/s). By the platform's three-fold symmetry Σ g_i² is the same for every wind
  direction (tested); Σ|g_i| is averaged over the sampled directions. The bin's preload s (m) in
  the pattern l_c,i = s g_i/|g| moves the springs' neutral tilt to φ_n = −s/|g|.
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

Per bin j the NLP has the period T_j, the preload s_j, the node states Z_j and the windage of
each interval U_j; rows: collocation, continuity with periodicity, the phase φ̇(0) = 0 (the cycle
starts at a turning point), and at every node: tilt within β_M of the profile, spring deflection
G|φ − φ_n| within the spring stroke, leg force G|k(φ − φ_n) + c φ̇| + F_qs within the design
force; the windage change between intervals within the actuator's rate × T/N (wrapping
round the cycle); the cycle-mean power within the drag-device bound (C_D at the study's tilt limit).

Two choices to know: "tilt within β_M" is the seeds' operating rule on the TILT (flow breaks
off at the tilt β_M, seed 000 §3.1); the aerodynamics see the incidence of the apparent wind,
which on a fast forward stroke exceeds the tilt, stall included. The drag-device row takes C_D
at the study's tilt limit β; ``sailopt check`` re-checks each orbit against the bound with C_D
at the orbit's own largest incidence (:func:`incidence_rad`), the device's real drag.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from sailopt.physics.limits import drag_device_power_coefficient_max
from sailopt.physics.station import Design, TiltTerms
from sailopt.physics.tilt import (
    TILT_PARAMETERS,
    TILT_STATE_NAMES,
    TILT_STATE_SCALE,
    ModelConstants,
    aero_moment_Nm,
    electrical_power_W,
    tilt_rhs,
)

from ..collocation.periodic import CycleDynamics, collocation_residuals
from .layout import VariableLayout, bin_parts, identity_nodes
from .rows import Rows
from .spec import DesignSpec, Site


def tilt_cycle_dynamics(k: ModelConstants) -> CycleDynamics:
    """The tilt model as a :class:`CycleDynamics` (p = :data:`TILT_PARAMETERS`, one control:
    the windage in [u_min, 1], u_min the vented windage), phase φ̇(0) = 0."""
    windage_bounds = (k.vented_windage, 1.0)
    return CycleDynamics(
        rhs=lambda x, u, p, d, t: tilt_rhs(x, u[0], p, k),
        power_W=lambda x, u, p, d, t: electrical_power_W(x, p),
        n_state=2, n_control=1, n_parameter=len(TILT_PARAMETERS),
        phase=lambda x, p: x[1], control_lower=(float(windage_bounds[0]),),
        control_upper=(float(windage_bounds[1]),), time_invariant=True,
        state_names=TILT_STATE_NAMES, state_scale=TILT_STATE_SCALE)


_SCALE = np.asarray(TILT_STATE_SCALE)


def scaled_jacobian(f, x):
    """S⁻¹ A S with A = ∂f/∂x (f the symbolic :func:`tilt_rhs` at x), S = diag of the state
    scales: the variational equation's matrix in scaled coordinates."""
    return ca.jacobian(f, x) * ca.DM(np.outer(1.0 / _SCALE, _SCALE))


def variational_rhs(xa, windage, q, k: ModelConstants):
    """[ẋ; vec(Ψ̇)] of the tilt model with its variational equation in scaled coordinates:
    Ψ̇ = S⁻¹ A S Ψ, A = ∂f/∂x, S = diag(:data:`TILT_STATE_SCALE`), Ψ(0) = I; Ψ(T) = S⁻¹ Φ(T) S
    has the Floquet multipliers of the monodromy Φ(T). ``xa`` = [φ, φ̇, vec(Ψ)] (symbolic)."""
    x = xa[:2]
    f = tilt_rhs(x, windage, q, k)
    return ca.vertcat(f, ca.vec(ca.mtimes(scaled_jacobian(f, x), ca.reshape(xa[2:], 2, 2))))


def variational_functions(k: ModelConstants) -> dict[str, ca.Function]:
    """The augmented system's rhs and power as :func:`collocation_residuals` wants them."""
    xa, u = ca.SX.sym("xa", 6), ca.SX.sym("u", 1)
    q, d, t = ca.SX.sym("q", len(TILT_PARAMETERS)), ca.SX.sym("d", 0), ca.SX.sym("t")
    return {"rhs": ca.Function("rhs", [xa, u, q, d, t], [variational_rhs(xa, u[0], q, k)]),
            "power": ca.Function("power", [xa, u, q, d, t], [electrical_power_W(xa, q)])}


def jury_rows(Psi_T, radius: float):
    """Rows ≤ 0 ⇔ both eigenvalues of the real 2×2 Ψ(T) lie in the disc of ``radius`` (Jury:
    det ≤ ρ² and |tr| ≤ ρ + det/ρ), times ρ: [det − ρ², ρ tr − ρ² − det, −ρ tr − ρ² − det]."""
    det = Psi_T[0] * Psi_T[3] - Psi_T[1] * Psi_T[2]
    tr = Psi_T[0] + Psi_T[3]
    r2 = radius * radius
    return ca.vertcat(det - r2, radius * tr - r2 - det, -radius * tr - r2 - det)


def monodromy_nodes(Z, U, T: float, q, n_intervals: int, degree: int,
                    k: ModelConstants) -> np.ndarray:
    """Ψ at every node (4 × n_nodes, column-major vec) of the collocated variational equation
    along the numeric orbit (Z, U): per interval the K collocation equations are linear in Ψ,
    solved exactly, so a start carries a consistent Ψ and the NLP's Ψ(T) can be re-derived."""
    tau = list(ca.collocation_points(degree, "radau"))
    C, D, _ = (np.asarray(m) for m in ca.collocation_coeff(tau))
    x, uu = ca.SX.sym("x", 2), ca.SX.sym("u", 1)
    qs = ca.SX.sym("q", len(TILT_PARAMETERS))
    A_fn = ca.Function("A", [x, uu, qs], [scaled_jacobian(tilt_rhs(x, uu[0], qs, k), x)])
    h = T / n_intervals
    K1 = degree + 1
    out = np.zeros((4, n_intervals * K1))
    Psi0 = np.eye(2)
    for i in range(n_intervals):
        cols = range(i * K1, (i + 1) * K1)
        A = [np.asarray(A_fn(Z[:, c], U[0, i], q)) for c in cols]
        # Σ_j C[j, r] Ψ_j = h A_r Ψ_r, r = 1..K (C's column r−1), Ψ_0 given
        M = np.zeros((2 * degree, 2 * degree))
        rhs = np.zeros((2 * degree, 2))
        for r in range(degree):
            rhs[2 * r:2 * r + 2] = -C[0, r] * Psi0
            for j in range(1, K1):
                M[2 * r:2 * r + 2, 2 * (j - 1):2 * j] += C[j, r] * np.eye(2)
            M[2 * r:2 * r + 2, 2 * r:2 * r + 2] -= h * A[r + 1]
        sol = np.linalg.solve(M, rhs)
        nodes = [Psi0] + [sol[2 * r:2 * r + 2] for r in range(degree)]
        for j, c in enumerate(cols):
            out[:, c] = nodes[j].ravel(order="F")
        Psi0 = sum(float(np.ravel(D)[j]) * nodes[j] for j in range(K1))
    return out, Psi0


def node_times_s(period_s, n_intervals: int, degree: int, scheme: str = "radau"):
    """Times (s) of the node columns: (k + τ_r)/N · T, τ_0 = 0."""
    tau = np.concatenate([[0.0], np.asarray(ca.collocation_points(degree, scheme))])
    k = np.repeat(np.arange(n_intervals), degree + 1)
    return period_s * (k + np.tile(tau, n_intervals)) / n_intervals


def periodic_bins(spec: DesignSpec, layout: VariableLayout, x, design: Design,
                  terms: TiltTerms, wind_at_sail_m_s: list, site: Site, rows: Rows):
    """Rows and outputs of every bin's periodic orbit (each bin's block of ``x``: the layout of
    :func:`~.layout.periodic_bin_variables`). Returns (power list, outputs dict of per-bin
    lists)."""
    k = spec.constants
    N, K = spec.n_intervals, spec.degree
    fn = variational_functions(k)
    tau = np.asarray(ca.collocation_points(K, "radau"))
    G, kk, c = design.leg_rate_max_m_rad, design.stiffness_N_m, design.damping_N_s_m
    rho = site.air_density_kg_m3
    headroom = design.leg_force_design_N - design.leg_force_static_N
    cd_limit = k.ring_wing(terms.aspect_ratio, terms.stall_angle_rad).coefficients(
        spec.tilt_limit_rad)[1]
    powers, outs = [], {key: [] for key in ("power_W", "drag_bound_W", "drag_coefficient_max",
                                            "orbit_period_s", "neutral_tilt_rad",
                                            "floquet_radius")}
    for j, v in enumerate(spec.bin_speeds_m_s):
        T, s, Z, U, Psi = bin_parts(layout.bin_block(x, j), N, K)
        v_sail = wind_at_sail_m_s[j]
        neutral = -s / terms.leg_rate_norm_m_rad
        q = ca.vertcat(*terms.parameters(v_sail, neutral, rho, k.generator_efficiency))
        colloc, continuity, mean_power = collocation_residuals(
            fn, T, ca.vertcat(Z, Psi), U, q, type(Z)(0, 1), tau, (*TILT_STATE_SCALE, 1, 1, 1, 1))
        tag = f"bin {v:g} m/s"
        rows.add(f"{tag}: collocation", ca.vec(colloc[:2, :]), 0.0, 0.0, "-", 1.0)
        rows.add(f"{tag}: continuity and periodicity", ca.vec(continuity[:2, :]), 0.0, 0.0,
                 "-", 1.0)
        # the variational equation: Ψ(0) = I, continuous, not periodic; Ψ(T) is the monodromy
        rows.add(f"{tag}: variational equation (collocation)", ca.vec(colloc[2:, :]), 0.0, 0.0,
                 "-", 1.0)
        rows.add(f"{tag}: variational equation (continuity, identity at cycle start)",
                 ca.vertcat(ca.vec(continuity[2:, :N - 1]), Psi[:, 0] - ca.DM([1, 0, 0, 1])),
                 0.0, 0.0, "-", 1.0)
        psi_T = continuity[2:, N - 1] + Psi[:, 0]
        rows.add(f"{tag}: Floquet multipliers within radius {spec.floquet_radius:g} (Jury)",
                 jury_rows(psi_T, spec.floquet_radius), -ca.inf, 0.0, "-", 1.0)
        rows.add(f"{tag}: phase, tilt rate zero at cycle start", Z[1, 0], 0.0, 0.0, "rad/s",
                 0.1)
        phi, rate = Z[0, :].T, Z[1, :].T
        rel = phi - neutral
        force = G * (kk * rel + c * rate)
        # node values tightened by the margin: the orbit peaks between the nodes
        widen = 1.0 / (1.0 - spec.node_margin)
        rows.add(f"{tag}: tilt within breakdown angle",
                 widen * ca.vertcat(phi, -phi) - terms.stall_angle_rad, -ca.inf, 0.0, "rad", 0.01,
                 per_node=2)
        rows.add(f"{tag}: spring deflection within stroke",
                 widen * ca.vertcat(G * rel, -G * rel), -ca.inf, "spring_stroke_m", "m", 0.1,
                 per_node=2)
        rows.add(f"{tag}: leg force (static + swing) within design force",
                 widen * ca.vertcat(force, -force) - headroom, -ca.inf, 0.0, "N", 1e4,
                 per_node=2)
        step = U[0, [(i + 1) % N for i in range(N)]] - U  # periodic: U_N = U_0
        rows.add(f"{tag}: windage change within actuator rate",
                 ca.vertcat(step.T, -step.T) - site.windage_rate_max_per_s * T / N, -ca.inf, 0.0,
                 "-", 0.1, per_node=2, node_word="interval")
        bound = drag_device_power_coefficient_max(cd_limit) * 0.5 * rho * terms.area_m2 \
            * v_sail**3
        rows.add(f"{tag}: cycle power within drag-device bound", mean_power - bound, -ca.inf,
                 0.0, "W", 10.0)
        powers.append(mean_power)
        det = psi_T[0] * psi_T[3] - psi_T[1] * psi_T[2]
        half_tr = 0.5 * (psi_T[0] + psi_T[3])
        disc = half_tr**2 - det
        # spectral radius of the 2×2: complex pair √det, real pair |tr|/2 + √disc
        radius = ca.if_else(disc < 0, ca.sqrt(ca.fabs(det)),
                            ca.fabs(half_tr) + ca.sqrt(ca.fmax(disc, 0)))
        for key, val in (("power_W", mean_power), ("drag_bound_W", bound),
                         ("floquet_radius", radius),
                         ("drag_coefficient_max", cd_limit), ("orbit_period_s", T),
                         ("neutral_tilt_rad", neutral)):
            outs[key].append(val)
    return powers, outs


def bin_block_from_cycle(period_s: float, amplitude_rad: float, windage: float,
                         preload_m: float, windage_bounds,
                         n_intervals: int, degree: int):
    """A start for one bin from a quasi-static cycle (period T, amplitude β, windage u,
    preload s): φ = −β cos(2πt/T) about 0, φ̇ its derivative, the windage swinging
    sinusoidally from u_min to u in phase with φ̇ (within the actuator rate where the
    quasi-static row "period long enough to open and vent" holds)."""
    u_lo, u_hi = (float(b) for b in windage_bounds)
    om = 2.0 * math.pi / period_s
    t = node_times_s(period_s, n_intervals, degree)
    Z = np.column_stack([-amplitude_rad * np.cos(om * t), amplitude_rad * om * np.sin(om * t)])
    mid = period_s * (np.arange(n_intervals) + 0.5) / n_intervals
    top = float(np.clip(windage, u_lo, u_hi))
    U = u_lo + (top - u_lo) * 0.5 * (1.0 + np.sin(om * mid))
    return np.concatenate([[period_s, preload_m], Z.ravel(), U, identity_nodes(t.size)])


def initial_bin_block(terms: TiltTerms, air_density_kg_m3: float, v_sail: float,
                      tilt_cap_rad: float, T_bounds, windage_bounds, n_intervals: int,
                      degree: int, k: ModelConstants):
    """A start for one bin from the design start's numeric tilt terms: T = 2π√(I/K_φ) (clipped
    to the bounds), φ = −A cos(2πt/T) with A = ½ of the admissible tilt, the neutral tilt
    centring the mean moment at half windage, windage open on the forward stroke (φ̇ > 0)."""
    inertia, stiff = float(terms.inertia_kg_m2), float(terms.stiffness_Nm_rad)
    T = float(np.clip(2.0 * math.pi * math.sqrt(inertia / stiff), *T_bounds))
    u_lo, u_hi = (float(b) for b in windage_bounds)
    q0 = terms.parameters(v_sail, 0.0, air_density_kg_m3, k.generator_efficiency)
    mean = float(aero_moment_Nm(0.0, 0.0, 0.5 * (u_lo + u_hi), q0, k))
    neutral = -mean / stiff
    amp = 0.5 * tilt_cap_rad
    t = node_times_s(T, n_intervals, degree)
    om = 2.0 * math.pi / T
    Z = np.column_stack([-amp * np.cos(om * t), amp * om * np.sin(om * t)])
    mid = T * (np.arange(n_intervals) + 0.5) / n_intervals
    U = np.where(np.sin(om * mid) > 0, u_hi, u_lo)
    s = -neutral * float(terms.leg_rate_norm_m_rad)
    return np.concatenate([[T, s], Z.ravel(), U, identity_nodes(t.size)])
