"""The certificate's checks of a ``periodic`` design's orbits, without the NLP's graph.

The tilt model's coefficients are rebuilt from the recorded design
(:meth:`sailopt.physics.station.Design.tilt_terms` on numbers): the tilt mode (pivot height,
inertia about the pivot, eigenvalue) from the 12-state model's linearization at rest
(:func:`design_full_model.rest_tilt_mode`, scipy's eigensolver, not the NLP's closed form); the
tilt leg rates g about that pivot from :mod:`sailopt.physics.platform`'s numeric Jacobian at
home (on the NLP's wind directions for the averaged coefficients, |g_i| exactly in the friction;
the largest |g_i| over every direction exactly, |(g_i(0), g_i(π/2))|). Each orbit is
re-simulated from its recorded x(0) over its recorded period with SciPy's adaptive DOP853 (rtol
1e-10) under the design's windage law (:func:`sailopt.physics.tilt.closed_loop_tilt_rhs`, the
bin's recorded ceiling), the electrical energy integrated as a third state. Checked: the orbit
closes, tilt within β and β_M, apparent incidence below β_M, spring deflection and leg force
within their limits on 32 samples per interval, cycle power equal to the NLP's within
:data:`POWER_REL_TOL`, and the Floquet multipliers of the monodromy matrix (central differences
of the flow map): the windage law makes the system autonomous, so one multiplier is 1 (checked
within :data:`TRIVIAL_MULTIPLIER_TOL`, the orbit's direction) and the other, det M, must lie
inside the unit circle.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ..physics import tilt as tm
from ..physics.limits import drag_device_power_coefficient_max
from ..physics.station import Design, TiltTerms
from ..problems.design.periodic import neutral_tilt_rad
from ..problems.design.quasi_static import guard_amplitude_rad
from .design_full_model import rest_tilt_mode

CLOSURE_TOL = 1e-3
"""Largest |x(T) − x(0)| of a closed orbit in units of the state scales (0.1 rad, 0.3 rad/s)."""
POWER_REL_TOL = 1e-2
"""Re-simulated cycle power against the NLP's: relative tolerance (plus 1e-4 W absolute)."""
FLOQUET_MAX = 1.0 - 1e-3
"""Largest admissible |μ|: the central-difference monodromy carries errors of ≈ 1e-4."""
FLOQUET_AGREEMENT = 0.02
"""|ρ_NLP − ρ| allowed between the NLP's collocated monodromy and the re-simulated one: the
NLP bounds its own ρ by ``periodic.floquet_radius_max`` (0.97 by default), this margin below
the certificate's limit."""
SAMPLES_PER_INTERVAL = 32
TRIVIAL_MULTIPLIER_TOL = 1e-3
"""|μ₁ − 1| allowed for the multiplier along the orbit of the autonomous closed loop."""


def tilt_terms(design: Design, n_alpha: int) -> TiltTerms:
    """Numeric tilt-model terms of a recorded design (module docstring) on ``n_alpha`` wind
    directions."""
    mode, _ = rest_tilt_mode(design)
    return design.tilt_terms([2 * math.pi * i / n_alpha for i in range(n_alpha)], mode=mode,
                             friction_smoothing_m_rad=0.0)


def _flow(q, law, t_knots, x0, k, dense=False):
    """Integrate x = [φ, φ̇, E] over the knots under the windage law ``law`` (ceiling, guard
    amplitude in rad), sampled per interval."""
    x = np.concatenate([np.asarray(x0, dtype=float), [0.0]])
    samples = [x.copy()]

    def rhs(_t, y):
        dx = tm.closed_loop_tilt_rhs(y[:2], law[0], law[1], q, k)
        return [dx[0], dx[1], float(tm.electrical_power_W(y, q))]

    for i in range(len(t_knots) - 1):
        sol = solve_ivp(rhs, (t_knots[i], t_knots[i + 1]), x, method="DOP853", rtol=1e-10,
                        atol=1e-12, dense_output=dense)
        if not sol.success:
            raise RuntimeError(f"re-simulation failed on interval {i}: {sol.message}")
        if dense:
            samples += list(sol.sol(np.linspace(t_knots[i], t_knots[i + 1],
                                                SAMPLES_PER_INTERVAL + 1)[1:]).T)
        x = sol.y[:, -1]
    return x, np.array(samples)


def check_orbit(orbit: dict, terms: TiltTerms, design: Design, spring_stroke_m: float,
                rho: float, tilt_limit_rad: float) -> list[tuple[str, float, float, str, bool]]:
    """(name, value, limit, unit, ok) rows of one recorded orbit (result.json's record) of
    ``design`` with its tilt terms (:func:`tilt_terms`); spring stroke (m), ρ (kg/m³), the
    study's tilt limit (rad)."""
    k = design.constants
    v = orbit["wind_speed_m_s"]
    T = float(orbit["period_s"])
    n_intervals = int(orbit["n_intervals"])
    knots = T * np.arange(n_intervals + 1) / n_intervals
    preload = float(orbit["preload_m"])
    neutral = float(neutral_tilt_rad(preload, design, terms))
    v_sail = float(tm.wind_at_height_m_s(v, terms.sail_height_m, k))
    q = terms.parameters(v_sail, neutral, rho, k.generator_efficiency)
    law = (float(orbit["windage_max"]), guard_amplitude_rad(tilt_limit_rad, k))
    x0 = np.array([orbit["tilt_rad"][0], orbit["tilt_rate_rad_s"][0]])
    end, samples = _flow(q, law, knots, x0, k, dense=True)
    scale = np.asarray(tm.TILT_STATE_SCALE)
    closure = float(np.max(np.abs(end[:2] - x0) / scale))
    power = end[2] / T
    rel = samples[:, 0] + preload / terms.leg_rate_norm_m_rad
    G = terms.leg_rate_max_m_rad
    deflection = G * float(np.max(np.abs(rel)))
    force = G * float(np.max(np.abs(design.stiffness_N_m * rel
                                    + design.damping_N_s_m * samples[:, 1])))
    force += design.leg_force_static_N
    M = np.zeros((2, 2))
    for i in range(2):
        h = 1e-6 * scale[i]
        plus, minus = x0.copy(), x0.copy()
        plus[i] += h
        minus[i] -= h
        M[:, i] = (_flow(q, law, knots, plus, k)[0][:2]
                   - _flow(q, law, knots, minus, k)[0][:2]) / (2 * h)
    # the autonomous flow's multipliers: 1 along the orbit and det M (Liouville); an orbit at
    # rest is an equilibrium, with no direction along it: both multipliers must be inside
    eig = np.linalg.eigvals(M)
    resting = (np.ptp(orbit["tilt_rad"]) <= 1e-9 and np.ptp(orbit["tilt_rate_rad_s"]) <= 1e-9
               and float(np.max(np.abs(samples[:, 1]))) <= 1e-9)
    mu = float(abs(np.linalg.det(M)))
    trivial = float(np.min(np.abs(eig - 1.0)))
    radius = float(np.max(np.abs(eig)))
    tag = f"orbit {v:g} m/s"
    tilt = float(np.max(np.abs(samples[:, 0])))
    recorded = float(orbit["mean_power_W"])
    power_err = abs(power - recorded)
    theta = float(np.max(np.abs(tm.incidence_rad(samples[:, 0], samples[:, 1], q))))
    c_drag = float(k.ring_wing(terms.aspect_ratio, terms.stall_angle_rad).coefficients(theta)[1])
    bound = drag_device_power_coefficient_max(c_drag) * 0.5 * rho * terms.area_m2 * v_sail**3
    return [
        (f"{tag}: closes after one period (re-simulated, DOP853)", closure, CLOSURE_TOL,
         "state scales", closure <= CLOSURE_TOL),
        (f"{tag}: tilt within the tilt limit", tilt, tilt_limit_rad, "rad",
         tilt <= tilt_limit_rad * (1 + 1e-6)),
        (f"{tag}: tilt within the breakdown angle", tilt, terms.stall_angle_rad, "rad",
         tilt <= terms.stall_angle_rad * (1 + 1e-6) + 1e-6),
        (f"{tag}: spring deflection within stroke", deflection, spring_stroke_m, "m",
         deflection <= spring_stroke_m * (1 + 1e-6)),
        (f"{tag}: leg force (static + swing) within design force", force,
         design.leg_force_design_N, "N", force <= design.leg_force_design_N * (1 + 1e-6)),
        (f"{tag}: cycle power matches the NLP ({recorded:.4g} W)", power_err,
         POWER_REL_TOL * abs(recorded) + 1e-4, "W",
         power_err <= POWER_REL_TOL * abs(recorded) + 1e-4),
        (f"{tag}: apparent incidence below the stall angle", theta, terms.stall_angle_rad,
         "rad", theta <= terms.stall_angle_rad),
        *([(f"{tag}: at rest, every multiplier of the equilibrium inside (stable)", radius,
            FLOQUET_MAX, "-", radius < FLOQUET_MAX)] if resting else [
            (f"{tag}: a Floquet multiplier is 1 (the closed loop is autonomous)", trivial,
             TRIVIAL_MULTIPLIER_TOL, "-", trivial <= TRIVIAL_MULTIPLIER_TOL),
            (f"{tag}: nontrivial Floquet multiplier |μ₂| = |det M| (stable cycle)", mu,
             FLOQUET_MAX, "-", mu < FLOQUET_MAX)]),
        *([] if orbit.get("floquet_radius_nlp") is None else [
            (f"{tag}: NLP's collocated Floquet radius matches the re-simulated one",
             abs(float(orbit["floquet_radius_nlp"]) - mu), FLOQUET_AGREEMENT, "-",
             abs(float(orbit["floquet_radius_nlp"]) - mu) <= FLOQUET_AGREEMENT)]),
        (f"{tag}: power within drag-device bound, C_D at its incidence {math.degrees(theta):.3g}°",
         power, bound, "W", power <= bound),
    ]
